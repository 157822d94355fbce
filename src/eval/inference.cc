#include "eval/inference.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.h"
#include "eval/borrowed_function.h"
#include "model/dynamics.h"

namespace mfgp::eval {

using model::DynamicsType;

const char* FramesLikelihoodName(FramesLikelihood l) { return l == FramesLikelihood::kJoint ? "joint" : "frames"; }

bool ParseFramesLikelihood(const std::string& text, FramesLikelihood* l) {
  if (text == "joint") {
    *l = FramesLikelihood::kJoint;
  } else if (text == "frames") {
    *l = FramesLikelihood::kFrames;
  } else {
    return false;
  }
  return true;
}

FramesLikelihood DefaultFramesLikelihood(const model::Model& model) {
  switch (model.config.inference_likelihood) {  // the config's choice
    case model::LikelihoodChoice::kJoint:
      return FramesLikelihood::kJoint;
    case model::LikelihoodChoice::kFrames:
      return FramesLikelihood::kFrames;
    case model::LikelihoodChoice::kAuto:
      break;
  }
  return model.config.dynamics.type == DynamicsType::kGpdm ? FramesLikelihood::kFrames : FramesLikelihood::kJoint;
}

void InferenceOptions::Validate() const {
  if (max_iterations < 1)
    throw Error(ErrorKind::kUsage, "InferenceOptions.max_iterations",
                "must be >= 1, got " + std::to_string(max_iterations));
  if (starts < 0)
    throw Error(ErrorKind::kUsage, "InferenceOptions.starts", "must be >= 0, got " + std::to_string(starts));
  if (!(function_tolerance >= 0)) throw Error(ErrorKind::kUsage, "InferenceOptions.function_tolerance", "must be >= 0");
  if (refine < 0)
    throw Error(ErrorKind::kUsage, "InferenceOptions.refine", "must be >= 0, got " + std::to_string(refine));
  if (screen_iterations < 1) {
    throw Error(ErrorKind::kUsage, "InferenceOptions.screen_iterations",
                "must be >= 1, got " + std::to_string(screen_iterations));
  }
}

namespace {

// The style and content dimensions the objective needs, checked before any factorisation.
const model::Model& Checked(const model::Model& model, const MatrixXd& y_new, const InferenceOptions& options) {
  options.Validate();
  if (y_new.cols() != model.data.num_dims()) {
    throw Error(ErrorKind::kModel, "",
                "the clip has " + std::to_string(y_new.cols()) + " feature dimensions, the model " +
                    std::to_string(model.data.num_dims()));
  }
  if (y_new.rows() < 2) throw Error(ErrorKind::kUsage, "", "inference needs at least 2 given frames");
  for (const auto& [name, value] : options.fixed) {
    bool found = false;
    for (const model::FactorConfig& f : model.config.factors) found = found || (f.name == name && !f.tie.is_content());
    if (!found) throw Error(ErrorKind::kModel, "", "no style factor named '" + name + "' to fix");
  }
  return model;
}

}  // namespace

InferenceObjective::InferenceObjective(const model::Model& model, const MatrixXd& y_new,
                                       const InferenceOptions& options)
    : model_(Checked(model, y_new, options)), y_new_(y_new), options_(options), mapping_(model, &setup_jitter_) {
  const model::ModelConfig& c = model.config;
  likelihood_ = options.likelihood ? *options.likelihood : DefaultFramesLikelihood(model);
  frames_ = static_cast<int>(y_new.rows());
  const int content = c.ContentFactor();
  free_offset_.assign(c.factors.size(), -1);
  fixed_value_.resize(c.factors.size());
  for (std::size_t f = 0; f < c.factors.size(); ++f) {
    if (static_cast<int>(f) == content) continue;
    const auto it = options.fixed.find(c.factors[f].name);
    if (it == options.fixed.end()) {
      free_offset_[f] = num_parameters_;
      num_parameters_ += c.factors[f].dim;
      continue;
    }
    fixed_value_[f] = model::LearnedValue(model, static_cast<int>(f), it->second);
  }
  content_offset_ = num_parameters_;
  num_parameters_ +=
      c.dynamics.type == DynamicsType::kCdm ? 2 : frames_ * c.factors[static_cast<std::size_t>(content)].dim;
  if (c.dynamics.type == DynamicsType::kGpdm) dynamics_.emplace(model, &setup_jitter_);
  jitter_ = setup_jitter_;
}

VectorXd InferenceObjective::Pack(const InferredClip& s) const {
  VectorXd p(num_parameters_);
  for (std::size_t f = 0; f < free_offset_.size(); ++f) {
    if (free_offset_[f] >= 0) p.segment(free_offset_[f], s.factor_vectors[f].size()) = s.factor_vectors[f];
  }
  if (model_.config.dynamics.type == DynamicsType::kCdm) {
    p[content_offset_] = s.theta0;
    p[content_offset_ + 1] = s.dtheta;
  } else {
    for (Eigen::Index t = 0; t < s.content.rows(); ++t) {
      p.segment(content_offset_ + t * s.content.cols(), s.content.cols()) = s.content.row(t).transpose();
    }
  }
  return p;
}

InferredClip InferenceObjective::Unpack(const VectorXd& p) const {
  const model::ModelConfig& c = model_.config;
  InferredClip s;
  s.factor_vectors.resize(c.factors.size());
  for (std::size_t f = 0; f < c.factors.size(); ++f) {
    if (free_offset_[f] >= 0) {
      s.factor_vectors[f] = p.segment(free_offset_[f], c.factors[f].dim);
    } else {
      s.factor_vectors[f] = fixed_value_[f];
    }
  }
  if (c.dynamics.type == DynamicsType::kCdm) {
    s.theta0 = p[content_offset_];
    s.dtheta = p[content_offset_ + 1];
    s.content = model::CircleContent({{s.theta0, s.dtheta}}, {{"new", {}, 0, frames_}});
  } else {
    const int q = c.factors[static_cast<std::size_t>(c.ContentFactor())].dim;
    s.content.resize(frames_, q);
    for (int t = 0; t < frames_; ++t) s.content.row(t) = p.segment(content_offset_ + t * q, q).transpose();
  }
  return s;
}

bool InferenceObjective::Evaluate(const double* parameters, double* cost, double* gradient) const {
  try {
    VectorXd g;
    *cost = Evaluate(Eigen::Map<const VectorXd>(parameters, num_parameters_), gradient ? &g : nullptr);
    if (gradient) Eigen::Map<VectorXd>(gradient, num_parameters_) = g;
    if (!std::isfinite(*cost)) last_error_ = "the inference objective is not finite";
    return std::isfinite(*cost);
  } catch (const std::exception& e) {
    last_error_ = e.what();
    return false;
  }
}

double InferenceObjective::Evaluate(const VectorXd& p, VectorXd* gradient) const {
  const model::ModelConfig& c = model_.config;
  const std::size_t m = c.factors.size();
  const int content = c.ContentFactor();
  ++evaluations_;
  const InferredClip state = Unpack(p);
  const model::Inputs fresh = model::FrameInputs(model_, state.factor_vectors, state.content);
  model::Inputs d_inputs;
  double value = 0.0;
  if (likelihood_ == FramesLikelihood::kJoint) {
    value = mapping_.FramesNll(fresh, &y_new_, gradient ? &d_inputs : nullptr, &jitter_);
  } else {
    // prod_t p(y_t | x_t, style, training): each given frame on its own [Lawrence 2005, sec. 6].
    value = mapping_.IndependentFramesNll(fresh, &y_new_, gradient ? &d_inputs : nullptr, &jitter_);
  }
  // GPDM: the new clip's transitions conditioned on the training transitions, plus x_1 ~ N(0, I).
  const bool gpdm = c.dynamics.type == DynamicsType::kGpdm;
  const double lambda = model_.DynamicsWeight();
  MatrixXd d_dyn;
  if (gpdm) value += lambda * dynamics_->TrajectoryNll(state.content, gradient ? &d_dyn : nullptr, &jitter_);
  if (gradient == nullptr) return value;

  VectorXd& g = *gradient;
  g.setZero(num_parameters_);
  for (std::size_t f = 0; f < m; ++f) {
    if (free_offset_[f] >= 0) g.segment(free_offset_[f], c.factors[f].dim) = d_inputs[f].colwise().sum().transpose();
  }
  MatrixXd d_content = d_inputs[static_cast<std::size_t>(content)];
  if (gpdm) d_content += lambda * d_dyn;
  if (c.dynamics.type == DynamicsType::kCdm) {
    model::CircleBackprop({state.theta0}, {state.dtheta}, {{"new", {}, 0, frames_}}, d_content,
                          g.data() + content_offset_);
  } else {
    for (int t = 0; t < frames_; ++t)
      g.segment(content_offset_ + t * d_content.cols(), d_content.cols()) = d_content.row(t).transpose();
  }
  return value;
}

std::vector<InferredClip> InferenceObjective::Starts() const {
  const model::ModelConfig& c = model_.config;
  const int content = c.ContentFactor();
  std::vector<InferredClip> starts;
  const MatrixXd& y = model_.data.y;
  for (std::size_t k = 0; k < model_.data.clips.size(); ++k) {
    if (options_.starts > 0 && static_cast<int>(starts.size()) >= options_.starts) break;
    const model::ClipRows& clip = model_.data.clips[k];
    InferredClip s;
    s.factor_vectors.resize(c.factors.size());
    for (std::size_t f = 0; f < c.factors.size(); ++f) {
      if (static_cast<int>(f) == content) continue;
      const model::FactorState& fs = model_.factors[f];
      s.factor_vectors[f] = free_offset_[f] >= 0
                                ? VectorXd(fs.latent.row(fs.index[static_cast<std::size_t>(clip.start)]).transpose())
                                : fixed_value_[f];
    }
    // Nearest frames of this training clip to each given frame.
    std::vector<int> nearest(static_cast<std::size_t>(frames_));
    for (int t = 0; t < frames_; ++t) {
      double best = std::numeric_limits<double>::infinity();
      for (int r = 0; r < clip.length; ++r) {
        const double dist = (y.row(clip.start + r) - y_new_.row(t)).squaredNorm();
        if (dist < best) {
          best = dist;
          nearest[static_cast<std::size_t>(t)] = r;
        }
      }
    }
    if (c.dynamics.type == DynamicsType::kCdm) {
      const model::ClipPhase& ph = model_.phases[k];
      s.theta0 = ph.theta0 + nearest[0] * ph.dtheta;
      s.dtheta = ph.dtheta;
    } else {
      const MatrixXd x = model_.Points(content);  // the training content (not a sparse GP's inducing inputs)
      s.content.resize(frames_, x.cols());
      for (int t = 0; t < frames_; ++t) s.content.row(t) = x.row(clip.start + nearest[static_cast<std::size_t>(t)]);
    }
    starts.push_back(s);
  }
  return starts;
}

InferredClip InferClip(const model::Model& model, const MatrixXd& y_new, const InferenceOptions& options) {
  const InferenceObjective objective(model, y_new, options);
  const std::vector<InferredClip> starts = objective.Starts();
  InferenceSummary summary;
  summary.starts = static_cast<int>(starts.size());
  std::string last_failure;
  struct Run {
    VectorXd p;
    double cost = std::numeric_limits<double>::infinity();
    int iterations = 0;
    double initial = 0.0;
    std::string termination;
  };
  // L-BFGS from p for at most `iterations`; a failed solve is counted and leaves an infinite cost.
  auto solve = [&](Run* run, int iterations) {
    ceres::GradientProblem problem(new BorrowedFunction(objective));
    ceres::GradientProblemSolver::Options solver;
    solver.max_num_iterations = iterations;
    solver.function_tolerance = options.function_tolerance;
    solver.logging_type = ceres::SILENT;
    ceres::GradientProblemSolver::Summary s;
    ceres::Solve(solver, problem, run->p.data(), &s);
    if (run->iterations == 0) run->initial = s.initial_cost;
    run->iterations += static_cast<int>(s.iterations.size()) - 1;
    run->termination = ceres::TerminationTypeToString(s.termination_type) + std::string(": ") + s.message;
    run->cost = s.final_cost;
    if (!std::isfinite(s.final_cost) || s.termination_type == ceres::FAILURE) {
      ++summary.failed_starts;
      last_failure = s.message + (objective.last_error().empty() ? "" : " (" + objective.last_error() + ")");
      if (!std::isfinite(s.final_cost)) run->cost = std::numeric_limits<double>::infinity();
    }
  };
  std::vector<Run> runs(starts.size());
  for (std::size_t k = 0; k < starts.size(); ++k) runs[k].p = objective.Pack(starts[k]);
  // Screening: every start for screen_iterations, then only the `refine` best carry on.
  const bool screen = options.refine > 0 && options.refine < static_cast<int>(starts.size());
  std::vector<std::size_t> carried;
  for (std::size_t k = 0; k < runs.size(); ++k) carried.push_back(k);
  if (screen) {
    for (Run& r : runs) solve(&r, std::min(options.screen_iterations, options.max_iterations));
    std::stable_sort(carried.begin(), carried.end(),
                     [&](std::size_t a, std::size_t b) { return runs[a].cost < runs[b].cost; });
    carried.resize(static_cast<std::size_t>(options.refine));
  }
  for (std::size_t k : carried) {
    Run& r = runs[k];
    const int left = options.max_iterations - r.iterations;
    if (std::isfinite(r.cost) || !screen) {
      if (left > 0 && (!screen || r.termination.rfind("NO_CONVERGENCE", 0) == 0)) solve(&r, left);
    }
  }
  double best_cost = std::numeric_limits<double>::infinity();
  InferredClip best;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Run& r = runs[k];
    if (!(r.cost < best_cost)) continue;
    best_cost = r.cost;
    best = objective.Unpack(r.p);
    summary.best_start = static_cast<int>(k);
    summary.iterations = r.iterations;
    summary.initial_objective = r.initial;
    summary.objective = r.cost;
    summary.termination = r.termination;
  }
  if (!std::isfinite(best_cost))
    throw Error(ErrorKind::kNumeric, "", "inference failed from every start: " + last_failure);
  summary.evaluations = objective.evaluations();
  summary.jitter = objective.jitter();
  summary.likelihood = FramesLikelihoodName(options.likelihood ? *options.likelihood : DefaultFramesLikelihood(model));
  best.summary = summary;
  return best;
}

}  // namespace mfgp::eval
