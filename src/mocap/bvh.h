// BVH export of an ASF skeleton and motion (docs/formats.md, BVH).
//
// One joint per ASF bone, named after it and placed at the bone's start; OFFSET = the parent
// bone's direction * length (children of the root: 0); leaves get an End Site at their own
// direction * length. The root carries Xposition Yposition Zposition (root position + TX TY TZ)
// and three rotations; every other joint three rotations, the Euler decomposition of its local
// rotation C M C^T in the chosen order (1- and 2-DOF bones too, as C is not the identity).
// Angles in degrees, unwrapped over time so that no channel jumps by 360.
#pragma once

#include <array>
#include <string>

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::mocap {

struct BvhOptions {
  std::array<int, 3> rotation_order = {2, 1, 0};  // "Zrotation Yrotation Xrotation"
  bool metres = true;                             // false: the ASF's own length units
  int precision = 6;                              // decimals of every number written
};

std::string FormatBvh(const Skeleton& skeleton, const Motion& motion, const BvhOptions& options);
// Written atomically (core/atomic_file.h).
void WriteBvh(const std::string& path, const Skeleton& skeleton, const Motion& motion, const BvhOptions& options);

}  // namespace mfgp::mocap
