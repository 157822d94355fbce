// The GP posterior of a trained model: one object that is conditioned on the training points and
// on any further observed points (e.g. the given frames of a new clip), each with their own factor
// inputs, and returns the posterior mean and variance [WFH07 eq. 5-8; Rasmussen & Williams 2006,
// eq. 2.19-2.26].
//
// For observed inputs X (n points), targets Y (n x D) and a covariance k with noise variance s2:
//   K = k(X, X) + s2 I = L L^T                       (Cholesky, checked, jitter logged)
//   mean(x*)  = k(x*, X) K^-1 Y                      [WFH07 eq. 6]
//   var(x*)   = k(x*, x*) - k(x*, X) K^-1 k(X, x*)   [WFH07 eq. 7] (noise-free)
// Conditioning on k further points X' with targets Y' extends the factor by blocks, O(n^2 k):
//   [K B; B^T C] = [L 0; P^T L_S] [L^T P; 0 L_S^T],  P = L^-1 B,  S = C - P^T P = L_S L_S^T
// (the Schur complement S is the covariance of Y' given Y), with B = k(X, X'), C = k(X', X') + s2 I.
//
// Three users: the mapping of a multifactor model (MappingPosterior: the product kernel of
// [WFH07 eq. 13-15], D outputs with scales w_d), the GPDM dynamics (DynamicsPosterior: x_t ->
// x_{t+1} with the linear + RBF kernel of [Wang et al. 2006, eq. 11]), and the conditional
// likelihood of new points that inference maximises (ConditionalNll). The training objective keeps
// its own factorisation (gplvm.h, dynamics.h), which it recomputes at every evaluation.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "model/kernels.h"
#include "model/linalg.h"
#include "model/model.h"
#include "model/sparse.h"

namespace mfgp::model {

// Inputs of a GP: one matrix per factor, one row per point.
using Inputs = std::vector<MatrixXd>;

// A noise-free covariance function over Inputs.
class Covariance {
 public:
  virtual ~Covariance() = default;
  virtual MatrixXd Cross(const Inputs& a, const Inputs& b) const = 0;  // rows(a) x rows(b)
  virtual VectorXd Diagonal(const Inputs& a) const = 0;                // k(a_i, a_i)
};

// prod_f k_f(z_f, z_f') over the factors of a model [WFH07 eq. 13-14] (without w_d and noise).
class ProductCovariance : public Covariance {
 public:
  explicit ProductCovariance(const Model& model);
  MatrixXd Cross(const Inputs& a, const Inputs& b) const override;
  VectorXd Diagonal(const Inputs& a) const override;
  // Factor f's own kernel k_f(a, b).
  MatrixXd FactorCross(std::size_t f, const MatrixXd& a, const MatrixXd& b) const;
  std::size_t factors() const { return kernels_.size(); }
  KernelType kernel(std::size_t f) const { return kernels_[f]; }
  double gamma(std::size_t f) const { return gamma_[f]; }

 private:
  std::vector<KernelType> kernels_;
  std::vector<double> gamma_;
};

// a1 exp(-a2/2 |x - x'|^2) + a3 x^T x' on one input matrix [Wang et al. 2006, eq. 11] (the noise
// a4^-1 is the GP's noise variance).
class DynamicsCovariance : public Covariance {
 public:
  explicit DynamicsCovariance(const double alpha[4]);
  MatrixXd Cross(const Inputs& a, const Inputs& b) const override;
  VectorXd Diagonal(const Inputs& a) const override;
  const double* alpha() const { return alpha_; }

 private:
  double alpha_[4];
};

// Gradient of ConditionalNll with respect to its inputs.
struct ConditionalGradient {
  MatrixXd d_b;  // n x k
  MatrixXd d_c;  // k x k (symmetric)
  MatrixXd d_t;  // k x D
};

class GpPosterior {
 public:
  // Conditions on (inputs, targets). Error(kNumeric) when the Cholesky fails with every jitter;
  // jitter is counted in `jitter` (which may not be null: every factorisation is logged).
  GpPosterior(std::shared_ptr<const Covariance> covariance, double noise_variance, Inputs inputs, MatrixXd targets,
              JitterLog* jitter);

  // Sparse: conditioned on (inputs, targets) through M inducing inputs U (sparse.h; [QR05 sec. 5-6],
  // [T09 eq. 6]), with Lambda as in training (beta^-1, or diag(K_ff - Q) + beta^-1 for fitc):
  //   A = K_uu + K_uf Lambda^-1 K_fu,   weights = A^-1 K_uf Lambda^-1 Y (M x D),   P = K_uu^-1 - A^-1
  //   mean(x*) = k(x*, U) weights,      var(x*) = k(x*, x*) - k(x*, U) P k(U, x*)
  // Then inputs() are U, size() is M and Solve(b) is P b for an M-row b, so that Mean, the
  // variance and ConditionalNll keep their formulas with B = k(U, X'). Set-up O(N M^2), O(M^2) per
  // query. Computed in the basis whitened by K_uu = L_uu L_uu^T.
  GpPosterior(std::shared_ptr<const Covariance> covariance, double noise_variance, const Inputs& inputs,
              const MatrixXd& targets, Inputs inducing, Approximation type, JitterLog* jitter);

