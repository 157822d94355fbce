// Checks on a motion, generated or captured: finite values, constant bone lengths, foot skate and
// the gait-cycle frequency, all measured from the joint positions of the motion itself.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::analysis {

// Foot skate: at every frame t, the lowest of the foot points (ends of `feet`); when it is within
// `contact_height` of the local ground both at t and at t + k (k frames = `interval` seconds, so
// the figure does not depend on the frame rate), its horizontal speed |p_xz(t+k) - p_xz(t)| /
// (k frame_time) counts as skate. A planted foot gives 0. The local ground (LocalGround) follows
// floors that are not level and motions whose height changes (gait transitions).
struct SkateOptions {
  double contact_height = 0.05;  // metres above the local ground
  double interval = 1.0 / 30.0;  // seconds between the two positions of a speed
  double ground_window = 1.2;    // seconds (longer than a gait cycle)
  std::vector<std::string> feet = {"lfoot", "ltoes", "rfoot", "rtoes"};
  // The same points by leg, for the checks that ask which leg is down (synth::RootFromFeet with contacts).
  std::vector<std::string> left_feet = {"lfoot", "ltoes"}, right_feet = {"rfoot", "rtoes"};
};

// Per leg (0 left, 1 right) and frame: whether the leg's foot is down.
using LegContactMask = std::array<std::vector<bool>, 2>;

struct SkateReport {
  double mean_speed = 0;        // m/s over contact frames
  double median_speed = 0;      // m/s
  double contact_fraction = 0;  // of frame pairs
  int contact_frames = 0;
  double ground = 0;            // metres (world Y): the lowest foot height of the motion
  std::vector<double> speeds;   // per contact frame, m/s
  std::vector<int> contact_at;  // the frame t of each speed (PoolSkate leaves it empty)
  // synth::SkateAtContacts only (NaN elsewhere): the 95th percentile, over the measured points, of
  // their height above the local ground at t, metres: how far off the floor a foot said to be down is.
  double height_p95 = std::numeric_limits<double>::quiet_NaN();
};
// Error(kModel) when the skeleton has none of the feet.
SkateReport FootSkate(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const SkateOptions& options = {});
// The bones of `left_feet` and `right_feet` (the ends are the foot points), per leg. Error(kModel)
// when a leg has none.
std::array<std::vector<int>, 2> LegFootBones(const mocap::Skeleton& skeleton, const SkateOptions& options = {});

// The element of rank floor(p n) (the last for p n >= n) of n values, by partial sort; NaN when
// there are none. Quantile(v, 0.95) is the 95th percentile of the reports.
double Quantile(std::vector<double> values, double p);

// Sets contact_frames, mean_speed and median_speed from `speeds` (NaN when there are none).
void SummariseSkate(SkateReport* report);
// Pools several clips' contact frames (mean and median over all of them).
SkateReport PoolSkate(const std::vector<SkateReport>& reports);

// Period (frames, fractional) of the dominant cycle of a multichannel signal (rows = frames):
// core/cycle.h with its default rule (the highest autocorrelation peak above 0.2); NaN when none.
double CyclePeriod(const Eigen::MatrixXd& signal);

// Local ground per frame: the lowest foot height within a window of `ground_window` seconds
// around the frame (kept inside the motion; the whole motion when it is shorter), then averaged
// over the same window. Constant for a periodic motion.
Eigen::VectorXd LocalGround(const mocap::Skeleton& skeleton, const mocap::Motion& motion,
                            const SkateOptions& options = {});

// Foot skate of every foot point, not only the lowest: each of the points (ends of `feet`) that is
// within `contact_height` of the local ground at t and t + k counts, with its own horizontal speed.
// Stricter than FootSkate: in double support it also measures the foot that is not the lowest.
SkateReport EveryFootSkate(const mocap::Skeleton& skeleton, const mocap::Motion& motion,
                           const SkateOptions& options = {});

struct MotionReport {
  bool finite = true;
  double bone_length_error = 0;  // max over frames and bones of | |end - start| - length |, metres
  SkateReport skate;
  SkateReport every_foot;  // EveryFootSkate
  // Foot clearance, per leg (left, right): the 95th percentile over frames of the height of the
  // leg's lowest foot point above the local ground, in metres: how high the foot lifts in swing.
  // A shuffling gait has a low figure (and then its swinging foot counts as "down" for the
  // height-based skate figures).
  std::array<double, 2> clearance = {0, 0};
  double period_frames = 0;      // CyclePeriod of the limb angle features (89-D columns 21..42)
  double frequency_hz = 0;       // 1 / (period_frames frame_time)
  double root_height_drift = 0;  // metres: mean root height over the last cycle minus the first (NaN: no cycle)
  double distance = 0;           // metres: length of the root's horizontal path
  double speed = 0;              // m/s: distance over duration
};
MotionReport CheckMotion(const mocap::Skeleton& skeleton, const mocap::Motion& motion,
                         const SkateOptions& options = {});

// The bones of `feet` the skeleton has (their ends are the foot points). Error(kModel) when none.
std::vector<int> FootBones(const mocap::Skeleton& skeleton, const SkateOptions& options = {});

// The root's mean horizontal speed along its path, m/s (NaN with fewer than two frames).
double RootSpeed(const mocap::JointTrajectories& joints, double frame_time);

}  // namespace mfgp::analysis
