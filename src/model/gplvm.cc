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

void SparseMappingTerm::AddKuuGradient(const MatrixXd& d_kuu, std::size_t f, const std::vector<MatrixXd>& inducing,
                                       const std::vector<KernelType>& kernels, const std::vector<double>& gamma,
                                       MatrixXd* d_inducing, double* d_log_gamma) {
  // Product rule: factor f's upstream is the total upstream times every other factor's matrix.
  MatrixXd h_uu = d_kuu, d_self, scratch;
  for (std::size_t o = 0; o < self_.size(); ++o) {
    if (o != f) h_uu.array() *= self_[o].array();
  }
  if (kernels[f] == KernelType::kLinear) {
    LinearKernelGradient(inducing[f], h_uu, &d_self);
  } else {
    *d_log_gamma += RbfKernelGradient(inducing[f], gamma[f], self_[f], h_uu, &scratch, &d_self);
  }
  if (d_inducing->size() == 0) {
    *d_inducing = d_self;
  } else {
    *d_inducing += d_self;
  }
}

void SparseMappingTerm::Evaluate(Approximation type, const MatrixXd& y, const std::vector<MatrixXd>& points,
                                 const std::vector<RowBlock>& blocks, int clips, const std::vector<MatrixXd>& inducing,
                                 const std::vector<KernelType>& kernels, const std::vector<double>& gamma, double beta,
                                 const VectorXd& w, bool gradient, bool root_part, std::vector<MappingPart>* parts,
                                 MappingPart* root, JitterLog* jitter, Collective* collective) {
  const std::size_t m = points.size();
  const std::size_t nb = blocks.size();
  // Product kernel [WFH07 eq. 14] on the inducing inputs, and per block (each on its own
  // matrices, sparse.h SparseBlock) the cross block and the diagonal.
  self_.resize(m);
  MatrixXd kuu;
  for (std::size_t f = 0; f < m; ++f) {
    if (kernels[f] == KernelType::kLinear) {
      LinearKernel(inducing[f], &self_[f]);
    } else {
      RbfKernel(inducing[f], gamma[f], &self_[f]);
    }
    if (f == 0) {
      kuu = self_[f];
    } else {
      kuu.array() *= self_[f].array();
    }
  }
  blocks_.resize(nb);
  points_.resize(nb);
  cross_.resize(nb);
  diag_.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const Eigen::Index n = blocks[b].rows;
    points_[b].resize(m);
    cross_[b].resize(m);
    diag_[b].resize(m);
    SparseBlock& blk = blocks_[b];
    blk.kdiag = VectorXd::Ones(n);
    for (std::size_t f = 0; f < m; ++f) {
      points_[b][f] = points[f].middleRows(blocks[b].start, n);
      cross_[b][f] = CrossKernel(kernels[f], gamma[f], inducing[f], points_[b][f]);
      diag_[b][f] = kernels[f] == KernelType::kLinear ? VectorXd(points_[b][f].rowwise().squaredNorm())
                                                      : VectorXd(VectorXd::Ones(n));
      if (f == 0) {
        blk.kuf = cross_[b][f];
      } else {
        blk.kuf.array() *= cross_[b][f].array();
      }
      blk.kdiag.array() *= diag_[b][f].array();
    }
    blk.y = y.middleRows(blocks[b].start, n) * w.asDiagonal();
  }
  core_.Evaluate(type, kuu, blocks_, clips, beta, gradient, root_part, &result_, jitter, collective);
  const double log_w = w.array().log().sum();
  parts->resize(nb);
  for (std::size_t b = 0; b < nb; ++b)
    (*parts)[b].value = result_.blocks[b].value - static_cast<double>(blocks[b].rows) * log_w;
  root->value = root_part ? result_.value : 0.0;
  if (!gradient) return;

  for (std::size_t b = 0; b < nb; ++b) {
    const SparseBlockPart& g = result_.blocks[b];
    MappingGradient& grad = (*parts)[b].grad;
    const std::vector<MatrixXd>& pts = points_[b];
    const std::vector<MatrixXd>& cross = cross_[b];
    const double n = static_cast<double>(blocks[b].rows);
    grad.d_log_w = (blocks_[b].y.cwiseProduct(g.d_y).colwise().sum().transpose().array() - n).matrix();
    grad.d_log_beta = g.d_log_beta;
    grad.d_points.assign(m, MatrixXd());
    grad.d_inducing.assign(m, MatrixXd());
    grad.d_log_gamma.assign(m, 0.0);
    MatrixXd h_uf, w_all;
    VectorXd h_diag;
    // For an RBF factor f, (dL/dK_uf o prod_{o != f} C_o) o C_f = dL/dK_uf o K_uf: one matrix for all.
    for (std::size_t f = 0; f < m; ++f) {
      if (kernels[f] == KernelType::kRbf && w_all.size() == 0) w_all = g.d_kuf.cwiseProduct(blocks_[b].kuf);
    }
    for (std::size_t f = 0; f < m; ++f) {
      double dlg = 0.0;
      if (kernels[f] == KernelType::kRbf) {
        dlg = RbfCrossGradientsFromW(gamma[f], inducing[f], pts[f], w_all, &grad.d_inducing[f], &grad.d_points[f]);
      } else {
        std::vector<std::size_t> others;
        for (std::size_t o = 0; o < m; ++o) {
          if (o != f) others.push_back(o);
        }
        // One pass over the M x n upstream (the elementwise products are memory-bound).
        if (others.empty()) {
          h_uf = g.d_kuf;
        } else if (others.size() == 1) {
          h_uf = g.d_kuf.cwiseProduct(cross[others[0]]);
        } else {
          h_uf = (g.d_kuf.array() * cross[others[0]].array() * cross[others[1]].array()).matrix();
          for (std::size_t k = 2; k < others.size(); ++k) h_uf.array() *= cross[others[k]].array();
        }
        CrossGradients(kernels[f], gamma[f], inducing[f], pts[f], cross[f], h_uf, &grad.d_inducing[f],
                       &grad.d_points[f]);
        h_diag = g.d_kdiag;
        for (std::size_t o : others) h_diag.array() *= diag_[b][o].array();
        // k_ii = |x_i|^2
        grad.d_points[f] += 2.0 * (pts[f].array().colwise() * h_diag.array()).matrix();
      }
      grad.d_log_gamma[f] = dlg;
    }
  }
  if (!root_part) return;
  MappingGradient& grad = root->grad;
  grad.d_log_w = VectorXd::Zero(w.size());
  grad.d_log_beta = result_.d_log_beta;
  grad.d_points.assign(m, MatrixXd());
  grad.d_inducing.assign(m, MatrixXd());
  grad.d_log_gamma.assign(m, 0.0);
  for (std::size_t f = 0; f < m; ++f)
    AddKuuGradient(result_.d_kuu, f, inducing, kernels, gamma, &grad.d_inducing[f], &grad.d_log_gamma[f]);
}

}  // namespace mfgp::model
