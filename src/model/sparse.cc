#include "model/sparse.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/constants.h"
#include "core/error.h"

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

// dL/dK_uu made symmetric, with the fixed jitter's part: eps mean(diag K_uu) depends on K_uu's
// diagonal, so d/dK_ii adds eps/M tr(dL/dK_uu). Linear, so it applies to each part alone.
void FinishKuuGradient(MatrixXd* d_kuu) {
  *d_kuu = 0.5 * (*d_kuu + d_kuu->transpose());
  d_kuu->diagonal().array() += kInducingJitter / static_cast<double>(d_kuu->rows()) * d_kuu->trace();
}

// The lower triangle of a symmetric M x M matrix, column by column, to and from a buffer.
double* PackLower(const MatrixXd& a, double* out) {
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = j; i < a.rows(); ++i) *out++ = a(i, j);
  return out;
}
// a += the packed lower triangle, mirrored to the upper one. Returns the end of what was read.
const double* AddPackedLower(const double* in, MatrixXd* a) {
  for (Eigen::Index j = 0; j < a->cols(); ++j) {
    for (Eigen::Index i = j; i < a->rows(); ++i, ++in) {
      (*a)(i, j) += *in;
      if (i != j) (*a)(j, i) += *in;
    }
  }
  return in;
}

double MaxRowSquaredNorm(const MatrixXd& v) { return v.rows() == 0 ? 0.0 : v.rowwise().squaredNorm().maxCoeff(); }
double MaxColumnNorm(const MatrixXd& y) { return y.cols() == 0 ? 0.0 : y.colwise().norm().maxCoeff(); }

}  // namespace

// Per block (its own matrices): V_b = L_uu^-1 K_uf,b; for fitc Lambda_b = diag(K_ff - Q) + beta^-1
// [QR05 eq. 20]; the terms S_b = V_b Lambda_b^-1 V_b^T (lower triangle) and R_b = V_b Lambda_b^-1 Y_b,
// bounded a priori by Cauchy-Schwarz (|S_ij| <= max_i |row i of V_b Lambda_b^-1/2|^2, |R_id| <= that
// row's norm times |Lambda_b^-1/2 y_d|), so that they are summed as they are made.
void SparseGaussian::SumStatistics(const std::vector<SparseBlock>& blocks, int clips, bool fitc, double beta,
                                   Collective* collective) {
  const Eigen::Index m = luu_.rows();
  const Eigen::Index d = blocks.front().y.cols();
  v_.resize(blocks.size());
  if (fitc) {
    lambda_.resize(blocks.size());
    inv_l_.resize(blocks.size());
  }
  double bound_s = 0.0, bound_r = 0.0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    v_[b].noalias() = linv_ * blocks[b].kuf;
    if (fitc) {
      const VectorXd qdiag = v_[b].colwise().squaredNorm().transpose();
      lambda_[b] = (blocks[b].kdiag - qdiag).cwiseMax(0.0).array() + 1.0 / beta;
      inv_l_[b] = lambda_[b].cwiseInverse();
      const VectorXd root = inv_l_[b].cwiseSqrt();
      const double rows = MaxRowSquaredNorm(v_[b] * root.asDiagonal());
      bound_s = std::max(bound_s, rows);
      bound_r = std::max(bound_r, std::sqrt(rows) * MaxColumnNorm(root.asDiagonal() * blocks[b].y));
    } else {
      const double rows = MaxRowSquaredNorm(v_[b]);
      bound_s = std::max(bound_s, rows);
      bound_r = std::max(bound_r, std::sqrt(rows) * MaxColumnNorm(blocks[b].y));
    }
  }
  const std::size_t tri = static_cast<std::size_t>(m * (m + 1) / 2), rect = static_cast<std::size_t>(m * d);
  sum_.Reset({tri, rect}, clips);
  sum_.SetBounds({bound_s, bound_r}, collective);
  packed_.resize(tri + rect);
  MatrixXd sb(m, m), rb, vs;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    sb.setZero();
    if (fitc) {
      vs.noalias() = v_[b] * inv_l_[b].cwiseSqrt().asDiagonal();
      sb.selfadjointView<Eigen::Lower>().rankUpdate(vs);
      rb.noalias() = v_[b] * (inv_l_[b].asDiagonal() * blocks[b].y);
    } else {
      sb.selfadjointView<Eigen::Lower>().rankUpdate(v_[b]);
      rb.noalias() = v_[b] * blocks[b].y;
    }
    double* out = PackLower(sb, packed_.data());
    std::copy(rb.data(), rb.data() + rb.size(), out);
    sum_.Add(packed_.data());
  }
  sum_.Finish(collective, /*all=*/true, packed_.data());
  s_ = MatrixXd::Zero(m, m);
  c_ = Eigen::Map<const MatrixXd>(AddPackedLower(packed_.data(), &s_), m, d);
}

