#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "core/constants.h"
#include "core/error.h"
#include "io/clip_list.h"
#include "io/config_json.h"
#include "io/training_set.h"
#include "mocap/features.h"
#include "model/init.h"
#include "model/objective.h"
#include "model/posterior.h"
#include "model/train.h"
#include "support/synthetic.h"
#include "support/test_paths.h"

using namespace mfgp;
using namespace mfgp::model;
using mfgp::testing::PaperVariant;
using mfgp::testing::SyntheticData;

namespace {

// A known multifactor process: y = sum_ijk W_ijk s_i g_j phi_k(theta) + noise, multilinear in the
// subject and gait vectors, nonlinear (Fourier) in the phase theta = theta0 + t dtheta.
struct Process {
  std::vector<Eigen::Vector3d> s, g;
  std::vector<Eigen::MatrixXd> w;  // per output: (3*3) x 5
  double noise = 0.02;

  Eigen::VectorXd Mean(int subject, int gait, double theta) const {
    Eigen::VectorXd phi(5);
    phi << 1.0, std::cos(theta), std::sin(theta), std::cos(2 * theta), std::sin(2 * theta);
    Eigen::VectorXd sg(9);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) sg[3 * i + j] = s[subject][i] * g[gait][j];
    }
    Eigen::VectorXd y(static_cast<Eigen::Index>(w.size()));
    for (std::size_t d = 0; d < w.size(); ++d) y[static_cast<Eigen::Index>(d)] = sg.dot(w[d] * phi);
    return y;
  }
};

}  // namespace

TEST_CASE(
    "recovery: a stylistic CDM fitted to a known multifactor process predicts held-out frames "
    "near the noise level",
    "[train][recovery]") {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  Process p;
  for (int k = 0; k < 2; ++k) {
    p.s.push_back(Eigen::Vector3d(1.0, 0.4 * k, 0.2 + 0.3 * n(rng)));
    p.g.push_back(Eigen::Vector3d(1.0, 0.5 * n(rng), 0.6 * k));
  }
  for (int d = 0; d < 6; ++d) {
    Eigen::MatrixXd w(9, 5);
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = n(rng);
    p.w.push_back(w);
  }
  // Four clips (subject, gait) = (0,0), (0,1), (1,0), (1,1); 40 frames each at true step 0.25; the
  // even frames train, the odd ones are held out.
  const int pairs[4][2] = {{0, 0}, {0, 1}, {1, 0}, {1, 1}};
  std::vector<ClipFeatures> clips;
  std::vector<Eigen::MatrixXd> held_out_truth;
  for (int c = 0; c < 4; ++c) {
    ClipFeatures cf;
    cf.name = "clip" + std::to_string(c);
    cf.labels = {{"subject", std::to_string(pairs[c][0])}, {"gait", std::to_string(pairs[c][1])}};
    cf.features.resize(20, 6);
    Eigen::MatrixXd truth(20, 6);
    const double theta0 = 0.7 * c;
    for (int t = 0; t < 40; ++t) {
      const Eigen::VectorXd mean = p.Mean(pairs[c][0], pairs[c][1], theta0 + 0.25 * t);
      if (t % 2 == 0) {
        for (int d = 0; d < 6; ++d) cf.features(t / 2, d) = mean[d] + p.noise * n(rng);
      } else {
        truth.row(t / 2) = mean.transpose();
      }
    }
    clips.push_back(cf);
    held_out_truth.push_back(truth);
  }
  const TrainingData data = BuildTrainingData(clips, 0.0);
  TrainOptions options;
  options.max_iterations = 2000;
  options.restarts = 2;
  const TrainResult result = Train(PaperVariant("cdm-style"), data, std::vector<std::string>(6, "y"), options, {});
  const Model& m = result.model;
  CHECK(m.summary.final_objective < m.summary.initial_objective);
  // Held-out frame k of clip c sits half a training step after training row k.
  double sq = 0.0, signal = 0.0;
  int count = 0;
  for (int c = 0; c < 4; ++c) {
    std::vector<MatrixXd> inputs(3);
    const int rows = 19;  // the last odd frame lies beyond the clip's last training row
    for (int f = 0; f < 2; ++f) {
      const FactorState& s = m.factors[static_cast<std::size_t>(f)];
      inputs[static_cast<std::size_t>(f)] =
          s.latent.row(s.index[static_cast<std::size_t>(m.data.clips[c].start)]).replicate(rows, 1);
    }
    inputs[2].resize(rows, 2);
    for (int k = 0; k < rows; ++k) {
      const double theta = m.phases[c].theta0 + (k + 0.5) * m.phases[c].dtheta;
      inputs[2](k, 0) = std::cos(theta);
      inputs[2](k, 1) = std::sin(theta);
    }
    const MatrixXd pred = m.data.normalisation.Undo(PredictAt(m, inputs).mean);
    const MatrixXd truth = held_out_truth[static_cast<std::size_t>(c)].topRows(rows);
    sq += (pred - truth).squaredNorm();
    signal += (truth.rowwise() - m.data.normalisation.mean.transpose()).squaredNorm();
    count += static_cast<int>(truth.size());
  }
  const double rms = std::sqrt(sq / count);
  const double signal_rms = std::sqrt(signal / count);
  INFO("held-out RMS " << rms << " (noise " << p.noise << ", signal RMS " << signal_rms << ")");
  CHECK(rms < 3.0 * p.noise);
  CHECK(rms < 0.05 * signal_rms);
}

