// A swing-phase clearance constraint (issue 27's first suggested fix): while a leg swings, its
// ankle stays at least as high above the motion's lowest ankle height as the real clips' ankles are
// at the same time before their next contact. Where it is lower, two-bone IK on the femur / tibia /
// foot chain (mocap/two_bone_ik.h) lifts the ankle straight up to that height, keeping its
// horizontal position and the foot's world rotation. Frames in contact are left as they are, so
// every contact starts at the same frame.
//
// The floor comes from real motion (ClearanceFloor): per time before a contact onset, up to
// `window` seconds, a low percentile over the real onsets of the ankle's height above its clip's
// lowest ankle height; further from a contact, that percentile of the swinging ankle's heights.
// Heights are the ankle joints' (the ends of the tibias: `lfoot`, `rfoot` in BVH), as in
// analysis/landing.h.
#pragma once

#include <utility>
#include <vector>

#include "analysis/motion_checks.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::synth {

struct ClearanceFloor {
  double frame_time = 0;             // seconds between the entries of before_onset
  std::vector<double> before_onset;  // metres; entry k: (k + 1) frames before an onset
  double swing = 0;                  // metres: further than before_onset reaches
  int onsets = 0;                    // real onsets measured
  // The floor at `seconds` before the next onset (linear between entries; +inf: swing).
  double At(double seconds) const;
};

// The floor of real clips at their own contacts (each motion's contacts: one flag per frame and
// leg, e.g. DetectContacts): the `percentile` (0..1) over onsets at each frame before them, up to
// `window` seconds, and over the other swinging frames. The clips must share one frame time.
// Error(kUsage) without any onset.
ClearanceFloor MeasureClearanceFloor(const mocap::Skeleton& skeleton, const std::vector<mocap::Motion>& clips,
                                     const std::vector<analysis::LegContactMask>& contacts, double percentile,
                                     double window = 1.0 / 3.0);

struct SwingClearanceReport {
  int frames_lifted = 0;  // (frame, leg) pairs lifted
  double max_lift = 0;    // metres
  double max_miss = 0;    // metres: largest distance of a lifted ankle from its goal (limits, reach)
  double max_hip_change_deg = 0, max_knee_change_deg = 0;
};

// Lifts `motion`'s swinging ankles to `floor` (one contact flag per frame and leg in `contacts`;
// a frame after a leg's last contact is measured against the swing floor). `channel_ranges`: as
// FootLockOptions (empty: the ASF's limits alone). Error(kModel) when the skeleton lacks the legs.
SwingClearanceReport SwingClearance(const mocap::Skeleton& skeleton, mocap::Motion* motion,
                                    const analysis::LegContactMask& contacts, const ClearanceFloor& floor,
                                    const std::vector<std::pair<double, double>>& channel_ranges = {});

}  // namespace mfgp::synth
