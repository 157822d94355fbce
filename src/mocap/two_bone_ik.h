// Analytic two-bone IK on an ASF chain (upper bone, lower bone with one hinge DOF, end bone), e.g.
// femur / tibia / foot: puts the lower bone's end (the ankle) at a goal, keeping the end bone's
// world rotation.
//   - hinge: the lower bone's angle theta that gives |end - start| = |goal - start|. With
//     w = dir_upper l_upper, u = dir_lower l_lower in the lower bone's axis frame and e its hinge
//     axis, |w + R_e(theta) u|^2 = |w|^2 + |u|^2 + 2 (A + B cos theta + C sin theta),
//     A = (w.e)(e.u), B = w.u - A, C = w.(e x u) (Rodrigues), solved in closed form; of the two
//     solutions the one on the side of the straight leg where the hinge already bends;
//   - upper: its world rotation turned by the smallest rotation that takes the new start->end
//     vector onto start->goal, decomposed into its DOFs (SetDofRotation);
//   - end bone: its local rotation re-solved so that its world rotation is unchanged (the DOFs it
//     lacks are dropped).
// Every DOF is clamped to the ASF's limits when asked (mocap/kinematics.h, SetDofRotation).
#pragma once

#include <Eigen/Core>

#include "mocap/kinematics.h"
#include "mocap/skeleton.h"

namespace mfgp::mocap {

// |w + R_e(theta) u|^2 = base + 2 (a + b cos theta + c sin theta).
struct Hinge {
  double a = 0, b = 0, c = 0, base = 0;
  // The largest |w + R u| over theta: sqrt(base + 2 (a + sqrt(b^2 + c^2))).
  double Reach() const;
};
Hinge HingeOf(const Eigen::Vector3d& w, const Eigen::Vector3d& u, const Eigen::Vector3d& e);

// What the IK needs of one chain, fixed by the skeleton.
struct TwoBoneChain {
  int upper = -1, lower = -1, end = -1;  // bone indices
  RotationDofs upper_dofs, lower_dofs, end_dofs;
  Eigen::Vector3d w, u, e;  // upper and lower bone vectors (metres) and the hinge axis, rest frame
  Hinge hinge;
  double reach = 0;  // 0.999 of the longest start -> end distance the hinge allows, metres
};
// Error(kModel) when the lower bone has not exactly one rotation DOF.
TwoBoneChain MakeTwoBoneChain(const Skeleton& skeleton, int upper, int lower, int end);

struct TwoBoneResult {
  bool reachable = true;        // the goal was within reach (else the IK aimed at the nearest reachable point)
  double upper_change_deg = 0;  // geodesic angle between the old and new local rotations
  double lower_change_deg = 0;
  double end_change_deg = 0;
  Eigen::Vector3d reached = Eigen::Vector3d::Zero();  // the lower bone's end after the IK, metres
};
// Solves one frame in place (only the chain's rotation channels change). `goal` in metres.
TwoBoneResult SolveTwoBone(const Skeleton& skeleton, const TwoBoneChain& chain, const Eigen::Vector3d& goal,
                           bool limits, double* frame);

}  // namespace mfgp::mocap
