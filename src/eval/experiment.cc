#include "eval/experiment.h"

#include <cmath>

#include "core/error.h"

namespace mfgp::eval {

Table RunTable(const std::vector<model::Model>& models, const std::vector<TestClip>& clips, const TableOptions& o,
               const std::function<void(const std::string&)>& progress) {
  if (models.empty()) throw Error(ErrorKind::kUsage, "", "no models to evaluate");
  if (o.protocol != "long" && o.protocol != "short") {
    throw Error(ErrorKind::kUsage, "", "protocol must be 'long' or 'short', got '" + o.protocol + "'");
  }
  for (const model::Model& m : models) {
    if (m.feature_names != models[0].feature_names) {
      throw Error(ErrorKind::kModel, m.config.name, "uses another feature layout than " + models[0].config.name);
    }
  }
  Table table;
  table.protocol = o.protocol;
  for (const model::Model& m : models) table.models.push_back(m.config.name);
  const std::vector<Method> baselines = {Method::kTrainingMean, Method::kGivenMean, Method::kNearestNeighbour};
  if (o.baselines) {
    for (Method b : baselines) table.baselines.push_back(MethodName(b));
  }
  for (const TestClip& clip : clips) {
    TableRow row;
    row.clip = clip.name;
    row.paper_key = clip.paper_key;
    row.missing = clip.missing;
    if (clip.missing) {
      table.rows.push_back(row);
      continue;
    }
    const int frames = static_cast<int>(clip.features.rows());
    std::vector<CaseSpec> cases;
    try {
    if (o.protocol == "long") {
      cases.push_back(LongCase(clip.gait, frames, o.start, o.given, o.predict));
    } else {
      cases = ShortCases(frames, o.short_count, o.seed, o.given > 0 ? o.given : 10, o.predict > 0 ? o.predict : 20);
    }
    } catch (const Error& e) {
      throw Error(e.kind(), clip.name, e.message());
    }
    auto run_column = [&](const model::Model& m, Method method, const std::string& column) {
      const MatrixXd y = m.data.normalisation.Apply(clip.features);
      std::vector<double> rms, deg;
      for (const CaseSpec& c : cases) {
        const CaseResult r = RunCase(m, y, c, method, o.inference);
        rms.push_back(r.rms);
        deg.push_back(r.rms_deg);
      }
      Cell cell;
      double s = 0, sd = 0;
      for (std::size_t i = 0; i < rms.size(); ++i) {
        s += rms[i];
        sd += deg[i];
      }
      const double n = static_cast<double>(rms.size());
      cell.rms = s / n;
      cell.rms_deg = sd / n;
      if (o.protocol == "short" && rms.size() > 1) {
        double v = 0;
        for (double x : rms) v += (x - cell.rms) * (x - cell.rms);
        cell.stderr_rms = std::sqrt(v / (n - 1)) / std::sqrt(n);  // standard error of the mean
      }
      row.cells[column] = cell;
      if (progress) progress(clip.name + " / " + column + ": RMS " + std::to_string(cell.rms));
    };
    for (const model::Model& m : models) run_column(m, Method::kModel, m.config.name);
    if (o.baselines) {
      for (Method b : baselines) run_column(models[0], b, MethodName(b));
    }
    table.rows.push_back(row);
  }
  table.ComputeAverage();
  return table;
}

}  // namespace mfgp::eval
