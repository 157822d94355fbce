#include <catch2/catch.hpp>
#include <cmath>
#include <random>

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
    InferenceOptions joint;
    joint.likelihood = FramesLikelihood::kJoint;  // the identity holds for the joint conditional
    const InferenceObjective o(m, y_new, joint);
    const InferredClip s = Perturbed(o, 3);
    const double conditional = o.Evaluate(o.Pack(s), nullptr);
    // The same number from the training code on the augmented set.
    std::vector<MatrixXd> train = TrainingInputs(m), aug(train.size());
    std::vector<KernelType> kernels;
    const int cf = m.config.ContentFactor();
    for (std::size_t f = 0; f < train.size(); ++f) {
      kernels.push_back(m.config.factors[f].kernel);
      const MatrixXd fresh =
          static_cast<int>(f) == cf ? s.content : MatrixXd(s.factor_vectors[f].transpose().replicate(6, 1));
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
      expected +=
          m.DynamicsWeight() *
          (g.Evaluate(aug[static_cast<std::size_t>(cf)], clips, m.hyper.alpha, nullptr, nullptr, nullptr) -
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
      for (int t = 0; t < 6; ++t)
        expected_grad.segment(off + t * d_content.cols(), d_content.cols()) = d_content.row(t).transpose();
    }
    VectorXd grad;
    o.Evaluate(o.Pack(s), &grad);
    const double scale = std::max(1.0, expected_grad.cwiseAbs().maxCoeff());
    CHECK((grad - expected_grad).cwiseAbs().maxCoeff() / scale < 1e-7);
  }
}

