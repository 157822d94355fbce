// Inducing-point models (model/sparse.h): analytic gradients of every sparse term by central
// differences for the five paper variants under vfe, fitc and dtc; the limit where the inducing
// points are the training inputs (sparse = exact); the sparse posterior's conditional likelihoods;
// k-means; the model file and the configuration keys.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/error.h"
#include "io/config_json.h"
#include "io/model_json.h"
#include "model/dynamics.h"
#include "model/init.h"
#include "model/objective.h"
#include "model/posterior.h"
#include "model/train.h"
#include "support/expect_errors.h"
#include "support/fd_check.h"
#include "support/objective_fd.h"
#include "support/random.h"
#include "support/synthetic.h"

using namespace mfgp;
using namespace mfgp::model;
using mfgp::testing::CheckGradient;
using mfgp::testing::kPaperVariants;
using mfgp::testing::PaperVariant;
using mfgp::testing::SyntheticData;

namespace {

constexpr Approximation kSparse[] = {Approximation::kVfe, Approximation::kFitc, Approximation::kDtc};

ModelConfig SparseVariant(const std::string& variant, Approximation type, int m,
                          InducingInit init = InducingInit::kKmeans) {
  ModelConfig c = PaperVariant(variant);
  c.approximation.type = type;
  c.approximation.inducing = m;
  c.approximation.init = init;
  return c;
}

// Inducing inputs moved off their k-means start so that no gradient vanishes by symmetry.
void Jiggle(Model* m, std::mt19937* rng, double scale) {
  for (MatrixXd& u : m->inducing)
    u += mfgp::testing::RandomMatrix(static_cast<int>(u.rows()), static_cast<int>(u.cols()), *rng, scale);
  if (m->dynamics_inducing.size() > 0) {
    m->dynamics_inducing += mfgp::testing::RandomMatrix(static_cast<int>(m->dynamics_inducing.rows()),
                                                        static_cast<int>(m->dynamics_inducing.cols()), *rng, scale);
  }
}

// The GPDM's transition inputs x_1 .. x_{T-1} of every clip.
MatrixXd TransitionInputs(const Model& m) {
  MatrixXd in, out;
  SplitTransitions(m.Points(m.content_factor()), m.data.clips, &in, &out);
  return in;
}

}  // namespace

TEST_CASE("sparse objective: analytic gradient matches central differences, five variants x vfe/fitc/dtc",
          "[grad][sparse]") {
  const TrainingData data = SyntheticData(8, 4);
  const std::vector<std::string> names(4, "f");
  std::mt19937 rng(5);
  for (const char* variant : kPaperVariants) {
    for (Approximation type : kSparse) {
      ModelConfig config = SparseVariant(variant, type, 7);
      config.init.noise = 0.3;
      for (unsigned seed = 1; seed <= 3; ++seed) {
        Model model = InitialModel(config, data, names, seed);
        Jiggle(&model, &rng, 0.2);
        model.hyper.beta = 5.0 + seed;
        model.hyper.w = VectorXd::LinSpaced(4, 0.8, 1.3);
        const MfgpObjective objective(model);
        REQUIRE(objective.layout().Offset("inducing") >= 0);
        if (config.dynamics.type == DynamicsType::kGpdm) REQUIRE(objective.layout().Offset("dynamics_inducing") >= 0);
        const Eigen::VectorXd p = objective.layout().Pack(model);
        const auto r = mfgp::testing::CheckObjectiveGradient(objective, p);
        INFO(variant << " " << ApproximationName(type) << " seed " << seed << " (" << p.size() << " parameters)\n"
                     << r.report);
        CHECK(r.max_relative_error < 1e-5);
      }
    }
  }
}

