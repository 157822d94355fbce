// Synthesis of new motions (synth/synthesis.h): styles, content, drift, transitions, requests.
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <random>

#include "analysis/motion_checks.h"
#include "core/constants.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/features.h"
#include "model/posterior.h"
#include "model/train.h"
#include "support/synth_fixtures.h"
#include "support/synthetic.h"
#include "support/test_paths.h"
#include "synth/contacts.h"
#include "synth/foot_lock.h"
#include "synth/gait_modes.h"
#include "synth/synthesis.h"

using mfgp::kPi;
using namespace mfgp;
using namespace mfgp::synth;
using namespace mfgp::analysis;
using mfgp::testing::PaperVariant;
using mfgp::testing::SyntheticData;

using mfgp::testing::Angle;
using mfgp::testing::AngleDifference;
using mfgp::testing::Learned;
using mfgp::testing::SynthesisModel;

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
  // A range no draw can meet (narrowed to nothing): a numerical error naming the option, not a hang.
  r.sample_within = SampleWithin::kRange;
  r.dtheta_margin = -0.999;
  try {
    Synthesise(m, r);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kNumeric);
    CHECK_THAT(e.what(), Catch::Contains("SynthesisRequest.sample_within"));
    CHECK_THAT(e.what(), Catch::Contains("no Gaussian sample in"));
  }
  r.dtheta_margin = 0.1;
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

TEST_CASE("hull groups: the clips' gait modes group the gaits, and a sample blends one group only",
          "[synthesis][hull]") {
  const model::Model m = SynthesisModel("cdm-style");
  // SyntheticData's clips: (a, walk), (a, run), (b, walk), (b, stride).
  using analysis::GaitMode;
  std::map<std::string, GaitMode> modes = {
      {"clip0", GaitMode::kWalk}, {"clip1", GaitMode::kRun}, {"clip2", GaitMode::kWalk}, {"clip3", GaitMode::kWalk}};
  const std::map<std::string, std::vector<int>> groups = ModeGroups(m, modes);
  REQUIRE(groups.count("gait") == 1);
  CHECK(groups.count("subject") == 0);  // subject a walks and runs
  const std::vector<std::string>& gaits = m.factors[1].values;
  REQUIRE(gaits.size() == 3);
  for (std::size_t v = 0; v < gaits.size(); ++v) CHECK(groups.at("gait")[v] == (gaits[v] == "run" ? 1 : 0));
  // A value whose clips disagree, or every clip of one mode: no grouping.
  modes["clip2"] = GaitMode::kRun;
  CHECK(ModeGroups(m, modes).count("gait") == 0);
  for (auto& [clip, mode] : modes) mode = GaitMode::kWalk;
  CHECK(ModeGroups(m, modes).empty());
  // Clips without a mode are left out; a value with none is not grouped.
  CHECK(ModeGroups(m, {{"clip1", GaitMode::kRun}, {"clip0", GaitMode::kWalk}}).empty());

  SynthesisRequest r = Learned("a", "walk", 10);
  r.styles["subject"].kind = StyleChoice::Kind::kSampled;
  r.styles["gait"].kind = StyleChoice::Kind::kSampled;
  r.hull_groups = groups;
  MatrixXd walking(2, m.factors[1].latent.cols());
  int row = 0, run = 0, blended_walks = 0;
  for (std::size_t v = 0; v < gaits.size(); ++v)
    if (gaits[v] != "run") walking.row(row++) = m.factors[1].latent.row(static_cast<Eigen::Index>(v));
  const VectorXd run_vector = model::LearnedValue(m, 1, "run");
  const int seeds = 60;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    r.seed = seed;
    const Synthesis s = Synthesise(m, r);
    const VectorXd g = s.style[1].row(0).transpose();
    REQUIRE((s.hull_group == 0 || s.hull_group == 1));
    CHECK(s.blended.at("subject").size() == 2);  // the subjects are not grouped
    if (s.hull_group == 1) {
      ++run;
      CHECK((g - run_vector).norm() < 1e-12);  // the run group has one value
      CHECK(s.blended.at("gait") == std::vector<std::string>{"run"});
    } else {
      CHECK(HullDistance(walking, g) < 1e-9);  // a blend of walk and stride only
      CHECK(s.blended.at("gait").size() == 2);
      blended_walks += (g - walking.row(0).transpose()).norm() > 1e-6 && (g - walking.row(1).transpose()).norm() > 1e-6;
    }
  }
  INFO("run samples " << run << " of " << seeds);
  CHECK(run >= 10);  // a third expected: the group of a learned value drawn uniformly
  CHECK(run <= 30);
  CHECK(blended_walks == seeds - run);
  // Without groups the same seeds blend all three gaits.
  r.hull_groups.clear();
  int outside = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    r.seed = seed;
    const Synthesis s = Synthesise(m, r);
    CHECK(s.hull_group == -1);
    outside += HullDistance(walking, s.style[1].row(0).transpose()) > 1e-6;
  }
  CHECK(outside >= 15);
  // A learned gait fixes the group: a sampled factor of that group would follow it.
  r.hull_groups = groups;
  r.styles["gait"] = {StyleChoice::Kind::kLearned, "run", "", 0, 0};
  CHECK(Synthesise(m, r).hull_group == 1);
  // A sampled grouped factor with no value in the chosen group.
  r.styles["gait"].kind = StyleChoice::Kind::kSampled;
  r.hull_groups["gait"] = {2, 2, 2};
  r.hull_groups["subject"] = {0, 0};
  r.styles["subject"] = {StyleChoice::Kind::kSampled, "", "", 0, 0};
  CHECK_THROWS_WITH(Synthesise(m, r), Catch::Contains("has no learned value in group"));
  r.hull_groups.erase("subject");
  // Groups must cover the factor's learned values.
  r.hull_groups["gait"] = {0, 1};
  CHECK_THROWS_WITH(Synthesise(m, r), Catch::Contains("SynthesisRequest.hull_groups"));
}
