#include "synth/foot_lock.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "analysis/motion_checks.h"
#include "core/constants.h"
#include "core/error.h"
#include "mocap/kinematics.h"
#include "mocap/rotation.h"

namespace mfgp::synth {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct Leg {
  int femur = -1, tibia = -1, foot = -1, toes = -1;  // bone indices (toes: -1 when absent)
};

int Bone(const mocap::Skeleton& s, const std::string& name) {
  const int b = s.BoneIndex(name);
  if (b < 0) throw Error(ErrorKind::kModel, s.source(), "foot lock needs the bone " + name);
  return b;
}

// The rotation DOFs of a bone: channel index and axis, in listed order.
struct RotationDofs {
  std::vector<int> channel, axis;
  std::vector<std::pair<double, double>> limits;  // radians; empty when the ASF gives none
};
RotationDofs Rotations(const mocap::Bone& b) {
  RotationDofs r;
  for (std::size_t k = 0; k < b.dofs.size(); ++k) {
    if (!mocap::IsRotation(b.dofs[k])) continue;
    r.channel.push_back(b.first_channel + static_cast<int>(k));
    r.axis.push_back(mocap::DofAxis(b.dofs[k]));
    if (k < b.limits.size()) r.limits.push_back(b.limits[k]);
  }
  if (r.limits.size() != r.channel.size()) r.limits.clear();
  return r;
}

// The equivalent of `angle` (mod 2 pi) nearest to `reference`.
double Nearest(double angle, double reference) { return reference + std::remainder(angle - reference, kTwoPi); }

// Writes M (the bone's DOF rotation) into its channels: the DOFs act first-listed first, so
// M = R(axis_n) ... R(axis_1); with fewer than three DOFs the missing axis is decomposed and dropped.
void SetDofRotation(const RotationDofs& d, const Matrix3d& m, bool limits, double* frame) {
  const int n = static_cast<int>(d.axis.size());
  std::array<int, 3> axes{};
  for (int i = 0; i < n; ++i) axes[static_cast<std::size_t>(i)] = d.axis[static_cast<std::size_t>(n - 1 - i)];
  if (n == 2) {
    // Put the missing axis in the middle (it is the one dropped).
    axes = {axes[0], 3 - axes[0] - axes[1], axes[1]};
  } else if (n == 1) {
    const int a = axes[0];
    axes = {(a + 1) % 3, (a + 2) % 3, a};
  }
  // Both Euler branches, (a, b, c) and (a + pi, pi - b, c + pi), each angle taken nearest to the
  // channel's current value; the branch nearer the current pose wins (the principal branch alone
  // would flip a hip flexed past 90 degrees, and its limits would then clamp it wrongly).
  const Vector3d e1 = mocap::EulerFromMatrix(m, axes);  // e[i] is the angle of axes[i]
  const Vector3d e2(e1[0] + kPi, kPi - e1[1], e1[2] + kPi);
  std::vector<double> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Vector3d& e : {e1, e2}) {
    std::vector<double> values(static_cast<std::size_t>(n));
    double distance = 0;
    for (int i = 0; i < n; ++i) {
      const int axis = d.axis[static_cast<std::size_t>(i)];
      double value = 0;
      for (int j = 0; j < 3; ++j)
        if (axes[static_cast<std::size_t>(j)] == axis) value = e[j];
      const double current = frame[d.channel[static_cast<std::size_t>(i)]];
      value = Nearest(value, current);
      distance += std::abs(value - current);
      values[static_cast<std::size_t>(i)] = value;
    }
    if (n < 3)
      distance += std::abs(std::remainder(e[1], kTwoPi));  // the dropped angle: prefer the branch where it is small
    if (distance < best_distance) best_distance = distance, best = values;
  }
  for (int i = 0; i < n; ++i) {
    double value = best[static_cast<std::size_t>(i)];
    if (limits && !d.limits.empty()) {
      // The ASF's limits, widened to the input's own value where the input already exceeds them
      // (captured CMU motion does): the IK never takes a DOF further outside than it was.
      const double current = frame[d.channel[static_cast<std::size_t>(i)]];
      value = std::clamp(value, std::min(d.limits[static_cast<std::size_t>(i)].first, current),
                         std::max(d.limits[static_cast<std::size_t>(i)].second, current));
    }
    frame[d.channel[static_cast<std::size_t>(i)]] = value;
  }
}

