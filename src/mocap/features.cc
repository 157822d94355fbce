#include "mocap/features.h"

#include <array>
#include <cmath>

#include "core/error.h"
#include "mocap/kinematics.h"
#include "mocap/rotation.h"

namespace mfgp::mocap {

namespace {

const std::array<const char*, 10> kExpMapBones = {"lowerback", "upperback", "thorax",   "lowerneck", "upperneck",
                                                  "head",      "lhumerus",  "rhumerus", "lfemur",    "rfemur"};

struct EulerEntry {
  const char* bone;
  Dof dof;
};
const std::array<EulerEntry, 10> kEulerEntries = {{{"lradius", Dof::kRx},
                                                   {"rradius", Dof::kRx},
                                                   {"lwrist", Dof::kRy},
                                                   {"rwrist", Dof::kRy},
                                                   {"ltibia", Dof::kRx},
                                                   {"rtibia", Dof::kRx},
                                                   {"lfoot", Dof::kRx},
                                                   {"lfoot", Dof::kRz},
                                                   {"rfoot", Dof::kRx},
                                                   {"rfoot", Dof::kRz}}};

const std::array<const char*, 8> kDroppedEndBones = {"lhand", "lfingers", "lthumb", "ltoes",
                                                     "rhand", "rfingers", "rthumb", "rtoes"};

constexpr int kEulerOffset = 3 + 3 * static_cast<int>(kExpMapBones.size());  // 33
static_assert(kEulerOffset + static_cast<int>(kEulerEntries.size()) == kNumAngleFeatures);
static_assert(2 * kNumAngleFeatures + 3 == kNumFeatures);

// Resolved indices into a skeleton.
struct Resolved {
  int root = 0;
  std::array<int, 10> exp_bones{};
  std::array<int, 10> euler_channels{};
};

int FindDofChannel(const Bone& bone, Dof dof) {
  for (std::size_t k = 0; k < bone.dofs.size(); ++k) {
    if (bone.dofs[k] == dof) return bone.first_channel + static_cast<int>(k);
  }
  return -1;
}

bool HasThreeRotations(const Bone& bone) {
  int n = 0;
  for (Dof d : bone.dofs) n += IsRotation(d) ? 1 : 0;
  return n == 3;
}

Resolved Resolve(const Skeleton& skeleton) {
  Resolved r;
  const std::string& src = skeleton.source();
  const Bone& root = skeleton.bone(0);
  for (Dof d : {Dof::kTx, Dof::kTy, Dof::kTz, Dof::kRx, Dof::kRy, Dof::kRz}) {
    if (FindDofChannel(root, d) < 0) {
      throw Error(
          ErrorKind::kModel, src,
          std::string("the 89-D feature needs root DOF ") + DofName(d) + ", which the skeleton's root order lacks");
    }
  }
  for (std::size_t i = 0; i < kExpMapBones.size(); ++i) {
    const int b = skeleton.BoneIndex(kExpMapBones[i]);
    if (b < 0) {
      throw Error(ErrorKind::kModel, src,
                  std::string("the 89-D feature needs bone '") + kExpMapBones[i] + "', which the skeleton lacks");
    }
    if (!HasThreeRotations(skeleton.bone(b))) {
      throw Error(ErrorKind::kModel, src,
                  std::string("the 89-D feature needs 3 rotation DOFs on bone '") + kExpMapBones[i] + "'");
    }
    r.exp_bones[i] = b;
  }
  for (std::size_t i = 0; i < kEulerEntries.size(); ++i) {
    const int b = skeleton.BoneIndex(kEulerEntries[i].bone);
    const int c = b < 0 ? -1 : FindDofChannel(skeleton.bone(b), kEulerEntries[i].dof);
    if (c < 0) {
      throw Error(ErrorKind::kModel, src,
                  std::string("the 89-D feature needs DOF ") + kEulerEntries[i].bone + "." +
                      DofName(kEulerEntries[i].dof) + ", which the skeleton lacks");
    }
    r.euler_channels[i] = c;
  }
  return r;
}

// Writes the rotation DOF values of `bone` so that DofRotation(bone) == m. For rotation DOFs
// listed d1 d2 d3 (first acting first), M = R(d3) R(d2) R(d1), so the Euler decomposition in
// the order (d3, d2, d1) gives the values in reverse.
void SetDofRotation(const Bone& bone, const Eigen::Matrix3d& m, double* frame) {
  std::array<int, 3> axes{};
  std::array<int, 3> channels{};
  int n = 0;
  for (std::size_t k = 0; k < bone.dofs.size(); ++k) {
    if (IsRotation(bone.dofs[k])) {
      axes[2 - n] = DofAxis(bone.dofs[k]);
      channels[2 - n] = bone.first_channel + static_cast<int>(k);
      ++n;
    }
  }
  const Eigen::Vector3d v = EulerFromMatrix(m, axes);
  for (int i = 0; i < 3; ++i) frame[channels[i]] = v[i];
}

}  // namespace

const std::vector<std::string>& FeatureNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const char* c : {"x", "y", "z"}) n.push_back(std::string("root.exp_") + c);
    for (const char* b : kExpMapBones) {
      for (const char* c : {"x", "y", "z"}) n.push_back(std::string(b) + ".exp_" + c);
    }
    for (const EulerEntry& e : kEulerEntries) n.push_back(std::string(e.bone) + "." + DofName(e.dof));
    for (int i = 0; i < kNumAngleFeatures; ++i) n.push_back("vel." + n[static_cast<std::size_t>(i)]);
    for (const char* c : {"x", "y", "z"}) n.push_back(std::string("root.heading_vel_") + c);
    return n;
  }();
  return names;
}

