// The 89-D pose feature of [WFH07 sec. 3] (docs/formats.md, "The 89-D pose feature"), both directions.
//
// Layout (FeatureNames() gives one name per column):
//   0..2    root orientation, exponential map, after removing the clip's initial heading
//   3..20   lowerback, upperback, thorax, lowerneck, upperneck, head: exponential maps of M
//   21..32  lhumerus, rhumerus, lfemur, rfemur: exponential maps of M
//   33..38  lradius.rx, rradius.rx, lwrist.ry, rwrist.ry, ltibia.rx, rtibia.rx (radians)
//   39..42  lfoot.rx, lfoot.rz, rfoot.rx, rfoot.rz (radians)
//   43..85  velocities of columns 0..42: a(t) - a(t-1), per frame at the clip's frame rate
//   86..88  root translational velocity p(t) - p(t-1) in the heading frame of frame t, metres
// M is the rotation of a bone's DOFs in its axis frame (kinematics.h). Exponential maps are kept
// continuous over time (ClosestEquivalentExpMap) and Euler angles unwrapped, so velocities never
// jump by 2 pi. Dropped bones (clavicles, hands, fingers, thumbs, toes) decode to zero DOFs: their
// rest pose (clavicles are constant ~0 in CMU data, so their geometry is kept exactly).
//
// A clip of N frames gives N - 1 feature rows (row t-1 describes frame t, which needs frame t-1
// for its velocities). Decoding T rows with the start state (root position and heading of the
// frame before the first row) gives T + 1 frames: frame 0 takes the angles a(1) - v(1) of the
// first row, so encode -> decode reproduces all N frames of a clip.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::mocap {

inline constexpr int kNumAngleFeatures = 43;  // columns 0..42: the angles
inline constexpr int kNumFeatures = 89;       // angles, their velocities (43..85), root velocity (86..88)
inline constexpr int kFirstLimbAngle = 21;    // columns 21..42: humeri, femurs, radii, wrists, tibias, feet
inline constexpr int kRootVerticalVelocity = 2 * kNumAngleFeatures + 1;  // column 87: the root's vertical velocity

const std::vector<std::string>& FeatureNames();

// The root's state in the frame before the first feature row.
struct StartState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // metres, world
  double heading = 0.0;                                // radians about +Y (rotation.h HeadingY)
};

struct EncodedClip {
  Eigen::MatrixXd features;  // (frames - 1) x 89
  StartState start;
};

// Error(kModel) naming the bone when the skeleton lacks a bone or DOF the feature needs.
void CheckFeatureSkeleton(const Skeleton& skeleton);

// Needs at least 2 frames.
EncodedClip EncodeFeatures(const Skeleton& skeleton, const Motion& motion);

// Features (T x 89) -> motion of T + 1 frames on `skeleton` (see above).
Motion DecodeFeatures(const Skeleton& skeleton, const Eigen::MatrixXd& features, const StartState& start,
                      double frame_time);

// Names of the bones whose geometry the features determine (all but the dropped end bones);
// their end positions survive encode -> decode.
std::vector<std::string> FeatureKeptBones(const Skeleton& skeleton);

}  // namespace mfgp::mocap
