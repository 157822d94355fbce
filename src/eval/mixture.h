// A predictive distribution that is a weighted mixture of Gaussians per predicted value (frames x D
// matrices of means and variances): the Monte Carlo content samples of one model, the members of
// an ensemble, or both. What is reported of it is its first two moments, by the law of total
// variance:
//   mean = sum_k p_k m_k,   variance = sum_k p_k (v_k + m_k^2) - mean^2 = sum_k p_k v_k + sum_k p_k (m_k - mean)^2
// with p_k = w_k / sum_j w_j. The mean minimises the expected squared error under the mixture; the
// calibration figures (protocol.h) read the Gaussian with these moments.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace mfgp::eval {

class GaussianMixture {
 public:
  // One component; every component has the shape of the first. Error(kUsage) on a shape mismatch,
  // a negative or non-finite weight.
  void Add(const Eigen::MatrixXd& mean, const Eigen::MatrixXd& variance, double weight = 1.0);
  // Every component of `other`, its weights scaled so that `other` weighs `weight` in all.
  void AddMixture(const GaussianMixture& other, double weight = 1.0);

  int size() const { return static_cast<int>(means_.size()); }
  bool empty() const { return means_.empty(); }
  // Error(kUsage) when empty or every weight is 0.
  Eigen::MatrixXd Mean() const;
  Eigen::MatrixXd Variance() const;  // sum_k p_k v_k + sum_k p_k (m_k - mean)^2 (two passes)

  const std::vector<Eigen::MatrixXd>& means() const { return means_; }
  const std::vector<Eigen::MatrixXd>& variances() const { return variances_; }
  const std::vector<double>& weights() const { return weights_; }

 private:
  double TotalWeight() const;
  std::vector<Eigen::MatrixXd> means_, variances_;
  std::vector<double> weights_;
};

}  // namespace mfgp::eval
