#include "synth/hull.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace mfgp::synth {

using Eigen::MatrixXd;
using Eigen::VectorXd;

VectorXd ProjectToSimplex(const VectorXd& u) {
  // [Duchi et al. 2008, Fig. 1]: sort u descending; rho = max{j : u_j - (sum_{i<=j} u_i - 1) / j > 0};
  // theta = (sum_{i<=rho} u_i - 1) / rho; w = max(u - theta, 0).
  std::vector<double> sorted(u.data(), u.data() + u.size());
  std::sort(sorted.begin(), sorted.end(), std::greater<double>());
  double sum = 0, theta = 0;
  for (std::size_t j = 0; j < sorted.size(); ++j) {
    sum += sorted[j];
    const double t = (sum - 1.0) / static_cast<double>(j + 1);
    if (sorted[j] - t > 0) theta = t;
  }
  return (u.array() - theta).cwiseMax(0.0).matrix();
}

double HullDistance(const MatrixXd& points, const VectorXd& v) {
  const Eigen::Index n = points.rows();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  if (n <= 12) {
    // Exactly: the nearest point of the hull is the nearest point of the affine hull of some subset
    // of the points (a face) with all weights >= 0; try every subset (2^n - 1 small least-squares
    // problems: 7 for the paper's three subjects).
    double best = std::numeric_limits<double>::infinity();
    for (unsigned mask = 1; mask < (1u << n); ++mask) {
      std::vector<Eigen::Index> idx;
      for (Eigen::Index i = 0; i < n; ++i)
        if (mask & (1u << i)) idx.push_back(i);
      const VectorXd p0 = points.row(idx[0]).transpose();
      if (idx.size() == 1) {
        best = std::min(best, (p0 - v).norm());
        continue;
      }
      // x = p0 + sum_{k>0} w_k (p_k - p0), w_0 = 1 - sum_{k>0} w_k.
      MatrixXd a(points.cols(), static_cast<Eigen::Index>(idx.size()) - 1);
      for (std::size_t k = 1; k < idx.size(); ++k)
        a.col(static_cast<Eigen::Index>(k) - 1) = points.row(idx[k]).transpose() - p0;
      const Eigen::ColPivHouseholderQR<MatrixXd> qr(a);
      if (qr.rank() < a.cols()) continue;  // a degenerate face: its points' smaller faces cover it
      const VectorXd w = qr.solve(v - p0);
      if (w.minCoeff() < -1e-12 || 1.0 - w.sum() < -1e-12) continue;  // the nearest point lies outside the face
      best = std::min(best, (a * w - (v - p0)).norm());
    }
    return best;
  }
  // f(w) = 1/2 ||P^T w - v||^2, gradient P (P^T w - v), Lipschitz constant lambda_max(P P^T).
  const MatrixXd gram = points * points.transpose();
  const double lipschitz = std::max(Eigen::SelfAdjointEigenSolver<MatrixXd>(gram).eigenvalues().maxCoeff(), 1e-300);
  const VectorXd pv = points * v;
  VectorXd w = VectorXd::Constant(n, 1.0 / static_cast<double>(n)), y = w;
  double t = 1;
  // FISTA [Beck & Teboulle 2009]: w_k = proj(y - grad(y) / L); y = w_k + (t_k - 1) / t_{k+1} (w_k - w_{k-1}).
  // Stops when the Frank-Wolfe gap grad(w)^T w - min_i grad(w)_i, which bounds f(w) - f* from above
  // [Jaggi 2013, sec. 2], is below 1e-16 L (a distance error of about 1e-8 for unit-sized points),
  // or after 100000 iterations.
  for (int k = 0; k < 100000; ++k) {
    const VectorXd grad = gram * w - pv;
    if (grad.dot(w) - grad.minCoeff() <= 1e-16 * lipschitz) break;
    const VectorXd next = ProjectToSimplex(y - (gram * y - pv) / lipschitz);
    const double t_next = 0.5 * (1 + std::sqrt(1 + 4 * t * t));
    y = next + ((t - 1) / t_next) * (next - w);
    w = next;
    t = t_next;
  }
  return (points.transpose() * w - v).norm();
}

}  // namespace mfgp::synth
