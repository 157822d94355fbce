#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "analysis/motion_checks.h"
#include "core/constants.h"
#include "mocap/amc.h"
#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "support/test_paths.h"

using mfgp::kPi;
using namespace mfgp;
using namespace mfgp::analysis;

namespace {

mocap::Skeleton Cmu02() { return mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf"); }

int Channel(const mocap::Skeleton& s, const std::string& bone, mocap::Dof dof) {
  const mocap::Bone& b = s.bone(s.BoneIndex(bone));
  for (std::size_t k = 0; k < b.dofs.size(); ++k) {
    if (b.dofs[k] == dof) return b.first_channel + static_cast<int>(k);
  }
  return -1;
}

// The rest pose sliding along x at `speed` m/s, with the root raised by `lift(t)` metres.
template <typename Lift>
mocap::Motion Sliding(const mocap::Skeleton& s, int frames, double speed, Lift lift) {
  mocap::Motion m;
  m.frame_time = 1.0 / 30;
  m.values = mocap::FrameMatrix::Zero(frames, s.num_channels());
  const double unit = s.metres_per_unit();
  for (int t = 0; t < frames; ++t) {
    m.values(t, Channel(s, "root", mocap::Dof::kTx)) = speed * t * m.frame_time / unit;
    m.values(t, Channel(s, "root", mocap::Dof::kTy)) = lift(t) / unit;
  }
  return m;
}

}  // namespace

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
  fast.values.col(Channel(s, "root", mocap::Dof::kTx)) /= 4;
  const SkateReport at120 = FootSkate(s, fast);
  CHECK(at120.contact_frames == 160 - 4);
  CHECK(std::abs(at120.mean_speed - 0.7) < 1e-9);
  CHECK(std::abs(hop.ground - FootSkate(s, Sliding(s, 40, 0.0, [](int) { return 0.0; })).ground) < 1e-12);
  const SkateReport pooled = PoolSkate({still, slide});
  CHECK(pooled.contact_frames == 78);
  CHECK(std::abs(pooled.mean_speed - 0.35) < 1e-9);
}

TEST_CASE("PlaceOnGround puts the local ground at the given height", "[cmu][checks]") {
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

TEST_CASE("RootFromFeet: a walk on a treadmill gets its travel back from its legs", "[cmu][checks]") {
  const mocap::Skeleton s = Cmu02();
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  const MotionReport real = CheckMotion(s, walk);
  // The same legs with the root held in place horizontally: the feet slide at the walking speed.
  mocap::Motion treadmill = walk;
  const int tx = Channel(s, "root", mocap::Dof::kTx), tz = Channel(s, "root", mocap::Dof::kTz);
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
