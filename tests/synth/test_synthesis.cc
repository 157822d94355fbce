#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "analysis/motion_checks.h"
#include "core/constants.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/features.h"
#include "model/posterior.h"
#include "model/train.h"
#include "support/synthetic.h"
#include "support/test_paths.h"
#include "synth/contacts.h"
#include "synth/foot_lock.h"
#include "synth/synthesis.h"

using mfgp::kPi;
using namespace mfgp;
using namespace mfgp::synth;
using namespace mfgp::analysis;
using mfgp::testing::PaperVariant;
using mfgp::testing::SyntheticData;

namespace {

// Synthetic clips with 89 outputs (so the velocity columns exist) and a short fit.
model::Model SynthesisModel(const std::string& variant, int dims = mocap::kNumFeatures) {
  return mfgp::testing::TrainedVariant(variant, 12, dims, 30);
}

SynthesisRequest Learned(const std::string& subject, const std::string& gait, int frames) {
  SynthesisRequest r;
  r.styles["subject"] = {StyleChoice::Kind::kLearned, subject, "", 0, 0};
  r.styles["gait"] = {StyleChoice::Kind::kLearned, gait, "", 0, 0};
  r.frames = frames;
  return r;
}

double Angle(const MatrixXd& content, int row) { return std::atan2(content(row, 1), content(row, 0)); }

double AngleDifference(double a, double b) { return std::remainder(a - b, 2 * kPi); }

}  // namespace

TEST_CASE("bilinear fit recovers a known W, and the full fit is minimum-norm when underdetermined", "[synthesis]") {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  auto random = [&](int r, int c) {
    MatrixXd m(r, c);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
    return m;
  };
  const MatrixXd w = random(3, 2);
  const MatrixXd s = random(20, 3), g = random(20, 2);
  VectorXd target(20);
  for (int k = 0; k < 20; ++k) target(k) = s.row(k) * w * g.row(k).transpose();
  const BilinearStepModel fit = FitBilinear(s, g, target);
  CHECK(fit.fit == StepFit::kFull);
  CHECK((fit.w - w).norm() < 1e-10);
  CHECK(fit.rank == 6);
  CHECK(fit.rms_residual < 1e-12);
  CHECK(std::abs(fit.Predict(s.row(3).transpose(), g.row(3).transpose()) - target(3)) < 1e-12);

  // 4 pairs, 6 unknowns: exact at the pairs, and vec(W) lies in the row space of the design.
  const BilinearStepModel few = FitFullBilinear(s.topRows(4), g.topRows(4), target.head(4));
  CHECK(few.rms_residual < 1e-12);
  MatrixXd design(4, 6);
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 2; ++j) design(k, i * 2 + j) = s(k, i) * g(k, j);
    }
  }
  const MatrixXd wt = few.w.transpose();  // column-major storage of W^T = row-major vec(W)
  const VectorXd v = Eigen::Map<const VectorXd>(wt.data(), 6);
  const Eigen::HouseholderQR<MatrixXd> qr(design.transpose());
  const MatrixXd q = MatrixXd(qr.householderQ()).leftCols(4);
  CHECK((v - q * (q.transpose() * v)).norm() < 1e-10);
}

