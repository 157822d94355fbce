#include <catch2/catch.hpp>

#include "model/init.h"
#include "model/objective.h"
#include "support/fd_check.h"
#include "support/objective_fd.h"
#include "support/synthetic.h"

using namespace mfgp::model;
using mfgp::testing::CheckGradient;
using mfgp::testing::PaperVariant;
using mfgp::testing::SyntheticData;

using mfgp::testing::kPaperVariants;

TEST_CASE("whole objective: analytic gradient matches central differences for all five variants", "[grad][objective]") {
  const TrainingData data = SyntheticData(8, 4);
  const std::vector<std::string> names(4, "f");
  for (const char* variant : kPaperVariants) {
    ModelConfig config = PaperVariant(variant);
    config.init.noise = 0.3;  // random points away from the symmetric start
    for (unsigned seed = 1; seed <= 3; ++seed) {
      Model model = InitialModel(config, data, names, seed);
      model.hyper.beta = 5.0 + seed;
      model.hyper.w = VectorXd::LinSpaced(4, 0.8, 1.3);
      const MfgpObjective objective(model);
      const Eigen::VectorXd p = objective.layout().Pack(model);
      const auto r = mfgp::testing::CheckObjectiveGradient(objective, p);
      INFO(variant << " seed " << seed << " (" << p.size() << " parameters)\n" << r.report);
      CHECK(r.max_relative_error < 1e-5);
    }
  }
}

TEST_CASE("whole objective: a per-clip RBF factor (tie \"clip\") in the product matches central differences",
          "[grad][objective]") {
  const TrainingData data = SyntheticData(8, 4);
  for (const char* variant : {"cdm-style", "bgpdm-style"}) {
    ModelConfig config = mfgp::testing::WithTrialFactor(PaperVariant(variant));
    config.init.noise = 0.3;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      Model model = InitialModel(config, data, std::vector<std::string>(4, "f"), seed);
      REQUIRE(model.factors[2].values.size() == data.clips.size());
      model.hyper.beta = 5.0 + seed;
      model.hyper.gamma[2] = 0.5 + 0.3 * seed;
      const MfgpObjective objective(model);
      const Eigen::VectorXd p = objective.layout().Pack(model);
      const auto r = mfgp::testing::CheckObjectiveGradient(objective, p);
      INFO(variant << " seed " << seed << "\n" << r.report);
      CHECK(r.max_relative_error < 1e-5);
    }
  }
}

TEST_CASE(
    "whole objective: the CDM with \"phase\": \"period\" (phases held as (T - 1) dtheta) matches central differences",
    "[grad][objective]") {
  const TrainingData data = SyntheticData(8, 4);
  ModelConfig config = PaperVariant("cdm-style");
  config.dynamics.phase = PhaseMethod::kPeriod;
  config.init.noise = 0.3;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Model model = InitialModel(config, data, std::vector<std::string>(4, "f"), seed);
    model.hyper.beta = 5.0 + seed;
    const MfgpObjective objective(model);
    const Eigen::VectorXd p = objective.layout().Pack(model);
    // The phase slice holds theta0 and (T - 1) dtheta; unpacking gives dtheta back.
    const int phase = objective.layout().Offset("phase");
    REQUIRE(phase >= 0);
    CHECK(p[phase + 1] == Approx(model.phases[0].dtheta * (data.clips[0].length - 1)));
    Model back = model;
    objective.layout().Unpack(p, &back);
    CHECK(back.phases[0].dtheta == Approx(model.phases[0].dtheta).epsilon(1e-14));
    const auto r = mfgp::testing::CheckObjectiveGradient(objective, p);
    INFO("seed " << seed << "\n" << r.report);
    CHECK(r.max_relative_error < 1e-5);
  }
}

