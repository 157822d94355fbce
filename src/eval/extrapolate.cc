#include "eval/borrowed_function.h"
#include "eval/extrapolate.h"

#include <cmath>
#include <vector>

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>


namespace mfgp::eval {

using model::DynamicsType;

model::Posterior PosesAt(const model::Model& model, const InferredClip& clip, const MatrixXd& content) {
  const int content_factor = model.config.ContentFactor();
  std::vector<MatrixXd> inputs(model.config.factors.size());
  for (std::size_t f = 0; f < inputs.size(); ++f) {
    inputs[f] = static_cast<int>(f) == content_factor ? content
                                                      : MatrixXd(clip.factor_vectors[f].transpose().replicate(content.rows(), 1));
  }
  return model::PredictAt(model, inputs);
}

FutureDynamicsObjective::FutureDynamicsObjective(const model::Model& model, const MatrixXd& fixed_rows, int future_rows)
    : dynamics_(model), fixed_(fixed_rows), future_(future_rows) {}

MatrixXd FutureDynamicsObjective::Trajectory(const double* p) const {
  MatrixXd x(fixed_.rows() + future_, fixed_.cols());
  x.topRows(fixed_.rows()) = fixed_;
  for (int t = 0; t < future_; ++t) {
    for (Eigen::Index k = 0; k < fixed_.cols(); ++k) x(fixed_.rows() + t, k) = p[t * fixed_.cols() + k];
  }
  return x;
}

bool FutureDynamicsObjective::Evaluate(const double* p, double* cost, double* gradient) const {
  try {
    MatrixXd dx;
    *cost = dynamics_.Evaluate(Trajectory(p), gradient ? &dx : nullptr);
    if (gradient) {
      for (int t = 0; t < future_; ++t) {
        for (Eigen::Index k = 0; k < fixed_.cols(); ++k) gradient[t * fixed_.cols() + k] = dx(fixed_.rows() + t, k);
      }
    }
    return std::isfinite(*cost);
  } catch (const std::exception&) {
    return false;
  }
}

Extrapolation Extrapolate(const model::Model& model, const InferredClip& clip, int given, int predict,
                          bool optimise_dynamics, int max_iterations) {
  Extrapolation out;
  const model::ModelConfig& c = model.config;
  if (c.dynamics.type == DynamicsType::kCdm) {
    out.content.resize(predict, 2);
    for (int t = 0; t < predict; ++t) {
      const double theta = clip.theta0 + (given + t) * clip.dtheta;  // [WFH07 sec. 3, CDM]
      out.content(t, 0) = std::cos(theta);
      out.content(t, 1) = std::sin(theta);
    }
  } else if (c.dynamics.type == DynamicsType::kGpdm) {
    // Mean prediction of the dynamics GP trained on the training transitions.
    const GpdmConditional dynamics(model);
    out.content.resize(predict, clip.content.cols());
    Eigen::RowVectorXd current = clip.content.row(clip.content.rows() - 1);
    for (int t = 0; t < predict; ++t) {
      current = dynamics.MeanStep(current);
      out.content.row(t) = current;
    }
    if (optimise_dynamics) {
      // The joint dynamics distribution of the new trajectory, future rows free, from the mean
      // prediction [WFH07 sec. 4.1; Wang et al. 2006].
      const FutureDynamicsObjective objective(model, clip.content, predict);
      std::vector<double> p(static_cast<std::size_t>(objective.NumParameters()));
      for (int t = 0; t < predict; ++t) {
        for (Eigen::Index j = 0; j < out.content.cols(); ++j) {
          p[static_cast<std::size_t>(t * out.content.cols() + j)] = out.content(t, j);
        }
      }
      ceres::GradientProblem problem(new BorrowedFunction(objective));
      ceres::GradientProblemSolver::Options solver;
      solver.max_num_iterations = max_iterations;
      solver.logging_type = ceres::SILENT;
      ceres::GradientProblemSolver::Summary summary;
      ceres::Solve(solver, problem, p.data(), &summary);
      if (std::isfinite(summary.final_cost)) out.content = objective.Trajectory(p.data()).bottomRows(predict);
    }
  } else {
    out.content = clip.content.row(clip.content.rows() - 1).replicate(predict, 1);
  }
  const model::Posterior p = PosesAt(model, clip, out.content);
  out.mean = p.mean;
  out.variance = p.variance;
  return out;
}

}  // namespace mfgp::eval
