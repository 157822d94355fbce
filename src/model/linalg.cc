#include "model/linalg.h"

#include <cmath>

#include "core/error.h"

namespace mfgp::model {

double FactoriseWithJitter(Eigen::MatrixXd* k, JitterLog* log) {
  const double mean_diag = k->diagonal().mean();
  if (!std::isfinite(mean_diag)) throw Error(ErrorKind::kNumeric, "", "kernel matrix is not finite");
  const Eigen::VectorXd diag = k->diagonal();
  double jitter = 0.0;
  double relative = 1e-8;
  for (int attempt = 0; attempt <= 6; ++attempt) {
    if (attempt > 0) {
      jitter = relative * mean_diag;
      k->diagonal() = diag.array() + jitter;
      relative *= 10.0;
    }
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(*k);
    if (llt.info() == Eigen::Success) {
      if (attempt > 0 && log != nullptr) {
        ++log->events;
        log->max_relative_jitter = std::max(log->max_relative_jitter, jitter / mean_diag);
      }
      return jitter;
    }
    // The failed in-place factorisation overwrote the lower triangle: restore it from the upper.
    k->triangularView<Eigen::StrictlyLower>() = k->transpose();
    k->diagonal() = diag;
  }
  throw Error(ErrorKind::kNumeric, "", "Cholesky factorisation failed even with jitter 1e-3 * mean(diag K)");
}

double LogDetFromFactor(const Eigen::MatrixXd& l) { return 2.0 * l.diagonal().array().log().sum(); }

namespace {

// In-place inverse of the lower-triangular block `a` (n x n), recursively:
//   [A 0; C B]^-1 = [A^-1 0; -B^-1 C A^-1  B^-1]
// so that the work is in triangular x dense products (Eigen's blocked kernels).
void InvertLowerInPlace(Eigen::Ref<Eigen::MatrixXd> a) {
  const Eigen::Index n = a.rows();
  if (n <= 64) {
    Eigen::MatrixXd inv = Eigen::MatrixXd::Identity(n, n);
    a.triangularView<Eigen::Lower>().solveInPlace(inv);
    a.triangularView<Eigen::Lower>() = inv;
    return;
  }
  const Eigen::Index h = n / 2;
  auto top = a.topLeftCorner(h, h);
  auto bottom = a.bottomRightCorner(n - h, n - h);
  auto c = a.bottomLeftCorner(n - h, h);
  InvertLowerInPlace(top);
  // C <- C A^-1  (A^-1 lower triangular, right multiplication)
  c = c * top.triangularView<Eigen::Lower>();
  InvertLowerInPlace(bottom);
  // C <- -B^-1 C
  c = -(bottom.triangularView<Eigen::Lower>() * c);
}

// Lower triangle of S = U^T U for lower-triangular U (LAPACK's lauum), recursively:
//   U = [A 0; C B]:  U^T U = [A^T A + C^T C,  C^T B;  B^T C,  B^T B]
// n^3/3 flops, in Eigen's blocked rank-k and triangular products.
void LowerGramInto(const Eigen::Ref<const Eigen::MatrixXd>& u, Eigen::Ref<Eigen::MatrixXd> s) {
  const Eigen::Index n = u.rows();
  if (n <= 64) {
    const Eigen::MatrixXd lower = u.triangularView<Eigen::Lower>();
    s.triangularView<Eigen::Lower>() = lower.transpose() * lower;
    return;
  }
  const Eigen::Index h = n / 2;
  const auto a = u.topLeftCorner(h, h);
  const auto b = u.bottomRightCorner(n - h, n - h);
  const auto c = u.bottomLeftCorner(n - h, h);
  LowerGramInto(a, s.topLeftCorner(h, h));
  s.topLeftCorner(h, h).selfadjointView<Eigen::Lower>().rankUpdate(c.transpose());
  s.bottomLeftCorner(n - h, h).noalias() = b.triangularView<Eigen::Lower>().transpose() * c;
  LowerGramInto(b, s.bottomRightCorner(n - h, n - h));
}

}  // namespace

void InverseFromFactor(const Eigen::MatrixXd& l, Eigen::MatrixXd* inverse, bool lower_only) {
  const Eigen::Index n = l.rows();
  Eigen::MatrixXd linv = l.triangularView<Eigen::Lower>();
  InvertLowerInPlace(linv);  // lower triangle: L^-1 (n^3/3 flops)
  // K^-1 = L^-T L^-1 (n^3/3 flops), lower triangle, then mirrored.
  inverse->resize(n, n);
  LowerGramInto(linv, *inverse);
  if (!lower_only) inverse->triangularView<Eigen::StrictlyUpper>() = inverse->transpose();
}

void SolveWithFactor(const Eigen::MatrixXd& l, Eigen::MatrixXd* b) {
  l.triangularView<Eigen::Lower>().solveInPlace(*b);
  l.triangularView<Eigen::Lower>().transpose().solveInPlace(*b);
}

}  // namespace mfgp::model
