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

namespace mfgp::model {

struct MappingGradient {
  std::vector<MatrixXd> d_points;   // per factor, N x dim
  std::vector<double> d_log_gamma;  // per factor (RBF)
  double d_log_beta = 0.0;
  VectorXd d_log_w;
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

}  // namespace mfgp::model
