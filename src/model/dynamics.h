// Content dynamics [WFH07 sec. 3]: the GPDM term (x_t = h(x_{t-1}) + noise, h a GP with a
// linear + RBF kernel [Wang et al. 2006]) and the CDM circle (model.h, CircleContent).
//
// GPDM, for the content X of several clips (transitions never cross clips):
//   X_in = rows x_1 .. x_{T-1} of every clip, X_out = rows x_2 .. x_T, N_X rows in all;
//   K_X(x, x') = a1 exp(-a2/2 |x - x'|^2) + a3 x^T x' + a4^-1 delta      [Wang et al. 2006, eq. 11]
//   L_X = q/2 log|K_X| + 1/2 tr(K_X^-1 X_out X_out^T) + 1/2 sum_clips |x_1|^2
//         + (N_X + clips) q/2 log 2 pi                                    [Wang et al. 2006, eq. 8]
// (x_1 of each clip ~ N(0, I)). Gradient: dL/dX_out = K_X^-1 X_out; G_X = dL/dK_X =
// 1/2 (q K_X^-1 - K_X^-1 X_out X_out^T K_X^-1), pushed through the kernel to X_in and log a_k.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/data.h"
#include "model/linalg.h"
#include "model/sparse.h"

namespace mfgp::model {

// The GPDM's transitions inside each clip: X_in = rows x_1 .. x_{T-1}, X_out = rows x_2 .. x_T of
// every clip, stacked (transitions never cross clips). Returns 1/2 sum_clips |x_1|^2, the first
// points' N(0, I) prior term [Wang et al. 2006, eq. 8].
double SplitTransitions(const MatrixXd& x, const std::vector<ClipRows>& clips, MatrixXd* x_in, MatrixXd* x_out);

class GpdmTerm {
 public:
  // x: N x q content of all training points; clips give the rows of each clip. Returns L_X;
  // when dx is non-null fills dL/dx (N x q) and dL/dlog a_k.
  double Evaluate(const MatrixXd& x, const std::vector<ClipRows>& clips, const double alpha[4], MatrixXd* dx,
                  double d_log_alpha[4], JitterLog* jitter);

 private:
  MatrixXd x_in_, x_out_, rbf_, k_, kinv_, a_, g_, h_, scratch_, d_in_;
};

// The GPDM term with inducing inputs Z (M_X x q) in the content space (sparse.h):
//   K_uu = a1 R(Z, Z) + a3 Z Z^T,  K_uf = a1 R(Z, X_in) + a3 Z X_in^T,  k_ii = a1 + a3 |x_i|^2,
//   L_X = SparseGaussian(K_uu, K_uf, diag, X_out, beta = a4) + 1/2 sum_clips |x_1|^2
//         + clips q/2 log 2 pi                                           [Wang et al. 2006, eq. 8]
// Gradients reach X_in (through K_uf and the diagonal), X_out (dL/dY), Z and log a_k.
// A clip's terms of the sparse GPDM term (its transitions, its first point's prior), or the
// statistics' terms (dx empty).
struct DynamicsPart {
  double value = 0.0;
  MatrixXd dx;  // the clip's rows (length x q)
  MatrixXd dz;  // M_X x q
  double d_log_alpha[4] = {0, 0, 0, 0};
};

class SparseGpdmTerm {
 public:
  // x: every row of the content; `clips`: this rank's (every clip in one process), `total` the
  // number of clips over all the ranks. Fills one part per clip and, with `root_part`, the
  // statistics' part (sparse.h). L_X is the sum of every part's value over the ranks. Every rank
  // calls it together.
  void Evaluate(Approximation type, const MatrixXd& x, const std::vector<ClipRows>& clips, int total, const MatrixXd& z,
                const double alpha[4], bool gradient, bool root_part, std::vector<DynamicsPart>* parts,
                DynamicsPart* root, JitterLog* jitter, Collective* collective = nullptr);

 private:
  // dL/dZ and dL/dlog a_k through K_uu from an upstream dL/dK_uu, added to `part`.
  void AddKuuGradient(const MatrixXd& h_uu, const MatrixXd& z, const double alpha[4], DynamicsPart* part) const;
  SparseGaussian core_;
  SparseResult result_;
  std::vector<SparseBlock> blocks_;
  std::vector<MatrixXd> x_in_, r_uf_, lin_uf_;  // per clip
  MatrixXd r_uu_, lin_uu_;
};

// Chain rule of the CDM circle: from dL/dx (N x 2) to dL/dtheta0 and dL/ddtheta per clip,
// written as [theta0_c, dtheta_c] pairs into `d_phase` (2 per clip).
void CircleBackprop(const std::vector<double>& theta0, const std::vector<double>& dtheta,
                    const std::vector<ClipRows>& clips, const MatrixXd& dx, double* d_phase);

}  // namespace mfgp::model
