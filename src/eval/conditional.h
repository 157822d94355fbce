// The Gaussian conditional of new GP outputs given the training set, with its gradient: the part of
// the joint negative log-likelihood that depends on new points [WFH07 eq. 5-8, jointly over the
// new points]. For training kernel K (inverse Kinv), cross-kernel B (N x k), new-point kernel C
// (k x k, with its noise), training targets Y (Z = Kinv Y) and new targets T (k x D):
//   S = C - B^T Kinv B,   R = T - B^T Z
//   L = D/2 log|S| + 1/2 sum_d w_d^2 r_d^T S^-1 r_d - k sum_d log w_d + k D/2 log 2 pi
// which equals L_joint([Y; T]) - L_joint(Y) exactly. Gradients:
//   G_S = dL/dS = 1/2 (D S^-1 - S^-1 R W^2 R^T S^-1),   dL/dR = S^-1 R W^2
//   dL/dC = G_S,   dL/dB = -Z (dL/dR)^T - 2 Kinv B G_S,   dL/dT = dL/dR.
#pragma once

#include <Eigen/Core>

#include "model/kernels.h"
#include "model/model.h"

namespace mfgp::eval {

struct ConditionalGradient {
  Eigen::MatrixXd d_b, d_c, d_t;
};

// `w` empty means all w_d = 1. `grad` may be null.
double ConditionalTerm(const Eigen::MatrixXd& kinv, const Eigen::MatrixXd& z, const Eigen::MatrixXd& b,
                       const Eigen::MatrixXd& c, const Eigen::MatrixXd& t, const Eigen::VectorXd& w,
                       ConditionalGradient* grad);

// dL/d(new points b) through a cross kernel B = k(a_i, b_j) with upstream H = dL/dB (N x k):
// linear H^T A; RBF gamma (A'^T A - diag(colsum A') B) with A' = H o B  [WFH07 eq. 4].
Eigen::MatrixXd CrossGradient(model::KernelType kernel, double gamma, const Eigen::MatrixXd& a,
                              const Eigen::MatrixXd& b, const Eigen::MatrixXd& k, const Eigen::MatrixXd& h);

// The GPDM dynamics of a new trajectory x (k x q) given the training transitions: the Gaussian
// conditional of x_2..x_k given x_1..x_{k-1} under the learned dynamics GP, plus x_1 ~ N(0, I)
// [Wang et al. 2006, eq. 8 with the new clip appended]; equals L_X(clips + new) - L_X(clips).
class GpdmConditional {
 public:
  explicit GpdmConditional(const model::Model& model);
  double Evaluate(const Eigen::MatrixXd& x, Eigen::MatrixXd* dx) const;
  // Mean prediction of the dynamics GP: k_X(x, X_in)^T K_X^-1 X_out [Wang et al. 2006].
  Eigen::RowVectorXd MeanStep(const Eigen::RowVectorXd& x) const;

 private:
  double alpha_[4];
  Eigen::MatrixXd x_in_, kx_inv_, zx_;  // training X_in, K_X^-1, K_X^-1 X_out
};

}  // namespace mfgp::eval
