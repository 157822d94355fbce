#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "analysis/motion_checks.h"
#include "core/constants.h"
#include "mocap/amc.h"
#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "support/motion_fixtures.h"
#include "support/test_paths.h"

using mfgp::kPi;
using namespace mfgp;
using namespace mfgp::analysis;

using mfgp::testing::Cmu02;
using mfgp::testing::RootChannel;
using mfgp::testing::Sliding;

TEST_CASE("cycle period of a noisy multichannel periodic signal", "[checks]") {
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (double period : {9.3, 23.7, 36.2}) {
    Eigen::MatrixXd x(300, 4);
    for (int t = 0; t < 300; ++t) {
      const double p = 2 * kPi * t / period;
      x.row(t) << std::sin(p), 0.5 * std::cos(p + 1), 0.8 * std::sin(2 * p),
          std::sin(p + kPi);  // left/right in antiphase
      for (int c = 0; c < 4; ++c) x(t, c) += noise(rng);
    }
    INFO("period " << period);
    CHECK(std::abs(CyclePeriod(x) - period) < 0.01 * period);
  }
  Eigen::MatrixXd white(300, 3);
  for (Eigen::Index i = 0; i < white.size(); ++i) white.data()[i] = noise(rng);
  CHECK(std::isnan(CyclePeriod(white)));
  CHECK(std::isnan(CyclePeriod(Eigen::MatrixXd::Ones(50, 2))));
}

TEST_CASE("foot skate: a planted pose has none, a sliding one skates at its speed", "[cmu][checks]") {
  const mocap::Skeleton s = Cmu02();
  const SkateReport still = FootSkate(s, Sliding(s, 40, 0.0, [](int) { return 0.0; }));
  CHECK(still.contact_fraction == 1.0);
  CHECK(still.mean_speed < 1e-12);
  const SkateReport slide = FootSkate(s, Sliding(s, 40, 0.7, [](int) { return 0.0; }));
  CHECK(slide.contact_frames == 39);
  CHECK(std::abs(slide.mean_speed - 0.7) < 1e-9);
  CHECK(std::abs(slide.median_speed - 0.7) < 1e-9);
  // Lifted above the contact height on frames 10..19: pairs touching them do not count.
  const SkateReport hop = FootSkate(s, Sliding(s, 40, 0.7, [](int t) { return t >= 10 && t < 20 ? 0.2 : 0.0; }));
  CHECK(hop.contact_frames == 9 + 19);
  CHECK(std::abs(hop.mean_speed - 0.7) < 1e-9);
  // The speed is measured over 1/30 s whatever the frame rate.
  mocap::Motion fast = Sliding(s, 160, 0.7, [](int) { return 0.0; });
  fast.frame_time = 1.0 / 120;
  fast.values.col(RootChannel(s, mocap::Dof::kTx)) /= 4;
  const SkateReport at120 = FootSkate(s, fast);
  CHECK(at120.contact_frames == 160 - 4);
  CHECK(std::abs(at120.mean_speed - 0.7) < 1e-9);
  CHECK(std::abs(hop.ground - FootSkate(s, Sliding(s, 40, 0.0, [](int) { return 0.0; })).ground) < 1e-12);
  const SkateReport pooled = PoolSkate({still, slide});
  CHECK(pooled.contact_frames == 78);
  CHECK(std::abs(pooled.mean_speed - 0.35) < 1e-9);
}

TEST_CASE("checks of a real walk: constant bones, low skate, a cycle near 1 Hz", "[cmu][checks]") {
  const mocap::Skeleton s = Cmu02();
  const mocap::Motion m = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  const MotionReport r = CheckMotion(s, m);
  CHECK(r.finite);
  CHECK(r.bone_length_error < 1e-9);
  INFO("skate median " << r.skate.median_speed << " m/s, cycle " << r.frequency_hz << " Hz");
  CHECK(r.skate.median_speed < 0.2);  // planted feet barely move
  CHECK(r.frequency_hz > 0.7);        // a walking stride cycle, ~1 s
  CHECK(r.frequency_hz < 1.3);
  // Each foot lifts clear of the floor in swing (02_01: 0.075 and 0.085 m); in the rest pose,
  // sliding, neither does.
  INFO("clearance " << r.clearance[0] << " / " << r.clearance[1] << " m");
  for (double c : r.clearance) {
    CHECK(c > 0.05);
    CHECK(c < 0.3);
  }
  const MotionReport rest = CheckMotion(s, Sliding(s, 40, 0.5, [](int) { return 0.0; }));
  for (double c : rest.clearance) CHECK(std::abs(c) < 0.02);
  mocap::Motion broken = m;
  broken.values(3, 5) = std::nan("");
  CHECK_FALSE(CheckMotion(s, broken).finite);
}

TEST_CASE("every-foot skate: zero when planted, the sliding speed when sliding", "[cmu][checks]") {
  const mocap::Skeleton s = Cmu02();
  const SkateReport still = EveryFootSkate(s, Sliding(s, 40, 0.0, [](int) { return 0.0; }));
  CHECK(still.mean_speed < 1e-12);
  const SkateReport slide = EveryFootSkate(s, Sliding(s, 40, 0.7, [](int) { return 0.0; }));
  CHECK(std::abs(slide.mean_speed - 0.7) < 1e-9);
  // In the rest pose every foot point is down: more contact speeds than frames.
  CHECK(slide.contact_frames > 39);
  CHECK(slide.contact_fraction == 1.0);
}
