#include <catch2/catch.hpp>
#include <cmath>

#include "mocap/amc.h"
#include "mocap/kinematics.h"
#include "mocap/rotation.h"
#include "support/test_paths.h"

using namespace mfgp::mocap;
using mfgp::testing::CmuRoot;
using mfgp::testing::FixturePath;

namespace {
Eigen::Vector3d End(const JointTrajectories& j, int frame, int bone) {
  return j.end.block<1, 3>(frame, 3 * bone).transpose();
}
}  // namespace

TEST_CASE("forward kinematics on the tiny fixture equals hand-computed positions", "[fk]") {
  const Skeleton s = LoadSkeleton(FixturePath("tiny.asf"));
  const Motion m = LoadMotion(FixturePath("tiny.amc"), s);
  const JointTrajectories j = ComputeJointTrajectories(s, m);
  const int hip = s.BoneIndex("hip"), thigh = s.BoneIndex("thigh"), shin = s.BoneIndex("shin");
  // Frame 1: root at (1,2,3) turned 90 degrees about Y: Ry(90) takes x to -z.
  //   hip end   = (1,2,3) + Ry90 (1,0,0)                       = (1, 2, 2)
  //   thigh: C = Rz(90), M = Rx(90): L = C M C^T = Ry(90); R = Ry(180)
  //          end = (1,2,2) + Ry180 (0,0,2)                     = (1, 2, 0)
  //   shin:  L = Rx(-90); R = Ry180 Rx(-90); Rx(-90) (0,-1.5,0) = (0,0,1.5)
  //          end = (1,2,0) + Ry180 (0,0,1.5)                   = (1, 2, -1.5)
  CHECK((End(j, 0, 0) - Eigen::Vector3d(1, 2, 3)).norm() < 1e-12);
  CHECK((End(j, 0, hip) - Eigen::Vector3d(1, 2, 2)).norm() < 1e-12);
  CHECK((End(j, 0, thigh) - Eigen::Vector3d(1, 2, 0)).norm() < 1e-12);
  CHECK((End(j, 0, shin) - Eigen::Vector3d(1, 2, -1.5)).norm() < 1e-12);
  // Frame 2: the rest pose at the origin.
  CHECK((End(j, 1, hip) - Eigen::Vector3d(1, 0, 0)).norm() < 1e-12);
  CHECK((End(j, 1, thigh) - Eigen::Vector3d(1, 0, 2)).norm() < 1e-12);
  CHECK((End(j, 1, shin) - Eigen::Vector3d(1, -1.5, 2)).norm() < 1e-12);
  // Bone starts are parents' ends.
  CHECK((j.start.block<1, 3>(0, 3 * shin) - j.end.block<1, 3>(0, 3 * thigh)).norm() == 0.0);
}

TEST_CASE("the ASF rotation order: first-listed DOF acts first", "[fk]") {
  // thigh "rx ry rz" with rx = 90 and rz = 90 must give M = Rz(90) Rx(90), not Rx(90) Rz(90).
  const Skeleton s = LoadSkeleton(FixturePath("tiny.asf"));
  const Bone& thigh = s.bone(s.BoneIndex("thigh"));
  Eigen::VectorXd frame = Eigen::VectorXd::Zero(s.num_channels());
  frame[thigh.first_channel] = DegToRad(90);
  frame[thigh.first_channel + 2] = DegToRad(90);
  const Eigen::Matrix3d expected = AxisRotation(2, DegToRad(90)) * AxisRotation(0, DegToRad(90));
  CHECK((DofRotation(thigh, frame.data()) - expected).norm() < 1e-15);
}

TEST_CASE("bone lengths stay constant over every frame of every CMU clip", "[fk][cmu]") {
  const auto manifest = mfgp::testing::ReadManifest();
  std::map<std::string, Skeleton> skeletons;
  for (const auto& e : manifest) {
    if (e.frames == 0) skeletons.emplace(e.subject, LoadSkeleton(CmuRoot() + "/" + e.file));
  }
  double worst = 0.0;
  int clips = 0;
  for (const auto& e : manifest) {
    if (e.frames == 0) continue;
    const Skeleton& s = skeletons.at(e.subject);
    const Motion m = LoadMotion(CmuRoot() + "/" + e.file, s);
    const JointTrajectories j = ComputeJointTrajectories(s, m);
    for (int b = 1; b < s.num_bones(); ++b) {
      const double rest = s.bone(b).length * s.metres_per_unit();
      for (int f = 0; f < m.num_frames(); ++f) {
        const double len = (j.end.block<1, 3>(f, 3 * b) - j.start.block<1, 3>(f, 3 * b)).norm();
        worst = std::max(worst, std::abs(len - rest));
      }
    }
    ++clips;
  }
  INFO("clips " << clips << ", worst bone length deviation " << worst << " m");
  CHECK(clips == 73);
  CHECK(worst < 1e-12);
}

TEST_CASE("CMU walks move the root forward and keep the feet near the ground", "[fk][cmu]") {
  const Skeleton s = LoadSkeleton(CmuRoot() + "/35/35.asf");
  const Motion m = LoadMotion(CmuRoot() + "/35/35_01.amc", s);
  const JointTrajectories j = ComputeJointTrajectories(s, m);
  const int toe = s.BoneIndex("ltoes");
  const Eigen::Vector3d p0 = j.start.block<1, 3>(0, 0).transpose();
  const Eigen::Vector3d p1 = j.start.block<1, 3>(m.num_frames() - 1, 0).transpose();
  const double travelled = std::hypot(p1.x() - p0.x(), p1.z() - p0.z());
  CHECK(travelled > 2.0);  // about 3 s of walking
  CHECK(travelled < 8.0);
  const double root_height = p0.y();
  CHECK(root_height > 0.7);
  CHECK(root_height < 1.2);
  double min_toe = 1e9;
  for (int f = 0; f < m.num_frames(); ++f) min_toe = std::min(min_toe, j.end(f, 3 * toe + 1));
  CHECK(std::abs(min_toe) < 0.15);
}
