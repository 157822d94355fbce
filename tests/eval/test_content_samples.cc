// The Monte Carlo future content (content_samples.h) and the mixture it feeds (mixture.h).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/error.h"
#include "eval/content_samples.h"
#include "eval/extrapolate.h"
#include "eval/mixture.h"
#include "model/init.h"
#include "support/synthetic.h"

using namespace mfgp;
using namespace mfgp::eval;
using namespace mfgp::model;

namespace {

// A GPDM on a 1-D content whose dynamics GP is Bayesian linear regression: kernel
// a3 x x' (the RBF part switched off, a1 = 1e-12) plus noise 1/a4, i.e. x_{t+1} = a x_t + e with
// a ~ N(0, a3) and e ~ N(0, 1/a4). `trajectory` (T x 1) is its training clip.
Model LinearGpdm(const MatrixXd& trajectory, double a3, double a4) {
  ClipFeatures clip;
  clip.name = "c";
  clip.features = MatrixXd::Random(trajectory.rows(), 2);
  ModelConfig config;
  config.name = "linear-gpdm";
  config.factors.push_back({"content", Tie::Frame(), KernelType::kRbf, 1, 1.0, false});
  config.dynamics.type = DynamicsType::kGpdm;
  Model m = InitialModel(config, BuildTrainingData({clip}, 0.05), {"a", "b"}, 1);
  m.factors[0].latent = trajectory;
  m.hyper.alpha[0] = 1e-12;
  m.hyper.alpha[1] = 1.0;
  m.hyper.alpha[2] = a3;
  m.hyper.alpha[3] = a4;
  return m;
}

}  // namespace

TEST_CASE("sampled content: calibrated on a GPDM whose true future is known, one trajectory's variance is not",
          "[samples]") {
  // Truth: a ~ N(0, a3), x_0 = 1, x_{t+1} = a x_t + e. The GPDM (its prior is that process) sees
  // 4 transitions and predicts the next 8; over many draws the sampled mixture's +-2 sd must
  // cover the truth about 95% of the time. The single-trajectory variance (the one-step predictive
  // variance along the mean prediction, what a point prediction reports) covers measurably less.
  const double a3 = 0.3, a4 = 25.0, noise_sd = 1.0 / std::sqrt(a4);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  const int given = 5, future = 8, trials = 300;
  int covered = 0, covered_point = 0, values = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const double a = std::sqrt(a3) * n(rng);
    MatrixXd x(given + future, 1);
    x(0, 0) = 1.0;
    for (int t = 1; t < given + future; ++t) x(t, 0) = a * x(t - 1, 0) + noise_sd * n(rng);
    const Model m = LinearGpdm(x.topRows(given), a3, a4);
    JitterLog jitter;
    const DynamicsPosterior dynamics(m, &jitter);
    const std::vector<MatrixXd> samples =
        SampleTrajectories(dynamics, x.row(given - 1), future, 400, 1000 + static_cast<unsigned>(trial));
    GaussianMixture mixture;
    for (const MatrixXd& s : samples) mixture.Add(s, MatrixXd::Zero(future, 1));
    const MatrixXd mean = mixture.Mean(), var = mixture.Variance();
    // The point prediction: the mean step, with that step's own predictive variance.
    Eigen::RowVectorXd point = x.row(given - 1);
    const GpPosterior& gp = dynamics.gp();
    for (int t = 0; t < future; ++t) {
      const double truth = x(given + t, 0);
      covered += std::abs(truth - mean(t, 0)) <= 2.0 * std::sqrt(var(t, 0));
      MatrixXd m1;
      VectorXd v1;
      gp.MeanAndVariance({MatrixXd(point)}, &m1, &v1);
      const double point_var = v1[0] + gp.noise_variance();
      covered_point += std::abs(truth - m1(0, 0)) <= 2.0 * std::sqrt(point_var);
      point = m1.row(0);
      ++values;
    }
  }
  const double coverage = static_cast<double>(covered) / static_cast<double>(values);
  const double coverage_point = static_cast<double>(covered_point) / static_cast<double>(values);
  INFO("mixture coverage " << coverage << ", single-trajectory coverage " << coverage_point);
  CHECK(coverage >= 0.9);
  CHECK(coverage <= 0.99);
  CHECK(coverage_point < coverage - 0.05);
}

