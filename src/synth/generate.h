// From a synthesis request to a motion on a skeleton: the synthesised 89-D rows decoded into joint
// rotations and a root trajectory (integrating the heading-frame root velocity from the origin,
// heading 0), placed so that the lowest foot point is on the floor (y = 0); the contacts learned
// (synth/contacts.h), the root following them, the learned contacts grown onto the still frames
// before them and the root following those, the foot lock; then checked (analysis/motion_checks.h)
// and how the feet land measured (analysis/landing.h).
#pragma once

#include <array>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "analysis/landing.h"
#include "analysis/motion_checks.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "synth/contacts.h"
#include "synth/foot_lock.h"
#include "synth/motion_edit.h"
#include "synth/swing_clearance.h"
#include "synth/synthesis.h"

namespace mfgp::synth {

struct GenerationOptions {
  // The root's horizontal travel follows the feet (synth::RootFromFeet, synth/motion_edit.h): while a foot is down
  // the figure moves by its own stride, not by the separately regressed root velocity. Off: the
  // model's root velocity as decoded.
  bool root_from_feet = true;
  // Foot-contact cleanup (synth/foot_lock.h) after the root: pins each contact's foot by IK. On by
  // default: after the root follows the learned contacts it only has the double-support frames
  // left to fix (docs/synthesis.md), with small joint changes.
  bool foot_lock = true;
  // Which contacts the foot lock pins: learned from the model's training clips (synth/contacts.h),
  // or detected in the generated motion itself (low and slow: misses a sliding foot).
  enum class Contacts { kLearned, kDetected };
  Contacts contacts = Contacts::kLearned;
  // A learned contact whose foot is higher than this above the floor is dropped (metres; twice
  // the 5 cm contact height: the real clips' planted feet are within 0.05 m, 95th percentile).
  double max_contact_height = 0.1;
  // Learned contacts grow onto the adjacent frames where the foot is low (within 5 cm of the floor)
  // and still, slower than this (m/s; synth/contacts.h, step 5); 0 turns it off.
  double still_speed = 0.5;
  // The swing clearance (synth/swing_clearance.h), after the lock: a swinging ankle is lifted to the
  // `swing_clearance` percentile (0..1) of the nearest gait's training clips' ankle heights at the
  // same time before a contact (decoded on the skeleton, at their own contacts); < 0: off.
  double swing_clearance = -1;
};

struct GeneratedMotion {
  Synthesis synthesis;
  mocap::Motion motion;
  analysis::MotionReport report;
  // The checks of the motion with the model's root velocity (before RootFromFeet; equal to
  // `report` when root_from_feet is off), and what RootFromFeet changed.
  analysis::MotionReport model_root;
  bool root_from_feet = false;
  RootFromFeetReport footing;
  // With foot_lock: the checks before the cleanup (after the root), and what it changed.
  bool foot_locked = false;
  analysis::MotionReport before_lock;
  FootLockReport lock;
  // The contacts learned from the training clips (always computed), and the skate of the output,
  // of the motion with the model's root and (with foot_lock) before the lock at those contacts
  // (SkateAtContacts).
  LearnedContacts contacts;
  analysis::SkateReport contact_skate, contact_skate_model_root, contact_skate_before_lock;
  // How the feet land (analysis/landing.h): the output, with the model's root and (with foot_lock)
  // before the lock, each at the contacts DetectContacts finds in that motion (low and slow: the
  // rule that labels the real clips, so the figures compare like with like); the output's contacts.
  analysis::LandingReport landing, landing_model_root, landing_before_lock;
  LegContactMask landing_contacts;
  // With swing_clearance >= 0: the floor and what the constraint lifted.
  bool swing_clearance = false;
  ClearanceFloor clearance_floor;
  SwingClearanceReport clearance;
  // Cycle frequency the model asks for, dtheta / (2 pi model frame time), when dtheta is constant
  // over the motion (CDM); NaN otherwise.
  double expected_frequency_hz = 0;
  // The stride bound of a sampled gait (StrideOutside; set by the caller that redraws): the samples
  // redrawn before this one, and the stride range it had to meet (NaN when no bound was applied).
  int stride_redraws = 0;
  double stride_lo = std::numeric_limits<double>::quiet_NaN(), stride_hi = std::numeric_limits<double>::quiet_NaN();
};

// Decodes `synthesis` (from Synthesise) on `skeleton`. Error(kModel) when the model's outputs are
// not the 89-D feature or the skeleton lacks a bone the feature needs; Error(kNumeric) when the
// motion has non-finite values.
GeneratedMotion GenerateMotion(const model::Model& model, const mocap::Skeleton& skeleton, Synthesis synthesis,
                               const GenerationOptions& options = {});

// The skeleton a motion of `subject` is shown on by default: the recorded ASF (relative to the
// data folder) of the first training clip with that subject label, or of the first clip when no
// clip has it. Error(kModel) when the model records no clips.
std::string DefaultSkeletonAsf(const model::Model& model, const std::string& subject);

// Per channel of `skeleton`, the smallest and largest value over every training clip's feature
// rows decoded on it (mocap::DecodeFeatures): what the captured motions did with these joints, for
// FootLockOptions::channel_ranges. Error(kModel) when the model's outputs are not the 89-D feature.
std::vector<std::pair<double, double>> TrainingChannelRanges(const model::Model& model,
                                                             const mocap::Skeleton& skeleton);

// The same figures for real clips (the training clips of a gait), as the generated motion's
// reference: skate pooled over the clips, cycle frequency averaged over them.
struct ReferenceClip {
  std::string name;
  const mocap::Skeleton* skeleton = nullptr;
  const mocap::Motion* motion = nullptr;
};
struct ReferenceFigures {
  std::string label;  // e.g. "gait walk"
  std::vector<std::string> clips;
  analysis::SkateReport skate;
  analysis::SkateReport every_foot;  // analysis::EveryFootSkate, pooled
  // SkateAtContacts at the clips' own contacts (DetectContacts), pooled: how still a planted foot
  // of captured motion is (height_p95: the largest of the clips').
  analysis::SkateReport contact_skate;
  std::array<double, 2> clearance = {0, 0};  // m, per leg: mean of the clips' (MotionReport)
  double frequency_hz = 0;                   // mean of the clips' measured frequencies
  double speed = 0;                          // m/s: total horizontal root path over total time
  // How the feet land at the clips' own contacts (analysis/landing.h), pooled, and the range of the
  // clips' stride lengths (analysis::StrideLength; NaN when no clip has a cycle).
  analysis::LandingReport landing;
  double stride_min = 0, stride_max = 0;
};
ReferenceFigures MeasureReference(const std::string& label, const std::vector<ReferenceClip>& clips);

// The stride bound of a sampled gait (issue 27: a stride length that the real clips of the nearest
// gait bound): the reference's real stride range widened by `margin`, [stride_min / (1 + margin),
// stride_max (1 + margin)] (NaN, NaN without a reference range), and how far the motion's stride
// (analysis::StrideLength of its report) lies outside it, relative to the nearer end: 0 inside,
// +inf for a motion without a cycle, 0 when the reference has no range (nothing to bound).
std::pair<double, double> StrideRange(const ReferenceFigures& reference, double margin);
double StrideOutside(const GeneratedMotion& g, const ReferenceFigures& reference, double margin);

// The seed of the k-th redraw (k >= 1) of a sampled style first drawn with `seed`: a hash of both,
// so that redraws do not repeat the first draws of the seeds next to it.
unsigned RedrawSeed(unsigned seed, int k);

}  // namespace mfgp::synth
