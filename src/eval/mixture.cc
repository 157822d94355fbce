#include "eval/mixture.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace mfgp::eval {

void GaussianMixture::Add(const Eigen::MatrixXd& mean, const Eigen::MatrixXd& variance, double weight) {
  if (!(weight >= 0) || !std::isfinite(weight)) {
    throw Error(ErrorKind::kInternal, "", "a mixture weight must be finite and >= 0");
  }
  if (mean.rows() != variance.rows() || mean.cols() != variance.cols() ||
      (!means_.empty() && (mean.rows() != means_[0].rows() || mean.cols() != means_[0].cols()))) {
    throw Error(ErrorKind::kInternal, "",
                "a mixture component of " + std::to_string(mean.rows()) + " x " + std::to_string(mean.cols()) +
                    " does not match the mixture's shape");
  }
  means_.push_back(mean);
  variances_.push_back(variance);
  weights_.push_back(weight);
}

void GaussianMixture::AddMixture(const GaussianMixture& other, double weight) {
  const double total = other.TotalWeight();
  for (int k = 0; k < other.size(); ++k) {
    Add(other.means_[static_cast<std::size_t>(k)], other.variances_[static_cast<std::size_t>(k)],
        weight * other.weights_[static_cast<std::size_t>(k)] / total);
  }
}

double GaussianMixture::TotalWeight() const {
  double total = 0.0;
  for (double w : weights_) total += w;
  if (means_.empty() || !(total > 0)) throw Error(ErrorKind::kInternal, "", "the mixture has no weighted component");
  return total;
}

Eigen::MatrixXd GaussianMixture::Mean() const {
  const double total = TotalWeight();
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(means_[0].rows(), means_[0].cols());
  for (std::size_t k = 0; k < means_.size(); ++k) mean += (weights_[k] / total) * means_[k];  // sum_k p_k m_k
  return mean;
}

Eigen::MatrixXd GaussianMixture::Variance() const {
  const double total = TotalWeight();
  const Eigen::MatrixXd mean = Mean();
  Eigen::MatrixXd var = Eigen::MatrixXd::Zero(mean.rows(), mean.cols());
  // Law of total variance: E[v] + Var[m], the second as sum_k p_k (m_k - mean)^2 (no cancellation).
  for (std::size_t k = 0; k < means_.size(); ++k) {
    var += (weights_[k] / total) * (variances_[k].array() + (means_[k] - mean).array().square()).matrix();
  }
  return var;
}

}  // namespace mfgp::eval
