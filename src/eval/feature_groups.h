// The error of a prediction split by the groups of the 89-D feature layout (mocap/features.h),
// which a table reports beside the whole (table.h Cell, protocol.h RmsByGroup).
#pragma once

#include <limits>

namespace mfgp::eval {

// Normalised RMS over each group of the 89-D layout (mocap/features.h): the 43 joint angles
// (columns 0..42), their 43 velocities (43..85) and the root's 3 velocities (86..88); NaN for
// another layout.
struct FeatureGroups {
  double angles = std::numeric_limits<double>::quiet_NaN();
  double angle_velocities = std::numeric_limits<double>::quiet_NaN();
  double root_velocity = std::numeric_limits<double>::quiet_NaN();
  bool present() const { return angles == angles; }
  void Add(const FeatureGroups& o) {
    angles += o.angles;
    angle_velocities += o.angle_velocities;
    root_velocity += o.root_velocity;
  }
  void Scale(double s) {
    angles *= s;
    angle_velocities *= s;
    root_velocity *= s;
  }
  static FeatureGroups Zero() { return {0.0, 0.0, 0.0}; }
};

}  // namespace mfgp::eval
