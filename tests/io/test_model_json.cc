#include <catch2/catch.hpp>
#include <cstdlib>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/config_json.h"
#include "io/model_json.h"
#include "model/posterior.h"
#include "model/train.h"
#include "support/expect_errors.h"
#include "support/synthetic.h"
#include "support/test_paths.h"

using namespace mfgp;
using namespace mfgp::model;
using mfgp::testing::ExpectModelError;
using mfgp::testing::FixturePath;
using mfgp::testing::PaperVariant;
using mfgp::testing::SyntheticData;
using json = nlohmann::ordered_json;

namespace {

Model SmallModel(const std::string& variant, int iterations = 20) {
  const TrainingData data = SyntheticData(8, 4);
  TrainOptions options;
  options.max_iterations = iterations;
  Model m = Train(PaperVariant(variant), data, {"f0", "f1", "f2", "f3"}, options, {}).model;
  m.provenance.mfgp_version = "test";
  m.provenance.clip_list = "synthetic";
  m.provenance.downsample = 1;
  return m;
}

// Predictions at the training inputs and at shifted ones.
MatrixXd Predictions(const Model& m) {
  std::vector<MatrixXd> inputs = TrainingInputs(m);
  MatrixXd a = PredictAt(m, inputs).mean;
  for (MatrixXd& x : inputs) x.array() += 0.1;
  MatrixXd b = PredictAt(m, inputs).mean;
  MatrixXd out(a.rows() + b.rows(), a.cols());
  out << a, b;
  return out;
}

}  // namespace

TEST_CASE("model JSON: save -> load -> save is byte-identical, predictions equal to 1e-12", "[io][model]") {
  for (const char* variant : {"gpdm", "bgpdm-style", "cdm-style"}) {
    const Model m = SmallModel(variant);
    const std::string text = io::FormatModel(m);
    const Model back = io::ModelFromJson(json::parse(text), "m.json");
    CHECK(io::FormatModel(back) == text);
    const MatrixXd a = Predictions(m);
    const MatrixXd b = Predictions(back);
    INFO(variant);
    CHECK((a - b).cwiseAbs().maxCoeff() <= 1e-12);
    // Through a file, atomically.
    const std::string path = mfgp::testing::TempDir(std::string("model_json_") + variant) + "/m.json";
    io::SaveModel(path, m);
    CHECK(ReadFile(path) == text);
    CHECK(io::FormatModel(io::LoadModel(path)) == text);
  }
}

TEST_CASE("model JSON: a per-clip factor (tie \"clip\") round-trips, its vectors are named by clip", "[io][model]") {
  TrainOptions options;
  options.max_iterations = 20;
  Model m = Train(mfgp::testing::WithTrialFactor(PaperVariant("cdm-style")), SyntheticData(8, 4),
                  {"f0", "f1", "f2", "f3"}, options, {})
                .model;
  m.provenance.mfgp_version = "test";
  m.provenance.clip_list = "synthetic";
  m.provenance.downsample = 1;
  const std::string text = io::FormatModel(m);
  const json j = json::parse(text);
  CHECK(j.at("factors").at("trial").contains("clip2"));
  const Model back = io::ModelFromJson(j, "m.json");
  CHECK(io::FormatModel(back) == text);
  CHECK((Predictions(m) - Predictions(back)).cwiseAbs().maxCoeff() <= 1e-12);
  // A clip without a vector of its own is refused by name.
  json bad = j;
  bad["factors"]["trial"].erase("clip2");
  ExpectModelError(bad, "factors.trial", "no vector for clip 'clip2' of clip clip2");
}

