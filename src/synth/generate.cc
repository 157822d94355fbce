#include "synth/generate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <utility>

#include "core/constants.h"
#include "core/error.h"
#include "mocap/features.h"

namespace mfgp::synth {

namespace {

// Per channel, the smallest and largest value over the decoded training clips.
std::vector<std::pair<double, double>> ChannelRanges(const std::vector<mocap::Motion>& decoded, int channels) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> ranges(static_cast<std::size_t>(channels), {inf, -inf});
  for (const mocap::Motion& m : decoded) {
    for (std::size_t c = 0; c < ranges.size(); ++c) {
      const auto column = m.values.col(static_cast<Eigen::Index>(c));
      ranges[c].first = std::min(ranges[c].first, column.minCoeff());
      ranges[c].second = std::max(ranges[c].second, column.maxCoeff());
    }
  }
  return ranges;
}

}  // namespace

std::vector<std::pair<double, double>> TrainingChannelRanges(const model::Model& model,
                                                             const mocap::Skeleton& skeleton) {
  return ChannelRanges(DecodeTrainingClips(model, skeleton), skeleton.num_channels());
}

GeneratedMotion GenerateMotion(const model::Model& model, const mocap::Skeleton& skeleton, Synthesis synthesis,
                               const GenerationOptions& options) {
  if (model.data.num_dims() != mocap::kNumFeatures) {
    throw Error(ErrorKind::kModel, "",
                "the model has " + std::to_string(model.data.num_dims()) +
                    " output dimensions; decoding a motion needs the " + std::to_string(mocap::kNumFeatures) +
                    "-D pose feature");
  }
  mocap::CheckFeatureSkeleton(skeleton);
  GeneratedMotion g;
  g.synthesis = std::move(synthesis);
  if (!g.synthesis.features.allFinite())
    throw Error(ErrorKind::kNumeric, "", "the synthesised features have non-finite values");
  g.motion = mocap::DecodeFeatures(skeleton, g.synthesis.features, mocap::StartState{}, g.synthesis.frame_time);
  if (!g.motion.values.allFinite()) throw Error(ErrorKind::kNumeric, "", "the decoded motion has non-finite values");
  PlaceOnGround(skeleton, 0.0, &g.motion);
  // The training clips decoded on the skeleton, and the channel ranges they reach, for the lock and
  // the swing clearance: computed once, when one of them needs them.
  std::vector<mocap::Motion> decoded;
  std::vector<std::pair<double, double>> ranges;
  if (options.foot_lock || options.swing_clearance >= 0) {
    decoded = DecodeTrainingClips(model, skeleton);
    ranges = ChannelRanges(decoded, skeleton.num_channels());
  }
  g.contacts = LearnContacts(model, skeleton, g.synthesis);
  DropRaisedContacts(skeleton, g.motion, options.max_contact_height, &g.contacts);
  g.model_root = analysis::CheckMotion(skeleton, g.motion);
  g.contact_skate_model_root = SkateAtContacts(skeleton, g.motion, g.contacts.down);
  g.landing_model_root = analysis::MeasureLanding(skeleton, g.motion, DetectContacts(skeleton, g.motion));
  g.root_from_feet = options.root_from_feet;
  if (options.root_from_feet) {
    const bool learned = options.contacts == GenerationOptions::Contacts::kLearned;
    const mocap::Motion model_root = g.motion;
    g.footing = RootFromFeet(skeleton, &g.motion, {}, learned ? &g.contacts.down : nullptr);
    if (learned && options.still_speed > 0) {
      // Step 5 of the contacts needs the root that follows the feet (with the model's root a
      // planted foot slides); then the root follows the grown contacts.
      ExtendToStill(skeleton, g.motion, FootLockOptions{}.contact_height, options.still_speed, &g.contacts);
      g.motion = model_root;
      g.footing = RootFromFeet(skeleton, &g.motion, {}, &g.contacts.down);
    }
    g.report = analysis::CheckMotion(skeleton, g.motion);
  } else {
    g.report = g.model_root;
    if (options.contacts == GenerationOptions::Contacts::kLearned && options.still_speed > 0)
      ExtendToStill(skeleton, g.motion, FootLockOptions{}.contact_height, options.still_speed, &g.contacts);
  }
  g.foot_locked = options.foot_lock;
  if (options.foot_lock) {
    g.before_lock = g.report;
    g.contact_skate_before_lock = SkateAtContacts(skeleton, g.motion, g.contacts.down);
    g.landing_before_lock = analysis::MeasureLanding(skeleton, g.motion, DetectContacts(skeleton, g.motion));
    const bool learned = options.contacts == GenerationOptions::Contacts::kLearned;
    FootLockOptions lock;
    lock.channel_ranges = ranges;  // the ASF's limits widened to the training clips'
    g.lock = FootLock(skeleton, &g.motion, lock, learned ? &g.contacts.down : nullptr);
    g.report = analysis::CheckMotion(skeleton, g.motion);
  }
  if (options.swing_clearance >= 0) {
    // The floor of the nearest gait's training clips (every clip's when the model has no gait).
    const auto gait = g.synthesis.nearest.find("gait");
    std::vector<mocap::Motion> clips;
    std::vector<LegContactMask> down;
    for (std::size_t c = 0; c < decoded.size(); ++c) {
      const auto label = model.data.clips[c].labels.find("gait");
      if (gait != g.synthesis.nearest.end() &&
          (label == model.data.clips[c].labels.end() || label->second != gait->second))
        continue;
      clips.push_back(decoded[c]);
      down.push_back(DetectContacts(skeleton, decoded[c]));
    }
    g.swing_clearance = true;
    g.clearance_floor = MeasureClearanceFloor(skeleton, clips, down, options.swing_clearance);
    const LegContactMask pinned = options.contacts == GenerationOptions::Contacts::kLearned
                                      ? g.contacts.down
                                      : DetectContacts(skeleton, g.motion);  // the contacts the lock pinned
    g.clearance = SwingClearance(skeleton, &g.motion, pinned, g.clearance_floor, ranges);
    g.report = analysis::CheckMotion(skeleton, g.motion);
  }
  g.contact_skate = SkateAtContacts(skeleton, g.motion, g.contacts.down);
  g.landing_contacts = DetectContacts(skeleton, g.motion);
  g.landing = analysis::MeasureLanding(skeleton, g.motion, g.landing_contacts);
  const VectorXd& d = g.synthesis.dtheta;
  g.expected_frequency_hz = d.size() > 0 && d.maxCoeff() - d.minCoeff() <= 1e-12 * std::abs(d(0))
                                ? std::abs(d(0)) / (kTwoPi * g.synthesis.model_frame_time)
                                : std::numeric_limits<double>::quiet_NaN();
  return g;
}

