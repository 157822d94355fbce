// mfgp-synth: motions out of mfgp. `generate` (a new motion from a trained model [WFH07 sec. 4.2]
// as BVH / AMC, with its checks and a contact sheet), `sheet` (contact sheet of a real clip),
// `latent` (picture of a model's latent space), `convert` (a CMU clip to BVH or AMC, directly or
// through the 89-D features and back) and `features` (the 89-D features of a clip list as CSV).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <optional>

#include "cli_common.h"
#include "core/atomic_file.h"
#include "core/constants.h"
#include "core/error.h"
#include "core/text.h"
#include "io/clip_list.h"
#include "io/csv.h"
#include "io/data_root.h"
#include "io/model_json.h"
#include "io/training_set.h"
#include "mocap/amc.h"
#include "mocap/bvh.h"
#include "mocap/features.h"
#include "mocap/rotation.h"
#include "synth/generate.h"
#include "synth/grid.h"
#include "synth/report.h"
#include "viz/contact_sheet.h"
#include "viz/latent_plot.h"

namespace {

using namespace mfgp;

struct ConvertOptions {
  std::string asf, amc, output, data, order = "ZYX", units = "metres";
  bool via_features = false;
  int downsample = 1;
};

int Convert(const ConvertOptions& o) {
  const std::string root = apps::DataRootFor({o.asf, o.amc}, o.data);
  const std::string asf = io::ResolveInputPath(o.asf, root);
  const std::string amc = io::ResolveInputPath(o.amc, root);
  const mocap::Skeleton skeleton = mocap::LoadSkeleton(asf);
  mocap::Motion motion = mocap::Downsample(mocap::LoadMotion(amc, skeleton), o.downsample);
  if (o.via_features) {
    const mocap::EncodedClip encoded = mocap::EncodeFeatures(skeleton, motion);
    const long first = motion.first_frame_number;
    const int step = motion.frame_step;
    motion = mocap::DecodeFeatures(skeleton, encoded.features, encoded.start, motion.frame_time);
    motion.first_frame_number = first;
    motion.frame_step = step;
    spdlog::info("through the 89-D features: {} feature rows", encoded.features.rows());
  }
  const std::string ext = mfgp::ToLower(std::filesystem::path(o.output).extension().string());
  if (ext == ".amc") {
    mocap::WriteAmc(o.output, skeleton, motion);
  } else {
    mocap::BvhOptions bvh;
    mocap::ParseAxisOrder(o.order, &bvh.rotation_order);
    bvh.metres = o.units == "metres";
    mocap::WriteBvh(o.output, skeleton, motion, bvh);
  }
  spdlog::info("wrote {} ({} frames at {:.4g} Hz, {} bones)", o.output, motion.num_frames(), 1.0 / motion.frame_time,
               skeleton.num_bones());
  return apps::kExitOk;
}

int Features(const std::string& clips_path, const std::string& output, const std::string& data) {
  const io::ClipList list = io::LoadClipList(clips_path);
  const io::LoadedClips loaded = io::LoadClips(list, apps::DataRootFrom(data), io::MissingClips::kSkip);
  for (const io::ClipSpec& m : loaded.missing) {
    spdlog::warn("clip {} ({}) is not in the data folder: skipped", m.DisplayName(), m.amc);
  }
  if (loaded.clips.empty()) throw Error(ErrorKind::kConfig, clips_path, "none of the listed clips exists");
  std::vector<io::FeatureBlock> blocks;
  for (const io::LoadedClip& clip : loaded.clips) {
    io::FeatureBlock b;
    b.clip = clip.spec.DisplayName();
    b.values = mocap::EncodeFeatures(*clip.skeleton, clip.motion).features;
    for (int r = 0; r < b.values.rows(); ++r) {
      b.frames.push_back(clip.spec.first + r + 1);
      b.source_frames.push_back(clip.motion.SourceFrame(r + 1));
    }
    spdlog::info("{}: {} frames -> {} feature rows", b.clip, clip.motion.num_frames(), b.values.rows());
    blocks.push_back(std::move(b));
  }
  WriteFileAtomically(output, io::FormatFeatureCsv(mocap::FeatureNames(), blocks));
  spdlog::info("wrote {} ({} clips, {} missing)", output, blocks.size(), loaded.missing.size());
  return apps::kExitOk;
}

struct GenerateOptions {
  std::string model, output, amc, sheet, report, asf, data, subject, gait, transition, start_clip;
  bool sample_subject = false, sample_gait = false, no_reference = false, keep_drift = false;
  int frames = 0;
  unsigned seed = 1;
  double fps = 0, dtheta = std::numeric_limits<double>::quiet_NaN(), theta0 = 0;
};

// "walk:run:40:80" -> a transition choice.
synth::StyleChoice ParseTransition(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ':') parts.push_back(text.substr(begin, i - begin)), begin = i + 1;
  }
  synth::StyleChoice c;
  c.kind = synth::StyleChoice::Kind::kTransition;
  try {
    if (parts.size() != 4 || parts[0].empty() || parts[1].empty()) throw std::invalid_argument("parts");
    std::size_t used = 0;
    c.start = std::stoi(parts[2], &used);
    if (used != parts[2].size()) throw std::invalid_argument("start");
    c.end = std::stoi(parts[3], &used);
    if (used != parts[3].size()) throw std::invalid_argument("end");
  } catch (const std::exception&) {
    throw Error(ErrorKind::kUsage, "--transition",
                "expected FROM:TO:START:END (e.g. walk:run:40:80), got '" + text + "'");
  }
  c.value = parts[0];
  c.to = parts[1];
  return c;
}