  // Adds k observed points (inputs with k rows each, targets k x D) by the block extension above.
  // A sparse posterior conditions on them exactly too (only the training set is summarised by the
  // inducing points): its inputs become [U; X'] with P and the weights extended (posterior.cc).
  void Condition(const Inputs& inputs, const MatrixXd& targets, JitterLog* jitter);

  // Posterior mean at the queries (M x D, or M x 1 for one output column >= 0).
  MatrixXd Mean(const Inputs& queries, int column = -1) const;
  // Mean (M x D) and noise-free variance of the latent function (M, clamped at 0) from one
  // cross-covariance.
  void MeanAndVariance(const Inputs& queries, MatrixXd* mean, VectorXd* variance) const;

  // K^-1 B for an n-row B (two triangular solves).
  MatrixXd Solve(const MatrixXd& b) const;

  // -log N(T; B^T K^-1 Y, S (x) W^-2) of k new targets T (k x D) whose cross-covariance with the
  // observed points is B (n x k) and whose own covariance (with noise) is C (k x k), with
  // S = C - B^T K^-1 B and per-output precision scales w_d (empty: all 1):
  //   L = D/2 log|S| + 1/2 sum_d w_d^2 r_d^T S^-1 r_d - k sum_d log w_d + k D/2 log 2 pi,
  //   R = T - B^T K^-1 Y
  // which equals L_joint([Y; T]) - L_joint(Y) exactly [Rasmussen & Williams 2006, eq. A.6]. Gradients:
  //   G_S = 1/2 (D S^-1 - S^-1 R W^2 R^T S^-1),  dL/dC = G_S,  dL/dT = S^-1 R W^2,
  //   dL/dB = -K^-1 Y (dL/dT)^T - 2 K^-1 B G_S.
  // Throws Error(kNumeric) when S is not positive definite even with jitter.
  double ConditionalNll(const MatrixXd& b, const MatrixXd& c, const MatrixXd& t, const VectorXd& w,
                        ConditionalGradient* grad, JitterLog* jitter) const;

  int size() const { return static_cast<int>(inputs_[0].rows()); }
  bool sparse() const { return sparse_; }
  const Inputs& inputs() const { return inputs_; }
  const MatrixXd& targets() const { return targets_; }
  const MatrixXd& factor() const { return factor_; }    // L, lower triangle (exact only)
  const MatrixXd& weights() const { return weights_; }  // K^-1 Y
  double noise_variance() const { return noise_; }
  const Covariance& covariance() const { return *covariance_; }

 private:
  std::shared_ptr<const Covariance> covariance_;
  double noise_ = 0.0;
  Inputs inputs_;
  MatrixXd targets_;
  MatrixXd factor_;    // L
  MatrixXd whitened_;  // L^-1 Y
  MatrixXd weights_;   // K^-1 Y = L^-T L^-1 Y (sparse: A^-1 K_uf Lambda^-1 Y)
  // Sparse state.
  void Refresh(JitterLog* jitter);
  bool sparse_ = false;
  Approximation type_ = Approximation::kExact;
  MatrixXd luu_;  // L_uu (K_uu with the inducing jitter)
  MatrixXd a_;    // A
  MatrixXd by_;   // K_uf Lambda^-1 Y
  MatrixXd p_;    // K_uu^-1 - A^-1
};

// Posterior of the mapping of a model at query inputs, in normalised feature units.
struct Posterior {
  MatrixXd mean;      // M x D
  MatrixXd variance;  // M x D: w_d^-2 var(x*), of the latent function (empty unless asked for)
  VectorXd noise;     // D: w_d^-2 beta^-1, to add for the predictive variance of a new observation
  // variance + noise: the predictive variance of an observed pose.
  MatrixXd PredictiveVariance() const;
};

// The mapping GP of a trained model [WFH07 eq. 15]: k_d = w_d^-2 (prod_f k_f + beta^-1 delta), so one
// factorisation of K = prod_f K_f + beta^-1 I serves every output (w_d cancels in the mean and
// scales the variance).
class MappingPosterior {
 public:
  // Conditioned on the model's training points.
  MappingPosterior(const Model& model, JitterLog* jitter);

  // Further observed frames: inputs per factor (k rows each) and normalised features (k x D).
  void Condition(const Inputs& inputs, const MatrixXd& y_normalised, JitterLog* jitter);

  // Without `with_variance` the variance is left empty (it costs M n^2 flops, the mean 2 M n D).
  // With `column` >= 0 only that output's mean is computed (M x 1). Error(kUsage) for inputs of the
  // wrong shape.
  Posterior At(const Inputs& queries, bool with_variance = true, int column = -1) const;

