#include "model/train.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/iteration_callback.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "core/error.h"
#include "model/objective.h"

namespace mfgp::model {

namespace {

using Clock = std::chrono::steady_clock;

class Callback : public ceres::IterationCallback {
 public:
  Callback(const TrainCallbacks& callbacks, const TrainOptions& options, ProgressReport base, Clock::time_point start)
      : callbacks_(callbacks), options_(options), base_(base), start_(start) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    ProgressReport r = base_;
    r.iteration = s.iteration;
    r.objective = s.cost;
    r.gradient_norm = s.gradient_max_norm;
    r.seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    if (callbacks_.progress && s.iteration % options_.progress_every == 0) callbacks_.progress(r);
    if (callbacks_.should_stop && callbacks_.should_stop()) {
      interrupted_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool interrupted() const { return interrupted_; }

 private:
  const TrainCallbacks& callbacks_;
  const TrainOptions& options_;
  ProgressReport base_;
  Clock::time_point start_;
  bool interrupted_ = false;
};

}  // namespace

TrainResult Train(const ModelConfig& config, const TrainingData& data, const std::vector<std::string>& feature_names,
                  const TrainOptions& options, const TrainCallbacks& callbacks) {
  ValidateConfig(config);
  ValidateTrainOptions(options);
  const auto start = Clock::now();
  TrainResult result;
  bool have_best = false;
  for (int r = 0; r < options.restarts; ++r) {
    const unsigned seed = options.seed + static_cast<unsigned>(r);
    Model model = InitialModel(config, data, feature_names, seed);
    auto* objective = new MfgpObjective(model);  // owned by the problem below
    ceres::GradientProblem problem(objective);
    Eigen::VectorXd p = objective->layout().Pack(model);
    double initial = 0.0;
    try {
      initial = objective->Evaluate(p, nullptr, nullptr);
    } catch (const Error& e) {
      throw Error(ErrorKind::kNumeric, "restart " + std::to_string(r + 1),
                  std::string("objective cannot be evaluated at the initial point: ") + e.what());
    }
    ceres::GradientProblemSolver::Options solver;
    solver.line_search_direction_type = ceres::LBFGS;
    solver.max_num_iterations = options.max_iterations;
    solver.function_tolerance = options.function_tolerance;
    solver.gradient_tolerance = options.gradient_tolerance;
    solver.parameter_tolerance = options.parameter_tolerance;
    solver.logging_type = ceres::SILENT;
    ProgressReport base;
    base.restart = r;
    base.restarts = options.restarts;
    Callback callback(callbacks, options, base, start);
    solver.callbacks.push_back(&callback);
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(solver, problem, p.data(), &summary);

    TrainSummary s;
    s.seed = seed;
    s.iterations = static_cast<int>(summary.iterations.size()) - 1;
    s.evaluations = objective->evaluations();
    s.initial_objective = initial;
    s.final_objective = summary.final_cost;
    s.interrupted = callback.interrupted();
    s.converged = summary.termination_type == ceres::CONVERGENCE;
    s.termination =
        s.interrupted ? "interrupted (Ctrl-C)"
                      : ceres::TerminationTypeToString(summary.termination_type) + std::string(": ") + summary.message;
    s.jitter_events = objective->jitter().events;
    s.max_jitter = objective->jitter().max_relative_jitter;
    s.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (summary.termination_type == ceres::FAILURE && !std::isfinite(summary.final_cost)) {
      throw Error(ErrorKind::kNumeric, "restart " + std::to_string(r + 1),
                  "training failed: " + summary.message + " (last evaluation: " + objective->last_error() + ")");
    }
    objective->layout().Unpack(p, &model);
    result.restarts.push_back(s);
    if (!have_best || s.final_objective < result.model.summary.final_objective) {
      model.summary = s;
      result.model = std::move(model);
      result.model.summary.best_restart = r;
      have_best = true;
    }
    if (s.interrupted) break;
  }
  result.model.summary.restarts = static_cast<int>(result.restarts.size());
  result.model.summary.interrupted = result.restarts.back().interrupted;
  result.model.summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace mfgp::model
