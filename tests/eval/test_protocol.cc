#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/constants.h"
#include "core/error.h"
#include "eval/experiment.h"
#include "eval/prediction_motion.h"
#include "eval/protocol.h"
#include "eval/table.h"
#include "mocap/amc.h"
#include "mocap/asf.h"
#include "mocap/kinematics.h"
#include "model/train.h"
#include "support/synthetic.h"
#include "support/test_paths.h"

using mfgp::kPi;
using namespace mfgp;
using namespace mfgp::eval;
using namespace mfgp::model;
using mfgp::testing::PaperVariant;
using mfgp::testing::SyntheticData;

TEST_CASE("protocol lengths follow the paper: walk 25/40, run 13/20, short 10/20 at seeded starts", "[protocol]") {
  const CaseSpec walk = LongCase("walk", 80, 0);
  CHECK(walk.given == 25);
  CHECK(walk.predict == 40);
  const CaseSpec run = LongCase("run", 40, 3);
  CHECK(run.given == 13);
  CHECK(run.predict == 20);
  CHECK(run.start == 3);
  CHECK_THROWS_WITH(LongCase("walk", 60, 0),
                    Catch::Matchers::Contains("the clip has 60 frames; the long protocol needs 65 from frame 0"));
  const auto a = ShortCases(100, 24, 5);
  const auto b = ShortCases(100, 24, 5);
  REQUIRE(a.size() == 24);
  bool differ = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].start == b[i].start);
    CHECK(a[i].start >= 0);
    CHECK(a[i].start + 30 <= 100);
    differ = differ || a[i].start != a[0].start;
  }
  CHECK(differ);
  CHECK(ShortCases(100, 24, 6)[0].start != a[0].start);  // seed matters (for this pair of seeds)
  CHECK_THROWS_WITH(ShortCases(20, 24, 1),
                    Catch::Matchers::Contains("the clip has 20 frames; the short protocol needs 30"));
}

TEST_CASE("error measures and baselines", "[protocol]") {
  TrainOptions options;
  options.max_iterations = 30;
  const Model m =
      Train(PaperVariant("cdm-style"), SyntheticData(30, 89), std::vector<std::string>(89, "f"), options, {}).model;
  const MatrixXd clip = m.data.y.topRows(30);  // a training clip, as if it were new
  const CaseSpec c{2, 10, 15};
  // Predicting the training mean: RMS = RMS of the truth in normalised units.
  const CaseResult mean = RunCase(m, clip, c, Method::kTrainingMean, {});
  CHECK(mean.rms == Approx(std::sqrt(clip.middleRows(12, 15).squaredNorm() / (15.0 * 89))));
  // Degrees: 43 angle columns, raw units.
  const MatrixXd raw_p = m.data.normalisation.Undo(mean.predicted), raw_t = m.data.normalisation.Undo(mean.truth);
  CHECK(mean.rms_deg ==
        Approx(std::sqrt((raw_p.leftCols(43) - raw_t.leftCols(43)).squaredNorm() / (15.0 * 43)) * 180 / kPi));
  // By group: the 43 angle columns, their 43 velocities and the root's 3, whose squared errors
  // make up the whole.
  const MatrixXd e = mean.predicted - mean.truth;
  CHECK(mean.groups.angles == Approx(std::sqrt(e.leftCols(43).squaredNorm() / (15.0 * 43))));
  CHECK(mean.groups.angle_velocities == Approx(std::sqrt(e.middleCols(43, 43).squaredNorm() / (15.0 * 43))));
  CHECK(mean.groups.root_velocity == Approx(std::sqrt(e.rightCols(3).squaredNorm() / (15.0 * 3))));
  auto sq = [](double x) { return x * x; };
  CHECK(43 * sq(mean.groups.angles) + 43 * sq(mean.groups.angle_velocities) + 3 * sq(mean.groups.root_velocity) ==
        Approx(89 * sq(mean.rms)));
  CHECK_FALSE(RmsByGroup(e.leftCols(10), MatrixXd::Zero(15, 10)).present());  // another layout: no groups
  const CaseResult given = RunCase(m, clip, c, Method::kGivenMean, {});
  CHECK((given.predicted.row(0) - clip.middleRows(2, 10).colwise().mean()).norm() < 1e-12);
  // Nearest neighbour on a training clip finds the clip itself and continues it exactly.
  const CaseResult nn = RunCase(m, clip, c, Method::kNearestNeighbour, {});
  CHECK(nn.rms < 1e-12);
  const CaseResult model = RunCase(m, clip, c, Method::kModel, {});
  CHECK(std::isfinite(model.rms));
  CHECK(model.predicted.rows() == 15);
  CHECK(model.latent_distance.size() == 15);
  CHECK(model.frame_rms.size() == 15);
  CHECK(model.frame_rms.norm() / std::sqrt(15.0) == Approx(model.rms));
  CHECK(model.calibration.present());
  CHECK_FALSE(nn.calibration.present());  // no predictive variance
  // The training-mean baseline's variance is the training variance (1 in normalised units, or
  // less for floored dimensions).
  CHECK(mean.variance.maxCoeff() <= 1.0 + 1e-9);
}

