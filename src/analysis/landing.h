// How feet land: the ankle's height and horizontal speed as it comes down into each contact, the
// speed of an ankle that is near the floor, the stride length and how long each leg is down.
// Measured on the ankle joints (the start of the `lfoot` / `rfoot` bones, the BVH joints of those
// names), from the joint positions of the motion itself, at the contacts the caller gives (a
// captured clip's detected ones, synth::DetectContacts; a generated motion's learned ones,
// synth/contacts.h).
//
// A person's landing ankle comes down from above and stops: by the time it is near the floor it
// barely moves. A foot that skims the floor into its contact is low while still fast; the low-ankle
// speed catches that, and the approach profile shows where in the last frames it happens.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "analysis/motion_checks.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::analysis {

struct LandingOptions {
  std::array<std::string, 2> ankles = {"lfoot", "rfoot"};  // bones whose start is the ankle, left and right leg
  double low_band = 0.05;        // metres above the motion's lowest ankle height: "near the floor"
  double interval = 1.0 / 30.0;  // seconds between the two positions of a speed (as SkateOptions)
  double approach = 1.0 / 3;     // seconds before a contact in the approach profile (10 frames at 30 Hz)
  double last = 0.1;             // seconds before a contact in approach_speed (3 frames at 30 Hz)
};

struct LandingReport {
  // Median over frames of the lower ankle's horizontal speed |p_xz(t+k) - p_xz(t)| / (k frame_time)
  // where that ankle is within low_band of the motion's lowest ankle height (m/s). NaN: no frame.
  double low_ankle_speed = 0;
  std::vector<double> low_speeds;  // per low frame
  // Per contact onset (a frame where a leg is down and was not at the frame before, with at least
  // A = round(approach / frame_time) frames before it): the landing ankle's height above the
  // motion's lowest ankle height and its horizontal speed at tau = 1..A frames before the onset,
  // averaged over onsets (index tau - 1). Empty when no onset qualifies.
  std::vector<double> approach_height, approach_speed_profile;
  // Mean over onsets of the ankle's mean horizontal speed over the last round(last / frame_time)
  // frames before the onset (m/s); NaN when no onset qualifies. Its per-onset values are in `approach_speeds`.
  double approach_speed = 0;
  std::vector<double> approach_speeds;
  int onsets = 0;
  std::array<double, 2> down_fraction = {0, 0};  // of frames with the leg down, left and right
  double min_down_fraction = 0;                  // the smaller of the two
};

// Error(kModel) when the skeleton lacks an ankle bone; Error(kInternal) when `down` does not have
// one flag per frame and leg.
LandingReport MeasureLanding(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const LegContactMask& down,
                             const LandingOptions& options = {});

// Stride length, metres per gait cycle: the root's mean horizontal speed over the cycle frequency
// (MotionReport::speed / MotionReport::frequency_hz); NaN without a cycle.
double StrideLength(const MotionReport& report);

// Pools the landing figures of several clips: the low-ankle speed is the median over all their low
// frames, the approach speed and profile the mean over all their onsets, the down fractions the
// mean over the clips.
LandingReport PoolLanding(const std::vector<LandingReport>& reports);

}  // namespace mfgp::analysis
