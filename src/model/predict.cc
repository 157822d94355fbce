#include "model/predict.h"

#include "core/error.h"
#include "model/kernels.h"
#include "model/linalg.h"

namespace mfgp::model {

std::vector<MatrixXd> TrainingInputs(const Model& model) {
  std::vector<MatrixXd> points;
  for (std::size_t f = 0; f < model.config.factors.size(); ++f) points.push_back(model.Points(static_cast<int>(f)));
  return points;
}

Predictor::Predictor(const Model& model) : model_(model), train_(TrainingInputs(model)) {
  factor_ = MatrixXd::Ones(train_[0].rows(), train_[0].rows());
  for (std::size_t f = 0; f < train_.size(); ++f) {
    factor_.array() *= CrossKernel(model.config.factors[f].kernel, model.hyper.gamma[f], train_[f], train_[f]).array();
  }
  factor_.diagonal().array() += 1.0 / model.hyper.beta;
  FactoriseWithJitter(&factor_, nullptr);
  // K^-1 Y for the mean [WFH07 eq. 6]
  alpha_ = model.data.y;
  SolveWithFactor(factor_, &alpha_);
}

Posterior Predictor::At(const std::vector<MatrixXd>& points, bool with_variance, int column) const {
  const std::size_t m = model_.config.factors.size();
  if (points.size() != m) throw Error(ErrorKind::kUsage, "", "one input matrix per factor is needed");
  if (column >= model_.data.num_dims()) throw Error(ErrorKind::kUsage, "", "no output column " + std::to_string(column));
  const Eigen::Index queries = points[0].rows();
  MatrixXd ks = MatrixXd::Ones(queries, train_[0].rows());
  VectorXd kss = VectorXd::Ones(queries);
  for (std::size_t f = 0; f < m; ++f) {
    const FactorConfig& fc = model_.config.factors[f];
    if (points[f].cols() != train_[f].cols() || points[f].rows() != queries) {
      throw Error(ErrorKind::kUsage, "", "query inputs of factor '" + fc.name + "' have the wrong shape");
    }
    ks.array() *= CrossKernel(fc.kernel, model_.hyper.gamma[f], points[f], train_[f]).array();
    if (fc.kernel == KernelType::kLinear) kss.array() *= points[f].rowwise().squaredNorm().array();
  }
  Posterior out;
  // mean = K*^T K^-1 Y  [WFH07 eq. 6]
  out.mean = column >= 0 ? MatrixXd(ks * alpha_.col(column)) : MatrixXd(ks * alpha_);
  if (!with_variance) return out;
  // var = k** - k*^T K^-1 k*  [WFH07 eq. 7], per output scaled by w_d^-2
  MatrixXd v = ks.transpose();
  factor_.triangularView<Eigen::Lower>().solveInPlace(v);
  const VectorXd reduction = v.colwise().squaredNorm().transpose();
  const VectorXd f_var = (kss - reduction).cwiseMax(0.0);
  out.variance = f_var * model_.hyper.w.array().square().inverse().matrix().transpose();
  return out;
}

Posterior PredictAt(const Model& model, const std::vector<MatrixXd>& points, bool with_variance, int column) {
  return Predictor(model).At(points, with_variance, column);
}

}  // namespace mfgp::model
