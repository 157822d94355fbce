#include "eval/borrowed_function.h"
#include "eval/inference.h"

#include <cmath>
#include <limits>
#include <memory>

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include "core/error.h"
#include "eval/conditional.h"
#include "model/dynamics.h"
#include "model/kernels.h"
#include "model/linalg.h"
#include "model/predict.h"

namespace mfgp::eval {

using model::DynamicsType;
using model::KernelType;

InferenceObjective::InferenceObjective(const model::Model& model, const MatrixXd& y_new,
                                       const InferenceOptions& options)
    : model_(model), y_new_(y_new), options_(options) {
  const model::ModelConfig& c = model.config;
  if (y_new.cols() != model.data.num_dims()) {
    throw Error(ErrorKind::kModel, "", "the clip has " + std::to_string(y_new.cols()) +
                                           " feature dimensions, the model " + std::to_string(model.data.num_dims()));
  }
  frames_ = static_cast<int>(y_new.rows());
  if (frames_ < 2) throw Error(ErrorKind::kUsage, "", "inference needs at least 2 given frames");
  for (const auto& [name, value] : options.fixed) {
    bool found = false;
    for (const model::FactorConfig& f : c.factors) found = found || (f.name == name && f.tie != model::kTieFrame);
    if (!found) throw Error(ErrorKind::kModel, "", "no style factor named '" + name + "' to fix");
  }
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
  num_parameters_ += c.dynamics.type == DynamicsType::kCdm ? 2 : frames_ * c.factors[static_cast<std::size_t>(content)].dim;

  // Training factorisations, once.
  train_points_ = model::TrainingInputs(model);
  MatrixXd k = MatrixXd::Ones(model.data.num_points(), model.data.num_points());
  for (std::size_t f = 0; f < c.factors.size(); ++f) {
    k.array() *= model::CrossKernel(c.factors[f].kernel, model.hyper.gamma[f], train_points_[f], train_points_[f]).array();
  }
  k.diagonal().array() += 1.0 / model.hyper.beta;
  model::FactoriseWithJitter(&k, nullptr);
  model::InverseFromFactor(k, &kinv_);
  z_ = kinv_ * model.data.y;
  if (c.dynamics.type == DynamicsType::kGpdm) gpdm_ = std::make_shared<const GpdmConditional>(model);
}

std::vector<MatrixXd> InferenceObjective::NewPoints(const InferredClip& state) const {
  const model::ModelConfig& c = model_.config;
  std::vector<MatrixXd> points(c.factors.size());
  const int content = c.ContentFactor();
  for (std::size_t f = 0; f < c.factors.size(); ++f) {
    if (static_cast<int>(f) == content) {
      points[f] = state.content;
    } else {
      points[f] = state.factor_vectors[f].transpose().replicate(frames_, 1);
    }
  }
  return points;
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
    return std::isfinite(*cost);
  } catch (const std::exception&) {
    return false;
  }
}

