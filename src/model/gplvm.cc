#include "model/gplvm.h"

#include <cmath>

#include "core/constants.h"

namespace mfgp::model {

double MappingTerm::Evaluate(const MatrixXd& y, const std::vector<MatrixXd>& points,
                             const std::vector<KernelType>& kernels, const std::vector<double>& gamma, double beta,
                             const VectorXd& w, MappingGradient* grad, JitterLog* jitter) {
  const Eigen::Index n = y.rows();
  const Eigen::Index d = y.cols();
  const std::size_t m = points.size();
  factor_k_.resize(m);
  // K = K_1 o K_2 o ... o K_M + beta^-1 I  [WFH07 eq. 14]
  for (std::size_t f = 0; f < m; ++f) {
    if (kernels[f] == KernelType::kLinear) {
      LinearKernel(points[f], &factor_k_[f]);
    } else {
      RbfKernel(points[f], gamma[f], &factor_k_[f]);
    }
  }
  k_ = factor_k_[0];
  for (std::size_t f = 1; f < m; ++f) k_.array() *= factor_k_[f].array();
  k_.diagonal().array() += 1.0 / beta;
  FactoriseWithJitter(&k_, jitter);  // k_ now holds L in its lower triangle
  const double log_det = LogDetFromFactor(k_);
  // Z = K^-1 Y; q_d = y_d^T K^-1 y_d. With a gradient K^-1 is needed anyway, and one GEMM with it
  // is cheaper than two triangular solves.
  if (grad != nullptr) {
    InverseFromFactor(k_, &kinv_, /*lower_only=*/true);
    z_.noalias() = kinv_.selfadjointView<Eigen::Lower>() * y;
  } else {
    z_ = y;
    SolveWithFactor(k_, &z_);
  }
  const VectorXd q = y.cwiseProduct(z_).colwise().sum().transpose();
  const VectorXd w2 = w.array().square();
  const double value = 0.5 * static_cast<double>(d) * log_det + 0.5 * w2.dot(q) -
                       static_cast<double>(n) * w.array().log().sum() + 0.5 * static_cast<double>(n * d) * kLog2Pi;
  if (grad == nullptr) return value;

  // G = 1/2 (D K^-1 - (K^-1 Y W)(K^-1 Y W)^T)
  z_ = z_ * w.asDiagonal();
  g_.resize(n, n);
  g_.triangularView<Eigen::Lower>() = (0.5 * static_cast<double>(d)) * kinv_;
  g_.selfadjointView<Eigen::Lower>().rankUpdate(z_, -0.5);
  g_.triangularView<Eigen::StrictlyUpper>() = g_.transpose();

  grad->d_log_w = (w2.array() * q.array() - static_cast<double>(n)).matrix();
  grad->d_log_beta = -g_.trace() / beta;
  grad->d_points.resize(m);
  grad->d_log_gamma.assign(m, 0.0);
  for (std::size_t f = 0; f < m; ++f) {
    // Upstream for factor f: H = G o prod_{g != f} K_g (product rule); G itself for one factor.
    if (m > 1) {
      const std::size_t first = f == 0 ? 1 : 0;
      h_ = g_.cwiseProduct(factor_k_[first]);
      for (std::size_t other = first + 1; other < m; ++other) {
        if (other != f) h_.array() *= factor_k_[other].array();
      }
    }
    const MatrixXd& h = m > 1 ? h_ : g_;
    if (kernels[f] == KernelType::kLinear) {
      LinearKernelGradient(points[f], h, &grad->d_points[f]);
    } else {
      grad->d_log_gamma[f] = RbfKernelGradient(points[f], gamma[f], factor_k_[f], h, &a_, &grad->d_points[f]);
    }
  }
  return value;
}

double SparseMappingTerm::Evaluate(Approximation type, const MatrixXd& y, const std::vector<MatrixXd>& points,
                                   const std::vector<MatrixXd>& inducing, const std::vector<KernelType>& kernels,
                                   const std::vector<double>& gamma, double beta, const VectorXd& w,
                                   MappingGradient* grad, JitterLog* jitter, Collective* collective) {
  const Eigen::Index n = y.rows();
  const std::size_t m = points.size();
  cross_.resize(m);
  self_.resize(m);
  diag_.resize(m);
  // Product kernel [WFH07 eq. 14] on the inducing inputs, the cross block and the diagonal.
  MatrixXd kuf, kuu;
  VectorXd kdiag = VectorXd::Ones(n);
  for (std::size_t f = 0; f < m; ++f) {
    cross_[f] = CrossKernel(kernels[f], gamma[f], inducing[f], points[f]);
    if (kernels[f] == KernelType::kLinear) {
      LinearKernel(inducing[f], &self_[f]);
      diag_[f] = points[f].rowwise().squaredNorm();
    } else {
      RbfKernel(inducing[f], gamma[f], &self_[f]);
      diag_[f] = VectorXd::Ones(n);
    }
    if (f == 0) {
      kuf = cross_[f];
      kuu = self_[f];
    } else {
      kuf.array() *= cross_[f].array();
      kuu.array() *= self_[f].array();
    }
    kdiag.array() *= diag_[f].array();
  }
  const MatrixXd ys = y * w.asDiagonal();
  const double value =
      core_.Evaluate(type, kuu, kuf, kdiag, ys, beta, grad != nullptr ? &g_ : nullptr, jitter, collective) -
      static_cast<double>(n) * w.array().log().sum();
  if (grad == nullptr) return value;
  grad->d_log_w = (ys.cwiseProduct(g_.d_y).colwise().sum().transpose().array() - static_cast<double>(n)).matrix();
  grad->d_log_beta = g_.d_log_beta;
  grad->d_points.assign(m, MatrixXd());
  grad->d_inducing.assign(m, MatrixXd());
  grad->d_log_gamma.assign(m, 0.0);
  MatrixXd h_uf, h_uu, scratch, d_self, w_all;
  VectorXd h_diag;
  // For an RBF factor f, (dL/dK_uf o prod_{o != f} C_o) o C_f = dL/dK_uf o K_uf: one matrix for all.
  for (std::size_t f = 0; f < m; ++f) {
    if (kernels[f] == KernelType::kRbf && w_all.size() == 0) w_all = g_.d_kuf.cwiseProduct(kuf);
  }
  for (std::size_t f = 0; f < m; ++f) {
    // Product rule: factor f's upstream is the total upstream times every other factor's matrix.
    h_uu = g_.d_kuu;
    h_diag = g_.d_kdiag;
    for (std::size_t o = 0; o < m; ++o) {
      if (o == f) continue;
      h_uu.array() *= self_[o].array();
      h_diag.array() *= diag_[o].array();
    }
    double dlg = 0.0;
    if (kernels[f] == KernelType::kRbf) {
      dlg = RbfCrossGradientsFromW(gamma[f], inducing[f], points[f], w_all, &grad->d_inducing[f], &grad->d_points[f]);
    } else {
      std::vector<std::size_t> others;
      for (std::size_t o = 0; o < m; ++o) {
        if (o != f) others.push_back(o);
      }
      // One pass over the M x N upstream (the elementwise products are memory-bound).
      if (others.empty()) {
        h_uf = g_.d_kuf;
      } else if (others.size() == 1) {
        h_uf = g_.d_kuf.cwiseProduct(cross_[others[0]]);
      } else {
        h_uf = (g_.d_kuf.array() * cross_[others[0]].array() * cross_[others[1]].array()).matrix();
        for (std::size_t k = 2; k < others.size(); ++k) h_uf.array() *= cross_[others[k]].array();
      }
      CrossGradients(kernels[f], gamma[f], inducing[f], points[f], cross_[f], h_uf, &grad->d_inducing[f],
                     &grad->d_points[f]);
    }
    if (kernels[f] == KernelType::kLinear) {
      LinearKernelGradient(inducing[f], h_uu, &d_self);
      // k_ii = |x_i|^2
      grad->d_points[f] += 2.0 * (points[f].array().colwise() * h_diag.array()).matrix();
    } else {
      dlg += RbfKernelGradient(inducing[f], gamma[f], self_[f], h_uu, &scratch, &d_self);
    }
    grad->d_inducing[f] += d_self;
    grad->d_log_gamma[f] = dlg;
  }
  return value;
}

}  // namespace mfgp::model