double RotationAngleDeg(const Matrix3d& a, const Matrix3d& b) {
  return mocap::RadToDeg(Eigen::AngleAxisd(a * b.transpose()).angle());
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

// Largest |w + R_e(theta) u| over theta: sqrt(|w|^2 + |u|^2 + 2 (A + sqrt(B^2 + C^2))).
struct Hinge {
  double a = 0, b = 0, c = 0, base = 0;  // |w + R u|^2 = base + 2 (a + b cos + c sin)
  double Reach() const { return std::sqrt(std::max(0.0, base + 2 * (a + std::hypot(b, c)))); }
};
Hinge HingeOf(const Vector3d& w, const Vector3d& u, const Vector3d& e) {
  Hinge h;
  h.a = w.dot(e) * e.dot(u);
  h.b = w.dot(u) - h.a;
  h.c = w.dot(e.cross(u));
  h.base = w.squaredNorm() + u.squaredNorm();
  return h;
}

// What the IK needs of one leg, fixed by the skeleton.
struct Chain {
  RotationDofs femur, tibia, foot;
  Vector3d w, u, e;  // femur and tibia vectors (metres) and the knee's hinge axis, rest frame
  Hinge hinge;
  double reach = 0;  // 0.999 of the longest hip -> ankle distance the knee allows
};
Chain ChainOf(const mocap::Skeleton& s, const Leg& leg) {
  Chain c;
  c.femur = Rotations(s.bone(leg.femur));
  c.tibia = Rotations(s.bone(leg.tibia));
  c.foot = Rotations(s.bone(leg.foot));
  const double unit = s.metres_per_unit();
  c.w = s.bone(leg.femur).Offset() * unit;
  c.u = s.bone(leg.tibia).Offset() * unit;
  c.e = s.bone(leg.tibia).axis.col(c.tibia.axis[0]);  // C e_axis: the tibia's DOF axis in the rest frame
  c.hinge = HingeOf(c.w, c.u, c.e);
  c.reach = 0.999 * c.hinge.Reach();
  return c;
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
    if (Rotations(s.bone(legs[i].tibia)).channel.size() != 1)
      throw Error(ErrorKind::kModel, s.source(), "foot lock needs a one-DOF (hinge) " + p + "tibia");
  }
  return legs;
}

}  // namespace

LegContactMask DetectContacts(const mocap::Skeleton& s, const mocap::Motion& motion, const FootLockOptions& o) {
  const std::array<Leg, 2> legs = LegsOf(s);
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(s, motion);
  const Eigen::VectorXd ground = analysis::LocalGround(s, motion);
  return {LegContacts(j, legs[0], ground, motion.frame_time, o), LegContacts(j, legs[1], ground, motion.frame_time, o)};
}

