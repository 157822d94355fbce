#include "synth/contacts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "mocap/features.h"
#include "mocap/kinematics.h"
#include "model/posterior.h"

namespace mfgp::synth {

std::vector<mocap::Motion> DecodeTrainingClips(const model::Model& model, const mocap::Skeleton& skeleton) {
  if (model.data.num_dims() != mocap::kNumFeatures)
    throw Error(ErrorKind::kModel, "", "decoding the training clips needs a model of the 89-D pose feature");
  std::vector<mocap::Motion> out;
  const double frame_time = model::ModelFrameTime(model);
  for (const model::ClipRows& clip : model.data.clips) {
    const Eigen::MatrixXd features = model.data.normalisation.Undo(model.data.y.middleRows(clip.start, clip.length));
    out.push_back(mocap::DecodeFeatures(skeleton, features, mocap::StartState{}, frame_time));
  }
  return out;
}

LearnedContacts LearnContacts(const model::Model& model, const mocap::Skeleton& skeleton, const Synthesis& synthesis,
                              const FootLockOptions& options) {
  if (model.data.num_dims() != mocap::kNumFeatures)
    throw Error(ErrorKind::kModel, "", "learned contacts need a model of the 89-D pose feature");
  LearnedContacts out;
  // 1. Labels of the training rows (row r of a clip is its frame r + 1).
  const int n = model.data.num_points();
  out.labels.resize(n, 2);
  const std::vector<mocap::Motion> decoded = DecodeTrainingClips(model, skeleton);
  for (std::size_t c = 0; c < decoded.size(); ++c) {
    const model::ClipRows& clip = model.data.clips[c];
    const LegContactMask down = DetectContacts(skeleton, decoded[c], options);
    for (int r = 0; r < clip.length; ++r)
      for (int leg = 0; leg < 2; ++leg)
        out.labels(clip.start + r, leg) = down[static_cast<std::size_t>(leg)][static_cast<std::size_t>(r + 1)] ? 1 : 0;
  }
  for (int leg = 0; leg < 2; ++leg) out.label_fraction[leg] = n > 0 ? out.labels.col(leg).mean() : 0.0;
  // 2. p(x*) = 1/2 + k(x*, X) (K + beta^-1 I)^-1 (c - 1/2), with the mapping's kernel and noise
  //    [WFH07 eq. 6] (sparse: through its inducing points, as in model::MappingPosterior).
  const auto covariance = std::make_shared<const model::ProductCovariance>(model);
  const Eigen::MatrixXd centred = out.labels.array() - 0.5;
  model::JitterLog jitter;
  const model::Approximation type = model.config.approximation.type;
  const model::GpPosterior gp =
      type == model::Approximation::kExact
          ? model::GpPosterior(covariance, 1.0 / model.hyper.beta, model::TrainingInputs(model), centred, &jitter)
          : model::GpPosterior(covariance, 1.0 / model.hyper.beta, model::TrainingInputs(model), centred,
                               model.inducing, type, &jitter);
  const int rows = static_cast<int>(synthesis.content.rows());
  const Eigen::MatrixXd p = (gp.Mean(RowInputs(model, synthesis, 0, rows)).array() + 0.5).cwiseMax(0).cwiseMin(1);
  // 3. Frame f takes row max(f - 1, 0).
  const int frames = rows + 1;
  out.probability.resize(frames, 2);
  for (int f = 0; f < frames; ++f) out.probability.row(f) = p.row(std::max(f - 1, 0));
  for (int leg = 0; leg < 2; ++leg) {
    std::vector<bool>& d = out.down[static_cast<std::size_t>(leg)];
    d.resize(static_cast<std::size_t>(frames));
    int count = 0;
    for (int f = 0; f < frames; ++f) count += (d[static_cast<std::size_t>(f)] = out.probability(f, leg) > 0.5) ? 1 : 0;
    out.down_fraction[leg] = frames > 0 ? static_cast<double>(count) / frames : 0.0;
  }
  return out;
}

void DropRaisedContacts(const mocap::Skeleton& skeleton, const mocap::Motion& motion, double max_height,
                        LearnedContacts* contacts) {
  const std::array<std::vector<int>, 2> feet = analysis::LegFootBones(skeleton);
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(skeleton, motion);
  const Eigen::VectorXd ground = analysis::LocalGround(skeleton, motion);
  const int frames = motion.num_frames();
  for (std::size_t leg = 0; leg < 2; ++leg) {
    std::vector<bool>& d = contacts->down[leg];
    if (d.size() != static_cast<std::size_t>(frames))
      throw Error(ErrorKind::kUsage, "",
                  std::to_string(d.size()) + " contact flags for a motion of " + std::to_string(frames) + " frames");
    int count = 0;
    for (int t = 0; t < frames; ++t) {
      double low = std::numeric_limits<double>::infinity();
      for (int b : feet[leg]) low = std::min(low, j.end(t, 3 * b + 1));
      if (d[static_cast<std::size_t>(t)] && low - ground(t) > max_height) {
        d[static_cast<std::size_t>(t)] = false;
        ++contacts->raised;
      }
      count += d[static_cast<std::size_t>(t)] ? 1 : 0;
    }
    contacts->down_fraction[leg] = frames > 0 ? static_cast<double>(count) / frames : 0.0;
  }
}

void ExtendToStill(const mocap::Skeleton& skeleton, const mocap::Motion& motion, double max_height, double max_speed,
                   LearnedContacts* contacts) {
  // Low and still, per frame and leg: the lock's own detector at this height and speed.
  FootLockOptions still_options;
  still_options.contact_height = max_height;
  still_options.max_contact_speed = max_speed;
  const LegContactMask still = DetectContacts(skeleton, motion, still_options);
  const int frames = motion.num_frames();
  for (std::size_t leg = 0; leg < 2; ++leg) {
    std::vector<bool>& d = contacts->down[leg];
    if (d.size() != static_cast<std::size_t>(frames))
      throw Error(ErrorKind::kUsage, "",
                  std::to_string(d.size()) + " contact flags for a motion of " + std::to_string(frames) + " frames");
    const std::vector<bool> learned = d;
    // Only backwards: growing the end would pin the roll-off, out of the leg's reach.
    for (int t = 0; t < frames; ++t) {
      if (!learned[static_cast<std::size_t>(t)] || (t > 0 && learned[static_cast<std::size_t>(t - 1)])) continue;
      for (int u = t - 1; u >= 0 && !d[static_cast<std::size_t>(u)] && still[leg][static_cast<std::size_t>(u)]; --u) {
        d[static_cast<std::size_t>(u)] = true;
        ++contacts->extended;
      }
    }
    int count = 0;
    for (int t = 0; t < frames; ++t) count += d[static_cast<std::size_t>(t)] ? 1 : 0;
    contacts->down_fraction[leg] = frames > 0 ? static_cast<double>(count) / frames : 0.0;
  }
}

analysis::SkateReport SkateAtContacts(const mocap::Skeleton& skeleton, const mocap::Motion& motion,
                                      const LegContactMask& down, const analysis::SkateOptions& options) {
  const std::array<std::vector<int>, 2> feet = analysis::LegFootBones(skeleton, options);
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(skeleton, motion);
  const int frames = motion.num_frames();
  for (const std::vector<bool>& d : down) {
    if (d.size() != static_cast<std::size_t>(frames))
      throw Error(ErrorKind::kUsage, "",
                  std::to_string(d.size()) + " contact flags for a motion of " + std::to_string(frames) + " frames");
  }
  const int k = std::max(1, static_cast<int>(std::lround(options.interval / motion.frame_time)));
  const Eigen::VectorXd local = analysis::LocalGround(skeleton, motion, options);
  analysis::SkateReport r;
  r.ground = std::numeric_limits<double>::infinity();
  std::vector<double> heights;
  int in_contact = 0;
  for (int t = 0; t + k < frames; ++t) {
    bool any = false;
    for (std::size_t leg = 0; leg < 2; ++leg) {
      int q = feet[leg][0];
      for (int b : feet[leg]) q = j.end(t, 3 * b + 1) < j.end(t, 3 * q + 1) ? b : q;
      r.ground = std::min(r.ground, j.end(t, 3 * q + 1));
      if (!down[leg][static_cast<std::size_t>(t)] || !down[leg][static_cast<std::size_t>(t + k)]) continue;
      r.speeds.push_back(
          std::hypot(j.end(t + k, 3 * q) - j.end(t, 3 * q), j.end(t + k, 3 * q + 2) - j.end(t, 3 * q + 2)) /
          (k * motion.frame_time));
      r.contact_at.push_back(t);
      heights.push_back(j.end(t, 3 * q + 1) - local(t));
      any = true;
    }
    in_contact += any ? 1 : 0;
  }
  analysis::SummariseSkate(&r);
  r.height_p95 = analysis::Quantile(std::move(heights), 0.95);
  r.contact_fraction = frames > k ? static_cast<double>(in_contact) / (frames - k) : 0.0;
  return r;
}

}  // namespace mfgp::synth
