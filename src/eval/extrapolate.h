// Extrapolation of an inferred clip [WFH07 sec. 4.1]: the content continues by the model's
// dynamics (GPDM / B-GPDM: mean prediction x_{t+1} = k_X(x_t)^T K_X^-1 X_out of the learned
// dynamics GP [Wang et al. 2006]; CDM: linear steps in phase, theta_t = theta0 + t dtheta; no
// dynamics: the last content held), with the style fixed; poses are the GP posterior mean at
// (style, x_t), with the predictive variance.
#pragma once

#include "eval/inference.h"
#include "model/predict.h"

namespace mfgp::eval {

struct Extrapolation {
  MatrixXd content;   // predict x dim: content of the predicted frames
  MatrixXd mean;      // predict x D, normalised feature units
  MatrixXd variance;  // predict x D
};

// Frames given .. given + predict - 1 of a clip whose first `given` frames were inferred.
Extrapolation Extrapolate(const model::Model& model, const InferredClip& clip, int given, int predict);

// Poses at given content rows with the clip's style (the posterior mean of the reconstruction).
model::Posterior PosesAt(const model::Model& model, const InferredClip& clip, const MatrixXd& content);

}  // namespace mfgp::eval
