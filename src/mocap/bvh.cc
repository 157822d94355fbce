#include "mocap/bvh.h"

#include <cstdio>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text.h"
#include "mocap/kinematics.h"
#include "mocap/rotation.h"

namespace mfgp::mocap {

namespace {

class BvhWriter {
 public:
  BvhWriter(const Skeleton& skeleton, const BvhOptions& options)
      : skeleton_(skeleton), options_(options), scale_(options.metres ? skeleton.metres_per_unit() : 1.0) {
    for (int a : options.rotation_order) {
      rotation_channels_ += ' ';
      rotation_channels_ += static_cast<char>('X' + a);
      rotation_channels_ += "rotation";
    }
  }

  void Hierarchy(std::string* out) {
    *out += "HIERARCHY\n";
    Joint(0, 0, out);
  }

  void Motion(const mocap::Motion& motion, std::string* out) {
    *out += "MOTION\nFrames: " + std::to_string(motion.num_frames()) + "\n";
    *out += StringPrintf("Frame Time: %.8f\n", motion.frame_time);
    const int n = skeleton_.num_bones();
    std::vector<Eigen::Vector3d> previous(n, Eigen::Vector3d::Zero());
    for (int f = 0; f < motion.num_frames(); ++f) {
      const double* frame = motion.values.row(f).data();
      std::string line;
      for (int b = 0; b < n; ++b) {
        const Bone& bone = skeleton_.bone(b);
        if (b == 0) {
          const Eigen::Vector3d p = scale_ * (skeleton_.root_position() + RootTranslation(bone, frame));
          for (int i = 0; i < 3; ++i) Number(p[i], &line);
        }
        // Local rotation L = C M C^T  [docs/formats.md, Rotations; BVH]
        const Eigen::Matrix3d local = bone.axis * DofRotation(bone, frame) * bone.axis.transpose();
        Eigen::Vector3d e = EulerFromMatrix(local, options_.rotation_order);
        for (int i = 0; i < 3; ++i) {
          double deg = RadToDeg(e[i]);
          if (f > 0) deg = previous[b][i] + RadToDeg(Unwrap(DegToRad(deg - previous[b][i]), 0.0));
          previous[b][i] = deg;
          Number(deg, &line);
        }
      }
      line.back() = '\n';
      *out += line;
    }
  }

 private:
  void Number(double v, std::string* out) const {
    if (v > -0.5 * kTiny() && v < 0.5 * kTiny()) v = 0.0;  // avoid "-0.000000"
    *out += StringPrintf("%.*f ", options_.precision, v);
  }
  double kTiny() const {
    double t = 1.0;
    for (int i = 0; i < options_.precision; ++i) t *= 0.1;
    return t;
  }

  void Offset(const Eigen::Vector3d& o, const std::string& indent, std::string* out) const {
    *out += indent + "OFFSET";
    std::string numbers;
    for (int i = 0; i < 3; ++i) {
      numbers += ' ';
      Number(scale_ * o[i], &numbers);
      numbers.pop_back();
    }
    *out += numbers + "\n";
  }

  void Joint(int b, int depth, std::string* out) {
    const Bone& bone = skeleton_.bone(b);
    const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
    *out += indent + (b == 0 ? "ROOT " : "JOINT ") + bone.name + "\n" + indent + "{\n";
    const Eigen::Vector3d offset = bone.parent < 0 ? Eigen::Vector3d::Zero() : skeleton_.bone(bone.parent).Offset();
    Offset(offset, indent + "  ", out);
    *out += indent + "  CHANNELS " +
            (b == 0 ? "6 Xposition Yposition Zposition" + rotation_channels_ : "3" + rotation_channels_) + "\n";
    if (bone.children.empty()) {
      *out += indent + "  End Site\n" + indent + "  {\n";
      Offset(bone.Offset(), indent + "    ", out);
      *out += indent + "  }\n";
    }
    for (int c : bone.children) Joint(c, depth + 1, out);
    *out += indent + "}\n";
  }

  const Skeleton& skeleton_;
  BvhOptions options_;
  double scale_;
  std::string rotation_channels_;
};

}  // namespace

std::string FormatBvh(const Skeleton& skeleton, const Motion& motion, const BvhOptions& options) {
  if (motion.values.cols() != skeleton.num_channels()) {
    throw Error(ErrorKind::kUsage, motion.source,
                "motion has " + std::to_string(motion.values.cols()) + " channels, skeleton has " +
                    std::to_string(skeleton.num_channels()));
  }
  if (options.precision < 1 || options.precision > 12) {
    throw Error(ErrorKind::kUsage, "", "BVH precision must be 1..12 decimals");
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(motion.num_frames()) * 1500 + 8000);
  BvhWriter writer(skeleton, options);
  writer.Hierarchy(&out);
  writer.Motion(motion, &out);
  return out;
}

void WriteBvh(const std::string& path, const Skeleton& skeleton, const Motion& motion, const BvhOptions& options) {
  WriteFileAtomically(path, FormatBvh(skeleton, motion, options));
}

}  // namespace mfgp::mocap
