// Shared fixtures of the synthesis tests (tests/synth): small trained models and requests.
#pragma once

#include <cmath>
#include <string>

#include "core/constants.h"
#include "mocap/features.h"
#include "model/train.h"
#include "support/synthetic.h"
#include "synth/synthesis.h"

namespace mfgp::testing {

// Synthetic clips with 89 outputs (so the velocity columns exist) and a short fit.
inline model::Model SynthesisModel(const std::string& variant, int dims = mocap::kNumFeatures) {
  return mfgp::testing::TrainedVariant(variant, 12, dims, 30);
}

inline synth::SynthesisRequest Learned(const std::string& subject, const std::string& gait, int frames) {
  synth::SynthesisRequest r;
  r.styles["subject"] = {synth::StyleChoice::Kind::kLearned, subject, "", 0, 0};
  r.styles["gait"] = {synth::StyleChoice::Kind::kLearned, gait, "", 0, 0};
  r.frames = frames;
  return r;
}

inline double Angle(const Eigen::MatrixXd& content, int row) { return std::atan2(content(row, 1), content(row, 0)); }

inline double AngleDifference(double a, double b) { return std::remainder(a - b, 2 * kPi); }

}  // namespace mfgp::testing

namespace mfgp::testing {

// A GPDM briefly trained on the features of CMU 02_01 (walk), at 30 Hz.
inline model::Model RealWalkModel(const mocap::Skeleton& s, const mocap::Motion& walk) {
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

}  // namespace mfgp::testing
