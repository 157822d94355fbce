// Foot contacts learned from the training clips (synth/contacts.h).
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "analysis/motion_checks.h"
#include "core/constants.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/features.h"
#include "model/posterior.h"
#include "model/train.h"
#include "support/motion_fixtures.h"
#include "support/synth_fixtures.h"
#include "support/synthetic.h"
#include "support/test_paths.h"
#include "synth/contacts.h"
#include "synth/foot_lock.h"
#include "synth/motion_edit.h"
#include "synth/synthesis.h"

using namespace mfgp;
using namespace mfgp::synth;
using namespace mfgp::analysis;

using mfgp::testing::RealWalkModel;

TEST_CASE("learned contacts: a real walk's labels come back at its own inputs, skate measured at them",
          "[synthesis][contacts][cmu]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  const model::Model m = RealWalkModel(s, walk);
  // A "synthesis" at the training points themselves: the regression must give the labels back.
  Synthesis at_training;
  at_training.content = m.Points(m.config.ContentFactor());
  at_training.style.resize(m.config.factors.size());
  const LearnedContacts c = LearnContacts(m, s, at_training);
  const int rows = m.data.num_points();
  REQUIRE(c.labels.rows() == rows);
  REQUIRE(c.probability.rows() == rows + 1);
  int agree = 0;
  for (int r = 0; r < rows; ++r)
    for (int leg = 0; leg < 2; ++leg) agree += (c.probability(r + 1, leg) > 0.5) == (c.labels(r, leg) > 0.5) ? 1 : 0;
  INFO("label fractions " << c.label_fraction[0] << ", " << c.label_fraction[1] << "; agreement " << agree << " of "
                          << 2 * rows);
  // Each leg of a walk is down for a good part of the clip (low and slow), and not all of it.
  for (int leg = 0; leg < 2; ++leg) {
    CHECK(c.label_fraction[leg] > 0.15);
    CHECK(c.label_fraction[leg] < 0.8);
  }
  CHECK(agree >= 0.9 * 2 * rows);
  // The labels are DetectContacts of the decoded clip: the clip itself but for its toes, which the
  // feature drops (they decode to their rest pose), so a few frames differ.
  const LegContactMask own = DetectContacts(s, walk);
  int same = 0;
  for (int r = 0; r < rows; ++r)
    for (int leg = 0; leg < 2; ++leg)
      same += (c.labels(r, leg) > 0.5) == own[static_cast<std::size_t>(leg)][static_cast<std::size_t>(r + 1)] ? 1 : 0;
  CHECK(same >= 0.9 * 2 * rows);
  // Skate at contacts: a captured planted foot barely moves; the same legs on a treadmill slide at
  // about the walking speed, and RootFromFeet at those contacts brings them back to rest.
  const SkateReport planted = SkateAtContacts(s, walk, own);
  CHECK(planted.contact_frames > rows / 4);
  CHECK(planted.mean_speed < 0.3);
  mocap::Motion treadmill = walk;
  for (int ch : {0, 2}) treadmill.values.col(ch).setConstant(walk.values(0, ch));  // root TX, TZ
  const MotionReport real = CheckMotion(s, walk);
  const SkateReport sliding = SkateAtContacts(s, treadmill, own);
  CHECK(sliding.mean_speed > 0.7 * real.speed);
  mocap::Motion fixed = treadmill;
  const RootFromFeetReport back = RootFromFeet(s, &fixed, {}, &own);
  const SkateReport after = SkateAtContacts(s, fixed, own);
  INFO("planted " << planted.mean_speed << ", treadmill " << sliding.mean_speed << ", root from the contacts "
                  << after.mean_speed << " m/s; speed " << back.speed_after << " against " << real.speed);
  CHECK(after.mean_speed < 0.5 * planted.mean_speed);
  CHECK(std::abs(back.speed_after - real.speed) < 0.15 * real.speed);
  // Step 4: a leg said to be down at every frame keeps only the frames where its foot is low (3 cm
  // here; a walk's swinging foot is mostly under the default 10 cm); the clip's own contacts
  // (within 5 cm) lose none to the default.
  LearnedContacts all_down;
  all_down.down = {std::vector<bool>(walk.num_frames(), true), std::vector<bool>(walk.num_frames(), true)};
  DropRaisedContacts(s, walk, 0.03, &all_down);
  LearnedContacts own_down;
  own_down.down = own;
  DropRaisedContacts(s, walk, 0.1, &own_down);
  INFO("raised: " << all_down.raised << " of " << 2 * walk.num_frames() << "; down " << all_down.down_fraction[0]
                  << ", " << all_down.down_fraction[1]);
  CHECK(all_down.raised > walk.num_frames() / 4);
  for (double f : all_down.down_fraction) {
    CHECK(f > 0.1);
    CHECK(f < 0.9);
  }
  CHECK(SkateAtContacts(s, walk, all_down.down).height_p95 <= 0.03);
  CHECK(own_down.raised == 0);
  // Flags of the wrong length are refused.
  LegContactMask short_mask = own;
  short_mask[1].pop_back();
  CHECK_THROWS_AS(SkateAtContacts(s, walk, short_mask), Error);
  CHECK_THROWS_AS(RootFromFeet(s, &fixed, {}, &short_mask), Error);
  mocap::Motion locked = walk;
  CHECK_THROWS_AS(FootLock(s, &locked, {}, &short_mask), Error);
  LearnedContacts short_contacts;
  short_contacts.down = short_mask;
  CHECK_THROWS_AS(DropRaisedContacts(s, walk, 0.1, &short_contacts), Error);
}