TEST_CASE("model JSON: unknown keys, missing fields and wrong shapes are named by path", "[io][model][bad]") {
  const json good = json::parse(io::FormatModel(SmallModel("cdm-style", 3)));
  json j = good;
  j["extra"] = 1;
  ExpectModelError(j, "extra", "unknown key");
  j = good;
  j.erase("hyperparameters");
  ExpectModelError(j, "hyperparameters", "missing key");
  j = good;
  j["hyperparameters"]["w"].erase(0);
  ExpectModelError(j, "hyperparameters.w", "expected 4 numbers, found 3");
  j = good;
  j["schema_version"] = 99;
  ExpectModelError(j, "schema_version", "unsupported schema version 99");
  j = good;
  j["clips"][1]["features"][2] = json::array({1, 2});
  ExpectModelError(j, "clips[1].features[2]", "expected 4 numbers, found 2");
  j = good;
  j["factors"]["subject"]["a"] = "x";
  ExpectModelError(j, "factors.subject.a", "expected an array");
  j = good;
  j["config"]["factors"][0]["dim"] = 0;
  ExpectModelError(j, "config.factors[0].dim", "must be 1..100");
  j = good;
  j["clips"][0].erase("theta0");
  ExpectModelError(j, "clips[0].theta0", "missing key");
}

TEST_CASE("schema version 1 fixtures still load and predict", "[io][model][golden]") {
  for (const char* name : {"model_v1_cdm.json", "model_v1_gpdm.json"}) {
    INFO(name);
    const std::string path = FixturePath(std::string("models/") + name);
    const Model m = io::LoadModel(path);
    CHECK(io::FormatModel(m) == ReadFile(path));
    const MatrixXd p = Predictions(m);
    CHECK(p.allFinite());
    // At the training inputs the posterior mean is K_f (K_f + s2 I)^-1 Y = Y - s2 K^-1 Y exactly.
    JitterLog jitter;
    const MappingPosterior post(m, &jitter);
    const MatrixXd at_train = post.At(TrainingInputs(m), false).mean;
    const MatrixXd expected = m.data.y - post.gp().weights() / m.hyper.beta;
    CHECK((at_train - expected).cwiseAbs().maxCoeff() < 1e-8);
    CHECK((at_train - m.data.y).cwiseAbs().maxCoeff() > 0.0);  // not a copy of the data
  }
}

// Run by hand (`test_io "[.generate]"`) to rewrite the fixtures of the current schema version.
TEST_CASE("write the schema fixtures", "[.generate]") {
  io::SaveModel(FixturePath("models/model_v1_cdm.json"), SmallModel("cdm-style", 30));
  io::SaveModel(FixturePath("models/model_v1_gpdm.json"), SmallModel("gpdm-style", 30));
}

TEST_CASE("the five paper configurations load - bad configurations name their key", "[io][config]") {
  for (const char* name : {"gpdm", "gpdm-style", "bgpdm", "bgpdm-style", "cdm-style"}) {
    const io::ConfigFile c = io::LoadConfig(std::string(MFGP_SOURCE_DIR) + "/configs/" + name + ".json");
    CHECK(c.model.name == name);
    CHECK(c.model.ContentFactor() >= 0);
  }
  const std::string base = R"({"name": "x", "factors": [
      {"name": "subject", "tie": "subject", "kernel": "linear", "dim": 3},
      {"name": "content", "tie": "frame", "kernel": "rbf", "dim": 2}], "dynamics": {"type": "cdm"}})";
  auto expect = [&](const std::string& from, const std::string& to, const std::string& path, const std::string& msg) {
    testing::ExpectConfigError(base, from, to, path, msg);
  };
  expect("\"dim\": 3", "\"dim\": 0", "factors[0].dim", "must be 1..100");
  expect("\"kernel\": \"linear\"", "\"kernel\": \"cubic\"", "factors[0].kernel", "expected \"linear\" or \"rbf\"");
  expect("\"dim\": 2}", "\"dim\": 3}", "factors[1].dim", "circle");
  expect("\"tie\": \"subject\"", "\"tie\": \"frame\"", "factors[1].tie", "only one factor");
  expect("\"type\": \"cdm\"", "\"type\": \"hmm\"", "dynamics.type", "expected");
  expect("\"name\": \"x\",", "\"name\": \"x\", \"colour\": 1,", "colour", "unknown key");
  expect("{\"type\": \"cdm\"}", "{\"type\": \"gpdm\", \"alpha\": [1, 2]}", "dynamics.alpha", "expected 4 elements");
  expect("{\"type\": \"cdm\"}", "{\"type\": \"cdm\", \"phase\": \"pca\"}", "dynamics.phase", "expected \"angle\" or");
  expect("{\"type\": \"cdm\"}", "{\"type\": \"gpdm\", \"phase\": \"period\"}", "dynamics.phase", "only a \"cdm\"");
  expect("\"name\": \"x\",", "\"name\": \"x\", \"inference\": {\"likelihood\": \"both\"},", "inference.likelihood",
         "expected \"auto\", \"joint\" or \"frames\"");
  expect("\"name\": \"x\",", "\"name\": \"x\", \"inference\": {\"starts\": 3},", "inference.starts", "unknown key");
}

