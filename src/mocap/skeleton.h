// The validated, immutable skeleton built from a RawSkeleton.
//
// Invariants (checked once in BuildSkeleton, relied on everywhere downstream):
// - bone 0 is the root; every other bone has exactly one parent with a smaller index
//   (depth-first pre-order of the :hierarchy, children in the order listed);
// - bone names are unique; directions are unit vectors; lengths are >= 0;
// - angles are in radians; lengths and positions are in the file's units (metres_per_unit()
//   converts);
// - each bone's channels occupy [first_channel, first_channel + dofs.size()) of a motion frame,
//   in the bone's AMC (dof) order; non-root bones carry rotation DOFs only.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "mocap/asf.h"

namespace mfgp::mocap {

enum class Dof { kTx, kTy, kTz, kRx, kRy, kRz };

inline bool IsRotation(Dof d) { return d == Dof::kRx || d == Dof::kRy || d == Dof::kRz; }
// 0, 1, 2 for X, Y, Z (translation or rotation).
inline int DofAxis(Dof d) { return static_cast<int>(d) % 3; }
const char* DofName(Dof d);  // "tx" ... "rz"

struct Bone {
  std::string name;
  long id = -1;
  int parent = -1;  // -1 for the root
  std::vector<int> children;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();    // unit, world frame of the rest pose
  double length = 0.0;                                    // file units
  Eigen::Vector3d axis_angles = Eigen::Vector3d::Zero();  // radians, in axis_order
  std::array<int, 3> axis_order = {0, 1, 2};
  Eigen::Matrix3d axis = Eigen::Matrix3d::Identity();  // C of docs/formats.md
  std::vector<Dof> dofs;
  std::vector<std::pair<double, double>> limits;  // radians (rotations) or file units
  int first_channel = 0;

  // Bone vector direction * length in file units.
  Eigen::Vector3d Offset() const { return direction * length; }
  // The frame channel of one of the bone's DOFs, or -1 when the bone lacks it.
  int Channel(Dof dof) const {
    for (std::size_t k = 0; k < dofs.size(); ++k)
      if (dofs[k] == dof) return first_channel + static_cast<int>(k);
    return -1;
  }
};

class Skeleton {
 public:
  const std::string& source() const { return source_; }
  const std::string& name() const { return name_; }
  const std::vector<Bone>& bones() const { return bones_; }
  const Bone& bone(int i) const { return bones_[static_cast<std::size_t>(i)]; }
  int num_bones() const { return static_cast<int>(bones_.size()); }
  int num_channels() const { return num_channels_; }
  // Index of a bone by name, or -1.
  int BoneIndex(const std::string& name) const;
  // "lfemur.rx" style names of all channels, in frame order.
  std::vector<std::string> ChannelNames() const;

  double length_unit() const { return length_unit_; }  // `:units length`
  double mass_unit() const { return mass_unit_; }
  bool file_angles_in_degrees() const { return angle_degrees_; }
  // CMU convention: the file's length unit is (1 / length_unit) inch; metres = value * this.
  double metres_per_unit() const { return 0.0254 / length_unit_; }
  const Eigen::Vector3d& root_position() const { return root_position_; }  // file units

 private:
  friend Skeleton BuildSkeleton(const RawSkeleton& raw);
  std::string source_;
  std::string name_;
  std::vector<Bone> bones_;
  std::unordered_map<std::string, int> index_;
  int num_channels_ = 0;
  double length_unit_ = 1.0;
  double mass_unit_ = 1.0;
  bool angle_degrees_ = true;
  Eigen::Vector3d root_position_ = Eigen::Vector3d::Zero();
};

// Checks the raw skeleton (Error(kParse) naming file and line) and builds the Skeleton.
Skeleton BuildSkeleton(const RawSkeleton& raw);

// Reads, parses and builds in one step.
Skeleton LoadSkeleton(const std::string& path);

}  // namespace mfgp::mocap