synth::SynthesisRequest MakeRequest(const GenerateOptions& o) {
  synth::SynthesisRequest r;
  r.frames = o.frames;
  r.frame_time = o.fps > 0 ? 1.0 / o.fps : 0.0;
  r.seed = o.seed;
  if (!std::isnan(o.dtheta)) r.dtheta = o.dtheta;
  r.theta0 = o.theta0;
  r.start_clip = o.start_clip;
  r.remove_vertical_drift = !o.keep_drift;
  using Kind = synth::StyleChoice::Kind;
  if (!o.subject.empty()) r.styles["subject"] = {Kind::kLearned, o.subject, "", 0, 0};
  if (o.sample_subject) r.styles["subject"] = {Kind::kSampled, "", "", 0, 0};
  if (!o.gait.empty()) r.styles["gait"] = {Kind::kLearned, o.gait, "", 0, 0};
  if (o.sample_gait) r.styles["gait"] = {Kind::kSampled, "", "", 0, 0};
  if (!o.transition.empty()) r.styles["gait"] = ParseTransition(o.transition);
  return r;
}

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

// The library names its own fields (SynthesisRequest.frames, ...); the user typed flags.
[[noreturn]] void RethrowWithFlags(const Error& e) {
  static const std::map<std::string, std::string> kFlags = {
      {"SynthesisRequest.frames", "--frames"},          {"SynthesisRequest.frame_time", "--fps"},
      {"SynthesisRequest.dtheta", "--dtheta"},          {"SynthesisRequest.start_clip", "--start-clip"},
      {"SynthesisRequest.styles.gait", "--transition"}, {"provenance.clips", "--asf"}};
  const std::string prefix = "SynthesisRequest.styles.";
  if (e.message().rfind("choose a value for the model's style factor", 0) == 0 && e.context().rfind(prefix, 0) == 0) {
    const std::string factor = e.context().substr(prefix.size());
    throw Error(e.kind(), "", e.message() + " (--" + factor + " or --sample-" + factor + ")");
  }
  const auto it = kFlags.find(e.context());
  throw Error(e.kind(), it == kFlags.end() ? e.context() : it->second, e.message());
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
  const model::Model model = io::LoadModel(o.model);
  const synth::SynthesisRequest request = MakeRequest(o);
  std::optional<std::string> root;  // the data folder, only when something needs it
  auto data_root = [&] {
    if (!root) root = apps::DataRootFrom(o.data);
    return *root;
  };
  synth::Synthesis synthesis = synth::Synthesise(model, request);
  for (const std::string& w : synthesis.warnings) spdlog::warn("{}", w);
  // The skeleton: --asf, else the ASF of the (nearest) subject's first training clip.
  const auto subject = synthesis.nearest.find("subject");
  const std::string asf_arg =
      !o.asf.empty() ? o.asf
                     : synth::DefaultSkeletonAsf(model, subject == synthesis.nearest.end() ? "" : subject->second);
  const std::string asf = io::ResolveInputPath(asf_arg, apps::DataRootFor({asf_arg}, o.data));
  const mocap::Skeleton skeleton = mocap::LoadSkeleton(asf);
  const synth::GeneratedMotion g = synth::GenerateMotion(model, skeleton, std::move(synthesis));

  std::vector<synth::ReferenceFigures> references;
  if (!o.no_reference && model::FindFactor(model.config, "gait") >= 0) {
    std::vector<std::string> gaits;
    const auto& gait = request.styles.at("gait");
    if (gait.kind == synth::StyleChoice::Kind::kTransition) {
      gaits = {gait.value, gait.to};
    } else {
      gaits = {g.synthesis.nearest.at("gait")};
    }
    try {
      references = References(model, data_root(), gaits);
    } catch (const Error& e) {
      spdlog::warn("no reference figures from the training clips: {}", e.message());
    }
  }
  const std::string ext = ToLower(std::filesystem::path(o.output).extension().string());
  if (ext == ".amc") {
    mocap::WriteAmc(o.output, skeleton, g.motion);
  } else {
    mocap::WriteBvh(o.output, skeleton, g.motion, mocap::BvhOptions{});
  }
  std::vector<std::string> written = {o.output};
  if (!o.amc.empty()) mocap::WriteAmc(o.amc, skeleton, g.motion), written.push_back(o.amc);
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
    WriteFileAtomically(o.sheet, viz::ContactSheet(skeleton, g.motion, sheet));
    written.push_back(o.sheet);
  }
  if (!o.report.empty()) {
    WriteFileAtomically(o.report, synth::GenerationReportJson(model, g, references).dump(2) + "\n");
    written.push_back(o.report);
  }
  std::cout << report << std::flush;
  for (const std::string& f : written) spdlog::info("wrote {}", f);
  return apps::kExitOk;
}