TEST_CASE("dynamics.phase and inference.likelihood: parsed, written back, absent means the defaults", "[io][config]") {
  const std::string base = R"({"name": "x", "factors": [
      {"name": "subject", "tie": "subject", "kernel": "linear", "dim": 3},
      {"name": "content", "tie": "frame", "kernel": "rbf", "dim": 2}], "dynamics": {"type": "cdm"}})";
  const model::ModelConfig plain = io::ParseConfig(base, "c.json").model;
  CHECK(plain.dynamics.phase == model::PhaseMethod::kAngle);
  CHECK(plain.inference_likelihood == LikelihoodChoice::kAuto);
  CHECK_FALSE(io::ModelConfigToJson(plain).contains("inference"));  // older model files stay byte-identical
  std::string text = base;
  text.replace(text.find("{\"type\": \"cdm\"}"), 15, "{\"type\": \"cdm\", \"phase\": \"period\"}");
  text.replace(text.find("\"name\": \"x\","), 12, "\"name\": \"x\", \"inference\": {\"likelihood\": \"frames\"},");
  const model::ModelConfig c = io::ParseConfig(text, "c.json").model;
  CHECK(c.dynamics.phase == model::PhaseMethod::kPeriod);
  CHECK(c.inference_likelihood == LikelihoodChoice::kFrames);
  const nlohmann::ordered_json j = io::ModelConfigToJson(c);
  CHECK(j["dynamics"]["phase"] == "period");
  CHECK(j["inference"]["likelihood"] == "frames");
  const model::ModelConfig back = io::ModelConfigFromJson(nlohmann::json::parse(j.dump()), "m.json");
  CHECK(back.dynamics.phase == model::PhaseMethod::kPeriod);
  CHECK(back.inference_likelihood == LikelihoodChoice::kFrames);
}