TEST_CASE("training lowers the objective for all five variants and stops at the iteration cap", "[train]") {
  const TrainingData data = SyntheticData(12, 5);
  for (const char* v : {"gpdm", "gpdm-style", "bgpdm", "bgpdm-style", "cdm-style"}) {
    TrainOptions options;
    options.max_iterations = 25;
    const TrainResult r = Train(PaperVariant(v), data, std::vector<std::string>(5, "f"), options, {});
    INFO(v << ": " << r.model.summary.termination);
    CHECK(r.model.summary.final_objective < r.model.summary.initial_objective);
    CHECK(r.model.summary.iterations <= 25);
    CHECK(std::isfinite(r.model.summary.final_objective));
    // The model holds the final iterate: re-evaluating it gives the reported objective.
    const MfgpObjective objective(r.model);
    CHECK(objective.Evaluate(objective.layout().Pack(r.model), nullptr, nullptr) ==
          Approx(r.model.summary.final_objective).epsilon(1e-9));
  }
}

TEST_CASE("a tiny synthetic fit reaches convergence, restarts keep the best", "[train]") {
  const TrainingData data = SyntheticData(10, 4);
  TrainOptions options;
  options.max_iterations = 5000;
  options.restarts = 3;
  options.seed = 7;
  const TrainResult r = Train(PaperVariant("cdm-style"), data, std::vector<std::string>(4, "f"), options, {});
  REQUIRE(r.restarts.size() == 3);
  double best = 1e300;
  for (const TrainSummary& s : r.restarts) best = std::min(best, s.final_objective);
  CHECK(r.model.summary.final_objective == best);
  CHECK(r.model.summary.converged);
  CHECK(r.restarts[1].seed == 8);
}

TEST_CASE("should_stop ends training at the current iterate, marked interrupted", "[train]") {
  const TrainingData data = SyntheticData(10, 4);
  TrainOptions options;
  options.max_iterations = 1000;
  options.restarts = 3;
  int calls = 0;
  TrainCallbacks callbacks;
  callbacks.should_stop = [&] { return ++calls > 5; };
  int reports = 0;
  options.progress_every = 2;
  callbacks.progress = [&](const ProgressReport& p) {
    ++reports;
    CHECK(std::isfinite(p.objective));
  };
  const TrainResult r = Train(PaperVariant("gpdm-style"), data, std::vector<std::string>(4, "f"), options, callbacks);
  CHECK(r.model.summary.interrupted);
  CHECK(r.restarts.size() == 1);
  CHECK(r.model.summary.iterations <= 6);
  CHECK(reports >= 2);
}

TEST_CASE("numerical failure at the start is a clear Numeric error", "[train]") {
  TrainingData data = SyntheticData(8, 4);
  data.y(3, 1) = std::numeric_limits<double>::infinity();  // a non-finite feature: the objective is not finite
  try {
    Train(PaperVariant("gpdm"), data, std::vector<std::string>(4, "f"), TrainOptions(), {});
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kNumeric);
    CHECK_THAT(e.message(), Catch::Matchers::Contains("initial point"));
  }
}

TEST_CASE("Train validates the configuration and options first, naming the key", "[train][config]") {
  const TrainingData data = SyntheticData(8, 4);
  ModelConfig config = PaperVariant("gpdm");
  config.beta = 1e-320;  // its noise variance would overflow to inf
  CHECK_THROWS_WITH(Train(config, data, std::vector<std::string>(4, "f"), TrainOptions(), {}),
                    Catch::Matchers::Contains("must be in 1e-08..1e+12, got 9.99989e-321"));
  try {
    Train(config, data, std::vector<std::string>(4, "f"), TrainOptions(), {});
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kConfig);
    CHECK(e.context() == "noise.beta");
  }
  TrainOptions options;
  options.gradient_tolerance = -1;
  CHECK_THROWS_WITH(Train(PaperVariant("gpdm"), data, std::vector<std::string>(4, "f"), options, {}),
                    Catch::Matchers::Contains("must be in 0..1e+06, got -1"));
  options = TrainOptions();
  options.function_tolerance = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(Train(PaperVariant("gpdm"), data, std::vector<std::string>(4, "f"), options, {}),
                    Catch::Matchers::Contains("got nan"));
}