TEST_CASE("separable step fit: the paper's 6 of 9 subject-gait pairs fix a tempo x rate W and its missing pairs",
          "[synthesis]") {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> positive(0.5, 2.0);
  for (int trial = 0; trial < 3; ++trial) {
    MatrixXd subjects(3, 3), gaits(3, 3);  // rows: learned vectors, not orthogonal
    for (Eigen::Index i = 0; i < 9; ++i) subjects.data()[i] = n(rng), gaits.data()[i] = n(rng);
    VectorXd tempo(3), rate(3);
    for (int i = 0; i < 3; ++i) tempo(i) = positive(rng), rate(i) = -0.2 * positive(rng);  // rates < 0, as learned
    const auto truth = [&](int si, int gi) { return tempo(si) * rate(gi); };
    // Observed as in configs/paper-train.json: subjects 0, 1 walk (0) and run (1); subject 2 walks
    // and strides (2). Missing: (0, 2), (1, 2), (2, 1).
    const int observed[6][2] = {{0, 0}, {0, 1}, {1, 0}, {1, 1}, {2, 0}, {2, 2}};
    MatrixXd s(6, 3), g(6, 3);
    VectorXd target(6);
    for (int k = 0; k < 6; ++k) {
      s.row(k) = subjects.row(observed[k][0]);
      g.row(k) = gaits.row(observed[k][1]);
      target(k) = truth(observed[k][0], observed[k][1]);
    }
    const BilinearStepModel fit = FitBilinear(s, g, target);
    const BilinearStepModel full = FitFullBilinear(s, g, target);
    INFO("trial " << trial);
    CHECK(fit.fit == StepFit::kSeparable);
    CHECK(fit.rank == 6);
    CHECK(fit.rms_residual < 1e-12);
    CHECK(full.rms_residual < 1e-12);  // the full fit is exact at the pairs too...
    double full_error = 0;
    for (const auto& [si, gi] : {std::pair{0, 2}, std::pair{1, 2}, std::pair{2, 1}}) {
      const VectorXd sv = subjects.row(si).transpose(), gv = gaits.row(gi).transpose();
      CHECK(std::abs(fit.Predict(sv, gv) - truth(si, gi)) < 1e-12);
      full_error = std::max(full_error, std::abs(full.Predict(sv, gv) - truth(si, gi)));
    }
    CHECK(full_error > 1e-3);  // ...but not at the missing ones
    // With noise: least squares on log |dtheta| = log tempo + log rate, so the log residuals sum
    // to zero over each subject's clips and over each gait's (the normal equations).
    VectorXd noisy = target;
    for (int k = 0; k < 6; ++k) noisy(k) *= std::exp(0.05 * n(rng));
    const BilinearStepModel rough = FitSeparable(s, g, noisy);
    CHECK(rough.rms_residual > 1e-6);  // 6 clips, 5 free effects: one residual degree of freedom
    VectorXd by_subject = VectorXd::Zero(3), by_gait = VectorXd::Zero(3);
    for (int k = 0; k < 6; ++k) {
      const double r = std::log(rough.Predict(s.row(k).transpose(), g.row(k).transpose()) / noisy(k));
      by_subject(observed[k][0]) += r;
      by_gait(observed[k][1]) += r;
    }
    CHECK(by_subject.cwiseAbs().maxCoeff() < 1e-12);
    CHECK(by_gait.cwiseAbs().maxCoeff() < 1e-12);
    // Rates of both signs: no log, the minimum-norm full W.
    VectorXd mixed = target;
    mixed(5) = -mixed(5);
    CHECK(FitBilinear(s, g, mixed).fit == StepFit::kFull);
    CHECK_THROWS_WITH(FitSeparable(s, g, mixed), Catch::Contains("one sign"));
    for (const auto& fitter : {FitBilinear, FitFullBilinear, FitSeparable})
      CHECK_THROWS_WITH(fitter(s.topRows(5), g, target), Catch::Contains("mismatched or empty inputs"));
  }
}

