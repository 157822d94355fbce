// Variance scaling (eval/variance_scale.h): the maximum-likelihood factor, leaving a clip out,
// calibration it restores on draws with a known miscalibration, and its use in prediction.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/error.h"
#include "eval/protocol.h"
#include "eval/variance_scale.h"
#include "model/ensemble.h"
#include "support/expect_errors.h"
#include "support/synthetic.h"

using namespace mfgp;
using namespace mfgp::eval;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

CaseResult Case(const MatrixXd& predicted, const MatrixXd& truth, const MatrixXd& variance) {
  CaseResult c;
  c.predicted = predicted;
  c.truth = truth;
  c.variance = variance;
  return c;
}

// One clip of `frames` x 3 values: truth ~ N(mean, true_sd^2 per feature), the model's variance
// true_sd^2 / miscalibration per feature.
ClipCases DrawClip(std::mt19937_64* rng, int frames, const Eigen::Vector3d& true_sd, const Eigen::Vector3d& miscal) {
  std::normal_distribution<double> z(0.0, 1.0);
  MatrixXd mean(frames, 3), truth(frames, 3), variance(frames, 3);
  for (int t = 0; t < frames; ++t) {
    for (int d = 0; d < 3; ++d) {
      mean(t, d) = std::sin(0.3 * t + d);
      truth(t, d) = mean(t, d) + true_sd[d] * z(*rng);
      variance(t, d) = true_sd[d] * true_sd[d] / miscal[d];
    }
  }
  return {Case(mean, truth, variance)};
}

double Nlpd(const ClipCases& cases, const VectorXd& scale) {
  double s = 0;
  for (const CaseResult& c : cases) s += ScaledCalibration(c, scale).nlpd;
  return s / static_cast<double>(cases.size());
}

}  // namespace

TEST_CASE("variance scale: the mean squared error in predictive variances per feature, leaving a clip out",
          "[variance-scale]") {
  // Clip 0: errors 1 and 3 with variances 1 and 4 in feature 0; 0 and 2 with variances 2 and 1 in feature 1.
  MatrixXd m0 = MatrixXd::Zero(2, 2), y0(2, 2), v0(2, 2);
  y0 << 1, 0, 3, 2;
  v0 << 1, 2, 4, 1;
  // Clip 1: one frame, errors 2 and 1, variances 1 and 1.
  MatrixXd m1 = MatrixXd::Constant(1, 2, 5.0), y1(1, 2), v1 = MatrixXd::Ones(1, 2);
  y1 << 7, 6;
  const std::vector<ClipCases> clips = {{Case(m0, y0, v0)}, {Case(m1, y1, v1)}};
  const VectorXd all = FitVarianceScale(clips);
  CHECK(all[0] == Approx((1.0 / 1 + 9.0 / 4 + 4.0 / 1) / 3));  // pooled over every predicted value
  CHECK(all[1] == Approx((0.0 + 4.0 / 1 + 1.0 / 1) / 3));
  const VectorXd without0 = FitVarianceScale(clips, 0);
  CHECK(without0[0] == Approx(4.0));  // clip 1 alone
  CHECK(without0[1] == Approx(1.0));
  const VectorXd without1 = FitVarianceScale(clips, 1);
  CHECK(without1[0] == Approx((1.0 + 9.0 / 4) / 2));
  CHECK(without1[1] == Approx((0.0 + 4.0) / 2));
  // It is the NLPD's minimiser: moving any factor either way raises the NLPD of the clips fitted on.
  std::vector<CaseResult> pooled = {clips[0][0], clips[1][0]};
  for (int d = 0; d < 2; ++d) {
    for (double f : {0.8, 1.25}) {
      VectorXd moved = all;
      moved[d] *= f;
      double fitted = 0, other = 0;
      for (const CaseResult& c : pooled) {
        const double n = static_cast<double>(c.truth.size());
        fitted += n * ScaledCalibration(c, all).nlpd;
        other += n * ScaledCalibration(c, moved).nlpd;
      }
      CHECK(fitted < other);
    }
  }
  // Perfect predictions clamp to the smallest factor instead of zero.
  const std::vector<ClipCases> exact = {{Case(m0, m0, v0)}};
  CHECK(FitVarianceScale(exact)[0] == kMinVarianceScale);
}