TEST_CASE("calibration: coverage of +-2 sd and the mean negative log predictive density", "[protocol][calibration]") {
  // Truth exactly at the mean: all covered, NLPD = 1/2 log(2 pi v).
  const MatrixXd m = MatrixXd::Zero(4, 3), v = MatrixXd::Constant(4, 3, 0.25);
  Calibration c = Calibrate(m, v, m);
  CHECK(c.coverage2 == 1.0);
  CHECK(c.nlpd == Approx(0.5 * std::log(2 * kPi * 0.25)));
  // Errors of 0.9 and 1.1 with sd 0.5: half inside 2 sd, half outside.
  MatrixXd t(2, 1);
  t << 0.9, 1.1;
  c = Calibrate(MatrixXd::Zero(2, 1), MatrixXd::Constant(2, 1, 0.25), t);
  CHECK(c.coverage2 == 0.5);
  CHECK(c.nlpd == Approx(0.5 * std::log(2 * kPi * 0.25) + (0.81 + 1.21) / 2 / (2 * 0.25)));
  // A calibrated Gaussian covers about 95%.
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  MatrixXd truth(1000, 5);
  for (Eigen::Index i = 0; i < truth.size(); ++i) truth.data()[i] = 0.3 * n(rng);
  c = Calibrate(MatrixXd::Zero(1000, 5), MatrixXd::Constant(1000, 5, 0.09), truth);
  CHECK(c.coverage2 == Approx(0.954).margin(0.01));
  CHECK_FALSE(Calibrate(m, MatrixXd(), m).present());
}

TEST_CASE("tables: averages over present rows, paper values, JSON layout", "[table]") {
  Table t;
  t.protocol = Protocol::kLong;
  t.models = {"cdm-style"};
  t.baselines = {"given-mean"};
  TableRow a{"07_02", "07_02", false, {}};
  a.cells["cdm-style"].rms = 0.5;
  a.cells["cdm-style"].rms_deg = 10;
  a.cells["given-mean"].rms = 1.0;
  a.cells["given-mean"].rms_deg = 20;
  a.cells["cdm-style"].groups = {0.4, 0.6, 0.2};
  TableRow b{"07_04 (07_05)", "07_04", false, {}};
  b.cells["cdm-style"].groups = {0.8, 0.5, 0.4};
  b.cells["cdm-style"].rms = 0.7;
  b.cells["cdm-style"].rms_deg = 12;
  TableRow missing{"07_12", "07_12", true, {}};
  t.rows = {a, b, missing};
  t.ComputeAverage();
  CHECK(t.average["cdm-style"].rms == Approx(0.6));
  CHECK(t.average["given-mean"].rms == Approx(1.0));
  double p, se;
  REQUIRE(PaperValue(Protocol::kLong, "07_04", "cdm-style", &p, &se));
  CHECK(p == 0.72);
  REQUIRE(PaperValue(Protocol::kShort, "37_01", "bgpdm-style", &p, &se));
  CHECK(p == 0.70);
  CHECK(se == 0.013);
  CHECK_FALSE(PaperValue(Protocol::kShort, "37_01", "gpdm", &p, &se));
  const std::string md = FormatMarkdown(t);
  CHECK_THAT(md, Catch::Matchers::Contains("| 07_02 | 0.50 (0.38) | 1.00 |"));
  CHECK_THAT(md, Catch::Matchers::Contains("| 07_12 (missing) | — (0.57) |"));
  CHECK_THAT(md, Catch::Matchers::Contains("| average | 0.60 (0.67) | 1.00 |"));
  const auto j = TableToJson(t);
  CHECK(j["protocol"] == "long");
  CHECK(j["models"][0] == "cdm-style");
  CHECK(j["rows"][1]["clip"] == "07_04 (07_05)");
  CHECK(j["rows"][1]["rms"]["cdm-style"] == 0.7);
  CHECK(j["rows"][0]["rms_deg"]["given-mean"] == 20.0);
  CHECK(j["average"]["cdm-style"].get<double>() == Approx(0.6));
  CHECK(j["rows"][0]["rms_groups"]["cdm-style"]["angles"] == 0.4);
  CHECK(j["average_groups"]["cdm-style"]["angles"].get<double>() == Approx(0.6));
  CHECK(j["average_groups"]["cdm-style"]["angle_velocities"].get<double>() == Approx(0.55));
  CHECK(j["average_groups"]["cdm-style"]["root_velocity"].get<double>() == Approx(0.3));
  CHECK(j["average_groups"]["given-mean"]["angles"].is_null());
  CHECK_THAT(md, Catch::Matchers::Contains("| 43 angles | 0.60 |  |"));
  CHECK_THAT(md, Catch::Matchers::Contains("| 43 angle velocities | 0.55 |  |"));
  CHECK_THAT(md, Catch::Matchers::Contains("| 3 root velocities | 0.30 |  |"));
  CHECK_THAT(FormatCsv(t), Catch::Matchers::Contains("long,07_02,0,cdm-style,0.500000,10.000000,,,,0.380,"));
}