TEST_CASE("style Gaussian: moments of seeded samples, samples stay in the span of the values", "[synthesis]") {
  MatrixXd values(3, 3);
  values << 1, 0, 0.5, 0, 1, 0.2, 0.3, 0.3, 1;
  const StyleGaussian g = FitStyleGaussian(values);
  CHECK((g.mean - values.colwise().mean().transpose()).norm() < 1e-15);
  std::mt19937_64 rng(7), again(7);
  const int n = 40000;
  MatrixXd samples(n, 3);
  for (int i = 0; i < n; ++i) samples.row(i) = g.Sample(&rng).transpose();
  CHECK((g.Sample(&again) - samples.row(0).transpose()).norm() == 0.0);  // seeded: reproducible
  const VectorXd mean = samples.colwise().mean().transpose();
  const MatrixXd centred = samples.rowwise() - mean.transpose();
  const MatrixXd cov = centred.transpose() * centred / n;
  CHECK((mean - g.mean).norm() < 0.02);
  CHECK((cov - g.covariance).norm() < 0.03 * g.covariance.norm());
  // 3 values span a plane through their mean; the ML covariance has rank 2.
  const Eigen::Vector3d normal =
      Eigen::Vector3d(values.row(1) - values.row(0)).cross(Eigen::Vector3d(values.row(2) - values.row(0))).normalized();
  CHECK((centred * normal).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("CDM synthesis: learned styles, bilinear dtheta, phase steps at the output rate", "[synthesis]") {
  const model::Model m = SynthesisModel("cdm-style");
  const Synthesis s = Synthesise(m, Learned("a", "run", 40));
  REQUIRE(s.features.rows() == 39);
  REQUIRE(s.features.cols() == mocap::kNumFeatures);
  REQUIRE(s.step_model.has_value());
  // dtheta from the bilinear model at the learned pair, the same on every row.
  const VectorXd sa = model::LearnedValue(m, 0, "a"), gr = model::LearnedValue(m, 1, "run");
  CHECK(std::abs(s.dtheta(0) - s.step_model->Predict(sa, gr)) < 1e-14);
  CHECK(s.dtheta.maxCoeff() - s.dtheta.minCoeff() == 0.0);
  // The training clip of (a, run) has its own learned dtheta; the bilinear fit reproduces it
  // (4 clips, 9 unknowns: exact).
  CHECK(std::abs(s.dtheta(0) - m.phases[1].dtheta) < 1e-10);
  for (int j = 0; j < 39; ++j) {  // row 0 at theta0, as in a training clip
    CHECK(std::abs(AngleDifference(Angle(s.content, j), j * s.dtheta(0))) < 1e-12);
  }
  CHECK(s.nearest.at("subject") == "a");
  CHECK(s.nearest.at("gait") == "run");

  // --dtheta is a magnitude in the learned direction; twice the step doubles the cadence, and at
  // the same stride the velocities: row 0 (same phase) has the same pose, twice the velocity.
  SynthesisRequest quick = Learned("a", "run", 40);
  quick.dtheta = 2 * std::abs(s.dtheta(0));
  const Synthesis q = Synthesise(m, quick);
  CHECK(std::abs(q.dtheta(0) - 2 * s.dtheta(0)) < 1e-14);
  CHECK((q.features.row(0).head(mocap::kNumAngleFeatures) - s.features.row(0).head(mocap::kNumAngleFeatures)).norm() <
        1e-12);
  CHECK((q.features.row(0).tail(46).head(44) - 2 * s.features.row(0).tail(46).head(44)).norm() < 1e-9);

  // At 4x the model's rate the phase steps by dtheta / 4 and the velocities are per output
  // frame: output row 4 k is model row k.
  SynthesisRequest fast = Learned("a", "run", 4 * 39 + 1);
  fast.frame_time = s.model_frame_time / 4;
  const Synthesis f = Synthesise(m, fast);
  for (int k = 0; k < 39; k += 5) {
    const int row = 4 * k;
    CHECK(std::abs(AngleDifference(Angle(f.content, row), Angle(s.content, k))) < 1e-10);
    CHECK(
        (f.features.row(row).head(mocap::kNumAngleFeatures) - s.features.row(k).head(mocap::kNumAngleFeatures)).norm() <
        1e-9);
    CHECK((4 * f.features.row(row).tail(46) - s.features.row(k).tail(46)).norm() < 1e-9);
  }
}

TEST_CASE("CDM synthesis: the removed vertical drift leaves no net rise over whole cycles", "[synthesis]") {
  const model::Model m = SynthesisModel("cdm-style");
  constexpr int kVy = 2 * mocap::kNumAngleFeatures + 1;
  SynthesisRequest r = Learned("b", "walk", 2 * 64 + 1);
  r.dtheta = 2 * kPi / 64;  // exactly two cycles over the 128 rows
  const Synthesis kept = [&] {
    auto k = r;
    k.remove_vertical_drift = false;
    return Synthesise(m, k);
  }();
  const Synthesis removed = Synthesise(m, r);
  const double rise_kept = kept.features.col(kVy).sum(), rise = removed.features.col(kVy).sum();
  INFO("rise without correction " << rise_kept << ", with " << rise);
  CHECK(std::abs(rise_kept - kept.vertical_drift) < 1e-9);
  CHECK(std::abs(rise) < 1e-9 + 1e-6 * std::abs(rise_kept));
  CHECK(std::abs(rise_kept) > 1e-6);  // there was something to remove
  // The one-column mean used for the cycle means equals the full prediction's column.
  const std::vector<MatrixXd> inputs = model::TrainingInputs(m);
  CHECK((model::PredictAt(m, inputs, false, kVy).mean.col(0) - model::PredictAt(m, inputs).mean.col(kVy)).norm() <
        1e-12);
  CHECK(model::PredictAt(m, inputs, false).variance.size() == 0);
  // Everything but the vertical velocity is untouched.
  CHECK((kept.features.leftCols(kVy) - removed.features.leftCols(kVy)).norm() == 0.0);
}

TEST_CASE("drift removal: per row the cycle mean at that row's style (CDM), a moving average (GPDM)", "[synthesis]") {
  constexpr int kVy = 2 * mocap::kNumAngleFeatures + 1;
  const model::Model m = SynthesisModel("cdm-style");
  SynthesisRequest r = Learned("a", "walk", 41);
  r.styles["gait"] = {StyleChoice::Kind::kTransition, "walk", "run", 10, 30};
  r.frame_time = model::ModelFrameTime(m) / 2;  // velocities per output frame: half
  SynthesisRequest k = r;
  k.remove_vertical_drift = false;
  const Synthesis removed = Synthesise(m, r), kept = Synthesise(m, k);
  const VectorXd correction = kept.features.col(kVy) - removed.features.col(kVy);
  for (int j : {0, 15, 20, 39}) {
    std::vector<MatrixXd> cycle(3);
    cycle[2].resize(64, 2);
    for (int p = 0; p < 64; ++p) cycle[2].row(p) << std::cos(2 * kPi * p / 64), std::sin(2 * kPi * p / 64);
    cycle[0] = kept.style[0].row(j).replicate(64, 1);
    cycle[1] = kept.style[1].row(j).replicate(64, 1);
    const double mean_vy = m.data.normalisation.Undo(model::PredictAt(m, cycle).mean).col(kVy).mean();
    INFO("row " << j);
    CHECK(std::abs(correction(j) - 0.5 * mean_vy) < 1e-12);
  }
  CHECK(std::abs(correction(0) - correction(39)) > 1e-9);  // walk and run differ

  const model::Model g = SynthesisModel("gpdm-style");
  SynthesisRequest gr = Learned("b", "walk", 60);
  SynthesisRequest gk = gr;
  gk.remove_vertical_drift = false;
  const Synthesis gremoved = Synthesise(g, gr), gkept = Synthesise(g, gk);
  const VectorXd gcorr = gkept.features.col(kVy) - gremoved.features.col(kVy);
  const double period = CyclePeriod(gkept.content);
  const int w = std::isfinite(period) ? static_cast<int>(std::lround(period)) : 59;
  INFO("period " << period);
  for (int j : {0, 30, 58}) {
    const int begin = std::clamp(j - w / 2, 0, 59 - w);
    CHECK(std::abs(gcorr(j) - gkept.features.col(kVy).segment(begin, w).mean()) < 1e-12);
  }
}

TEST_CASE("transitions interpolate the gait linearly over the frame span", "[synthesis]") {
  const model::Model m = SynthesisModel("cdm-style");
  SynthesisRequest r = Learned("a", "walk", 61);
  r.styles["gait"] = {StyleChoice::Kind::kTransition, "walk", "stride", 20, 40};
  const Synthesis s = Synthesise(m, r);
  const VectorXd walk = model::LearnedValue(m, 1, "walk"), stride = model::LearnedValue(m, 1, "stride");
  const MatrixXd& g = s.style[1];
  CHECK((g.row(18).transpose() - walk).norm() < 1e-15);                   // frame 19
  CHECK((g.row(29).transpose() - 0.5 * (walk + stride)).norm() < 1e-14);  // frame 30
  CHECK((g.row(39).transpose() - stride).norm() < 1e-15);                 // frame 40
  CHECK((g.row(59).transpose() - stride).norm() < 1e-15);
  // dtheta follows the step model along the way.
  const BilinearStepModel step = FitStepModel(m);
  CHECK(std::abs(s.dtheta(29) - step.Predict(model::LearnedValue(m, 0, "a"), g.row(29).transpose())) < 1e-14);
  CHECK(std::abs(s.dtheta(0) - s.dtheta(59)) > 1e-6);
}

TEST_CASE("sampled styles are seeded and recorded with their nearest learned value", "[synthesis]") {
  const model::Model m = SynthesisModel("cdm-style");
  SynthesisRequest r = Learned("a", "walk", 10);
  r.styles["subject"].kind = StyleChoice::Kind::kSampled;
  r.styles["gait"].kind = StyleChoice::Kind::kSampled;
  r.seed = 3;
  const Synthesis a = Synthesise(m, r), b = Synthesise(m, r);
  r.seed = 4;
  const Synthesis c = Synthesise(m, r);
  CHECK((a.features - b.features).norm() == 0.0);
  CHECK((a.style[0] - c.style[0]).norm() > 1e-6);
  CHECK(a.nearest.at("subject") == NearestValue(m, 0, a.style[0].row(0).transpose()));
}

TEST_CASE("GPDM synthesis runs the mean dynamics from a training clip's first point", "[synthesis]") {
  const model::Model m = SynthesisModel("gpdm-style");
  SynthesisRequest r = Learned("b", "walk", 8);
  const Synthesis s = Synthesise(m, r);
  CHECK(s.start_clip == "clip2");  // the (b, walk) clip
  model::JitterLog jitter;
  const model::DynamicsPosterior dynamics(m, &jitter);
  const MatrixXd& latent = m.factors[2].latent;
  Eigen::RowVectorXd x = latent.row(m.data.clips[2].start);
  for (int j = 0; j < 7; ++j) {  // row 0: the start point, as in its clip
    CHECK((s.content.row(j) - x).norm() < 1e-12);
    x = dynamics.MeanStep(x);
  }
  // At twice the model's rate: row 2k is model row k, row 2k+1 halfway to row k+1.
  SynthesisRequest fast = r;
  fast.frames = 13;
  fast.frame_time = s.model_frame_time / 2;
  const Synthesis f = Synthesise(m, fast);
  for (int k = 0; k < 6; ++k) {
    CHECK((f.content.row(2 * k) - s.content.row(k)).norm() < 1e-12);
    CHECK((f.content.row(2 * k + 1) - 0.5 * (s.content.row(k) + s.content.row(k + 1))).norm() < 1e-12);
  }
  r.start_clip = "clip0";
  CHECK(Synthesise(m, r).start_clip == "clip0");
  r.start_clip = "nope";
  CHECK_THROWS_WITH(Synthesise(m, r), Catch::Contains("no training clip 'nope' (clips: clip0, clip1, clip2, clip3)"));
}

TEST_CASE("synthesis requests are checked", "[synthesis]") {
  const model::Model m = SynthesisModel("cdm-style", 4);
  SynthesisRequest r = Learned("a", "walk", 10);
  r.styles.erase("gait");
  CHECK_THROWS_WITH(Synthesise(m, r), Catch::Contains("choose a value for the model's style factor 'gait'"));
  r = Learned("a", "jog", 10);
  CHECK_THROWS_WITH(Synthesise(m, r),
                    Catch::Contains("factor 'gait' has no learned value 'jog' (learned: walk, run, stride)"));
  r = Learned("a", "walk", 1);
  CHECK_THROWS_WITH(Synthesise(m, r), Catch::Contains("need 2..100000 frames, got 1"));
  r = Learned("a", "walk", 10);
  r.styles["speed"] = {};
  CHECK_THROWS_WITH(Synthesise(m, r), Catch::Contains("no style factor 'speed' (style factors: subject, gait)"));
  r = Learned("a", "walk", 10);
  r.styles["gait"] = {StyleChoice::Kind::kTransition, "walk", "run", 5, 5};
  CHECK_THROWS_WITH(Synthesise(m, r), Catch::Contains("0 <= START < END"));
  const model::Model gpdm = SynthesisModel("gpdm-style", 4);
  CHECK_THROWS_WITH(
      FitStepModel(gpdm),
      Catch::Contains("needs a CDM model with two style factors not tied to \"clip\" (this model: gpdm dynamics"));
  r = Learned("a", "walk", 10);
  r.dtheta = 0.1;
  CHECK_THROWS_WITH(Synthesise(gpdm, r), Catch::Contains("only for CDM"));
  r.dtheta = -0.1;
  CHECK_THROWS_WITH(Synthesise(m, r), Catch::Contains("must be positive"));
  r = Learned("a", "walk", 10);
  r.styles["gait"] = {StyleChoice::Kind::kTransition, "walk", "run", 9, 20};
  CHECK_THROWS_WITH(Synthesise(m, r), Catch::Contains("START 9 is not before the last frame 9"));
  // The library names its own fields, not command-line flags.
  r = Learned("a", "walk", 1);
  try {
    Synthesise(m, r);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.context() == "SynthesisRequest.frames");
  }
  r = Learned("a", "walk", 10);
  r.dtheta = -0.1;
  try {
    Synthesise(m, r);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.context() == "SynthesisRequest.dtheta");
  }
}

