#include "analysis/landing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "mocap/kinematics.h"

namespace mfgp::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

}  // namespace

LandingReport MeasureLanding(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const LegContactMask& down,
                             const LandingOptions& options) {
  std::array<int, 2> ankle{};
  for (std::size_t leg = 0; leg < 2; ++leg) {
    ankle[leg] = skeleton.BoneIndex(options.ankles[leg]);
    if (ankle[leg] < 0)
      throw Error(ErrorKind::kModel, skeleton.source(), "the skeleton has no ankle bone '" + options.ankles[leg] + "'");
  }
  const int n = motion.num_frames();
  for (const std::vector<bool>& d : down) {
    if (static_cast<int>(d.size()) != n)
      throw Error(
          ErrorKind::kInternal, "",
          "MeasureLanding: " + std::to_string(d.size()) + " contact flags for " + std::to_string(n) + " frames");
  }
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(skeleton, motion);
  const int k = std::max(1, static_cast<int>(std::lround(options.interval / motion.frame_time)));
  auto height = [&](int t, std::size_t leg) { return j.start(t, 3 * ankle[leg] + 1); };
  // Horizontal speed of an ankle from t to t + k (m/s); frames near the end use the last k frames.
  auto speed = [&](int t, std::size_t leg) {
    const int a = std::max(0, std::min(t, n - 1 - k)), b = std::min(n - 1, a + k);
    if (b <= a) return kNaN;
    const int c = 3 * ankle[leg];
    return std::hypot(j.start(b, c) - j.start(a, c), j.start(b, c + 2) - j.start(a, c + 2)) /
           ((b - a) * motion.frame_time);
  };
  LandingReport r;
  if (n == 0) {
    r.low_ankle_speed = r.approach_speed = kNaN;
    return r;
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (int t = 0; t < n; ++t) lowest = std::min({lowest, height(t, 0), height(t, 1)});
  // The lower ankle near the floor [issue 27's measure].
  for (int t = 0; t < n; ++t) {
    const std::size_t leg = height(t, 0) <= height(t, 1) ? 0 : 1;
    if (height(t, leg) - lowest < options.low_band) {
      const double v = speed(t, leg);
      if (std::isfinite(v)) r.low_speeds.push_back(v);
    }
  }
  r.low_ankle_speed = Quantile(r.low_speeds, 0.5);
  // Approach into each contact onset.
  auto frames = [&](double seconds) { return std::max(1, static_cast<int>(std::lround(seconds / motion.frame_time))); };
  const int a = frames(options.approach), last_frames = frames(options.last);
  std::vector<double> h_sum(static_cast<std::size_t>(a), 0.0), v_sum(static_cast<std::size_t>(a), 0.0);
  for (std::size_t leg = 0; leg < 2; ++leg) {
    const std::vector<bool>& d = down[leg];
    int count = 0;
    for (int t = 0; t < n; ++t) count += d[static_cast<std::size_t>(t)] ? 1 : 0;
    r.down_fraction[leg] = static_cast<double>(count) / n;
    for (int t = std::max(a, last_frames); t < n; ++t) {
      if (!d[static_cast<std::size_t>(t)] || d[static_cast<std::size_t>(t - 1)]) continue;
      for (int tau = 1; tau <= a; ++tau) {
        h_sum[static_cast<std::size_t>(tau - 1)] += height(t - tau, leg) - lowest;
        v_sum[static_cast<std::size_t>(tau - 1)] += speed(t - tau, leg);
      }
      double last = 0;
      for (int tau = 1; tau <= last_frames; ++tau) last += speed(t - tau, leg);
      r.approach_speeds.push_back(last / last_frames);
      ++r.onsets;
    }
  }
  r.min_down_fraction = std::min(r.down_fraction[0], r.down_fraction[1]);
  r.approach_speed = Mean(r.approach_speeds);
  if (r.onsets > 0) {
    for (std::size_t i = 0; i < h_sum.size(); ++i) {
      r.approach_height.push_back(h_sum[i] / r.onsets);
      r.approach_speed_profile.push_back(v_sum[i] / r.onsets);
    }
  }
  return r;
}

double StrideLength(const MotionReport& report) {
  return std::isfinite(report.frequency_hz) && report.frequency_hz > 0 ? report.speed / report.frequency_hz : kNaN;
}

LandingReport PoolLanding(const std::vector<LandingReport>& reports) {
  LandingReport p;
  std::size_t length = 0;
  for (const LandingReport& r : reports) length = std::max(length, r.approach_height.size());
  std::vector<double> h(length, 0.0), v(length, 0.0);
  for (const LandingReport& r : reports) {
    p.low_speeds.insert(p.low_speeds.end(), r.low_speeds.begin(), r.low_speeds.end());
    p.approach_speeds.insert(p.approach_speeds.end(), r.approach_speeds.begin(), r.approach_speeds.end());
    for (std::size_t i = 0; i < r.approach_height.size(); ++i) {
      h[i] += r.approach_height[i] * r.onsets;
      v[i] += r.approach_speed_profile[i] * r.onsets;
    }
    p.onsets += r.onsets;
    for (std::size_t leg = 0; leg < 2; ++leg)
      p.down_fraction[leg] += r.down_fraction[leg] / static_cast<double>(reports.size());
  }
  p.low_ankle_speed = Quantile(p.low_speeds, 0.5);
  p.approach_speed = Mean(p.approach_speeds);
  p.min_down_fraction = std::min(p.down_fraction[0], p.down_fraction[1]);
  if (p.onsets > 0) {
    for (std::size_t i = 0; i < length; ++i) {
      p.approach_height.push_back(h[i] / p.onsets);
      p.approach_speed_profile.push_back(v[i] / p.onsets);
    }
  }
  return p;
}

}  // namespace mfgp::analysis
