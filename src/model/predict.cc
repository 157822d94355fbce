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

Posterior PredictAt(const Model& model, const std::vector<MatrixXd>& points) {
  const std::size_t m = model.config.factors.size();
  if (points.size() != m) throw Error(ErrorKind::kUsage, "", "one input matrix per factor is needed");
  const std::vector<MatrixXd> train = TrainingInputs(model);
  const Eigen::Index queries = points[0].rows();
  MatrixXd k = MatrixXd::Ones(train[0].rows(), train[0].rows());
  MatrixXd ks = MatrixXd::Ones(queries, train[0].rows());
  VectorXd kss = VectorXd::Ones(queries);
  for (std::size_t f = 0; f < m; ++f) {
    const FactorConfig& fc = model.config.factors[f];
    if (points[f].cols() != train[f].cols() || points[f].rows() != queries) {
      throw Error(ErrorKind::kUsage, "", "query inputs of factor '" + fc.name + "' have the wrong shape");
    }
    const double gamma = model.hyper.gamma[f];
    k.array() *= CrossKernel(fc.kernel, gamma, train[f], train[f]).array();
    ks.array() *= CrossKernel(fc.kernel, gamma, points[f], train[f]).array();
    if (fc.kernel == KernelType::kLinear) kss.array() *= points[f].rowwise().squaredNorm().array();
  }
  k.diagonal().array() += 1.0 / model.hyper.beta;
  FactoriseWithJitter(&k, nullptr);
  // mean = K*^T K^-1 Y  [WFH07 eq. 6]
  MatrixXd alpha = model.data.y;
  SolveWithFactor(k, &alpha);
  Posterior out;
  out.mean = ks * alpha;
  // var = k** - k*^T K^-1 k*  [WFH07 eq. 7], per output scaled by w_d^-2
  MatrixXd v = ks.transpose();
  k.triangularView<Eigen::Lower>().solveInPlace(v);
  const VectorXd reduction = v.colwise().squaredNorm().transpose();
  const VectorXd f_var = (kss - reduction).cwiseMax(0.0);
  out.variance = f_var * model.hyper.w.array().square().inverse().matrix().transpose();
  return out;
}

}  // namespace mfgp::model