std::string DefaultSkeletonAsf(const model::Model& model, const std::string& subject) {
  if (model.provenance.clips.empty())
    throw Error(ErrorKind::kModel, "provenance.clips",
                "the model records no training clips, so it has no default skeleton: give one");
  for (const model::ProvenanceClip& p : model.provenance.clips) {
    for (const model::ClipRows& c : model.data.clips) {
      const auto it = c.labels.find("subject");
      if (c.name == p.name && it != c.labels.end() && it->second == subject) return p.asf;
    }
  }
  return model.provenance.clips.front().asf;
}

ReferenceFigures MeasureReference(const std::string& label, const std::vector<ReferenceClip>& clips) {
  ReferenceFigures r;
  r.label = label;
  std::vector<analysis::SkateReport> skates, every, planted;
  std::vector<analysis::LandingReport> landings;
  r.stride_min = std::numeric_limits<double>::infinity(), r.stride_max = -r.stride_min;
  double sum = 0, distance = 0, seconds = 0;
  int n = 0;
  for (const ReferenceClip& c : clips) {
    const analysis::MotionReport m = analysis::CheckMotion(*c.skeleton, *c.motion);
    r.clips.push_back(c.name);
    skates.push_back(m.skate);
    every.push_back(m.every_foot);
    const LegContactMask down = DetectContacts(*c.skeleton, *c.motion);
    planted.push_back(SkateAtContacts(*c.skeleton, *c.motion, down));
    landings.push_back(analysis::MeasureLanding(*c.skeleton, *c.motion, down));
    const double stride = analysis::StrideLength(m);
    if (std::isfinite(stride))
      r.stride_min = std::min(r.stride_min, stride), r.stride_max = std::max(r.stride_max, stride);
    if (std::isfinite(m.frequency_hz)) sum += m.frequency_hz, ++n;
    for (std::size_t leg = 0; leg < 2; ++leg) r.clearance[leg] += m.clearance[leg] / static_cast<double>(clips.size());
    distance += m.distance;
    seconds += (c.motion->num_frames() - 1) * c.motion->frame_time;
  }
  r.speed = seconds > 0 ? distance / seconds : std::numeric_limits<double>::quiet_NaN();
  r.skate = analysis::PoolSkate(skates);
  r.every_foot = analysis::PoolSkate(every);
  r.contact_skate = analysis::PoolSkate(planted);
  r.landing = analysis::PoolLanding(landings);
  if (!std::isfinite(r.stride_min)) r.stride_min = r.stride_max = std::numeric_limits<double>::quiet_NaN();
  for (const analysis::SkateReport& p : planted) {
    if (std::isfinite(p.height_p95))
      r.contact_skate.height_p95 =
          std::isfinite(r.contact_skate.height_p95) ? std::max(r.contact_skate.height_p95, p.height_p95) : p.height_p95;
  }
  r.frequency_hz = n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
  return r;
}

std::pair<double, double> StrideRange(const ReferenceFigures& reference, double margin) {
  return {reference.stride_min / (1.0 + margin), reference.stride_max * (1.0 + margin)};
}

double StrideOutside(const GeneratedMotion& g, const ReferenceFigures& reference, double margin) {
  const auto [lo, hi] = StrideRange(reference, margin);
  if (!std::isfinite(lo) || !std::isfinite(hi)) return 0.0;
  const double stride = analysis::StrideLength(g.report);
  if (!std::isfinite(stride)) return std::numeric_limits<double>::infinity();
  if (stride < lo) return (lo - stride) / lo;
  if (stride > hi) return (stride - hi) / hi;
  return 0.0;
}

unsigned RedrawSeed(unsigned seed, int k) {
  std::mt19937_64 mix((static_cast<std::uint64_t>(seed) << 32) | static_cast<std::uint32_t>(k));
  return static_cast<unsigned>(mix() >> 32);
}

}  // namespace mfgp::synth
