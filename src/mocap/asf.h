// Acclaim ASF skeleton files -> RawSkeleton: the file's content as written, with line numbers for
// later checks. Lexing follows docs/formats.md: '#' comments, commas and parentheses are white space,
// CRLF accepted, `:hierachy` accepted as `:hierarchy`. Structural checks (unique names, a tree
// rooted at `root`, dof/limit counts) happen in BuildSkeleton (skeleton.h).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace mfgp::mocap {

struct RawBone {
  int line = 0;  // line of `begin`
  long id = -1;
  std::string name;
  int name_line = 0;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  bool has_direction = false;
  double length = 0.0;
  bool has_length = false;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  // in the file's angle unit
  std::string axis_order = "XYZ";
  bool has_axis = false;
  std::vector<std::string> dofs;  // lower-case tokens, AMC order
  int dof_line = 0;
  std::vector<std::pair<double, double>> limits;  // in the file's units
  int limits_line = 0;
};

struct RawRoot {
  int line = 0;
  std::vector<std::string> order;  // upper-case tokens, e.g. TX TY TZ RX RY RZ
  std::string axis_order = "XYZ";
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d orientation = Eigen::Vector3d::Zero();
};

struct RawHierarchyLine {
  int line = 0;
  std::string parent;
  std::vector<std::string> children;
};

struct RawSkeleton {
  std::string file;  // for messages
  int last_line = 0;
  std::string version;
  std::string name;
  double mass = 1.0;
  double length = 1.0;  // `:units length L`: file length units per inch is 1/L (CMU: 0.45)
  bool angle_degrees = true;
  bool has_root = false;
  bool has_bonedata = false;
  bool has_hierarchy = false;
  RawRoot root;
  std::vector<RawBone> bones;
  std::vector<RawHierarchyLine> hierarchy;
};

// The most bones a skeleton may have (CMU skeletons have 30 and the root). The BVH writer nests
// one indentation level per generation and forward kinematics walks parent chains, so an
// unbounded chain cost time and output quadratic in its length (a 99 MB ASF of 497,221 bones in
// one chain ran 326 s before failing); past this, Error(kParse) at the bone's `end`.
inline constexpr std::size_t kMaxBones = 1000;

// Throws Error(kParse) naming file, line and token on malformed text.
RawSkeleton ParseAsf(const std::string& text, const std::string& file_name);

}  // namespace mfgp::mocap