TEST_CASE("sparse objective with a per-clip RBF factor (four factors in the product): central differences",
          "[grad][sparse]") {
  const TrainingData data = SyntheticData(8, 4);
  std::mt19937 rng(7);
  for (Approximation type : kSparse) {
    ModelConfig config = mfgp::testing::WithTrialFactor(SparseVariant("cdm-style", type, 7));
    config.init.noise = 0.3;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      Model model = InitialModel(config, data, std::vector<std::string>(4, "f"), seed);
      REQUIRE(model.inducing.size() == 4);  // one M x dim block per factor
      Jiggle(&model, &rng, 0.2);
      model.hyper.beta = 5.0 + seed;
      const MfgpObjective objective(model);
      const Eigen::VectorXd p = objective.layout().Pack(model);
      const auto r = mfgp::testing::CheckObjectiveGradient(objective, p);
      INFO(ApproximationName(type) << " seed " << seed << "\n" << r.report);
      CHECK(r.max_relative_error < 1e-5);
    }
  }
}

TEST_CASE("inducing points at the training inputs: the sparse objective and posterior equal the exact ones",
          "[sparse]") {
  const TrainingData data = SyntheticData(8, 4);
  const std::vector<std::string> names(4, "f");
  std::mt19937 rng(11);
  for (const char* variant : kPaperVariants) {
    ModelConfig exact_config = PaperVariant(variant);
    exact_config.init.noise = 0.2;
    Model exact = InitialModel(exact_config, data, names, 2);
    exact.hyper.beta = 20.0;
    ObjectiveTerms te;
    MfgpObjective(exact).Evaluate(ParameterLayout(exact).Pack(exact), nullptr, &te);
    Inputs queries = TrainingInputs(exact);
    for (MatrixXd& q : queries)
      q = MatrixXd(q.topRows(6)) + mfgp::testing::RandomMatrix(6, static_cast<int>(q.cols()), rng, 0.2);
    JitterLog jitter;
    const Posterior pe = MappingPosterior(exact, &jitter).At(queries);
    for (Approximation type : kSparse) {
      Model sparse = exact;
      sparse.config.approximation.type = type;
      sparse.config.approximation.inducing = data.num_points();
      sparse.config.approximation.learn_inducing = false;
      sparse.inducing = TrainingInputs(exact);
      if (exact.config.dynamics.type == DynamicsType::kGpdm) sparse.dynamics_inducing = TransitionInputs(exact);
      ObjectiveTerms ts;
      MfgpObjective(sparse).Evaluate(ParameterLayout(sparse).Pack(sparse), nullptr, &ts);
      INFO(variant << " " << ApproximationName(type) << ": mapping " << ts.mapping << " vs " << te.mapping
                   << ", dynamics " << ts.dynamics << " vs " << te.dynamics);
      // Q = K_fu (K_uu + 1e-6 mean(diag) I)^-1 K_uf differs from K by the fixed inducing jitter only.
      CHECK(std::abs(ts.mapping - te.mapping) < 2e-3 * std::abs(te.mapping));
      CHECK(std::abs(ts.dynamics - te.dynamics) < 2e-3 * std::abs(te.dynamics) + 1e-9);
      const Posterior ps = MappingPosterior(sparse, &jitter).At(queries);
      CHECK((ps.mean - pe.mean).cwiseAbs().maxCoeff() < 1e-3);
      CHECK((ps.variance - pe.variance).cwiseAbs().maxCoeff() < 1e-3);
      // And a real approximation (6 of 32 points) is measurably different, so the check above can fail.
      Model coarse = exact;
      coarse.config.approximation = sparse.config.approximation;
      coarse.config.approximation.inducing = 6;
      InitialiseInducing(&coarse, 1);
      ObjectiveTerms tc;
      MfgpObjective(coarse).Evaluate(ParameterLayout(coarse).Pack(coarse), nullptr, &tc);
      CHECK(std::abs(tc.mapping - te.mapping) > 1e-2 * std::abs(te.mapping));
    }
  }
}

