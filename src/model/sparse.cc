#include "model/sparse.h"

#include <cmath>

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
    const Eigen::Index r = k == 1 ? 0 : static_cast<Eigen::Index>(std::llround(static_cast<double>(i) * static_cast<double>(n - 1) / (k - 1)));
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

double SparseGaussian::Evaluate(Approximation type, const MatrixXd& kuu, const MatrixXd& kuf, const VectorXd& kdiag,
                                const MatrixXd& y, double beta, SparseGradient* grad, JitterLog* jitter) {
  const Eigen::Index m = kuf.rows();
  const Eigen::Index n = kuf.cols();
  const double d = static_cast<double>(y.cols());
  const double s2 = 1.0 / beta;
  // K_uu = L_uu L_uu^T (with the fixed inducing jitter), V = L_uu^-1 K_uf
  luu_ = kuu;
  AddInducingJitter(&luu_);
  FactoriseWithJitter(&luu_, jitter);
  luu_.triangularView<Eigen::StrictlyUpper>().setZero();
  v_ = kuf;
  luu_.triangularView<Eigen::Lower>().solveInPlace(v_);
  const VectorXd qdiag = v_.colwise().squaredNorm().transpose();  // diag Q
  // Lambda: beta^-1 (dtc, vfe) or diag(K_ff - Q) + beta^-1 (fitc) [QR05 eq. 16, 20]
  if (type == Approximation::kFitc) {
    lambda_ = (kdiag - qdiag).cwiseMax(0.0).array() + s2;
  } else {
    lambda_ = VectorXd::Constant(n, s2);
  }
  const VectorXd inv_l = lambda_.cwiseInverse();
  // B = I + V Lambda^-1 V^T
  vs_ = v_ * inv_l.cwiseSqrt().asDiagonal();
  b_ = MatrixXd::Identity(m, m);
  b_.selfadjointView<Eigen::Lower>().rankUpdate(vs_);
  b_.triangularView<Eigen::StrictlyUpper>() = b_.transpose();
  lb_ = b_;
  FactoriseWithJitter(&lb_, jitter);
  lb_.triangularView<Eigen::StrictlyUpper>().setZero();
  const double log_det = LogDetFromFactor(lb_) + lambda_.array().log().sum();
  // c = L_B^-1 V Lambda^-1 Y
  const MatrixXd ly = inv_l.asDiagonal() * y;
  c_.noalias() = v_ * ly;
  lb_.triangularView<Eigen::Lower>().solveInPlace(c_);
  const double quad = y.cwiseProduct(ly).sum() - c_.squaredNorm();
  double value = 0.5 * d * log_det + 0.5 * quad + 0.5 * static_cast<double>(n) * d * kLog2Pi;
  const double trace = kdiag.sum() - qdiag.sum();  // tr(K_ff - Q)
  if (type == Approximation::kVfe) value += 0.5 * d * beta * trace;  // [T09 eq. 9]
  if (grad == nullptr) return value;

  // alpha = Lambda^-1 (Y - V^T B^-1 V Lambda^-1 Y)
  MatrixXd e = c_;
  lb_.triangularView<Eigen::Lower>().transpose().solveInPlace(e);  // B^-1 V Lambda^-1 Y (M x D)
  alpha_ = ly;
  alpha_.noalias() -= inv_l.asDiagonal() * (v_.transpose() * e);
  grad->d_y = alpha_;
  // K_uu^-1 K_uf alpha = L_uu^-T V alpha
  ba_.noalias() = v_ * alpha_;
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(ba_);
  // t = L_B^-1 V; A^-1 K_uf Lambda^-1 = L_uu^-T L_B^-T t Lambda^-1
  t_ = v_;
  lb_.triangularView<Eigen::Lower>().solveInPlace(t_);
  const VectorXd sinv_diag =
      inv_l.array() - t_.colwise().squaredNorm().transpose().array() * inv_l.array().square();  // [(Q+L)^-1]_ii
  const VectorXd g = 0.5 * (d * sinv_diag.array() - alpha_.rowwise().squaredNorm().array());
  w_ = t_ * inv_l.asDiagonal();
  lb_.triangularView<Eigen::Lower>().transpose().solveInPlace(w_);
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(w_);
  grad->d_kuf = d * w_;
  grad->d_kuf.noalias() -= ba_ * alpha_.transpose();
  // K_uu^-1 - A^-1 = L_uu^-T (I - B^-1) L_uu^-1
  InverseFromFactor(lb_, &binv_);
  MatrixXd p = MatrixXd::Identity(m, m) - binv_;
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(p);
  MatrixXd pt = p.transpose();
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(pt);
  grad->d_kuu = -0.5 * d * pt;
  grad->d_kuu.noalias() += 0.5 * ba_ * ba_.transpose();
  grad->d_log_beta = -s2 * g.sum();
  grad->d_kdiag = VectorXd::Zero(n);
  if (type == Approximation::kVfe || type == Approximation::kFitc) {
    u_ = v_;  // K_uu^-1 K_uf = L_uu^-T V
    luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(u_);
    if (type == Approximation::kVfe) {
      // Trace term D beta/2 (sum_i k_ii - tr(K_uu^-1 K_uf K_fu))  [T09 eq. 9]
      grad->d_kuf.noalias() -= (d * beta) * u_;
      grad->d_kuu.selfadjointView<Eigen::Lower>().rankUpdate(u_, 0.5 * d * beta);
      grad->d_kdiag.setConstant(0.5 * d * beta);
      grad->d_log_beta += 0.5 * d * beta * trace;
    } else {
      // Lambda_ii = k_ii - q_ii + beta^-1: dL/dk_ii = g_i and -g_i through Q
      grad->d_kuf.noalias() -= 2.0 * (u_ * g.asDiagonal());
      const MatrixXd ug = u_ * g.cwiseMax(0.0).cwiseSqrt().asDiagonal();
      const MatrixXd ugn = u_ * (-g).cwiseMax(0.0).cwiseSqrt().asDiagonal();
      grad->d_kuu.selfadjointView<Eigen::Lower>().rankUpdate(ug, 1.0);
      grad->d_kuu.selfadjointView<Eigen::Lower>().rankUpdate(ugn, -1.0);
      grad->d_kdiag = g;
    }
    grad->d_kuu.triangularView<Eigen::StrictlyUpper>() = grad->d_kuu.transpose();
  }
  grad->d_kuu = 0.5 * (grad->d_kuu + grad->d_kuu.transpose());
  // The fixed jitter eps mean(diag K_uu) depends on K_uu's diagonal: d/dK_ii adds eps/M tr(dL/dK_uu).
  grad->d_kuu.diagonal().array() += kInducingJitter / static_cast<double>(m) * grad->d_kuu.trace();
  return value;
}

}  // namespace mfgp::model
