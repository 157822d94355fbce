#include "eval/moment_matching.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "core/error.h"

namespace mfgp::eval {

using model::MatrixXd;
using model::VectorXd;

namespace {

// |A|^-1/2 and A^-1 of a symmetric positive definite q x q matrix, Cholesky with checked status.
void FactorSpd(const MatrixXd& a, double* inv_sqrt_det, MatrixXd* inverse) {
  const Eigen::LLT<MatrixXd> llt(a);
  if (llt.info() != Eigen::Success) {
    throw Error(ErrorKind::kNumeric, "", "moment matching: an input covariance is not positive definite");
  }
  *inv_sqrt_det = 1.0 / llt.matrixL().toDenseMatrix().diagonal().prod();
  *inverse = llt.solve(MatrixXd::Identity(a.rows(), a.cols()));
}

}  // namespace

KernelExpectations RbfLinearExpectations(const MatrixXd& points, double a1, double gamma, double a3,
                                         const GaussianInput& x) {
  const Eigen::Index n = points.rows(), q = points.cols();
  if (x.mean.size() != q || x.cov.rows() != q || x.cov.cols() != q) {
    throw Error(ErrorKind::kInternal, "", "RbfLinearExpectations: the input does not match the points");
  }
  const MatrixXd& s = x.cov;
  const Eigen::RowVectorXd m = x.mean.transpose();
  const MatrixXd id = MatrixXd::Identity(q, q);
  KernelExpectations out;
  out.self = a1 + a3 * (s.trace() + x.mean.squaredNorm());
  out.l = a3 * (points * x.mean);
  out.ll = a3 * a3 * (points * (s + x.mean * m) * points.transpose());
  if (a1 != 0.0) {
    const MatrixXd u = (-points).rowwise() + m;  // rows u_i = m - x_i
    // r_i = |I + g S|^-1/2 exp(-u_i^T (S + I/g)^-1 u_i / 2)  (the product of two Gaussians [Rasmussen & Williams 2006,
    // eq. A.7])
    double det1 = 0.0, det2 = 0.0, unused = 0.0;
    MatrixXd p1, p2, tmp;
    FactorSpd(id + gamma * s, &det1, &tmp);
    FactorSpd(s + id / gamma, &unused, &p1);
    const VectorXd r = det1 * (-0.5 * ((u * p1).cwiseProduct(u)).rowwise().sum()).array().exp().matrix();
    out.l += a1 * r;
    // E[rbf_i rbf_j] = |I + 2g S|^-1/2 exp(-g/4 |x_i - x_j|^2) exp(-(m - z_ij)^T P2 (m - z_ij) / 2),
    // m - z_ij = (u_i + u_j) / 2, P2 = (S + I/(2g))^-1  (the same, for exp(-g |x - z_ij|^2))
    FactorSpd(id + 2.0 * gamma * s, &det2, &tmp);
    FactorSpd(s + id / (2.0 * gamma), &unused, &p2);
    const MatrixXd g = u * p2 * u.transpose();
    const VectorXd gd = g.diagonal();
    const VectorXd sq = u.rowwise().squaredNorm();
    MatrixXd r2(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i < n; ++i) {
        const double dist2 = sq[i] + sq[j] - 2.0 * u.row(i).dot(u.row(j));  // |x_i - x_j|^2
        const double quad = 0.25 * (gd[i] + gd[j] + 2.0 * g(i, j));
        r2(i, j) = std::exp(-0.25 * gamma * dist2 - 0.5 * quad);
      }
    }
    out.ll += a1 * a1 * det2 * r2;
    if (a3 != 0.0) {
      // E[rbf_i(x) x] = r_i mu_i, mu_i = m + S P1 (x_i - m) = m - S P1 u_i
      const MatrixXd mu = (-(u * p1 * s)).rowwise() + m;                  // n x q (S, P1 symmetric)
      const MatrixXd cross = r.asDiagonal() * (mu * points.transpose());  // (i, j): r_i mu_i^T x_j
      out.ll += a1 * a3 * (cross + cross.transpose());
    }
  }
  return out;
}