TEST_CASE("RunTable: one row per listed clip, missing rows kept, feature layouts must agree", "[table]") {
  TrainOptions options;
  options.max_iterations = 20;
  const TrainingData data = SyntheticData(40, 89);
  const Model m = Train(PaperVariant("cdm-style"), data, std::vector<std::string>(89, "f"), options, {}).model;
  TestClip present{"c0", "c0", "walk", false, m.data.normalisation.Undo(data.y.topRows(40))};
  present.features.conservativeResize(40, 89);
  TestClip run{"c1", "c1", "run", false, m.data.normalisation.Undo(data.y.middleRows(40, 40))};
  TestClip absent{"c2", "c2", "walk", true, MatrixXd()};
  TableOptions o;
  o.prediction.inference.max_iterations = 20;
  o.prediction.inference.starts = 1;
  o.given = 10;
  o.predict = 20;
  const Table t = RunTable({model::MakeEnsemble({m})}, {present, run, absent}, o, nullptr);
  REQUIRE(t.rows.size() == 3);
  CHECK(t.rows[2].missing);
  CHECK(t.rows[0].cells.at("cdm-style").present());
  CHECK(t.rows[0].cells.size() == 4);  // the model and three baselines
  const Cell& cell = t.rows[0].cells.at("cdm-style");
  REQUIRE(cell.details.size() == 1);  // one case
  CHECK(cell.details[0]["inference"]["starts"] == 1);
  CHECK(cell.details[0]["extrapolation"]["conditioned"] == "training + given");
  CHECK(cell.coverage2 >= 0.0);
  CHECK(cell.coverage2 <= 1.0);
  const auto json = TableToJson(t);
  CHECK(json["rows"][0]["calibration"]["cdm-style"]["nlpd"].is_number());
  CHECK(json["rows"][0]["calibration"]["nearest-neighbour"]["nlpd"].is_null());
  CHECK(json["rows"][0]["details"]["cdm-style"][0]["inference"].contains("termination"));
  CHECK_THAT(FormatMarkdown(t, true),
             Catch::Matchers::Contains("Calibration: fraction of predicted values within +-2"));
  o.protocol = Protocol::kShort;
  o.short_count = 3;
  const Table s = RunTable({model::MakeEnsemble({m})}, {present}, o, nullptr);
  o.given = 30;  // 30 + 20 > 40 frames: the clip is named
  CHECK_THROWS_WITH(RunTable({model::MakeEnsemble({m})}, {present}, o, nullptr), Catch::Matchers::Contains("needs 50"));
  o.given = 10;
  CHECK(s.rows[0].cells.at("cdm-style").stderr_rms >= 0.0);
  Model other = m;
  other.feature_names[0] = "something else";
  CHECK_THROWS_WITH(RunTable({model::MakeEnsemble({m}), model::MakeEnsemble({other})}, {present}, o, nullptr),
                    Catch::Matchers::Contains("another feature layout"));
}

