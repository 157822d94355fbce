#include "mocap/rotation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/constants.h"

namespace mfgp::mocap {

Matrix3d AxisRotation(int axis, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  Matrix3d r = Matrix3d::Identity();
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  r(u, u) = c;
  r(u, v) = -s;
  r(v, u) = s;
  r(v, v) = c;
  return r;
}

Matrix3d EulerToMatrix(const Vector3d& angles, const std::array<int, 3>& axes) {
  return AxisRotation(axes[0], angles[0]) * AxisRotation(axes[1], angles[1]) * AxisRotation(axes[2], angles[2]);
}

Vector3d EulerFromMatrix(const Matrix3d& r, const std::array<int, 3>& axes) {
  const int i = axes[0];
  const int j = axes[1];
  const int k = axes[2];
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;  // cyclic (x,y,z), (y,z,x), (z,x,y)
  const double sb = std::clamp(s * r(i, k), -1.0, 1.0);
  const double b = std::asin(sb);
  double a;
  double c;
  if (std::abs(sb) < 1.0 - 1e-12) {
    a = std::atan2(-s * r(j, k), r(k, k));
    c = std::atan2(-s * r(i, j), r(i, i));
  } else {
    // Gimbal lock: R = R_i(a) R_j(b) R_k(c) depends on a and c only through one combination.
    // Choose c = 0, so R R_j(b)^T = R_i(a).
    c = 0.0;
    const Matrix3d q = r * AxisRotation(j, b).transpose();
    const int u = (i + 1) % 3;
    const int v = (i + 2) % 3;
    a = std::atan2(q(v, u), q(u, u));
  }
  return Vector3d(a, b, c);
}

bool ParseAxisOrder(const std::string& text, std::array<int, 3>* axes) {
  if (text.size() != 3) return false;
  bool seen[3] = {false, false, false};
  for (int n = 0; n < 3; ++n) {
    const char ch = static_cast<char>(std::toupper(static_cast<unsigned char>(text[n])));
    if (ch < 'X' || ch > 'Z') return false;
    const int a = ch - 'X';
    if (seen[a]) return false;
    seen[a] = true;
    (*axes)[n] = a;
  }
  return true;
}

std::string AxisOrderName(const std::array<int, 3>& axes) {
  std::string s;
  for (int a : axes) s += static_cast<char>('X' + a);
  return s;
}

Matrix3d ExpMap(const Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-12) {
    // First order: I + [r]x (exact to O(angle^2) ~ 1e-24).
    Matrix3d m = Matrix3d::Identity();
    m(0, 1) = -r.z();
    m(0, 2) = r.y();
    m(1, 0) = r.z();
    m(1, 2) = -r.x();
    m(2, 0) = -r.y();
    m(2, 1) = r.x();
    return m;
  }
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

Vector3d LogMap(const Matrix3d& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  const Vector3d v = q.vec();
  const double sin_half = v.norm();
  if (sin_half < 1e-300) return Vector3d::Zero();
  const double angle = 2.0 * std::atan2(sin_half, q.w());
  return v * (angle / sin_half);
}

Vector3d ClosestEquivalentExpMap(const Vector3d& r, const Vector3d& prev) {
  const double angle = r.norm();
  Vector3d axis;
  if (angle > 1e-9) {
    axis = r / angle;
  } else if (prev.norm() > 1e-9) {
    axis = prev.normalized();  // r ~ 0 is also 2 pi k about any axis: use the previous one
  } else {
    return r;
  }
  Vector3d best = r;
  double best_distance = (r - prev).squaredNorm();
  const double k_centre = std::round((axis.dot(prev) - angle) / kTwoPi);
  for (double k = k_centre - 2; k <= k_centre + 2; k += 1.0) {
    const Vector3d candidate = axis * (angle + kTwoPi * k);
    const double d = (candidate - prev).squaredNorm();
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

double HeadingY(const Matrix3d& r) { return std::atan2(r(0, 2), r(2, 2)); }

double Unwrap(double angle, double prev) { return angle + kTwoPi * std::round((prev - angle) / kTwoPi); }

}  // namespace mfgp::mocap
