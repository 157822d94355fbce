// Motions for the tests of the checks and the motion editing: the CMU subject 02 skeleton and its
// rest pose sliding along x.
#pragma once

#include <string>

#include "mocap/amc.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "support/test_paths.h"

namespace mfgp::testing {

inline mocap::Skeleton Cmu02() { return mocap::LoadSkeleton(CmuRoot() + "/02/02.asf"); }

// The root's channel of `dof`, -1 when it has none.
inline int RootChannel(const mocap::Skeleton& s, mocap::Dof dof) { return s.bone(0).Channel(dof); }

// The rest pose sliding along x at `speed` m/s, with the root raised by `lift(t)` metres.
template <typename Lift>
mocap::Motion Sliding(const mocap::Skeleton& s, int frames, double speed, Lift lift) {
  mocap::Motion m;
  m.frame_time = 1.0 / 30;
  m.values = mocap::FrameMatrix::Zero(frames, s.num_channels());
  const double unit = s.metres_per_unit();
  for (int t = 0; t < frames; ++t) {
    m.values(t, RootChannel(s, mocap::Dof::kTx)) = speed * t * m.frame_time / unit;
    m.values(t, RootChannel(s, mocap::Dof::kTy)) = lift(t) / unit;
  }
  return m;
}

}  // namespace mfgp::testing
