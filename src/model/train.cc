#include "model/train.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <ceres/iteration_callback.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "core/error.h"
#include "model/init.h"
#include "model/objective.h"
#include "model/shared_training.h"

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

namespace {

struct RestartOutcome {
  TrainSummary summary;
  Model model;
  bool ran = false;
  std::exception_ptr error;
};

// One restart from InitialModel(seed); callbacks go through `serial`.
void RunRestart(const ModelConfig& config, const TrainingData& data, const std::vector<std::string>& feature_names,
                const TrainOptions& options, const TrainCallbacks& callbacks, int r, Clock::time_point start,
                const ObjectiveShare* share, RestartOutcome* out) {
  const unsigned seed = options.seed + static_cast<unsigned>(r);
  Model model = InitialModel(config, data, feature_names, seed);
  if (share != nullptr) {  // the other ranks start from the same model
    AnnounceRestart(share->collective, r);
    ShareModelState(share->collective, &model);
  }
  auto* objective = new MfgpObjective(model, share);  // owned by the problem below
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

  TrainSummary& s = out->summary;
  s.seed = seed;
  s.iterations = static_cast<int>(summary.iterations.size()) - 1;
  s.evaluations = objective->evaluations();
  s.initial_objective = initial;
  s.final_objective = summary.final_cost;
  s.interrupted = callback.interrupted();
  s.converged = summary.termination_type == ceres::CONVERGENCE;
  s.termination = s.interrupted
                      ? "interrupted (Ctrl-C)"
                      : ceres::TerminationTypeToString(summary.termination_type) + std::string(": ") + summary.message;
  s.jitter_events = objective->jitter().events;
  s.max_jitter = objective->jitter().max_relative_jitter;
  s.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (summary.termination_type == ceres::FAILURE && !std::isfinite(summary.final_cost)) {
    throw Error(ErrorKind::kNumeric, "restart " + std::to_string(r + 1),
                "training failed: " + summary.message + " (last evaluation: " + objective->last_error() + ")");
  }
  objective->layout().Unpack(p, &model);
  s.best_restart = r;  // a kept model's summary names the restart it came from
  model.summary = s;
  out->model = std::move(model);
}

}  // namespace

TrainResult Train(const ModelConfig& config, const TrainingData& data, const std::vector<std::string>& feature_names,
                  const TrainOptions& options, const TrainCallbacks& callbacks, Collective* collective) {
  if (collective != nullptr && collective->ranks() < 2) collective = nullptr;  // one rank: the one-process path
  ValidateConfig(config);
  ValidateTrainOptions(options);
  // This rank's clips, after the checks every rank makes alike (more ranks than clips is refused).
  const ObjectiveShare share = collective != nullptr ? PlanShare(config, data, options, collective) : ObjectiveShare{};
  // The other ranks stop when the root does, however it ends.
  struct Done {
    Collective* collective;
    ~Done() {
      if (collective != nullptr) AnnounceDone(collective);
    }
  } done{collective};
  const auto start = Clock::now();
  // The callbacks, one call at a time whatever the number of jobs.
  std::mutex callback_mutex;
  TrainCallbacks serial;
  if (callbacks.progress) {
    serial.progress = [&](const ProgressReport& r) {
      const std::lock_guard<std::mutex> lock(callback_mutex);
      callbacks.progress(r);
    };
  }
  std::atomic<bool> stopped{false};
  serial.should_stop = [&] {
    if (stopped.load()) return true;
    if (!callbacks.should_stop) return false;
    const std::lock_guard<std::mutex> lock(callback_mutex);
    const bool stop = callbacks.should_stop();
    if (stop) stopped = true;
    return stop;
  };
  std::vector<RestartOutcome> outcomes(static_cast<std::size_t>(options.restarts));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int r = next++; r < options.restarts; r = next++) {
      if (stopped.load()) return;  // Ctrl-C: no further restarts
      RestartOutcome& o = outcomes[static_cast<std::size_t>(r)];
      try {
        RunRestart(config, data, feature_names, options, serial, r, start, collective != nullptr ? &share : nullptr,
                   &o);
        if (o.summary.interrupted) stopped = true;
      } catch (...) {
        o.error = std::current_exception();
        stopped = true;  // the others stop at their next iteration
      }
      o.ran = true;
    }
  };
  const int jobs = collective != nullptr ? 1 : std::min(options.jobs, options.restarts);
  if (jobs <= 1) {
    worker();
  } else {
    std::vector<std::thread> threads;
    for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
    for (std::thread& t : threads) t.join();
  }
  TrainResult result;
  for (RestartOutcome& o : outcomes) {
    if (o.error) std::rethrow_exception(o.error);  // the first failed restart, in seed order
  }
  std::vector<std::size_t> order;
  for (std::size_t r = 0; r < outcomes.size(); ++r) {
    if (!outcomes[r].ran) continue;
    result.restarts.push_back(outcomes[r].summary);
    order.push_back(r);
  }
  // The options.ensemble lowest final objectives (ties: the earlier seed).
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return outcomes[a].summary.final_objective < outcomes[b].summary.final_objective;
  });
  bool interrupted = false;  // by Ctrl-C: every kept model says so, as the training as a whole was
  for (const TrainSummary& s : result.restarts) interrupted = interrupted || s.interrupted;
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  for (std::size_t k = 0; k < order.size() && static_cast<int>(k) < options.ensemble; ++k) {
    Model m = std::move(outcomes[order[k]].model);
    m.summary.restarts = static_cast<int>(result.restarts.size());
    m.summary.interrupted = m.summary.interrupted || interrupted;
    m.summary.seconds = seconds;
    result.members.push_back(std::move(m));
  }
  result.model = result.members.front();
  return result;
}

}  // namespace mfgp::model
