#include "eval/table.h"

#include <cmath>
#include <cstdio>

#include "core/text.h"

namespace mfgp::eval {

using nlohmann::ordered_json;

namespace {

const char* const kPaperModels[] = {"gpdm", "gpdm-style", "bgpdm", "bgpdm-style", "cdm-style"};

struct PaperRow {
  const char* clip;
  double values[5];  // NaN where not published
};

constexpr double kNa = std::numeric_limits<double>::quiet_NaN();

// [WFH07] Table 1 (long prediction, RMS).
const PaperRow kTable1[] = {{"07_02", {1.56, 0.91, 1.75, 0.76, 0.38}}, {"08_04", {1.18, 0.48, 1.30, 0.97, 0.47}},
                            {"08_05", {1.91, 0.56, 1.29, 0.57, 1.77}}, {"08_11", {2.42, 1.06, 1.52, 1.36, 0.80}},
                            {"07_04", {1.10, 1.10, 1.17, 1.32, 0.72}}, {"07_12", {1.45, 1.06, 1.39, 0.78, 0.57}},
                            {"37_01", {1.04, 0.75, 0.98, 0.91, 0.35}}, {"16_35", {1.41, 0.53, 0.55, 0.40, 0.39}},
                            {"09_07", {1.34, 0.49, 0.87, 0.67, 0.57}}, {"avg", {1.49, 0.77, 1.20, 0.86, 0.67}}};
// [WFH07] Table 2 (short prediction, mean and standard error over 24 starts).
const PaperRow kTable2[] = {{"07_04", {kNa, kNa, 1.21, 0.92, 1.12}},
                            {"07_12", {kNa, kNa, 1.48, 0.88, 1.14}},
                            {"37_01", {kNa, kNa, 1.00, 0.70, 0.85}}};
const PaperRow kTable2Se[] = {{"07_04", {kNa, kNa, 0.035, 0.030, 0.048}},
                              {"07_12", {kNa, kNa, 0.033, 0.037, 0.050}},
                              {"37_01", {kNa, kNa, 0.026, 0.013, 0.019}}};

std::string Num(double v, int decimals = 2) {
  if (!(v == v)) return "";
  return StringPrintf("%.*f", decimals, v);
}

}  // namespace

const char* ProtocolName(Protocol p) { return p == Protocol::kLong ? "long" : "short"; }

bool ParseProtocol(const std::string& text, Protocol* p) {
  if (text == "long") {
    *p = Protocol::kLong;
  } else if (text == "short") {
    *p = Protocol::kShort;
  } else {
    return false;
  }
  return true;
}

std::string PaperModelKey(const std::string& column) {
  std::string key = column.substr(0, std::min(column.find(" ["), column.find(" #")));
  const std::string sparse = "-sparse";
  if (key.size() > sparse.size() && key.compare(key.size() - sparse.size(), sparse.size(), sparse) == 0) {
    key.resize(key.size() - sparse.size());
  }
  return key;
}

bool PaperValue(Protocol protocol, const std::string& clip, const std::string& column, double* rms,
                double* stderr_rms) {
  const std::string model = PaperModelKey(column);
  int m = -1;
  for (int k = 0; k < 5; ++k) {
    if (model == kPaperModels[k]) m = k;
  }
  if (m < 0) return false;
  if (protocol == Protocol::kLong) {
    for (const PaperRow& r : kTable1) {
      if (clip == r.clip) {
        *rms = r.values[m];
        *stderr_rms = kNa;
        return true;
      }
    }
  } else {
    for (std::size_t i = 0; i < 3; ++i) {
      if (clip == kTable2[i].clip && kTable2[i].values[m] == kTable2[i].values[m]) {
        *rms = kTable2[i].values[m];
        *stderr_rms = kTable2Se[i].values[m];
        return true;
      }
    }
  }
  return false;
}

void Table::ComputeAverage() {
  average.clear();
  std::vector<std::string> columns = models;
  columns.insert(columns.end(), baselines.begin(), baselines.end());
  for (const std::string& col : columns) {
    double sum = 0, sum_deg = 0, sum_cov = 0, sum_nlpd = 0;
    FeatureGroups groups = FeatureGroups::Zero();
    int n = 0;
    for (const TableRow& r : rows) {
      const auto it = r.cells.find(col);
      if (r.missing || it == r.cells.end() || !it->second.present()) continue;
      sum += it->second.rms;
      sum_deg += it->second.rms_deg;
      groups.Add(it->second.groups);
      sum_cov += it->second.coverage2;
      sum_nlpd += it->second.nlpd;
      ++n;
    }
    if (n > 0) {
      Cell c;
      c.rms = sum / n;
      c.rms_deg = sum_deg / n;
      groups.Scale(1.0 / n);
      c.groups = groups;
      c.coverage2 = sum_cov / n;
      c.nlpd = sum_nlpd / n;
      average[col] = c;
    }
  }
}

std::string FormatMarkdown(const Table& t, bool calibration) {
  std::vector<std::string> columns = t.models;
  columns.insert(columns.end(), t.baselines.begin(), t.baselines.end());
  const std::string unit = t.unit.empty() ? std::string("normalised feature units") : t.unit;
  std::string out = "RMS in " + unit + " (" + std::string(ProtocolName(t.protocol)) +
                    " prediction); the paper's value in parentheses\n\n| clip |";
  std::string sep = "| --- |";
  for (const std::string& c : columns) {
    out += " " + c + " |";
    sep += " ---: |";
  }
  out += "\n" + sep + "\n";
  // The paper's average is shown only beside the paper's own clips: a table of other clips (the
  // validation clips) has no paper value on any row, and none on its average either.
  bool paper_rows = false;
  for (const TableRow& r : t.rows) {
    double p, ps;
    for (const std::string& c : columns) paper_rows = paper_rows || PaperValue(t.protocol, r.paper_key, c, &p, &ps);
  }
  auto cell_text = [&](const TableRow* row, const std::string& col, const Cell* cell) {
    std::string s;
    if (cell != nullptr && cell->present()) {
      s = Num(cell->rms);
      if (cell->stderr_rms == cell->stderr_rms) s += " ± " + Num(cell->stderr_rms, 3);
    }
    double paper, paper_se;
    const std::string key = row ? row->paper_key : "avg";
    if ((row != nullptr || paper_rows) && PaperValue(t.protocol, key, col, &paper, &paper_se) && paper == paper) {
      s += (s.empty() ? "— (" : " (") + Num(paper) + (paper_se == paper_se ? " ± " + Num(paper_se, 3) : "") + ")";
    }
    return s;
  };
  for (const TableRow& r : t.rows) {
    out += "| " + r.clip + (r.missing ? " (missing)" : "") + " |";
    for (const std::string& c : columns) {
      const auto it = r.cells.find(c);
      out += " " + cell_text(&r, c, it == r.cells.end() ? nullptr : &it->second) + " |";
    }
    out += "\n";
  }
  out += "| average |";
  for (const std::string& c : columns) {
    const auto it = t.average.find(c);
    const Cell* cell = it == t.average.end() ? nullptr : &it->second;
    out += " " +
           (t.protocol == Protocol::kLong ? cell_text(nullptr, c, cell) : (cell ? Num(cell->rms) : std::string())) +
           " |";
  }
  out += "\n\nJoint-angle RMS, degrees (43 angles)\n\n| clip |";
  for (const std::string& c : columns) out += " " + c + " |";
  out += "\n" + sep + "\n";
  for (const TableRow& r : t.rows) {
    out += "| " + r.clip + (r.missing ? " (missing)" : "") + " |";
    for (const std::string& c : columns) {
      const auto it = r.cells.find(c);
      out += " " + (it == r.cells.end() ? std::string() : Num(it->second.rms_deg, 1)) + " |";
    }
    out += "\n";
  }
  out += "| average |";
  for (const std::string& c : columns) {
    const auto it = t.average.find(c);
    out += " " + (it == t.average.end() ? std::string() : Num(it->second.rms_deg, 1)) + " |";
  }
  out += "\n";
  // The averages split by feature group (89-D layout only), in the table's unit.
  bool groups = false;
  for (const auto& [c, cell] : t.average) groups = groups || cell.groups.present();
  if (groups) {
    out += "\nAverage by feature group (" + unit + ")\n\n| features |";
    for (const std::string& c : columns) out += " " + c + " |";
    out += "\n" + sep + "\n";
    const std::pair<const char*, double FeatureGroups::*> rows[] = {
        {"43 angles", &FeatureGroups::angles},
        {"43 angle velocities", &FeatureGroups::angle_velocities},
        {"3 root velocities", &FeatureGroups::root_velocity}};
    for (const auto& [label, member] : rows) {
      out += std::string("| ") + label + " |";
      for (const std::string& c : columns) {
        const auto it = t.average.find(c);
        const double v = it == t.average.end() ? std::nan("") : it->second.groups.*member;
        out += " " + (v == v ? Num(v) : std::string()) + " |";
      }
      out += "\n";
    }
  }
  if (!calibration) return out;
  out +=
      "\nCalibration: fraction of predicted values within +-2 predictive sd (ideal 0.95) / mean negative log "
      "predictive density (" +
      unit + "; lower is better)\n\n| clip |";
  for (const std::string& c : columns) out += " " + c + " |";
  out += "\n" + sep + "\n";
  auto calib = [](const Cell& cell) {
    return cell.coverage2 == cell.coverage2 ? Num(cell.coverage2) + " / " + Num(cell.nlpd) : std::string();
  };
  for (const TableRow& r : t.rows) {
    out += "| " + r.clip + (r.missing ? " (missing)" : "") + " |";
    for (const std::string& c : columns) {
      const auto it = r.cells.find(c);
      out += " " + (it == r.cells.end() ? std::string() : calib(it->second)) + " |";
    }
    out += "\n";
  }
  out += "| average |";
  for (const std::string& c : columns) {
    const auto it = t.average.find(c);
    out += " " + (it == t.average.end() ? std::string() : calib(it->second)) + " |";
  }
  return out + "\n";
}

std::string FormatCsv(const Table& t) {
  std::vector<std::string> columns = t.models;
  columns.insert(columns.end(), t.baselines.begin(), t.baselines.end());
  std::string out = "protocol,clip,missing,column,rms,rms_deg,stderr,coverage2,nlpd,paper_rms,paper_stderr\n";
  for (const TableRow& r : t.rows) {
    for (const std::string& c : columns) {
      const auto it = r.cells.find(c);
      const Cell cell = it == r.cells.end() ? Cell() : it->second;
      double paper = kNa, paper_se = kNa;
      PaperValue(t.protocol, r.paper_key, c, &paper, &paper_se);
      out += StringPrintf("%s,%s,%d,%s,%s,%s,%s,%s,%s,%s,%s\n", ProtocolName(t.protocol), r.clip.c_str(),
                          r.missing ? 1 : 0, c.c_str(), Num(cell.rms, 6).c_str(), Num(cell.rms_deg, 6).c_str(),
                          Num(cell.stderr_rms, 6).c_str(), Num(cell.coverage2, 6).c_str(), Num(cell.nlpd, 6).c_str(),
                          Num(paper, 3).c_str(), Num(paper_se, 3).c_str());
    }
  }
  return out;
}

namespace {

ordered_json JsonNumber(double v) { return v == v ? ordered_json(v) : ordered_json(); }  // NaN: null

ordered_json GroupsJson(const FeatureGroups& g) {
  return {{"angles", JsonNumber(g.angles)},
          {"angle_velocities", JsonNumber(g.angle_velocities)},
          {"root_velocity", JsonNumber(g.root_velocity)}};
}

}  // namespace

ordered_json TableToJson(const Table& t) {
  const auto num = JsonNumber;
  ordered_json j;
  j["protocol"] = ProtocolName(t.protocol);
  j["unit"] = t.unit;
  j["models"] = t.models;
  j["baselines"] = t.baselines;
  if (!t.prediction.is_null()) j["prediction"] = t.prediction;
  std::vector<std::string> columns = t.models;
  columns.insert(columns.end(), t.baselines.begin(), t.baselines.end());
  ordered_json rows = ordered_json::array();
  for (const TableRow& r : t.rows) {
    ordered_json row;
    row["clip"] = r.clip;
    row["paper_clip"] = r.paper_key;
    row["missing"] = r.missing;
    ordered_json rms = ordered_json::object(), deg = ordered_json::object(), se = ordered_json::object(),
                 paper = ordered_json::object(), calibration = ordered_json::object(), details = ordered_json::object(),
                 groups = ordered_json::object();
    for (const std::string& c : columns) {
      const auto it = r.cells.find(c);
      if (it == r.cells.end()) continue;
      rms[c] = num(it->second.rms);
      deg[c] = num(it->second.rms_deg);
      if (t.protocol == Protocol::kShort) se[c] = num(it->second.stderr_rms);
      calibration[c] = {{"coverage2", num(it->second.coverage2)}, {"nlpd", num(it->second.nlpd)}};
      groups[c] = GroupsJson(it->second.groups);
      if (!it->second.details.empty()) details[c] = it->second.details;
      double p, ps;
      if (PaperValue(t.protocol, r.paper_key, c, &p, &ps)) paper[c] = num(p);
    }
    row["rms"] = rms;
    row["rms_deg"] = deg;
    row["stderr"] = se;
    row["paper_rms"] = paper;
    row["calibration"] = calibration;
    row["rms_groups"] = groups;
    row["details"] = details;
    rows.push_back(row);
  }
  j["rows"] = rows;
  ordered_json avg = ordered_json::object(), avg_deg = ordered_json::object(), avg_cal = ordered_json::object(),
               avg_groups = ordered_json::object();
  for (const auto& [c, cell] : t.average) {
    avg[c] = num(cell.rms);
    avg_deg[c] = num(cell.rms_deg);
    avg_cal[c] = {{"coverage2", num(cell.coverage2)}, {"nlpd", num(cell.nlpd)}};
    avg_groups[c] = GroupsJson(cell.groups);
  }
  j["average"] = avg;
  j["average_deg"] = avg_deg;
  j["average_calibration"] = avg_cal;
  j["average_groups"] = avg_groups;
  return j;
}

}  // namespace mfgp::eval
