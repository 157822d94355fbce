// mfgp-predict table: the paper's prediction table over models and clips [WFH07 sec. 4.1, Tables
// 1 and 2] as Markdown on stdout and table.csv / table.json, every column in one normalisation.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <utility>

#include "cli_common.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "eval/experiment.h"
#include "eval/variance_scale.h"
#include "io/clip_list.h"
#include "io/model_json.h"
#include "mocap/features.h"
#include "predict_commands.h"

namespace mfgp::apps {

namespace {

struct TableFlags {
  PredictionFlags prediction;
  std::vector<std::string> models;
  std::string clips, out_dir = ".", protocol = "long", unit, fit_scale_dir;
  bool no_baselines = false, calibration = false;
  eval::TableOptions options;
};

// --unit: a 1-based position in --models, or a model file whose normalisation the table uses.
void SetUnit(const TableFlags& f, const std::vector<model::Ensemble>& models, eval::TableOptions* options) {
  if (f.unit.empty()) return;
  const std::vector<std::string> names = eval::ColumnNames(models);
  if (f.unit.find_first_not_of("0123456789") == std::string::npos) {
    const std::size_t k = std::stoul(f.unit);
    if (k < 1 || k > models.size()) {
      throw Error(ErrorKind::kUsage, "--unit", "expected 1.." + std::to_string(models.size()) + " or a model file");
    }
    options->unit = models[k - 1].best().data.normalisation;
    options->unit_name = names[k - 1] + " (" + f.models[k - 1] + ")";
    return;
  }
  const model::Model m = io::LoadModel(f.unit);
  options->unit = m.data.normalisation;
  options->unit_name = m.config.name + " (" + f.unit + ")";
}

// --fit-variance-scale: each model's per-feature variance scale fitted on the table's clips
// (eval/variance_scale.h), the scaled models and variance_scale.json written to the folder (all or
// none), the summary printed as Markdown.
void WriteScales(const TableFlags& f, const std::vector<model::Ensemble>& models, const eval::Table& table,
                 const std::vector<eval::TestClip>& clips,
                 std::vector<std::vector<std::vector<eval::CaseResult>>> cases) {
  int present = 0;
  for (const eval::TestClip& c : clips) present += c.missing ? 0 : 1;
  const std::string fitted_on = std::filesystem::path(f.clips).filename().string() + ", " + f.protocol + " protocol, " +
                                std::to_string(present) + " clips";
  const std::vector<eval::ScaleFit> fits = eval::FitScales(table.models, clips, std::move(cases), fitted_on);
  AtomicOutputs outputs;
  std::vector<std::string> paths;
  for (std::size_t k = 0; k < models.size(); ++k) {
    model::Ensemble scaled = models[k];
    scaled.variance_scale = fits[k].scale;
    paths.push_back((std::filesystem::path(f.fit_scale_dir) / std::filesystem::path(f.models[k]).filename()).string());
    outputs.Add(paths.back(), io::FormatEnsemble(scaled));
  }
  nlohmann::ordered_json summary;
  summary["clips"] = f.clips;
  summary["protocol"] = f.protocol;
  summary["models"] = eval::ScaleFitsToJson(fits, models[0].best().feature_names, paths);
  outputs.Add(f.fit_scale_dir + "/variance_scale.json", summary.dump(1) + "\n");
  outputs.Commit();
  std::cout << eval::FormatScaleFits(fits, table, paths);
  spdlog::info("wrote the scaled models and {}/variance_scale.json", f.fit_scale_dir);
}

int RunTable(const TableFlags& f) {
  eval::TableOptions options = f.options;
  options.baselines = !f.no_baselines;
  eval::ParseProtocol(f.protocol, &options.protocol);  // values checked by CLI11
  options.prediction = PredictionOptionsFrom(f.prediction);
  std::vector<model::Ensemble> models;
  PredictionFlags prediction = f.prediction;
  if (!f.fit_scale_dir.empty()) {
    std::filesystem::create_directories(f.fit_scale_dir);  // before the predictions, so a bad folder fails early
    prediction.no_variance_scale = true;                   // fitted on the variance as the model predicts it
    std::set<std::string> names;
    for (const std::string& p : f.models) names.insert(std::filesystem::path(p).filename().string());
    if (names.size() != f.models.size()) {
      throw Error(ErrorKind::kUsage, "--fit-variance-scale",
                  "two model files have one name: their scaled copies would collide");
    }
  }
  for (const std::string& p : f.models) models.push_back(LoadPredictionModel(p, prediction));
  SetUnit(f, models, &options);
  const io::ClipList list = io::LoadClipList(f.clips);
  const io::LoadedClips loaded = io::LoadClips(list, DataRootFrom(f.prediction.data), io::MissingClips::kSkip);
  if (!f.fit_scale_dir.empty() && loaded.clips.size() < 2) {  // checked before the predictions
    throw Error(ErrorKind::kUsage, "--fit-variance-scale",
                "needs at least 2 clips present to score the fit leaving one out");
  }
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
  std::vector<std::vector<std::vector<eval::CaseResult>>> cases;
  const eval::Table table = eval::RunTable(
      models, clips, options, [](const std::string& line) { spdlog::info("{}", line); },
      f.fit_scale_dir.empty() ? nullptr : &cases);
  std::cout << eval::FormatMarkdown(table, f.calibration);
  if (!f.fit_scale_dir.empty()) WriteScales(f, models, table, clips, std::move(cases));
  std::filesystem::create_directories(f.out_dir);
  AtomicOutputs outputs;  // both or neither
  outputs.Add(f.out_dir + "/table.csv", eval::FormatCsv(table));
  outputs.Add(f.out_dir + "/table.json", eval::TableToJson(table).dump(1) + "\n");
  outputs.Commit();
  spdlog::info("wrote {0}/table.csv and {0}/table.json", f.out_dir);
  return kExitOk;
}

}  // namespace

Subcommand AddTable(CLI::App* app) {
  auto f = std::make_shared<TableFlags>();
  CLI::App* table = app->add_subcommand(
      "table", "The paper's prediction table over models and clips (Markdown; table.csv, table.json)");
  table->add_option("--models", f->models, "model files (a model or an ensemble each), comma-separated")
      ->required()
      ->delimiter(',')
      ->check(CLI::ExistingFile);
  table->add_option("--clips", f->clips, "test clip list (JSON)")->required()->check(CLI::ExistingFile);
  table
      ->add_option("--protocol", f->protocol,
                   "long: 25/40 (run 13/20) from --start; short: 10/20 from --count random starts")
      ->check(CLI::IsMember({"long", "short"}))
      ->capture_default_str();
  table->add_option("-o,--output", f->out_dir, "folder for table.csv and table.json")->capture_default_str();
  table->add_option("--start", f->options.start, "long protocol: first given frame")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  table->add_option("--count", f->options.short_count, "short protocol: random starts per clip")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  table->add_option("--seed", f->options.seed, "short protocol: seed of the start frames")->capture_default_str();
  table->add_option("--given", f->options.given, "frames given (0: the protocol's)")->check(CLI::Range(0, 100000));
  table->add_option("--predict", f->options.predict, "frames predicted (0: the protocol's)")
      ->check(CLI::Range(0, 100000));
  table
      ->add_option("--unit", f->unit,
                   "the normalisation every column is computed in: N (the N-th of --models) or a model file; "
                   "default the first model's")
      ->check(CLI::ExistingFile | CLI::PositiveNumber);
  table->add_option("--jobs", f->options.jobs, "cases predicted at once, one thread each (jobs x threads <= cores)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  table->add_flag("--no-baselines", f->no_baselines,
                  "leave out the mean-pose, given-mean and nearest-neighbour columns");
  table->add_flag("--calibration", f->calibration,
                  "print the calibration table too (within 2 sd, NLPD; always in table.json/csv)");
  table
      ->add_option("--fit-variance-scale", f->fit_scale_dir,
                   "fit each model's per-feature variance scale on these clips (maximum likelihood; scored leaving "
                   "one clip out) and write the scaled model files and variance_scale.json to this folder")
      ->check(!CLI::ExistingFile);
  AddPredictionFlags(table, &f->prediction);
  return {table, [f] { return RunTable(*f); }};
}

}  // namespace mfgp::apps
