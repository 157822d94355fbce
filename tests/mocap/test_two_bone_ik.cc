// Two-bone IK and its inverse of DofRotation (mocap/two_bone_ik.h, mocap/kinematics.h).
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <random>

#include "core/constants.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/kinematics.h"
#include "mocap/two_bone_ik.h"
#include "support/motion_fixtures.h"
#include "support/test_paths.h"

using namespace mfgp;
using namespace mfgp::mocap;

namespace {

Eigen::Matrix3d IkTestRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

}  // namespace

TEST_CASE("SetDofRotation inverts DofRotation for a three-DOF bone, on the branch nearer the current values",
          "[mocap][ik]") {
  const Skeleton s = mfgp::testing::Cmu02();
  const Bone& femur = s.bone(s.BoneIndex("lfemur"));
  const RotationDofs dofs = BoneRotationDofs(femur);
  REQUIRE(dofs.channel.size() == 3);
  REQUIRE(dofs.limits.size() == 3);  // the CMU ASF limits every femur DOF
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> frame(static_cast<std::size_t>(s.num_channels()), 0.0);
    const Eigen::Matrix3d m = IkTestRotation(rng);
    SetDofRotation(dofs, m, false, frame.data());
    CHECK((DofRotation(femur, frame.data()) - m).cwiseAbs().maxCoeff() < 1e-12);
    for (int c : dofs.channel) CHECK(std::abs(frame[static_cast<std::size_t>(c)]) <= kPi + 1e-12);
  }
  // Every value kept within the limits when asked (the current value is 0, inside them).
  std::vector<double> frame(static_cast<std::size_t>(s.num_channels()), 0.0);
  SetDofRotation(dofs, AxisRotation(0, 3.0), true, frame.data());
  for (std::size_t i = 0; i < 3; ++i) {
    const double v = frame[static_cast<std::size_t>(dofs.channel[i])];
    CHECK(v >= dofs.limits[i].first - 1e-12);
    CHECK(v <= dofs.limits[i].second + 1e-12);
  }
}

TEST_CASE("two-bone IK puts the ankle on a reachable goal, keeps the foot's world rotation, changes only the leg",
          "[cmu][mocap][ik]") {
  const Skeleton s = mfgp::testing::Cmu02();
  const Motion walk = LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s);
  const int femur = s.BoneIndex("rfemur"), tibia = s.BoneIndex("rtibia"), foot = s.BoneIndex("rfoot");
  const TwoBoneChain chain = MakeTwoBoneChain(s, femur, tibia, foot);
  CHECK(chain.reach > 0.7);  // a CMU leg is about 0.8 m from hip to ankle
  CHECK(chain.reach < 1.0);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> shift(-0.06, 0.06);
  for (int t : {0, 40, 97, 200}) {
    std::vector<double> frame(walk.values.row(t).data(), walk.values.row(t).data() + s.num_channels());
    Pose before, after;
    ForwardKinematics(s, frame.data(), s.metres_per_unit(), &before);
    // A goal 3 to 8 cm nearer the hip (a straight leg cannot reach further), moved sideways too.
    const Eigen::Vector3d ankle = before.end[static_cast<std::size_t>(tibia)];
    const Eigen::Vector3d up = (before.start[static_cast<std::size_t>(femur)] - ankle).normalized();
    const Eigen::Vector3d goal = ankle + (0.055 + shift(rng) / 2.4) * up + Eigen::Vector3d(shift(rng), 0, shift(rng));
    const TwoBoneResult r = SolveTwoBone(s, chain, goal, false, frame.data());
    ForwardKinematics(s, frame.data(), s.metres_per_unit(), &after);
    INFO("frame " << t);
    CHECK(r.reachable);
    CHECK((after.end[static_cast<std::size_t>(tibia)] - goal).norm() < 1e-9);
    CHECK((r.reached - goal).norm() < 1e-9);
    // The foot's DOFs (rx rz) cannot hold every world rotation: it keeps it up to the dropped twist.
    const double foot_turn = Eigen::AngleAxisd(after.rotation[static_cast<std::size_t>(foot)] *
                                               before.rotation[static_cast<std::size_t>(foot)].transpose())
                                 .angle();
    CHECK(foot_turn < 0.2);
    CHECK(r.upper_change_deg > 0);
    std::vector<bool> in_chain(static_cast<std::size_t>(s.num_channels()), false);
    for (int b : {femur, tibia, foot})
      for (std::size_t k = 0; k < s.bone(b).dofs.size(); ++k)
        in_chain[static_cast<std::size_t>(s.bone(b).first_channel) + k] = true;
    for (int c = 0; c < s.num_channels(); ++c)
      if (!in_chain[static_cast<std::size_t>(c)]) CHECK(frame[static_cast<std::size_t>(c)] == walk.values(t, c));
  }
  // A goal out of reach: the leg points at it, straight, and says so.
  std::vector<double> frame(walk.values.row(0).data(), walk.values.row(0).data() + s.num_channels());
  Pose pose;
  ForwardKinematics(s, frame.data(), s.metres_per_unit(), &pose);
  const Eigen::Vector3d hip = pose.start[static_cast<std::size_t>(femur)];
  const Eigen::Vector3d far = hip + Eigen::Vector3d(0.1, -2.0, 0.3);
  const TwoBoneResult r = SolveTwoBone(s, chain, far, false, frame.data());
  CHECK_FALSE(r.reachable);
  CHECK(std::abs((r.reached - hip).norm() - chain.reach) < 1e-6);
  CHECK((r.reached - hip).normalized().dot((far - hip).normalized()) > 1 - 1e-9);
  // A lower bone that is not a hinge is refused.
  CHECK_THROWS_AS(MakeTwoBoneChain(s, s.BoneIndex("lowerback"), s.BoneIndex("upperback"), s.BoneIndex("thorax")),
                  Error);
}