TEST_CASE("inference gradient matches central differences (all variants, fixed and free style, both likelihoods)",
          "[grad][inference]") {
  const MatrixXd y_new = SyntheticData(12, 4, 9).y.middleRows(24, 6);
  for (const char* variant : kPaperVariants) {
    const Model m = Trained(variant);
    for (int mode = 0; mode < 4; ++mode) {
      const bool fix = mode % 2 == 1;
      InferenceOptions options;
      options.likelihood = mode < 2 ? FramesLikelihood::kJoint : FramesLikelihood::kFrames;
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
        INFO(variant << (fix ? " (subject fixed)" : "") << " likelihood " << FramesLikelihoodName(*options.likelihood)
                     << " seed " << seed << "\n"
                     << r.report);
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
  const Extrapolation e = Extrapolate(m, inferred, clip.topRows(10), 10, {});
  const double rms = std::sqrt((e.poses.mean - clip.bottomRows(10)).squaredNorm() / 50.0);
  const double mean_rms = std::sqrt(clip.bottomRows(10).squaredNorm() / 50.0);
  INFO("RMS " << rms << " (predicting the mean: " << mean_rms << ")");
  CHECK(rms < 0.2 * mean_rms);
  CHECK(e.poses.variance.allFinite());
  CHECK((e.poses.variance.array() >= 0).all());
  CHECK(e.summary.conditioned == "training + given");
  CHECK(e.summary.content == "phase steps");
  CHECK(inferred.summary.starts == 4);
  CHECK(inferred.summary.iterations > 0);
  CHECK_THAT(inferred.summary.termination,
             Catch::Matchers::StartsWith("CONVERGENCE") || Catch::Matchers::StartsWith("NO_CONVERGENCE"));
}

TEST_CASE("a held-out style: conditioning on the given frames predicts the continuation better than training only",
          "[inference][condition]") {
  // Training: the synthetic process's subjects a (amplitude 1) and b (1.5). The new clip is a
  // subject the model never saw, amplitude 2.2 with its own harmonic mix: only its given frames
  // show how it moves.
  const TrainingData data = SyntheticData(30, 5, 3, 0.02);
  TrainOptions options;
  options.max_iterations = 2000;
  const Model m = Train(PaperVariant("cdm-style"), data, std::vector<std::string>(5, "f"), options, {}).model;
  MatrixXd raw(35, 5);
  for (int t = 0; t < 35; ++t) {
    const double th = 0.7 + 0.3 * t;  // walk rate
    for (int d = 0; d < 5; ++d)
      raw(t, d) = 2.2 * std::sin(th + 0.7 * d) + 0.6 * d * std::cos(2 * th) + 0.4 * std::sin(3 * th);
  }
  const MatrixXd clip = m.data.normalisation.Apply(raw);
  // 15 given frames: 4.5 rad of phase, 72% of a cycle; the rest of the cycle is new.
  const MatrixXd given = clip.topRows(15), truth = clip.bottomRows(20);
  const InferredClip inferred = InferClip(m, given, {});
  ExtrapolationOptions with_given, training_only;
  training_only.condition = Conditioning::kTraining;
  const Extrapolation a = Extrapolate(m, inferred, given, 20, with_given);
  const Extrapolation b = Extrapolate(m, inferred, given, 20, training_only);
  const double rms_given = std::sqrt((a.poses.mean - truth).squaredNorm() / 100.0);
  const double rms_training = std::sqrt((b.poses.mean - truth).squaredNorm() / 100.0);
  INFO("RMS conditioned on training + given " << rms_given << ", on training only " << rms_training);
  CHECK(rms_given < 0.5 * rms_training);
  CHECK(b.summary.conditioned == "training");
  // The content is the same; only the posterior differs.
  CHECK((a.content - b.content).norm() == 0.0);
}

TEST_CASE("future-content objectives: gradients, and the optimised trajectories lower them", "[grad][inference]") {
  for (const char* variant : {"gpdm-style", "bgpdm"}) {
    const Model m = Trained(variant, 12, 60);
    const MatrixXd y_new = SyntheticData(12, 4, 9).y.middleRows(24, 6);
    InferenceOptions options;
    options.max_iterations = 50;
    const InferredClip inferred = InferClip(m, y_new, options);
    ExtrapolationOptions mean_options, dynamics_options, joint_options;
    mean_options.future = FutureContent::kMean;
    dynamics_options.future = FutureContent::kDynamics;
    joint_options.future = FutureContent::kJoint;
    const Extrapolation mean = Extrapolate(m, inferred, y_new, 5, mean_options);
    const Extrapolation dynamics = Extrapolate(m, inferred, y_new, 5, dynamics_options);
    const Extrapolation joint = Extrapolate(m, inferred, y_new, 5, joint_options);
    CHECK(mean.summary.content == "mean");
    CHECK(dynamics.summary.content == "dynamics");
    CHECK(joint.summary.content == "joint");
    CHECK(dynamics.summary.iterations > 0);
    // The objectives as Extrapolate builds them (conditioned on training + given).
    JitterLog jitter;
    DynamicsPosterior dyn(m, &jitter);
    dyn.Condition(inferred.content, &jitter);
    MappingPosterior map(m, &jitter);
    map.Condition(FrameInputs(m, inferred.factor_vectors, inferred.content), y_new, &jitter);
    for (bool with_mapping : {false, true}) {
      const FutureContentObjective o(dyn, m.DynamicsWeight(), with_mapping ? &map : nullptr, m, inferred.factor_vectors,
                                     inferred.content.bottomRows(1), 5);
      INFO(variant << (with_mapping ? " joint" : " dynamics"));
      const MatrixXd& optimised = with_mapping ? joint.content : dynamics.content;
      CHECK(o.Evaluate(optimised, nullptr) <= o.Evaluate(mean.content, nullptr) + 1e-9);
      MatrixXd future = mean.content.array() + 0.05;
      MatrixXd d;
      o.Evaluate(future, &d);
      Eigen::VectorXd p(future.size()), g(future.size());
      for (Eigen::Index t = 0; t < 5; ++t) {
        p.segment(t * future.cols(), future.cols()) = future.row(t).transpose();
        g.segment(t * future.cols(), future.cols()) = d.row(t).transpose();
      }
      const auto r =
          CheckGradient([&](const VectorXd& x) { return o.Evaluate(o.Future(x.data()), nullptr); }, p, g, 1e-4);
      INFO(r.report);
      CHECK(r.max_relative_error < 5e-4);
    }
  }
}

TEST_CASE(
    "the default likelihood: the model config's inference.likelihood, else joint for the CDM and frames for the GPDM",
    "[inference]") {
  Model cdm = Trained("cdm-style", 10, 5);
  Model gpdm = Trained("gpdm-style", 10, 5);
  CHECK(DefaultFramesLikelihood(cdm) == FramesLikelihood::kJoint);
  CHECK(DefaultFramesLikelihood(gpdm) == FramesLikelihood::kFrames);
  cdm.config.inference_likelihood = LikelihoodChoice::kFrames;
  gpdm.config.inference_likelihood = LikelihoodChoice::kJoint;
  CHECK(DefaultFramesLikelihood(cdm) == FramesLikelihood::kFrames);
  CHECK(DefaultFramesLikelihood(gpdm) == FramesLikelihood::kJoint);
  // InferClip uses it when the options leave the likelihood unset.
  const MatrixXd given = cdm.data.y.topRows(5);
  CHECK(InferClip(cdm, given, InferenceOptions()).summary.likelihood == "frames");
}

TEST_CASE("inference and extrapolation options are validated, naming the field", "[inference][bad]") {
  const Model m = Trained("cdm-style", 10, 5);
  InferenceOptions i;
  i.max_iterations = 0;
  CHECK_THROWS_WITH(InferClip(m, MatrixXd::Zero(5, 4), i),
                    Catch::Matchers::Contains("InferenceOptions.max_iterations: must be >= 1"));
  i = InferenceOptions();
  i.starts = -1;
  CHECK_THROWS_WITH(InferClip(m, MatrixXd::Zero(5, 4), i), Catch::Matchers::Contains("InferenceOptions.starts"));
  ExtrapolationOptions e;
  e.max_iterations = 0;
  CHECK_THROWS_WITH(e.Validate(), Catch::Matchers::Contains("ExtrapolationOptions.max_iterations"));
  Conditioning c;
  CHECK(ParseConditioning("training", &c));
  CHECK(c == Conditioning::kTraining);
  CHECK_FALSE(ParseConditioning("both", &c));
  FutureContent f;
  CHECK(ParseFutureContent("joint", &f));
  CHECK(f == FutureContent::kJoint);
  CHECK_FALSE(ParseFutureContent("sampled", &f));
}