void SparseGaussian::Evaluate(Approximation type, const MatrixXd& kuu, const std::vector<SparseBlock>& blocks,
                              int clips, double beta, bool gradient, bool root_part, SparseResult* result,
                              JitterLog* jitter, Collective* collective) {
  if (blocks.empty()) throw Error(ErrorKind::kInternal, "SparseGaussian", "no blocks");
  const Eigen::Index m = kuu.rows();
  const double d = static_cast<double>(blocks.front().y.cols());
  // K_uu = L_uu L_uu^T (with the fixed inducing jitter). The M x n products below go through the
  // explicit M x M inverses L_uu^-1 and A^-1 (GEMM at the machine's dense rate, where a triangular
  // solve with n right-hand sides runs at a fraction of it); the M x M algebra stays factored.
  luu_ = kuu;
  AddInducingJitter(&luu_);
  FactoriseWithJitter(&luu_, jitter);
  luu_.triangularView<Eigen::StrictlyUpper>().setZero();
  linv_ = MatrixXd::Identity(m, m);
  luu_.triangularView<Eigen::Lower>().solveInPlace(linv_);  // L_uu^-1
  result->blocks.resize(blocks.size());
  result->value = 0.0;
  result->d_log_beta = 0.0;
  result->d_kuu.resize(0, 0);
  if (type == Approximation::kFitc) {
    SumStatistics(blocks, clips, true, beta, collective);
    EvaluateFitc(blocks, clips, beta, gradient, root_part, result, jitter, collective);
    return;
  }
  // dtc and vfe, Lambda = beta^-1 I, in the whitened basis V = L_uu^-1 K_uf (an unwhitened
  // A = K_uu + beta K_uf K_fu loses the objective to rounding when K_uu is ill-conditioned:
  // measured noise of 1e2 on an objective of 3e5 at N = 4254), with the statistics S = V V^T and
  // R = V Y summed over the blocks:
  //   B = I + beta S = L_B L_B^T,  log|Q + Lambda| = log|B| - N log beta,  tr Q = |V|_F^2,
  //   c = L_B^-1 beta R,  y^T (Q + Lambda)^-1 y = beta |Y|^2 - |c|^2,
  //   alpha = beta Y - beta V^T B^-1 (beta R),  tr (Q + Lambda)^-1 = beta (N - M + tr B^-1),
  //   V alpha = beta R - beta S B^-1 beta R = B^-1 beta R,
  //   P = K_uu^-1 - A^-1 = L_uu^-T (I - B^-1) L_uu^-1,  A^-1 = L_uu^-T B^-1 L_uu^-1,
  //   dL/dK_uf = D beta A^-1 K_uf - K_uu^-1 K_uf alpha alpha^T  [dtc],
  //   and with vfe's -D beta K_uu^-1 K_uf: -D beta P K_uf - ...
  // A block's terms are its frames' (N -> n_b, |Y|^2 -> |Y_b|^2, tr(K_ff - Q) over its frames);
  // log|B|, |c|^2, tr B^-1 - M and dL/dK_uu are the statistics'.
  SumStatistics(blocks, clips, false, beta, collective);
  b_ = beta * s_;
  b_.diagonal().array() += 1.0;
  lb_ = b_;
  FactoriseWithJitter(&lb_, jitter);
  lb_.triangularView<Eigen::StrictlyUpper>().setZero();
  c_ *= beta;  // beta R
  e_ = c_;
  lb_.triangularView<Eigen::Lower>().solveInPlace(e_);  // L_B^-1 beta R
  if (root_part) result->value = 0.5 * d * LogDetFromFactor(lb_) - 0.5 * e_.squaredNorm();
  const bool vfe = type == Approximation::kVfe;
  std::vector<double> trace(blocks.size(), 0.0);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const SparseBlock& blk = blocks[b];
    const double n = static_cast<double>(blk.y.rows());
    double value = -0.5 * d * n * std::log(beta) + 0.5 * beta * blk.y.squaredNorm() + 0.5 * n * d * kLog2Pi;
    trace[b] = blk.kdiag.sum() - v_[b].squaredNorm();  // the block's tr(K_ff - Q)
    if (vfe) value += 0.5 * d * beta * trace[b];       // [T09 eq. 9]
    result->blocks[b].value = value;
  }
  if (!gradient) return;

  lb_.triangularView<Eigen::Lower>().transpose().solveInPlace(e_);  // B^-1 beta R
  ba_ = e_;  // V alpha = B^-1 beta R, then K_uu^-1 K_uf alpha = L_uu^-T V alpha
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(ba_);
  InverseFromFactor(lb_, &binv_);
  const MatrixXd p = linv_.transpose() * (MatrixXd::Identity(m, m) - binv_) * linv_;  // K_uu^-1 - A^-1
  const MatrixXd left = vfe ? MatrixXd(-(d * beta) * p) : MatrixXd((d * beta) * (linv_.transpose() * binv_ * linv_));
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const SparseBlock& blk = blocks[b];
    SparseBlockPart& part = result->blocks[b];
    const double n = static_cast<double>(blk.y.rows());
    part.d_y = beta * blk.y;
    part.d_y.noalias() -= beta * (v_[b].transpose() * e_);  // alpha
    part.d_kuf.noalias() = left * blk.kuf;
    part.d_kuf.noalias() -= ba_ * part.d_y.transpose();
    // tr (Q + Lambda)^-1 = beta (N - M + tr B^-1): the block's beta n_b here, the rest the statistics'.
    part.d_log_beta = -(0.5 * (d * beta * n - part.d_y.squaredNorm())) / beta;
    part.d_kdiag = VectorXd::Constant(blk.y.rows(), vfe ? 0.5 * d * beta : 0.0);
    if (vfe) part.d_log_beta += 0.5 * d * beta * trace[b];
  }
  if (!root_part) return;
  result->d_kuu = (-0.5 * d) * p;
  result->d_kuu.noalias() += 0.5 * ba_ * ba_.transpose();
  result->d_log_beta = -0.5 * d * (binv_.trace() - static_cast<double>(m));
  // D beta/2 K_uu^-1 K_uf K_fu K_uu^-1 = D/2 L_uu^-T (B - I) L_uu^-1
  if (vfe) result->d_kuu.noalias() += (0.5 * d) * (linv_.transpose() * (b_ - MatrixXd::Identity(m, m)) * linv_);
  FinishKuuGradient(&result->d_kuu);
}

