#include "analysis/motion_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/cycle.h"
#include "core/error.h"
#include "mocap/features.h"
#include "mocap/kinematics.h"

namespace mfgp::analysis {

namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Lowest foot height per frame, and which foot point it is.
struct Lowest {
  Eigen::VectorXd height;
  std::vector<int> bone;
};
Lowest LowestFoot(const mocap::JointTrajectories& j, const std::vector<int>& feet) {
  const Eigen::Index frames = j.end.rows();
  Lowest low{Eigen::VectorXd(frames), std::vector<int>(static_cast<std::size_t>(frames))};
  for (Eigen::Index t = 0; t < frames; ++t) {
    int best = feet[0];
    for (int b : feet) best = j.end(t, 3 * b + 1) < j.end(t, 3 * best + 1) ? b : best;
    low.bone[static_cast<std::size_t>(t)] = best;
    low.height(t) = j.end(t, 3 * best + 1);
  }
  return low;
}

int Frames(double seconds, double frame_time) {
  return std::max(1, static_cast<int>(std::lround(seconds / frame_time)));
}

// Window of w frames around t, kept inside [0, n).
std::pair<int, int> Window(int t, int w, int n) {
  w = std::min(w, n);
  const int begin = std::clamp(t - w / 2, 0, n - w);
  return {begin, w};
}

Eigen::VectorXd LocalGroundOf(const Eigen::VectorXd& lowest, int w) {
  const int n = static_cast<int>(lowest.size());
  Eigen::VectorXd low(n), ground(n);
  for (int t = 0; t < n; ++t) {
    const auto [b, len] = Window(t, w, n);
    low(t) = lowest.segment(b, len).minCoeff();
  }
  for (int t = 0; t < n; ++t) {
    const auto [b, len] = Window(t, w, n);
    ground(t) = low.segment(b, len).mean();
  }
  return ground;
}

}  // namespace

double Quantile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t at = std::min(values.size() - 1, static_cast<std::size_t>(p * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(at), values.end());
  return values[at];
}

void SummariseSkate(SkateReport* r) {
  r->contact_frames = static_cast<int>(r->speeds.size());
  double sum = 0;
  for (double v : r->speeds) sum += v;
  r->mean_speed =
      r->speeds.empty() ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(r->speeds.size());
  r->median_speed = Median(r->speeds);
}

namespace {

// Skate of the lowest foot point (FootSkate) or of every foot point (EveryFootSkate): each counted
// point is within the contact height of the local ground at t and at t + k, and its horizontal
// speed between them is one contact speed.
SkateReport SkateOf(const mocap::JointTrajectories& j, const std::vector<int>& feet, double frame_time,
                    const SkateOptions& options, bool every_foot) {
  const Lowest low = LowestFoot(j, feet);
  const Eigen::VectorXd ground = LocalGroundOf(low.height, Frames(options.ground_window, frame_time));
  SkateReport r;
  r.ground = low.height.minCoeff();
  const int k = Frames(options.interval, frame_time);
  const int pairs = static_cast<int>(j.end.rows()) - k;
  int in_contact = 0;
  for (int t = 0; t < pairs; ++t) {
    bool any = false;
    auto count = [&](int b) {
      if (j.end(t, 3 * b + 1) - ground(t) >= options.contact_height) return;
      if (j.end(t + k, 3 * b + 1) - ground(t + k) >= options.contact_height) return;
      const double dx = j.end(t + k, 3 * b) - j.end(t, 3 * b);
      const double dz = j.end(t + k, 3 * b + 2) - j.end(t, 3 * b + 2);
      r.speeds.push_back(std::hypot(dx, dz) / (k * frame_time));
      r.contact_at.push_back(t);
      any = true;
    };
    if (every_foot) {
      for (int b : feet) count(b);
    } else {
      count(low.bone[static_cast<std::size_t>(t)]);
    }
    in_contact += any ? 1 : 0;
  }
  SummariseSkate(&r);
  r.contact_fraction = pairs > 0 ? static_cast<double>(in_contact) / pairs : 0.0;
  return r;
}

}  // namespace

std::vector<int> FootBones(const mocap::Skeleton& skeleton, const SkateOptions& options) {
  std::vector<int> feet;
  for (const std::string& name : options.feet) {
    const int b = skeleton.BoneIndex(name);
    if (b >= 0) feet.push_back(b);
  }
  if (feet.empty()) {
    std::string names;
    for (const std::string& name : options.feet) names += (names.empty() ? "" : ", ") + name;
    throw Error(ErrorKind::kModel, skeleton.source(), "the skeleton has none of the foot bones (" + names + ")");
  }
  return feet;
}