TEST_CASE("priors: (beta gamma)^-1 adds log beta + log gamma, nothing for fixed ones", "[objective][prior]") {
  const TrainingData data = SyntheticData(8, 4);
  ModelConfig config = PaperVariant("cdm-style");
  Model model = InitialModel(config, data, std::vector<std::string>(4, "f"), 1);
  model.hyper.beta = 7.0;
  model.hyper.gamma.back() = 2.0;
  ObjectiveTerms t;
  MfgpObjective(model).Evaluate(ParameterLayout(model).Pack(model), nullptr, &t);
  CHECK(t.prior == Approx(std::log(7.0) + std::log(2.0)));
  config.learn_beta = false;
  config.factors.back().learn_gamma = false;
  Model fixed = InitialModel(config, data, std::vector<std::string>(4, "f"), 1);
  MfgpObjective(fixed).Evaluate(ParameterLayout(fixed).Pack(fixed), nullptr, &t);
  CHECK(t.prior == 0.0);
  CHECK(ParameterLayout(fixed).Offset("log_beta") == -1);
}

TEST_CASE("B-GPDM weights the dynamics by D/d", "[objective]") {
  const TrainingData data = SyntheticData(8, 6);
  Model g = InitialModel(PaperVariant("gpdm"), data, std::vector<std::string>(6, "f"), 1);
  Model b = InitialModel(PaperVariant("bgpdm"), data, std::vector<std::string>(6, "f"), 1);
  CHECK(g.DynamicsWeight() == 1.0);
  CHECK(b.DynamicsWeight() == Approx(6.0 / 3.0));
  ObjectiveTerms tg, tb;
  MfgpObjective(g).Evaluate(ParameterLayout(g).Pack(g), nullptr, &tg);
  MfgpObjective(b).Evaluate(ParameterLayout(b).Pack(b), nullptr, &tb);
  CHECK(tb.dynamics == Approx(2.0 * tg.dynamics));
  CHECK(tb.mapping == Approx(tg.mapping));
}

TEST_CASE("scale priors: log-normal w_d and gamma add their terms, and the gradient matches central differences",
          "[grad][objective][prior]") {
  const TrainingData data = SyntheticData(8, 4);
  const std::vector<std::string> names(4, "f");
  // Every variant with both priors; the GPDM family with its content gamma learned, so that the
  // gamma prior is exercised there too.
  for (const char* variant : kPaperVariants) {
    ModelConfig config = PaperVariant(variant);
    config.init.noise = 0.3;
    config.priors.w_log_sd = 0.7;
    config.priors.gamma_log_sd = 0.5;
    config.factors.back().learn_gamma = true;
    config.factors.back().gamma = 1.5;  // the prior's centre, log 1.5
    for (unsigned seed = 1; seed <= 3; ++seed) {
      Model model = InitialModel(config, data, names, seed);
      model.hyper.beta = 5.0 + seed;
      model.hyper.gamma.back() = 0.4 + 0.7 * seed;
      model.hyper.w = VectorXd::LinSpaced(4, 0.5 + 0.1 * seed, 2.0);
      const MfgpObjective objective(model);
      const Eigen::VectorXd p = objective.layout().Pack(model);
      const auto r = mfgp::testing::CheckObjectiveGradient(objective, p);
      INFO(variant << " seed " << seed << "\n" << r.report);
      CHECK(r.max_relative_error < 1e-5);
    }
  }
  // The prior term itself: log beta + log gamma + (log gamma - log 1.5)^2 / (2 0.5^2) + sum (log w)^2 / (2 0.7^2).
  ModelConfig config = PaperVariant("cdm-style");
  config.priors.w_log_sd = 0.7;
  config.priors.gamma_log_sd = 0.5;
  config.factors.back().gamma = 1.5;
  Model model = InitialModel(config, data, names, 1);
  model.hyper.beta = 7.0;
  model.hyper.gamma.back() = 2.0;
  model.hyper.w = VectorXd::LinSpaced(4, 0.5, 2.0);
  ObjectiveTerms t;
  MfgpObjective(model).Evaluate(ParameterLayout(model).Pack(model), nullptr, &t);
  const double u = std::log(2.0) - std::log(1.5);
  const double w_term = model.hyper.w.array().log().square().sum() / (2 * 0.49);
  CHECK(t.prior == Approx(std::log(7.0) + std::log(2.0) + u * u / (2 * 0.25) + w_term));
}