TEST_CASE("tables: every column in one normalisation, swapping the unit scales each column by its known factor",
          "[table][unit]") {
  // Model b is model a with its normalisation's standard deviations doubled (the same mean): it
  // predicts other raw values, and its own normalised units are half a's. In a table in a's unit
  // and one in b's, every column (b's included, and the baselines) must differ by exactly 2; a
  // table that scored each model in its own normalisation would leave b's column unchanged.
  TrainOptions options;
  options.max_iterations = 20;
  const TrainingData data = SyntheticData(30, 6);
  const Model a = Train(PaperVariant("gpdm-style"), data, std::vector<std::string>(6, "f"), options, {}).model;
  Model b = a;
  b.config.name = "gpdm-style-b";
  b.data.normalisation.std *= 2.0;
  TestClip clip{"c0", "c0", "walk", false, a.data.normalisation.Undo(data.y.topRows(30))};
  TableOptions o;
  o.prediction.inference.max_iterations = 10;
  o.prediction.inference.starts = 1;
  o.prediction.extrapolation.future = FutureContent::kSample;
  o.prediction.extrapolation.samples = 5;
  o.given = 10;
  o.predict = 8;
  const std::vector<Ensemble> models = {MakeEnsemble({a}), MakeEnsemble({b})};
  const Table in_a = RunTable(models, {clip}, o, nullptr);
  o.unit = b.data.normalisation;
  o.unit_name = "b";
  const Table in_b = RunTable(models, {clip}, o, nullptr);
  CHECK(in_a.unit == "the normalisation of gpdm-style");
  CHECK(in_b.unit == "the normalisation of b");
  CHECK_THAT(FormatMarkdown(in_b), Catch::Matchers::Contains("RMS in the normalisation of b"));
  for (const char* column : {"gpdm-style", "gpdm-style-b", "training-mean", "given-mean", "nearest-neighbour"}) {
    INFO(column);
    const Cell& ca = in_a.rows[0].cells.at(column);
    const Cell& cb = in_b.rows[0].cells.at(column);
    CHECK(ca.rms == Approx(2.0 * cb.rms).epsilon(1e-9));
    CHECK(ca.rms_deg == Approx(cb.rms_deg).epsilon(1e-9));  // degrees are raw units
    if (ca.coverage2 == ca.coverage2) CHECK(ca.coverage2 == cb.coverage2);
  }
  // The table says how its predictions were made.
  const auto how = TableToJson(in_a)["prediction"];
  CHECK(how["gpdm_future"] == "sample");
  CHECK(how["samples"] == 5);
  CHECK(how["sample_evidence"] == ExtrapolationOptions{}.evidence);
  CHECK(how["max_iterations"] == 10);
  CHECK(how["condition"] == "given");
  // Two jobs give the same table, bit for bit.
  o.jobs = 2;
  const Table two = RunTable(models, {clip}, o, nullptr);
  CHECK(TableToJson(two).dump() == TableToJson(in_b).dump());
  // And the two models' columns do differ (b predicts other raw values).
  CHECK(in_a.rows[0].cells.at("gpdm-style").rms != in_a.rows[0].cells.at("gpdm-style-b").rms);
}