TEST_CASE("a factor tied to a label the clips lack is refused, naming the key", "[train][config]") {
  const TrainingData data = SyntheticData(8, 4);
  ModelConfig config = PaperVariant("cdm-style");
  config.factors[1].tie = Tie::Label("speed");
  try {
    InitialModel(config, data, std::vector<std::string>(4, "f"), 1);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kConfig);
    CHECK(e.context() == "factors[1].tie");
    CHECK_THAT(e.message(), Catch::Matchers::Contains("speed"));
  }
}

TEST_CASE("a factor tied to \"clip\" has one vector per clip, a label named clip groups clips", "[train][config]") {
  TrainingData data = SyntheticData(8, 4);
  const ModelConfig config = mfgp::testing::WithTrialFactor(PaperVariant("cdm-style"));
  const Model m = InitialModel(config, data, std::vector<std::string>(4, "f"), 1);
  const FactorState& trial = m.factors[2];
  REQUIRE(trial.values == std::vector<std::string>{"clip0", "clip1", "clip2", "clip3"});
  for (std::size_t c = 0; c < data.clips.size(); ++c) {
    const std::size_t first = static_cast<std::size_t>(data.clips[c].start);
    CHECK(trial.index[first] == static_cast<int>(c));
    CHECK(trial.index[first + static_cast<std::size_t>(data.clips[c].length) - 1] == static_cast<int>(c));
  }
  // Two clips labelled clip=pair share one vector.
  data.clips[1].labels["clip"] = "pair";
  data.clips[2].labels["clip"] = "pair";
  const Model grouped = InitialModel(config, data, std::vector<std::string>(4, "f"), 1);
  CHECK(grouped.factors[2].values == std::vector<std::string>{"clip0", "pair", "clip3"});
}

// dtheta as a rate in (-pi, pi] rad/frame: the circle content cos, sin of theta cannot tell a rate
// from its aliases dtheta + 2 pi k.
static double WrappedRate(double dtheta) { return std::remainder(dtheta, 2 * kPi); }

TEST_CASE("CDM \"phase\": \"period\" starts each clip at its own cycle's rate", "[train][phase]") {
  // SyntheticData: walks and the stride advance 0.3 rad/frame, the run 0.5; 40 frames is about two
  // walking cycles.
  const TrainingData data = SyntheticData(40, 5, 3, 0.02);
  ModelConfig config = PaperVariant("cdm-style");
  config.dynamics.phase = PhaseMethod::kPeriod;
  const Model m = InitialModel(config, data, std::vector<std::string>(5, "f"), 1);
  const double truth[] = {0.3, 0.5, 0.3, 0.3};
  for (std::size_t c = 0; c < 4; ++c) {
    INFO("clip " << c << ": dtheta " << m.phases[c].dtheta);
    CHECK(std::abs(std::abs(m.phases[c].dtheta) - truth[c]) < 0.05 * truth[c]);
  }
}

TEST_CASE("CDM \"phase\": \"period\" learns gait rates when a fourth subject joins the paper's set",
          "[train][phase][cmu]") {
  // The paper's six windows plus one of subject 16's walks: with "angle" the learned rates of this
  // set included 2.1 and 4.2 rad/frame (docs/sparse.md); every clip here walks or runs at
  // 0.15..0.35 rad/frame at 30 Hz.
  io::ClipList list = io::LoadClipList(std::string(MFGP_SOURCE_DIR) + "/configs/paper-train.json");
  io::ClipSpec extra;
  extra.json_path = "clips[6]";
  extra.amc = "16/16_15.amc";
  extra.asf = "16/16.asf";
  extra.name = "16_15";
  extra.labels = {{"subject", "16"}, {"gait", "walk"}};
  extra.first = 20;
  extra.last = 80;
  list.clips.push_back(extra);
  // The paper's config itself (no override): it selects "period", which this set needs.
  const io::ConfigFile config = io::LoadConfig(std::string(MFGP_SOURCE_DIR) + "/configs/cdm-style.json");
  REQUIRE(config.model.dynamics.phase == PhaseMethod::kPeriod);
  const io::LoadedTrainingSet set = io::LoadTrainingSet(list, testing::CmuRoot(), config.model.std_floor);
  TrainOptions options = config.train;
  options.restarts = 1;  // the config's restarts pick the best of several; one start is the test
  // The angle start's rates go astray in L-BFGS's first steps (with "angle" all seven fail here,
  // already at 100 iterations); 100 keep the test short under the sanitizers.
  options.max_iterations = 100;
  options.threads = 2;
  const TrainResult r = Train(config.model, set.data, mocap::FeatureNames(), options, {});
  REQUIRE(r.model.phases.size() == 7);
  for (std::size_t c = 0; c < 7; ++c) {
    const double rate = std::abs(WrappedRate(r.model.phases[c].dtheta));
    INFO(set.data.clips[c].name << ": dtheta " << r.model.phases[c].dtheta);
    CHECK(rate > 0.15);
    CHECK(rate < 0.35);
  }
}

