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

namespace mfgp::eval {

struct ConditionalGradient {
  Eigen::MatrixXd d_b, d_c, d_t;
};

// `w` empty means all w_d = 1. `grad` may be null.
double ConditionalTerm(const Eigen::MatrixXd& kinv, const Eigen::MatrixXd& z, const Eigen::MatrixXd& b,
                       const Eigen::MatrixXd& c, const Eigen::MatrixXd& t, const Eigen::VectorXd& w,
                       ConditionalGradient* grad);

}  // namespace mfgp::eval
