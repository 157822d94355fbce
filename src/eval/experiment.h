// The paper's prediction experiments over a set of models and test clips (Tables 1 and 2).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "eval/protocol.h"
#include "eval/table.h"
#include "model/ensemble.h"
#include "model/model.h"

namespace mfgp::eval {

struct TestClip {
  std::string name;       // display name
  std::string paper_key;  // the clip the paper names
  std::string gait;       // "run" selects the running lengths of the long protocol
  bool missing = false;
  MatrixXd features;  // raw 89-D features (frames x D)
};

struct TableOptions {
  Protocol protocol = Protocol::kLong;
  int start = 0;               // long protocol: first given frame
  int short_count = 24;        // short protocol: random starts per clip
  unsigned seed = 1;           // short protocol: seed of the start frames
  int given = 0, predict = 0;  // 0: the protocol's own lengths
  bool baselines = true;
  int jobs = 1;  // cases predicted at once, one thread each (the table does not depend on it)
  PredictionOptions prediction;
  // The normalisation every column's figures are computed in, and its name for the table's
  // header; unset: the first model's.
  std::optional<model::Normalisation> unit;
  std::string unit_name;
};

// Runs every model (an ensemble predicts the mixture of its members) and the baselines (on the
// first model's training set) on every present clip, every column in one normalisation
// (TableOptions::unit). Error(kModel) when the models' feature layouts differ from each other.
// `progress` receives one line per finished (clip, column), from the thread that finished it, one
// call at a time.
// Table columns: each model's config name, with " [vfe M=200]" for a sparse model, " [4 fits]" for
// an ensemble of 4 (" [vfe M=200, 4 fits]" for both) and " #2", " #3" for a name already taken
// (two models of one configuration stay two columns).
std::vector<std::string> ColumnNames(const std::vector<model::Ensemble>& models);

// With `model_cases`, it also receives every model column's case results, [model][clip][case]
// (an empty list for a missing clip), for fitting a variance scale (variance_scale.h).
Table RunTable(const std::vector<model::Ensemble>& models, const std::vector<TestClip>& clips,
               const TableOptions& options, const std::function<void(const std::string&)>& progress,
               std::vector<std::vector<std::vector<CaseResult>>>* model_cases = nullptr);

}  // namespace mfgp::eval
