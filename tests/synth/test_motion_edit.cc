// Motion editing (synth/motion_edit.h): the motion on the floor, the root's travel from the feet.
#include <catch2/catch.hpp>
#include <cmath>

#include "analysis/motion_checks.h"
#include "mocap/amc.h"
#include "mocap/motion.h"
#include "support/motion_fixtures.h"
#include "support/test_paths.h"
#include "synth/motion_edit.h"

using namespace mfgp;
using namespace mfgp::analysis;
using namespace mfgp::synth;
using mfgp::testing::Cmu02;
using mfgp::testing::RootChannel;
using mfgp::testing::Sliding;

TEST_CASE("PlaceOnGround puts the local ground at the given height", "[cmu][motion-edit]") {
  const mocap::Skeleton s = Cmu02();
  mocap::Motion m = Sliding(s, 10, 0.5, [](int) { return 0.3; });
  PlaceOnGround(s, 0.0, &m);
  CHECK(std::abs(FootSkate(s, m).ground) < 1e-12);
  PlaceOnGround(s, 0.25, &m);
  CHECK(std::abs(FootSkate(s, m).ground - 0.25) < 1e-12);
  // A motion that rises 10 cm after 1 s (as a transition to a gait with longer legs): placed
  // frame by frame, both ends are on the floor; one global shift would leave the end floating.
  mocap::Motion step = Sliding(s, 150, 0.5, [](int t) { return t < 30 ? 0.3 : 0.4; });
  PlaceOnGround(s, 0.0, &step);
  const Eigen::VectorXd ground = LocalGround(s, step);
  CHECK(std::abs(ground(0)) < 1e-12);
  CHECK(std::abs(ground(149)) < 1e-12);
  CHECK(ground.cwiseAbs().maxCoeff() < 0.1);
}

TEST_CASE("RootFromFeet: a walk on a treadmill gets its travel back from its legs", "[cmu][motion-edit]") {
  const mocap::Skeleton s = Cmu02();
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  const MotionReport real = CheckMotion(s, walk);
  // The same legs with the root held in place horizontally: the feet slide at the walking speed.
  mocap::Motion treadmill = walk;
  const int tx = RootChannel(s, mocap::Dof::kTx), tz = RootChannel(s, mocap::Dof::kTz);
  treadmill.values.col(tx).setConstant(walk.values(0, tx));
  treadmill.values.col(tz).setConstant(walk.values(0, tz));
  const double skate_before = FootSkate(s, treadmill).mean_speed;
  mocap::Motion fixed = treadmill;
  const RootFromFeetReport r = RootFromFeet(s, &fixed);
  const MotionReport after = CheckMotion(s, fixed);
  INFO("real walk " << real.speed << " m/s, skate " << real.skate.mean_speed << "; treadmill skate " << skate_before
                    << "; from the feet " << r.speed_after << " m/s, skate " << after.skate.mean_speed);
  CHECK(skate_before > 0.8);
  CHECK(r.speed_before < 1e-12);
  CHECK(r.pinned_pairs > walk.num_frames() / 2);
  // The travel comes back within 10% of the captured speed, and the lowest foot no longer slides.
  CHECK(std::abs(r.speed_after - real.speed) < 0.1 * real.speed);
  CHECK(after.skate.mean_speed < 0.25 * real.skate.mean_speed);
  // Only the root's horizontal translation changed.
  for (int c = 0; c < s.num_channels(); ++c) {
    if (c == tx || c == tz) continue;
    CHECK((fixed.values.col(c) - treadmill.values.col(c)).cwiseAbs().maxCoeff() == 0.0);
  }
  CHECK(after.bone_length_error < 1e-9);
  CHECK(std::abs(r.speed_after - after.speed) < 1e-9);
}
