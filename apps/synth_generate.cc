// mfgp-synth generate: a new motion from a trained model [WFH07 sec. 4.2] as BVH / AMC, with its
// checks, a contact sheet and a JSON report.
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <tuple>

#include "cli_common.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text.h"
#include "io/data_root.h"
#include "io/model_json.h"
#include "io/training_set.h"
#include "mocap/amc.h"
#include "mocap/bvh.h"
#include "synth/gait_modes.h"
#include "synth/generate.h"
#include "synth/report.h"
#include "synth_commands.h"
#include "synth_request.h"
#include "viz/contact_sheet.h"

namespace mfgp::apps {

namespace {

// The training clips of each gait in `gaits`, measured as the generated motion's reference.
std::vector<synth::ReferenceFigures> References(const model::Model& model, const std::string& root,
                                                const std::vector<std::string>& gaits) {
  std::vector<synth::ReferenceFigures> out;
  for (const std::string& gait : gaits) {
    const io::LoadedClips loaded = io::LoadTrainingClips(model, root, "gait", gait);
    std::vector<synth::ReferenceClip> clips;
    for (const io::LoadedClip& c : loaded.clips) clips.push_back({c.spec.DisplayName(), c.skeleton.get(), &c.motion});
    if (!clips.empty()) out.push_back(synth::MeasureReference("gait " + gait, clips));
  }
  return out;
}

// Each training clip's mode (analysis::ClassifyGait), measured on the clip as captured; clips whose
// files are absent are left out.
std::map<std::string, analysis::GaitMode> TrainingClipModes(const model::Model& model, const std::string& root) {
  io::ClipList list = io::ClipListFromProvenance(model);
  const io::LoadedClips loaded = io::LoadClips(list, root, io::MissingClips::kSkip);
  std::map<std::string, analysis::GaitMode> modes;
  for (const io::LoadedClip& c : loaded.clips) {
    const double r = analysis::VaultCorrelation(*c.skeleton, c.motion);
    const analysis::GaitMode mode = modes[c.spec.DisplayName()] = analysis::GaitModeOf(r);
    spdlog::debug("training clip {}: {} (vault correlation {:.3f})", c.spec.DisplayName(), analysis::GaitModeName(mode),
                  r);
  }
  return modes;
}

int GenerateUnmapped(const GenerateOptions& o);

int Generate(const GenerateOptions& o) {
  try {
    return GenerateUnmapped(o);
  } catch (const Error& e) {
    RethrowWithFlags(e);
  }
}

int GenerateUnmapped(const GenerateOptions& o) {
  const model::Model model = apps::LoadOneModel(o.model);
  synth::SynthesisRequest request = MakeRequest(o);
  std::optional<std::string> root;  // the data folder, only when something needs it
  auto data_root = [&] {
    if (!root) root = DataRootFrom(o.data);
    return *root;
  };
  if (request.HasSampledStyle() && o.hull_blend == "modes" && request.sample_within == synth::SampleWithin::kHull) {
    try {
      request.hull_groups = synth::ModeGroups(model, TrainingClipModes(model, data_root()));
    } catch (const Error& e) {
      spdlog::warn("the training clips' gait modes are unknown, so sampled gaits blend every learned value: {}",
                   e.message());
    }
  }
  synth::GenerationOptions generation;
  generation.root_from_feet = o.root_from == "feet";
  generation.foot_lock = o.foot_lock;
  generation.still_speed = o.still_speed;
  generation.swing_clearance = o.swing_clearance;
  generation.contacts = o.contacts == "learned" ? synth::GenerationOptions::Contacts::kLearned
                                                : synth::GenerationOptions::Contacts::kDetected;
  const bool have_gait = model::FindFactor(model.config, "gait") >= 0;
  std::map<std::string, std::vector<synth::ReferenceFigures>> reference_cache;  // by nearest gait(s)
  struct Drawn {
    std::string asf;
    std::unique_ptr<mocap::Skeleton> skeleton;
    std::unique_ptr<synth::GeneratedMotion> g;
    std::vector<synth::ReferenceFigures> references;
  };
  auto draw = [&](unsigned seed, int hull_group) {
    synth::SynthesisRequest r = request;
    r.seed = seed;
    r.hull_group = hull_group;
    synth::Synthesis synthesis = synth::Synthesise(model, r);
    // The skeleton: --asf, else the ASF of the (nearest) subject's first training clip.
    const auto subject = synthesis.nearest.find("subject");
    const std::string asf_arg =
        !o.asf.empty() ? o.asf
                       : synth::DefaultSkeletonAsf(model, subject == synthesis.nearest.end() ? "" : subject->second);
    Drawn d;
    d.asf = io::ResolveInputPath(asf_arg, DataRootFor({asf_arg}, o.data));
    d.skeleton = std::make_unique<mocap::Skeleton>(mocap::LoadSkeleton(d.asf));
    d.g = std::make_unique<synth::GeneratedMotion>(
        synth::GenerateMotion(model, *d.skeleton, std::move(synthesis), generation));
    if (!o.no_reference && have_gait) {
      std::vector<std::string> gaits;
      const auto& gait = request.styles.at("gait");
      if (gait.kind == synth::StyleChoice::Kind::kTransition) {
        gaits = {gait.value, gait.to};
      } else {
        gaits = {d.g->synthesis.nearest.at("gait")};
      }
      std::string key;
      for (const std::string& name : gaits) key += name + "\n";
      auto cached = reference_cache.find(key);
      if (cached == reference_cache.end()) {
        std::vector<synth::ReferenceFigures> references;
        try {
          references = References(model, data_root(), gaits);
        } catch (const Error& e) {
          spdlog::warn("no reference figures from the training clips: {}", e.message());
        }
        cached = reference_cache.emplace(key, std::move(references)).first;
      }
      d.references = cached->second;
    }
    return d;
  };
  Drawn d = draw(request.seed, -1);
  // A sampled gait (hull sampler) is redrawn while its stride lies outside the real clips' of its
  // nearest gait, widened (synth::StrideOutside), in the first draw's mode group (walking or
  // running); the closest draw is kept if none is inside.
  const auto gait_choice = request.styles.find("gait");
  const bool bounded = o.stride_redraws > 0 && request.sample_within == synth::SampleWithin::kHull &&
                       gait_choice != request.styles.end() &&
                       gait_choice->second.kind == synth::StyleChoice::Kind::kSampled && !d.references.empty();
  if (bounded) {
    double outside = synth::StrideOutside(*d.g, d.references.front(), o.stride_margin);
    int redraws = 0;
    const int group = d.g->synthesis.hull_group;
    for (int k = 1; outside > 0 && k <= o.stride_redraws; ++k) {
      Drawn e = draw(synth::RedrawSeed(request.seed, k), group);
      ++redraws;
      if (e.references.empty()) continue;
      const double e_outside = synth::StrideOutside(*e.g, e.references.front(), o.stride_margin);
      if (e_outside < outside) outside = e_outside, d = std::move(e);
    }
    std::tie(d.g->stride_lo, d.g->stride_hi) = synth::StrideRange(d.references.front(), o.stride_margin);
    d.g->stride_redraws = redraws;
    if (outside > 0)
      spdlog::warn("no sampled gait in {} draws strides within {:.2f} .. {:.2f} m; kept the closest ({:.2f} m)",
                   redraws + 1, d.g->stride_lo, d.g->stride_hi, analysis::StrideLength(d.g->report));
  }
  for (const std::string& w : d.g->synthesis.warnings) spdlog::warn("{}", w);
  const std::string& asf = d.asf;
  const mocap::Skeleton& skeleton = *d.skeleton;
  const synth::GeneratedMotion& g = *d.g;
  const std::vector<synth::ReferenceFigures>& references = d.references;
  // Every output is staged first and all are renamed together: one that cannot be written leaves
  // every destination as it was.
  AtomicOutputs outputs;
  const std::string ext = ToLower(std::filesystem::path(o.output).extension().string());
  outputs.Add(o.output, ext == ".amc" ? mocap::FormatAmc(skeleton, g.motion)
                                      : mocap::FormatBvh(skeleton, g.motion, mocap::BvhOptions{}));
  if (!o.amc.empty()) outputs.Add(o.amc, mocap::FormatAmc(skeleton, g.motion));
  const std::string report = synth::FormatGenerationReport(model, g, references);
  if (!o.sheet.empty()) {
    viz::ContactSheetOptions sheet;
    sheet.title = "mfgp-synth generate: " + std::filesystem::path(o.output).filename().string() + " (model " +
                  model.config.name + ", skeleton " + std::filesystem::path(asf).filename().string() + ")";
    std::string line;
    for (char c : report.substr(0, report.find("\n\n"))) {
      if (c == '\n')
        sheet.notes.push_back(line), line.clear();
      else
        line += c;
    }
    outputs.Add(o.sheet, viz::ContactSheet(skeleton, g.motion, sheet));
  }
  if (!o.report.empty()) outputs.Add(o.report, synth::GenerationReportJson(model, g, references).dump(2) + "\n");
  const std::vector<std::string> written = outputs.Commit();
  std::cout << report << std::flush;
  for (const std::string& f : written) spdlog::info("wrote {}", f);
  return kExitOk;
}

}  // namespace

Subcommand AddGenerate(CLI::App* app) {
  auto gen = std::make_shared<GenerateOptions>();
  CLI::App* generate =
      app->add_subcommand("generate", "A new motion from a trained model [WFH07 sec. 4.2], as BVH (or AMC)");
  generate->add_option("--model", gen->model, "trained model (JSON)")->required()->check(CLI::ExistingFile);
  auto* subject = generate->add_option("--subject", gen->subject, "a learned subject (e.g. 02)");
  auto* sample_subject = generate->add_flag("--sample-subject", gen->sample_subject,
                                            "a sampled subject (from the learned ones: --sample-within)");
  auto* gait = generate->add_option("--gait", gen->gait, "a learned gait (e.g. stride)");
  auto* sample_gait =
      generate->add_flag("--sample-gait", gen->sample_gait, "a sampled gait (from the learned ones: --sample-within)");
  auto* transition = generate->add_option(
      "--transition", gen->transition,
      "FROM:TO:START:END, e.g. walk:run:40:80: the gait moves linearly from FROM to TO over output frames START..END");
  generate->add_option("--style", gen->styles,
                       "NAME=VALUE for any style factor: a learned value, mean (the mean of the learned vectors) or "
                       "sample; a factor tied to \"clip\" (one vector per training clip) defaults to mean");
  subject->excludes(sample_subject);
  gait->excludes(sample_gait)->excludes(transition);
  sample_gait->excludes(transition);
  generate->add_option("--frames", gen->frames, "output frames")->required()->check(CLI::Range(2, synth::kMaxFrames));
  generate->add_option("-o,--output", gen->output, "output .bvh (or .amc), written atomically")->required();
  generate->add_option("--amc", gen->amc, "also write the motion as AMC");
  generate->add_option("--sheet", gen->sheet, "also write a contact sheet (SVG)");
  generate->add_option("--report", gen->report, "also write the report and checks as JSON");
  generate->add_option("--seed", gen->seed, "seed of the sampled styles")->capture_default_str();
  generate
      ->add_option("--sample-within", gen->sample_within,
                   "how sampled styles are drawn: hull (convex combinations of the learned values), gaussian "
                   "(the paper's Gaussian of the learned values), range (that Gaussian, redrawn while the CDM's "
                   "bilinear dtheta is outside the learned range widened by --dtheta-margin)")
      ->check(CLI::IsMember({"hull", "gaussian", "range"}))
      ->capture_default_str();
  generate
      ->add_option("--hull-blend", gen->hull_blend,
                   "--sample-within hull: modes (blend only gaits of one mode, walking or running, as each training "
                   "clip's own motion shows; docs/synthesis.md) or all (any convex combination of the learned values)")
      ->check(CLI::IsMember({"modes", "all"}))
      ->capture_default_str();
  generate
      ->add_option("--swing-clearance", gen->swing_clearance,
                   "lift a swinging ankle, by two-bone IK after the foot lock, to this percentile (0..1) of the "
                   "nearest gait's training clips' ankle heights at the same time before a contact (off by "
                   "default; docs/synthesis.md)")
      ->check(CLI::Range(0.0, 1.0));
  generate
      ->add_option("--stride-redraws", gen->stride_redraws,
                   "--sample-within hull, a sampled gait: redraw the styles (up to this many times) while the stride "
                   "length lies outside the real training clips' of the nearest gait widened by --stride-margin; "
                   "the closest draw is kept if none is inside (0: off; docs/synthesis.md)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  generate
      ->add_option("--stride-margin", gen->stride_margin,
                   "--stride-redraws: widening of the real stride range (0.15: [min / 1.15, max x 1.15])")
      ->check(kFinite & CLI::Range(0.0, 10.0))
      ->capture_default_str();
  generate->add_option("--dtheta-margin", gen->dtheta_margin, "--sample-within range: allowed widening (0.1 = 10%)")
      ->check(kFinite & CLI::Range(0.0, 10.0))
      ->capture_default_str();
  generate
      ->add_option("--root-from", gen->root_from,
                   "the root's horizontal travel: feet (moves with the planted foot: stride x cadence) or model "
                   "(the regressed root velocity, as decoded)")
      ->check(CLI::IsMember({"feet", "model"}))
      ->capture_default_str();
  generate->add_option("--asf", gen->asf,
                       "skeleton to show the motion on (default: the subject's, or the nearest learned subject's)");
  generate
      ->add_option("--fps", gen->fps,
                   "output frame rate (default: the model's, e.g. 30; 120 resamples the model's continuous phase)")
      ->check(kFinite & CLI::Range(1.0, 1000.0));
  generate
      ->add_option("--dtheta", gen->dtheta,
                   "CDM: |step in phase| per model frame instead of the bilinear model's; sets the cadence and, at "
                   "the same stride, the speed")
      ->check(kFinite)
      ->each([gen](const std::string&) { gen->dtheta_given = true; });
  generate->add_option("--theta0", gen->theta0, "CDM: start phase (radians)")->check(kFinite)->capture_default_str();
  generate->add_option("--start-clip", gen->start_clip,
                       "GPDM: run the dynamics from this training clip's first content point");
  generate->add_flag("--foot-lock,!--no-foot-lock", gen->foot_lock,
                     "clean foot contacts (the default): pin each leg while it is down, the leg solved by two-bone "
                     "IK (docs/synthesis.md); --no-foot-lock leaves the legs as the model made them");
  generate
      ->add_option("--still-speed", gen->still_speed,
                   "learned contacts start where the foot has already stopped: they grow onto the adjacent frames "
                   "where the foot is within 5 cm of the floor and slower than this (m/s; 0: off; docs/synthesis.md)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  generate
      ->add_option("--contacts", gen->contacts,
                   "which contacts --foot-lock pins: learned from the training clips, or detected in the motion "
                   "(low and slow)")
      ->check(CLI::IsMember({"learned", "detected"}))
      ->capture_default_str();
  generate->add_flag("--keep-vertical-drift", gen->keep_drift,
                     "do not remove the drift of the root height (docs/synthesis.md)");
  generate->add_flag("--no-reference", gen->no_reference, "skip the real training clips' reference figures");
  AddDataOption(generate, &gen->data);

  return {generate, [gen] { return Generate(*gen); }};
}

}  // namespace mfgp::apps
