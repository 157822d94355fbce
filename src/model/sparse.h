// Inducing-point (sparse) Gaussian process likelihoods: one factorisation of the M x M inducing
// kernel serves every output, at O(N M^2 + N M D) per evaluation instead of O(N^3).
//
// With inducing inputs U (M points), K_uu = k(U, U), K_uf = k(U, X) (M x N), the Nystrom matrix
// Q = K_fu K_uu^-1 K_uf and D output columns y_d (already scaled by their w_d), the negative log
// likelihood is
//   L = sum_d -log N(y_d | 0, Q + Lambda) + [VFE] D beta/2 tr(K_ff - Q)
// with, after Quinonero-Candela & Rasmussen 2005 [QR05] and Titsias 2009 [T09]:
//   dtc   Lambda = beta^-1 I                                   [QR05 sec. 5; Seeger et al. 2003]
//   vfe   Lambda = beta^-1 I, plus the trace term above         [T09 eq. 9] (a lower bound)
//   fitc  Lambda = diag(K_ff - Q) + beta^-1 I                   [QR05 sec. 6; Snelson & Ghahramani 2006]
// Computed in the whitened basis V = L_uu^-1 K_uf (K_uu = L_uu L_uu^T):
//   B = I + V Lambda^-1 V^T = L_B L_B^T,  log|Q + Lambda| = log|B| + sum_i log Lambda_i,
//   y^T (Q + Lambda)^-1 y = y^T Lambda^-1 y - |L_B^-1 V Lambda^-1 y|^2          (Woodbury)
// Gradients, with A = K_uu + K_uf Lambda^-1 K_fu, alpha = (Q + Lambda)^-1 Y (N x D),
// G = dL/d(Q + Lambda) = 1/2 (D (Q + Lambda)^-1 - alpha alpha^T) never formed (N x N):
//   dL/dK_uf = D A^-1 K_uf Lambda^-1 - (K_uu^-1 K_uf alpha) alpha^T        (= 2 K_uu^-1 K_uf G)
//   dL/dK_uu = -D/2 (K_uu^-1 - A^-1) + 1/2 (K_uu^-1 K_uf alpha)(...)^T      (= -K_uu^-1 K_uf G K_fu K_uu^-1)
//   g_i = G_ii = 1/2 (D [(Q + Lambda)^-1]_ii - |alpha_i|^2),  dL/dY = alpha
//   dL/dlog beta = -beta^-1 sum_i g_i
// plus, for vfe, the trace term's own derivatives (dK_uf: -D beta K_uu^-1 K_uf; dK_uu: D beta/2
// K_uu^-1 K_uf K_fu K_uu^-1; dk_ii: D beta/2; dlog beta: the term itself), and for fitc the
// diagonal's (dK_uf: -2 K_uu^-1 K_uf diag(g); dK_uu: K_uu^-1 K_uf diag(g) K_fu K_uu^-1; dk_ii: g_i).
//
// Jitter: K_uu always carries kInducingJitter * mean(diag K_uu) on its diagonal (inducing points can
// coincide), as part of the sparse model's definition, in training and in the posterior alike; a
// Cholesky that still fails escalates by the policy of linalg.h, counted in the JitterLog.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/collective.h"
#include "model/linalg.h"

namespace mfgp::model {

using Eigen::MatrixXd;
using Eigen::VectorXd;

enum class Approximation { kExact, kVfe, kFitc, kDtc };
const char* ApproximationName(Approximation type);
bool ParseApproximation(const std::string& text, Approximation* type);

inline constexpr double kInducingJitter = 1e-6;

// K_uu plus the fixed inducing jitter (see above).
void AddInducingJitter(MatrixXd* kuu);

// k centres of the rows of x by Lloyd's algorithm from an evenly spaced subset of rows (seeded
// only through the tie-break of empty clusters, which take the row farthest from its centre), at
// most `iterations` sweeps. k <= rows(x).
MatrixXd KMeansCentres(const MatrixXd& x, int k, int iterations = 25);
// Rows round(i (n - 1) / (k - 1)), i = 0..k-1, of x (evenly spaced; all of x when k == rows).
MatrixXd EvenSubset(const MatrixXd& x, int k);

struct SparseGradient {
  MatrixXd d_kuu;    // M x M, symmetric
  MatrixXd d_kuf;    // M x N
  VectorXd d_kdiag;  // N: dL/dk(x_i, x_i) (zero for dtc)
  MatrixXd d_y;      // N x D
  double d_log_beta = 0.0;
};

class SparseGaussian {
 public:
  // kuu: M x M without jitter (added here); kuf: M x N; kdiag: k(x_i, x_i) (N); y: N x D, scaled;
  // beta: noise precision. Returns L above plus N D/2 log 2 pi. Error(kNumeric) on a failed factor.
  // With a collective, the frames (columns of K_uf, rows of Y) are shared among its ranks: the
  // statistics V Lambda^-1 V^T and V Lambda^-1 Y are summed over them (one collective), and the value,
  // d_kuu and d_log_beta returned are this rank's share (their sum over the ranks is the whole; the
  // frames' terms on their own rank, the rest on the root); d_kuf, d_kdiag and d_y are this rank's
  // frames'. Every rank must call it together.
  double Evaluate(Approximation type, const MatrixXd& kuu, const MatrixXd& kuf, const VectorXd& kdiag,
                  const MatrixXd& y, double beta, SparseGradient* grad, JitterLog* jitter,
                  Collective* collective = nullptr);

 private:
  // fitc: heteroscedastic Lambda, computed in the whitened basis V = L_uu^-1 K_uf.
  double EvaluateFitc(const MatrixXd& kuu, const MatrixXd& kuf, const VectorXd& kdiag, const MatrixXd& y, double beta,
                      SparseGradient* grad, JitterLog* jitter, Collective* collective);
  MatrixXd e_, s_;
  std::vector<double> buffer_;
  MatrixXd luu_, linv_, v_, vs_, b_, lb_, ly_, c_, w_, u_, alpha_, ba_, binv_, ainv_, kinv_;
  VectorXd lambda_;
};

}  // namespace mfgp::model