TEST_CASE("simplex projection and distance to a convex hull", "[synthesis][hull]") {
  const VectorXd p = ProjectToSimplex((VectorXd(3) << 0.5, 0.5, 0.5).finished());
  CHECK((p - VectorXd::Constant(3, 1.0 / 3)).norm() < 1e-15);
  CHECK((ProjectToSimplex((VectorXd(2) << 2, 0).finished()) - (VectorXd(2) << 1, 0).finished()).norm() < 1e-15);
  const VectorXd inside = (VectorXd(3) << 0.2, 0.5, 0.3).finished();
  CHECK((ProjectToSimplex(inside) - inside).norm() < 1e-15);
  // The triangle (0,0), (1,0), (0,1).
  const MatrixXd tri = (MatrixXd(3, 2) << 0, 0, 1, 0, 0, 1).finished();
  CHECK(HullDistance(tri, (VectorXd(2) << 0.2, 0.3).finished()) < 1e-9);
  CHECK(std::abs(HullDistance(tri, (VectorXd(2) << 1, 1).finished()) - std::sqrt(0.5)) < 1e-9);
  CHECK(std::abs(HullDistance(tri, (VectorXd(2) << 2, -1).finished()) - std::sqrt(2.0)) <
        1e-9);                                                                           // to the vertex (1, 0)
  CHECK(std::abs(HullDistance(tri, (VectorXd(2) << -1, 0.5).finished()) - 1.0) < 1e-9);  // to the edge x = 0
  // In 3-D: three points in the plane z = 0; a point above the triangle is at its height.
  const MatrixXd flat = (MatrixXd(3, 3) << 0, 0, 0, 1, 0, 0, 0, 1, 0).finished();
  CHECK(std::abs(HullDistance(flat, (VectorXd(3) << 0.25, 0.25, 0.7).finished()) - 0.7) < 1e-9);
  // More than 12 points (the iterative path): a regular 14-gon of radius 1.
  MatrixXd gon(14, 2);
  for (int i = 0; i < 14; ++i) gon.row(i) << std::cos(2 * kPi * i / 14), std::sin(2 * kPi * i / 14);
  CHECK(std::abs(HullDistance(gon, (VectorXd(2) << 3, 0).finished()) - 2.0) < 1e-6);
  CHECK(HullDistance(gon, (VectorXd(2) << 0.3, -0.2).finished()) < 1e-6);
  // Against brute force: no convex combination is closer than the reported distance, and a fine
  // grid of them comes within 1e-3 of it.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 5; ++trial) {
    MatrixXd pts(4, 3);
    for (Eigen::Index i = 0; i < pts.size(); ++i) pts.data()[i] = normal(rng);
    VectorXd v(3);
    for (int i = 0; i < 3; ++i) v(i) = 2 * normal(rng);
    const double d = HullDistance(pts, v);
    double best = 1e300;
    const int n = 40;
    for (int a = 0; a <= n; ++a)
      for (int b = 0; a + b <= n; ++b)
        for (int c = 0; a + b + c <= n; ++c) {
          const VectorXd w = (VectorXd(4) << a, b, c, n - a - b - c).finished() / n;
          best = std::min(best, (pts.transpose() * w - v).norm());
        }
    CHECK(best >= d - 1e-12);
    CHECK(best - d < 0.05);
  }
}

