#include "eval/experiment.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>

#include "core/error.h"
#include "core/parallel.h"

namespace mfgp::eval {

namespace {

nlohmann::ordered_json JitterJson(const model::JitterLog& j) {
  return {{"events", j.events}, {"max_relative", j.max_relative_jitter}};
}

// What inference and extrapolation did for one case (table.json, "details").
nlohmann::ordered_json CaseDetails(const CaseSpec& c, const CaseResult& r) {
  const InferenceSummary& i = r.inferred.summary;
  const ExtrapolationSummary& e = r.extrapolation;
  nlohmann::ordered_json j;
  j["start"] = c.start;
  j["given"] = c.given;
  j["predict"] = c.predict;
  j["rms"] = r.rms;
  j["members"] = r.members;  // the inference and extrapolation below are the first member's
  j["inference"] = {
      {"starts", i.starts},           {"best_start", i.best_start},       {"iterations", i.iterations},
      {"evaluations", i.evaluations}, {"objective", i.objective},         {"termination", i.termination},
      {"likelihood", i.likelihood},   {"failed_starts", i.failed_starts}, {"jitter", JitterJson(i.jitter)}};
  j["extrapolation"] = {{"content", e.content},     {"conditioned", e.conditioned}, {"iterations", e.iterations},
                        {"objective", e.objective}, {"termination", e.termination}, {"jitter", JitterJson(e.jitter)}};
  if (e.effective_samples > 0) j["extrapolation"]["effective_samples"] = e.effective_samples;
  if (r.latent_distance.size() > 0) {
    j["latent_distance_first"] = r.latent_distance[0];
    j["latent_distance_last"] = r.latent_distance[r.latent_distance.size() - 1];
  }
  j["frame_rms_first"] = r.frame_rms[0];
  j["frame_rms_last"] = r.frame_rms[r.frame_rms.size() - 1];
  return j;
}

}  // namespace

std::vector<std::string> ColumnNames(const std::vector<model::Ensemble>& models) {
  std::vector<std::string> names;
  for (const model::Ensemble& e : models) {
    const model::Model& m = e.best();
    std::string name = m.config.name;
    const model::ApproximationConfig& a = m.config.approximation;
    std::vector<std::string> marks;
    if (a.sparse()) marks.push_back(std::string(model::ApproximationName(a.type)) + " M=" + std::to_string(a.inducing));
    if (e.size() > 1) marks.push_back(std::to_string(e.size()) + " fits");
    if (!marks.empty()) name += " [" + marks[0] + (marks.size() > 1 ? ", " + marks[1] : "") + "]";
    std::string unique = name;
    for (int k = 2; std::find(names.begin(), names.end(), unique) != names.end(); ++k)
      unique = name + " #" + std::to_string(k);
    names.push_back(unique);
  }
  return names;
}

Table RunTable(const std::vector<model::Ensemble>& models, const std::vector<TestClip>& clips, const TableOptions& o,
               const std::function<void(const std::string&)>& progress,
               std::vector<std::vector<std::vector<CaseResult>>>* model_cases) {
  if (models.empty()) throw Error(ErrorKind::kUsage, "", "no models to evaluate");
  o.prediction.Validate();
  for (const model::Ensemble& e : models) {
    if (e.best().feature_names != models[0].best().feature_names) {
      throw Error(ErrorKind::kModel, e.best().config.name,
                  "uses another feature layout than " + models[0].best().config.name);
    }
  }
  const model::Normalisation& unit = o.unit ? *o.unit : models[0].best().data.normalisation;
  if (unit.mean.size() != models[0].best().data.num_dims() || unit.std.size() != unit.mean.size()) {
    throw Error(ErrorKind::kModel, o.unit_name, "the table's normalisation has another number of dimensions");
  }
  Table table;
  table.protocol = o.protocol;
  table.unit = "the normalisation of " + (o.unit ? o.unit_name : models[0].best().config.name);
  table.models = ColumnNames(models);
  const InferenceOptions& io = o.prediction.inference;
  const ExtrapolationOptions& eo = o.prediction.extrapolation;
  table.prediction = {{"condition", ConditioningName(eo.condition)},
                      {"gpdm_future", FutureContentName(eo.future)},
                      {"samples", eo.samples},
                      {"sample_seed", eo.seed},
                      {"sample_evidence", eo.evidence},
                      {"likelihood", io.likelihood ? FramesLikelihoodName(*io.likelihood) : "auto"},
                      {"starts", io.starts},
                      {"refine", io.refine},
                      {"screen_iterations", io.screen_iterations},
                      {"max_iterations", io.max_iterations}};
  // Each model column's fitted variance scale, if any (what it was fitted on).
  table.prediction["variance_scale"] = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < models.size(); ++k) {
    const model::VarianceScale& v = models[k].variance_scale;
    table.prediction["variance_scale"][table.models[k]] =
        v.present() ? nlohmann::ordered_json(v.fitted_on) : nlohmann::ordered_json(nullptr);
  }
  const std::vector<Method> baselines = {Method::kTrainingMean, Method::kGivenMean, Method::kNearestNeighbour};
  if (o.baselines) {
    for (Method b : baselines) table.baselines.push_back(MethodName(b));
  }
  // The columns (each model, then the baselines on the first model) and every clip's cases.
  struct Column {
    const model::Ensemble* model;
    Method method;
    std::string name;
  };
  std::vector<Column> columns;
  for (std::size_t k = 0; k < models.size(); ++k) columns.push_back({&models[k], Method::kModel, table.models[k]});
  if (o.baselines) {
    for (Method b : baselines) columns.push_back({&models[0], b, MethodName(b)});
  }
  std::vector<std::vector<CaseSpec>> cases(clips.size());
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const TestClip& clip = clips[i];
    if (clip.missing) continue;
    const int frames = static_cast<int>(clip.features.rows());
    try {
      if (o.protocol == Protocol::kLong) {
        cases[i].push_back(LongCase(clip.gait, frames, o.start, o.given, o.predict));
      } else {
        cases[i] =
            ShortCases(frames, o.short_count, o.seed, o.given > 0 ? o.given : 10, o.predict > 0 ? o.predict : 20);
      }
    } catch (const Error& e) {
      throw Error(e.kind(), clip.name, e.message());
    }
  }
  // One work item per (clip, column, case), run on o.jobs threads; results kept by index, so the
  // table does not depend on the number of jobs.
  struct Item {
    std::size_t clip, column, c;
  };
  std::vector<Item> items;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    for (std::size_t j = 0; j < columns.size(); ++j) {
      for (std::size_t c = 0; c < cases[i].size(); ++c) items.push_back({i, j, c});
    }
  }
  std::vector<CaseResult> results(items.size());
  std::vector<std::vector<int>> left(clips.size(), std::vector<int>(columns.size(), 0));
  for (const Item& it : items) ++left[it.clip][it.column];
  std::mutex progress_mutex;
  ParallelFor(static_cast<int>(items.size()), o.jobs, [&](int k) {
    const Item& it = items[static_cast<std::size_t>(k)];
    const Column& col = columns[it.column];
    results[static_cast<std::size_t>(k)] =
        RunCase(*col.model, clips[it.clip].features, cases[it.clip][it.c], col.method, o.prediction, unit);
    const std::lock_guard<std::mutex> lock(progress_mutex);
    if (--left[it.clip][it.column] == 0 && progress) {
      progress(clips[it.clip].name + " / " + col.name + ": done");
    }
  });
  std::size_t k = 0;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    TableRow row;
    row.clip = clips[i].name;
    row.paper_key = clips[i].paper_key;
    row.missing = clips[i].missing;
    for (std::size_t j = 0; j < columns.size() && !row.missing; ++j) {
      Cell cell;
      std::vector<double> rms;
      double s = 0, sd = 0, cov = 0, nlpd = 0;
      FeatureGroups groups = FeatureGroups::Zero();
      for (std::size_t c = 0; c < cases[i].size(); ++c, ++k) {
        const CaseResult& r = results[k];
        rms.push_back(r.rms);
        s += r.rms;
        sd += r.rms_deg;
        groups.Add(r.groups);
        cov += r.calibration.coverage2;
        nlpd += r.calibration.nlpd;
        if (columns[j].method == Method::kModel) cell.details.push_back(CaseDetails(cases[i][c], r));
      }
      const double n = static_cast<double>(rms.size());
      cell.rms = s / n;
      cell.rms_deg = sd / n;
      groups.Scale(1.0 / n);
      cell.groups = groups;
      cell.coverage2 = cov / n;
      cell.nlpd = nlpd / n;
      if (o.protocol == Protocol::kShort && rms.size() > 1) {
        double v = 0;
        for (double x : rms) v += (x - cell.rms) * (x - cell.rms);
        cell.stderr_rms = std::sqrt(v / (n - 1)) / std::sqrt(n);  // standard error of the mean
      }
      row.cells[columns[j].name] = cell;
    }
    table.rows.push_back(row);
  }
  table.ComputeAverage();
  if (model_cases) {  // the results are no longer needed: moved, not copied
    model_cases->assign(models.size(), std::vector<std::vector<CaseResult>>(clips.size()));
    for (std::size_t j = 0; j < items.size(); ++j) {
      const Item& it = items[j];
      if (columns[it.column].method == Method::kModel) {
        (*model_cases)[it.column][it.clip].push_back(std::move(results[j]));
      }
    }
  }
  return table;
}

}  // namespace mfgp::eval
