// The GPLVM likelihood term of the multifactor model [WFH07 eq. 13-15] over all D outputs, with
// its analytic gradient.
//
//   K   = prod_f K_f + beta^-1 I                                 [WFH07 eq. 14]
//   L_Y = D/2 log|K| + 1/2 sum_d w_d^2 y_d^T K^-1 y_d - N sum_d log w_d + N D/2 log 2 pi
// (y_d ~ N(0, w_d^-2 K) independently per output, [WFH07 eq. 15; Grochow et al. 2004]).
// Gradient: G = dL_Y/dK = 1/2 (D K^-1 - K^-1 Y W^2 Y^T K^-1); for factor f the upstream matrix
// is G o prod_{g != f} K_g (product rule of eq. 14); dL/dlog beta = -beta^-1 tr G;
// dL/dlog w_d = w_d^2 y_d^T K^-1 y_d - N.
// One Cholesky per evaluation serves all D outputs.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/kernels.h"
#include "model/linalg.h"
#include "model/sparse.h"

namespace mfgp::model {

struct MappingGradient {
  std::vector<MatrixXd> d_points;   // per factor, N x dim
  std::vector<double> d_log_gamma;  // per factor (RBF)
  double d_log_beta = 0.0;
  VectorXd d_log_w;
  std::vector<MatrixXd> d_inducing;  // sparse only: per factor, M x dim
};

class MappingTerm {
 public:
  // points[f]: N x dim_f; gamma[f] used for RBF factors. Returns L_Y; fills `grad` when non-null.
  double Evaluate(const MatrixXd& y, const std::vector<MatrixXd>& points, const std::vector<KernelType>& kernels,
                  const std::vector<double>& gamma, double beta, const VectorXd& w, MappingGradient* grad,
                  JitterLog* jitter);

 private:
  std::vector<MatrixXd> factor_k_;
  MatrixXd k_, kinv_, z_, g_, h_, a_;
};

// The same likelihood with inducing points (sparse.h): every output d scaled, y~_d = w_d y_d ~
// N(0, Q + Lambda) with the product kernel of [WFH07 eq. 14] in K_uu, K_uf and diag K_ff:
//   K_uf = prod_f k_f(U_f, X_f),  K_uu = prod_f k_f(U_f, U_f),  k_ii = prod_f k_f(x_fi, x_fi)
//   L_Y = SparseGaussian(K_uu, K_uf, diag K_ff, Y W) - N sum_d log w_d
// where U_f is factor f's column block of the M inducing inputs (each inducing point has its own
// value of every factor). Gradients by the product rule as in the exact term; dL/dlog w_d =
// y~_d^T alpha_d - N.
class SparseMappingTerm {
 public:
  // With a collective, y and points are this rank's frames: the value and the gradients of the
  // shared parameters are this rank's share (sparse.h), d_points its frames'.
  double Evaluate(Approximation type, const MatrixXd& y, const std::vector<MatrixXd>& points,
                  const std::vector<MatrixXd>& inducing, const std::vector<KernelType>& kernels,
                  const std::vector<double>& gamma, double beta, const VectorXd& w, MappingGradient* grad,
                  JitterLog* jitter, Collective* collective = nullptr);

 private:
  SparseGaussian core_;
  std::vector<MatrixXd> cross_, self_;
  std::vector<VectorXd> diag_;
  SparseGradient g_;
};

}  // namespace mfgp::model