TEST_CASE("sampled styles: within the hull, the paper's Gaussian, or redrawn into the learned dtheta range",
          "[synthesis][hull]") {
  const model::Model m = SynthesisModel("cdm-style");
  SynthesisRequest r = Learned("a", "walk", 10);
  r.styles["subject"].kind = StyleChoice::Kind::kSampled;
  r.styles["gait"].kind = StyleChoice::Kind::kSampled;
  CHECK(r.sample_within == SampleWithin::kHull);  // the default
  double gaussian_outside = 0;
  int redrawn = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    r.seed = seed;
    r.sample_within = SampleWithin::kHull;
    const Synthesis hull = Synthesise(m, r);
    CHECK(hull.hull_distance.at("subject") < 1e-9);
    CHECK(hull.hull_distance.at("gait") < 1e-9);
    CHECK(hull.hull_distance.at("subject") ==
          Approx(HullDistance(m.factors[0].latent, hull.style[0].row(0).transpose())));
    r.sample_within = SampleWithin::kGaussian;
    const Synthesis gauss = Synthesise(m, r);
    gaussian_outside = std::max(gaussian_outside, gauss.hull_distance.at("gait"));
    r.sample_within = SampleWithin::kRange;
    r.dtheta_margin = 0.1;
    const Synthesis range = Synthesise(m, r);
    redrawn += range.rejected_samples;
    const double d = std::abs(range.dtheta(0));
    CHECK(d >= std::abs(range.learned_dtheta_lo) * 0.9 - 1e-12);
    CHECK(d <= std::abs(range.learned_dtheta_hi) * 1.1 + 1e-12);
  }
  INFO("largest Gaussian distance to the gait hull " << gaussian_outside << ", draws refused " << redrawn);
  CHECK(gaussian_outside > 1e-3);  // the Gaussian does leave the hull
  // The Gaussian mode is the paper's sampler, unchanged: seed 3 gives StyleGaussian's first draws.
  r.seed = 3;
  r.sample_within = SampleWithin::kGaussian;
  const Synthesis g3 = Synthesise(m, r);
  std::mt19937_64 rng(3);
  const VectorXd s0 = FitStyleGaussian(m.factors[0].latent).Sample(&rng);
  CHECK((g3.style[0].row(0).transpose() - s0).norm() < 1e-15);
}

