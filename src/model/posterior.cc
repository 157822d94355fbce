#include "model/posterior.h"

#include <cmath>
#include <string>

#include "core/constants.h"
#include "core/error.h"
#include "model/dynamics.h"

namespace mfgp::model {

// ---------------------------------------------------------------------------------------------
// Covariances

ProductCovariance::ProductCovariance(const Model& model) : gamma_(model.hyper.gamma) {
  for (const FactorConfig& f : model.config.factors) kernels_.push_back(f.kernel);
}

MatrixXd ProductCovariance::FactorCross(std::size_t f, const MatrixXd& a, const MatrixXd& b) const {
  return CrossKernel(kernels_[f], gamma_[f], a, b);
}

MatrixXd ProductCovariance::Cross(const Inputs& a, const Inputs& b) const {
  // prod_f k_f(a_f, b_f)  [WFH07 eq. 13]
  MatrixXd k = CrossKernel(kernels_[0], gamma_[0], a[0], b[0]);
  for (std::size_t f = 1; f < kernels_.size(); ++f)
    k.array() *= CrossKernel(kernels_[f], gamma_[f], a[f], b[f]).array();
  return k;
}

VectorXd ProductCovariance::Diagonal(const Inputs& a) const {
  VectorXd d = VectorXd::Ones(a[0].rows());
  for (std::size_t f = 0; f < kernels_.size(); ++f) {
    // RBF: k(x, x) = 1; linear: |s|^2.
    if (kernels_[f] == KernelType::kLinear) d.array() *= a[f].rowwise().squaredNorm().array();
  }
  return d;
}

DynamicsCovariance::DynamicsCovariance(const double alpha[4]) {
  for (int k = 0; k < 4; ++k) alpha_[k] = alpha[k];
}

MatrixXd DynamicsCovariance::Cross(const Inputs& a, const Inputs& b) const {
  // a1 exp(-a2/2 |x - x'|^2) + a3 x^T x'  [Wang et al. 2006, eq. 11]
  return alpha_[0] * CrossKernel(KernelType::kRbf, alpha_[1], a[0], b[0]) + alpha_[2] * (a[0] * b[0].transpose());
}

VectorXd DynamicsCovariance::Diagonal(const Inputs& a) const {
  return (alpha_[0] + alpha_[2] * a[0].rowwise().squaredNorm().array()).matrix();
}

// ---------------------------------------------------------------------------------------------
// GpPosterior

GpPosterior::GpPosterior(std::shared_ptr<const Covariance> covariance, double noise_variance, Inputs inputs,
                         MatrixXd targets, JitterLog* jitter)
    : covariance_(std::move(covariance)),
      noise_(noise_variance),
      inputs_(std::move(inputs)),
      targets_(std::move(targets)) {
  factor_ = covariance_->Cross(inputs_, inputs_);
  factor_.diagonal().array() += noise_;
  FactoriseWithJitter(&factor_, jitter);
  factor_.triangularView<Eigen::StrictlyUpper>().setZero();
  whitened_ = targets_;
  factor_.triangularView<Eigen::Lower>().solveInPlace(whitened_);  // L^-1 Y
  weights_ = whitened_;
  factor_.triangularView<Eigen::Lower>().transpose().solveInPlace(weights_);  // K^-1 Y
}

GpPosterior::GpPosterior(std::shared_ptr<const Covariance> covariance, double noise_variance, const Inputs& inputs,
                         const MatrixXd& targets, Inputs inducing, Approximation type, JitterLog* jitter)
    : covariance_(std::move(covariance)),
      noise_(noise_variance),
      inputs_(std::move(inducing)),
      targets_(MatrixXd::Zero(0, targets.cols())),
      sparse_(true),
      type_(type) {
  luu_ = covariance_->Cross(inputs_, inputs_);
  AddInducingJitter(&luu_);
  a_ = luu_;
  FactoriseWithJitter(&luu_, jitter);
  luu_.triangularView<Eigen::StrictlyUpper>().setZero();
  by_ = MatrixXd::Zero(a_.rows(), targets.cols());
  // The training points enter exactly as conditioning points do.
  const Eigen::Index n = targets.rows();
  const Eigen::Index chunk = 4096;  // bounded memory: M x chunk cross blocks
  for (Eigen::Index r = 0; r < n; r += chunk) {
    const Eigen::Index k = std::min(chunk, n - r);
    Inputs part;
    for (const MatrixXd& x : inputs) part.push_back(x.middleRows(r, k));
    const MatrixXd kuf = covariance_->Cross(inputs_, part);
    VectorXd lambda = VectorXd::Constant(k, noise_);
    if (type_ == Approximation::kFitc) {
      MatrixXd v = kuf;
      luu_.triangularView<Eigen::Lower>().solveInPlace(v);
      lambda = (covariance_->Diagonal(part) - v.colwise().squaredNorm().transpose()).cwiseMax(0.0).array() + noise_;
    }
    const MatrixXd scaled = kuf * lambda.cwiseInverse().asDiagonal();
    a_.noalias() += scaled * kuf.transpose();
    by_.noalias() += scaled * targets.middleRows(r, k);
  }
  Refresh(jitter);
}

void GpPosterior::Refresh(JitterLog* jitter) {
  const Eigen::Index m = a_.rows();
  // B = L_uu^-1 A L_uu^-T = L_B L_B^T; weights = L_uu^-T B^-1 L_uu^-1 b; P = L_uu^-T (I - B^-1) L_uu^-1
  MatrixXd b = a_;
  luu_.triangularView<Eigen::Lower>().solveInPlace(b);
  b.transposeInPlace();
  luu_.triangularView<Eigen::Lower>().solveInPlace(b);
  b = 0.5 * (b + b.transpose());
  FactoriseWithJitter(&b, jitter);
  b.triangularView<Eigen::StrictlyUpper>().setZero();
  weights_ = by_;
  luu_.triangularView<Eigen::Lower>().solveInPlace(weights_);
  b.triangularView<Eigen::Lower>().solveInPlace(weights_);
  b.triangularView<Eigen::Lower>().transpose().solveInPlace(weights_);
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(weights_);
  MatrixXd binv;
  InverseFromFactor(b, &binv);
  p_ = MatrixXd::Identity(m, m) - binv;
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(p_);
  p_.transposeInPlace();
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(p_);
  p_ = 0.5 * (p_ + p_.transpose());
}

void GpPosterior::Condition(const Inputs& inputs, const MatrixXd& targets, JitterLog* jitter) {
  const Eigen::Index n = factor_.rows();
  const Eigen::Index k = targets.rows();
  if (inputs.size() != inputs_.size() || targets.cols() != targets_.cols()) {
    throw Error(ErrorKind::kInternal, "", "conditioning points do not match the GP's inputs and outputs");
  }
  if (k == 0) return;
  if (sparse_) {
    // Further points are conditioned on exactly, under the sparse posterior's covariance
    // k(x, x') - k(x, U) P k(U, x'): with B = k(U, X'), S = k(X', X') + s2 I - B^T P B and
    // r = T - B^T weights, the posterior keeps its form over the inputs [U; X'] with
    //   P' = [P + P B S^-1 B^T P, -P B S^-1; -S^-1 B^T P, S^-1],  weights' = [w - P B S^-1 r; S^-1 r].
    const Eigen::Index m = p_.rows();
    const MatrixXd b = covariance_->Cross(inputs_, inputs);
    const MatrixXd pb = p_ * b;
    MatrixXd s = covariance_->Cross(inputs, inputs);
    s.diagonal().array() += noise_;
    s.noalias() -= b.transpose() * pb;
    s = 0.5 * (s + s.transpose());
    FactoriseWithJitter(&s, jitter);
    s.triangularView<Eigen::StrictlyUpper>().setZero();
    MatrixXd sinv;
    InverseFromFactor(s, &sinv);
    const MatrixXd r = targets - b.transpose() * weights_;
    const MatrixXd g = pb * sinv;  // P B S^-1
    MatrixXd p(m + k, m + k);
    p.topLeftCorner(m, m) = p_ + g * pb.transpose();
    p.topRightCorner(m, k) = -g;
    p.bottomLeftCorner(k, m) = -g.transpose();
    p.bottomRightCorner(k, k) = sinv;
    p_ = 0.5 * (p + p.transpose());
    MatrixXd w(m + k, weights_.cols());
    w.topRows(m) = weights_ - g * r;
    w.bottomRows(k) = sinv * r;
    weights_.swap(w);
    for (std::size_t f = 0; f < inputs_.size(); ++f) {
      MatrixXd joined(m + k, inputs_[f].cols());
      joined << inputs_[f], inputs[f];
      inputs_[f].swap(joined);
    }
    return;
  }
  // P = L^-1 B, S = C - P^T P = L_S L_S^T  (block Cholesky of [K B; B^T C])
  MatrixXd p = covariance_->Cross(inputs_, inputs);
  factor_.triangularView<Eigen::Lower>().solveInPlace(p);
  MatrixXd s = covariance_->Cross(inputs, inputs);
  s.diagonal().array() += noise_;
  s.noalias() -= p.transpose() * p;
  s = 0.5 * (s + s.transpose());
  FactoriseWithJitter(&s, jitter);
  s.triangularView<Eigen::StrictlyUpper>().setZero();
  MatrixXd grown = MatrixXd::Zero(n + k, n + k);
  grown.topLeftCorner(n, n) = factor_;
  grown.bottomLeftCorner(k, n) = p.transpose();
  grown.bottomRightCorner(k, k) = s;
  factor_.swap(grown);
  // L^-1 [Y; T]: the first n rows are unchanged; the new ones are L_S^-1 (T - P^T L^-1 Y).
  MatrixXd fresh = targets - p.transpose() * whitened_;
  s.triangularView<Eigen::Lower>().solveInPlace(fresh);
  MatrixXd whitened(n + k, targets.cols());
  whitened << whitened_, fresh;
  whitened_.swap(whitened);
  weights_ = whitened_;
  factor_.triangularView<Eigen::Lower>().transpose().solveInPlace(weights_);
  for (std::size_t f = 0; f < inputs_.size(); ++f) {
    MatrixXd joined(n + k, inputs_[f].cols());
    joined << inputs_[f], inputs[f];
    inputs_[f].swap(joined);
  }
  MatrixXd joined(n + k, targets_.cols());
  joined << targets_, targets;
  targets_.swap(joined);
}

MatrixXd GpPosterior::Mean(const Inputs& queries, int column) const {
  const MatrixXd ks = covariance_->Cross(queries, inputs_);
  // mean = k(x*, X) K^-1 Y  [WFH07 eq. 6]
  return column >= 0 ? MatrixXd(ks * weights_.col(column)) : MatrixXd(ks * weights_);
}

void GpPosterior::MeanAndVariance(const Inputs& queries, MatrixXd* mean, VectorXd* variance) const {
  const MatrixXd ks = covariance_->Cross(queries, inputs_);
  mean->noalias() = ks * weights_;  // [WFH07 eq. 6]
  if (sparse_) {
    // var = k** - k*u P k_u*  [T09 eq. 6; QR05 eq. 20]
    *variance = (covariance_->Diagonal(queries) - (ks * p_).cwiseProduct(ks).rowwise().sum()).cwiseMax(0.0);
    return;
  }
  // var = k(x*, x*) - |L^-1 k(X, x*)|^2  [WFH07 eq. 7]
  MatrixXd v = ks.transpose();
  factor_.triangularView<Eigen::Lower>().solveInPlace(v);
  *variance = (covariance_->Diagonal(queries) - v.colwise().squaredNorm().transpose()).cwiseMax(0.0);
}

MatrixXd GpPosterior::Solve(const MatrixXd& b) const {
  if (sparse_) return p_ * b;
  MatrixXd x = b;
  factor_.triangularView<Eigen::Lower>().solveInPlace(x);
  factor_.triangularView<Eigen::Lower>().transpose().solveInPlace(x);
  return x;
}

double GpPosterior::ConditionalNll(const MatrixXd& b, const MatrixXd& c, const MatrixXd& t, const VectorXd& w,
                                   ConditionalGradient* grad, JitterLog* jitter) const {
  const Eigen::Index k = t.rows();
  const Eigen::Index d = t.cols();
  const VectorXd w2 = w.size() == 0 ? VectorXd::Ones(d) : VectorXd(w.array().square());
  const MatrixXd a = Solve(b);  // K^-1 B (n x k)
  MatrixXd s = c - b.transpose() * a;
  s = 0.5 * (s + s.transpose());
  const MatrixXd r = t - b.transpose() * weights_;  // T - B^T K^-1 Y
  FactoriseWithJitter(&s, jitter);                  // s holds L_S
  MatrixXd sr = r;                                  // S^-1 R
  SolveWithFactor(s, &sr);
  const double log_w = w.size() == 0 ? 0.0 : w.array().log().sum();
  const double value = 0.5 * static_cast<double>(d) * LogDetFromFactor(s) + 0.5 * (r.cwiseProduct(sr) * w2).sum() -
                       static_cast<double>(k) * log_w + 0.5 * static_cast<double>(k * d) * kLog2Pi;
  if (grad == nullptr) return value;
  MatrixXd sinv;
  InverseFromFactor(s, &sinv);                // the gradient of log|S| needs all of S^-1 (k x k)
  const MatrixXd d_r = sr * w2.asDiagonal();  // S^-1 R W^2
  grad->d_c = 0.5 * (static_cast<double>(d) * sinv - d_r * sr.transpose());
  grad->d_t = d_r;
  grad->d_b = -weights_ * d_r.transpose() - 2.0 * a * grad->d_c;
  return value;
}

// ---------------------------------------------------------------------------------------------
// Mapping

MatrixXd Posterior::PredictiveVariance() const { return variance.rowwise() + noise.transpose(); }

Inputs TrainingInputs(const Model& model) {
  Inputs points;
  for (std::size_t f = 0; f < model.config.factors.size(); ++f) points.push_back(model.Points(static_cast<int>(f)));
  return points;
}

Inputs FrameInputs(const Model& model, const std::vector<VectorXd>& style, const MatrixXd& content) {
  const int cf = model.config.ContentFactor();
  Inputs inputs(model.config.factors.size());
  for (std::size_t f = 0; f < inputs.size(); ++f) {
    inputs[f] = static_cast<int>(f) == cf ? content : MatrixXd(style[f].transpose().replicate(content.rows(), 1));
  }
  return inputs;
}

namespace {
GpPosterior TrainingMapping(const Model& model, const std::shared_ptr<const ProductCovariance>& covariance,
                            JitterLog* jitter) {
  const Approximation type = model.config.approximation.type;
  if (type == Approximation::kExact) {
    return GpPosterior(covariance, 1.0 / model.hyper.beta, TrainingInputs(model), model.data.y, jitter);
  }
  if (model.inducing.size() != model.config.factors.size()) {
    throw Error(ErrorKind::kModel, model.config.name, "the sparse model has no inducing inputs");
  }
  return GpPosterior(covariance, 1.0 / model.hyper.beta, TrainingInputs(model), model.data.y, model.inducing, type,
                     jitter);
}
}  // namespace

MappingPosterior::MappingPosterior(const Model& model, JitterLog* jitter)
    : covariance_(std::make_shared<const ProductCovariance>(model)),
      w_(model.hyper.w),
      beta_(model.hyper.beta),
      gp_(TrainingMapping(model, covariance_, jitter)) {
  for (const FactorConfig& f : model.config.factors) {
    factor_names_.push_back(f.name);
    dims_.push_back(f.dim);
  }
  const int cf = model.config.ContentFactor();
  if (cf >= 0 && model.config.dynamics.type == DynamicsType::kCdm) dims_[static_cast<std::size_t>(cf)] = 2;
}

void MappingPosterior::CheckShape(const Inputs& inputs) const {
  if (inputs.size() != dims_.size()) throw Error(ErrorKind::kInternal, "", "one input matrix per factor is needed");
  for (std::size_t f = 0; f < inputs.size(); ++f) {
    if (inputs[f].cols() != dims_[f] || inputs[f].rows() != inputs[0].rows()) {
      throw Error(ErrorKind::kInternal, "", "inputs of factor '" + factor_names_[f] + "' have the wrong shape");
    }
  }
}

void MappingPosterior::Condition(const Inputs& inputs, const MatrixXd& y_normalised, JitterLog* jitter) {
  CheckShape(inputs);
  if (y_normalised.cols() != w_.size() || y_normalised.rows() != inputs[0].rows()) {
    throw Error(ErrorKind::kInternal, "", "conditioning frames have the wrong shape");
  }
  gp_.Condition(inputs, y_normalised, jitter);
}

Posterior MappingPosterior::At(const Inputs& queries, bool with_variance, int column) const {
  CheckShape(queries);
  if (column >= w_.size()) throw Error(ErrorKind::kInternal, "", "no output column " + std::to_string(column));
  Posterior out;
  // var_d = w_d^-2 (k** - k*^T K^-1 k*), noise w_d^-2 beta^-1  [WFH07 eq. 7, 15]
  const VectorXd scale = w_.array().square().inverse();
  out.noise = scale / beta_;
  if (!with_variance || column >= 0) {
    out.mean = gp_.Mean(queries, column);
    return out;
  }
  VectorXd f_var;
  gp_.MeanAndVariance(queries, &out.mean, &f_var);
  out.variance = f_var * scale.transpose();
  return out;
}

double MappingPosterior::FramesNll(const Inputs& inputs, const MatrixXd* y, Inputs* d_inputs, JitterLog* jitter) const {
  CheckShape(inputs);
  const std::size_t m = covariance_->factors();
  const Eigen::Index k = inputs[0].rows();
  const Inputs& observed = gp_.inputs();
  // B = prod_f B_f (n x k), C = prod_f C_f + beta^-1 I (k x k)  [WFH07 eq. 14]
  std::vector<MatrixXd> bf(m), cf(m);
  MatrixXd b = MatrixXd::Ones(gp_.size(), k);
  MatrixXd c = MatrixXd::Ones(k, k);
  for (std::size_t f = 0; f < m; ++f) {
    bf[f] = covariance_->FactorCross(f, observed[f], inputs[f]);
    cf[f] = covariance_->FactorCross(f, inputs[f], inputs[f]);
    b.array() *= bf[f].array();
    c.array() *= cf[f].array();
  }
  c.diagonal().array() += 1.0 / beta_;
  const MatrixXd at_mean = y == nullptr ? MatrixXd(b.transpose() * gp_.weights()) : MatrixXd();
  ConditionalGradient g;
  const double value = gp_.ConditionalNll(b, c, y ? *y : at_mean, w_, d_inputs ? &g : nullptr, jitter);
  if (d_inputs != nullptr) InputGradients(inputs, bf, cf, g.d_b, g.d_c, d_inputs);
  return value;
}

void MappingPosterior::InputGradients(const Inputs& inputs, const std::vector<MatrixXd>& bf,
                                      const std::vector<MatrixXd>& cf, const MatrixXd& d_b, const MatrixXd& d_c,
                                      Inputs* d_inputs) const {
  const std::size_t m = covariance_->factors();
  const Inputs& observed = gp_.inputs();
  // Product rule through B and C: factor f sees the upstream times every other factor's matrix.
  d_inputs->assign(m, MatrixXd());
  for (std::size_t f = 0; f < m; ++f) {
    MatrixXd hb = d_b;
    MatrixXd hc = d_c;
    for (std::size_t o = 0; o < m; ++o) {
      if (o == f) continue;
      hb.array() *= bf[o].array();
      hc.array() *= cf[o].array();
    }
    MatrixXd d = CrossGradient(covariance_->kernel(f), covariance_->gamma(f), observed[f], inputs[f], bf[f], hb);
    MatrixXd dc, scratch;
    if (covariance_->kernel(f) == KernelType::kLinear) {
      LinearKernelGradient(inputs[f], hc, &dc);
    } else {
      RbfKernelGradient(inputs[f], covariance_->gamma(f), cf[f], hc, &scratch, &dc);
    }
    (*d_inputs)[f] = d + dc;
  }
}

double MappingPosterior::IndependentFramesNll(const Inputs& inputs, const MatrixXd* y, Inputs* d_inputs,
                                              JitterLog* jitter) const {
  CheckShape(inputs);
  const std::size_t m = covariance_->factors();
  const Eigen::Index k = inputs[0].rows();
  const Eigen::Index d = w_.size();
  const Inputs& observed = gp_.inputs();
  std::vector<MatrixXd> bf(m), cf(m);
  MatrixXd b = MatrixXd::Ones(gp_.size(), k);
  VectorXd c = VectorXd::Ones(k);  // diag of C: prod_f k_f(x_t, x_t) + beta^-1
  for (std::size_t f = 0; f < m; ++f) {
    bf[f] = covariance_->FactorCross(f, observed[f], inputs[f]);
    b.array() *= bf[f].array();
    if (d_inputs != nullptr) cf[f] = covariance_->FactorCross(f, inputs[f], inputs[f]);
    const VectorXd diag =
        covariance_->kernel(f) == KernelType::kLinear ? VectorXd(inputs[f].rowwise().squaredNorm()) : VectorXd::Ones(k);
    c.array() *= diag.array();
  }
  c.array() += 1.0 / beta_;
  const MatrixXd a = gp_.Solve(b);  // K^-1 B
  VectorXd s = c - b.cwiseProduct(a).colwise().sum().transpose();
  // s_t >= beta^-1 in exact arithmetic; a rounding error below that floor is clamped and logged.
  for (Eigen::Index t = 0; t < k; ++t) {
    if (s[t] < 0.5 / beta_) {
      s[t] = 0.5 / beta_;
      if (jitter != nullptr) ++jitter->events;
    }
  }
  const MatrixXd r = y != nullptr ? MatrixXd(*y - b.transpose() * gp_.weights()) : MatrixXd::Zero(k, d);
  const VectorXd w2 = w_.array().square();
  const VectorXd q = r.array().square().matrix() * w2;  // sum_d w_d^2 r_td^2
  const double value = 0.5 * static_cast<double>(d) * s.array().log().sum() + 0.5 * (q.array() / s.array()).sum() -
                       static_cast<double>(k) * w_.array().log().sum() + 0.5 * static_cast<double>(k * d) * kLog2Pi;
  if (d_inputs == nullptr) return value;
  const VectorXd g_s = (0.5 * static_cast<double>(d) / s.array() - 0.5 * q.array() / s.array().square()).matrix();
  const MatrixXd d_r = (r.array().rowwise() * w2.transpose().array()).colwise() / s.array();  // k x D
  const MatrixXd d_b = -gp_.weights() * d_r.transpose() - 2.0 * a * g_s.asDiagonal();
  const MatrixXd d_c = g_s.asDiagonal();
  InputGradients(inputs, bf, cf, d_b, d_c, d_inputs);
  return value;
}

Posterior PredictAt(const Model& model, const Inputs& queries, bool with_variance, int column) {
  JitterLog jitter;
  return MappingPosterior(model, &jitter).At(queries, with_variance, column);
}

// ---------------------------------------------------------------------------------------------
// Dynamics

namespace {

GpPosterior TrainingDynamics(const Model& model, const std::shared_ptr<const DynamicsCovariance>& covariance,
                             JitterLog* jitter) {
  const int cf = model.config.ContentFactor();
  if (cf < 0 || model.config.dynamics.type != DynamicsType::kGpdm) {
    throw Error(ErrorKind::kModel, model.config.name, "the model has no GPDM dynamics");
  }
  MatrixXd x_in, x_out;
  SplitTransitions(model.Points(cf), model.data.clips, &x_in, &x_out);
  if (model.config.approximation.sparse()) {
    return GpPosterior(covariance, 1.0 / model.hyper.alpha[3], {x_in}, x_out, {model.dynamics_inducing},
                       model.config.approximation.type, jitter);
  }
  return GpPosterior(covariance, 1.0 / model.hyper.alpha[3], {x_in}, x_out, jitter);
}

}  // namespace

DynamicsPosterior::DynamicsPosterior(const Model& model, JitterLog* jitter)
    : covariance_(std::make_shared<const DynamicsCovariance>(model.hyper.alpha)),
      gp_(TrainingDynamics(model, covariance_, jitter)) {}

void DynamicsPosterior::Condition(const MatrixXd& trajectory, JitterLog* jitter) {
  const Eigen::Index k = trajectory.rows();
  if (k < 2) return;
  gp_.Condition({trajectory.topRows(k - 1)}, trajectory.bottomRows(k - 1), jitter);
}

Eigen::RowVectorXd DynamicsPosterior::MeanStep(const Eigen::RowVectorXd& x) const {
  return gp_.Mean({MatrixXd(x)});  // [Wang et al. 2006]
}

double DynamicsPosterior::TransitionNll(const MatrixXd& x_in, const MatrixXd& x_out, MatrixXd* d_in, MatrixXd* d_out,
                                        JitterLog* jitter) const {
  const double* a = covariance_->alpha();
  const MatrixXd& train_in = gp_.inputs()[0];
  // B_X = a1 R(X_in, x_in) + a3 X_in x_in^T;  C_X = a1 R(x_in, x_in) + a3 x_in x_in^T + a4^-1 I
  const MatrixXd r_b = CrossKernel(KernelType::kRbf, a[1], train_in, x_in);
  const MatrixXd b = a[0] * r_b + a[2] * (train_in * x_in.transpose());
  MatrixXd r_c;
  RbfKernel(x_in, a[1], &r_c);
  MatrixXd c = a[0] * r_c + a[2] * (x_in * x_in.transpose());
  c.diagonal().array() += gp_.noise_variance();
  const bool want = d_in != nullptr || d_out != nullptr;
  ConditionalGradient g;
  const double value = gp_.ConditionalNll(b, c, x_out, VectorXd(), want ? &g : nullptr, jitter);
  if (!want) return value;
  if (d_out != nullptr) *d_out = g.d_t;
  if (d_in != nullptr) {
    *d_in = CrossGradient(KernelType::kRbf, a[1], train_in, x_in, r_b, a[0] * g.d_b) +
            CrossGradient(KernelType::kLinear, 0.0, train_in, x_in, MatrixXd(), a[2] * g.d_b);
    MatrixXd d_rbf, d_lin, scratch;
    RbfKernelGradient(x_in, a[1], r_c, a[0] * g.d_c, &scratch, &d_rbf);
    LinearKernelGradient(x_in, a[2] * g.d_c, &d_lin);
    *d_in += d_rbf + d_lin;
  }
  return value;
}

double DynamicsPosterior::TrajectoryNll(const MatrixXd& x, MatrixXd* dx, JitterLog* jitter) const {
  const Eigen::Index k = x.rows();
  const Eigen::Index q = x.cols();
  // x_1 ~ N(0, I)  [Wang et al. 2006]
  double value = 0.5 * x.row(0).squaredNorm() + 0.5 * static_cast<double>(q) * kLog2Pi;
  MatrixXd d_in, d_out;
  if (k >= 2) {
    value += TransitionNll(x.topRows(k - 1), x.bottomRows(k - 1), dx ? &d_in : nullptr, dx ? &d_out : nullptr, jitter);
  }
  if (dx == nullptr) return value;
  dx->setZero(k, q);
  if (k >= 2) {
    dx->topRows(k - 1) += d_in;
    dx->bottomRows(k - 1) += d_out;
  }
  dx->row(0) += x.row(0);
  return value;
}

}  // namespace mfgp::model