// fitc: heteroscedastic Lambda in the whitened basis: B = I + S,
// log|Q + Lambda| = log|B| + sum_i log Lambda_i, y^T (Q + Lambda)^-1 y = y^T Lambda^-1 y - |L_B^-1 R|^2.
void SparseGaussian::EvaluateFitc(const std::vector<SparseBlock>& blocks, int clips, double beta, bool gradient,
                                  bool root_part, SparseResult* result, JitterLog* jitter, Collective* collective) {
  const double d = static_cast<double>(blocks.front().y.cols());
  const double s2 = 1.0 / beta;
  b_ = s_;
  b_.diagonal().array() += 1.0;
  lb_ = b_;
  FactoriseWithJitter(&lb_, jitter);
  lb_.triangularView<Eigen::StrictlyUpper>().setZero();
  lb_.triangularView<Eigen::Lower>().solveInPlace(c_);  // c = L_B^-1 R
  if (root_part) result->value = 0.5 * d * LogDetFromFactor(lb_) - 0.5 * c_.squaredNorm();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const SparseBlock& blk = blocks[b];
    const double n = static_cast<double>(blk.y.rows());
    result->blocks[b].value = 0.5 * d * lambda_[b].array().log().sum() +
                              0.5 * blk.y.cwiseProduct(inv_l_[b].asDiagonal() * blk.y).sum() + 0.5 * n * d * kLog2Pi;
  }
  if (!gradient) return;

  // alpha = Lambda^-1 (Y - V^T B^-1 R)
  e_ = c_;
  lb_.triangularView<Eigen::Lower>().transpose().solveInPlace(e_);  // B^-1 R (M x D)
  // K_uu^-1 K_uf alpha = L_uu^-T V alpha, and V alpha (over all frames) = R - S B^-1 R = B^-1 R.
  ba_ = e_;
  luu_.triangularView<Eigen::Lower>().transpose().solveInPlace(ba_);
  // A^-1 = L_uu^-T B^-1 L_uu^-1 and K_uu^-1 - A^-1 = L_uu^-T (I - B^-1) L_uu^-1 (M x M)
  InverseFromFactor(lb_, &binv_);
  ainv_.noalias() = linv_.transpose() * binv_ * linv_;
  kinv_.noalias() = linv_.transpose() * linv_;
  MatrixXd w, ug, frames;
  u_.resize(blocks.size());
  double bound = 0.0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const SparseBlock& blk = blocks[b];
    SparseBlockPart& part = result->blocks[b];
    const VectorXd& inv_l = inv_l_[b];
    part.d_y = inv_l.asDiagonal() * blk.y;
    part.d_y.noalias() -= inv_l.asDiagonal() * (v_[b].transpose() * e_);  // alpha
    // W = A^-1 K_uf Lambda^-1; [(Q + Lambda)^-1]_ii = 1/Lambda_i - k_i^T A^-1 k_i / Lambda_i^2
    w.noalias() = ainv_ * blk.kuf;
    const VectorXd kak = blk.kuf.cwiseProduct(w).colwise().sum().transpose();
    w = w * inv_l.asDiagonal();
    const VectorXd sinv_diag = inv_l.array() - kak.array() * inv_l.array().square();
    part.d_kdiag = 0.5 * (d * sinv_diag.array() - part.d_y.rowwise().squaredNorm().array());
    const VectorXd& g = part.d_kdiag;
    part.d_kuf.noalias() = d * w;
    part.d_kuf.noalias() -= ba_ * part.d_y.transpose();
    part.d_log_beta = -s2 * g.sum();
    // Lambda_ii = k_ii - q_ii + beta^-1: dL/dk_ii = g_i and -g_i through Q
    u_[b].noalias() = kinv_ * blk.kuf;  // K_uu^-1 K_uf
    part.d_kuf.noalias() -= 2.0 * (u_[b] * g.asDiagonal());
    // |(U diag(g) U^T)_ij| <= max |g| max_i |row i of U|^2
    if (g.size() > 0) bound = std::max(bound, g.cwiseAbs().maxCoeff() * MaxRowSquaredNorm(u_[b]));
  }
  // The frames' part of dL/dK_uu, sum_b U_b diag(g_b) U_b^T, summed over every rank's blocks like
  // the statistics (to the root: only its gradient needs it), so that the kernel's chain rule
  // runs once on the sum.
  const Eigen::Index m = luu_.rows();
  const std::size_t tri = static_cast<std::size_t>(m * (m + 1) / 2);
  sum_.Reset({tri}, clips);
  sum_.SetBounds({bound}, collective);
  packed_.resize(tri);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    ug.noalias() = u_[b] * result->blocks[b].d_kdiag.asDiagonal();
    frames.noalias() = ug * u_[b].transpose();
    PackLower(frames, packed_.data());
    sum_.Add(packed_.data());
  }
  sum_.Finish(collective, /*all=*/false, packed_.data());
  if (!root_part) return;
  result->d_kuu = (-0.5 * d) * (kinv_ - ainv_);
  result->d_kuu.noalias() += 0.5 * ba_ * ba_.transpose();
  AddPackedLower(packed_.data(), &result->d_kuu);
  FinishKuuGradient(&result->d_kuu);
}

}  // namespace mfgp::model
