// MAP learning of a multifactor GP model [WFH07 sec. 3]: L-BFGS (ceres::GradientProblemSolver) on
// the negative log posterior (objective.h), from one or more seeded starts; the best is kept.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/collective.h"
#include "model/config.h"
#include "model/model.h"

namespace mfgp::model {

struct ProgressReport {
  int restart = 0;  // 0-based
  int restarts = 1;
  int iteration = 0;
  double objective = 0.0;
  double gradient_norm = 0.0;
  double seconds = 0.0;  // since the start of training
};

// With options.jobs > 1 several restarts run at once; the callbacks are then called from their
// threads, one call at a time (Train serialises them).
struct TrainCallbacks {
  std::function<void(const ProgressReport&)> progress;  // every options.progress_every iterations
  std::function<bool()> should_stop;                    // polled every iteration (Ctrl-C); stops at the current iterate
};

struct TrainResult {
  Model model;                         // the best restart (members[0])
  std::vector<Model> members;          // the options.ensemble best restarts, lowest final objective first
  std::vector<TrainSummary> restarts;  // every restart run, in seed order
};

// Validates the configuration and options (model/config.h; Error(kConfig) naming the key) and
// trains: restart r starts from InitialModel(seed + r); restarts are independent, so the result does
// not depend on options.jobs. A Ctrl-C (should_stop) ends the running restarts at their iterates
// and starts no more; each kept model's summary says whether it was interrupted. Error(kNumeric) when the objective is
// not finite at the start; Error(kConfig) for labels the data lacks.
// With a collective of several ranks (shared_training.h; sparse models only) this is the root's
// side: restarts run one at a time, every evaluation is shared by the ranks, each evaluating its
// own clips' frames; the other ranks run ServeTraining meanwhile. `data` is every clip's (the
// other ranks may hold only their own clips' rows). The result equals the one-process result to
// the last bit (split-independent sums, core/split_sum.h).
TrainResult Train(const ModelConfig& config, const TrainingData& data, const std::vector<std::string>& feature_names,
                  const TrainOptions& options, const TrainCallbacks& callbacks, Collective* collective = nullptr);

}  // namespace mfgp::model
