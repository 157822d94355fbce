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
#include "core/split_sum.h"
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

// One clip's frames (a block): its columns of K_uf, k(x_i, x_i) and rows of Y (scaled).
//
// Blocks make a shared evaluation equal to the one-process one to the last bit (docs/mpi.md):
// every sum over frames is a sum over blocks of a block's own terms, each computed on matrices of
// that block alone (so the same operations on the same shapes whichever rank holds it; Eigen's
// products and vectorised exp round differently for other shapes and offsets), combined by
// core/split_sum.h, whose sums do not depend on the order or the split.
struct SparseBlock {
  MatrixXd kuf;    // M x n
  VectorXd kdiag;  // n
  MatrixXd y;      // n x D
};

// A block's terms of L and of its gradient.
struct SparseBlockPart {
  double value = 0.0;
  MatrixXd d_kuf;    // M x n
  VectorXd d_kdiag;  // n: dL/dk(x_i, x_i) (zero for dtc)
  MatrixXd d_y;      // n x D
  double d_log_beta = 0.0;
};

struct SparseResult {
  std::vector<SparseBlockPart> blocks;
  // The terms of the summed statistics (log|B|, the quadratic form through B^-1, and their
  // gradients): computed where asked (the root of a shared evaluation, or the one process).
  double value = 0.0;
  MatrixXd d_kuu;  // M x M, symmetric
  double d_log_beta = 0.0;
};

class SparseGaussian {
 public:
  // kuu: M x M without jitter (added here); blocks: this rank's clips (every clip in one process),
  // `clips` their number over all the ranks; beta: noise precision. L (plus N D/2 log 2 pi) is the
  // sum of every block's value and the statistics' value. The statistics V Lambda^-1 V^T and
  // V Lambda^-1 Y are summed over every rank's blocks (core/split_sum.h; the collective may be
  // null). `root_part`: compute the statistics' terms (value, d_kuu, d_log_beta); the blocks'
  // gradients need no root part. Error(kNumeric) on a failed factor, on every rank together.
  // Every rank must call it together.
  void Evaluate(Approximation type, const MatrixXd& kuu, const std::vector<SparseBlock>& blocks, int clips, double beta,
                bool gradient, bool root_part, SparseResult* result, JitterLog* jitter,
                Collective* collective = nullptr);

 private:
  // The whitened statistics over every rank's blocks into s_ (lower triangle) and c_.
  void SumStatistics(const std::vector<SparseBlock>& blocks, int clips, bool fitc, double beta, Collective* collective);
  // fitc: heteroscedastic Lambda; the frames' part of dL/dK_uu is a second sum over the blocks
  // (to the root), so that the kernel's chain rule runs once.
  void EvaluateFitc(const std::vector<SparseBlock>& blocks, int clips, double beta, bool gradient, bool root_part,
                    SparseResult* result, JitterLog* jitter, Collective* collective);
  SplitSum sum_;
  std::vector<double> packed_;
  std::vector<MatrixXd> v_;               // per block V = L_uu^-1 K_uf
  std::vector<VectorXd> lambda_, inv_l_;  // fitc, per block
  std::vector<MatrixXd> u_;               // fitc, per block: K_uu^-1 K_uf
  MatrixXd luu_, linv_, s_, c_, e_, b_, lb_, ba_, binv_, ainv_, kinv_;
};

}  // namespace mfgp::model