std::vector<GaussianInput> MomentTrajectory(const model::Model& model, const model::DynamicsPosterior& dynamics,
                                            const Eigen::RowVectorXd& start, int steps, double lambda) {
  const model::GpPosterior& gp = dynamics.gp();
  const MatrixXd& points = gp.inputs()[0];
  const Eigen::Index q = points.cols(), n = points.rows();
  if (steps < 1 || start.size() != q || !(lambda > 0.0)) {
    throw Error(ErrorKind::kInternal, "", "MomentTrajectory: bad start, steps or dynamics weight");
  }
  const double* a = model.hyper.alpha;
  // K_X^-1 by two triangular solves, once: tr(K^-1 L) at each step is then an O(n^2) elementwise sum
  // (a solve per step would cost O(n^3)); it is never used to solve for the weights.
  const MatrixXd k_inv = gp.Solve(MatrixXd::Identity(n, n));
  const MatrixXd& b = gp.weights();  // K_X^-1 X_out, n x q
  std::vector<GaussianInput> out;
  GaussianInput x{start.transpose(), MatrixXd::Zero(q, q)};
  for (int t = 0; t < steps; ++t) {
    const KernelExpectations e = RbfLinearExpectations(points, a[0], a[1], a[2], x);
    GaussianInput next;
    next.mean = b.transpose() * e.l;  // E_x[k(x, X) K^-1 X_out]  [WFH07 eq. 6 averaged over x]
    // Cov = B^T L B - m m^T + (E[sigma^2] + a4^-1) / lambda I: the law of total variance over x of
    // [WFH07 eq. 6-7]
    const double expected_var = std::max(0.0, e.self - k_inv.cwiseProduct(e.ll).sum());
    next.cov = b.transpose() * e.ll * b - next.mean * next.mean.transpose();
    next.cov = 0.5 * (next.cov + next.cov.transpose());
    next.cov.diagonal().array() += (expected_var + gp.noise_variance()) / lambda;
    if (!next.cov.allFinite() || !next.mean.allFinite()) {
      throw Error(ErrorKind::kNumeric, "", "moment matching: step " + std::to_string(t + 1) + " is not finite");
    }
    out.push_back(next);
    x = next;
  }
  return out;
}

model::Posterior MappingMoments(const model::Model& model, const model::MappingPosterior& mapping,
                                const std::vector<VectorXd>& style, const std::vector<GaussianInput>& content) {
  const int cf = model.config.ContentFactor();
  if (cf < 0) throw Error(ErrorKind::kUsage, "", "moment matching needs a content factor");
  const model::FactorConfig& fc = model.config.factors[static_cast<std::size_t>(cf)];
  const model::ProductCovariance product(model);
  const model::GpPosterior& gp = mapping.gp();
  const model::Inputs& observed = gp.inputs();
  const Eigen::Index n = gp.size(), q = observed[static_cast<std::size_t>(cf)].cols();
  const Eigen::Index d = gp.weights().cols();
  // The style factors' part of k(z*, z_i) (constant: the style is fixed) and of k(z*, z*).
  const model::Inputs query = model::FrameInputs(model, style, MatrixXd::Zero(1, q));
  VectorXd c = VectorXd::Ones(n);
  double c_self = 1.0;
  for (std::size_t f = 0; f < product.factors(); ++f) {
    if (static_cast<int>(f) == cf) continue;
    c.array() *= product.FactorCross(f, observed[f], query[f]).col(0).array();
    c_self *= product.FactorCross(f, query[f], query[f])(0, 0);
  }
  double a1 = 0.0, a3 = 0.0;
  if (fc.kernel == model::KernelType::kRbf) {
    a1 = 1.0;
  } else {
    a3 = 1.0;
  }
  const double gamma = product.gamma(static_cast<std::size_t>(cf));
  const MatrixXd k_inv = gp.Solve(MatrixXd::Identity(n, n));
  const MatrixXd& weights = gp.weights();                         // K^-1 Y, n x D
  const VectorXd scale = mapping.w().array().square().inverse();  // w_d^-2  [WFH07 eq. 15]
  model::Posterior out;
  out.mean.resize(static_cast<Eigen::Index>(content.size()), d);
  out.variance.resize(out.mean.rows(), d);
  out.noise = scale / model.hyper.beta;
  const MatrixXd& points = observed[static_cast<std::size_t>(cf)];
  for (std::size_t t = 0; t < content.size(); ++t) {
    const KernelExpectations e = RbfLinearExpectations(points, a1, gamma, a3, content[t]);
    const VectorXd l = c.cwiseProduct(e.l);
    const MatrixXd ll = c.asDiagonal() * e.ll * c.asDiagonal();
    const Eigen::RowVectorXd mean = l.transpose() * weights;  // [WFH07 eq. 6 averaged over x]
    const double expected_var = std::max(0.0, c_self * e.self - k_inv.cwiseProduct(ll).sum());
    const Eigen::RowVectorXd second = (weights.cwiseProduct(ll * weights)).colwise().sum();  // a_d^T L a_d
    const Eigen::Index row = static_cast<Eigen::Index>(t);
    out.mean.row(row) = mean;
    out.variance.row(row) = (second - mean.cwiseProduct(mean)).cwiseMax(0.0) + expected_var * scale.transpose();
  }
  return out;
}

}  // namespace mfgp::eval
