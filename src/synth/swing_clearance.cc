#include "synth/swing_clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "mocap/kinematics.h"
#include "mocap/two_bone_ik.h"
#include "synth/foot_lock.h"

namespace mfgp::synth {
namespace {

// Per leg, the tibia's bone index (its end is the ankle joint): the lower bone of the foot lock's
// leg chains.
std::array<int, 2> Tibias(const mocap::Skeleton& s) {
  const std::array<mocap::TwoBoneChain, 2> chains = LegChains(s, {});
  return {chains[0].lower, chains[1].lower};
}

// Frames from t to the leg's next contact onset (a frame down whose previous frame is not), or -1.
std::vector<int> FramesToOnset(const std::vector<bool>& down) {
  const int n = static_cast<int>(down.size());
  std::vector<int> to(static_cast<std::size_t>(n), -1);
  int next = -1;
  for (int t = n - 1; t >= 0; --t) {
    const std::size_t ft = static_cast<std::size_t>(t);
    if (t > 0 && down[ft] && !down[ft - 1]) next = t;
    if (!down[ft] && next > t) to[ft] = next - t;
  }
  return to;
}

double LowestAnkle(const mocap::JointTrajectories& j, const std::array<int, 2>& tibia) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int b : tibia) lowest = std::min(lowest, j.end.col(3 * b + 1).minCoeff());
  return lowest;
}

}  // namespace

double ClearanceFloor::At(double seconds) const {
  if (!std::isfinite(seconds) || before_onset.empty()) return swing;
  const double k = seconds / frame_time - 1.0;  // entry k is (k + 1) frames before the onset
  if (k <= 0) return before_onset.front();
  if (k >= static_cast<double>(before_onset.size() - 1)) {
    return k >= static_cast<double>(before_onset.size()) ? swing : before_onset.back();
  }
  const std::size_t i = static_cast<std::size_t>(k);
  const double f = k - static_cast<double>(i);
  return (1 - f) * before_onset[i] + f * before_onset[i + 1];
}

ClearanceFloor MeasureClearanceFloor(const mocap::Skeleton& s, const std::vector<mocap::Motion>& clips,
                                     const std::vector<analysis::LegContactMask>& contacts, double percentile,
                                     double window) {
  if (clips.empty() || clips.size() != contacts.size())
    throw Error(ErrorKind::kUsage, "MeasureClearanceFloor", "need one contact mask per clip, and a clip");
  const std::array<int, 2> tibia = Tibias(s);
  ClearanceFloor floor;
  floor.frame_time = clips.front().frame_time;
  const int frames = std::max(1, static_cast<int>(std::lround(window / floor.frame_time)));
  std::vector<std::vector<double>> before(static_cast<std::size_t>(frames));
  std::vector<double> swing;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(s, clips[c]);
    const double lowest = LowestAnkle(j, tibia);
    for (std::size_t leg = 0; leg < 2; ++leg) {
      const std::vector<bool>& down = contacts[c][leg];
      const std::vector<int> to = FramesToOnset(down);
      for (std::size_t t = 0; t < down.size(); ++t) {
        if (t > 0 && down[t] && !down[t - 1]) ++floor.onsets;
        if (down[t]) continue;
        const double height = j.end(static_cast<Eigen::Index>(t), 3 * tibia[leg] + 1) - lowest;
        if (to[t] > 0 && to[t] <= frames) {
          before[static_cast<std::size_t>(to[t] - 1)].push_back(height);
        } else {
          swing.push_back(height);
        }
      }
    }
  }
  if (floor.onsets == 0) throw Error(ErrorKind::kUsage, "MeasureClearanceFloor", "the clips have no contact onset");
  floor.swing = swing.empty() ? 0.0 : analysis::Quantile(swing, percentile);
  for (std::vector<double>& h : before) {
    // A frame that no onset reaches this far back takes the floor of the frame after it.
    floor.before_onset.push_back(h.empty() ? (floor.before_onset.empty() ? 0.0 : floor.before_onset.back())
                                           : analysis::Quantile(h, percentile));
  }
  return floor;
}

SwingClearanceReport SwingClearance(const mocap::Skeleton& s, mocap::Motion* motion,
                                    const analysis::LegContactMask& contacts, const ClearanceFloor& floor,
                                    const std::vector<std::pair<double, double>>& channel_ranges) {
  const std::array<mocap::TwoBoneChain, 2> chains = LegChains(s, channel_ranges);
  const std::array<int, 2> tibia = {chains[0].lower, chains[1].lower};
  const int n = motion->num_frames();
  for (const std::vector<bool>& down : contacts) {
    if (static_cast<int>(down.size()) != n)
      throw Error(ErrorKind::kUsage, "SwingClearance", "need one contact flag per frame and leg");
  }
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(s, *motion);
  const double lowest = LowestAnkle(j, tibia);
  SwingClearanceReport report;
  for (std::size_t leg = 0; leg < 2; ++leg) {
    const std::vector<int> to = FramesToOnset(contacts[leg]);
    for (int t = 0; t < n; ++t) {
      const std::size_t ft = static_cast<std::size_t>(t);
      if (contacts[leg][ft]) continue;
      const double seconds = to[ft] > 0 ? to[ft] * motion->frame_time : std::numeric_limits<double>::infinity();
      const Eigen::Vector3d ankle = j.end.block<1, 3>(t, 3 * tibia[leg]).transpose();
      const double lift = floor.At(seconds) - (ankle.y() - lowest);
      if (!(lift > 0)) continue;
      const Eigen::Vector3d goal = ankle + Eigen::Vector3d(0, lift, 0);
      const mocap::TwoBoneResult r = mocap::SolveTwoBone(s, chains[leg], goal, true, motion->values.row(t).data());
      ++report.frames_lifted;
      report.max_lift = std::max(report.max_lift, lift);
      report.max_miss = std::max(report.max_miss, (r.reached - goal).norm());
      report.max_hip_change_deg = std::max(report.max_hip_change_deg, r.upper_change_deg);
      report.max_knee_change_deg = std::max(report.max_knee_change_deg, r.lower_change_deg);
    }
  }
  return report;
}

}  // namespace mfgp::synth