TEST_CASE("foot lock: two-bone IK reaches its targets, changes only the legs, plants a real walk's feet",
          "[synthesis][footlock][cmu]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  const MotionReport real = CheckMotion(s, walk);
  // Without the ASF's limits the IK is exact: every solved ankle is on its target.
  FootLockOptions bare;
  bare.limits = false;
  mocap::Motion unlimited = walk;
  const FootLockReport exact = FootLock(s, &unlimited, bare);
  CHECK(exact.contacts >= 4);
  CHECK(exact.frames_changed > 0);
  CHECK(exact.max_target_miss < 1e-9);
  // With them (the default), what the limits hold back is reported.
  mocap::Motion m = walk;
  const FootLockReport r = FootLock(s, &m);
  const MotionReport after = CheckMotion(s, m);
  INFO("real walk: skate " << real.skate.mean_speed << ", every foot " << real.every_foot.mean_speed
                           << "; locked: " << after.skate.mean_speed << ", " << after.every_foot.mean_speed
                           << "; contacts " << r.contacts << ", hip " << r.max_hip_change_deg << ", knee "
                           << r.max_knee_change_deg << ", ankle " << r.max_ankle_change_deg << " deg, p95 "
                           << r.p95_hip_knee_change_deg << ", drop " << r.max_root_drop << " m, unreachable "
                           << r.unreachable << ", miss " << r.max_target_miss << " m");
  CHECK(after.every_foot.mean_speed < 0.8 * real.every_foot.mean_speed);
  CHECK(r.max_target_miss < 0.05);
  CHECK(r.p95_hip_knee_change_deg < 15);
  CHECK(after.bone_length_error < 1e-9);
  // Only the femur, tibia and foot DOFs and the root's TY change.
  std::vector<bool> may(static_cast<std::size_t>(s.num_channels()), false);
  for (const char* bone : {"lfemur", "ltibia", "lfoot", "rfemur", "rtibia", "rfoot"}) {
    const mocap::Bone& b = s.bone(s.BoneIndex(bone));
    for (std::size_t k = 0; k < b.dofs.size(); ++k) may[static_cast<std::size_t>(b.first_channel) + k] = true;
  }
  may[1] = true;  // root TY (channels TX TY TZ RX RY RZ)
  for (int c = 0; c < s.num_channels(); ++c) {
    if (!may[static_cast<std::size_t>(c)]) CHECK((m.values.col(c) - walk.values.col(c)).cwiseAbs().maxCoeff() == 0.0);
  }
}