TEST_CASE("variance scale: restores the coverage of a known miscalibration, scored leaving each clip out",
          "[variance-scale]") {
  std::mt19937_64 rng(7);
  const Eigen::Vector3d sd(0.5, 2.0, 1.0);
  const Eigen::Vector3d miscal(4.0, 0.25, 1.0);  // feature 0 too narrow, 1 too wide, 2 right
  std::vector<ClipCases> clips;
  for (int i = 0; i < 12; ++i) clips.push_back(DrawClip(&rng, 40, sd, miscal));
  const VectorXd s = FitVarianceScale(clips);
  CHECK(s[0] == Approx(4.0).epsilon(0.1));
  CHECK(s[1] == Approx(0.25).epsilon(0.1));
  CHECK(s[2] == Approx(1.0).epsilon(0.1));
  const CrossFitted cf = CrossFit(clips);
  REQUIRE(cf.before.size() == 12);
  // Before: feature 0 covers P(|z| < 1) = 0.68, feature 1 P(|z| < 4) = 1, feature 2 0.954: 0.88 in all.
  CHECK(cf.average_before.coverage2 == Approx((0.683 + 1.0 + 0.954) / 3).margin(0.03));
  CHECK(cf.average_after.coverage2 == Approx(0.954).margin(0.02));
  CHECK(cf.average_after.nlpd < cf.average_before.nlpd - 0.2);
  // Each clip's score uses the other clips' factors only: recomputed by hand for clip 3.
  const VectorXd others = FitVarianceScale(clips, 3);
  CHECK(cf.after[3].nlpd == Approx(Nlpd(clips[3], others)).epsilon(1e-12));
  CHECK(cf.after[3].nlpd != Approx(Nlpd(clips[3], s)).epsilon(1e-12));
  CHECK(cf.before[3].nlpd == Approx(Nlpd(clips[3], VectorXd::Ones(3))).epsilon(1e-12));
}

TEST_CASE("variance scale: bad input is refused", "[variance-scale]") {
  const MatrixXd a = MatrixXd::Zero(2, 2), v = MatrixXd::Ones(2, 2);
  auto expect = [](auto&& call, const std::string& message) {
    mfgp::testing::ExpectError(call, ErrorKind::kUsage, "", message, message);
  };
  expect([&] { FitVarianceScale({}); }, "no case to fit on");
  expect([&] { FitVarianceScale({{Case(a, a, MatrixXd())}}); }, "needs a predictive variance");
  expect([&] { FitVarianceScale({{Case(a, a, -v)}}); }, "not positive");
  expect(
      [&] {
        FitVarianceScale({{Case(a, a, v)}, {Case(MatrixXd::Zero(2, 3), MatrixXd::Zero(2, 3), MatrixXd::Ones(2, 3))}});
      },
      "shapes differ");
  expect([&] { CrossFit({{Case(a, a, v)}}); }, "at least 2 clips");
}

TEST_CASE("variance scale: an ensemble's factors multiply its predictive variance per feature, not its mean",
          "[variance-scale][protocol]") {
  const model::Model m = mfgp::testing::TrainedVariant("gpdm-style", 24, 4, 20);
  const MatrixXd raw = m.data.normalisation.Undo(m.data.y.topRows(24));
  PredictionOptions p;
  p.inference.max_iterations = 10;
  p.inference.starts = 1;
  p.extrapolation.samples = 5;
  const CaseSpec c{0, 10, 6};
  model::Ensemble plain = model::MakeEnsemble({m});
  model::Ensemble scaled = plain;
  scaled.variance_scale.factors = Eigen::Vector4d(0.5, 2.0, 1.0, 3.0);
  const CaseResult a = RunCase(plain, raw, c, Method::kModel, p, m.data.normalisation);
  const CaseResult b = RunCase(scaled, raw, c, Method::kModel, p, m.data.normalisation);
  CHECK(a.predicted == b.predicted);
  CHECK(a.rms == b.rms);
  for (int d = 0; d < 4; ++d) {
    CHECK((b.variance.col(d) - scaled.variance_scale.factors[d] * a.variance.col(d)).cwiseAbs().maxCoeff() <=
          1e-15 * a.variance.col(d).cwiseAbs().maxCoeff());
  }
  CHECK(b.calibration.nlpd != a.calibration.nlpd);
  // The baselines do not use it.
  const CaseResult given_a = RunCase(plain, raw, c, Method::kGivenMean, p, m.data.normalisation);
  const CaseResult given_b = RunCase(scaled, raw, c, Method::kGivenMean, p, m.data.normalisation);
  CHECK(given_a.variance == given_b.variance);
  // A scale of another size is a model error.
  scaled.variance_scale.factors = Eigen::Vector3d(1, 1, 1);
  mfgp::testing::ExpectError([&] { RunCase(scaled, raw, c, Method::kModel, p, m.data.normalisation); },
                             ErrorKind::kModel, "variance_scale", "number of features", "scale size");
}