TEST_CASE("vfe is a lower bound on the exact marginal likelihood, dtc and fitc are not bounds", "[sparse]") {
  const TrainingData data = SyntheticData(8, 4);
  Model exact = InitialModel(PaperVariant("cdm-style"), data, std::vector<std::string>(4, "f"), 1);
  exact.hyper.beta = 30.0;
  ObjectiveTerms te;
  MfgpObjective(exact).Evaluate(ParameterLayout(exact).Pack(exact), nullptr, &te);
  for (int m : {3, 6, 12, 24}) {
    Model sparse = exact;
    sparse.config.approximation = SparseVariant("cdm-style", Approximation::kVfe, m).approximation;
    InitialiseInducing(&sparse, 1);
    ObjectiveTerms ts;
    MfgpObjective(sparse).Evaluate(ParameterLayout(sparse).Pack(sparse), nullptr, &ts);
    INFO("M = " << m << ": vfe " << ts.mapping << ", exact " << te.mapping);
    CHECK(ts.mapping >= te.mapping - 1e-6 * std::abs(te.mapping));  // -log bound >= -log likelihood [T09]
  }
}

TEST_CASE("sparse posterior: conditional likelihood gradients by central differences", "[grad][sparse][posterior]") {
  std::mt19937 rng(23);
  const TrainingData data = SyntheticData(8, 4);
  for (const char* variant : {"cdm-style", "gpdm-style"}) {
    for (Approximation type : kSparse) {
      TrainOptions options;
      options.max_iterations = 15;
      const Model m = Train(SparseVariant(variant, type, 8), data, std::vector<std::string>(4, "f"), options, {}).model;
      JitterLog jitter;
      MappingPosterior post(m, &jitter);
      CHECK(post.gp().sparse());
      CHECK(post.gp().size() == 8);
      std::vector<VectorXd> style(m.config.factors.size());
      for (std::size_t f = 0; f + 1 < style.size(); ++f) style[f] = m.factors[f].latent.row(0).transpose();
      const MatrixXd content0 = mfgp::testing::RandomMatrix(3, m.ContentDim(), rng, 0.7);
      post.Condition(FrameInputs(m, style, content0), mfgp::testing::RandomMatrix(3, 4, rng), &jitter);
      const MatrixXd y = mfgp::testing::RandomMatrix(4, 4, rng);
      const MatrixXd content = mfgp::testing::RandomMatrix(4, m.ContentDim(), rng, 0.7);
      const int cf = m.content_factor();
      for (bool independent : {false, true}) {
        Inputs d;
        const Inputs x = FrameInputs(m, style, content);
        if (independent) {
          post.IndependentFramesNll(x, &y, &d, &jitter);
        } else {
          post.FramesNll(x, &y, &d, &jitter);
        }
        const Eigen::Map<const Eigen::VectorXd> flat(content.data(), content.size());
        const MatrixXd& dc = d[static_cast<std::size_t>(cf)];
        const auto r = CheckGradient(
            [&](const Eigen::VectorXd& v) {
              const Inputs xi = FrameInputs(m, style, Eigen::Map<const MatrixXd>(v.data(), 4, m.ContentDim()));
              return independent ? post.IndependentFramesNll(xi, &y, nullptr, &jitter)
                                 : post.FramesNll(xi, &y, nullptr, &jitter);
            },
            flat, Eigen::Map<const Eigen::VectorXd>(dc.data(), dc.size()), 1e-5);
        INFO(variant << " " << ApproximationName(type) << (independent ? " independent" : " joint") << "\n"
                     << r.report);
        CHECK(r.max_relative_error < 1e-5);
      }
      if (m.config.dynamics.type == DynamicsType::kGpdm) {
        DynamicsPosterior dyn(m, &jitter);
        CHECK(dyn.gp().sparse());
        const MatrixXd traj = mfgp::testing::RandomMatrix(5, m.ContentDim(), rng, 0.7);
        MatrixXd dx;
        dyn.TrajectoryNll(traj, &dx, &jitter);
        const auto r = CheckGradient(
            [&](const Eigen::VectorXd& v) {
              return dyn.TrajectoryNll(Eigen::Map<const MatrixXd>(v.data(), 5, m.ContentDim()), nullptr, &jitter);
            },
            Eigen::Map<const Eigen::VectorXd>(traj.data(), traj.size()),
            Eigen::Map<const Eigen::VectorXd>(dx.data(), dx.size()), 1e-5);
        INFO("dynamics " << ApproximationName(type) << "\n" << r.report);
        CHECK(r.max_relative_error < 1e-5);
      }
    }
  }
}

