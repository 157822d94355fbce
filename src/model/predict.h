// GP posterior of a trained model at new factor inputs [WFH07 eq. 5-8 with the kernel of eq. 15]:
//   mean_d(x*) = k*^T K^-1 y_d,   var_d(x*) = w_d^-2 (k(x*, x*) - k*^T K^-1 k*)
// where k* holds the product kernel between x* and the training points (w_d cancels in the mean).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "model/model.h"

namespace mfgp::model {

struct Posterior {
  MatrixXd mean;      // M x D, normalised feature units
  MatrixXd variance;  // M x D, of the latent function (add w_d^-2 / beta for a new observation)
};

// points[f]: M x dim_f inputs of factor f at the query points.
Posterior PredictAt(const Model& model, const std::vector<MatrixXd>& points);

// The training points' own inputs (Model::Points of every factor).
std::vector<MatrixXd> TrainingInputs(const Model& model);

}  // namespace mfgp::model
