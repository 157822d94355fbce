// Prediction tables in the paper's layout (rows = clips, columns = models, an average row) as
// Markdown, CSV and JSON, with the paper's published values beside ours where they exist
// ([WFH07] Tables 1 and 2).
#pragma once

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/feature_groups.h"

namespace mfgp::eval {

// The prediction protocols of [WFH07] sec. 4.1 (protocol.h has their lengths).
enum class Protocol { kLong, kShort };
const char* ProtocolName(Protocol p);  // "long", "short"
bool ParseProtocol(const std::string& text, Protocol* p);

struct Cell {
  double rms = std::numeric_limits<double>::quiet_NaN();
  double rms_deg = std::numeric_limits<double>::quiet_NaN();
  double stderr_rms = std::numeric_limits<double>::quiet_NaN();  // short protocol
  FeatureGroups groups;  // normalised RMS per feature group (protocol.h); NaN for another layout
  // Calibration of the predictive distribution (protocol.h): fraction of predicted values within
  // +- 2 sd, and the mean negative log predictive density; NaN where the column has no variance.
  double coverage2 = std::numeric_limits<double>::quiet_NaN();
  double nlpd = std::numeric_limits<double>::quiet_NaN();
  // Model columns: one entry per case with what inference and extrapolation did (table.json).
  nlohmann::ordered_json details = nlohmann::ordered_json::array();
  bool present() const { return rms == rms; }
};

struct TableRow {
  std::string clip;                   // display name, e.g. "07_04 (07_05)"
  std::string paper_key;              // the clip the paper names, e.g. "07_04"
  bool missing = false;               // listed but absent from the data folder
  std::map<std::string, Cell> cells;  // column -> values
};

struct Table {
  Protocol protocol = Protocol::kLong;
  // What the normalised figures of every column are in: "the normalisation of <model>" (the
  // first model's, or the one the user named; experiment.h).
  std::string unit;
  std::vector<std::string> models;     // model columns (experiment.h, ColumnNames)
  std::vector<std::string> baselines;  // baseline columns
  std::vector<TableRow> rows;
  std::map<std::string, Cell> average;  // over the rows present
  // The prediction options the model columns were made with (RunTable: --gpdm-future, samples,
  // their seed and evidence weight, conditioning, inference), so a cited table says how it was
  // made; null when not set.
  nlohmann::ordered_json prediction;

  void ComputeAverage();
};

// The paper's value for (protocol, clip, model column), if it published one. The column's paper
// model is its config name without a " [...]" or " #k" suffix (ColumnName) or a "-sparse" ending:
// a sparse model stands beside the paper's value of the exact model it approximates.
bool PaperValue(Protocol protocol, const std::string& clip, const std::string& column, double* rms, double* stderr_rms);
std::string PaperModelKey(const std::string& column);

// With `calibration`, a third section gives each column's coverage and NLPD.
std::string FormatMarkdown(const Table& table, bool calibration = false);
std::string FormatCsv(const Table& table);
nlohmann::ordered_json TableToJson(const Table& table);

}  // namespace mfgp::eval
