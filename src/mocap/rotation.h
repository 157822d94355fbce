// Rotation helpers: axis rotations, Euler angles in any of the six Tait-Bryan orders, exponential
// and log maps, heading about the vertical (Y) axis, and angle unwrapping. Column vectors; radians.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "core/constants.h"

namespace mfgp::mocap {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Axis indices: 0 = X, 1 = Y, 2 = Z.
Matrix3d AxisRotation(int axis, double angle);

// R = R(axes[0], a[0]) * R(axes[1], a[1]) * R(axes[2], a[2]): the BVH reading of a channel list
// "Zrotation Yrotation Xrotation" is axes = {2, 1, 0}. Axes must be a permutation of {0, 1, 2}.
Matrix3d EulerToMatrix(const Vector3d& angles, const std::array<int, 3>& axes);

// Inverse of EulerToMatrix for a rotation matrix R: angles with the middle one in [-pi/2, pi/2].
// At gimbal lock (|middle| = pi/2) the last angle is set to 0. Generalises docs/formats.md's ZYX / ZXY
// formulas: with s = +1 for cyclic (i, j, k) and -1 otherwise,
//   b = asin(s R[i][k]), a = atan2(-s R[j][k], R[k][k]), c = atan2(-s R[i][j], R[i][i]).
Vector3d EulerFromMatrix(const Matrix3d& r, const std::array<int, 3>& axes);

// Parses "ZYX" / "xyz" style orders into axes; false if not a permutation of X, Y, Z.
bool ParseAxisOrder(const std::string& text, std::array<int, 3>* axes);
std::string AxisOrderName(const std::array<int, 3>& axes);

// Exponential map [Grassia 1998]: r = angle * unit axis.
Matrix3d ExpMap(const Vector3d& r);
// Log map with |r| in [0, pi] (via the quaternion, accurate near 0 and near pi).
Vector3d LogMap(const Matrix3d& r);
// Among the vectors equivalent to `r` (r + 2 pi k r/|r|, k integer), the one closest to `prev`:
// keeps exponential maps continuous over time (docs/formats.md, "Keep it continuous over time").
Vector3d ClosestEquivalentExpMap(const Vector3d& r, const Vector3d& prev);

// Rotation about the vertical axis Y whose forward (+Z) direction matches R's: atan2(R02, R22).
double HeadingY(const Matrix3d& r);

// `angle` + 2 pi k closest to `prev`.
double Unwrap(double angle, double prev);

inline double DegToRad(double d) { return d * (kPi / 180.0); }
inline double RadToDeg(double r) { return r * (180.0 / kPi); }

}  // namespace mfgp::mocap
