// Extrapolation of an inferred clip [WFH07 sec. 4.1]: the content continues by the model's
// dynamics with the style fixed, and the poses are the posterior mean of the GP mapping at
// (style, x_t), with the predictive variance.
//
// What the posterior conditions on (ExtrapolationOptions::condition):
//   kGiven (default): the training frames and the clip's given frames at their inferred inputs
//     ("the mean of the conditional Gaussian ... conditioned on the test sequence", [WFH07] sec.
//     4.1); for the GPDM also the dynamics GP on the given transitions;
//   kTraining: the training frames only (mfgp's behaviour before 0.2, kept for comparison).
//
// The future content (ExtrapolationOptions::future, GPDM variants only):
//   kMean:     x_{t+1} = E[h(x_t)], the mean prediction of the dynamics GP [Wang et al. 2006];
//   kDynamics: the future trajectory optimised under the joint dynamics distribution
//              -log p(x_{g+1..g+P} | x_g, transitions) ([WFH07] sec. 4.1 after Wang et al. 2006),
//              from the mean prediction;
//   kJoint:    the future trajectory optimised under the dynamics and the mapping, each future
//              pose at its conditional mean (its optimum), frame by frame:
//                 L(X_f) = lambda L_X(X_f) + sum_t (D/2 log sigma^2(x_t) - sum_d log w_d) + const
//              where sigma^2(x_t) is the posterior variance of frame t alone: the reconstruction
//              variance pulls the trajectory to where the mapping has data. (With the joint
//              covariance of all future frames instead, log|S_Y| rewards frames that coincide and
//              the trajectory collapses to a point: measured on gpdm-style 07_02, steps of 0.005
//              against 0.2 in the training clips.) From the mean prediction.
//   kSample:   `samples` trajectories drawn from the dynamics GP's predictive (content_samples.h),
//              each mapped through the mapping posterior; the poses are the mixture of the
//              samples' Gaussians (mixture.h): mean = the weighted average of their means,
//              variance by the law of total variance, so the content's own uncertainty reaches
//              the poses. With `evidence` e > 0 (default 0.002) the samples are weighted by
//              kJoint's mapping term, tempered:
//                 w_s ∝ exp(-e sum_t D/2 log sigma^2(x_t^s))
//              (self-normalised importance weights [Owen 2013, "Monte Carlo theory, methods and
//              examples", ch. 9]: e = 1 draws from kJoint's target
//              exp(-L(X_f)) with the dynamics as the proposal; e = 0 the equal mixture). Trajectories
//              that keep to where the mapping has data weigh more, as kJoint's optimum does, while
//              the mixture keeps the spread of the content.
//   kMoments:  the future content as one Gaussian per frame and the poses the mapping's mean and
//              variance under it, by exact moment matching (moment_matching.h [Girard et al. 2002]).
// CDM: linear steps in phase, theta_t = theta0 + t dtheta [WFH07 sec. 3]; no dynamics: the last
// content held.
#pragma once

#include <ceres/first_order_function.h>

#include <cstdint>
#include <string>
#include <vector>

#include "eval/inference.h"
#include "model/posterior.h"