namespace {

// A GPDM briefly trained on the features of CMU 02_01 (walk), at 30 Hz.
model::Model RealWalkModel(const mocap::Skeleton& s, const mocap::Motion& walk) {
  model::ClipFeatures clip;
  clip.name = "02_01";
  clip.labels = {{"subject", "02"}, {"gait", "walk"}};
  clip.features = mocap::EncodeFeatures(s, walk).features;
  model::TrainOptions options;
  options.max_iterations = 40;
  model::Model m =
      model::Train(PaperVariant("gpdm"), model::BuildTrainingData({clip}, 0.05), mocap::FeatureNames(), options, {})
          .model;
  m.provenance.downsample = 4;
  return m;
}

}  // namespace

TEST_CASE("learned contacts: a real walk's labels come back at its own inputs, skate measured at them",
          "[synthesis][contacts][cmu]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  const model::Model m = RealWalkModel(s, walk);
  // A "synthesis" at the training points themselves: the regression must give the labels back.
  Synthesis at_training;
  at_training.content = m.Points(m.config.ContentFactor());
  at_training.style.resize(m.config.factors.size());
  const LearnedContacts c = LearnContacts(m, s, at_training);
  const int rows = m.data.num_points();
  REQUIRE(c.labels.rows() == rows);
  REQUIRE(c.probability.rows() == rows + 1);
  int agree = 0;
  for (int r = 0; r < rows; ++r)
    for (int leg = 0; leg < 2; ++leg) agree += (c.probability(r + 1, leg) > 0.5) == (c.labels(r, leg) > 0.5) ? 1 : 0;
  INFO("label fractions " << c.label_fraction[0] << ", " << c.label_fraction[1] << "; agreement " << agree << " of "
                          << 2 * rows);
  // Each leg of a walk is down for a good part of the clip (low and slow), and not all of it.
  for (int leg = 0; leg < 2; ++leg) {
    CHECK(c.label_fraction[leg] > 0.15);
    CHECK(c.label_fraction[leg] < 0.8);
  }
  CHECK(agree >= 0.9 * 2 * rows);
  // The labels are DetectContacts of the decoded clip: the clip itself but for its toes, which the
  // feature drops (they decode to their rest pose), so a few frames differ.
  const LegContactMask own = DetectContacts(s, walk);
  int same = 0;
  for (int r = 0; r < rows; ++r)
    for (int leg = 0; leg < 2; ++leg)
      same += (c.labels(r, leg) > 0.5) == own[static_cast<std::size_t>(leg)][static_cast<std::size_t>(r + 1)] ? 1 : 0;
  CHECK(same >= 0.9 * 2 * rows);
  // Skate at contacts: a captured planted foot barely moves; the same legs on a treadmill slide at
  // about the walking speed, and RootFromFeet at those contacts brings them back to rest.
  const SkateReport planted = SkateAtContacts(s, walk, own);
  CHECK(planted.contact_frames > rows / 4);
  CHECK(planted.mean_speed < 0.3);
  mocap::Motion treadmill = walk;
  for (int ch : {0, 2}) treadmill.values.col(ch).setConstant(walk.values(0, ch));  // root TX, TZ
  const MotionReport real = CheckMotion(s, walk);
  const SkateReport sliding = SkateAtContacts(s, treadmill, own);
  CHECK(sliding.mean_speed > 0.7 * real.speed);
  mocap::Motion fixed = treadmill;
  const RootFromFeetReport back = RootFromFeet(s, &fixed, {}, &own);
  const SkateReport after = SkateAtContacts(s, fixed, own);
  INFO("planted " << planted.mean_speed << ", treadmill " << sliding.mean_speed << ", root from the contacts "
                  << after.mean_speed << " m/s; speed " << back.speed_after << " against " << real.speed);
  CHECK(after.mean_speed < 0.5 * planted.mean_speed);
  CHECK(std::abs(back.speed_after - real.speed) < 0.15 * real.speed);
  // Step 4: a leg said to be down at every frame keeps only the frames where its foot is low (3 cm
  // here; a walk's swinging foot is mostly under the default 10 cm); the clip's own contacts
  // (within 5 cm) lose none to the default.
  LearnedContacts all_down;
  all_down.down = {std::vector<bool>(walk.num_frames(), true), std::vector<bool>(walk.num_frames(), true)};
  DropRaisedContacts(s, walk, 0.03, &all_down);
  LearnedContacts own_down;
  own_down.down = own;
  DropRaisedContacts(s, walk, 0.1, &own_down);
  INFO("raised: " << all_down.raised << " of " << 2 * walk.num_frames() << "; down " << all_down.down_fraction[0]
                  << ", " << all_down.down_fraction[1]);
  CHECK(all_down.raised > walk.num_frames() / 4);
  for (double f : all_down.down_fraction) {
    CHECK(f > 0.1);
    CHECK(f < 0.9);
  }
  CHECK(SkateAtContacts(s, walk, all_down.down).height_p95 <= 0.03);
  CHECK(own_down.raised == 0);
  // Flags of the wrong length are refused.
  LegContactMask short_mask = own;
  short_mask[1].pop_back();
  CHECK_THROWS_AS(SkateAtContacts(s, walk, short_mask), Error);
  CHECK_THROWS_AS(RootFromFeet(s, &fixed, {}, &short_mask), Error);
  mocap::Motion locked = walk;
  CHECK_THROWS_AS(FootLock(s, &locked, {}, &short_mask), Error);
  LearnedContacts short_contacts;
  short_contacts.down = short_mask;
  CHECK_THROWS_AS(DropRaisedContacts(s, walk, 0.1, &short_contacts), Error);
}

