#include "synth/foot_lock.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "analysis/motion_checks.h"
#include "core/error.h"
#include "mocap/kinematics.h"
#include "mocap/two_bone_ik.h"

namespace mfgp::synth {
namespace {

using Eigen::Vector3d;

struct Leg {
  int femur = -1, tibia = -1, foot = -1, toes = -1;  // bone indices (toes: -1 when absent)
};

int Bone(const mocap::Skeleton& s, const std::string& name) {
  const int b = s.BoneIndex(name);
  if (b < 0) throw Error(ErrorKind::kModel, s.source(), "foot lock needs the bone " + name);
  return b;
}

// Per frame, the horizontal correction of one leg's ankle (zero where the leg is free) and
// whether the frame is solved.
enum class PinKind { kFree, kStart, kContact, kRelease };
struct Pins {
  std::vector<PinKind> kind;
  std::vector<Vector3d> step;    // kContact: the correction's change from the previous frame
  std::vector<double> scale;     // kRelease: the fraction of the contact's last correction kept
  std::vector<Vector3d> offset;  // the planned correction (the limits may keep the IK from it)
  std::vector<bool> active;
  int contacts = 0;
};

// Down: the leg's lowest foot point is low, and slow (a swinging foot that skims the floor moves at
// several m/s).
std::vector<bool> LegContacts(const mocap::JointTrajectories& j, const Leg& leg, const Eigen::VectorXd& ground,
                              double frame_time, const FootLockOptions& o) {
  const int n = static_cast<int>(j.end.rows());
  auto height = [&](int t, int b) { return j.end(t, 3 * b + 1); };
  auto lowest = [&](int t) { return leg.toes >= 0 && height(t, leg.toes) < height(t, leg.foot) ? leg.toes : leg.foot; };
  std::vector<bool> down(static_cast<std::size_t>(n));
  const int span = std::max(1, static_cast<int>(std::lround(1.0 / 30 / frame_time)));
  for (int t = 0; t < n; ++t) {
    const int q = lowest(t), u = std::min(n - 1, t + span), v = std::max(0, u - span);
    const double speed = std::hypot(j.end(u, 3 * q) - j.end(v, 3 * q), j.end(u, 3 * q + 2) - j.end(v, 3 * q + 2)) /
                         (std::max(1, u - v) * frame_time);
    down[static_cast<std::size_t>(t)] = height(t, q) - ground(t) < o.contact_height && speed < o.max_contact_speed;
  }
  return down;
}

// In a contact [a, b] the leg's lowest foot point should not move: the correction accumulates
// minus its horizontal displacement, c(a) = 0, c(t + 1) = c(t) - (p(t + 1) - p(t)), p the point
// that is lowest at t (so heel-to-toe roll pivots about the point on the ground); after b it
// returns to 0 linearly over the blend, while the foot lifts.
Pins LegPins(const std::vector<bool>& down, double frame_time, const mocap::JointTrajectories& j, const Leg& leg,
             const FootLockOptions& o) {
  const int n = static_cast<int>(j.end.rows());
  auto height = [&](int t, int b) { return j.end(t, 3 * b + 1); };
  auto lowest = [&](int t) { return leg.toes >= 0 && height(t, leg.toes) < height(t, leg.foot) ? leg.toes : leg.foot; };
  const int min_run = std::max(2, static_cast<int>(std::lround(o.min_contact / frame_time)));
  const int ramp = std::max(1, static_cast<int>(std::lround(o.blend / frame_time)));
  const std::size_t size = static_cast<std::size_t>(n);
  Pins p{std::vector<PinKind>(size, PinKind::kFree),
         std::vector<Vector3d>(size, Vector3d::Zero()),
         std::vector<double>(size, 0.0),
         std::vector<Vector3d>(size, Vector3d::Zero()),
         std::vector<bool>(size, false),
         0};
  for (int a = 0; a < n;) {
    if (!down[static_cast<std::size_t>(a)]) {
      ++a;
      continue;
    }
    int b = a;
    while (b + 1 < n && down[static_cast<std::size_t>(b + 1)]) ++b;
    if (b - a + 1 >= min_run) {
      ++p.contacts;
      Vector3d c = Vector3d::Zero();
      for (int t = a; t <= b; ++t) {
        const std::size_t u = static_cast<std::size_t>(t);
        if (t > a) {
          const int q = lowest(t - 1);
          Vector3d d = -(j.end.block<1, 3>(t, 3 * q).transpose() - j.end.block<1, 3>(t - 1, 3 * q).transpose());
          d.y() = 0;
          p.step[u] = d;
          c += d;
        }
        p.kind[u] = t == a ? PinKind::kStart : PinKind::kContact;
        p.offset[u] = c;
        p.active[u] = true;
      }
      for (int k = 1; k <= ramp && b + k < n; ++k) {
        const std::size_t u = static_cast<std::size_t>(b + k);
        if (down[u]) break;  // the next contact starts from its own zero
        p.kind[u] = PinKind::kRelease;
        p.scale[u] = 1.0 - static_cast<double>(k) / (ramp + 1);
        p.offset[u] = c * p.scale[u];
        p.active[u] = true;
      }
    }
    a = b + 1;
  }
  return p;
}

std::array<Leg, 2> LegsOf(const mocap::Skeleton& s) {
  std::array<Leg, 2> legs;
  const char* side[2] = {"l", "r"};
  for (int i = 0; i < 2; ++i) {
    const std::string p = side[i];
    legs[i].femur = Bone(s, p + "femur");
    legs[i].tibia = Bone(s, p + "tibia");
    legs[i].foot = Bone(s, p + "foot");
    legs[i].toes = s.BoneIndex(p + "toes");
  }
  return legs;
}

// Steps 1 and 2 for both legs: the contacts (given, or detected) and their pins.
std::array<Pins, 2> PinContacts(const mocap::JointTrajectories& j, const std::array<Leg, 2>& legs,
                                const Eigen::VectorXd& ground, double frame_time, const FootLockOptions& o,
                                const LegContactMask* contacts) {
  const std::size_t n = static_cast<std::size_t>(j.end.rows());
  std::array<Pins, 2> pins;
  for (std::size_t leg = 0; leg < 2; ++leg) {
    if (contacts != nullptr && (*contacts)[leg].size() != n) {
      throw Error(ErrorKind::kUsage, "",
                  "foot lock: " + std::to_string((*contacts)[leg].size()) + " contact flags for a motion of " +
                      std::to_string(n) + " frames");
    }
    const std::vector<bool> down =
        contacts != nullptr ? (*contacts)[leg] : LegContacts(j, legs[leg], ground, frame_time, o);
    pins[leg] = LegPins(down, frame_time, j, legs[leg], o);
  }
  return pins;
}

// Step 5: per frame, how far the root must come down for every pinned ankle target to be within its
// leg's reach, |target - (hip - drop y)| = reach, at most `max_root_drop`; then smoothed (a moving
// maximum, then a moving average, over the blend) so that the root does not pop.
Eigen::VectorXd RootDrop(const mocap::Skeleton& s, const mocap::Motion& motion, const std::array<Leg, 2>& legs,
                         const std::array<mocap::TwoBoneChain, 2>& chains, const std::array<Pins, 2>& pins,
                         const mocap::JointTrajectories& j, const FootLockOptions& o) {
  const int n = motion.num_frames();
  Eigen::VectorXd drop = Eigen::VectorXd::Zero(n);
  mocap::Pose pose;
  for (int t = 0; t < n; ++t) {
    const std::size_t ft = static_cast<std::size_t>(t);
    mocap::ForwardKinematics(s, motion.values.row(t).data(), s.metres_per_unit(), &pose);
    for (std::size_t i = 0; i < 2; ++i) {
      if (!pins[i].active[ft]) continue;
      const double r = chains[i].reach;
      const Vector3d target = j.end.block<1, 3>(t, 3 * legs[i].tibia).transpose() + pins[i].offset[ft];
      const Vector3d q = target - pose.start[static_cast<std::size_t>(legs[i].femur)];
      if (q.norm() <= r) continue;
      const double disc = q.y() * q.y() - q.squaredNorm() + r * r;
      const double need = disc >= 0 ? -q.y() - std::sqrt(disc) : o.max_root_drop;
      drop(t) = std::max(drop(t), std::clamp(need, 0.0, o.max_root_drop));
    }
  }
  const int ramp = std::max(1, static_cast<int>(std::lround(o.blend / motion.frame_time)));
  Eigen::VectorXd widened = drop;
  for (int t = 0; t < n; ++t)
    for (int k = std::max(0, t - ramp); k <= std::min(n - 1, t + ramp); ++k) widened(t) = std::max(widened(t), drop(k));
  for (int t = 0; t < n; ++t) {
    const int a = std::max(0, t - ramp), b = std::min(n - 1, t + ramp);
    drop(t) = widened.segment(a, b - a + 1).mean();
  }
  return drop;
}

// Steps 3 and 4: each pinned (frame, leg) by two-bone IK. The goal follows what the IK achieved on
// the previous frame (so a limit that holds the foot back lets it slide smoothly instead of jumping
// back to the plan).
void SolveLegs(const mocap::Skeleton& s, const std::array<Leg, 2>& legs,
               const std::array<mocap::TwoBoneChain, 2>& chains, const std::array<Pins, 2>& pins,
               const mocap::JointTrajectories& j, const FootLockOptions& o, mocap::Motion* motion,
               FootLockReport* report) {
  std::vector<double> hip_knee;
  std::array<Vector3d, 2> achieved = {Vector3d::Zero(), Vector3d::Zero()}, at_end = achieved;
  for (int t = 0; t < motion->num_frames(); ++t) {
    const std::size_t ft = static_cast<std::size_t>(t);
    if (!pins[0].active[ft] && !pins[1].active[ft]) continue;
    ++report->frames_changed;
    double* frame = motion->values.row(t).data();
    for (std::size_t i = 0; i < 2; ++i) {
      const Pins& pin = pins[i];
      if (!pin.active[ft]) continue;
      const Vector3d ankle = j.end.block<1, 3>(t, 3 * legs[i].tibia).transpose();
      const Vector3d correction = pin.kind[ft] == PinKind::kStart     ? Vector3d::Zero()
                                  : pin.kind[ft] == PinKind::kContact ? Vector3d(achieved[i] + pin.step[ft])
                                                                      : Vector3d(at_end[i] * pin.scale[ft]);
      const Vector3d planned = ankle + correction;
      const mocap::TwoBoneResult r = mocap::SolveTwoBone(s, chains[i], planned, o.limits, frame);
      report->unreachable += r.reachable ? 0 : 1;
      report->max_hip_change_deg = std::max(report->max_hip_change_deg, r.upper_change_deg);
      report->max_knee_change_deg = std::max(report->max_knee_change_deg, r.lower_change_deg);
      report->max_ankle_change_deg = std::max(report->max_ankle_change_deg, r.end_change_deg);
      hip_knee.push_back(std::max(r.upper_change_deg, r.lower_change_deg));
      report->max_target_miss = std::max(report->max_target_miss, (r.reached - planned).norm());
      achieved[i] = r.reached - ankle;
      achieved[i].y() = 0;
      if (pin.kind[ft] != PinKind::kRelease) at_end[i] = achieved[i];
    }
  }
  if (!hip_knee.empty()) report->p95_hip_knee_change_deg = analysis::Quantile(std::move(hip_knee), 0.95);
}

}  // namespace

LegContactMask DetectContacts(const mocap::Skeleton& s, const mocap::Motion& motion, const FootLockOptions& o) {
  const std::array<Leg, 2> legs = LegsOf(s);
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(s, motion);
  const Eigen::VectorXd ground = analysis::LocalGround(s, motion);
  return {LegContacts(j, legs[0], ground, motion.frame_time, o), LegContacts(j, legs[1], ground, motion.frame_time, o)};
}

std::array<mocap::TwoBoneChain, 2> LegChains(const mocap::Skeleton& s,
                                             const std::vector<std::pair<double, double>>& channel_ranges) {
  const std::array<Leg, 2> legs = LegsOf(s);
  std::array<mocap::TwoBoneChain, 2> chains = {mocap::MakeTwoBoneChain(s, legs[0].femur, legs[0].tibia, legs[0].foot),
                                               mocap::MakeTwoBoneChain(s, legs[1].femur, legs[1].tibia, legs[1].foot)};
  if (channel_ranges.empty()) return chains;
  if (channel_ranges.size() != static_cast<std::size_t>(s.num_channels())) {
    throw Error(ErrorKind::kUsage, "FootLockOptions.channel_ranges",
                "need one range per channel (" + std::to_string(s.num_channels()) + "), got " +
                    std::to_string(channel_ranges.size()));
  }
  for (mocap::TwoBoneChain& c : chains) {
    for (mocap::RotationDofs* d : {&c.upper_dofs, &c.lower_dofs, &c.end_dofs}) {
      for (std::size_t k = 0; k < d->limits.size(); ++k) {
        const std::pair<double, double>& r = channel_ranges[static_cast<std::size_t>(d->channel[k])];
        d->limits[k].first = std::min(d->limits[k].first, r.first);
        d->limits[k].second = std::max(d->limits[k].second, r.second);
      }
    }
  }
  return chains;
}

FootLockReport FootLock(const mocap::Skeleton& s, mocap::Motion* motion, const FootLockOptions& o,
                        const LegContactMask* contacts) {
  const std::array<Leg, 2> legs = LegsOf(s);
  const std::array<mocap::TwoBoneChain, 2> chains = LegChains(s, o.channel_ranges);
  const int ty = s.bone(0).Channel(mocap::Dof::kTy);
  if (ty < 0) throw Error(ErrorKind::kModel, s.source(), "foot lock needs the root's TY channel");

  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(s, *motion);
  const Eigen::VectorXd ground = analysis::LocalGround(s, *motion);
  const std::array<Pins, 2> pins = PinContacts(j, legs, ground, motion->frame_time, o, contacts);
  FootLockReport report;
  report.contacts = pins[0].contacts + pins[1].contacts;
  const Eigen::VectorXd drop = RootDrop(s, *motion, legs, chains, pins, j, o);
  report.max_root_drop = drop.maxCoeff();
  motion->values.col(ty) -= drop / s.metres_per_unit();
  SolveLegs(s, legs, chains, pins, j, o, motion, &report);
  return report;
}

}  // namespace mfgp::synth