double RootSpeed(const mocap::JointTrajectories& j, double frame_time) {
  double distance = 0;
  const Eigen::Index n = j.start.rows();
  for (Eigen::Index t = 1; t < n; ++t)
    distance += std::hypot(j.start(t, 0) - j.start(t - 1, 0), j.start(t, 2) - j.start(t - 1, 2));
  return n > 1 ? distance / (static_cast<double>(n - 1) * frame_time) : std::numeric_limits<double>::quiet_NaN();
}

std::array<std::vector<int>, 2> LegFootBones(const mocap::Skeleton& skeleton, const SkateOptions& options) {
  SkateOptions left = options, right = options;
  left.feet = options.left_feet;
  right.feet = options.right_feet;
  return {FootBones(skeleton, left), FootBones(skeleton, right)};
}

SkateReport EveryFootSkate(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const SkateOptions& options) {
  return SkateOf(mocap::ComputeJointTrajectories(skeleton, motion), FootBones(skeleton, options), motion.frame_time,
                 options, true);
}

Eigen::VectorXd LocalGround(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const SkateOptions& options) {
  const Lowest low = LowestFoot(mocap::ComputeJointTrajectories(skeleton, motion), FootBones(skeleton, options));
  return LocalGroundOf(low.height, Frames(options.ground_window, motion.frame_time));
}

SkateReport FootSkate(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const SkateOptions& options) {
  return SkateOf(mocap::ComputeJointTrajectories(skeleton, motion), FootBones(skeleton, options), motion.frame_time,
                 options, false);
}

SkateReport PoolSkate(const std::vector<SkateReport>& reports) {
  SkateReport pooled;
  double fraction = 0;
  for (const SkateReport& r : reports) {
    pooled.speeds.insert(pooled.speeds.end(), r.speeds.begin(), r.speeds.end());
    fraction += r.contact_fraction;
  }
  SummariseSkate(&pooled);
  pooled.contact_fraction = reports.empty() ? 0.0 : fraction / static_cast<double>(reports.size());
  return pooled;
}

double CyclePeriod(const Eigen::MatrixXd& signal) { return mfgp::CyclePeriod(signal, CyclePeriodOptions{}); }

MotionReport CheckMotion(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const SkateOptions& options) {
  MotionReport report;
  report.finite = motion.values.allFinite();
  if (!report.finite) return report;
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(skeleton, motion);
  for (int b = 0; b < skeleton.num_bones(); ++b) {
    const double length = skeleton.bone(b).length * skeleton.metres_per_unit();
    for (int t = 0; t < motion.num_frames(); ++t) {
      const double d = (j.end.block<1, 3>(t, 3 * b) - j.start.block<1, 3>(t, 3 * b)).norm();
      report.bone_length_error = std::max(report.bone_length_error, std::abs(d - length));
    }
  }
  const std::vector<int> feet = FootBones(skeleton, options);
  report.skate = SkateOf(j, feet, motion.frame_time, options, false);
  report.every_foot = SkateOf(j, feet, motion.frame_time, options, true);
  const std::array<std::vector<int>, 2> legs = LegFootBones(skeleton, options);
  const Eigen::VectorXd ground =
      LocalGroundOf(LowestFoot(j, feet).height, Frames(options.ground_window, motion.frame_time));
  for (std::size_t leg = 0; leg < 2 && motion.num_frames() > 0; ++leg) {
    const Lowest low = LowestFoot(j, legs[leg]);
    std::vector<double> h(static_cast<std::size_t>(motion.num_frames()));
    for (int t = 0; t < motion.num_frames(); ++t) h[static_cast<std::size_t>(t)] = low.height(t) - ground(t);
    report.clearance[leg] = Quantile(std::move(h), 0.95);
  }
  const Eigen::MatrixXd features = mocap::EncodeFeatures(skeleton, motion).features;
  report.period_frames =
      CyclePeriod(features.middleCols(mocap::kFirstLimbAngle, mocap::kNumAngleFeatures - mocap::kFirstLimbAngle));
  report.frequency_hz = 1.0 / (report.period_frames * motion.frame_time);
  // Root height drift: mean over the last period minus mean over the first.
  const int root = 0;
  const int span = std::isfinite(report.period_frames)
                       ? std::max(1, static_cast<int>(std::lround(report.period_frames)))
                       : motion.num_frames();
  report.root_height_drift = std::numeric_limits<double>::quiet_NaN();
  if (span < motion.num_frames()) {
    const Eigen::VectorXd y = j.start.col(3 * root + 1);
    report.root_height_drift = y.tail(span).mean() - y.head(span).mean();
  }
  for (int t = 1; t < motion.num_frames(); ++t) {
    report.distance += std::hypot(j.start(t, 3 * root) - j.start(t - 1, 3 * root),
                                  j.start(t, 3 * root + 2) - j.start(t - 1, 3 * root + 2));
  }
  const double seconds = (motion.num_frames() - 1) * motion.frame_time;
  report.speed = seconds > 0 ? report.distance / seconds : std::numeric_limits<double>::quiet_NaN();
  return report;
}

}  // namespace mfgp::analysis