struct GridOptions {
  std::string model, output, data;
  int frames = 0, figures = 6;
};

// Every learned subject x gait pair of a model (the paper's Figure 2), one cycle each.
int Grid(const GridOptions& o) {
  const model::Model model = io::LoadModel(o.model);
  const synth::GridPlan plan = synth::PlanGrid(model, o.frames);
  const std::string root = apps::DataRootFrom(o.data);
  std::map<std::string, mocap::Skeleton> skeletons;
  for (const std::string& s : plan.subjects) {
    skeletons.emplace(s, mocap::LoadSkeleton(io::ResolveInputPath(synth::DefaultSkeletonAsf(model, s), root)));
  }
  std::vector<mocap::Motion> motions;
  motions.reserve(plan.pairs.size());
  std::vector<viz::GridCell> cells;
  for (const synth::GridPair& pair : plan.pairs) {
    motions.push_back(
        synth::GenerateMotion(model, skeletons.at(pair.subject), synth::Synthesise(model, pair.request)).motion);
    cells.push_back({&skeletons.at(pair.subject), &motions.back(),
                     synth::GridLabel(pair, motions.back().num_frames(), motions.back().frame_time),
                     !pair.in_training});
  }
  viz::MotionGridOptions options;
  options.title = "every subject x gait of " + model.config.name + " (" +
                  std::filesystem::path(o.model).filename().string() + "), as [WFH07] Figure 2";
  options.notes = {"one cycle of each pair, generated by the model; orange: pairs absent from the training data"};
  options.row_labels = plan.subjects;
  options.column_labels = plan.gaits;
  options.figures = o.figures;
  WriteFileAtomically(o.output, viz::MotionGrid(cells, options));
  spdlog::info("wrote {} ({} subjects x {} gaits)", o.output, plan.subjects.size(), plan.gaits.size());
  return apps::kExitOk;
}

struct SheetOptions {
  std::string asf, amc, output, data, title;
  int downsample = 4, first = 0, last = -1, figures = 12, columns = 6;
};

int Sheet(const SheetOptions& o) {
  const std::string root = apps::DataRootFor({o.asf, o.amc}, o.data);
  const mocap::Skeleton skeleton = mocap::LoadSkeleton(io::ResolveInputPath(o.asf, root));
  const mocap::Motion motion = mocap::FrameRange(
      mocap::Downsample(mocap::LoadMotion(io::ResolveInputPath(o.amc, root), skeleton), o.downsample), o.first, o.last);
  const analysis::MotionReport m = analysis::CheckMotion(skeleton, motion);
  viz::ContactSheetOptions sheet;
  sheet.title = o.title.empty() ? std::filesystem::path(o.amc).stem().string() + " (skeleton " +
                                      std::filesystem::path(o.asf).filename().string() + ")"
                                : o.title;
  sheet.figures = o.figures;
  sheet.columns = o.columns;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%d frames at %.2f Hz; foot skate %.3f m/s mean, %.3f m/s median; cycle %.3f Hz",
                motion.num_frames(), 1.0 / motion.frame_time, m.skate.mean_speed, m.skate.median_speed, m.frequency_hz);
  sheet.notes.push_back(buf);
  WriteFileAtomically(o.output, viz::ContactSheet(skeleton, motion, sheet));
  spdlog::info("wrote {} ({})", o.output, buf);
  return apps::kExitOk;
}