TEST_CASE("sampled content: the first step is the GP's one-step predictive, variance divided by the weight",
          "[samples]") {
  MatrixXd x(6, 1);
  x << 1.0, 0.8, 0.65, 0.5, 0.42, 0.33;
  const Model m = LinearGpdm(x, 0.5, 100.0);
  JitterLog jitter;
  const DynamicsPosterior dynamics(m, &jitter);
  MatrixXd m1;
  VectorXd v1;
  dynamics.gp().MeanAndVariance({MatrixXd(x.bottomRows(1))}, &m1, &v1);
  const double var = v1[0] + dynamics.gp().noise_variance();
  for (double lambda : {1.0, 4.0}) {
    const std::vector<MatrixXd> s = SampleTrajectories(dynamics, x.bottomRows(1), 1, 20000, 5, lambda);
    double sum = 0, sum2 = 0;
    for (const MatrixXd& t : s) {
      sum += t(0, 0);
      sum2 += t(0, 0) * t(0, 0);
    }
    const double count = static_cast<double>(s.size());
    const double mean = sum / count, sample_var = sum2 / count - mean * mean;
    INFO("lambda " << lambda);
    CHECK(mean == Approx(m1(0, 0)).margin(4 * std::sqrt(var / lambda / count)));
    CHECK(sample_var == Approx(var / lambda).epsilon(0.05));
  }
}

TEST_CASE("sampled content: same seed, same samples (bit for bit), another seed, others", "[samples]") {
  const Model m = mfgp::testing::TrainedVariant("gpdm-style", 10, 4, 30);
  JitterLog jitter;
  const DynamicsPosterior dynamics(m, &jitter);
  const Eigen::RowVectorXd start = m.Points(m.config.ContentFactor()).row(5);
  const auto a = SampleTrajectories(dynamics, start, 12, 7, 42);
  const auto b = SampleTrajectories(dynamics, start, 12, 7, 42);
  const auto c = SampleTrajectories(dynamics, start, 12, 7, 43);
  REQUIRE(a.size() == 7);
  for (std::size_t s = 0; s < a.size(); ++s) {
    CHECK(a[s].rows() == 12);
    CHECK((a[s].array() == b[s].array()).all());
    CHECK((a[s] - c[s]).norm() > 1e-6);
  }
  // Through the whole prediction too: the same poses for the same seed.
  ExtrapolationOptions o;
  o.future = FutureContent::kSample;
  o.samples = 9;
  o.seed = 3;
  InferredClip clip;
  clip.factor_vectors = {m.factors[0].latent.row(0).transpose(), m.factors[1].latent.row(0).transpose(), VectorXd()};
  clip.content = m.Points(2).topRows(6);
  const MatrixXd y = m.data.y.topRows(6);
  const Extrapolation e1 = Extrapolate(m, clip, y, 8, o), e2 = Extrapolate(m, clip, y, 8, o);
  CHECK((e1.poses.mean.array() == e2.poses.mean.array()).all());
  CHECK((e1.poses.variance.array() == e2.poses.variance.array()).all());
  CHECK(e1.samples.size() == 9);
  o.seed = 4;
  CHECK((Extrapolate(m, clip, y, 8, o).poses.mean - e1.poses.mean).norm() > 1e-9);
  // Equal weights at evidence 0; with evidence, the poses are the mixture under the returned
  // weights, recomputed here sample by sample, and the content their weighted average.
  o.seed = 3;
  o.evidence = 0.0;
  const Extrapolation e0 = Extrapolate(m, clip, y, 8, o);
  REQUIRE(e0.weights.size() == 9);
  for (double w : e0.weights) CHECK(w == Approx(1.0 / 9.0));
  CHECK(e0.summary.effective_samples == Approx(9.0));
  o.evidence = 0.05;
  const Extrapolation ew = Extrapolate(m, clip, y, 8, o);
  CHECK(ew.summary.effective_samples < 9.0);
  CHECK(ew.summary.effective_samples >= 1.0);
  MappingPosterior mapping(m, &jitter);
  mapping.Condition(FrameInputs(m, clip.factor_vectors, clip.content), y, &jitter);
  GaussianMixture by_hand;
  MatrixXd content = MatrixXd::Zero(8, clip.content.cols());
  for (std::size_t s = 0; s < ew.samples.size(); ++s) {
    CHECK((ew.samples[s].array() == e0.samples[s].array()).all());  // the same draws, reweighted
    const Posterior p = mapping.At(FrameInputs(m, clip.factor_vectors, ew.samples[s]));
    by_hand.Add(p.mean, p.variance, ew.weights[s]);
    content += ew.weights[s] * ew.samples[s];
  }
  CHECK((ew.poses.mean - by_hand.Mean()).norm() < 1e-9 * (1.0 + by_hand.Mean().norm()));
  CHECK((ew.poses.variance - by_hand.Variance()).norm() < 1e-9 * (1.0 + by_hand.Variance().norm()));
  CHECK((ew.content - content).norm() < 1e-12 * (1.0 + content.norm()));
  CHECK((ew.poses.mean - e0.poses.mean).norm() > 1e-9);
}

