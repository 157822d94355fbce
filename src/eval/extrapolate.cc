#include "eval/extrapolate.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/error.h"
#include "eval/borrowed_function.h"
#include "eval/content_samples.h"
#include "eval/mixture.h"
#include "eval/moment_matching.h"

namespace mfgp::eval {

using model::DynamicsType;

const char* ConditioningName(Conditioning c) { return c == Conditioning::kGiven ? "given" : "training"; }

bool ParseConditioning(const std::string& text, Conditioning* c) {
  if (text == "given") {
    *c = Conditioning::kGiven;
  } else if (text == "training") {
    *c = Conditioning::kTraining;
  } else {
    return false;
  }
  return true;
}

const char* FutureContentName(FutureContent f) {
  switch (f) {
    case FutureContent::kMean:
      return "mean";
    case FutureContent::kDynamics:
      return "dynamics";
    case FutureContent::kJoint:
      return "joint";
    case FutureContent::kSample:
      return "sample";
    case FutureContent::kMoments:
      return "moments";
  }
  return "mean";
}

bool ParseFutureContent(const std::string& text, FutureContent* f) {
  for (FutureContent v : {FutureContent::kMean, FutureContent::kDynamics, FutureContent::kJoint, FutureContent::kSample,
                          FutureContent::kMoments}) {
    if (text == FutureContentName(v)) {
      *f = v;
      return true;
    }
  }
  return false;
}

void ExtrapolationOptions::Validate() const {
  if (max_iterations < 1) {
    throw Error(ErrorKind::kUsage, "ExtrapolationOptions.max_iterations",
                "must be >= 1, got " + std::to_string(max_iterations));
  }
  if (samples < 1) {
    throw Error(ErrorKind::kUsage, "ExtrapolationOptions.samples", "must be >= 1, got " + std::to_string(samples));
  }
  if (!(evidence >= 0.0) || !std::isfinite(evidence)) {
    throw Error(ErrorKind::kUsage, "ExtrapolationOptions.evidence",
                "must be finite and >= 0, got " + std::to_string(evidence));
  }
}

FutureContentObjective::FutureContentObjective(const model::DynamicsPosterior& dynamics, double lambda,
                                               const model::MappingPosterior* mapping, const model::Model& model,
                                               const std::vector<VectorXd>& style, const MatrixXd& last_given,
                                               int future_rows)
    : dynamics_(dynamics),
      lambda_(lambda),
      mapping_(mapping),
      model_(model),
      style_(style),
      last_(last_given),
      future_(future_rows) {}

MatrixXd FutureContentObjective::Future(const double* p) const {
  MatrixXd x(future_, last_.cols());
  for (int t = 0; t < future_; ++t) {
    for (Eigen::Index k = 0; k < last_.cols(); ++k) x(t, k) = p[t * last_.cols() + k];
  }
  return x;
}

double FutureContentObjective::Evaluate(const MatrixXd& future, MatrixXd* d_future) const {
  // Dynamics: transitions x_g -> f_1, f_1 -> f_2, ..., f_{P-1} -> f_P.
  MatrixXd x_in(future_, last_.cols());
  x_in << last_, future.topRows(future_ - 1);
  MatrixXd d_in, d_out;
  double value = lambda_ * dynamics_.TransitionNll(x_in, future, d_future ? &d_in : nullptr,
                                                   d_future ? &d_out : nullptr, &jitter_);
  if (d_future != nullptr) {
    *d_future = lambda_ * d_out;
    d_future->topRows(future_ - 1) += lambda_ * d_in.bottomRows(future_ - 1);
  }
  if (mapping_ == nullptr) return value;
  // Mapping, frame by frame, each pose at its conditional mean: D/2 log sigma^2(x_t) - sum log w_d + const.
  const model::Inputs inputs = model::FrameInputs(model_, style_, future);
  model::Inputs d_inputs;
  value += mapping_->IndependentFramesNll(inputs, nullptr, d_future ? &d_inputs : nullptr, &jitter_);
  if (d_future != nullptr) *d_future += d_inputs[static_cast<std::size_t>(model_.config.ContentFactor())];
  return value;
}

bool FutureContentObjective::Evaluate(const double* p, double* cost, double* gradient) const {
  try {
    MatrixXd d;
    *cost = Evaluate(Future(p), gradient ? &d : nullptr);
    if (gradient) {
      for (int t = 0; t < future_; ++t) {
        for (Eigen::Index k = 0; k < last_.cols(); ++k) gradient[t * last_.cols() + k] = d(t, k);
      }
    }
    if (!std::isfinite(*cost)) last_error_ = "the future-content objective is not finite";
    return std::isfinite(*cost);
  } catch (const std::exception& e) {
    last_error_ = e.what();
    return false;
  }
}

namespace {

// Content of the given frames at the inferred inputs (CDM: the circle points).
model::Inputs GivenInputs(const model::Model& model, const InferredClip& clip) {
  return model::FrameInputs(model, clip.factor_vectors, clip.content);
}

}  // namespace

std::vector<double> SampleWeights(const model::Posterior& stacked, int samples, int steps, double evidence) {
  const Eigen::Index d = stacked.mean.cols();
  if (samples < 1 || steps < 1 || stacked.variance.rows() != static_cast<Eigen::Index>(samples) * steps ||
      stacked.noise.size() != d || d < 1) {
    throw Error(ErrorKind::kInternal, "", "SampleWeights: the stacked posterior does not match samples x steps");
  }
  std::vector<double> log_w(static_cast<std::size_t>(samples), 0.0);
  if (evidence > 0.0) {
    for (int s = 0; s < samples; ++s) {
      double sum = 0.0;
      for (int t = 0; t < steps; ++t) {
        // w_0^-2 sigma^2(x_t) = variance + noise of output 0: every output shares sigma^2 up to
        // the constant w_0^-2, which cancels when the weights are normalised.  [WFH07 eq. 15]
        const Eigen::Index r = static_cast<Eigen::Index>(s) * steps + t;
        sum += std::log(stacked.variance(r, 0) + stacked.noise[0]);
      }
      log_w[static_cast<std::size_t>(s)] = -evidence * 0.5 * static_cast<double>(d) * sum;
    }
  }
  const double top = *std::max_element(log_w.begin(), log_w.end());
  if (!std::isfinite(top)) throw Error(ErrorKind::kNumeric, "", "the content samples' weights are not finite");
  for (double& l : log_w) l = std::exp(l - top);  // the largest 1 (equal weights: all exactly 1)
  return log_w;
}

double EffectiveSamples(const std::vector<double>& weights) {
  double sum = 0.0, sum2 = 0.0;
  for (double w : weights) {
    sum += w;
    sum2 += w * w;
  }
  return sum2 > 0.0 ? sum * sum / sum2 : 0.0;
}

Extrapolation Extrapolate(const model::Model& model, const InferredClip& clip, const MatrixXd& y_given, int predict,
                          const ExtrapolationOptions& options) {
  options.Validate();
  if (predict < 1) throw Error(ErrorKind::kInternal, "", "nothing to predict");
  if (y_given.rows() != clip.content.rows() || y_given.cols() != model.data.num_dims()) {
    throw Error(ErrorKind::kInternal, "", "the given frames do not match the inferred clip");
  }
  Extrapolation out;
  ExtrapolationSummary& summary = out.summary;
  const bool given = options.condition == Conditioning::kGiven;
  summary.conditioned = given ? "training + given" : "training";
  model::MappingPosterior mapping(model, &summary.jitter);
  if (given) mapping.Condition(GivenInputs(model, clip), y_given, &summary.jitter);

  const model::ModelConfig& c = model.config;
  const int frames = static_cast<int>(clip.content.rows());
  if (c.dynamics.type == DynamicsType::kCdm) {
    summary.content = "phase steps";
    out.content.resize(predict, 2);
    for (int t = 0; t < predict; ++t) {
      const double theta = clip.theta0 + (frames + t) * clip.dtheta;  // [WFH07 sec. 3, CDM]
      out.content(t, 0) = std::cos(theta);
      out.content(t, 1) = std::sin(theta);
    }
  } else if (c.dynamics.type == DynamicsType::kGpdm) {
    model::DynamicsPosterior dynamics(model, &summary.jitter);
    if (given) dynamics.Condition(clip.content, &summary.jitter);
    // Mean prediction [Wang et al. 2006]; also the start of the optimised trajectories.
    out.content.resize(predict, clip.content.cols());
    Eigen::RowVectorXd current = clip.content.row(frames - 1);
    for (int t = 0; t < predict; ++t) {
      current = dynamics.MeanStep(current);
      out.content.row(t) = current;
    }
    summary.content = FutureContentName(options.future);
    if (options.future == FutureContent::kSample) {
      out.samples = SampleTrajectories(dynamics, clip.content.row(frames - 1), predict, options.samples, options.seed,
                                       model.DynamicsWeight());
      // Every sample through the mapping at once, then the mixture of their Gaussians.
      const int s_count = options.samples;
      const Eigen::Index q = clip.content.cols();
      MatrixXd stacked(static_cast<Eigen::Index>(s_count) * predict, q);
      for (int s = 0; s < s_count; ++s) {
        stacked.middleRows(static_cast<Eigen::Index>(s) * predict, predict) = out.samples[static_cast<std::size_t>(s)];
      }
      const model::Posterior all = mapping.At(model::FrameInputs(model, clip.factor_vectors, stacked));
      out.weights = SampleWeights(all, s_count, predict, options.evidence);
      summary.effective_samples = EffectiveSamples(out.weights);
      out.content = MatrixXd::Zero(predict, q);
      GaussianMixture mixture;
      for (int s = 0; s < s_count; ++s) {
        const Eigen::Index r = static_cast<Eigen::Index>(s) * predict;
        const double w = out.weights[static_cast<std::size_t>(s)];
        out.content += w * out.samples[static_cast<std::size_t>(s)];
        mixture.Add(all.mean.middleRows(r, predict), all.variance.middleRows(r, predict), w);
      }
      const double total = std::accumulate(out.weights.begin(), out.weights.end(), 0.0);
      out.content /= total;
      for (double& w : out.weights) w /= total;
      out.poses.mean = mixture.Mean();
      out.poses.variance = mixture.Variance();  // of the latent function; the noise is the same in every sample
      out.poses.noise = all.noise;
      return out;
    }
    if (options.future == FutureContent::kMoments) {
      const std::vector<GaussianInput> steps =
          MomentTrajectory(model, dynamics, clip.content.row(frames - 1), predict, model.DynamicsWeight());
      for (int t = 0; t < predict; ++t) out.content.row(t) = steps[static_cast<std::size_t>(t)].mean.transpose();
      out.poses = MappingMoments(model, mapping, clip.factor_vectors, steps);
      return out;
    }
    if (options.future != FutureContent::kMean) {
      const FutureContentObjective objective(dynamics, model.DynamicsWeight(),
                                             options.future == FutureContent::kJoint ? &mapping : nullptr, model,
                                             clip.factor_vectors, clip.content.bottomRows(1), predict);
      std::vector<double> p(static_cast<std::size_t>(objective.NumParameters()));
      for (int t = 0; t < predict; ++t) {
        for (Eigen::Index j = 0; j < out.content.cols(); ++j)
          p[static_cast<std::size_t>(t * out.content.cols() + j)] = out.content(t, j);
      }
      ceres::GradientProblem problem(new BorrowedFunction(objective));
      ceres::GradientProblemSolver::Options solver;
      solver.max_num_iterations = options.max_iterations;
      solver.logging_type = ceres::SILENT;
      ceres::GradientProblemSolver::Summary s;
      ceres::Solve(solver, problem, p.data(), &s);
      if (!std::isfinite(s.final_cost)) {
        throw Error(ErrorKind::kNumeric, "",
                    std::string("the future content could not be optimised (") + FutureContentName(options.future) +
                        "): " + s.message + "; " + objective.last_error());
      }
      summary.iterations = static_cast<int>(s.iterations.size()) - 1;
      summary.initial_objective = s.initial_cost;
      summary.objective = s.final_cost;
      summary.termination = ceres::TerminationTypeToString(s.termination_type) + std::string(": ") + s.message;
      summary.jitter.Add(objective.jitter());
      out.content = objective.Future(p.data());
    }
  } else {
    summary.content = "held";
    out.content = clip.content.row(frames - 1).replicate(predict, 1);
  }
  out.poses = mapping.At(model::FrameInputs(model, clip.factor_vectors, out.content));
  return out;
}

}  // namespace mfgp::eval
