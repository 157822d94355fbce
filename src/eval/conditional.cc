#include "eval/conditional.h"

#include "model/linalg.h"

namespace mfgp::eval {

namespace {
constexpr double kLog2Pi = 1.8378770664093454836;
}

double ConditionalTerm(const Eigen::MatrixXd& kinv, const Eigen::MatrixXd& z, const Eigen::MatrixXd& b,
                       const Eigen::MatrixXd& c, const Eigen::MatrixXd& t, const Eigen::VectorXd& w,
                       ConditionalGradient* grad) {
  const Eigen::Index k = t.rows();
  const Eigen::Index d = t.cols();
  const Eigen::VectorXd w2 = w.size() == 0 ? Eigen::VectorXd::Ones(d) : Eigen::VectorXd(w.array().square());
  const Eigen::MatrixXd a = kinv * b;  // Kinv B (N x k)
  Eigen::MatrixXd s = c - b.transpose() * a;
  s = 0.5 * (s + s.transpose());
  const Eigen::MatrixXd r = t - b.transpose() * z;
  Eigen::MatrixXd l = s;
  model::FactoriseWithJitter(&l, nullptr);
  Eigen::MatrixXd sr = r;  // S^-1 R
  model::SolveWithFactor(l, &sr);
  const double log_w = w.size() == 0 ? 0.0 : w.array().log().sum();
  const double value = 0.5 * static_cast<double>(d) * model::LogDetFromFactor(l) +
                       0.5 * (r.cwiseProduct(sr) * w2).sum() - static_cast<double>(k) * log_w +
                       0.5 * static_cast<double>(k * d) * kLog2Pi;
  if (grad == nullptr) return value;
  Eigen::MatrixXd sinv;
  model::InverseFromFactor(l, &sinv);
  const Eigen::MatrixXd d_r = sr * w2.asDiagonal();                         // S^-1 R W^2
  const Eigen::MatrixXd g_s = 0.5 * (static_cast<double>(d) * sinv - d_r * sr.transpose());  // symmetric
  grad->d_c = g_s;
  grad->d_t = d_r;
  grad->d_b = -z * d_r.transpose() - 2.0 * a * g_s;
  return value;
}

}  // namespace mfgp::eval
