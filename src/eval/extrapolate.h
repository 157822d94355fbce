// Extrapolation of an inferred clip [WFH07 sec. 4.1]: the content continues by the model's
// dynamics (GPDM / B-GPDM: mean prediction x_{t+1} = k_X(x_t)^T K_X^-1 X_out of the learned
// dynamics GP [Wang et al. 2006]; CDM: linear steps in phase, theta_t = theta0 + t dtheta; no
// dynamics: the last content held), with the style fixed; poses are the GP posterior mean at
// (style, x_t), with the predictive variance. With InferenceOptions::optimise_dynamics the GPDM's
// future content is then optimised under the joint dynamics distribution of the new trajectory
// (given part held), starting from the mean prediction.
#pragma once

#include <ceres/first_order_function.h>

#include "eval/conditional.h"
#include "eval/inference.h"
#include "model/predict.h"

namespace mfgp::eval {

struct Extrapolation {
  MatrixXd content;   // predict x dim: content of the predicted frames
  MatrixXd mean;      // predict x D, normalised feature units
  MatrixXd variance;  // predict x D
};

// Frames given .. given + predict - 1 of a clip whose first `given` frames were inferred.
Extrapolation Extrapolate(const model::Model& model, const InferredClip& clip, int given, int predict,
                          bool optimise_dynamics = false, int max_iterations = 300);

// -log p(content of the whole new trajectory) with the first `fixed` rows held: the objective of
// the joint-dynamics extrapolation, as a function of the remaining rows (row-major).
class FutureDynamicsObjective : public ceres::FirstOrderFunction {
 public:
  FutureDynamicsObjective(const model::Model& model, const MatrixXd& fixed_rows, int future_rows);
  bool Evaluate(const double* p, double* cost, double* gradient) const override;
  int NumParameters() const override { return future_ * static_cast<int>(fixed_.cols()); }
  MatrixXd Trajectory(const double* p) const;

 private:
  GpdmConditional dynamics_;
  MatrixXd fixed_;
  int future_;
};

// Poses at given content rows with the clip's style (the posterior mean of the reconstruction).
model::Posterior PosesAt(const model::Model& model, const InferredClip& clip, const MatrixXd& content);

}  // namespace mfgp::eval
