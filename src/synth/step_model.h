// The step model of the CDM's synthesis [WFH07 sec. 4.2]: a bilinear map from the style vectors
// (s, g) to the phase step dtheta, fitted to the learned steps of the training clips; it sets the
// cadence (and so the speed) of a new motion.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/config.h"
#include "model/model.h"

namespace mfgp::synth {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Bilinear model of the CDM step sizes [WFH07 sec. 4.2]:
//   dtheta(s, g) = s^T W g = sum_ij W_ij s_i g_j,
// W fitted by least squares to the learned (s_c, g_c, dtheta_c) of the training clips.
//   kFull:      every entry of W, when the clips determine it (the design has full column rank).
//   kSeparable: W = a b^T, dtheta = (a^T s)(b^T g), when they do not (the paper's 6 clips hold 6
//               of the 9 subject-gait pairs): each learned subject a tempo and each learned gait a
//               rate, log |dtheta| = log tempo + log rate fitted by least squares, then a and b the
//               linear functionals that give the learned values their tempo and rate. The observed
//               pairs fix every missing pair as long as they connect every subject and gait. The
//               minimum-norm full W would instead set a missing pair's rate by the accident of
//               how the learned vectors overlap (measured: from -0.32 to +0.24 rad/frame for 02
//               stride over 9 trainings; docs/synthesis.md). Needs rates of one sign; with mixed
//               signs FitBilinear keeps the minimum-norm full W.
enum class StepFit { kFull, kSeparable };
struct BilinearStepModel {
  MatrixXd w;               // dim(s) x dim(g)
  double rms_residual = 0;  // over the training clips, radians per model frame
  int rank = 0;             // rank of the full least-squares design (clips x dim(s) dim(g))
  StepFit fit = StepFit::kFull;
  double Predict(const VectorXd& s, const VectorXd& g) const { return s.dot(w * g); }
};
// Error(kModel) unless the model has CDM dynamics and exactly two style factors not tied to "clip"
// (a per-clip factor is left out of the step model: its trials' rates are the residual).
BilinearStepModel FitStepModel(const model::Model& model);
// The least-squares fit itself: row k of s and g are the pair whose target is target(k). kFull
// when the design has rank dim(s) dim(g), else FitSeparable (if the targets have one sign).
BilinearStepModel FitBilinear(const MatrixXd& s, const MatrixXd& g, const VectorXd& target);
// Every entry of W: the minimum-norm least-squares solution on the design rows vec(s_k g_k^T).
BilinearStepModel FitFullBilinear(const MatrixXd& s, const MatrixXd& g, const VectorXd& target);
// The separable fit (kSeparable above). Rows of s (of g) that are equal are one learned value.
// Error(kModel) when the targets do not all have one sign.
BilinearStepModel FitSeparable(const MatrixXd& s, const MatrixXd& g, const VectorXd& target);

// The factors tied to a clip label or to "clip" (every factor but the content), in configuration
// order.
std::vector<int> TiedFactors(const model::ModelConfig& c);
// The style factors of the bilinear step model: the tied factors that are not per clip (a factor
// tied to "clip" describes one trial, not a style one would choose; its vector defaults to the
// mean of the learned ones).
std::vector<int> StepFactors(const model::ModelConfig& c);

}  // namespace mfgp::synth
