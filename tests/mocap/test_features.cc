#include <catch2/catch.hpp>
#include <cmath>
#include <set>

#include "core/error.h"
#include "io/clip_list.h"
#include "mocap/amc.h"
#include "mocap/features.h"
#include "mocap/kinematics.h"
#include "mocap/rotation.h"
#include "support/test_paths.h"

using namespace mfgp;
using namespace mfgp::mocap;
using mfgp::testing::CmuRoot;
using mfgp::testing::FixturePath;

namespace {

// Largest distance between the end positions of the kept bones of two motions.
double KeptBoneError(const Skeleton& s, const Motion& a, const Motion& b) {
  REQUIRE(a.num_frames() == b.num_frames());
  const JointTrajectories ja = ComputeJointTrajectories(s, a);
  const JointTrajectories jb = ComputeJointTrajectories(s, b);
  double worst = 0.0;
  for (const std::string& name : FeatureKeptBones(s)) {
    const int bone = s.BoneIndex(name);
    for (int f = 0; f < a.num_frames(); ++f) {
      worst = std::max(worst, (ja.end.block<1, 3>(f, 3 * bone) - jb.end.block<1, 3>(f, 3 * bone)).norm());
    }
  }
  return worst;
}

std::vector<io::LoadedClip> PaperClips() {
  std::vector<io::LoadedClip> clips;
  for (const char* list : {"paper-train.json", "paper-test.json"}) {
    const io::ClipList l = io::LoadClipList(std::string(MFGP_SOURCE_DIR) + "/configs/" + list);
    auto loaded = io::LoadClips(l, CmuRoot(), io::MissingClips::kSkip);
    for (auto& c : loaded.clips) clips.push_back(std::move(c));
  }
  return clips;
}

}  // namespace

TEST_CASE("feature layout: 89 named columns", "[features]") {
  const auto& names = FeatureNames();
  REQUIRE(names.size() == 89);
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == 89);
  CHECK(names[0] == "root.exp_x");
  CHECK(names[3] == "lowerback.exp_x");
  CHECK(names[21] == "lhumerus.exp_x");
  CHECK(names[33] == "lradius.rx");
  CHECK(names[42] == "rfoot.rz");
  CHECK(names[43] == "vel.root.exp_x");
  CHECK(names[86] == "root.heading_vel_x");
}

TEST_CASE("feature round trip AMC -> 89-D -> AMC on every paper clip", "[features][cmu]") {
  const auto clips = PaperClips();
  CHECK(clips.size() == 14);  // 6 training + 8 test clips present (07_12 has no public copy)
  double worst_position = 0.0;
  double worst_jump = 0.0;
  for (const io::LoadedClip& clip : clips) {
    INFO(clip.spec.DisplayName());
    const Skeleton& s = *clip.skeleton;
    const EncodedClip enc = EncodeFeatures(s, clip.motion);
    REQUIRE(enc.features.rows() == clip.motion.num_frames() - 1);
    REQUIRE(enc.features.allFinite());
    // With the clip's own start state the decoded clip is the original, in world coordinates.
    const Motion back = DecodeFeatures(s, enc.features, enc.start, clip.motion.frame_time);
    const double err = KeptBoneError(s, clip.motion, back);
    worst_position = std::max(worst_position, err);
    CHECK(err < 1e-6);
    // Through the AMC text too (6 decimals of degrees: ~1e-6 m at a 1 m lever is the format's
    // own precision, so the bound here is 1e-5 m).
    const Motion via_text = ParseAmc(FormatAmc(s, back), "round-trip.amc", s);
    CHECK(KeptBoneError(s, clip.motion, via_text) < 1e-5);
    // Continuity: velocities are the frame-to-frame change of the exp maps and Euler angles.
    const double jump = enc.features.middleCols(kNumAngleFeatures, kNumAngleFeatures).cwiseAbs().maxCoeff();
    worst_jump = std::max(worst_jump, jump);
    CHECK(jump < 1.0);  // radians per frame at 30 Hz; a flip at |r| = pi would be ~2 pi
  }
  INFO("worst kept-bone error " << worst_position << " m, worst per-frame angle change " << worst_jump);
  CHECK(worst_position < 1e-6);
}

TEST_CASE("heading canonicalisation: a canonical start state gives the same motion turned and moved",
          "[features][cmu]") {
  const Skeleton s = LoadSkeleton(CmuRoot() + "/07/07.asf");
  const Motion m = Downsample(LoadMotion(CmuRoot() + "/07/07_02.amc", s), 4);
  const EncodedClip enc = EncodeFeatures(s, m);
  StartState canonical;  // origin, heading 0
  canonical.position.y() = enc.start.position.y();
  const Motion back = DecodeFeatures(s, enc.features, canonical, m.frame_time);
  // Original positions turned by -heading about Y around the start position equal the decoded.
  const JointTrajectories ja = ComputeJointTrajectories(s, m);
  const JointTrajectories jb = ComputeJointTrajectories(s, back);
  const Eigen::Matrix3d undo = AxisRotation(1, -enc.start.heading);
  double worst = 0.0;
  for (const std::string& name : FeatureKeptBones(s)) {
    const int b = s.BoneIndex(name);
    for (int f = 0; f < m.num_frames(); ++f) {
      Eigen::Vector3d p = ja.end.block<1, 3>(f, 3 * b).transpose() - enc.start.position;
      p = undo * p + canonical.position;
      worst = std::max(worst, (p - jb.end.block<1, 3>(f, 3 * b).transpose()).norm());
    }
  }
  CHECK(worst < 1e-6);
  // The decoded clip starts facing +Z.
  const Eigen::Matrix3d r0 =
      s.bone(0).axis * DofRotation(s.bone(0), back.values.row(0).data()) * s.bone(0).axis.transpose();
  CHECK(std::abs(HeadingY(r0)) < 1e-9);
}

TEST_CASE("features are skeleton-independent in layout: decode onto another subject", "[features][cmu]") {
  const Skeleton s07 = LoadSkeleton(CmuRoot() + "/07/07.asf");
  const Skeleton s35 = LoadSkeleton(CmuRoot() + "/35/35.asf");
  const Motion m = Downsample(LoadMotion(CmuRoot() + "/07/07_02.amc", s07), 4);
  const EncodedClip enc = EncodeFeatures(s07, m);
  const Motion on35 = DecodeFeatures(s35, enc.features, enc.start, m.frame_time);
  // Same joint angles, other bone lengths: re-encoding on subject 35 gives the same angle features.
  const EncodedClip again = EncodeFeatures(s35, on35);
  CHECK((again.features.leftCols(2 * kNumAngleFeatures) - enc.features.leftCols(2 * kNumAngleFeatures))
            .cwiseAbs()
            .maxCoeff() < 1e-9);
  CHECK((again.features.rightCols(3) - enc.features.rightCols(3)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("a skeleton without the feature's bones is refused by name", "[cmu][features]") {
  const Skeleton tiny = LoadSkeleton(FixturePath("tiny.asf"));
  const Motion m = LoadMotion(FixturePath("tiny.amc"), tiny);
  try {
    EncodeFeatures(tiny, m);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kModel);
    CHECK_THAT(e.message(), Catch::Matchers::Contains("lowerback"));
  }
  const Skeleton s = LoadSkeleton(CmuRoot() + "/07/07.asf");
  CHECK_THROWS_WITH(DecodeFeatures(s, Eigen::MatrixXd::Zero(3, 88), StartState(), 1.0 / 30),
                    Catch::Matchers::Contains("features have 88 columns, expected 89"));
}
