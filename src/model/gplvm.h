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

// A clip's (block's) terms of a sparse term: its value and its share of the gradient (d_points:
// the block's frames; the shared parameters' entries: its frames' terms). The statistics' terms
// come as one more part, with empty d_points.
struct MappingPart {
  double value = 0.0;
  MappingGradient grad;
};

// Rows [start, start + rows) of a rank's frames: one clip.
struct RowBlock {
  Eigen::Index start = 0, rows = 0;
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
  // y and points: this rank's frames (every frame in one process), `blocks` their clips, `clips` the
  // number of clips over all the ranks. Fills one part per block and, with `root_part`, the
  // statistics' part `root` (sparse.h). L_Y is the sum of all the parts' values over the ranks.
  // Every rank calls it together.
  void Evaluate(Approximation type, const MatrixXd& y, const std::vector<MatrixXd>& points,
                const std::vector<RowBlock>& blocks, int clips, const std::vector<MatrixXd>& inducing,
                const std::vector<KernelType>& kernels, const std::vector<double>& gamma, double beta,
                const VectorXd& w, bool gradient, bool root_part, std::vector<MappingPart>* parts, MappingPart* root,
                JitterLog* jitter, Collective* collective = nullptr);

 private:
  // dL/dU_f and dL/dlog gamma_f through K_uu from an upstream dL/dK_uu (the product rule over the
  // factors' K_uu), added to `grad`.
  void AddKuuGradient(const MatrixXd& d_kuu, std::size_t f, const std::vector<MatrixXd>& inducing,
                      const std::vector<KernelType>& kernels, const std::vector<double>& gamma, MatrixXd* d_inducing,
                      double* d_log_gamma);
  SparseGaussian core_;
  std::vector<MatrixXd> self_;
  std::vector<SparseBlock> blocks_;
  std::vector<std::vector<MatrixXd>> points_, cross_;  // per block, per factor
  std::vector<std::vector<VectorXd>> diag_;
  SparseResult result_;
};

}  // namespace mfgp::model
