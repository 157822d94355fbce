#include "synth/motion_edit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "mocap/kinematics.h"

namespace mfgp::synth {

void PlaceOnGround(const mocap::Skeleton& skeleton, double ground, mocap::Motion* motion,
                   const analysis::SkateOptions& options) {
  const mocap::Bone& root = skeleton.bone(0);
  const int ty = root.Channel(mocap::Dof::kTy);
  if (ty < 0)
    throw Error(ErrorKind::kModel, skeleton.source(), "the root has no TY channel to place the motion on the ground");
  const Eigen::VectorXd local = analysis::LocalGround(skeleton, *motion, options);
  motion->values.col(ty).array() += (ground - local.array()) / skeleton.metres_per_unit();
}

RootFromFeetReport RootFromFeet(const mocap::Skeleton& skeleton, mocap::Motion* motion,
                                const analysis::SkateOptions& options, const analysis::LegContactMask* contacts) {
  const mocap::Bone& root = skeleton.bone(0);
  const int tx = root.Channel(mocap::Dof::kTx), tz = root.Channel(mocap::Dof::kTz);
  if (tx < 0 || tz < 0)
    throw Error(ErrorKind::kModel, skeleton.source(), "the root has no TX and TZ channels to move it with the feet");
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(skeleton, *motion);
  const std::vector<int> feet = analysis::FootBones(skeleton, options);
  const Eigen::VectorXd ground = analysis::LocalGround(skeleton, *motion, options);
  RootFromFeetReport r;
  r.speed_before = analysis::RootSpeed(j, motion->frame_time);
  // shift(t + 1) = shift(t) - (p_b(t + 1) - p_b(t)) while b, the lowest point at t, is in contact:
  // the moved motion's p_b then does not move from t to t + 1 (the whole body moves with the root).
  double sx = 0, sz = 0;
  const double unit = skeleton.metres_per_unit();
  std::array<std::vector<int>, 2> legs;
  if (contacts != nullptr) {
    legs = analysis::LegFootBones(skeleton, options);
    for (const std::vector<bool>& d : *contacts) {
      if (d.size() != static_cast<std::size_t>(motion->num_frames()))
        throw Error(ErrorKind::kUsage, "",
                    "RootFromFeet: " + std::to_string(d.size()) + " contact flags for a motion of " +
                        std::to_string(motion->num_frames()) + " frames");
    }
  }
  for (int t = 0; t + 1 < motion->num_frames(); ++t) {
    // The displacement of point b from t to t + 1, and how many legs' points are averaged.
    double dx = 0, dz = 0;
    int down = 0;
    auto add = [&](int b) {
      dx += j.end(t + 1, 3 * b) - j.end(t, 3 * b);
      dz += j.end(t + 1, 3 * b + 2) - j.end(t, 3 * b + 2);
      ++down;
    };
    if (contacts == nullptr) {
      int b = feet[0];  // the lowest foot point at t
      for (int q : feet) b = j.end(t, 3 * q + 1) < j.end(t, 3 * b + 1) ? q : b;
      if (j.end(t, 3 * b + 1) - ground(t) < options.contact_height &&
          j.end(t + 1, 3 * b + 1) - ground(t + 1) < options.contact_height)
        add(b);
    } else {
      for (std::size_t leg = 0; leg < 2; ++leg) {
        if (!(*contacts)[leg][static_cast<std::size_t>(t)] || !(*contacts)[leg][static_cast<std::size_t>(t + 1)])
          continue;
        int b = legs[leg][0];
        for (int q : legs[leg]) b = j.end(t, 3 * q + 1) < j.end(t, 3 * b + 1) ? q : b;
        add(b);
      }
    }
    if (down > 0) {
      sx -= dx / down;
      sz -= dz / down;
      ++r.pinned_pairs;
    }
    motion->values(t + 1, tx) += sx / unit;
    motion->values(t + 1, tz) += sz / unit;
    r.max_offset = std::max(r.max_offset, std::hypot(sx, sz));
  }
  r.speed_after = analysis::RootSpeed(mocap::ComputeJointTrajectories(skeleton, *motion), motion->frame_time);
  return r;
}

}  // namespace mfgp::synth
