// A strict BVH reader, for checking a BVH before it is handed to another program (the viewer of
// `mfgp-synth view` uses three.js's BVHLoader, which logs malformed input and carries on).
//
// The grammar is BVHLoader's, line by line (blank lines are skipped, every keyword starts its own
// line): HIERARCHY; one ROOT; for every joint "ROOT|JOINT name", "{", "OFFSET x y z",
// "CHANNELS n c1 .. cn" (c in X|Y|Z position|rotation), then child joints or one "End Site" block
// ("End Site", "{", "OFFSET x y z", "}"), then "}"; MOTION; "Frames: N"; "Frame Time: t" (t > 0);
// then exactly N lines of exactly sum(n) finite numbers. Anything else is an Error(kParse) naming
// the file, the line and the token.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace mfgp::mocap {

struct BvhJoint {
  std::string name;
  int parent = -1;                    // index into BvhFile::joints, -1 for the root
  std::array<double, 3> offset{};     // from the parent joint, in the file's units
  std::vector<std::string> channels;  // e.g. "Xposition", "Zrotation"
  bool has_end_site = false;
  std::array<double, 3> end_offset{};
};

struct BvhFile {
  std::vector<BvhJoint> joints;  // in file order (parents before children)
  int frames = 0;
  double frame_time = 0;   // seconds
  Eigen::MatrixXd values;  // frames x channels, in file order
};

// `source` names the text in error messages.
BvhFile ParseBvh(std::string_view text, const std::string& source);
BvhFile LoadBvh(const std::string& path);

}  // namespace mfgp::mocap