TEST_CASE("ensemble files: members round-trip in objective order, one member is a plain model file", "[io][ensemble]") {
  const TrainingData data = SyntheticData(8, 4);
  TrainOptions options;
  options.max_iterations = 15;
  options.restarts = 3;
  options.ensemble = 3;
  TrainResult r = Train(PaperVariant("gpdm-style"), data, {"f0", "f1", "f2", "f3"}, options, {});
  for (Model& m : r.members) m.provenance.mfgp_version = "test";
  const Ensemble e = MakeEnsemble(r.members);
  const std::string dir = mfgp::testing::TempDir("ensemble_json");
  io::SaveEnsemble(dir + "/e.json", e);
  const std::string text = ReadFile(dir + "/e.json");
  const Ensemble back = io::LoadEnsemble(dir + "/e.json");
  REQUIRE(back.size() == 3);
  CHECK(io::FormatEnsemble(back) == text);
  for (int k = 0; k < 3; ++k) {
    CHECK(back.members[static_cast<std::size_t>(k)].summary.final_objective ==
          e.members[static_cast<std::size_t>(k)].summary.final_objective);
  }
  CHECK(back.members[0].summary.final_objective <= back.members[1].summary.final_objective);
  CHECK(back.members[1].summary.final_objective <= back.members[2].summary.final_objective);
  // LoadModel of an ensemble file gives its lowest objective; a plain model file loads as an ensemble of one.
  CHECK(io::FormatModel(io::LoadModel(dir + "/e.json")) == io::FormatModel(e.best()));
  io::SaveEnsemble(dir + "/one.json", MakeEnsemble({e.best()}));
  CHECK(ReadFile(dir + "/one.json") == io::FormatModel(e.best()));
  CHECK(io::LoadEnsemble(dir + "/one.json").size() == 1);
  // Bad ensembles are named by path.
  json j = json::parse(text);
  j["ensemble"]["weighting"] = "objective";
  auto expect = [&](const std::string& context, const std::string& message) {
    mfgp::testing::ExpectError([&] { io::EnsembleFromJson(j, "e.json"); }, ErrorKind::kModel, context, message,
                               context);
  };
  expect("e.json: ensemble.weighting", "equal");
  j = json::parse(text);
  j["members"][1]["config"]["name"] = "other";
  expect("e.json: members[1]", "is a fit of 'other'");
  j = json::parse(text);
  j["members"][2]["hyperparameters"]["w"].erase(0);
  expect("e.json: members[2]: hyperparameters.w", "expected 4 numbers");
  j = json::parse(text);
  j["members"].erase(1);
  j["members"].erase(1);
  expect("e.json: members", "at least 2");
}

TEST_CASE("ensemble files: a fitted variance scale round-trips, also on one member, and is checked", "[io][ensemble]") {
  const TrainingData data = SyntheticData(8, 4);
  TrainOptions options;
  options.max_iterations = 10;
  TrainResult r = Train(PaperVariant("gpdm"), data, {"f0", "f1", "f2", "f3"}, options, {});
  r.model.provenance.mfgp_version = "test";
  Ensemble e = MakeEnsemble({r.model});
  e.variance_scale.factors = Eigen::Vector4d(0.5, 1.25, 2.0, 1e-3);
  e.variance_scale.fitted_on = "v.json, long protocol, 3 clips";
  e.variance_scale.values = 120;
  const std::string dir = mfgp::testing::TempDir("variance_scale_json");
  io::SaveEnsemble(dir + "/s.json", e);
  const std::string text = ReadFile(dir + "/s.json");
  CHECK(text != io::FormatModel(e.best()));  // one member with a scale keeps the ensemble form
  const Ensemble back = io::LoadEnsemble(dir + "/s.json");
  REQUIRE(back.size() == 1);
  REQUIRE(back.variance_scale.present());
  CHECK(back.variance_scale.factors == e.variance_scale.factors);  // bit for bit
  CHECK(back.variance_scale.fitted_on == e.variance_scale.fitted_on);
  CHECK(back.variance_scale.values == 120);
  CHECK(io::FormatEnsemble(back) == text);
  CHECK(io::FormatModel(io::LoadModel(dir + "/s.json")) == io::FormatModel(e.best()));
  json j = json::parse(text);
  auto expect = [&](const std::string& context, const std::string& message) {
    mfgp::testing::ExpectError([&] { io::EnsembleFromJson(j, "s.json"); }, ErrorKind::kModel, context, message,
                               context);
  };
  j["variance_scale"]["factors"][2] = -1.0;
  expect("s.json: variance_scale.factors[2]", "positive");
  j = json::parse(text);
  j["variance_scale"]["factors"].erase(0);
  expect("s.json: variance_scale.factors", "expected 4 numbers, found 3");
  j = json::parse(text);
  j["variance_scale"].erase("values");
  expect("s.json: variance_scale.values", "missing key");
  j = json::parse(text);
  j.erase("variance_scale");
  expect("s.json: members", "at least 2");  // one member needs a scale to be an ensemble file
}
