// Foot-contact cleanup ("foot lock") of a motion on an ASF skeleton, after Kovar, Schreiner &
// Gleicher, "Footskate cleanup for motion capture editing" (SCA 2002), with analytic two-bone IK:
//
// 1. Contacts, per leg: frames where the leg's lowest foot point (the ends of its foot and toes
//    bones) is within `contact_height` of the local ground (analysis::LocalGround) and moves slower
//    than `max_contact_speed`, in runs of at least `min_contact` seconds; or the contacts given
//    (a generated motion's, learned from its model's training clips: synth/contacts.h).
// 2. Pins: in a contact the leg's lowest foot point must not move horizontally. The leg's
//    correction starts at 0 and accumulates minus that point's horizontal displacement from frame
//    to frame (the point lowest at each frame, so heel-to-toe roll pivots about the point on the
//    floor; heights are left as they are). After the contact it returns to 0 linearly over
//    `blend` seconds while the foot lifts.
// 3. The ankle target of a frame is its ankle moved by the leg's correction; the foot's world
//    orientation is kept (as far as its DOFs allow), so the whole foot moves with the ankle.
// 4. Two-bone IK on the femur / tibia / foot chain per frame and leg (mocap/two_bone_ik.h): the
//    knee's hinge angle in closed form, the hip turned onto the target, the foot's world rotation
//    kept; every DOF clamped to the ASF's limits where the ASF gives them, widened to
//    `channel_ranges` (the ranges the model's training clips reach) and to the input's value.
// 5. Where a target is out of the leg's reach, the root is lowered (at most `max_root_drop`),
//    the drop smoothed over `blend` seconds; what is still out of reach is counted.
// Only the legs' femur, tibia and foot DOFs and the root's TY change.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "analysis/motion_checks.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "mocap/two_bone_ik.h"

namespace mfgp::synth {

struct FootLockOptions {
  double contact_height = 0.05;    // metres above the local ground (as analysis::SkateOptions)
  double max_contact_speed = 1.0;  // m/s over 1/30 s: a faster foot is swinging, not down
  double min_contact = 0.1;        // seconds: shorter runs are not contacts
  double blend = 0.1;              // seconds of linear ramp at each end of a contact
  double max_root_drop = 0.05;     // metres
  bool limits = true;              // clamp to the ASF's limits (off: the bare IK, for its tests)
  // Per channel of the skeleton (empty: none), a range of values the limits are widened to
  // include: the captured clips can pass the ASF's limits (CMU 08_07's hips reach 36 degrees of
  // extension against the ASF's 20), and a lock held to the ASF then lets a planted foot slide
  // where the motion needs what the captured ones did (synth::TrainingChannelRanges).
  std::vector<std::pair<double, double>> channel_ranges;
};

struct FootLockReport {
  int contacts = 0;                    // pinned contact intervals, both legs
  int frames_changed = 0;              // frames where some leg was solved
  double max_hip_change_deg = 0;       // largest change of a femur's local rotation (geodesic angle)
  double max_knee_change_deg = 0;      // of a tibia's
  double max_ankle_change_deg = 0;     // of a foot's
  double p95_hip_knee_change_deg = 0;  // 95th percentile over solved (frame, leg) of max(hip, knee)
  double max_root_drop = 0;            // metres
  int unreachable = 0;                 // (frame, leg) targets the leg could not reach even so
  double max_target_miss = 0;          // metres: largest ankle distance from its target after IK
};

using analysis::LegContactMask;

// Step 1 alone: the contacts the foot lock finds in the motion itself (low and slow). On captured
// motion, where a planted foot does not slide, this is a reliable contact label; on a generated
// motion a foot that slides faster than `max_contact_speed` is not seen as down (synth/contacts.h
// learns the contacts from the training clips instead).
LegContactMask DetectContacts(const mocap::Skeleton& skeleton, const mocap::Motion& motion,
                              const FootLockOptions& options = {});

// The left and right femur / tibia / foot chains for mocap::SolveTwoBone, each DOF's ASF limits
// widened to `channel_ranges` (one per channel, or empty; Error(kUsage) for another size).
// Error(kModel) when the skeleton lacks the legs or a tibia has not exactly one rotation DOF.
std::array<mocap::TwoBoneChain, 2> LegChains(const mocap::Skeleton& skeleton,
                                             const std::vector<std::pair<double, double>>& channel_ranges);

// Error(kModel) when the skeleton lacks lfemur/ltibia/lfoot or the r... bones, a tibia has not
// exactly one rotation DOF, or the root has no TY channel. With `contacts` (one flag per frame and
// leg) those replace step 1's detection; runs shorter than `min_contact` are still not pinned.
FootLockReport FootLock(const mocap::Skeleton& skeleton, mocap::Motion* motion, const FootLockOptions& options = {},
                        const LegContactMask* contacts = nullptr);

}  // namespace mfgp::synth