int Latent(const std::string& model_path, const std::string& output, const std::vector<std::string>& reports) {
  const model::Model model = io::LoadModel(model_path);
  viz::LatentPlotOptions options;
  options.title =
      "latent space of " + model.config.name + " (" + std::filesystem::path(model_path).filename().string() + ")";
  // Styles of generated motions (their --report files), drawn beside the learned ones.
  for (const std::string& path : reports) {
    for (const auto& [factor, v] : synth::ReadReportStyles(path, model)) {
      options.extra[factor].emplace_back(std::filesystem::path(path).stem().string(), v);
    }
  }
  WriteFileAtomically(output, viz::LatentPlot(model, options));
  spdlog::info("wrote {}", output);
  return apps::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mfgp-synth: motions out of mfgp (new motions, contact sheets, latent plots, BVH and AMC export, 89-D features)",
      "mfgp-synth"};
  apps::CommonOptions common;
  apps::AddCommonOptions(&app, &common);
  app.require_subcommand(1);

  GenerateOptions gen;
  CLI::App* generate =
      app.add_subcommand("generate", "A new motion from a trained model [WFH07 sec. 4.2], as BVH (or AMC)");
  generate->add_option("--model", gen.model, "trained model (JSON)")->required()->check(CLI::ExistingFile);
  auto* subject = generate->add_option("--subject", gen.subject, "a learned subject (e.g. 02)");
  auto* sample_subject = generate->add_flag("--sample-subject", gen.sample_subject,
                                            "a subject sampled from the Gaussian of the learned ones");
  auto* gait = generate->add_option("--gait", gen.gait, "a learned gait (e.g. stride)");
  auto* sample_gait =
      generate->add_flag("--sample-gait", gen.sample_gait, "a gait sampled from the Gaussian of the learned ones");
  auto* transition = generate->add_option(
      "--transition", gen.transition,
      "FROM:TO:START:END, e.g. walk:run:40:80: the gait moves linearly from FROM to TO over output frames START..END");
  subject->excludes(sample_subject);
  gait->excludes(sample_gait)->excludes(transition);
  sample_gait->excludes(transition);
  generate->add_option("--frames", gen.frames, "output frames")->required()->check(CLI::Range(2, 1000000));
  generate->add_option("-o,--output", gen.output, "output .bvh (or .amc), written atomically")->required();
  generate->add_option("--amc", gen.amc, "also write the motion as AMC");
  generate->add_option("--sheet", gen.sheet, "also write a contact sheet (SVG)");
  generate->add_option("--report", gen.report, "also write the report and checks as JSON");
  generate->add_option("--seed", gen.seed, "seed of the sampled styles")->capture_default_str();
  generate->add_option("--asf", gen.asf,
                       "skeleton to show the motion on (default: the subject's, or the nearest learned subject's)");
  generate
      ->add_option("--fps", gen.fps,
                   "output frame rate (default: the model's, e.g. 30; 120 resamples the model's continuous phase)")
      ->check(CLI::Range(1.0, 1000.0));
  generate->add_option("--dtheta", gen.dtheta,
                       "CDM: |step in phase| per model frame instead of the bilinear model's; sets the cadence and, at "
                       "the same stride, the speed");
  generate->add_option("--theta0", gen.theta0, "CDM: start phase (radians)")->capture_default_str();
  generate->add_option("--start-clip", gen.start_clip,
                       "GPDM: run the dynamics from this training clip's first content point");
  generate->add_flag("--keep-vertical-drift", gen.keep_drift,
                     "do not remove the drift of the root height (docs/synthesis.md)");
  generate->add_flag("--no-reference", gen.no_reference, "skip the real training clips' reference figures");
  apps::AddDataOption(generate, &gen.data);

  SheetOptions sh;
  CLI::App* sheet = app.add_subcommand("sheet", "Contact sheet (SVG) of a CMU clip");
  sheet->add_option("--asf", sh.asf, "skeleton (.asf); a path, or relative to the data folder")->required();
  sheet->add_option("--amc", sh.amc, "motion (.amc); a path, or relative to the data folder")->required();
  sheet->add_option("-o,--output", sh.output, "output SVG (written atomically)")->required();
  sheet->add_option("--downsample", sh.downsample, "keep every N-th frame")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sheet->add_option("--first", sh.first, "first frame (after downsampling)")->capture_default_str();
  sheet->add_option("--last", sh.last, "last frame (after downsampling; -1 = the end)")->capture_default_str();
  sheet->add_option("--figures", sh.figures, "stick figures on the sheet")
      ->check(CLI::Range(1, 200))
      ->capture_default_str();
  sheet->add_option("--columns", sh.columns, "figures per row")->check(CLI::Range(1, 50))->capture_default_str();
  sheet->add_option("--title", sh.title, "title (default: the clip and skeleton)");
  apps::AddDataOption(sheet, &sh.data);

  std::string latent_model, latent_output;
  std::vector<std::string> latent_reports;
  CLI::App* latent =
      app.add_subcommand("latent", "Picture (SVG) of a model's latent space: content per clip, style vectors");
  latent->add_option("--model", latent_model, "trained model (JSON)")->required()->check(CLI::ExistingFile);
  latent->add_option("-o,--output", latent_output, "output SVG (written atomically)")->required();
  latent->add_option("--styles", latent_reports, "generate --report files whose styles to draw too")
      ->check(CLI::ExistingFile);

  GridOptions gr;
  CLI::App* grid = app.add_subcommand(
      "grid", "Picture (SVG) of every learned subject x gait pair, one cycle each ([WFH07] Figure 2)");
  grid->add_option("--model", gr.model, "trained model (JSON) with subject and gait factors")
      ->required()
      ->check(CLI::ExistingFile);
  grid->add_option("-o,--output", gr.output, "output SVG (written atomically)")->required();
  grid->add_option("--frames", gr.frames, "frames per pair (default: one cycle for a CDM, 36 otherwise)")
      ->check(CLI::Range(0, 10000));
  grid->add_option("--figures", gr.figures, "stick figures per pair")->check(CLI::Range(1, 50))->capture_default_str();
  apps::AddDataOption(grid, &gr.data);

  ConvertOptions conv;
  CLI::App* convert = app.add_subcommand("convert", "A CMU clip to BVH (or AMC, by the output's extension)");
  convert->add_option("--asf", conv.asf, "skeleton (.asf); a path, or relative to the data folder")->required();
  convert->add_option("--amc", conv.amc, "motion (.amc); a path, or relative to the data folder")->required();
  convert->add_option("-o,--output", conv.output, "output .bvh or .amc (written atomically)")->required();
  convert->add_flag("--via-features", conv.via_features, "encode to the 89-D features and decode back before writing");
  convert->add_option("--downsample", conv.downsample, "keep every N-th frame (the paper uses 4)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  convert->add_option("--rotation-order", conv.order, "BVH rotation channel order")
      ->check(CLI::IsMember({"ZYX", "ZXY", "YXZ", "YZX", "XYZ", "XZY"}))
      ->capture_default_str();
  convert->add_option("--units", conv.units, "BVH lengths: metres, or the ASF file's own units")
      ->check(CLI::IsMember({"metres", "asf"}))
      ->capture_default_str();
  apps::AddDataOption(convert, &conv.data);

  std::string clips, output, data;
  CLI::App* features = app.add_subcommand("features", "The 89-D features of a clip list as CSV");
  features->add_option("--clips", clips, "clip list (JSON)")->required()->check(CLI::ExistingFile);
  features->add_option("-o,--output", output, "output CSV (written atomically)")->required();
  apps::AddDataOption(features, &data);

  return apps::RunMain(&app, argc, argv, common, [&] {
    if (generate->parsed()) return Generate(gen);
    if (sheet->parsed()) return Sheet(sh);
    if (grid->parsed()) return Grid(gr);
    if (latent->parsed()) return Latent(latent_model, latent_output, latent_reports);
    if (convert->parsed()) return Convert(conv);
    return Features(clips, output, data);
  });
}
