#include "model/sparse.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/constants.h"

namespace mfgp::model {

const char* ApproximationName(Approximation type) {
  switch (type) {
    case Approximation::kVfe:
      return "vfe";
    case Approximation::kFitc:
      return "fitc";
    case Approximation::kDtc:
      return "dtc";
    case Approximation::kExact:
      break;
  }
  return "exact";
}

bool ParseApproximation(const std::string& text, Approximation* type) {
  for (Approximation a : {Approximation::kExact, Approximation::kVfe, Approximation::kFitc, Approximation::kDtc}) {
    if (text == ApproximationName(a)) {
      *type = a;
      return true;
    }
  }
  return false;
}

MatrixXd EvenSubset(const MatrixXd& x, int k) {
  const Eigen::Index n = x.rows();
  MatrixXd out(k, x.cols());
  for (int i = 0; i < k; ++i) {
    const Eigen::Index r =
        k == 1 ? 0
               : static_cast<Eigen::Index>(std::llround(static_cast<double>(i) * static_cast<double>(n - 1) / (k - 1)));
    out.row(i) = x.row(r);
  }
  return out;
}

MatrixXd KMeansCentres(const MatrixXd& x, int k, int iterations) {
  const Eigen::Index n = x.rows();
  MatrixXd centres = EvenSubset(x, k);
  std::vector<int> assign(static_cast<std::size_t>(n), -1);
  const VectorXd xsq = x.rowwise().squaredNorm();
  for (int it = 0; it < iterations; ++it) {
    // |x - c|^2 = |x|^2 - 2 x.c + |c|^2
    MatrixXd d2 = -2.0 * x * centres.transpose();
    d2.colwise() += xsq;
    d2.rowwise() += centres.rowwise().squaredNorm().transpose();
    bool changed = false;
    VectorXd best(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index j = 0;
      best[i] = d2.row(i).minCoeff(&j);
      if (assign[static_cast<std::size_t>(i)] != static_cast<int>(j)) changed = true;
      assign[static_cast<std::size_t>(i)] = static_cast<int>(j);
    }
    MatrixXd sum = MatrixXd::Zero(k, x.cols());
    VectorXd count = VectorXd::Zero(k);
    for (Eigen::Index i = 0; i < n; ++i) {
      sum.row(assign[static_cast<std::size_t>(i)]) += x.row(i);
      count[assign[static_cast<std::size_t>(i)]] += 1.0;
    }
    for (int j = 0; j < k; ++j) {
      if (count[j] > 0) {
        centres.row(j) = sum.row(j) / count[j];
      } else {
        Eigen::Index far = 0;
        best.maxCoeff(&far);
        centres.row(j) = x.row(far);
        best[far] = 0.0;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return centres;
}

void AddInducingJitter(MatrixXd* kuu) {
  const double j = kInducingJitter * std::max(kuu->diagonal().mean(), 1e-300);
  kuu->diagonal().array() += j;
}

namespace {

// The frames' statistics, summed over the ranks sharing them: the lower triangle of S (M x M,
// symmetric) and R (M x D), packed into one buffer for one collective.
void SumStatistics(MatrixXd* s, MatrixXd* r, std::vector<double>* buffer, Collective* collective) {
  if (collective == nullptr) return;
  const Eigen::Index m = s->rows();
  buffer->resize(static_cast<std::size_t>(m * (m + 1) / 2 + r->size()));
  double* out = buffer->data();
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = j; i < m; ++i) *out++ = (*s)(i, j);
  std::copy(r->data(), r->data() + r->size(), out);
  collective->SumAll(buffer->data(), buffer->size());
  const double* in = buffer->data();
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = j; i < m; ++i) (*s)(i, j) = *in++;
  std::copy(in, in + r->size(), r->data());
}

}  // namespace

// Shared over ranks (collective non-null), each rank holds some of the frames (columns of K_uf,
// rows of Y): the value and the gradients of the M x M quantities returned here are this rank's
// share, whose sum over the ranks is the whole (terms of the frames are the rank's own; terms of
// the summed statistics are the root's). dL/dK_uf, dL/dk_ii and dL/dY are those of the rank's
// own frames.
double SparseGaussian::EvaluateFitc(const MatrixXd& kuu, const MatrixXd& kuf, const VectorXd& kdiag, const MatrixXd& y,
                                    double beta, SparseGradient* grad, JitterLog* jitter, Collective* collective) {
  const Eigen::Index m = kuf.rows();
  const Eigen::Index n = kuf.cols();
  const double d = static_cast<double>(y.cols());
  const double s2 = 1.0 / beta;
  const double own = collective == nullptr || collective->root() ? 1.0 : 0.0;  // terms of the summed statistics
  // K_uu = L_uu L_uu^T (with the fixed inducing jitter). The M x N products below go through the
  // explicit M x M inverses L_uu^-1 and A^-1 (GEMM at the machine's dense rate, where a triangular
  // solve with N right-hand sides runs at a fraction of it); the M x M algebra stays factored.
  luu_ = kuu;
  AddInducingJitter(&luu_);
  FactoriseWithJitter(&luu_, jitter);
  luu_.triangularView<Eigen::StrictlyUpper>().setZero();
  linv_ = MatrixXd::Identity(m, m);
  luu_.triangularView<Eigen::Lower>().solveInPlace(linv_);        // L_uu^-1
  v_.noalias() = linv_ * kuf;                                     // V = L_uu^-1 K_uf
  const VectorXd qdiag = v_.colwise().squaredNorm().transpose();  // diag Q
  // Lambda = diag(K_ff - Q) + beta^-1  [QR05 eq. 20]
  lambda_ = (kdiag - qdiag).cwiseMax(0.0).array() + s2;
  const VectorXd inv_l = lambda_.cwiseInverse();
  // Statistics over the frames: S = V Lambda^-1 V^T, R = V Lambda^-1 Y; B = I + S.
  vs_.noalias() = v_ * inv_l.cwiseSqrt().asDiagonal();
  s_ = MatrixXd::Zero(m, m);
  s_.selfadjointView<Eigen::Lower>().rankUpdate(vs_);
  ly_.noalias() = inv_l.asDiagonal() * y;
  c_.noalias() = v_ * ly_;
  SumStatistics(&s_, &c_, &buffer_, collective);
  b_ = s_;
  b_.diagonal().array() += 1.0;
  b_.triangularView<Eigen::StrictlyUpper>() = b_.transpose();
  lb_ = b_;
  FactoriseWithJitter(&lb_, jitter);
  lb_.triangularView<Eigen::StrictlyUpper>().setZero();
  // log|Q + Lambda| = log|B| + sum_i log Lambda_i; y^T (Q + Lambda)^-1 y = y^T Lambda^-1 y - |L_B^-1 R|^2
  lb_.triangularView<Eigen::Lower>().solveInPlace(c_);  // c = L_B^-1 R
  double value = own * (0.5 * d * LogDetFromFactor(lb_) - 0.5 * c_.squaredNorm());
  value += 0.5 * d * lambda_.array().log().sum() + 0.5 * y.cwiseProduct(ly_).sum() +
           0.5 * static_cast<double>(n) * d * kLog2Pi;
  if (grad == nullptr) return value;

  // alpha = Lambda^-1 (Y - V^T B^-1 R)
  MatrixXd e = c_;
  lb_.triangularView<Eigen::Lower>().transpose().solveInPlace(e);  // B^-1 R (M x D)
  alpha_ = ly_;
  alpha_.noalias() -= inv_l.asDiagonal() * (v_.transpose() * e);
  grad->d_y = alpha_;
  // K_uu^-1 K_uf alpha = L_uu^-T V alpha, and V alpha (over all frames) = R - S B^-1 R = B^-1 R.
  ba_ = e;
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(ba_);
  // A^-1 = L_uu^-T B^-1 L_uu^-1 and K_uu^-1 - A^-1 = L_uu^-T (I - B^-1) L_uu^-1 (M x M)
  InverseFromFactor(lb_, &binv_);
  ainv_.noalias() = linv_.transpose() * binv_ * linv_;
  kinv_.noalias() = linv_.transpose() * linv_;
  // W = A^-1 K_uf Lambda^-1; [(Q + Lambda)^-1]_ii = 1/Lambda_i - k_i^T A^-1 k_i / Lambda_i^2
  w_.noalias() = ainv_ * kuf;
  const VectorXd kak = kuf.cwiseProduct(w_).colwise().sum().transpose();
  w_ = w_ * inv_l.asDiagonal();
  const VectorXd sinv_diag = inv_l.array() - kak.array() * inv_l.array().square();
  const VectorXd g = 0.5 * (d * sinv_diag.array() - alpha_.rowwise().squaredNorm().array());
  grad->d_kuf.noalias() = d * w_;
  grad->d_kuf.noalias() -= ba_ * alpha_.transpose();
  grad->d_kuu = (-0.5 * d * own) * (kinv_ - ainv_);
  grad->d_kuu.noalias() += (0.5 * own) * ba_ * ba_.transpose();
  grad->d_log_beta = -s2 * g.sum();
  // Lambda_ii = k_ii - q_ii + beta^-1: dL/dk_ii = g_i and -g_i through Q
  u_.noalias() = kinv_ * kuf;  // K_uu^-1 K_uf
  grad->d_kuf.noalias() -= 2.0 * (u_ * g.asDiagonal());
  vs_.noalias() = u_ * g.asDiagonal();
  grad->d_kuu.noalias() += vs_ * u_.transpose();
  grad->d_kdiag = g;
  grad->d_kuu = 0.5 * (grad->d_kuu + grad->d_kuu.transpose());
  // The fixed jitter eps mean(diag K_uu) depends on K_uu's diagonal: d/dK_ii adds eps/M tr(dL/dK_uu).
  grad->d_kuu.diagonal().array() += kInducingJitter / static_cast<double>(m) * grad->d_kuu.trace();
  return value;
}

double SparseGaussian::Evaluate(Approximation type, const MatrixXd& kuu, const MatrixXd& kuf, const VectorXd& kdiag,
                                const MatrixXd& y, double beta, SparseGradient* grad, JitterLog* jitter,
                                Collective* collective) {
  if (type == Approximation::kFitc) return EvaluateFitc(kuu, kuf, kdiag, y, beta, grad, jitter, collective);
  const Eigen::Index m = kuf.rows();
  const Eigen::Index n = kuf.cols();
  const double d = static_cast<double>(y.cols());
  const double own = collective == nullptr || collective->root() ? 1.0 : 0.0;  // terms of the summed statistics
  // dtc and vfe, Lambda = beta^-1 I, in the whitened basis V = L_uu^-1 K_uf (an unwhitened
  // A = K_uu + beta K_uf K_fu loses the objective to rounding when K_uu is ill-conditioned:
  // measured noise of 1e2 on an objective of 3e5 at N = 4254), with the statistics S = V V^T and
  // R = V Y over the frames:
  //   B = I + beta S = L_B L_B^T,  log|Q + Lambda| = log|B| - N log beta,  tr Q = |V|_F^2,
  //   c = L_B^-1 beta R,  y^T (Q + Lambda)^-1 y = beta |Y|^2 - |c|^2,
  //   alpha = beta Y - beta V^T B^-1 (beta R),  tr (Q + Lambda)^-1 = beta (N - M + tr B^-1),
  //   V alpha = beta R - beta S B^-1 beta R = B^-1 beta R,
  //   P = K_uu^-1 - A^-1 = L_uu^-T (I - B^-1) L_uu^-1,  A^-1 = L_uu^-T B^-1 L_uu^-1,
  //   dL/dK_uf = D beta A^-1 K_uf - K_uu^-1 K_uf alpha alpha^T  [dtc],
  //   and with vfe's -D beta K_uu^-1 K_uf: -D beta P K_uf - ...
  // The M x N products go through the explicit M x M inverse L_uu^-1 (GEMM at the machine's dense
  // rate, where a triangular solve with N right-hand sides runs at a fraction of it).
  luu_ = kuu;
  AddInducingJitter(&luu_);
  FactoriseWithJitter(&luu_, jitter);
  luu_.triangularView<Eigen::StrictlyUpper>().setZero();
  linv_ = MatrixXd::Identity(m, m);
  luu_.triangularView<Eigen::Lower>().solveInPlace(linv_);
  v_.noalias() = linv_ * kuf;
  s_ = MatrixXd::Zero(m, m);
  s_.selfadjointView<Eigen::Lower>().rankUpdate(v_);
  c_.noalias() = v_ * y;  // R = V Y (M x D)
  SumStatistics(&s_, &c_, &buffer_, collective);
  b_ = beta * s_;
  b_.diagonal().array() += 1.0;
  b_.triangularView<Eigen::StrictlyUpper>() = b_.transpose();
  lb_ = b_;
  FactoriseWithJitter(&lb_, jitter);
  lb_.triangularView<Eigen::StrictlyUpper>().setZero();
  c_ *= beta;  // beta R
  e_ = c_;
  lb_.triangularView<Eigen::Lower>().solveInPlace(e_);  // L_B^-1 beta R
  double value = own * (0.5 * d * LogDetFromFactor(lb_) - 0.5 * e_.squaredNorm());
  value += -0.5 * d * static_cast<double>(n) * std::log(beta) + 0.5 * beta * y.squaredNorm() +
           0.5 * static_cast<double>(n) * d * kLog2Pi;
  const double trace = kdiag.sum() - v_.squaredNorm();               // this rank's share of tr(K_ff - Q)
  if (type == Approximation::kVfe) value += 0.5 * d * beta * trace;  // [T09 eq. 9]
  if (grad == nullptr) return value;

  lb_.triangularView<Eigen::Lower>().transpose().solveInPlace(e_);  // B^-1 beta R
  alpha_ = beta * y;
  alpha_.noalias() -= beta * (v_.transpose() * e_);
  grad->d_y = alpha_;
  ba_ = e_;  // V alpha = B^-1 beta R, then K_uu^-1 K_uf alpha = L_uu^-T V alpha
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(ba_);
  InverseFromFactor(lb_, &binv_);
  const MatrixXd p = linv_.transpose() * (MatrixXd::Identity(m, m) - binv_) * linv_;  // K_uu^-1 - A^-1
  const MatrixXd left = type == Approximation::kVfe ? MatrixXd(-(d * beta) * p)
                                                    : MatrixXd((d * beta) * (linv_.transpose() * binv_ * linv_));
  grad->d_kuf.noalias() = left * kuf;
  grad->d_kuf.noalias() -= ba_ * alpha_.transpose();
  grad->d_kuu = (-0.5 * d * own) * p;
  grad->d_kuu.noalias() += (0.5 * own) * ba_ * ba_.transpose();
  // tr (Q + Lambda)^-1 = beta (N - M + tr B^-1): the frames' N here, the rest the root's.
  const double trace_sinv = beta * (static_cast<double>(n) + own * (binv_.trace() - static_cast<double>(m)));
  grad->d_log_beta = -(0.5 * (d * trace_sinv - alpha_.squaredNorm())) / beta;
  grad->d_kdiag = VectorXd::Zero(n);
  if (type == Approximation::kVfe) {
    // D beta/2 K_uu^-1 K_uf K_fu K_uu^-1 = D/2 L_uu^-T (B - I) L_uu^-1
    grad->d_kuu.noalias() += (0.5 * d * own) * (linv_.transpose() * (b_ - MatrixXd::Identity(m, m)) * linv_);
    grad->d_kdiag.setConstant(0.5 * d * beta);
    grad->d_log_beta += 0.5 * d * beta * trace;
  }
  grad->d_kuu = 0.5 * (grad->d_kuu + grad->d_kuu.transpose());
  // The fixed jitter eps mean(diag K_uu) depends on K_uu's diagonal: d/dK_ii adds eps/M tr(dL/dK_uu).
  grad->d_kuu.diagonal().array() += kInducingJitter / static_cast<double>(m) * grad->d_kuu.trace();
  return value;
}

}  // namespace mfgp::model