TEST_CASE("ensembles: the K lowest objectives of R restarts, the same whatever the number of jobs",
          "[train][ensemble]") {
  const TrainingData data = SyntheticData(10, 4);
  TrainOptions options;
  options.max_iterations = 60;
  options.restarts = 4;
  options.ensemble = 3;
  options.seed = 5;
  const std::vector<std::string> names(4, "f");
  const TrainResult one = Train(PaperVariant("gpdm-style"), data, names, options, {});
  options.jobs = 2;
  const TrainResult two = Train(PaperVariant("gpdm-style"), data, names, options, {});
  REQUIRE(one.restarts.size() == 4);
  REQUIRE(one.members.size() == 3);
  REQUIRE(two.members.size() == 3);
  // Lowest first, and none of the left-out restart's objective is lower than a kept one's.
  std::vector<double> objectives;
  for (const TrainSummary& s : one.restarts) objectives.push_back(s.final_objective);
  std::sort(objectives.begin(), objectives.end());
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(one.members[k].summary.final_objective == objectives[k]);
    // Restarts are independent: two jobs give bit-identical members.
    CHECK(two.members[k].summary.final_objective == one.members[k].summary.final_objective);
    CHECK(two.members[k].summary.seed == one.members[k].summary.seed);
    CHECK((two.members[k].hyper.w.array() == one.members[k].hyper.w.array()).all());
    // Each member's summary names the restart it came from.
    const int r = one.members[k].summary.best_restart;
    CHECK(one.restarts[static_cast<std::size_t>(r)].final_objective == one.members[k].summary.final_objective);
  }
  CHECK(one.model.summary.final_objective == one.members[0].summary.final_objective);
  options.ensemble = 5;
  CHECK_THROWS_WITH(Train(PaperVariant("gpdm-style"), data, names, options, {}),
                    Catch::Matchers::Contains("train.ensemble"));
}

TEST_CASE("ensembles: a Ctrl-C with two jobs stops every running restart and starts no more", "[train][ensemble]") {
  const TrainingData data = SyntheticData(10, 4);
  TrainOptions options;
  options.max_iterations = 1000;
  options.restarts = 6;
  options.ensemble = 2;
  options.jobs = 2;
  std::atomic<int> calls{0};
  TrainCallbacks callbacks;
  callbacks.should_stop = [&] { return ++calls > 8; };
  const TrainResult r = Train(PaperVariant("gpdm-style"), data, std::vector<std::string>(4, "f"), options, callbacks);
  CHECK(r.restarts.size() <= 2);
  CHECK(r.model.summary.interrupted);
  for (const Model& m : r.members) CHECK(m.summary.interrupted);
}

TEST_CASE("reproducible: a short training gives a stored objective to the last bit", "[train][reproducible]") {
  // The default build targets x86-64-v3 (CMakeLists.txt MFGP_ARCH), not the build machine, so any
  // machine of that level must reproduce these numbers exactly (a native build, MFGP_NATIVE=ON,
  // may not). If this fails after a deliberate change of the numerics, update the values and say
  // so in CHANGELOG.md.
#if !MFGP_PORTABLE_RELEASE
  WARN("SKIPPED: the stored values are those of the default Release build (x86-64-v3, -O2), not of this one");
  return;
#endif
  TrainOptions options;
  options.max_iterations = 60;
  options.restarts = 2;
  options.ensemble = 2;
  const TrainResult r =
      Train(PaperVariant("bgpdm-style"), SyntheticData(10, 4), std::vector<std::string>(4, "f"), options, {});
  INFO(std::hexfloat << r.members[0].summary.final_objective << " " << r.members[1].summary.final_objective);
  CHECK(r.members[0].summary.final_objective == -0x1.66d37b239bdf9p+8);
  CHECK(r.members[1].summary.final_objective == -0x1.644c8e83f54f6p+8);
}
