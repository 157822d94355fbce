#include "mocap/kinematics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/constants.h"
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

RotationDofs BoneRotationDofs(const Bone& b) {
  RotationDofs r;
  for (std::size_t k = 0; k < b.dofs.size(); ++k) {
    if (!IsRotation(b.dofs[k])) continue;
    r.channel.push_back(b.first_channel + static_cast<int>(k));
    r.axis.push_back(DofAxis(b.dofs[k]));
    if (k < b.limits.size()) r.limits.push_back(b.limits[k]);
  }
  if (r.limits.size() != r.channel.size()) r.limits.clear();
  return r;
}

void SetDofRotation(const RotationDofs& d, const Eigen::Matrix3d& m, bool limits, double* frame) {
  const int n = static_cast<int>(d.axis.size());
  auto at = [](int i) { return static_cast<std::size_t>(i); };
  // Euler axes in matrix order (the last-listed DOF's axis first).
  std::array<int, 3> axes{};
  for (int i = 0; i < n; ++i) axes[at(i)] = d.axis[at(n - 1 - i)];
  if (n == 2) {
    axes = {axes[0], 3 - axes[0] - axes[1], axes[1]};  // the missing axis in the middle: it is dropped
  } else if (n == 1) {
    const int a = axes[0];
    axes = {(a + 1) % 3, (a + 2) % 3, a};
  }
  const Eigen::Vector3d e1 = EulerFromMatrix(m, axes);  // e[i] is the angle of axes[i]
  const Eigen::Vector3d e2(e1[0] + kPi, kPi - e1[1], e1[2] + kPi);
  std::vector<double> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& e : {e1, e2}) {
    std::vector<double> values(at(n));
    double distance = 0;
    for (int i = 0; i < n; ++i) {
      double value = 0;
      for (int j = 0; j < 3; ++j)
        if (axes[at(j)] == d.axis[at(i)]) value = e[j];
      const double current = frame[d.channel[at(i)]];
      value = current + std::remainder(value - current, kTwoPi);
      distance += std::abs(value - current);
      values[at(i)] = value;
    }
    if (n < 3)
      distance += std::abs(std::remainder(e[1], kTwoPi));  // prefer the branch where the dropped angle is small
    if (distance < best_distance) best_distance = distance, best = values;
  }
  for (int i = 0; i < n; ++i) {
    double value = best[at(i)];
    const double current = frame[d.channel[at(i)]];
    if (limits && !d.limits.empty())
      value = std::clamp(value, std::min(d.limits[at(i)].first, current), std::max(d.limits[at(i)].second, current));
    frame[d.channel[at(i)]] = value;
  }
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