void CheckFeatureSkeleton(const Skeleton& skeleton) { Resolve(skeleton); }

std::vector<std::string> FeatureKeptBones(const Skeleton& skeleton) {
  std::vector<std::string> kept;
  for (const Bone& b : skeleton.bones()) {
    bool dropped = false;
    for (const char* d : kDroppedEndBones) dropped = dropped || b.name == d;
    if (!dropped) kept.push_back(b.name);
  }
  return kept;
}

EncodedClip EncodeFeatures(const Skeleton& skeleton, const Motion& motion) {
  const Resolved res = Resolve(skeleton);
  const int n = motion.num_frames();
  if (n < 2) {
    throw Error(ErrorKind::kConfig, motion.source,
                "a clip needs at least 2 frames for velocity features, has " + std::to_string(n));
  }
  const Bone& root = skeleton.bone(0);
  const double scale = skeleton.metres_per_unit();
  Eigen::MatrixXd angles(n, kNumAngleFeatures);
  Eigen::MatrixXd positions(n, 3);
  Eigen::VectorXd headings(n);
  double initial_heading = 0.0;
  for (int f = 0; f < n; ++f) {
    const double* frame = motion.values.row(f).data();
    // Root: world rotation C M C^T, heading removed by the clip's initial heading.
    const Eigen::Matrix3d world = root.axis * DofRotation(root, frame) * root.axis.transpose();
    headings[f] = HeadingY(world);
    if (f == 0) initial_heading = headings[0];
    positions.row(f) = (scale * (skeleton.root_position() + RootTranslation(root, frame))).transpose();
    Eigen::Matrix<double, kNumAngleFeatures, 1> a;
    a.segment<3>(0) = LogMap(AxisRotation(1, -initial_heading) * world);
    for (std::size_t i = 0; i < kExpMapBones.size(); ++i) {
      a.segment<3>(3 + 3 * static_cast<int>(i)) = LogMap(DofRotation(skeleton.bone(res.exp_bones[i]), frame));
    }
    for (std::size_t i = 0; i < kEulerEntries.size(); ++i) {
      a[kEulerOffset + static_cast<int>(i)] = frame[res.euler_channels[i]];
    }
    if (f > 0) {  // continuity over time [docs/formats.md, 89-D feature]
      for (int j = 0; j < kEulerOffset; j += 3) {
        a.segment<3>(j) = ClosestEquivalentExpMap(a.segment<3>(j), angles.row(f - 1).segment<3>(j).transpose());
      }
      for (int j = kEulerOffset; j < kNumAngleFeatures; ++j) a[j] = Unwrap(a[j], angles(f - 1, j));
    }
    angles.row(f) = a.transpose();
  }
  EncodedClip out;
  out.start.position = positions.row(0).transpose();
  out.start.heading = initial_heading;
  out.features.resize(n - 1, kNumFeatures);
  for (int f = 1; f < n; ++f) {
    out.features.row(f - 1).head(kNumAngleFeatures) = angles.row(f);
    out.features.row(f - 1).segment(kNumAngleFeatures, kNumAngleFeatures) = angles.row(f) - angles.row(f - 1);
    const Eigen::Vector3d dp = (positions.row(f) - positions.row(f - 1)).transpose();
    out.features.row(f - 1).tail<3>() = (AxisRotation(1, -headings[f]) * dp).transpose();
  }
  return out;
}

