#include <catch2/catch.hpp>
#include <filesystem>
#include <map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/asf.h"
#include "mocap/rotation.h"
#include "mocap/skeleton.h"
#include "support/test_paths.h"

using namespace mfgp;
using namespace mfgp::mocap;
using mfgp::testing::CmuRoot;
using mfgp::testing::FixturePath;

TEST_CASE("every CMU skeleton and clip parses - frame counts equal MANIFEST.tsv", "[cmu]") {
  // Counting frame lines reads no values: a malformed value is loading's error, not counting's.
  CHECK(CountAmcFrames(FixturePath("tiny.amc")) ==
        ParseAmc(ReadFile(FixturePath("tiny.amc")), "tiny.amc", LoadSkeleton(FixturePath("tiny.asf"))).num_frames());
  CHECK(CountAmcFrames(FixturePath("bad/nonnumeric.amc")) >= 1);
  CHECK_THROWS_AS(CountAmcFrames(FixturePath("no_such.amc")), Error);
  const auto manifest = mfgp::testing::ReadManifest();
  std::map<std::string, Skeleton> skeletons;
  int clips = 0;
  int asfs = 0;
  for (const auto& e : manifest) {
    if (e.file.size() > 4 && e.file.substr(e.file.size() - 4) == ".asf") {
      const Skeleton s = LoadSkeleton(CmuRoot() + "/" + e.file);
      CHECK(s.num_bones() == 31);  // 30 bones + root
      CHECK(s.num_channels() == 62);
      CHECK(s.metres_per_unit() == Approx(0.056444).epsilon(1e-4));
      skeletons.emplace(e.subject, s);
      ++asfs;
    }
  }
  for (const auto& e : manifest) {
    if (e.file.size() > 4 && e.file.substr(e.file.size() - 4) == ".amc") {
      INFO(e.file);
      REQUIRE(skeletons.count(e.subject));
      const Motion m = LoadMotion(CmuRoot() + "/" + e.file, skeletons.at(e.subject));
      CHECK(m.num_frames() == e.frames);
      CHECK(CountAmcFrames(CmuRoot() + "/" + e.file) == e.frames);  // without parsing (io::CountClipFrames)
      CHECK(m.values.allFinite());
      ++clips;
    }
  }
  CHECK(asfs == 7);
  CHECK(clips == 73);
}

TEST_CASE("skeleton structure: root first, parents before children, DOFs and units", "[cmu][asf]") {
  const Skeleton s = LoadSkeleton(CmuRoot() + "/35/35.asf");
  REQUIRE(s.bone(0).name == "root");
  for (int b = 1; b < s.num_bones(); ++b) {
    CHECK(s.bone(b).parent >= 0);
    CHECK(s.bone(b).parent < b);
    CHECK(std::abs(s.bone(b).direction.norm() - 1.0) < 1e-9);
  }
  const Bone& femur = s.bone(s.BoneIndex("lfemur"));
  REQUIRE(femur.dofs.size() == 3);
  CHECK(femur.dofs[0] == Dof::kRx);
  CHECK(femur.limits[0].first == Approx(DegToRad(-160.0)));
  CHECK(s.bone(s.BoneIndex("lhipjoint")).dofs.empty());
  CHECK(s.bone(s.BoneIndex("lfemur")).parent == s.BoneIndex("lhipjoint"));
  // Channel table: root 6, then in bone order; names like "lfemur.rx".
  const auto names = s.ChannelNames();
  REQUIRE(names.size() == 62);
  CHECK(names[0] == "root.tx");
  CHECK(names[femur.first_channel] == "lfemur.rx");
}

TEST_CASE("tiny fixture: degrees become radians, CRLF and any bone order are accepted", "[amc]") {
  const Skeleton s = LoadSkeleton(FixturePath("tiny.asf"));
  REQUIRE(s.num_bones() == 4);
  CHECK(s.metres_per_unit() == Approx(1.0));
  std::string text = ReadFile(FixturePath("tiny.amc"));
  const Motion m = ParseAmc(text, "tiny.amc", s);
  REQUIRE(m.num_frames() == 3);
  CHECK(m.first_frame_number == 1);
  const int thigh = s.bone(s.BoneIndex("thigh")).first_channel;
  CHECK(m.values(0, thigh) == Approx(DegToRad(90.0)));
  CHECK(m.values(0, 0) == 1.0);  // translation untouched
  // The same text with CRLF endings and a frame numbering starting at 7.
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"\r\n1\r\n", "\r\n7\r\n"},
                                 {"\r\n2\r\n", "\r\n8\r\n"},
                                 {"\r\n3\r\n", "\r\n9\r\n"}}) {
    crlf.replace(crlf.find(from), from.size(), to);
  }
  const Motion m2 = ParseAmc(crlf, "crlf.amc", s);
  CHECK(m2.first_frame_number == 7);
  CHECK((m2.values - m.values).norm() == 0.0);
}