TEST_CASE("learned contacts grow back onto the frames where the foot has already stopped",
          "[synthesis][contacts][cmu]") {
  const mocap::Skeleton s = testing::Cmu02();
  // The rest pose moving along x at 2 m/s until frame 10, still from there; frame 11 raised 0.1 m.
  mocap::Motion m;
  m.frame_time = 1.0 / 30;
  m.values = mocap::FrameMatrix::Zero(30, s.num_channels());
  const double unit = s.metres_per_unit();
  for (int t = 0; t < 30; ++t) {
    m.values(t, testing::RootChannel(s, mocap::Dof::kTx)) = 2.0 * std::min(t, 10) * m.frame_time / unit;
    m.values(t, testing::RootChannel(s, mocap::Dof::kTy)) = t == 11 ? 0.1 / unit : 0.0;
  }
  LearnedContacts c;
  c.down = {std::vector<bool>(30), std::vector<bool>(30)};
  for (int t = 16; t < 30; ++t) c.down[0][static_cast<std::size_t>(t)] = true;   // left: learned from 16
  for (int t = 20; t <= 22; ++t) c.down[1][static_cast<std::size_t>(t)] = true;  // right: 20..22
  ExtendToStill(s, m, 0.05, 0.5, &c);
  // Left grows back over the still, low frames 15..12 and stops at the raised frame 11; right
  // grows back to 12 too, and not forwards (a lift-off is left to the learned end).
  for (int t = 0; t < 30; ++t) {
    INFO("frame " << t);
    CHECK(c.down[0][static_cast<std::size_t>(t)] == (t >= 12));
    CHECK(c.down[1][static_cast<std::size_t>(t)] == (t >= 12 && t <= 22));
  }
  CHECK(c.extended == 4 + 8);
  CHECK(c.down_fraction[0] == Approx(18.0 / 30));
  CHECK(c.down_fraction[1] == Approx(11.0 / 30));
  // A foot that still moves faster than the threshold is not taken: at 2 m/s nothing grows.
  LearnedContacts moving;
  moving.down = {std::vector<bool>(30), std::vector<bool>(30)};
  moving.down[0][9] = true;
  ExtendToStill(s, m, 0.05, 0.5, &moving);
  CHECK(moving.extended == 0);
  CHECK_THROWS_AS(ExtendToStill(s, m, 0.05, 0.5, &(moving = LearnedContacts{})), Error);
}
