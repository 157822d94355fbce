// The foot lock (synth/foot_lock.h): two-bone IK and pinned contacts.
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "analysis/motion_checks.h"
#include "core/constants.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/features.h"
#include "model/posterior.h"
#include "model/train.h"
#include "support/synth_fixtures.h"
#include "support/synthetic.h"
#include "support/test_paths.h"
#include "synth/contacts.h"
#include "synth/foot_lock.h"
#include "synth/generate.h"
#include "synth/synthesis.h"

using namespace mfgp;
using namespace mfgp::synth;
using namespace mfgp::analysis;

TEST_CASE("foot lock: two-bone IK reaches its targets, changes only the legs, plants a real walk's feet",
          "[synthesis][footlock][cmu]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  const MotionReport real = CheckMotion(s, walk);
  // Without the ASF's limits the IK is exact: every solved ankle is on its target.
  FootLockOptions bare;
  bare.limits = false;
  mocap::Motion unlimited = walk;
  const FootLockReport exact = FootLock(s, &unlimited, bare);
  CHECK(exact.contacts >= 4);
  CHECK(exact.frames_changed > 0);
  CHECK(exact.max_target_miss < 1e-9);
  // With them (the default), what the limits hold back is reported.
  mocap::Motion m = walk;
  const FootLockReport r = FootLock(s, &m);
  const MotionReport after = CheckMotion(s, m);
  INFO("real walk: skate " << real.skate.mean_speed << ", every foot " << real.every_foot.mean_speed
                           << "; locked: " << after.skate.mean_speed << ", " << after.every_foot.mean_speed
                           << "; contacts " << r.contacts << ", hip " << r.max_hip_change_deg << ", knee "
                           << r.max_knee_change_deg << ", ankle " << r.max_ankle_change_deg << " deg, p95 "
                           << r.p95_hip_knee_change_deg << ", drop " << r.max_root_drop << " m, unreachable "
                           << r.unreachable << ", miss " << r.max_target_miss << " m");
  CHECK(after.every_foot.mean_speed < 0.8 * real.every_foot.mean_speed);
  CHECK(r.max_target_miss < 0.05);
  CHECK(r.p95_hip_knee_change_deg < 15);
  CHECK(after.bone_length_error < 1e-9);
  // Only the femur, tibia and foot DOFs and the root's TY change.
  std::vector<bool> may(static_cast<std::size_t>(s.num_channels()), false);
  for (const char* bone : {"lfemur", "ltibia", "lfoot", "rfemur", "rtibia", "rfoot"}) {
    const mocap::Bone& b = s.bone(s.BoneIndex(bone));
    for (std::size_t k = 0; k < b.dofs.size(); ++k) may[static_cast<std::size_t>(b.first_channel) + k] = true;
  }
  may[1] = true;  // root TY (channels TX TY TZ RX RY RZ)
  for (int c = 0; c < s.num_channels(); ++c) {
    if (!may[static_cast<std::size_t>(c)]) CHECK((m.values.col(c) - walk.values.col(c)).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("foot lock at given contacts pins both feet in double support", "[synthesis][footlock][contacts][cmu]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  // The walk's own contacts, with its root moved 4 cm/s off course: every planted foot slides.
  const LegContactMask own = DetectContacts(s, walk);
  mocap::Motion drift = walk;
  for (int t = 0; t < drift.num_frames(); ++t) drift.values(t, 0) += 0.04 * t * drift.frame_time / s.metres_per_unit();
  const SkateReport before = SkateAtContacts(s, drift, own);
  FootLockOptions bare;
  bare.limits = false;
  mocap::Motion m = drift;
  const FootLockReport r = FootLock(s, &m, bare, &own);
  const SkateReport after = SkateAtContacts(s, m, own);
  INFO("skate at the contacts " << before.mean_speed << " -> " << after.mean_speed << " m/s; p95 change "
                                << r.p95_hip_knee_change_deg << " deg");
  CHECK(after.mean_speed < 0.2 * before.mean_speed);
  CHECK(r.p95_hip_knee_change_deg < 15);
}

TEST_CASE("foot lock: channel ranges widen the ASF's limits, and the training clips give them",
          "[synthesis][footlock][cmu]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  mocap::Motion held = walk, same = walk, free = walk;
  const FootLockReport limited = FootLock(s, &held);
  REQUIRE(limited.max_target_miss > 1e-6);  // the ASF's limits hold a foot back here
  // Ranges inside the limits change nothing; ranges past them let the IK reach every target.
  FootLockOptions inside;
  inside.channel_ranges.assign(static_cast<std::size_t>(s.num_channels()),
                               {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()});
  FootLock(s, &same, inside);
  CHECK((same.values - held.values).cwiseAbs().maxCoeff() == 0.0);
  FootLockOptions wide;
  wide.channel_ranges.assign(static_cast<std::size_t>(s.num_channels()), {-kPi, kPi});
  const FootLockReport widened = FootLock(s, &free, wide);
  CHECK(widened.max_target_miss < 1e-9);
  wide.channel_ranges.pop_back();
  mocap::Motion m = walk;
  CHECK_THROWS_WITH(FootLock(s, &m, wide), Catch::Contains("FootLockOptions.channel_ranges"));
  // The training clips' ranges: every decoded training frame inside, the extremes attained.
  const model::Model model = testing::RealWalkModel(s, walk);
  const std::vector<std::pair<double, double>> ranges = TrainingChannelRanges(model, s);
  REQUIRE(ranges.size() == static_cast<std::size_t>(s.num_channels()));
  const Eigen::MatrixXd features = model.data.normalisation.Undo(model.data.y);
  const mocap::Motion decoded = mocap::DecodeFeatures(s, features, mocap::StartState{}, model::ModelFrameTime(model));
  const int rx = s.bone(s.BoneIndex("lfemur")).first_channel;  // lfemur rx
  CHECK(ranges[static_cast<std::size_t>(rx)].first == decoded.values.col(rx).minCoeff());
  CHECK(ranges[static_cast<std::size_t>(rx)].second == decoded.values.col(rx).maxCoeff());
  for (int c = 0; c < s.num_channels(); ++c) {
    CHECK(decoded.values.col(c).minCoeff() >= ranges[static_cast<std::size_t>(c)].first);
    CHECK(decoded.values.col(c).maxCoeff() <= ranges[static_cast<std::size_t>(c)].second);
  }
}
