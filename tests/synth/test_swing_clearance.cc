// The swing clearance (synth/swing_clearance.h): a swinging ankle below the floor is lifted to it by
// two-bone IK, the contact frames and the other leg untouched; the floor of real clips.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/constants.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/kinematics.h"
#include "support/test_paths.h"
#include "synth/foot_lock.h"
#include "synth/swing_clearance.h"

using namespace mfgp;
using namespace mfgp::synth;

namespace {

// The ankle heights (the ends of the tibias) of a leg, above the motion's lowest ankle.
std::vector<double> AnkleHeights(const mocap::Skeleton& s, const mocap::Motion& m, const char* tibia) {
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(s, m);
  const int l = s.BoneIndex("ltibia"), r = s.BoneIndex("rtibia"), b = s.BoneIndex(tibia);
  const double lowest = std::min(j.end.col(3 * l + 1).minCoeff(), j.end.col(3 * r + 1).minCoeff());
  std::vector<double> h;
  for (int t = 0; t < m.num_frames(); ++t) h.push_back(j.end(t, 3 * b + 1) - lowest);
  return h;
}

}  // namespace

TEST_CASE("swing clearance: a two-bone leg swinging below the floor is lifted to it, contacts unchanged",
          "[synthesis][clearance]") {
  // biped.asf (made by mfgp): straight legs at rest. The left leg is down in frames 0..2 and
  // 9..11 and swings between, its knee bent a little (the ankle 1 to 4 cm up); the right is down.
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::FixturePath("biped.asf"));
  mocap::Motion m;
  m.frame_time = 1.0 / 30;
  m.values = mocap::FrameMatrix::Zero(12, s.num_channels());
  const int hip = s.bone(s.BoneIndex("lfemur")).Channel(mocap::Dof::kRx);
  const int knee = s.bone(s.BoneIndex("ltibia")).Channel(mocap::Dof::kRx);
  for (int t = 3; t <= 8; ++t) {
    m.values(t, hip) = (-6.0 - (t % 3)) * kPi / 180;  // radians
    m.values(t, knee) = (8.0 + 2 * (t % 3)) * kPi / 180;
  }
  analysis::LegContactMask down = {std::vector<bool>(12, false), std::vector<bool>(12, true)};
  for (int t : {0, 1, 2, 9, 10, 11}) down[0][static_cast<std::size_t>(t)] = true;
  const std::vector<double> before = AnkleHeights(s, m, "ltibia");
  double highest_swing = 0;
  for (int t = 3; t <= 8; ++t) highest_swing = std::max(highest_swing, before[static_cast<std::size_t>(t)]);
  REQUIRE(highest_swing > 0.001);
  // A floor above every swinging frame: 2 cm higher 1..3 frames before the onset, 3 cm further.
  ClearanceFloor floor;
  floor.frame_time = m.frame_time;
  floor.before_onset = {highest_swing + 0.02, highest_swing + 0.02, highest_swing + 0.02};
  floor.swing = highest_swing + 0.03;
  mocap::Motion lifted = m;
  const SwingClearanceReport r = SwingClearance(s, &lifted, down, floor);
  CHECK(r.frames_lifted == 6);
  CHECK(r.max_miss < 1e-9);
  const std::vector<double> after = AnkleHeights(s, lifted, "ltibia");
  for (int t = 3; t <= 8; ++t) {
    INFO("frame " << t);
    CHECK(after[static_cast<std::size_t>(t)] == Approx(floor.At((9 - t) * m.frame_time)).margin(1e-9));
    CHECK(after[static_cast<std::size_t>(t)] > before[static_cast<std::size_t>(t)]);
  }
  CHECK(floor.At(2 * m.frame_time) == floor.before_onset[1]);  // 2 frames before: entry 1
  CHECK(floor.At(6 * m.frame_time) == floor.swing);
  // The contact frames, and the right leg, are as they were: every contact starts where it did.
  for (int t : {0, 1, 2, 9, 10, 11}) CHECK(lifted.values.row(t) == m.values.row(t));
  for (const char* bone : {"rfemur", "rtibia", "rfoot"}) {
    const mocap::Bone& b = s.bone(s.BoneIndex(bone));
    for (const mocap::Dof d : b.dofs) CHECK(lifted.values.col(b.Channel(d)) == m.values.col(b.Channel(d)));
  }
  // A floor below the swing lifts nothing.
  floor.before_onset = {0.0, 0.0, 0.0};
  floor.swing = 0.0;
  mocap::Motion same = m;
  CHECK(SwingClearance(s, &same, down, floor).frames_lifted == 0);
  CHECK(same.values == m.values);
  // One flag per frame and leg, or a usage error.
  down[0].pop_back();
  CHECK_THROWS_AS(SwingClearance(s, &same, down, floor), Error);
}

TEST_CASE("swing clearance: the floor of a real walk, and that walk kept above its own lowest floor",
          "[synthesis][clearance][cmu]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  const analysis::LegContactMask down = DetectContacts(s, walk);
  const ClearanceFloor lowest = MeasureClearanceFloor(s, {walk}, {down}, 0.0);
  REQUIRE(lowest.onsets >= 4);
  REQUIRE(lowest.before_onset.size() == 10);  // 1/3 s at 30 Hz
  // The floor at percentile 0 is the lowest swinging ankle at each time before an onset, computed
  // here again from the joint heights.
  const std::vector<double> left = AnkleHeights(s, walk, "ltibia"), right = AnkleHeights(s, walk, "rtibia");
  std::vector<double> expect(10, 1e9);
  for (std::size_t leg = 0; leg < 2; ++leg) {
    const std::vector<double>& h = leg == 0 ? left : right;
    for (std::size_t t = 1; t < down[leg].size(); ++t) {
      if (!down[leg][t] || down[leg][t - 1]) continue;
      for (std::size_t k = 1; k <= 10 && k <= t && !down[leg][t - k]; ++k)
        expect[k - 1] = std::min(expect[k - 1], h[t - k]);
    }
  }
  for (std::size_t k = 0; k < 10; ++k) {
    if (expect[k] < 1e9) CHECK(lowest.before_onset[k] == Approx(expect[k]).margin(1e-12));
  }
  // The walk is never below its own lowest floor; a median floor lifts part of its swing.
  mocap::Motion m = walk;
  CHECK(SwingClearance(s, &m, down, lowest).frames_lifted == 0);
  const ClearanceFloor median = MeasureClearanceFloor(s, {walk}, {down}, 0.5);
  const SwingClearanceReport r = SwingClearance(s, &m, down, median);
  CHECK(r.frames_lifted > 0);
  CHECK(r.max_lift < 0.1);
  CHECK(r.max_knee_change_deg < 30);
}