TEST_CASE("AMC write -> read reproduces the clip", "[cmu][amc]") {
  const Skeleton s = LoadSkeleton(CmuRoot() + "/02/02.asf");
  const Motion m = LoadMotion(CmuRoot() + "/02/02_01.amc", s);
  const Motion back = ParseAmc(FormatAmc(s, m), "written.amc", s);
  REQUIRE(back.num_frames() == m.num_frames());
  CHECK((back.values - m.values).cwiseAbs().maxCoeff() < 1e-8);  // 6 decimals of degrees
}

namespace {
struct BadCase {
  const char* file;
  const char* skeleton;  // for AMC files
  int line;
  const char* message;
};

const BadCase kBadCases[] = {
    {"empty.asf", nullptr, 1, "empty ASF file"},
    {"truncated.asf", nullptr, 33, "file ends inside a begin ... end block"},
    {"binary.asf", nullptr, 1, "binary data"},
    {"duplicate_bone.asf", nullptr, 37, "duplicate bone name"},
    {"hierarchy_cycle.asf", nullptr, 48, "hierarchy cycle"},
    {"unknown_parent.asf", nullptr, 48, "unknown parent bone"},
    {"missing_section.asf", nullptr, 43, "missing section :hierarchy"},
    {"unknown_dof.asf", nullptr, 30, "unknown DOF token"},
    {"nonnumeric.asf", nullptr, 39, "not a number"},
    {"empty.amc", "tiny.asf", 1, "empty AMC file"},
    {"truncated.amc", "tiny.asf", 14, "lacks bone 'shin'"},
    {"binary.amc", "tiny.asf", 1, "binary data"},
    {"unknown_bone.amc", "tiny.asf", 10, "unknown bone"},
    {"wrong_count.amc", "tiny.asf", 6, "needs 3 value(s), found 2"},
    {"nonnumeric.amc", "tiny.asf", 14, "not a number"},
    {"nan.amc", "tiny.asf", 7, "non-finite value"},
    {"inf.amc", "tiny.asf", 13, "non-finite value"},
    {"missing_bone.amc", "tiny.asf", 11, "lacks bone 'shin'"},
    {"duplicate_bone.amc", "tiny.asf", 11, "bone appears twice"},
};
}  // namespace

TEST_CASE("each malformed file fails with its message, naming file and line", "[bad]") {
  for (const BadCase& c : kBadCases) {
    const std::string path = FixturePath(std::string("bad/") + c.file);
    INFO(c.file);
    try {
      if (c.skeleton == nullptr) {
        LoadSkeleton(path);
      } else {
        LoadMotion(path, LoadSkeleton(FixturePath(c.skeleton)));
      }
      FAIL("no error for " << c.file);
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::kParse);
      const std::string where = path + ":" + std::to_string(c.line);
      CHECK_THAT(e.context(), Catch::Matchers::StartsWith(where));
      CHECK_THAT(e.message(), Catch::Matchers::Contains(c.message));
    }
  }
}

TEST_CASE("a skeleton of more than kMaxBones bones is refused at the bone's end", "[bad][asf]") {
  std::string text =
      ":version 1.10\n:name chain\n:units\n  length 1\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n"
      "  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n:bonedata\n";
  for (std::size_t i = 0; i <= kMaxBones; ++i) {
    text += "  begin\n    id " + std::to_string(i + 1) + "\n    name b" + std::to_string(i) +
            "\n    direction 0 1 0\n    length 1\n    axis 0 0 0 XYZ\n  end\n";
  }
  // 11 header lines, then 7 lines a bone: bone number kMaxBones + 1 ends on line 11 + 7 (kMaxBones + 1).
  const std::string line = std::to_string(11 + 7 * (kMaxBones + 1));
  CHECK_THROWS_WITH(ParseAsf(text, "chain.asf"), Catch::Matchers::StartsWith("chain.asf:" + line + ": near 'end'") &&
                                                     Catch::Matchers::Contains("more than 1000 bones"));
}

TEST_CASE("frame range and downsampling count frames after downsampling", "[motion]") {
  Motion m;
  m.values = FrameMatrix::Zero(10, 1);
  for (int i = 0; i < 10; ++i) m.values(i, 0) = i;
  m.first_frame_number = 1;
  const Motion d = Downsample(m, 4);  // rows 0, 4, 8
  REQUIRE(d.num_frames() == 3);
  CHECK(d.values(2, 0) == 8);
  CHECK(d.frame_time == Approx(4.0 / 120.0));
  const Motion r = FrameRange(d, 1, -1);
  REQUIRE(r.num_frames() == 2);
  CHECK(r.SourceFrame(0) == 5);
  CHECK(r.SourceFrame(1) == 9);
  CHECK_THROWS_WITH(FrameRange(d, 0, 3),
                    Catch::Matchers::Contains("frame range [0, 3] does not fit a clip of 3 frames"));
  CHECK_THROWS_WITH(Downsample(m, 0), Catch::Matchers::Contains("downsampling factor must be >= 1, got 0"));
}
