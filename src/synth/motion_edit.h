// Motion editing after synthesis: the motion put on the floor, and its root's horizontal travel
// made to follow its feet. Measured with the foot points and the local ground of
// analysis/motion_checks.h.
#pragma once

#include "analysis/motion_checks.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::synth {

// Shifts the root translation vertically, frame by frame, so that the local ground is at `ground`
// metres (for a periodic motion: one shift, the lowest foot point of the motion on the floor).
void PlaceOnGround(const mocap::Skeleton& skeleton, double ground, mocap::Motion* motion,
                   const analysis::SkateOptions& options = {});

// The root's horizontal travel made to follow the feet: from frame t to t + 1, while the lowest foot
// point (analysis::FootSkate's contact rule, with k = 1 frame) is in contact, the root's horizontal translation
// from t + 1 on is moved back by that point's horizontal displacement, so the point stays where it
// is; in flight the root keeps its own velocity. The travel speed is then stride length x cadence
// of the motion's own legs. Heights, rotations and every joint angle are unchanged.
struct RootFromFeetReport {
  int pinned_pairs = 0;     // frame pairs whose displacement was taken from the feet
  double speed_before = 0;  // m/s, the root's horizontal path over time, as given
  double speed_after = 0;   // m/s, after
  double max_offset = 0;    // metres: the largest horizontal move of a frame's root
};
// With `contacts` (one flag per frame and leg, e.g. synth/contacts.h's learned ones) those decide
// instead: from t to t + 1 the root follows the lowest foot point of the leg that is down at both,
// the mean of the two legs' displacements when both are.
RootFromFeetReport RootFromFeet(const mocap::Skeleton& skeleton, mocap::Motion* motion,
                                const analysis::SkateOptions& options = {},
                                const analysis::LegContactMask* contacts = nullptr);

}  // namespace mfgp::synth
