// Checks on a motion, generated or captured: finite values, constant bone lengths, foot skate and
// the gait-cycle frequency, all measured from the joint positions of the motion itself.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::eval {

// Foot skate: for every frame pair (t, t+1), the lowest of the foot points (ends of `feet`) at t;
// when it is within `contact_height` of the ground (the lowest foot height of the whole motion),
// its horizontal speed |p_xz(t+1) - p_xz(t)| / frame_time counts as skate. A planted foot gives 0.
struct SkateOptions {
  double contact_height = 0.05;  // metres above the ground
  std::vector<std::string> feet = {"lfoot", "ltoes", "rfoot", "rtoes"};
};

struct SkateReport {
  double mean_speed = 0;        // m/s over contact frames
  double median_speed = 0;      // m/s
  double contact_fraction = 0;  // of frame pairs
  int contact_frames = 0;
  double ground = 0;            // metres (world Y)
  std::vector<double> speeds;   // per contact frame, m/s
};
// Error(kModel) when the skeleton has none of the feet.
SkateReport FootSkate(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const SkateOptions& options = {});
// Pools several clips' contact frames (mean and median over all of them).
SkateReport PoolSkate(const std::vector<SkateReport>& reports);

// Period (frames, fractional) of the dominant cycle of a multichannel signal (rows = frames): the
// lag of the highest autocorrelation peak after its first zero crossing, refined by a parabola
// through the peak and its neighbours; NaN when no peak above 0.2 exists within 2/3 of the length.
//   r(l) = sum_t sum_c x_c(t) x_c(t + l) / sum_t sum_c x_c(t)^2   (channels centred; biased)
double CyclePeriod(const Eigen::MatrixXd& signal);

struct MotionReport {
  bool finite = true;
  double bone_length_error = 0;  // max over frames and bones of | |end - start| - length |, metres
  SkateReport skate;
  double period_frames = 0;      // CyclePeriod of the limb angle features (89-D columns 21..42)
  double frequency_hz = 0;       // 1 / (period_frames frame_time)
  double root_height_drift = 0;  // metres: mean root height over the last cycle minus the first
};
MotionReport CheckMotion(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const SkateOptions& options = {});

// Shifts the root translation vertically so that the lowest foot point of the motion is at `ground` metres.
void PlaceOnGround(const mocap::Skeleton& skeleton, double ground, mocap::Motion* motion, const SkateOptions& options = {});

}  // namespace mfgp::eval