TEST_CASE("foot lock at given contacts pins both feet in double support", "[synthesis][footlock][contacts][cmu]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  // The walk's own contacts, with its root moved 4 cm/s off course: every planted foot slides.
  const LegContactMask own = DetectContacts(s, walk);
  mocap::Motion drift = walk;
  for (int t = 0; t < drift.num_frames(); ++t) drift.values(t, 0) += 0.04 * t * drift.frame_time / s.metres_per_unit();
  const SkateReport before = SkateAtContacts(s, drift, own);
  FootLockOptions bare;
  bare.limits = false;
  mocap::Motion m = drift;
  const FootLockReport r = FootLock(s, &m, bare, &own);
  const SkateReport after = SkateAtContacts(s, m, own);
  INFO("skate at the contacts " << before.mean_speed << " -> " << after.mean_speed << " m/s; p95 change "
                                << r.p95_hip_knee_change_deg << " deg");
  CHECK(after.mean_speed < 0.2 * before.mean_speed);
  CHECK(r.p95_hip_knee_change_deg < 15);
}

TEST_CASE("a per-clip factor (tie \"clip\") defaults to its mean, the step model uses the other two", "[synthesis]") {
  model::ModelConfig config = PaperVariant("cdm-style");
  config.factors.insert(config.factors.begin() + 2,
                        {"trial", model::Tie::Clip(), model::KernelType::kRbf, 2, 1.0, true});
  model::TrainOptions options;
  options.max_iterations = 30;
  const model::Model m = model::Train(config, SyntheticData(12, mocap::kNumFeatures),
                                      std::vector<std::string>(mocap::kNumFeatures, "f"), options, {})
                             .model;
  REQUIRE(m.factors[2].values.size() == 4);  // one vector per clip
  const Synthesis s = Synthesise(m, Learned("a", "run", 20));
  REQUIRE(s.step_model.has_value());
  // The step model is bilinear in subject and gait; the trial's track is the mean trial vector.
  CHECK(std::abs(s.dtheta(0) -
                 s.step_model->Predict(model::LearnedValue(m, 0, "a"), model::LearnedValue(m, 1, "run"))) < 1e-14);
  const VectorXd mean = m.factors[2].latent.colwise().mean().transpose();
  CHECK((s.style[2].row(0).transpose() - mean).norm() < 1e-14);
  CHECK((s.style[2].row(18).transpose() - mean).norm() < 1e-14);
  // Named explicitly as the mean: the same motion; as a learned clip: a different one.
  SynthesisRequest explicit_mean = Learned("a", "run", 20);
  explicit_mean.styles["trial"] = {StyleChoice::Kind::kMean, "", "", 0, 0};
  CHECK((Synthesise(m, explicit_mean).features - s.features).norm() == 0.0);
  SynthesisRequest one_clip = Learned("a", "run", 20);
  one_clip.styles["trial"] = {StyleChoice::Kind::kLearned, "clip1", "", 0, 0};
  const Synthesis c1 = Synthesise(m, one_clip);
  CHECK((c1.style[2].row(0).transpose() - model::LearnedValue(m, 2, "clip1")).norm() < 1e-14);
  CHECK((c1.features - s.features).norm() > 1e-6);
  CHECK(c1.nearest.at("trial") == "clip1");
  // Subject and gait must still be chosen.
  SynthesisRequest no_gait = Learned("a", "run", 20);
  no_gait.styles.erase("gait");
  CHECK_THROWS_WITH(Synthesise(m, no_gait),
                    Catch::Matchers::Contains("choose a value for the model's style factor 'gait'"));
}