TEST_CASE("sampled content: the trajectory's own transitions condition its later steps", "[samples]") {
  // A linear GP whose slope the one training transition (at a tiny input) hardly fixes, with small
  // noise: one trajectory's first step from x = 2 reveals its slope, and its later steps follow
  // the same slope (their ratios x_{t+1} / x_t agree), which independent steps would not do.
  MatrixXd x(2, 1);
  x << 0.01, 0.009;
  const Model m = LinearGpdm(x, 1.0, 1e4);
  JitterLog jitter;
  const DynamicsPosterior dynamics(m, &jitter);
  Eigen::RowVectorXd start(1);
  start << 2.0;  // far from the one training input: the slope's uncertainty shows
  const auto s = SampleTrajectories(dynamics, start, 4, 50, 7);
  double spread_first = 0, mismatch = 0;
  for (const MatrixXd& t : s) {
    const double r1 = t(0, 0) / 2.0;  // the slope the first step took
    spread_first += r1 * r1;
    // The second step from the same slope: off by about the noise (sd 0.01), where a fresh slope
    // would be off by |x_1| times the slope's spread (about 1).
    mismatch += (t(1, 0) - r1 * t(0, 0)) * (t(1, 0) - r1 * t(0, 0));
  }
  const double count = static_cast<double>(s.size());
  CHECK(spread_first / count > 0.1);  // the slope varies between trajectories
  CHECK(mismatch / count < 1e-3);     // but not within one
}

TEST_CASE("sampled content: bad arguments are usage errors", "[samples]") {
  MatrixXd x(3, 1);
  x << 1.0, 0.5, 0.25;
  const Model m = LinearGpdm(x, 1.0, 100.0);
  JitterLog jitter;
  const DynamicsPosterior dynamics(m, &jitter);
  CHECK_THROWS_AS(SampleTrajectories(dynamics, x.row(0), 0, 3, 1), Error);
  CHECK_THROWS_AS(SampleTrajectories(dynamics, x.row(0), 3, 0, 1), Error);
  CHECK_THROWS_AS(SampleTrajectories(dynamics, x.row(0), 3, 3, 1, 0.0), Error);
  CHECK_THROWS_AS(SampleTrajectories(dynamics, Eigen::RowVectorXd::Zero(2), 3, 3, 1), Error);
  ExtrapolationOptions o;
  o.samples = 0;
  CHECK_THROWS_WITH(o.Validate(), Catch::Matchers::Contains("samples"));
}

