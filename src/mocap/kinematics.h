// Forward kinematics of an ASF skeleton (docs/formats.md, Rotations):
//   M = rotation of the bone's DOFs, first-listed acting first (dof rx ry rz: Rz Ry Rx);
//   L(b) = C M C^T;  R(b) = R(parent) L(b);  end(b) = start(b) + R(b) direction length;
//   start(b) = end(parent); root: R = C M C^T, position = position + (TX, TY, TZ).
#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::mocap {

struct Pose {
  std::vector<Eigen::Matrix3d> rotation;  // world rotation R(b) per bone
  std::vector<Eigen::Vector3d> start;     // bone start (BVH joint position)
  std::vector<Eigen::Vector3d> end;       // bone end
};

// M of a bone from one frame's channel values (rotation DOFs only; translations ignored).
Eigen::Matrix3d DofRotation(const Bone& bone, const double* frame);

// The rotation DOFs of a bone, in listed order: channel index, axis (0 X, 1 Y, 2 Z) and the ASF's
// limits in radians (empty when the ASF gives none for some rotation DOF).
struct RotationDofs {
  std::vector<int> channel, axis;
  std::vector<std::pair<double, double>> limits;
};
RotationDofs BoneRotationDofs(const Bone& bone);

// The inverse of DofRotation: writes M into the bone's rotation channels of `frame`. The DOFs act
// first-listed first, M = R(axis_n) ... R(axis_1); with fewer than three DOFs the missing axis is
// decomposed and dropped. Of the two Euler branches, (a, b, c) and (a + pi, pi - b, c + pi), each
// angle taken nearest (mod 2 pi) to the channel's current value, the one nearer the current pose
// wins (the principal branch alone would flip a hip flexed past 90 degrees). With `limits`, each
// value is clamped to the ASF's limits widened to the current value where it already exceeds them.
void SetDofRotation(const RotationDofs& dofs, const Eigen::Matrix3d& m, bool limits, double* frame);

// Root translation (TX, TY, TZ) of a frame, in file units (zero for channels the root lacks).
Eigen::Vector3d RootTranslation(const Bone& root, const double* frame);

// Positions scaled by `unit_scale` (skeleton.metres_per_unit() for metres, 1 for file units).
void ForwardKinematics(const Skeleton& skeleton, const double* frame, double unit_scale, Pose* pose);

// Bone start and end positions of every frame in metres: rows = frames, columns = 3 per bone
// (x, y, z), bones in skeleton order.
struct JointTrajectories {
  Eigen::MatrixXd start;
  Eigen::MatrixXd end;
};
JointTrajectories ComputeJointTrajectories(const Skeleton& skeleton, const Motion& motion);

}  // namespace mfgp::mocap
