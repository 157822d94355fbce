#include "model/dynamics.h"

#include <cmath>

#include "core/constants.h"
#include "model/kernels.h"

namespace mfgp::model {

double SplitTransitions(const MatrixXd& x, const std::vector<ClipRows>& clips, MatrixXd* x_in, MatrixXd* x_out) {
  Eigen::Index n = 0;
  for (const ClipRows& c : clips) n += c.length - 1;
  x_in->resize(n, x.cols());
  x_out->resize(n, x.cols());
  Eigen::Index r = 0;
  double first_prior = 0.0;
  for (const ClipRows& c : clips) {
    x_in->middleRows(r, c.length - 1) = x.middleRows(c.start, c.length - 1);
    x_out->middleRows(r, c.length - 1) = x.middleRows(c.start + 1, c.length - 1);
    r += c.length - 1;
    first_prior += 0.5 * x.row(c.start).squaredNorm();
  }
  return first_prior;
}

double GpdmTerm::Evaluate(const MatrixXd& x, const std::vector<ClipRows>& clips, const double alpha[4], MatrixXd* dx,
                          double d_log_alpha[4], JitterLog* jitter) {
  const Eigen::Index q = x.cols();
  const double first_prior = SplitTransitions(x, clips, &x_in_, &x_out_);
  const Eigen::Index n_x = x_in_.rows();
  // K_X = a1 exp(-a2/2 r^2) + a3 X X^T + a4^-1 I
  RbfKernel(x_in_, alpha[1], &rbf_);
  k_ = alpha[0] * rbf_;
  k_.noalias() += alpha[2] * (x_in_ * x_in_.transpose());
  k_.diagonal().array() += 1.0 / alpha[3];
  FactoriseWithJitter(&k_, jitter);
  const double log_det = LogDetFromFactor(k_);
  a_ = x_out_;
  SolveWithFactor(k_, &a_);  // A = K_X^-1 X_out
  const double value = 0.5 * static_cast<double>(q) * log_det + 0.5 * x_out_.cwiseProduct(a_).sum() + first_prior +
                       0.5 * static_cast<double>((n_x + static_cast<Eigen::Index>(clips.size())) * q) * kLog2Pi;
  if (dx == nullptr) return value;

  InverseFromFactor(k_, &kinv_, /*lower_only=*/true);
  g_.resize(n_x, n_x);
  g_.triangularView<Eigen::Lower>() = (0.5 * static_cast<double>(q)) * kinv_;
  g_.selfadjointView<Eigen::Lower>().rankUpdate(a_, -0.5);
  g_.triangularView<Eigen::StrictlyUpper>() = g_.transpose();
  // Hyperparameters: K_X = a1 R + a3 X X^T + a4^-1 I.
  d_log_alpha[0] = alpha[0] * g_.cwiseProduct(rbf_).sum();
  h_ = alpha[0] * g_;
  d_log_alpha[1] = RbfKernelGradient(x_in_, alpha[1], rbf_, h_, &scratch_, &d_in_);
  d_log_alpha[2] = alpha[2] * (x_in_.transpose() * g_ * x_in_).trace();
  d_log_alpha[3] = -g_.trace() / alpha[3];
  d_in_.noalias() += 2.0 * alpha[2] * (g_ * x_in_);
  // Scatter to the content rows: in-points, out-points, first-point prior.
  dx->setZero(x.rows(), q);
  Eigen::Index r = 0;
  for (const ClipRows& c : clips) {
    dx->middleRows(c.start, c.length - 1) += d_in_.middleRows(r, c.length - 1);
    dx->middleRows(c.start + 1, c.length - 1) += a_.middleRows(r, c.length - 1);
    dx->row(c.start) += x.row(c.start);
    r += c.length - 1;
  }
  return value;
}

void SparseGpdmTerm::AddKuuGradient(const MatrixXd& h_uu, const MatrixXd& z, const double alpha[4],
                                    DynamicsPart* part) const {
  MatrixXd dz_rbf, scratch;
  part->d_log_alpha[0] += alpha[0] * h_uu.cwiseProduct(r_uu_).sum();
  part->d_log_alpha[2] += alpha[2] * h_uu.cwiseProduct(lin_uu_).sum();
  part->d_log_alpha[1] += RbfKernelGradient(z, alpha[1], r_uu_, alpha[0] * h_uu, &scratch, &dz_rbf);
  dz_rbf += 2.0 * alpha[2] * (h_uu * z);
  if (part->dz.size() == 0) {
    part->dz = dz_rbf;
  } else {
    part->dz += dz_rbf;
  }
}

void SparseGpdmTerm::Evaluate(Approximation type, const MatrixXd& x, const std::vector<ClipRows>& clips, int total,
                              const MatrixXd& z, const double alpha[4], bool gradient, bool root_part,
                              std::vector<DynamicsPart>* parts, DynamicsPart* root, JitterLog* jitter,
                              Collective* collective) {
  const Eigen::Index q = x.cols();
  const std::size_t nb = clips.size();
  // [Wang et al. 2006, eq. 11] on the inducing inputs, and per clip (on its own matrices, sparse.h
  // SparseBlock) the cross block and the diagonal of its transitions.
  RbfKernel(z, alpha[1], &r_uu_);
  lin_uu_.noalias() = z * z.transpose();
  const MatrixXd kuu = alpha[0] * r_uu_ + alpha[2] * lin_uu_;
  blocks_.resize(nb);
  x_in_.resize(nb);
  r_uf_.resize(nb);
  lin_uf_.resize(nb);
  parts->resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const ClipRows& c = clips[b];
    const Eigen::Index n = c.length - 1;
    x_in_[b] = x.middleRows(c.start, n);
    r_uf_[b] = CrossKernel(KernelType::kRbf, alpha[1], z, x_in_[b]);
    lin_uf_[b].noalias() = z * x_in_[b].transpose();
    SparseBlock& blk = blocks_[b];
    blk.kuf = alpha[0] * r_uf_[b] + alpha[2] * lin_uf_[b];
    blk.kdiag = (alpha[0] + alpha[2] * x_in_[b].rowwise().squaredNorm().array()).matrix();
    blk.y = x.middleRows(c.start + 1, n);
  }
  core_.Evaluate(type, kuu, blocks_, total, alpha[3], gradient, root_part, &result_, jitter, collective);
  for (std::size_t b = 0; b < nb; ++b) {
    // + 1/2 |x_1|^2 + q/2 log 2 pi: the clip's first point ~ N(0, I)  [Wang et al. 2006, eq. 8]
    const VectorXd first = x.row(clips[b].start).transpose();
    (*parts)[b].value = result_.blocks[b].value + 0.5 * first.squaredNorm() + 0.5 * static_cast<double>(q) * kLog2Pi;
  }
  root->value = root_part ? result_.value : 0.0;
  if (!gradient) return;
  MatrixXd dz_cross, din_cross, dz_lin, din_lin;
  for (std::size_t b = 0; b < nb; ++b) {
    const ClipRows& c = clips[b];
    const SparseBlockPart& g = result_.blocks[b];
    DynamicsPart& part = (*parts)[b];
    const MatrixXd& h_uf = g.d_kuf;
    const VectorXd& h_diag = g.d_kdiag;
    const VectorXd sq = x_in_[b].rowwise().squaredNorm();
    part.d_log_alpha[0] = alpha[0] * (h_uf.cwiseProduct(r_uf_[b]).sum() + h_diag.sum());
    part.d_log_alpha[2] = alpha[2] * (h_uf.cwiseProduct(lin_uf_[b]).sum() + h_diag.dot(sq));
    part.d_log_alpha[3] = g.d_log_beta;
    part.d_log_alpha[1] =
        CrossGradients(KernelType::kRbf, alpha[1], z, x_in_[b], r_uf_[b], alpha[0] * h_uf, &dz_cross, &din_cross);
    CrossGradients(KernelType::kLinear, 0.0, z, x_in_[b], MatrixXd(), alpha[2] * h_uf, &dz_lin, &din_lin);
    part.dz = dz_cross + dz_lin;
    const MatrixXd d_in = din_cross + din_lin + 2.0 * alpha[2] * (x_in_[b].array().colwise() * h_diag.array()).matrix();
    // The clip's rows: in-points, out-points, first-point prior.
    const Eigen::Index n = c.length - 1;
    part.dx = MatrixXd::Zero(c.length, q);
    part.dx.topRows(n) += d_in;
    part.dx.bottomRows(n) += g.d_y;
    part.dx.row(0) += x.row(c.start);
  }
  if (!root_part) return;
  for (double& a : root->d_log_alpha) a = 0.0;
  root->d_log_alpha[3] = result_.d_log_beta;
  root->dx.resize(0, 0);
  root->dz.resize(0, 0);
  AddKuuGradient(result_.d_kuu, z, alpha, root);
}

void CircleBackprop(const std::vector<double>& theta0, const std::vector<double>& dtheta,
                    const std::vector<ClipRows>& clips, const MatrixXd& dx, double* d_phase) {
  for (std::size_t k = 0; k < clips.size(); ++k) {
    double d0 = 0.0;
    double d1 = 0.0;
    for (int t = 0; t < clips[k].length; ++t) {
      const double theta = theta0[k] + t * dtheta[k];
      // x = (cos theta, sin theta): dL/dtheta = -sin theta dL/dx1 + cos theta dL/dx2
      const double g = -std::sin(theta) * dx(clips[k].start + t, 0) + std::cos(theta) * dx(clips[k].start + t, 1);
      d0 += g;
      d1 += t * g;
    }
    d_phase[2 * k] = d0;
    d_phase[2 * k + 1] = d1;
  }
}

}  // namespace mfgp::model
