#include "eval/content_samples.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/error.h"

namespace mfgp::eval {

using model::MatrixXd;
using model::VectorXd;

namespace {

// One trajectory's own transitions so far (t of them): what its next step conditions on besides P0.
struct OwnState {
  MatrixXd inputs;  // t x q: x_0 .. x_{t-1}
  MatrixXd cross;   // n x t: k_X(X, x_j) with P0's inputs X
  MatrixXd factor;  // t x t lower: L, Q = C0(A, A) + a4^-1 I = L L^T
  MatrixXd white;   // t x q: L^-1 r (the steps' standard normal draws)
};

}  // namespace

std::vector<MatrixXd> SampleTrajectories(const model::DynamicsPosterior& dynamics, const Eigen::RowVectorXd& start,
                                         int steps, int samples, std::uint64_t seed, double lambda) {
  const model::GpPosterior& gp = dynamics.gp();
  const Eigen::Index q = gp.inputs()[0].cols();
  if (steps < 1 || samples < 1) throw Error(ErrorKind::kInternal, "", "SampleTrajectories needs steps, samples >= 1");
  if (!(lambda > 0) || !std::isfinite(lambda)) throw Error(ErrorKind::kInternal, "", "the dynamics weight must be > 0");
  const double temper = 1.0 / std::sqrt(lambda);
  if (start.size() != q) {
    throw Error(
        ErrorKind::kInternal, "",
        "the trajectory start has " + std::to_string(start.size()) + " columns, the dynamics " + std::to_string(q));
  }
  const model::Covariance& k = gp.covariance();
  const double noise = gp.noise_variance();  // a4^-1
  const Eigen::Index n = gp.size();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);

  std::vector<MatrixXd> out(static_cast<std::size_t>(samples), MatrixXd(steps, q));
  std::vector<OwnState> own(static_cast<std::size_t>(samples));
  for (OwnState& o : own) {
    o.inputs.resize(steps, q);
    o.cross.resize(n, steps);
    o.factor = MatrixXd::Zero(steps, steps);
    o.white.resize(steps, q);
  }
  MatrixXd current = start.replicate(samples, 1);  // S x q: every sample's x_t
  for (int t = 0; t < steps; ++t) {
    // P0 at every sample's current point, in one pass: k(X, x) and P0's solve with it.
    const MatrixXd ks = k.Cross({current}, gp.inputs()).transpose();  // n x S
    const MatrixXd solved = gp.Solve(ks);                             // n x S: K^-1 k(X, x)
    const MatrixXd m0 = ks.transpose() * gp.weights();                // S x q   [WFH07 eq. 6]
    const VectorXd prior = k.Diagonal({current});
    for (int s = 0; s < samples; ++s) {
      OwnState& o = own[static_cast<std::size_t>(s)];
      const Eigen::RowVectorXd x = current.row(s);
      // v0 = k(x, x) - k(x, X) K^-1 k(X, x)  [WFH07 eq. 7]
      const double v0 = prior[s] - ks.col(s).dot(solved.col(s));
      Eigen::RowVectorXd mean = m0.row(s);
      double v = v0;
      VectorXd u;
      if (t > 0) {
        const MatrixXd a = o.inputs.topRows(t);
        // c = C0(A, x) = k(A, x) - k(A, X) K^-1 k(X, x); u = L^-1 c
        u = k.Cross({a}, {MatrixXd(x)}) - o.cross.leftCols(t).transpose() * solved.col(s);
        o.factor.topLeftCorner(t, t).triangularView<Eigen::Lower>().solveInPlace(u);
        mean += u.transpose() * o.white.topRows(t);  // m0 + c^T Q^-1 r = m0 + u^T L^-1 r
        v -= u.squaredNorm();
      }
      const double sd = std::sqrt(std::max(v, 0.0) + noise);  // the GP's, untempered
      Eigen::RowVectorXd draw(q);
      for (Eigen::Index j = 0; j < q; ++j) draw[j] = temper * normal(rng);
      const Eigen::RowVectorXd next = mean + sd * draw;  // variance (v + a4^-1) / lambda
      // The transition x_t -> x_{t+1} joins the trajectory's own observations.
      o.inputs.row(t) = x;
      o.cross.col(t) = ks.col(s);
      if (t > 0) o.factor.row(t).head(t) = u.transpose();
      o.factor(t, t) = sd;
      o.white.row(t) = draw;  // (x_{t+1} - m0 - u^T L^-1 r) / sd, the new row of L^-1 r
      out[static_cast<std::size_t>(s)].row(t) = next;
      current.row(s) = next;
    }
  }
  return out;
}

}  // namespace mfgp::eval
