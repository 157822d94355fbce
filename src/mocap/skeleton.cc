#include "mocap/skeleton.h"

#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text.h"
#include "mocap/rotation.h"

namespace mfgp::mocap {

const char* DofName(Dof d) {
  static const char* const kNames[] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  return kNames[static_cast<int>(d)];
}

int Skeleton::BoneIndex(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

std::vector<std::string> Skeleton::ChannelNames() const {
  std::vector<std::string> names;
  for (const Bone& b : bones_) {
    for (Dof d : b.dofs) names.push_back(b.name + "." + DofName(d));
  }
  return names;
}

namespace {

Dof ParseDof(const std::string& token) {
  static const char* const kNames[] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  for (int i = 0; i < 6; ++i) {
    if (ToLower(token) == kNames[i]) return static_cast<Dof>(i);
  }
  return Dof::kRx;  // unreachable: the parser accepts only these tokens (and `l`, rejected earlier)
}

// C = R(order[2]) R(order[1]) R(order[0]) for `axis ax ay az ORDER`: "rotations about fixed axes,
// first-listed acting first" (docs/formats.md, Rotations). `angles` are indexed by axis (x, y, z).
Eigen::Matrix3d AxisMatrix(const Eigen::Vector3d& angles, const std::array<int, 3>& order) {
  return AxisRotation(order[2], angles[order[2]]) * AxisRotation(order[1], angles[order[1]]) *
         AxisRotation(order[0], angles[order[0]]);
}

}  // namespace

Skeleton BuildSkeleton(const RawSkeleton& raw) {
  const std::string& file = raw.file;
  auto fail = [&](int line, const std::string& token, const std::string& message) {
    throw Error(ErrorKind::kParse, token.empty() ? FileLine(file, line) : FileLineToken(file, line, token), message);
  };
  if (!raw.has_root) fail(raw.last_line, "", "missing section :root");
  if (!raw.has_bonedata) fail(raw.last_line, "", "missing section :bonedata");
  if (!raw.has_hierarchy) fail(raw.last_line, "", "missing section :hierarchy");
  const double to_rad = raw.angle_degrees ? DegToRad(1.0) : 1.0;

  // Root as bone 0.
  std::vector<Bone> bones(1);
  std::vector<int> begin_lines(1, raw.root.line);
  Bone& root = bones[0];
  root.name = "root";
  if (!ParseAxisOrder(raw.root.axis_order, &root.axis_order)) {
    fail(raw.root.line, raw.root.axis_order, "root axis order must be a permutation of XYZ");
  }
  root.axis_angles = raw.root.orientation * to_rad;
  root.axis = AxisMatrix(root.axis_angles, root.axis_order);
  bool seen_root_dof[6] = {false, false, false, false, false, false};
  for (const std::string& t : raw.root.order) {
    const Dof d = ParseDof(t);
    if (seen_root_dof[static_cast<int>(d)]) fail(raw.root.line, t, "root order repeats a DOF");
    seen_root_dof[static_cast<int>(d)] = true;
    root.dofs.push_back(d);
  }
  root.limits.assign(root.dofs.size(), {-INFINITY, INFINITY});

  std::unordered_map<std::string, int> raw_index;  // name -> index into bones
  raw_index["root"] = 0;
  for (const RawBone& rb : raw.bones) {
    if (raw_index.count(rb.name)) {
      fail(rb.name_line, rb.name, rb.name == "root" ? "a bone may not be named `root`" : "duplicate bone name");
    }
    Bone b;
    b.name = rb.name;
    b.id = rb.id;
    const double norm = rb.direction.norm();
    if (norm < 1e-12 && rb.length > 0) fail(rb.line, rb.name, "bone direction is the zero vector");
    b.direction = norm > 0 ? Eigen::Vector3d(rb.direction / norm) : Eigen::Vector3d::Zero();
    b.length = rb.length;
    if (!ParseAxisOrder(rb.axis_order, &b.axis_order)) {
      fail(rb.line, rb.axis_order, "axis order must be a permutation of XYZ");
    }
    b.axis_angles = rb.axis * to_rad;
    b.axis = AxisMatrix(b.axis_angles, b.axis_order);
    bool seen[6] = {false, false, false, false, false, false};
    for (const std::string& t : rb.dofs) {
      if (t == "l" || t[0] == 't') {
        fail(rb.dof_line, t,
             "translation and length DOFs on bone '" + rb.name + "' are not supported (only the root may translate)");
      }
      const Dof d = ParseDof(t);
      if (seen[static_cast<int>(d)]) fail(rb.dof_line, t, "bone repeats a DOF");
      seen[static_cast<int>(d)] = true;
      b.dofs.push_back(d);
    }
    if (!rb.limits.empty() && rb.limits.size() != rb.dofs.size()) {
      fail(rb.limits_line, "limits",
           "bone '" + rb.name + "' has " + std::to_string(rb.dofs.size()) + " DOF(s) but " +
               std::to_string(rb.limits.size()) + " limit pair(s)");
    }
    for (const auto& [lo, hi] : rb.limits) b.limits.emplace_back(lo * to_rad, hi * to_rad);
    if (b.limits.empty()) b.limits.assign(b.dofs.size(), {-INFINITY, INFINITY});
    raw_index[b.name] = static_cast<int>(bones.size());
    bones.push_back(std::move(b));
    begin_lines.push_back(rb.line);
  }

  // Parent links from the hierarchy.
  std::vector<int> parent(bones.size(), -2);  // -2: not placed yet
  std::vector<int> parent_line(bones.size(), 0);
  parent[0] = -1;
  std::vector<std::vector<int>> children(bones.size());
  for (const RawHierarchyLine& h : raw.hierarchy) {
    const auto p = raw_index.find(h.parent);
    if (p == raw_index.end()) fail(h.line, h.parent, "unknown parent bone in :hierarchy");
    for (const std::string& c : h.children) {
      const auto ci = raw_index.find(c);
      if (ci == raw_index.end()) fail(h.line, c, "unknown child bone in :hierarchy");
      if (ci->second == 0) fail(h.line, c, "the root cannot be a child");
      if (ci->second == p->second) fail(h.line, c, "bone is listed as its own child (cycle)");
      if (parent[ci->second] != -2) {
        fail(h.line, c,
             "bone already has a parent (first given on line " + std::to_string(parent_line[ci->second]) + ")");
      }
      parent[ci->second] = p->second;
      parent_line[ci->second] = h.line;
      children[p->second].push_back(ci->second);
    }
  }
  // Every bone must hang below the root: walking up from a bone either reaches the root, stops at
  // a bone without a parent, or loops (a cycle).
  for (std::size_t i = 1; i < bones.size(); ++i) {
    std::size_t steps = 0;
    int at = static_cast<int>(i);
    while (at > 0 && parent[at] >= 0 && steps <= bones.size()) {
      at = parent[at];
      ++steps;
    }
    if (steps > bones.size()) {
      fail(parent_line[i], bones[i].name, "hierarchy cycle through bone '" + bones[i].name + "'");
    }
    if (at != 0) {
      fail(begin_lines[at], bones[at].name, "bone '" + bones[at].name + "' is not attached to the root in :hierarchy");
    }
  }

  // Depth-first pre-order from the root: parents before children, BVH declaration order.
  Skeleton skeleton;
  skeleton.source_ = file;
  skeleton.name_ = raw.name;
  skeleton.length_unit_ = raw.length;
  skeleton.mass_unit_ = raw.mass;
  skeleton.angle_degrees_ = raw.angle_degrees;
  skeleton.root_position_ = raw.root.position;
  std::vector<int> order;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int b = stack.back();
    stack.pop_back();
    order.push_back(b);
    for (auto it = children[b].rbegin(); it != children[b].rend(); ++it) stack.push_back(*it);
  }
  std::vector<int> new_index(bones.size(), -1);
  for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = static_cast<int>(k);
  int channel = 0;
  for (int old : order) {
    Bone b = bones[old];
    b.parent = parent[old] < 0 ? -1 : new_index[parent[old]];
    b.children.clear();
    for (int c : children[old]) b.children.push_back(new_index[c]);
    b.first_channel = channel;
    channel += static_cast<int>(b.dofs.size());
    skeleton.index_[b.name] = static_cast<int>(skeleton.bones_.size());
    skeleton.bones_.push_back(std::move(b));
  }
  skeleton.num_channels_ = channel;
  return skeleton;
}

Skeleton LoadSkeleton(const std::string& path) { return BuildSkeleton(ParseAsf(ReadFile(path), path)); }

}  // namespace mfgp::mocap