TEST_CASE("ensembles predict the equal mixture of their members", "[table][ensemble]") {
  TrainOptions options;
  options.max_iterations = 25;
  options.restarts = 2;
  options.ensemble = 2;
  const TrainingData data = SyntheticData(30, 4);
  const TrainResult r = Train(PaperVariant("bgpdm-style"), data, std::vector<std::string>(4, "f"), options, {});
  const Ensemble both = MakeEnsemble(r.members);
  const MatrixXd raw = r.model.data.normalisation.Undo(data.y.topRows(30));
  PredictionOptions p;
  p.inference.max_iterations = 10;
  p.inference.starts = 1;
  const CaseSpec c{0, 10, 6};
  const Normalisation& unit = both.best().data.normalisation;
  p.extrapolation.samples = 7;
  const CaseResult r0 = RunCase(MakeEnsemble({both.members[0]}), raw, c, Method::kModel, p, unit);
  PredictionOptions p1 = p;
  p1.extrapolation.seed = p.extrapolation.seed + 1;  // member k samples with seed + k
  const CaseResult r1 = RunCase(MakeEnsemble({both.members[1]}), raw, c, Method::kModel, p1, unit);
  const CaseResult mix = RunCase(both, raw, c, Method::kModel, p, unit);
  CHECK(mix.members == 2);
  const MatrixXd mean = 0.5 * (r0.predicted + r1.predicted);
  const MatrixXd var = 0.5 * (r0.variance + r1.variance) +
                       0.25 * (r0.predicted - r1.predicted).array().square().matrix();  // law of total variance
  CHECK((mix.predicted - mean).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((mix.variance - var).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(ColumnNames({both})[0] == "bgpdm-style [2 fits]");
}

TEST_CASE("prediction motions: the given frames, then the prediction continuing from the last given frame",
          "[cmu][protocol][bvh]") {
  const std::string root = mfgp::testing::CmuRoot();
  const mocap::Skeleton skeleton = mocap::LoadSkeleton(root + "/07/07.asf");
  const mocap::Motion motion = mocap::Downsample(mocap::LoadMotion(root + "/07/07_02.amc", skeleton), 4);
  const mocap::EncodedClip clip = mocap::EncodeFeatures(skeleton, motion);
  const CaseSpec c{3, 25, 40};
  // A prediction: the true rows with every angle off by 0.05 rad and the root 10% faster.
  MatrixXd predicted = clip.features.middleRows(c.start + c.given, c.predict);
  predicted.leftCols(mocap::kNumAngleFeatures).array() += 0.05;
  predicted.rightCols(3) *= 1.1;
  const PredictionMotions m = MakePredictionMotions(skeleton, clip, c, predicted, motion.frame_time);
  REQUIRE(m.predicted.num_frames() == c.given + c.predict);
  REQUIRE(m.truth.num_frames() == c.given + c.predict);
  // The given frames are the clip's own, in both (the kept bones' positions; decoding gives back
  // the poses, not necessarily the same Euler triplets).
  const mocap::Motion own = mocap::FrameRange(motion, c.start + 1, c.start + c.given + c.predict);
  const mocap::JointTrajectories jo = mocap::ComputeJointTrajectories(skeleton, own);
  const mocap::JointTrajectories jt = mocap::ComputeJointTrajectories(skeleton, m.truth);
  const mocap::JointTrajectories jp = mocap::ComputeJointTrajectories(skeleton, m.predicted);
  double truth_error = 0, given_error = 0, future_difference = 0;
  for (const std::string& name : mocap::FeatureKeptBones(skeleton)) {
    const Eigen::Index col = 3 * skeleton.BoneIndex(name);
    truth_error = std::max(truth_error, (jt.end.middleCols(col, 3) - jo.end.middleCols(col, 3)).cwiseAbs().maxCoeff());
    given_error = std::max(
        given_error, (jp.end.middleCols(col, 3) - jo.end.middleCols(col, 3)).topRows(c.given).cwiseAbs().maxCoeff());
    future_difference =
        std::max(future_difference,
                 (jp.end.middleCols(col, 3) - jo.end.middleCols(col, 3)).bottomRows(c.predict).cwiseAbs().maxCoeff());
  }
  CHECK(truth_error < 1e-6);
  CHECK(given_error < 1e-6);
  CHECK(future_difference > 0.01);
  // At the seam the root moves by one (predicted, 10% longer) frame's step: the prediction
  // continues from the last given frame.
  const auto root_at = [&](const mocap::JointTrajectories& j, int row) {
    return Eigen::Vector3d(j.start.block<1, 3>(row, 0).transpose());
  };
  const double true_step = (root_at(jt, c.given) - root_at(jt, c.given - 1)).norm();
  const double seam_step = (root_at(jp, c.given) - root_at(jp, c.given - 1)).norm();
  CHECK(seam_step == Approx(1.1 * true_step).epsilon(0.05));
  CHECK_THROWS_AS(MakePredictionMotions(skeleton, clip, {3, 25, 400}, predicted, motion.frame_time), Error);
  CHECK_THROWS_AS(MakePredictionMotions(skeleton, clip, c, predicted.topRows(3), motion.frame_time), Error);
}
