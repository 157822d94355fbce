#include "mocap/kinematics.h"

#include "core/error.h"
#include "mocap/rotation.h"

namespace mfgp::mocap {

Eigen::Matrix3d DofRotation(const Bone& bone, const double* frame) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  for (std::size_t k = 0; k < bone.dofs.size(); ++k) {
    const Dof d = bone.dofs[k];
    if (!IsRotation(d)) continue;
    // First listed acts first: M <- R(axis, value) M.  [docs/formats.md, Rotations]
    m = AxisRotation(DofAxis(d), frame[bone.first_channel + static_cast<int>(k)]) * m;
  }
  return m;
}

Eigen::Vector3d RootTranslation(const Bone& root, const double* frame) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < root.dofs.size(); ++k) {
    if (!IsRotation(root.dofs[k])) {
      t[DofAxis(root.dofs[k])] = frame[root.first_channel + static_cast<int>(k)];
    }
  }
  return t;
}

void ForwardKinematics(const Skeleton& skeleton, const double* frame, double unit_scale, Pose* pose) {
  const int n = skeleton.num_bones();
  pose->rotation.resize(n);
  pose->start.resize(n);
  pose->end.resize(n);
  for (int b = 0; b < n; ++b) {
    const Bone& bone = skeleton.bone(b);
    const Eigen::Matrix3d local = bone.axis * DofRotation(bone, frame) * bone.axis.transpose();
    if (bone.parent < 0) {
      pose->rotation[b] = local;
      pose->start[b] = unit_scale * (skeleton.root_position() + RootTranslation(bone, frame));
    } else {
      pose->rotation[b] = pose->rotation[bone.parent] * local;
      pose->start[b] = pose->end[bone.parent];
    }
    pose->end[b] = pose->start[b] + unit_scale * (pose->rotation[b] * bone.Offset());
  }
}

JointTrajectories ComputeJointTrajectories(const Skeleton& skeleton, const Motion& motion) {
  if (motion.values.cols() != skeleton.num_channels()) {
    throw Error(ErrorKind::kUsage, motion.source,
                "motion has " + std::to_string(motion.values.cols()) + " channels, skeleton has " +
                    std::to_string(skeleton.num_channels()));
  }
  JointTrajectories out;
  const int n = skeleton.num_bones();
  out.start.resize(motion.num_frames(), 3 * n);
  out.end.resize(motion.num_frames(), 3 * n);
  Pose pose;
  for (int f = 0; f < motion.num_frames(); ++f) {
    ForwardKinematics(skeleton, motion.values.row(f).data(), skeleton.metres_per_unit(), &pose);
    for (int b = 0; b < n; ++b) {
      out.start.block<1, 3>(f, 3 * b) = pose.start[b].transpose();
      out.end.block<1, 3>(f, 3 * b) = pose.end[b].transpose();
    }
  }
  return out;
}

}  // namespace mfgp::mocap
