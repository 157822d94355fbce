// mfgp-predict: infer a new clip's style and content from its first frames and predict the rest
// [WFH07 sec. 4.1]; `table` runs the paper's long / short protocols over several models.
#include <spdlog/spdlog.h>

#include <Eigen/Core>
#include <filesystem>
#include <iostream>

#include "cli_common.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "eval/experiment.h"
#include "eval/extrapolate.h"
#include "io/clip_list.h"
#include "io/csv.h"
#include "io/data_root.h"
#include "io/model_json.h"
#include "mocap/amc.h"
#include "mocap/features.h"
#include "synth/synthesis.h"

namespace {

using namespace mfgp;

std::map<std::string, std::string> ParseFixed(const std::vector<std::string>& items) {
  std::map<std::string, std::string> fixed;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw Error(ErrorKind::kUsage, "--fix", "expected FACTOR=VALUE (e.g. subject=08), got '" + item + "'");
    }
    fixed[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return fixed;
}

struct Common {
  std::string data;
  std::vector<std::string> fix;
  int max_iterations = 300, starts = 0;
  std::string condition = "given";
  std::string future = "joint";
  std::string likelihood = "auto";
  int samples = 100;
  std::uint64_t sample_seed = 1;
};

eval::PredictionOptions Prediction(const Common& c) {
  eval::PredictionOptions o;
  o.inference.fixed = ParseFixed(c.fix);
  o.inference.max_iterations = c.max_iterations;
  o.inference.starts = c.starts;
  eval::FramesLikelihood likelihood;
  if (eval::ParseFramesLikelihood(c.likelihood, &likelihood))
    o.inference.likelihood = likelihood;  // "auto": the model's default
  o.extrapolation.max_iterations = c.max_iterations;
  eval::ParseConditioning(c.condition, &o.extrapolation.condition);  // values checked by CLI11
  eval::ParseFutureContent(c.future, &o.extrapolation.future);
  o.extrapolation.samples = c.samples;
  o.extrapolation.seed = c.sample_seed;
  return o;
}

// --unit: a 1-based position in --models, or a model file whose normalisation the table uses.
void SetUnit(const std::string& unit, const std::vector<std::string>& model_paths,
             const std::vector<model::Ensemble>& models, eval::TableOptions* options) {
  if (unit.empty()) return;
  const std::vector<std::string> names = eval::ColumnNames(models);
  if (unit.find_first_not_of("0123456789") == std::string::npos) {
    const std::size_t k = std::stoul(unit);
    if (k < 1 || k > models.size()) {
      throw Error(ErrorKind::kUsage, "--unit", "expected 1.." + std::to_string(models.size()) + " or a model file");
    }
    options->unit = models[k - 1].best().data.normalisation;
    options->unit_name = names[k - 1] + " (" + model_paths[k - 1] + ")";
    return;
  }
  const model::Model m = io::LoadModel(unit);
  options->unit = m.data.normalisation;
  options->unit_name = m.config.name + " (" + unit + ")";
}

int Table(const std::vector<std::string>& model_paths, const std::string& clips_path, eval::TableOptions options,
          const Common& common, const std::string& out_dir, bool calibration, const std::string& unit) {
  options.prediction = Prediction(common);
  std::vector<model::Ensemble> models;
  for (const std::string& p : model_paths) models.push_back(io::LoadEnsemble(p));
  SetUnit(unit, model_paths, models, &options);
  const io::ClipList list = io::LoadClipList(clips_path);
  const io::LoadedClips loaded = io::LoadClips(list, apps::DataRootFrom(common.data), io::MissingClips::kSkip);
  std::vector<eval::TestClip> clips;
  for (const io::ClipSpec& spec : list.clips) {
    eval::TestClip t;
    t.name = spec.DisplayName();
    t.paper_key = spec.stands_in_for.empty() ? spec.name : spec.stands_in_for;
    t.gait = spec.Label("gait");
    t.missing = true;
    for (const io::LoadedClip& c : loaded.clips) {
      if (c.spec.json_path == spec.json_path) {
        t.missing = false;
        t.features = mocap::EncodeFeatures(*c.skeleton, c.motion).features;
      }
    }
    if (t.missing) spdlog::warn("clip {} ({}) is not in the data folder: its row is marked missing", t.name, spec.amc);
    clips.push_back(std::move(t));
  }
  const eval::Table table =
      eval::RunTable(models, clips, options, [](const std::string& line) { spdlog::info("{}", line); });
  std::cout << eval::FormatMarkdown(table, calibration);
  std::filesystem::create_directories(out_dir);
  AtomicOutputs outputs;  // both or neither
  outputs.Add(out_dir + "/table.csv", eval::FormatCsv(table));
  outputs.Add(out_dir + "/table.json", eval::TableToJson(table).dump(1) + "\n");
  outputs.Commit();
  spdlog::info("wrote {0}/table.csv and {0}/table.json", out_dir);
  return apps::kExitOk;
}

int Clip(const std::string& model_path, const std::string& asf, const std::string& amc, int start, int given,
         int predict, int downsample, const Common& common, const std::string& output) {
  const model::Ensemble ensemble = io::LoadEnsemble(model_path);
  const model::Model& m = ensemble.best();
  const std::string root = apps::DataRootFor({asf, amc}, common.data);
  const mocap::Skeleton skeleton = mocap::LoadSkeleton(io::ResolveInputPath(asf, root));
  const int ds = downsample > 0 ? downsample : m.provenance.downsample;
  const mocap::Motion motion = mocap::Downsample(mocap::LoadMotion(io::ResolveInputPath(amc, root), skeleton), ds);
  const Eigen::MatrixXd raw = mocap::EncodeFeatures(skeleton, motion).features;
  const eval::CaseResult r = eval::RunCase(ensemble, raw, {start, given, predict}, eval::Method::kModel,
                                           Prediction(common), m.data.normalisation);
  io::FeatureBlock block;
  block.clip = std::filesystem::path(amc).stem().string();
  std::vector<std::string> names = {"rms", "latent_distance"};
  for (const char* kind : {"pred.", "true.", "var."}) {
    for (const std::string& n : m.feature_names) names.push_back(kind + n);
  }
  block.values.resize(predict, 2 + 3 * m.data.num_dims());
  block.values << r.frame_rms, r.latent_distance, m.data.normalisation.Undo(r.predicted),
      m.data.normalisation.Undo(r.truth),
      (r.variance.array().rowwise() * m.data.normalisation.std.transpose().array().square()).matrix();
  for (int t = 0; t < predict; ++t) {
    block.frames.push_back(start + given + t + 1);
    block.source_frames.push_back(motion.SourceFrame(start + given + t + 1));
  }
  WriteFileAtomically(output, io::FormatFeatureCsv(names, block.values.rows() ? std::vector<io::FeatureBlock>{block}
                                                                              : std::vector<io::FeatureBlock>{}));
  std::printf(
      "| model | clip | given | predicted | RMS (normalised) | RMS (degrees) | within 2 sd | NLPD |\n"
      "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n"
      "| %s | %s | %d | %d | %.3f | %.2f | %.3f | %.3f |\n",
      m.config.name.c_str(), block.clip.c_str(), given, predict, r.rms, r.rms_deg, r.calibration.coverage2,
      r.calibration.nlpd);
  const eval::InferenceSummary& is = r.inferred.summary;
  spdlog::debug(
      "inference: {} starts (best {}), {} iterations, {} evaluations, objective {:.6g}, {}; jitter {} times (max "
      "{:.1e})",
      is.starts, is.best_start + 1, is.iterations, is.evaluations, is.objective, is.termination, is.jitter.events,
      is.jitter.max_relative_jitter);
  for (std::size_t f = 0; f < m.config.factors.size(); ++f) {
    const Eigen::VectorXd& v = r.inferred.factor_vectors[f];
    if (v.size() == 0) continue;
    std::string text;
    for (Eigen::Index k = 0; k < v.size(); ++k) text += (k ? ", " : "") + std::to_string(v[k]);
    spdlog::debug("inferred {}: [{}] (norm {:.3f}; nearest learned value {})", m.config.factors[f].name, text, v.norm(),
                  synth::NearestValue(m, static_cast<int>(f), v));
  }
  if (m.config.dynamics.type == model::DynamicsType::kCdm) {
    spdlog::debug("inferred phase: theta0 {:.4f}, dtheta {:.4f}", r.inferred.theta0, r.inferred.dtheta);
  }
  const eval::ExtrapolationSummary& es = r.extrapolation;
  spdlog::debug("extrapolation: content {}, conditioned on {}, {} iterations, {}; jitter {} times", es.content,
                es.conditioned, es.iterations, es.termination.empty() ? "-" : es.termination, es.jitter.events);
  spdlog::info(
      "wrote {} (per frame: RMS, latent distance to the training content; predicted, true and predictive variance of "
      "every feature, raw units)",
      output);
  return apps::kExitOk;
}

void AddInference(CLI::App* cmd, Common* c) {
  apps::AddDataOption(cmd, &c->data);
  cmd->add_option("--fix", c->fix,
                  "hold a style factor at a learned value, FACTOR=VALUE (e.g. subject=08); repeatable");
  cmd->add_option("--max-iterations", c->max_iterations, "L-BFGS iterations per inference start")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option(
         "--condition", c->condition,
         "what the posterior conditions on: given (training + the given frames) or training (training frames only)")
      ->check(CLI::IsMember({"given", "training"}))
      ->capture_default_str();
  cmd->add_option(
         "--gpdm-future", c->future,
         "GPDM variants' future content: mean (dynamics mean prediction), dynamics (optimised under the dynamics), "
         "joint (optimised under dynamics and mapping)")
      ->check(CLI::IsMember({"mean", "dynamics", "joint", "sample"}))
      ->capture_default_str();
  cmd->add_option("--likelihood", c->likelihood,
                  "inference's likelihood of the given frames: joint (their joint conditional given the training set), "
                  "frames (each frame's own predictive density given the training set), auto (frames for the GPDM "
                  "family, joint for the CDM)")
      ->check(CLI::IsMember({"auto", "joint", "frames"}))
      ->capture_default_str();
  cmd->add_option("--samples", c->samples, "GPDM variants, --gpdm-future sample: content trajectories per prediction")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--sample-seed", c->sample_seed, "seed of the content trajectories")->capture_default_str();
  cmd->add_option("--starts", c->starts, "inference starts (0: one per training clip)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mfgp-predict: infer a clip's style and content from its first frames and predict the rest",
               "mfgp-predict"};
  apps::CommonOptions common_options;
  apps::AddCommonOptions(&app, &common_options);
  app.require_subcommand(1);

  Common tc;
  std::vector<std::string> models;
  std::string clips, out_dir = ".";
  eval::TableOptions topt;
  CLI::App* table = app.add_subcommand(
      "table", "The paper's prediction table over models and clips (Markdown; table.csv, table.json)");
  table->add_option("--models", models, "model files, comma-separated")
      ->required()
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  table->add_option("--clips", clips, "test clip list (JSON)")->required()->check(CLI::ExistingFile);
  std::string protocol = "long";
  table
      ->add_option("--protocol", protocol,
                   "long: 25/40 (run 13/20) from --start; short: 10/20 from --count random starts")
      ->check(CLI::IsMember({"long", "short"}))
      ->capture_default_str();
  table->add_option("-o,--output", out_dir, "folder for table.csv and table.json")->capture_default_str();
  table->add_option("--start", topt.start, "long protocol: first given frame")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  table->add_option("--count", topt.short_count, "short protocol: random starts per clip")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  table->add_option("--seed", topt.seed, "short protocol: seed of the start frames")->capture_default_str();
  table->add_option("--given", topt.given, "frames given (0: the protocol's)")->check(CLI::Range(0, 100000));
  table->add_option("--predict", topt.predict, "frames predicted (0: the protocol's)")->check(CLI::Range(0, 100000));
  bool no_baselines = false, calibration = false;
  table->add_flag("--no-baselines", no_baselines, "leave out the mean-pose, given-mean and nearest-neighbour columns");
  std::string unit;
  table
      ->add_option("--unit", unit,
                   "the normalisation every column is computed in: N (the N-th of --models) or a model file; "
                   "default the first model's")
      ->check(CLI::ExistingFile | CLI::PositiveNumber);
  table->add_flag("--calibration", calibration,
                  "print the calibration table too (within 2 sd, NLPD; always in table.json/csv)");
  AddInference(table, &tc);

  Common cc;
  std::string model, asf, amc, output;
  int start = 0, given = 25, predict = 40, downsample = 0;
  CLI::App* clip = app.add_subcommand("clip", "Predict one clip; write predicted, true and variance features as CSV");
  clip->add_option("--model", model, "model file")->required()->check(CLI::ExistingFile);
  clip->add_option("--asf", asf, "skeleton (.asf); a path, or relative to the data folder")->required();
  clip->add_option("--amc", amc, "motion (.amc); a path, or relative to the data folder")->required();
  clip->add_option("--start", start, "first given frame (after downsampling)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  clip->add_option("--given", given, "frames given")->check(CLI::Range(2, 100000))->capture_default_str();
  clip->add_option("--predict", predict, "frames predicted")->check(CLI::Range(1, 100000))->capture_default_str();
  clip->add_option("--downsample", downsample, "downsampling (default: the model's)")->check(CLI::Range(1, 1000));
  clip->add_option("-o,--output", output, "output CSV (written atomically)")->required();
  AddInference(clip, &cc);

  int threads = 1;
  app.add_option("--threads", threads, "threads for dense linear algebra (Eigen/OpenMP)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  return apps::RunMain(&app, argc, argv, common_options, [&] {
    Eigen::setNbThreads(threads);
    if (table->parsed()) {
      topt.baselines = !no_baselines;
      eval::ParseProtocol(protocol, &topt.protocol);  // values checked by CLI11
      return Table(models, clips, topt, tc, out_dir, calibration, unit);
    }
    return Clip(model, asf, amc, start, given, predict, downsample, cc, output);
  });
}
