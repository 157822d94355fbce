// Moment-matched multiple-step prediction (moment_matching.h [Girard et al. 2002]): every moment
// against its Monte Carlo estimate, and the point-input limit against the GPs' own predictions.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/error.h"
#include "eval/extrapolate.h"
#include "eval/moment_matching.h"
#include "support/synthetic.h"

using namespace mfgp;
using namespace mfgp::eval;
using namespace mfgp::model;

namespace {

double Kernel(const VectorXd& x, const VectorXd& xi, double a1, double gamma, double a3) {
  return a1 * std::exp(-0.5 * gamma * (x - xi).squaredNorm()) + a3 * x.dot(xi);
}

// A random symmetric positive definite q x q matrix of about `scale`.
MatrixXd RandomSpd(std::mt19937_64* rng, Eigen::Index q, double scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  MatrixXd a(q, q);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = n(*rng);
  return scale * (a * a.transpose() / static_cast<double>(q) + 0.1 * MatrixXd::Identity(q, q));
}

// Draws of N(mean, cov).
struct GaussianDraws {
  GaussianDraws(const GaussianInput& x, std::uint64_t seed) : mean(x.mean), root(x.cov.llt().matrixL()), rng(seed) {}
  VectorXd Next() {
    VectorXd z(mean.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = normal(rng);
    return mean + root * z;
  }
  VectorXd mean;
  MatrixXd root;
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
};

// Running mean and mean square of each entry, for a tolerance of k standard errors.
struct Moments {
  explicit Moments(Eigen::Index rows, Eigen::Index cols = 1)
      : sum(MatrixXd::Zero(rows, cols)), sum2(MatrixXd::Zero(rows, cols)) {}
  void Add(const MatrixXd& v) {
    sum += v;
    sum2 += v.cwiseProduct(v);
    ++count;
  }
  MatrixXd Mean() const { return sum / count; }
  MatrixXd StandardError() const {
    return ((sum2 / count - Mean().cwiseProduct(Mean())).cwiseMax(0.0) / count).cwiseSqrt();
  }
  MatrixXd sum, sum2;
  double count = 0.0;
};

void CheckWithin(const MatrixXd& exact, const Moments& mc, double k, double floor) {
  const MatrixXd err = (exact - mc.Mean()).cwiseAbs();
  const MatrixXd bound = (k * mc.StandardError()).array() + floor;
  for (Eigen::Index i = 0; i < err.size(); ++i) {
    INFO("entry " << i << ": exact " << exact.data()[i] << ", Monte Carlo " << mc.Mean().data()[i]);
    CHECK(err.data()[i] <= bound.data()[i]);
  }
}

}  // namespace

TEST_CASE("moment matching: the kernel expectations equal their Monte Carlo estimates", "[moments]") {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Index points = 5, q = 2;
  MatrixXd x(points, q);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = n(rng);
  const double a1 = 0.8, gamma = 1.7, a3 = 0.4;
  for (int trial = 0; trial < 3; ++trial) {
    GaussianInput in{VectorXd::Random(q), RandomSpd(&rng, q, 0.3 + 0.4 * trial)};
    const KernelExpectations e = RbfLinearExpectations(x, a1, gamma, a3, in);
    GaussianDraws draws(in, 100 + static_cast<std::uint64_t>(trial));
    Moments l(points), ll(points, points), self(1);
    for (int s = 0; s < 200000; ++s) {
      const VectorXd z = draws.Next();
      VectorXd k(points);
      for (Eigen::Index i = 0; i < points; ++i) k[i] = Kernel(z, x.row(i).transpose(), a1, gamma, a3);
      l.Add(k);
      ll.Add(k * k.transpose());
      self.Add(MatrixXd::Constant(1, 1, Kernel(z, z, a1, gamma, a3)));
    }
    CheckWithin(e.l, l, 5.0, 1e-12);
    CheckWithin(e.ll, ll, 5.0, 1e-12);
    CheckWithin(MatrixXd::Constant(1, 1, e.self), self, 5.0, 1e-12);
    // The RBF part alone (a3 = 0) and the linear alone (a1 = 0) add up to the whole l.
    const KernelExpectations rbf = RbfLinearExpectations(x, a1, gamma, 0.0, in);
    const KernelExpectations lin = RbfLinearExpectations(x, 0.0, gamma, a3, in);
    CHECK((rbf.l + lin.l - e.l).norm() < 1e-12);
  }
}

TEST_CASE("moment matching: at a point input the expectations are the kernel itself", "[moments]") {
  const MatrixXd x = MatrixXd::Random(4, 3);
  const GaussianInput at{VectorXd::Random(3), MatrixXd::Zero(3, 3)};
  const KernelExpectations e = RbfLinearExpectations(x, 1.3, 0.6, 0.2, at);
  VectorXd k(4);
  for (int i = 0; i < 4; ++i) k[i] = Kernel(at.mean, x.row(i).transpose(), 1.3, 0.6, 0.2);
  CHECK((e.l - k).norm() < 1e-12);
  CHECK((e.ll - k * k.transpose()).norm() < 1e-12);
  CHECK(e.self == Approx(Kernel(at.mean, at.mean, 1.3, 0.6, 0.2)).epsilon(1e-14));
}

TEST_CASE("moment matching: the dynamics steps match the GP's predictive and its Monte Carlo propagation",
          "[moments]") {
  const Model m = mfgp::testing::TrainedVariant("gpdm-style", 10, 4, 30);
  JitterLog jitter;
  const DynamicsPosterior dynamics(m, &jitter);
  const GpPosterior& gp = dynamics.gp();
  const Eigen::RowVectorXd start = m.Points(m.config.ContentFactor()).row(5);
  const double lambda = 2.0;
  const std::vector<GaussianInput> steps = MomentTrajectory(m, dynamics, start, 3, lambda);
  REQUIRE(steps.size() == 3);
  // Step 1 from a point: the GP's own mean, variance (v0 + a4^-1) / lambda on the diagonal.
  MatrixXd m1;
  VectorXd v1;
  gp.MeanAndVariance({MatrixXd(start)}, &m1, &v1);
  CHECK((steps[0].mean - m1.row(0).transpose()).norm() < 1e-10);
  const MatrixXd expected = (v1[0] + gp.noise_variance()) / lambda * MatrixXd::Identity(3, 3);
  CHECK((steps[0].cov - expected).norm() < 1e-10);
  // Step 2: x_1 ~ N(steps[0]) mapped through the GP's predictive, by Monte Carlo: the mean of the
  // means, and the mean variance plus the covariance of the means (the law of total variance).
  GaussianDraws draws(steps[0], 7);
  Moments mean(3), second(3, 3), var(1);
  for (int s = 0; s < 100000; ++s) {
    MatrixXd mu;
    VectorXd v;
    gp.MeanAndVariance({MatrixXd(draws.Next().transpose())}, &mu, &v);
    mean.Add(mu.row(0).transpose());
    second.Add(mu.row(0).transpose() * mu.row(0));
    var.Add(MatrixXd::Constant(1, 1, (v[0] + gp.noise_variance()) / lambda));
  }
  CheckWithin(steps[1].mean, mean, 5.0, 1e-12);
  const MatrixXd mc_cov =
      second.Mean() - mean.Mean() * mean.Mean().transpose() + var.Mean()(0, 0) * MatrixXd::Identity(3, 3);
  CHECK((steps[1].cov - mc_cov).norm() < 0.02 * steps[1].cov.norm());
  CHECK((steps[1].cov - steps[0].cov).norm() > 0.05 * steps[1].cov.norm());  // the spread is not the point step's
}

TEST_CASE("moment matching: the poses at a Gaussian content match the mapping and its Monte Carlo average",
          "[moments]") {
  const Model m = mfgp::testing::TrainedVariant("gpdm-style", 10, 4, 30);
  JitterLog jitter;
  MappingPosterior mapping(m, &jitter);
  const std::vector<VectorXd> style = {m.factors[0].latent.row(0).transpose(), m.factors[1].latent.row(1).transpose(),
                                       VectorXd()};
  const MatrixXd given = m.Points(2).topRows(6);
  mapping.Condition(FrameInputs(m, style, given), m.data.y.topRows(6), &jitter);
  std::mt19937_64 rng(9);
  const GaussianInput point{m.Points(2).row(7).transpose(), MatrixXd::Zero(3, 3)};
  const GaussianInput spread{point.mean, RandomSpd(&rng, 3, 0.05)};
  const Posterior mm = MappingMoments(m, mapping, style, {point, spread});
  const Posterior at = mapping.At(FrameInputs(m, style, point.mean.transpose()));
  CHECK((mm.mean.row(0) - at.mean.row(0)).norm() < 1e-10);
  CHECK((mm.variance.row(0) - at.variance.row(0)).norm() < 1e-10);
  CHECK((mm.noise - at.noise).norm() < 1e-14);
  GaussianDraws draws(spread, 13);
  const Eigen::Index d = m.data.num_dims();
  Moments mean(d), second(d), var(d);
  for (int s = 0; s < 40000; ++s) {
    const Posterior p = mapping.At(FrameInputs(m, style, draws.Next().transpose()));
    mean.Add(p.mean.row(0).transpose());
    second.Add(p.mean.row(0).transpose().cwiseProduct(p.mean.row(0).transpose()));
    var.Add(p.variance.row(0).transpose());
  }
  CheckWithin(mm.mean.row(1).transpose(), mean, 5.0, 1e-12);
  const VectorXd mc_var = second.Mean() - mean.Mean().cwiseProduct(mean.Mean()) + var.Mean();
  CHECK((mm.variance.row(1).transpose() - mc_var).norm() < 0.02 * mc_var.norm());
  CHECK((mm.variance.row(1) - mm.variance.row(0)).norm() > 0.05 * mc_var.norm());
}

TEST_CASE("moment matching: Extrapolate's moments are the trajectory's and the mapping's", "[moments]") {
  const Model m = mfgp::testing::TrainedVariant("bgpdm-style", 10, 4, 30);
  InferredClip clip;
  clip.factor_vectors = {m.factors[0].latent.row(0).transpose(), m.factors[1].latent.row(0).transpose(), VectorXd()};
  clip.content = m.Points(2).topRows(6);
  const MatrixXd y = m.data.y.topRows(6);
  ExtrapolationOptions o;
  o.future = FutureContent::kMoments;
  const Extrapolation e = Extrapolate(m, clip, y, 5, o);
  CHECK(e.summary.content == "moments");
  JitterLog jitter;
  DynamicsPosterior dynamics(m, &jitter);
  dynamics.Condition(clip.content, &jitter);
  MappingPosterior mapping(m, &jitter);
  mapping.Condition(FrameInputs(m, clip.factor_vectors, clip.content), y, &jitter);
  const std::vector<GaussianInput> steps = MomentTrajectory(m, dynamics, clip.content.row(5), 5, m.DynamicsWeight());
  const Posterior p = MappingMoments(m, mapping, clip.factor_vectors, steps);
  CHECK(m.DynamicsWeight() > 1.0);  // the B-GPDM's lambda = D / q
  for (int t = 0; t < 5; ++t) CHECK((e.content.row(t).transpose() - steps[t].mean).norm() < 1e-12);
  CHECK((e.poses.mean - p.mean).norm() < 1e-12);
  CHECK((e.poses.variance - p.variance).norm() < 1e-12);
  FutureContent parsed;
  REQUIRE(ParseFutureContent("moments", &parsed));
  CHECK(parsed == FutureContent::kMoments);
}