Motion DecodeFeatures(const Skeleton& skeleton, const Eigen::MatrixXd& features, const StartState& start,
                      double frame_time) {
  const Resolved res = Resolve(skeleton);
  if (features.cols() != kNumFeatures) {
    throw Error(
        ErrorKind::kModel, skeleton.source(),
        "features have " + std::to_string(features.cols()) + " columns, expected " + std::to_string(kNumFeatures));
  }
  if (features.rows() < 1) throw Error(ErrorKind::kUsage, "", "no feature rows to decode");
  if (!features.allFinite()) throw Error(ErrorKind::kNumeric, "", "features hold non-finite values");
  const Bone& root = skeleton.bone(0);
  const double scale = skeleton.metres_per_unit();
  const int n = static_cast<int>(features.rows()) + 1;
  Motion motion;
  motion.source = "decoded features";
  motion.frame_time = frame_time;
  motion.values = FrameMatrix::Zero(n, skeleton.num_channels());
  Eigen::Vector3d position = start.position;
  for (int f = 0; f < n; ++f) {
    const int row = f == 0 ? 0 : f - 1;
    Eigen::Matrix<double, kNumAngleFeatures, 1> a = features.row(row).head(kNumAngleFeatures).transpose();
    if (f == 0) a -= features.row(0).segment(kNumAngleFeatures, kNumAngleFeatures).transpose();
    double* frame = motion.values.row(f).data();
    const Eigen::Matrix3d world = AxisRotation(1, start.heading) * ExpMap(a.segment<3>(0));
    SetDofRotation(root, root.axis.transpose() * world * root.axis, frame);
    if (f > 0) {
      const Eigen::Vector3d v = features.row(row).tail<3>().transpose();
      position += AxisRotation(1, HeadingY(world)) * v;
    }
    const Eigen::Vector3d t = position / scale - skeleton.root_position();
    for (std::size_t k = 0; k < root.dofs.size(); ++k) {
      if (!IsRotation(root.dofs[k])) frame[root.first_channel + static_cast<int>(k)] = t[DofAxis(root.dofs[k])];
    }
    for (std::size_t i = 0; i < kExpMapBones.size(); ++i) {
      SetDofRotation(skeleton.bone(res.exp_bones[i]), ExpMap(a.segment<3>(3 + 3 * static_cast<int>(i))), frame);
    }
    for (std::size_t i = 0; i < kEulerEntries.size(); ++i) {
      frame[res.euler_channels[i]] = a[kEulerOffset + static_cast<int>(i)];
    }
  }
  return motion;
}

}  // namespace mfgp::mocap
