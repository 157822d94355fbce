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

Eigen::MatrixXd CrossGradient(model::KernelType kernel, double gamma, const Eigen::MatrixXd& a,
                              const Eigen::MatrixXd& b, const Eigen::MatrixXd& k, const Eigen::MatrixXd& h) {
  if (kernel == model::KernelType::kLinear) return h.transpose() * a;
  const Eigen::MatrixXd w = h.cwiseProduct(k);
  const Eigen::VectorXd col = w.colwise().sum().transpose();
  return gamma * (w.transpose() * a - (b.array().colwise() * col.array()).matrix());
}

namespace {
// Dynamics kernel between a (n x q) and b (m x q): a1 exp(-a2/2 r^2) + a3 a b^T [Wang et al. 2006].
Eigen::MatrixXd DynamicsCross(const double alpha[4], const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return alpha[0] * model::CrossKernel(model::KernelType::kRbf, alpha[1], a, b) + alpha[2] * (a * b.transpose());
}
}  // namespace

GpdmConditional::GpdmConditional(const model::Model& model) {
  for (int k = 0; k < 4; ++k) alpha_[k] = model.hyper.alpha[k];
  const Eigen::MatrixXd x = model.Points(model.config.ContentFactor());
  Eigen::Index n_x = 0;
  for (const model::ClipRows& clip : model.data.clips) n_x += clip.length - 1;
  x_in_.resize(n_x, x.cols());
  Eigen::MatrixXd x_out(n_x, x.cols());
  Eigen::Index r = 0;
  for (const model::ClipRows& clip : model.data.clips) {
    x_in_.middleRows(r, clip.length - 1) = x.middleRows(clip.start, clip.length - 1);
    x_out.middleRows(r, clip.length - 1) = x.middleRows(clip.start + 1, clip.length - 1);
    r += clip.length - 1;
  }
  Eigen::MatrixXd kx = DynamicsCross(alpha_, x_in_, x_in_);
  kx.diagonal().array() += 1.0 / alpha_[3];
  model::FactoriseWithJitter(&kx, nullptr);
  model::InverseFromFactor(kx, &kx_inv_);
  zx_ = kx_inv_ * x_out;
}

Eigen::RowVectorXd GpdmConditional::MeanStep(const Eigen::RowVectorXd& x) const {
  return DynamicsCross(alpha_, x, x_in_) * zx_;
}

double GpdmConditional::Evaluate(const Eigen::MatrixXd& x, Eigen::MatrixXd* dx) const {
  const Eigen::Index k = x.rows();
  const Eigen::MatrixXd x_in = x.topRows(k - 1);
  const Eigen::MatrixXd x_out = x.bottomRows(k - 1);
  const double* a = alpha_;
  const Eigen::MatrixXd r_b = model::CrossKernel(model::KernelType::kRbf, a[1], x_in_, x_in);
  const Eigen::MatrixXd bx = a[0] * r_b + a[2] * (x_in_ * x_in.transpose());
  const Eigen::MatrixXd r_c = model::CrossKernel(model::KernelType::kRbf, a[1], x_in, x_in);
  Eigen::MatrixXd cx = a[0] * r_c + a[2] * (x_in * x_in.transpose());
  cx.diagonal().array() += 1.0 / a[3];
  ConditionalGradient g;
  const double value = ConditionalTerm(kx_inv_, zx_, bx, cx, x_out, Eigen::VectorXd(), dx ? &g : nullptr) +
                       0.5 * x.row(0).squaredNorm() + 0.5 * static_cast<double>(x.cols()) * kLog2Pi;
  if (dx == nullptr) return value;
  // Through B_X = a1 R(X_in_train, x_in) + a3 X_in_train x_in^T and
  // C_X = a1 R(x_in, x_in) + a3 x_in x_in^T + a4^-1 I.
  Eigen::MatrixXd d_in = CrossGradient(model::KernelType::kRbf, a[1], x_in_, x_in, r_b, a[0] * g.d_b) +
                         CrossGradient(model::KernelType::kLinear, 0.0, x_in_, x_in, Eigen::MatrixXd(), a[2] * g.d_b);
  Eigen::MatrixXd d_rbf, d_lin, scratch;
  model::RbfKernelGradient(x_in, a[1], r_c, a[0] * g.d_c, &scratch, &d_rbf);
  model::LinearKernelGradient(x_in, a[2] * g.d_c, &d_lin);
  d_in += d_rbf + d_lin;
  dx->setZero(k, x.cols());
  dx->topRows(k - 1) += d_in;
  dx->bottomRows(k - 1) += g.d_t;
  dx->row(0) += x.row(0);
  return value;
}

}  // namespace mfgp::eval