FootLockReport FootLock(const mocap::Skeleton& s, mocap::Motion* motion, const FootLockOptions& o,
                        const LegContactMask* contacts) {
  const std::array<Leg, 2> legs = LegsOf(s);
  const std::array<Chain, 2> chains = {ChainOf(s, legs[0]), ChainOf(s, legs[1])};
  const mocap::Bone& root = s.bone(0);
  const int ty = root.Channel(mocap::Dof::kTy);
  if (ty < 0) throw Error(ErrorKind::kModel, s.source(), "foot lock needs the root's TY channel");

  const double unit = s.metres_per_unit();
  const int n = motion->num_frames();
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(s, *motion);
  const Eigen::VectorXd ground = analysis::LocalGround(s, *motion);
  std::array<Pins, 2> pins;
  FootLockReport report;
  for (int i = 0; i < 2; ++i) {
    const std::size_t leg = static_cast<std::size_t>(i);
    if (contacts != nullptr && (*contacts)[leg].size() != static_cast<std::size_t>(n)) {
      throw Error(ErrorKind::kUsage, "",
                  "foot lock: " + std::to_string((*contacts)[leg].size()) + " contact flags for a motion of " +
                      std::to_string(n) + " frames");
    }
    const std::vector<bool> down =
        contacts != nullptr ? (*contacts)[leg] : LegContacts(j, legs[leg], ground, motion->frame_time, o);
    pins[leg] = LegPins(down, motion->frame_time, j, legs[leg], o);
    report.contacts += pins[leg].contacts;
  }

  // The input's ankle, and the planned target: the ankle moved by its leg's correction.
  auto ankle = [&](int i, int t) {
    return Vector3d(j.end.block<1, 3>(t, 3 * legs[static_cast<std::size_t>(i)].tibia).transpose());
  };
  auto target = [&](int i, int t) {
    return Vector3d(ankle(i, t) + pins[static_cast<std::size_t>(i)].offset[static_cast<std::size_t>(t)]);
  };

  // Root drops where a target is out of reach: |target - (hip - drop y)| = 0.999 reach.
  const double drop_cap = o.max_root_drop;
  Eigen::VectorXd drop = Eigen::VectorXd::Zero(n);
  mocap::Pose pose;
  for (int t = 0; t < n; ++t) {
    mocap::ForwardKinematics(s, motion->values.row(t).data(), unit, &pose);
    for (int i = 0; i < 2; ++i) {
      if (!pins[i].active[static_cast<std::size_t>(t)]) continue;
      const double r = chains[static_cast<std::size_t>(i)].reach;
      const Vector3d q = target(i, t) - pose.start[static_cast<std::size_t>(legs[static_cast<std::size_t>(i)].femur)];
      if (q.norm() <= r) continue;
      const double disc = q.y() * q.y() - q.squaredNorm() + r * r;
      const double need = disc >= 0 ? -q.y() - std::sqrt(disc) : drop_cap;
      drop(t) = std::max(drop(t), std::clamp(need, 0.0, drop_cap));
    }
  }
  // Smoothed: a moving maximum then a moving average over the blend, so the root does not pop.
  const int ramp = std::max(1, static_cast<int>(std::lround(o.blend / motion->frame_time)));
  Eigen::VectorXd widened = drop;
  for (int t = 0; t < n; ++t)
    for (int k = std::max(0, t - ramp); k <= std::min(n - 1, t + ramp); ++k) widened(t) = std::max(widened(t), drop(k));
  for (int t = 0; t < n; ++t) {
    const int a = std::max(0, t - ramp), b = std::min(n - 1, t + ramp);
    drop(t) = widened.segment(a, b - a + 1).mean();
  }
  report.max_root_drop = drop.maxCoeff();
  motion->values.col(ty) -= drop / unit;

  std::vector<double> hip_knee;
  std::array<Vector3d, 2> achieved = {Vector3d::Zero(), Vector3d::Zero()}, at_end = achieved;
  for (int t = 0; t < n; ++t) {
    if (!pins[0].active[static_cast<std::size_t>(t)] && !pins[1].active[static_cast<std::size_t>(t)]) continue;
    ++report.frames_changed;
    double* frame = motion->values.row(t).data();
    for (int i = 0; i < 2; ++i) {
      if (!pins[i].active[static_cast<std::size_t>(t)]) continue;
      const Leg& leg = legs[static_cast<std::size_t>(i)];
      mocap::ForwardKinematics(s, frame, unit, &pose);
      const Chain& chain = chains[static_cast<std::size_t>(i)];
      const mocap::Bone& fem = s.bone(leg.femur);
      const mocap::Bone& foot = s.bone(leg.foot);
      const RotationDofs &fem_dofs = chain.femur, &tib_dofs = chain.tibia, &foot_dofs = chain.foot;
      const Matrix3d parent = pose.rotation[static_cast<std::size_t>(fem.parent)];
      const Matrix3d femur_world = pose.rotation[static_cast<std::size_t>(leg.femur)];
      const Matrix3d foot_world = pose.rotation[static_cast<std::size_t>(leg.foot)];
      const Matrix3d old_femur_local = parent.transpose() * femur_world;
      const Matrix3d old_tibia_local = femur_world.transpose() * pose.rotation[static_cast<std::size_t>(leg.tibia)];
      const Matrix3d old_foot_local = pose.rotation[static_cast<std::size_t>(leg.tibia)].transpose() * foot_world;
      const Vector3d hip = pose.start[static_cast<std::size_t>(leg.femur)];
      // The goal follows what the IK achieved on the previous frame (so a limit that holds the
      // foot back lets it slide smoothly instead of jumping back to the plan).
      const Pins& pin = pins[static_cast<std::size_t>(i)];
      const std::size_t ft = static_cast<std::size_t>(t);
      const Vector3d correction = pin.kind[ft] == PinKind::kStart     ? Vector3d::Zero()
                                  : pin.kind[ft] == PinKind::kContact ? Vector3d(achieved[i] + pin.step[ft])
                                                                      : Vector3d(at_end[i] * pin.scale[ft]);
      const Vector3d planned = ankle(i, t) + correction;
      Vector3d goal = planned;
      const Vector3d &w = chain.w, &u = chain.u, &e = chain.e;
      // Knee [Rodrigues]: |w + R_e(theta) u|^2 = base + 2 (A + B cos theta + C sin theta) = d^2.
      const Hinge& h = chain.hinge;
      const double reach = chain.reach;
      if ((goal - hip).norm() > reach) {
        ++report.unreachable;
        goal = hip + (goal - hip).normalized() * reach;
      }
      const double d = (goal - hip).norm();
      const double k = (d * d - h.base) / 2 - h.a, amplitude = std::hypot(h.b, h.c);
      const double phi = std::atan2(h.c, h.b);
      const double spread = std::acos(std::clamp(amplitude > 0 ? k / amplitude : 1.0, -1.0, 1.0));
      // The tibia's local rotation is C R(theta) C^T about its DOF axis: in world-rest terms, a
      // rotation by theta about e = C e_axis.
      double& knee = frame[tib_dofs.channel[0]];
      // theta = phi is the straight (longest) leg; keep the knee on its side of it, so it bends the
      // way it bent (the nearer of the two solutions can be the hyperextended one).
      const double bend = std::remainder(knee - phi, kTwoPi) >= 0 ? 1.0 : -1.0;
      double theta = Nearest(phi + bend * spread, knee);
      if (o.limits && !tib_dofs.limits.empty()) {
        theta = std::clamp(theta, std::min(tib_dofs.limits[0].first, knee), std::max(tib_dofs.limits[0].second, knee));
      }
      knee = theta;
      const Matrix3d tibia_local = Eigen::AngleAxisd(theta, e).toRotationMatrix();
      // Hip: the smallest rotation taking the new hip->ankle onto hip->goal, applied in the world.
      const Vector3d reach_now = femur_world * (w + tibia_local * u);
      const Matrix3d turn = Eigen::Quaterniond::FromTwoVectors(reach_now, goal - hip).toRotationMatrix();
      const Matrix3d new_femur_world = turn * femur_world;
      SetDofRotation(fem_dofs, fem.axis.transpose() * (parent.transpose() * new_femur_world) * fem.axis, o.limits,
                     frame);
      // Foot: keep its world rotation.
      mocap::ForwardKinematics(s, frame, unit, &pose);
      const Matrix3d tibia_world = pose.rotation[static_cast<std::size_t>(leg.tibia)];
      SetDofRotation(foot_dofs, foot.axis.transpose() * (tibia_world.transpose() * foot_world) * foot.axis, o.limits,
                     frame);
      // What changed, and how far the ankle ended from its goal (limits can keep it off).
      mocap::ForwardKinematics(s, frame, unit, &pose);
      const Matrix3d fw = pose.rotation[static_cast<std::size_t>(leg.femur)];
      const double hip_change = RotationAngleDeg(parent.transpose() * fw, old_femur_local);
      const double knee_change =
          RotationAngleDeg(fw.transpose() * pose.rotation[static_cast<std::size_t>(leg.tibia)], old_tibia_local);
      const double ankle_change = RotationAngleDeg(pose.rotation[static_cast<std::size_t>(leg.tibia)].transpose() *
                                                       pose.rotation[static_cast<std::size_t>(leg.foot)],
                                                   old_foot_local);
      report.max_hip_change_deg = std::max(report.max_hip_change_deg, hip_change);
      report.max_knee_change_deg = std::max(report.max_knee_change_deg, knee_change);
      report.max_ankle_change_deg = std::max(report.max_ankle_change_deg, ankle_change);
      hip_knee.push_back(std::max(hip_change, knee_change));
      report.max_target_miss =
          std::max(report.max_target_miss, (pose.end[static_cast<std::size_t>(leg.tibia)] - planned).norm());
      achieved[i] = pose.end[static_cast<std::size_t>(leg.tibia)] - ankle(i, t);
      achieved[i].y() = 0;
      if (pin.kind[ft] != PinKind::kRelease) at_end[i] = achieved[i];
    }
  }
  if (!hip_knee.empty()) report.p95_hip_knee_change_deg = analysis::Quantile(std::move(hip_knee), 0.95);
  return report;
}

}  // namespace mfgp::synth