TEST_CASE("mixture: mean and variance are the law of total variance, enumerated", "[mixture]") {
  // Three components of one value, weights 1, 2, 1: p = 1/4, 1/2, 1/4.
  GaussianMixture g;
  g.Add(MatrixXd::Constant(1, 1, 1.0), MatrixXd::Constant(1, 1, 0.5), 1.0);
  g.Add(MatrixXd::Constant(1, 1, 2.0), MatrixXd::Constant(1, 1, 1.0), 2.0);
  g.Add(MatrixXd::Constant(1, 1, 5.0), MatrixXd::Constant(1, 1, 0.1), 1.0);
  const double mean = 0.25 * 1 + 0.5 * 2 + 0.25 * 5;                           // 2.5
  const double second = 0.25 * (0.5 + 1) + 0.5 * (1 + 4) + 0.25 * (0.1 + 25);  // E[v + m^2]
  CHECK(g.Mean()(0, 0) == Approx(mean));
  CHECK(g.Variance()(0, 0) == Approx(second - mean * mean));
  // A mixture of mixtures: each weighs what it is given, whatever its own weights sum to.
  GaussianMixture outer;
  outer.AddMixture(g, 1.0);
  GaussianMixture single;
  single.Add(MatrixXd::Constant(1, 1, -1.0), MatrixXd::Constant(1, 1, 2.0), 7.0);
  outer.AddMixture(single, 1.0);
  const double m2 = 0.5 * mean + 0.5 * -1.0;
  const double s2 = 0.5 * second + 0.5 * (2.0 + 1.0);
  CHECK(outer.Mean()(0, 0) == Approx(m2));
  CHECK(outer.Variance()(0, 0) == Approx(s2 - m2 * m2));
  // Shapes, weights and emptiness are checked.
  CHECK_THROWS_AS(g.Add(MatrixXd::Zero(2, 1), MatrixXd::Zero(2, 1)), Error);
  CHECK_THROWS_AS(g.Add(MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1), -1.0), Error);
  CHECK_THROWS_AS(GaussianMixture().Mean(), Error);
}

TEST_CASE("evidence-weighted samples: w_s = exp(-e D/2 sum_t log sigma^2), equal at e = 0", "[samples][mixture]") {
  // Three trajectories of two frames, D = 4 outputs with w_d = 1, 2, 3, 4: every output's variance
  // is w_d^-2 sigma^2_t, as the mapping posterior gives them [WFH07 eq. 15].
  const int samples = 3, steps = 2, d = 4;
  const double beta_inv = 0.05;
  const double sigma2[samples][steps] = {{0.10, 0.20}, {0.40, 0.05}, {1.00, 0.90}};  // latent variances
  Posterior stacked;
  stacked.mean = MatrixXd::Zero(samples * steps, d);
  stacked.variance.resize(samples * steps, d);
  stacked.noise.resize(d);
  for (int k = 0; k < d; ++k) {
    const double w2 = (k + 1.0) * (k + 1.0);
    stacked.noise[k] = beta_inv / w2;
    for (int s = 0; s < samples; ++s) {
      for (int t = 0; t < steps; ++t) stacked.variance(s * steps + t, k) = sigma2[s][t] / w2;
    }
  }
  const std::vector<double> equal = SampleWeights(stacked, samples, steps, 0.0);
  for (double w : equal) CHECK(w == 1.0);
  CHECK(EffectiveSamples(equal) == Approx(3.0));
  const double e = 0.3;
  const std::vector<double> w = SampleWeights(stacked, samples, steps, e);
  // The log weight of sample s, by hand: -e D/2 sum_t log(sigma^2_t + beta^-1).
  auto log_w = [&](int s) {
    return -e * 0.5 * d * (std::log(sigma2[s][0] + beta_inv) + std::log(sigma2[s][1] + beta_inv));
  };
  const double top = std::max({log_w(0), log_w(1), log_w(2)});
  for (int s = 0; s < samples; ++s) CHECK(w[static_cast<std::size_t>(s)] == Approx(std::exp(log_w(s) - top)));
  CHECK(*std::max_element(w.begin(), w.end()) == 1.0);
  CHECK(w[2] < w[0]);  // the trajectory where the mapping is least sure weighs least
  CHECK(EffectiveSamples({1.0, 0.0, 0.0}) == Approx(1.0));
  CHECK(EffectiveSamples(w) < 3.0);
  CHECK_THROWS_AS(SampleWeights(stacked, samples, steps + 1, e), Error);
  ExtrapolationOptions bad;
  bad.evidence = -0.1;
  CHECK_THROWS_AS(bad.Validate(), Error);
}
