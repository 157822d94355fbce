// Small synthetic training sets for model tests (no CMU data): clips with subject and gait labels
// whose features are smooth periodic functions of time, so every model variant has something to fit.
#pragma once

#include <cmath>
#include <random>

#include "model/config.h"
#include "model/data.h"
#include "model/train.h"

namespace mfgp::testing {

// clips: (subject, gait, frames); D outputs. Each output is a style-dependent mix of sin/cos of a
// phase that advances at a gait-dependent rate, plus noise.
inline model::TrainingData SyntheticData(int frames_per_clip = 10, int dims = 5, unsigned seed = 3,
                                         double noise = 0.05) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const char* subjects[] = {"a", "a", "b", "b"};
  const char* gaits[] = {"walk", "run", "walk", "stride"};
  std::vector<model::ClipFeatures> clips;
  for (int c = 0; c < 4; ++c) {
    model::ClipFeatures cf;
    cf.name = std::string("clip") + std::to_string(c);
    cf.labels = {{"subject", subjects[c]}, {"gait", gaits[c]}};
    cf.features.resize(frames_per_clip, dims);
    const double rate = gaits[c][0] == 'r' ? 0.5 : 0.3;
    const double amp = subjects[c][0] == 'a' ? 1.0 : 1.5;
    for (int t = 0; t < frames_per_clip; ++t) {
      const double th = 0.4 * c + rate * t;
      for (int d = 0; d < dims; ++d) {
        cf.features(t, d) = amp * std::sin(th + 0.7 * d) + 0.3 * d * std::cos(2 * th) + noise * n(rng);
      }
    }
    clips.push_back(cf);
  }
  return model::BuildTrainingData(clips, 0.05);
}

// The five paper variants' structure (as in configs/*.json), in code for tests that must not
// depend on the files. The GPDM hyperparameters are learned here (fixed in the configs) so that
// their gradients are exercised too.
inline model::ModelConfig PaperVariant(const std::string& name) {
  model::ModelConfig c;
  c.name = name;
  const bool style = name.find("style") != std::string::npos;
  const bool cdm = name.rfind("cdm", 0) == 0;
  if (style) {
    c.factors.push_back({"subject", model::Tie::Label("subject"), model::KernelType::kLinear, 3, 1.0, true});
    c.factors.push_back({"gait", model::Tie::Label("gait"), model::KernelType::kLinear, 3, 1.0, true});
  }
  c.factors.push_back({"content", model::Tie::Frame(), model::KernelType::kRbf, cdm ? 2 : 3, 1.0, !cdm ? false : true});
  if (cdm) {
    c.dynamics.type = model::DynamicsType::kCdm;
  } else {
    c.dynamics.type = model::DynamicsType::kGpdm;
    c.dynamics.weight_d_over_q = name.rfind("bgpdm", 0) == 0;
    c.dynamics.learn_alpha = true;
  }
  return c;
}

// `c` with a per-clip RBF factor "trial" (tie "clip", 2-D) before the content, as in
// configs/cdm-style-sparse.json.
inline model::ModelConfig WithTrialFactor(model::ModelConfig c) {
  const auto content = c.factors.begin() + c.ContentFactor();
  c.factors.insert(content, {"trial", model::Tie::Clip(), model::KernelType::kRbf, 2, 1.0, true});
  return c;
}

// The five variants' names, in the order of the paper's Table 1.
inline constexpr const char* kPaperVariants[] = {"gpdm", "gpdm-style", "bgpdm", "bgpdm-style", "cdm-style"};

// A paper variant briefly trained on SyntheticData(frames, dims).
inline model::Model TrainedVariant(const std::string& name, int frames, int dims, int iterations) {
  model::TrainOptions options;
  options.max_iterations = iterations;
  return model::Train(PaperVariant(name), SyntheticData(frames, dims),
                      std::vector<std::string>(static_cast<std::size_t>(dims), "f"), options, {})
      .model;
}

}  // namespace mfgp::testing