double InferenceObjective::Evaluate(const VectorXd& p, VectorXd* gradient) const {
  const model::ModelConfig& c = model_.config;
  const std::size_t m = c.factors.size();
  const int content = c.ContentFactor();
  const InferredClip state = Unpack(p);
  const std::vector<MatrixXd> fresh = NewPoints(state);
  // Mapping: B = prod_f B_f (N x k), C = prod_f C_f + beta^-1 I (k x k)  [WFH07 eq. 14]
  std::vector<MatrixXd> bf(m), cf(m);
  MatrixXd b = MatrixXd::Ones(model_.data.num_points(), frames_);
  MatrixXd cc = MatrixXd::Ones(frames_, frames_);
  for (std::size_t f = 0; f < m; ++f) {
    bf[f] = model::CrossKernel(c.factors[f].kernel, model_.hyper.gamma[f], train_points_[f], fresh[f]);
    cf[f] = model::CrossKernel(c.factors[f].kernel, model_.hyper.gamma[f], fresh[f], fresh[f]);
    b.array() *= bf[f].array();
    cc.array() *= cf[f].array();
  }
  cc.diagonal().array() += 1.0 / model_.hyper.beta;
  ConditionalGradient cg;
  double value = ConditionalTerm(kinv_, z_, b, cc, y_new_, model_.hyper.w, gradient ? &cg : nullptr);

  // GPDM: the new clip's transitions conditioned on the training transitions, plus x_1 ~ N(0, I).
  const bool gpdm = c.dynamics.type == DynamicsType::kGpdm;
  const double lambda = model_.DynamicsWeight();
  MatrixXd d_dyn;
  const MatrixXd& x = state.content;
  if (gpdm) value += lambda * gpdm_->Evaluate(x, gradient ? &d_dyn : nullptr);
  if (gradient == nullptr) return value;

  VectorXd& g = *gradient;
  g.setZero(num_parameters_);
  MatrixXd d_content;
  for (std::size_t f = 0; f < m; ++f) {
    if (free_offset_[f] < 0 && static_cast<int>(f) != content) continue;
    MatrixXd hb = cg.d_b;
    MatrixXd hc = cg.d_c;
    for (std::size_t o = 0; o < m; ++o) {
      if (o == f) continue;
      hb.array() *= bf[o].array();
      hc.array() *= cf[o].array();
    }
    MatrixXd d = CrossGradient(c.factors[f].kernel, model_.hyper.gamma[f], train_points_[f], fresh[f], bf[f], hb);
    MatrixXd dc, scratch;
    if (c.factors[f].kernel == KernelType::kLinear) {
      model::LinearKernelGradient(fresh[f], hc, &dc);
    } else {
      model::RbfKernelGradient(fresh[f], model_.hyper.gamma[f], cf[f], hc, &scratch, &dc);
    }
    d += dc;
    if (static_cast<int>(f) == content) {
      d_content = d;
    } else {
      g.segment(free_offset_[f], c.factors[f].dim) = d.colwise().sum().transpose();
    }
  }
  if (gpdm) d_content += lambda * d_dyn;
  if (c.dynamics.type == DynamicsType::kCdm) {
    model::CircleBackprop({state.theta0}, {state.dtheta}, {{"new", {}, 0, frames_}}, d_content, g.data() + content_offset_);
  } else {
    for (int t = 0; t < frames_; ++t) g.segment(content_offset_ + t * d_content.cols(), d_content.cols()) = d_content.row(t).transpose();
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
      s.factor_vectors[f] = free_offset_[f] >= 0 ? VectorXd(fs.latent.row(fs.index[static_cast<std::size_t>(clip.start)]).transpose())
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
      const MatrixXd& x = train_points_[static_cast<std::size_t>(content)];
      s.content.resize(frames_, x.cols());
      for (int t = 0; t < frames_; ++t) s.content.row(t) = x.row(clip.start + nearest[static_cast<std::size_t>(t)]);
    }
    starts.push_back(s);
  }
  return starts;
}

InferredClip InferClip(const model::Model& model, const MatrixXd& y_new, const InferenceOptions& options) {
  const InferenceObjective objective(model, y_new, options);
  InferredClip best;
  best.objective = std::numeric_limits<double>::infinity();
  const std::vector<InferredClip> starts = objective.Starts();
  for (std::size_t k = 0; k < starts.size(); ++k) {
    VectorXd p = objective.Pack(starts[k]);
    ceres::GradientProblem problem(new BorrowedFunction(objective));
    ceres::GradientProblemSolver::Options solver;
    solver.max_num_iterations = options.max_iterations;
    solver.function_tolerance = options.function_tolerance;
    solver.logging_type = ceres::SILENT;
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(solver, problem, p.data(), &summary);
    if (std::isfinite(summary.final_cost) && summary.final_cost < best.objective) {
      best = objective.Unpack(p);
      best.objective = summary.final_cost;
      best.start_used = static_cast<int>(k);
      best.iterations = static_cast<int>(summary.iterations.size()) - 1;
    }
  }
  if (!std::isfinite(best.objective)) throw Error(ErrorKind::kNumeric, "", "inference failed from every start");
  return best;
}

}  // namespace mfgp::eval