TEST_CASE("k-means centres: separated clusters are found, the even subset spans the rows", "[sparse]") {
  std::mt19937 rng(3);
  MatrixXd x(60, 2);
  for (int i = 0; i < 60; ++i) {
    const double cx = (i % 3) * 10.0;
    x.row(i) << cx + 0.1 * std::normal_distribution<double>()(rng), -cx + 0.1 * std::normal_distribution<double>()(rng);
  }
  MatrixXd c = KMeansCentres(x, 3);
  std::vector<double> xs = {c(0, 0), c(1, 0), c(2, 0)};
  std::sort(xs.begin(), xs.end());
  CHECK(xs[0] == Approx(0.0).margin(0.1));
  CHECK(xs[1] == Approx(10.0).margin(0.1));
  CHECK(xs[2] == Approx(20.0).margin(0.1));
  const MatrixXd s = EvenSubset(x, 4);
  CHECK(s.row(0) == x.row(0));
  CHECK(s.row(3) == x.row(59));
}

TEST_CASE("sparse model JSON: round trip, inducing inputs saved, strict loader", "[sparse][io][model]") {
  const TrainingData data = SyntheticData(8, 4);
  TrainOptions options;
  options.max_iterations = 10;
  for (const char* variant : {"bgpdm-style", "cdm-style"}) {
    Model m = Train(SparseVariant(variant, Approximation::kFitc, 9), data, {"f0", "f1", "f2", "f3"}, options, {}).model;
    const std::string text = io::FormatModel(m);
    const Model back = io::ModelFromJson(nlohmann::ordered_json::parse(text), "m.json");
    CHECK(io::FormatModel(back) == text);
    CHECK(back.config.approximation.type == Approximation::kFitc);
    REQUIRE(back.inducing.size() == m.inducing.size());
    for (std::size_t f = 0; f < m.inducing.size(); ++f) CHECK(back.inducing[f] == m.inducing[f]);
    CHECK(back.dynamics_inducing == m.dynamics_inducing);
    const Inputs q = TrainingInputs(m);
    CHECK((PredictAt(m, q).mean - PredictAt(back, q).mean).cwiseAbs().maxCoeff() <= 1e-12);
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
    j.erase("inducing");
    testing::ExpectModelError(j, "inducing", "needs its inducing inputs");
    j = nlohmann::ordered_json::parse(text);
    j["inducing"]["mapping"]["content"].erase(0);
    testing::ExpectModelError(j, "inducing.mapping.content", "expected 9 rows, found 8");
  }
}

TEST_CASE("approximation keys: parsed, written back, bad values named", "[sparse][io][config]") {
  const std::string base = R"({"name": "x", "factors": [
      {"name": "subject", "tie": "subject", "kernel": "linear", "dim": 3},
      {"name": "content", "tie": "frame", "kernel": "rbf", "dim": 2}], "dynamics": {"type": "cdm"},
      "approximation": {"type": "vfe", "inducing": 50, "init": "subset"}})";
  const io::ConfigFile c = io::ParseConfig(base, "c.json");
  CHECK(c.model.approximation.type == Approximation::kVfe);
  CHECK(c.model.approximation.inducing == 50);
  CHECK(c.model.approximation.init == InducingInit::kSubset);
  CHECK(c.model.approximation.learn_inducing);
  const auto dumped = io::ModelConfigToJson(c.model);
  CHECK(dumped.at("approximation").at("type") == "vfe");
  CHECK(io::ModelConfigFromJson(nlohmann::json::parse(dumped.dump()), "").approximation.inducing == 50);
  auto expect = [&](const std::string& from, const std::string& to, const std::string& path, const std::string& msg) {
    testing::ExpectConfigError(base, from, to, path, msg);
  };
  expect("\"type\": \"vfe\"", "\"type\": \"pitc\"", "approximation.type", "expected \"exact\"");
  expect("\"inducing\": 50", "\"inducing\": -1", "approximation.inducing", "must be 0..100000");
  expect("\"inducing\": 50", "\"inducing\": 0", "approximation.inducing", "at least 1");
  expect("\"init\": \"subset\"", "\"init\": \"random\"", "approximation.init", "expected \"kmeans\" or \"subset\"");
  expect("\"init\": \"subset\"", "\"colour\": 1", "approximation.colour", "unknown key");
  // More inducing points than training frames is named when the model is built.
  ModelConfig big = SparseVariant("cdm-style", Approximation::kVfe, 1000);
  try {
    InitialModel(big, SyntheticData(8, 4), std::vector<std::string>(4, "f"), 1);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.context() == "approximation.inducing");
    CHECK_THAT(e.message(), Catch::Matchers::Contains("1000 inducing points for 32 training frames"));
  }
}