namespace mfgp::eval {

enum class Conditioning { kGiven, kTraining };
const char* ConditioningName(Conditioning c);  // "given", "training"
bool ParseConditioning(const std::string& text, Conditioning* c);

enum class FutureContent { kMean, kDynamics, kJoint, kSample, kMoments };
const char* FutureContentName(FutureContent f);  // "mean", "dynamics", "joint", "sample", "moments"
bool ParseFutureContent(const std::string& text, FutureContent* f);

struct ExtrapolationOptions {
  Conditioning condition = Conditioning::kGiven;
  // GPDM variants: the content's uncertainty reaches the poses (docs/results.md: chosen on the
  // validation clips against kJoint, the point prediction that was the default before).
  FutureContent future = FutureContent::kSample;
  int max_iterations = 300;  // kDynamics / kJoint: L-BFGS iterations, >= 1
  int samples = 100;         // kSample: trajectories, >= 1
  std::uint64_t seed = 1;    // kSample: seed of the trajectories
  // kSample: e >= 0, the tempering of the samples' mapping weights (0: equal). 0.002 chosen on the
  // validation clips (docs/results.md: the lowest mean NLPD of the four GPDM configs over 3 seeds).
  double evidence = 0.002;
  // Error(kUsage) naming the field.
  void Validate() const;
};

struct ExtrapolationSummary {
  std::string content;      // how the future content was made: "phase steps", "held" or FutureContentName
  std::string conditioned;  // "training" or "training + given"
  int iterations = 0;       // kDynamics / kJoint
  double initial_objective = 0.0, objective = 0.0;
  double effective_samples = 0.0;  // kSample: (sum w)^2 / sum w^2 of the samples' weights
  std::string termination;         // Ceres's, kDynamics / kJoint
  model::JitterLog jitter;
};

struct Extrapolation {
  MatrixXd content;  // predict x dim: content of the predicted frames (kSample: the samples' weighted average)
  std::vector<MatrixXd> samples;  // kSample: every sampled trajectory (predict x dim)
  std::vector<double> weights;    // kSample: their normalised mixture weights (sum 1)
  model::Posterior poses;         // mean, variance (of the latent function) and noise, normalised units
  ExtrapolationSummary summary;
};

// Frames given .. given + predict - 1 of a clip whose first `given` frames (y_given, normalised,
// given x D) were inferred as `clip`. Error(kNumeric) when a factorisation or the content solve
// fails.
Extrapolation Extrapolate(const model::Model& model, const InferredClip& clip, const MatrixXd& y_given, int predict,
                          const ExtrapolationOptions& options);

// kSample's mixture weights of `samples` trajectories of `steps` frames, from their poses' posterior
// stacked sample by sample (samples * steps rows): w_s = exp(-e sum_t D/2 log sigma^2(x_t^s)) up to
// a common factor, scaled so that the largest is 1 (e = 0: every weight exactly 1). Error(kNumeric)
// when they are not finite.
std::vector<double> SampleWeights(const model::Posterior& stacked, int samples, int steps, double evidence);
// (sum w)^2 / sum w^2: how many equally weighted samples the weights are worth.
double EffectiveSamples(const std::vector<double>& weights);

// The future-content objective of kDynamics (mapping null) and kJoint (mapping given), as a
// function of the P future rows (row-major): lambda -log p(x_{g+1..g+P} | x_g, dynamics posterior)
// [+ sum_t of the mapping's D/2 log sigma^2(x_t) - sum_d log w_d + const].
class FutureContentObjective : public ceres::FirstOrderFunction {
 public:
  // `last_given`: x_g (1 x q). The posteriors and the style must outlive the objective.
  FutureContentObjective(const model::DynamicsPosterior& dynamics, double lambda,
                         const model::MappingPosterior* mapping, const model::Model& model,
                         const std::vector<VectorXd>& style, const MatrixXd& last_given, int future_rows);
  bool Evaluate(const double* p, double* cost, double* gradient) const override;
  int NumParameters() const override { return future_ * static_cast<int>(last_.cols()); }
  double Evaluate(const MatrixXd& future, MatrixXd* d_future) const;  // throws Error
  MatrixXd Future(const double* p) const;

  const std::string& last_error() const { return last_error_; }
  const model::JitterLog& jitter() const { return jitter_; }

 private:
  const model::DynamicsPosterior& dynamics_;
  double lambda_;
  const model::MappingPosterior* mapping_;
  const model::Model& model_;
  const std::vector<VectorXd>& style_;
  MatrixXd last_;
  int future_;
  mutable model::JitterLog jitter_;
  mutable std::string last_error_;
};

}  // namespace mfgp::eval
