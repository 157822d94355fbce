#include "mocap/two_bone_ik.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/constants.h"
#include "core/error.h"
#include "mocap/rotation.h"

namespace mfgp::mocap {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

double RotationAngleDeg(const Matrix3d& a, const Matrix3d& b) {
  return RadToDeg(Eigen::AngleAxisd(a * b.transpose()).angle());
}

// The equivalent of `angle` (mod 2 pi) nearest to `reference`.
double Nearest(double angle, double reference) { return reference + std::remainder(angle - reference, kTwoPi); }

}  // namespace

double Hinge::Reach() const { return std::sqrt(std::max(0.0, base + 2 * (a + std::hypot(b, c)))); }

Hinge HingeOf(const Vector3d& w, const Vector3d& u, const Vector3d& e) {
  Hinge h;
  h.a = w.dot(e) * e.dot(u);
  h.b = w.dot(u) - h.a;
  h.c = w.dot(e.cross(u));
  h.base = w.squaredNorm() + u.squaredNorm();
  return h;
}

TwoBoneChain MakeTwoBoneChain(const Skeleton& s, int upper, int lower, int end) {
  TwoBoneChain c;
  c.upper = upper;
  c.lower = lower;
  c.end = end;
  c.upper_dofs = BoneRotationDofs(s.bone(upper));
  c.lower_dofs = BoneRotationDofs(s.bone(lower));
  c.end_dofs = BoneRotationDofs(s.bone(end));
  if (c.lower_dofs.channel.size() != 1)
    throw Error(ErrorKind::kModel, s.source(), "two-bone IK needs a one-DOF (hinge) " + s.bone(lower).name);
  const double unit = s.metres_per_unit();
  c.w = s.bone(upper).Offset() * unit;
  c.u = s.bone(lower).Offset() * unit;
  c.e = s.bone(lower).axis.col(c.lower_dofs.axis[0]);  // C e_axis: the hinge DOF's axis in the rest frame
  c.hinge = HingeOf(c.w, c.u, c.e);
  c.reach = 0.999 * c.hinge.Reach();
  return c;
}

TwoBoneResult SolveTwoBone(const Skeleton& s, const TwoBoneChain& chain, const Vector3d& target, bool limits,
                           double* frame) {
  const double unit = s.metres_per_unit();
  Pose pose;
  ForwardKinematics(s, frame, unit, &pose);
  const Bone& upper = s.bone(chain.upper);
  const Bone& end = s.bone(chain.end);
  const auto at = [](int b) { return static_cast<std::size_t>(b); };
  const Matrix3d parent = pose.rotation[at(upper.parent)];
  const Matrix3d upper_world = pose.rotation[at(chain.upper)];
  const Matrix3d end_world = pose.rotation[at(chain.end)];
  const Matrix3d old_upper_local = parent.transpose() * upper_world;
  const Matrix3d old_lower_local = upper_world.transpose() * pose.rotation[at(chain.lower)];
  const Matrix3d old_end_local = pose.rotation[at(chain.lower)].transpose() * end_world;
  const Vector3d start = pose.start[at(chain.upper)];
  TwoBoneResult r;
  Vector3d goal = target;
  if ((goal - start).norm() > chain.reach) {
    r.reachable = false;
    goal = start + (goal - start).normalized() * chain.reach;
  }
  // Hinge [Rodrigues]: base + 2 (A + B cos theta + C sin theta) = d^2.
  const Hinge& h = chain.hinge;
  const double d = (goal - start).norm();
  const double k = (d * d - h.base) / 2 - h.a, amplitude = std::hypot(h.b, h.c);
  const double phi = std::atan2(h.c, h.b);
  const double spread = std::acos(std::clamp(amplitude > 0 ? k / amplitude : 1.0, -1.0, 1.0));
  // The lower bone's local rotation is C R(theta) C^T about its DOF axis: in world-rest terms, a
  // rotation by theta about e = C e_axis. theta = phi is the straight (longest) chain; keep the
  // hinge on its side of it, so it bends the way it bent (the nearer of the two solutions can be
  // the hyperextended one).
  double& hinge = frame[chain.lower_dofs.channel[0]];
  const double bend = std::remainder(hinge - phi, kTwoPi) >= 0 ? 1.0 : -1.0;
  double theta = Nearest(phi + bend * spread, hinge);
  if (limits && !chain.lower_dofs.limits.empty()) {
    theta = std::clamp(theta, std::min(chain.lower_dofs.limits[0].first, hinge),
                       std::max(chain.lower_dofs.limits[0].second, hinge));
  }
  hinge = theta;
  const Matrix3d lower_local = Eigen::AngleAxisd(theta, chain.e).toRotationMatrix();
  // Upper: the smallest rotation taking the new start->end onto start->goal, applied in the world.
  const Vector3d reach_now = upper_world * (chain.w + lower_local * chain.u);
  const Matrix3d turn = Eigen::Quaterniond::FromTwoVectors(reach_now, goal - start).toRotationMatrix();
  const Matrix3d new_upper_world = turn * upper_world;
  SetDofRotation(chain.upper_dofs, upper.axis.transpose() * (parent.transpose() * new_upper_world) * upper.axis, limits,
                 frame);
  // End bone: keep its world rotation.
  ForwardKinematics(s, frame, unit, &pose);
  const Matrix3d lower_world = pose.rotation[at(chain.lower)];
  SetDofRotation(chain.end_dofs, end.axis.transpose() * (lower_world.transpose() * end_world) * end.axis, limits,
                 frame);
  // What changed, and where the chain's end is now (limits can keep it off the goal).
  ForwardKinematics(s, frame, unit, &pose);
  const Matrix3d uw = pose.rotation[at(chain.upper)];
  r.upper_change_deg = RotationAngleDeg(parent.transpose() * uw, old_upper_local);
  r.lower_change_deg = RotationAngleDeg(uw.transpose() * pose.rotation[at(chain.lower)], old_lower_local);
  r.end_change_deg =
      RotationAngleDeg(pose.rotation[at(chain.lower)].transpose() * pose.rotation[at(chain.end)], old_end_local);
  r.reached = pose.end[at(chain.lower)];
  return r;
}

}  // namespace mfgp::mocap