TEST_CASE("sparse objective stays smooth when K_uu is ill-conditioned (many inducing points, small noise)",
          "[sparse][grad]") {
  // 120 dynamics inducing points in a 3-D content space and beta = 1e3: an unwhitened
  // A = K_uu + beta K_uf K_fu lost the objective to rounding here (noise 1e2 on 3e5 at N = 4254).
  const TrainingData data = SyntheticData(40, 6);
  for (const char* variant : {"bgpdm-style", "cdm-style"}) {
    for (Approximation type : kSparse) {
      Model m = InitialModel(SparseVariant(variant, type, 120), data, std::vector<std::string>(6, "f"), 1);
      m.hyper.beta = 1e3;
      m.hyper.alpha[3] = 1e3;
      const MfgpObjective objective(m);
      const Eigen::VectorXd p = objective.layout().Pack(m);
      Eigen::VectorXd g;
      const double f0 = objective.Evaluate(p, &g, nullptr);
      for (double t : {1e-7, 1e-5}) {
        const double df = objective.Evaluate(p - (t / g.norm()) * g, nullptr, nullptr) - f0;
        INFO(variant << " " << ApproximationName(type) << ": step " << t << ", f0 " << f0 << ", change " << df
                     << ", linear prediction " << -t * g.norm());
        CHECK(df == Approx(-t * g.norm()).epsilon(0.02));
      }
    }
  }
}

// Diagnosis on a real model file (hidden: MFGP_DIAGNOSE_MODEL=path test_model "[.diagnose]"): the
// objective along the negative gradient and central differences on 40 random coordinates.
TEST_CASE("diagnose a trained model's objective and gradient", "[.diagnose]") {
  const char* path = std::getenv("MFGP_DIAGNOSE_MODEL");
  REQUIRE(path != nullptr);
  const Model m = io::LoadModel(path);
  const MfgpObjective objective(m);
  const Eigen::VectorXd p = objective.layout().Pack(m);
  Eigen::VectorXd g;
  const double f0 = objective.Evaluate(p, &g, nullptr);
  std::printf("f = %.10e, |g| = %.3e, %d parameters\n", f0, g.norm(), static_cast<int>(p.size()));
  for (double t : {1e-8, 1e-6, 1e-4, 1e-2}) {
    const Eigen::VectorXd q = p - (t / g.norm()) * g;
    std::printf("step %.0e: f - f0 = %.6e (linear prediction %.6e)\n", t, objective.Evaluate(q, nullptr, nullptr) - f0,
                -t * g.norm());
  }
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(p.size()) - 1);
  for (int k = 0; k < 40; ++k) {
    const int i = pick(rng);
    const double h = 1e-5 * std::max(1.0, std::abs(p[i]));
    Eigen::VectorXd a = p, b = p;
    a[i] += h;
    b[i] -= h;
    const double num = (objective.Evaluate(a, nullptr, nullptr) - objective.Evaluate(b, nullptr, nullptr)) / (2 * h);
    std::printf("%-20s analytic %+.6e numeric %+.6e\n", objective.layout().SliceAt(i).name.c_str(), g[i], num);
  }
}