  // -log p(Y' | inputs, observed) of k frames with the given inputs (k rows per factor): the joint
  // Gaussian conditional of ConditionalNll with B, C from the product kernel. With y == nullptr the
  // frames are at their posterior mean (R = 0, so only D/2 log|S| - k sum_d log w_d + const remains:
  // the mapping part of -log p(X', Y') maximised over Y' [Wang et al. 2006, sec. 3.1]).
  // d_inputs, when non-null, receives dL/d(inputs) per factor (k x dim_f).
  double FramesNll(const Inputs& inputs, const MatrixXd* y, Inputs* d_inputs, JitterLog* jitter) const;

  // The same frames each on their own: sum_t -log p(y'_t | x'_t, observed), every frame's
  // predictive density without the others' (the likelihood GPLVM inference and GPDM tracking
  // maximise for new poses [Lawrence 2005, sec. 6; Urtasun et al. 2006a]). Equal to the sum of
  // FramesNll over single frames, in one pass: for frame t, s_t = c_tt - b_t^T K^-1 b_t and
  // r_t = y_t - b_t^T K^-1 Y,
  //   L_t = D/2 log s_t + sum_d w_d^2 r_td^2 / (2 s_t) - sum_d log w_d + D/2 log 2 pi,
  //   dL/ds_t = D / (2 s_t) - sum_d w_d^2 r_td^2 / (2 s_t^2),   dL/dr_t = W^2 r_t / s_t,
  //   dL/db_t = -K^-1 Y (dL/dr_t)^T - 2 (dL/ds_t) K^-1 b_t,     dL/dc_tt = dL/ds_t.
  double IndependentFramesNll(const Inputs& inputs, const MatrixXd* y, Inputs* d_inputs, JitterLog* jitter) const;

  const GpPosterior& gp() const { return gp_; }
  const VectorXd& w() const { return w_; }

 private:
  // Upstream gradients with respect to B and C pushed through the product kernel to every factor's
  // inputs (product rule).
  void InputGradients(const Inputs& inputs, const std::vector<MatrixXd>& bf, const std::vector<MatrixXd>& cf,
                      const MatrixXd& d_b, const MatrixXd& d_c, Inputs* d_inputs) const;
  void CheckShape(const Inputs& inputs) const;

  std::shared_ptr<const ProductCovariance> covariance_;
  std::vector<std::string> factor_names_;
  std::vector<int> dims_;
  VectorXd w_;
  double beta_ = 1.0;
  GpPosterior gp_;
};

// The GPDM dynamics GP x_{t+1} = h(x_t) of a model [WFH07 eq. 16; Wang et al. 2006], conditioned on
// the training transitions (x_t, x_{t+1}) inside each clip, and optionally on the transitions of
// further observed trajectories.
class DynamicsPosterior {
 public:
  DynamicsPosterior(const Model& model, JitterLog* jitter);

  // Adds the transitions of a trajectory (rows x_1 .. x_k, k >= 2).
  void Condition(const MatrixXd& trajectory, JitterLog* jitter);

  // Mean prediction x_{t+1} = k_X(x_t, X_in) K_X^-1 X_out [Wang et al. 2006].
  Eigen::RowVectorXd MeanStep(const Eigen::RowVectorXd& x) const;

  // -log p(x_out | x_in, observed transitions): the joint Gaussian conditional of the outputs of k
  // new transitions (rows of x_in -> rows of x_out), with dL/dx_in and dL/dx_out when non-null.
  double TransitionNll(const MatrixXd& x_in, const MatrixXd& x_out, MatrixXd* d_in, MatrixXd* d_out,
                       JitterLog* jitter) const;

  // A whole new trajectory x (k x q): TransitionNll of its k - 1 transitions plus x_1 ~ N(0, I)
  // [Wang et al. 2006, eq. 8 with the new clip appended]; equals L_X(clips + new) - L_X(clips)
  // while the posterior holds only the training transitions.
  double TrajectoryNll(const MatrixXd& x, MatrixXd* dx, JitterLog* jitter) const;

  const GpPosterior& gp() const { return gp_; }

 private:
  std::shared_ptr<const DynamicsCovariance> covariance_;
  GpPosterior gp_;
};

// The training points' own inputs (Model::Points of every factor).
Inputs TrainingInputs(const Model& model);

// The inputs of k frames with constant style vectors (per factor; empty for the content factor)
// and the given content rows (k x q).
Inputs FrameInputs(const Model& model, const std::vector<VectorXd>& style, const MatrixXd& content);

// MappingPosterior(model).At(queries, ...): the posterior conditioned on the training set only.
Posterior PredictAt(const Model& model, const Inputs& queries, bool with_variance = true, int column = -1);

}  // namespace mfgp::model
