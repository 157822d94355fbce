// How feet land (analysis/landing.h), on motions whose figures follow by hand.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "analysis/landing.h"
#include "core/error.h"
#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "support/motion_fixtures.h"

using namespace mfgp;
using namespace mfgp::analysis;

using mfgp::testing::Cmu02;
using mfgp::testing::RootChannel;

namespace {

// The rest pose (both ankles at one height): still until frame `still_until`, then along x at
// `speed` m/s; the root raised by `lift` metres at frames < `lifted_until`.
mocap::Motion StillThenMoving(const mocap::Skeleton& s, int frames, int still_until, double speed, int lifted_until,
                              double lift) {
  mocap::Motion m;
  m.frame_time = 1.0 / 30;
  m.values = mocap::FrameMatrix::Zero(frames, s.num_channels());
  const double unit = s.metres_per_unit();
  for (int t = 0; t < frames; ++t) {
    m.values(t, RootChannel(s, mocap::Dof::kTx)) =
        t < still_until ? 0.0 : speed * (t - still_until) * m.frame_time / unit;
    m.values(t, RootChannel(s, mocap::Dof::kTy)) = t < lifted_until ? lift / unit : 0.0;
  }
  return m;
}

LegContactMask Mask(int frames, std::initializer_list<std::pair<int, int>> left,
                    std::initializer_list<std::pair<int, int>> right) {
  LegContactMask down = {std::vector<bool>(static_cast<std::size_t>(frames)),
                         std::vector<bool>(static_cast<std::size_t>(frames))};
  for (auto [a, b] : left)
    for (int t = a; t <= b; ++t) down[0][static_cast<std::size_t>(t)] = true;
  for (auto [a, b] : right)
    for (int t = a; t <= b; ++t) down[1][static_cast<std::size_t>(t)] = true;
  return down;
}

}  // namespace

TEST_CASE("landing figures of a still, then sliding, motion follow by hand", "[checks][landing][cmu]") {
  const mocap::Skeleton s = Cmu02();
  // Frames 0..4 raised 0.1 m (out of the 5 cm band); 5..24 still; 25..39 at 1.5 m/s.
  const mocap::Motion m = StillThenMoving(s, 40, 25, 1.5, 5, 0.1);
  // Left down 12..30 (onset 12); right down 0..3 (onset at 0: no 10 frames before it, not measured)
  // and 30..39 (onset 30).
  const LandingReport r = MeasureLanding(s, m, Mask(40, {{12, 30}}, {{0, 3}, {30, 39}}));
  // 35 low frames: 20 still (5..24) and 15 moving (25..39; the last frame takes the last pair); the
  // element of rank 17 is a still one.
  REQUIRE(r.low_speeds.size() == 35);
  CHECK(r.low_ankle_speed == Approx(0.0).margin(1e-9));
  REQUIRE(r.onsets == 2);
  // Left onset 12: frames 11..9 still; right onset 30: frames 29..27 at 1.5 m/s.
  REQUIRE(r.approach_speeds.size() == 2);
  CHECK(r.approach_speeds[0] == Approx(0.0).margin(1e-9));
  CHECK(r.approach_speeds[1] == Approx(1.5).epsilon(1e-9));
  CHECK(r.approach_speed == Approx(0.75).epsilon(1e-9));
  // The rest pose's ankles are not at one height (the ASF's legs differ by a few mm).
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(s, m);
  const double left = j.start(10, 3 * s.BoneIndex("lfoot") + 1), right = j.start(10, 3 * s.BoneIndex("rfoot") + 1);
  const double lowest = std::min(left, right);
  REQUIRE(r.approach_height.size() == 10);
  REQUIRE(r.approach_speed_profile.size() == 10);
  for (int tau = 1; tau <= 10; ++tau) {
    const std::size_t i = static_cast<std::size_t>(tau - 1);
    // Left: frames 12 - tau; those below 5 are raised 0.1 m. Right: frames 30 - tau, none raised.
    CHECK(r.approach_height[i] ==
          Approx(0.5 * ((left - lowest + (12 - tau < 5 ? 0.1 : 0.0)) + (right - lowest))).margin(1e-9));
    // Right: frames 30 - tau >= 25 move at 1.5 m/s (frame 24's pair 24 -> 25 is still).
    CHECK(r.approach_speed_profile[i] == Approx(30 - tau >= 25 ? 0.75 : 0.0).margin(1e-9));
  }
  CHECK(r.down_fraction[0] == Approx(19.0 / 40));
  CHECK(r.down_fraction[1] == Approx(14.0 / 40));
  CHECK(r.min_down_fraction == Approx(14.0 / 40));

  // A sliding motion has every frame low at its speed.
  const LandingReport sliding = MeasureLanding(s, StillThenMoving(s, 30, 0, 0.8, 0, 0), Mask(30, {{15, 29}}, {}));
  CHECK(sliding.low_ankle_speed == Approx(0.8).epsilon(1e-9));
  CHECK(sliding.approach_speed == Approx(0.8).epsilon(1e-9));

  // Flags that are not one per frame, and a skeleton without the ankle, are refused.
  CHECK_THROWS_AS(MeasureLanding(s, m, Mask(39, {}, {})), Error);
  LandingOptions no_ankle;
  no_ankle.ankles = {"lfoot", "rhoof"};
  CHECK_THROWS_WITH(MeasureLanding(s, m, Mask(40, {}, {}), no_ankle), Catch::Contains("rhoof"));
}

TEST_CASE("landing figures pool over clips by frame and by onset, and stride length is speed over frequency",
          "[checks][landing]") {
  LandingReport a, b;
  a.low_speeds = {0.1, 0.2, 0.3};
  a.approach_speeds = {1.0};
  a.onsets = 1;
  a.approach_height = {0.01, 0.02};
  a.approach_speed_profile = {1.0, 2.0};
  a.down_fraction = {0.4, 0.5};
  b.low_speeds = {0.4, 0.5};
  b.approach_speeds = {2.0, 4.0};
  b.onsets = 2;
  b.approach_height = {0.04, 0.05};
  b.approach_speed_profile = {4.0, 5.0};
  b.down_fraction = {0.2, 0.3};
  const LandingReport p = PoolLanding({a, b});
  CHECK(p.low_speeds.size() == 5);
  CHECK(p.low_ankle_speed == Approx(0.3));
  CHECK(p.onsets == 3);
  CHECK(p.approach_speed == Approx(7.0 / 3));
  CHECK(p.approach_height[0] == Approx((0.01 + 2 * 0.04) / 3));
  CHECK(p.approach_speed_profile[1] == Approx((2.0 + 2 * 5.0) / 3));
  CHECK(p.down_fraction[0] == Approx(0.3));
  CHECK(p.min_down_fraction == Approx(0.3));

  MotionReport m;
  m.speed = 1.5;
  m.frequency_hz = 0.75;
  CHECK(StrideLength(m) == Approx(2.0));
  m.frequency_hz = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::isnan(StrideLength(m)));
}
