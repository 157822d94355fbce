#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "core/error.h"
#include "eval/extrapolate.h"
#include "eval/inference.h"
#include "model/dynamics.h"
#include "model/gplvm.h"
#include "model/train.h"
#include "support/fd_check.h"
#include "support/synthetic.h"

using namespace mfgp;
using namespace mfgp::eval;
using namespace mfgp::model;
using mfgp::testing::CheckGradient;
using mfgp::testing::PaperVariant;
using mfgp::testing::SyntheticData;

namespace {

using mfgp::testing::kPaperVariants;

Model Trained(const std::string& variant, int frames = 10, int iterations = 40) {
  return mfgp::testing::TrainedVariant(variant, frames, 4, iterations);
}

// A state away from the starts: perturbed.
InferredClip Perturbed(const InferenceObjective& o, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 0.05);
  VectorXd p = o.Pack(o.Starts()[seed % o.Starts().size()]);
  for (Eigen::Index i = 0; i < p.size(); ++i) p[i] += n(rng);
  return o.Unpack(p);
}

}  // namespace

TEST_CASE("inference objective = augmented training objective minus the training part", "[inference]") {
  const MatrixXd y_new = SyntheticData(12, 4, 9).y.middleRows(24, 6);  // 6 frames of another draw
  for (const char* variant : kPaperVariants) {
    const Model m = Trained(variant);
    const InferenceObjective o(m, y_new, {});
    const InferredClip s = Perturbed(o, 3);
    const double conditional = o.Evaluate(o.Pack(s), nullptr);
    // The same number from the training code on the augmented set.
    std::vector<MatrixXd> train = TrainingInputs(m), aug(train.size());
    std::vector<KernelType> kernels;
    const int cf = m.config.ContentFactor();
    for (std::size_t f = 0; f < train.size(); ++f) {
      kernels.push_back(m.config.factors[f].kernel);
      const MatrixXd fresh = static_cast<int>(f) == cf ? s.content : MatrixXd(s.factor_vectors[f].transpose().replicate(6, 1));
      aug[f].resize(train[f].rows() + 6, train[f].cols());
      aug[f] << train[f], fresh;
    }
    MatrixXd y_aug(m.data.y.rows() + 6, 4);
    y_aug << m.data.y, y_new;
    MappingTerm term;
    double expected = term.Evaluate(y_aug, aug, kernels, m.hyper.gamma, m.hyper.beta, m.hyper.w, nullptr, nullptr) -
                      term.Evaluate(m.data.y, train, kernels, m.hyper.gamma, m.hyper.beta, m.hyper.w, nullptr, nullptr);
    if (m.config.dynamics.type == DynamicsType::kGpdm) {
      std::vector<ClipRows> clips = m.data.clips;
      clips.push_back({"new", {}, m.data.num_points(), 6});
      GpdmTerm g;
      expected += m.DynamicsWeight() * (g.Evaluate(aug[static_cast<std::size_t>(cf)], clips, m.hyper.alpha, nullptr, nullptr, nullptr) -
                                        g.Evaluate(train[static_cast<std::size_t>(cf)], m.data.clips, m.hyper.alpha, nullptr, nullptr, nullptr));
    }
    INFO(variant);
    CHECK(conditional == Approx(expected).epsilon(1e-8));
    // Gradients: the training code's gradient wrt the new rows of the augmented set.
    MappingGradient mg;
    term.Evaluate(y_aug, aug, kernels, m.hyper.gamma, m.hyper.beta, m.hyper.w, &mg, nullptr);
    const int n = m.data.num_points();
    MatrixXd d_content = mg.d_points[static_cast<std::size_t>(cf)].bottomRows(6);
    if (m.config.dynamics.type == DynamicsType::kGpdm) {
      std::vector<ClipRows> clips = m.data.clips;
      clips.push_back({"new", {}, n, 6});
      GpdmTerm g;
      MatrixXd dx;
      double dla[4];
      g.Evaluate(aug[static_cast<std::size_t>(cf)], clips, m.hyper.alpha, &dx, dla, nullptr);
      d_content += m.DynamicsWeight() * dx.bottomRows(6);
    }
    VectorXd expected_grad(o.NumParameters());
    int off = 0;
    for (std::size_t f = 0; f < train.size(); ++f) {
      if (static_cast<int>(f) == cf) continue;
      expected_grad.segment(off, m.config.factors[f].dim) = mg.d_points[f].bottomRows(6).colwise().sum().transpose();
      off += m.config.factors[f].dim;
    }
    if (m.config.dynamics.type == DynamicsType::kCdm) {
      CircleBackprop({s.theta0}, {s.dtheta}, {{"new", {}, 0, 6}}, d_content, expected_grad.data() + off);
    } else {
      for (int t = 0; t < 6; ++t) expected_grad.segment(off + t * d_content.cols(), d_content.cols()) = d_content.row(t).transpose();
    }
    VectorXd grad;
    o.Evaluate(o.Pack(s), &grad);
    const double scale = std::max(1.0, expected_grad.cwiseAbs().maxCoeff());
    CHECK((grad - expected_grad).cwiseAbs().maxCoeff() / scale < 1e-7);
  }
}

