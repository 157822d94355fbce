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

// The training factorisation (K = L L^T and K^-1 Y), once, for any number of queries.
class Predictor {
 public:
  explicit Predictor(const Model& model);
  // points[f]: M x dim_f inputs of factor f at the query points. Without `with_variance` the
  // variance is left empty (it costs M N^2 flops, the mean 2 M N D). With `column` >= 0 only
  // that output's mean is computed (M x 1, normalised units of that column).
  Posterior At(const std::vector<MatrixXd>& points, bool with_variance = true, int column = -1) const;

 private:
  const Model& model_;
  std::vector<MatrixXd> train_;
  MatrixXd factor_;  // L (lower triangle)
  MatrixXd alpha_;   // K^-1 Y
};

// Predictor(model).At(points, ...).
Posterior PredictAt(const Model& model, const std::vector<MatrixXd>& points, bool with_variance = true, int column = -1);

// The training points' own inputs (Model::Points of every factor).
std::vector<MatrixXd> TrainingInputs(const Model& model);

}  // namespace mfgp::model