TEST_CASE("inference gradient matches central differences (all variants, fixed and free style)", "[grad][inference]") {
  const MatrixXd y_new = SyntheticData(12, 4, 9).y.middleRows(24, 6);
  for (const char* variant : kPaperVariants) {
    const Model m = Trained(variant);
    for (bool fix : {false, true}) {
      InferenceOptions options;
      if (fix && m.config.factors.size() > 1) options.fixed["subject"] = "a";
      const InferenceObjective o(m, y_new, options);
      for (unsigned seed = 1; seed <= 3; ++seed) {
        const VectorXd p = o.Pack(Perturbed(o, seed));
        VectorXd g;
        o.Evaluate(p, &g);
        const auto r = CheckGradient([&](const VectorXd& x) { return o.Evaluate(x, nullptr); }, p, g, 1e-4);
        // The GPDM conditional S_X = C_X - B_X^T K_X^-1 B_X cancels to ~1/a4: its values carry
        // roundoff far above machine precision, so here the FD bound is 5e-4 (the exact check is
        // the identity with the training gradient below).
        INFO(variant << (fix ? " (subject fixed)" : "") << " seed " << seed << "\n" << r.report);
        CHECK(r.max_relative_error < 5e-4);
      }
    }
  }
}

TEST_CASE("inference errors: wrong feature layout, unknown fixed label", "[inference][bad]") {
  const Model m = Trained("cdm-style", 10, 5);
  CHECK_THROWS_WITH(InferenceObjective(m, MatrixXd::Zero(5, 7), {}),
                    Catch::Matchers::Contains("7 feature dimensions, the model 4"));
  InferenceOptions options;
  options.fixed["subject"] = "zz";
  CHECK_THROWS_WITH(InferenceObjective(m, MatrixXd::Zero(5, 4), options),
                    Catch::Matchers::Contains("no learned value 'zz' (learned: a, b)"));
  options.fixed = {{"mood", "x"}};
  CHECK_THROWS_WITH(InferenceObjective(m, MatrixXd::Zero(5, 4), options), Catch::Matchers::Contains("'mood'"));
}

TEST_CASE("inference recovers the generating process: held-out continuation near the truth", "[inference][recovery]") {
  // Training clips of the periodic process of synthetic.h, and a new clip of it that training never
  // saw: subject b walking (the style of clip 2) at another phase. 10 frames given, 10 predicted.
  const TrainingData data = SyntheticData(30, 5, 3, 0.02);
  TrainOptions options;
  options.max_iterations = 2000;
  const Model m = Train(PaperVariant("cdm-style"), data, std::vector<std::string>(5, "f"), options, {}).model;
  MatrixXd raw(20, 5);
  for (int t = 0; t < 20; ++t) {
    const double th = 1.9 + 0.3 * t;  // synthetic.h: walk rate 0.3, subject b amplitude 1.5
    for (int d = 0; d < 5; ++d) raw(t, d) = 1.5 * std::sin(th + 0.7 * d) + 0.3 * d * std::cos(2 * th);
  }
  const MatrixXd clip = m.data.normalisation.Apply(raw);
  const InferredClip inferred = InferClip(m, clip.topRows(10), {});
  const Extrapolation e = Extrapolate(m, inferred, 10, 10);
  const double rms = std::sqrt((e.mean - clip.bottomRows(10)).squaredNorm() / 50.0);
  const double mean_rms = std::sqrt(clip.bottomRows(10).squaredNorm() / 50.0);
  INFO("RMS " << rms << " (predicting the mean: " << mean_rms << ")");
  CHECK(rms < 0.2 * mean_rms);
  CHECK(e.variance.allFinite());
  CHECK((e.variance.array() >= 0).all());
}

TEST_CASE("joint-dynamics extrapolation: gradient, and it lowers the dynamics objective", "[grad][inference]") {
  for (const char* variant : {"gpdm-style", "bgpdm"}) {
    const Model m = Trained(variant, 12, 60);
    const MatrixXd y_new = SyntheticData(12, 4, 9).y.middleRows(24, 6);
    InferenceOptions options;
    options.max_iterations = 50;
    const InferredClip inferred = InferClip(m, y_new, options);
    const Extrapolation mean = Extrapolate(m, inferred, 6, 5, false);
    const Extrapolation joint = Extrapolate(m, inferred, 6, 5, true);
    const FutureDynamicsObjective o(m, inferred.content, 5);
    auto value = [&](const MatrixXd& future) {
      VectorXd p(future.size());
      for (Eigen::Index t = 0; t < future.rows(); ++t) p.segment(t * future.cols(), future.cols()) = future.row(t).transpose();
      double c;
      o.Evaluate(p.data(), &c, nullptr);
      return c;
    };
    INFO(variant);
    CHECK(value(joint.content) <= value(mean.content) + 1e-9);
    CHECK(joint.mean.allFinite());
    VectorXd p(mean.content.size());
    for (Eigen::Index t = 0; t < 5; ++t) p.segment(t * mean.content.cols(), mean.content.cols()) = mean.content.row(t).transpose();
    p.array() += 0.05;
    VectorXd g(p.size());
    double c;
    o.Evaluate(p.data(), &c, g.data());
    const auto r = CheckGradient([&](const VectorXd& x) { double v; o.Evaluate(x.data(), &v, nullptr); return v; }, p, g, 1e-4);
    INFO(r.report);
    CHECK(r.max_relative_error < 5e-4);
  }
}
