#include <catch2/catch.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "mocap/amc.h"
#include "mocap/bvh.h"
#include "mocap/bvh_reader.h"
#include "support/test_paths.h"

using namespace mfgp;
using namespace mfgp::mocap;
using mfgp::testing::CmuRoot;
using mfgp::testing::FixturePath;

namespace {
std::vector<double> MotionLine(const std::string& bvh, int frame) {
  std::istringstream in(bvh.substr(bvh.find("Frame Time:")));
  std::string line;
  std::getline(in, line);
  for (int f = 0; f <= frame; ++f) std::getline(in, line);
  std::istringstream nums(line);
  std::vector<double> v;
  double x;
  while (nums >> x) v.push_back(x);
  return v;
}
int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("BVH of the tiny fixture equals the golden file", "[bvh][golden]") {
  const Skeleton s = LoadSkeleton(FixturePath("tiny.asf"));
  const Motion m = LoadMotion(FixturePath("tiny.amc"), s);
  const std::string bvh = FormatBvh(s, m, BvhOptions());
  CHECK(bvh == ReadFile(FixturePath("golden/tiny.bvh")));
}

TEST_CASE("BVH channels hold the local rotation C M C^T", "[bvh]") {
  const Skeleton s = LoadSkeleton(FixturePath("tiny.asf"));
  const Motion m = LoadMotion(FixturePath("tiny.amc"), s);
  const std::string bvh = FormatBvh(s, m, BvhOptions());
  // Frame 1 (ZYX): root position (1,2,3), root Ry(90); hip none; thigh C Rx(90) C^T = Ry(90);
  // shin Rx(-90).
  const std::vector<double> v = MotionLine(bvh, 0);
  REQUIRE(v.size() == 6 + 3 * 3);
  const std::vector<double> expected = {1, 2, 3, 0, 90, 0, 0, 0, 0, 0, 90, 0, 0, 0, -90};
  for (std::size_t i = 0; i < v.size(); ++i) CHECK(v[i] == Approx(expected[i]).margin(1e-6));
  // XYZ order, ASF units (1 unit = 1 m here, so positions stay) change the channel names.
  BvhOptions xyz;
  xyz.rotation_order = {0, 1, 2};
  const std::string b2 = FormatBvh(s, m, xyz);
  CHECK(Count(b2, "Xrotation Yrotation Zrotation") == 4);
  CHECK(b2 != bvh);
}

TEST_CASE("BVH of a CMU clip: every bone a joint, frames, units", "[bvh][cmu]") {
  const Skeleton s = LoadSkeleton(CmuRoot() + "/02/02.asf");
  const Motion m = Downsample(LoadMotion(CmuRoot() + "/02/02_01.amc", s), 4);
  const std::string bvh = FormatBvh(s, m, BvhOptions());
  CHECK(Count(bvh, "ROOT root") == 1);
  CHECK(Count(bvh, "JOINT ") == 30);
  CHECK(Count(bvh, "End Site") == 7);  // leaves: l/rtoes, head, l/rfingers, l/rthumb
  CHECK(Count(bvh, "Frames: " + std::to_string(m.num_frames()) + "\n") == 1);
  CHECK(Count(bvh, "Frame Time: 0.03333333\n") == 1);
  CHECK(MotionLine(bvh, m.num_frames() - 1).size() == 6 + 30 * 3);
  // ASF units instead of metres: offsets scale by 1 / metres_per_unit.
  BvhOptions asf_units;
  asf_units.metres = false;
  const std::string raw = FormatBvh(s, m, asf_units);
  const double y_m = MotionLine(bvh, 0)[1];
  const double y_u = MotionLine(raw, 0)[1];
  CHECK(y_u * s.metres_per_unit() == Approx(y_m).epsilon(1e-5));
}

TEST_CASE("BVH rotation channels never jump by 360 degrees", "[bvh][cmu]") {
  const Skeleton s = LoadSkeleton(CmuRoot() + "/16/16.asf");
  const Motion m = LoadMotion(CmuRoot() + "/16/16_35.amc", s);
  const std::string bvh = FormatBvh(s, m, BvhOptions());
  std::vector<double> prev = MotionLine(bvh, 0);
  double worst = 0.0;
  for (int f = 1; f < m.num_frames(); ++f) {
    const std::vector<double> v = MotionLine(bvh, f);
    for (std::size_t i = 3; i < v.size(); ++i) worst = std::max(worst, std::abs(v[i] - prev[i]));
    prev = v;
  }
  CHECK(worst < 90.0);
}

// The strict reader (mocap/bvh_reader.h), which `mfgp-synth view` runs before writing a page.
TEST_CASE("BVH reader: the golden file, field by field", "[bvh][reader]") {
  const BvhFile b = LoadBvh(FixturePath("golden/tiny.bvh"));
  REQUIRE(b.joints.size() == 4);
  CHECK(b.joints[0].name == "root");
  CHECK(b.joints[0].parent == -1);
  CHECK(b.joints[0].channels.size() == 6);
  CHECK(b.joints[2].name == "thigh");
  CHECK(b.joints[2].parent == 1);
  CHECK(b.joints[2].offset == std::array<double, 3>{1, 0, 0});
  CHECK(b.joints[3].has_end_site);
  CHECK(b.joints[3].end_offset == std::array<double, 3>{0, -1.5, 0});
  CHECK_FALSE(b.joints[2].has_end_site);
  CHECK(b.frames == 3);
  CHECK(b.frame_time == 0.00833333);
  REQUIRE(b.values.rows() == 3);
  REQUIRE(b.values.cols() == 15);
  CHECK(b.values(0, 4) == 90.0);
  CHECK(b.values(2, 9) == 41.460665);
}

TEST_CASE("BVH reader reads back what mfgp writes (a CMU clip)", "[bvh][reader][cmu]") {
  const Skeleton s = LoadSkeleton(CmuRoot() + "/35/35.asf");
  const Motion m = Downsample(LoadMotion(CmuRoot() + "/35/35_17.amc", s), 4);
  const std::string text = FormatBvh(s, m, BvhOptions());
  const BvhFile b = ParseBvh(text, "35_17.bvh");
  CHECK(static_cast<int>(b.joints.size()) == s.num_bones());
  CHECK(b.frames == m.num_frames());
  CHECK(b.frame_time == Approx(m.frame_time).epsilon(1e-7));
  int end_sites = 0;
  for (const BvhJoint& j : b.joints) end_sites += j.has_end_site ? 1 : 0;
  CHECK(end_sites == 7);
  for (int f : {0, m.num_frames() / 2, m.num_frames() - 1}) {
    const std::vector<double> line = MotionLine(text, f);
    REQUIRE(static_cast<Eigen::Index>(line.size()) == b.values.cols());
    for (std::size_t c = 0; c < line.size(); ++c) CHECK(b.values(f, static_cast<Eigen::Index>(c)) == line[c]);
  }
}

TEST_CASE("BVH reader refuses malformed input with the line and token", "[bvh][reader]") {
  const std::string good = ReadFile(FixturePath("golden/tiny.bvh"));
  auto edited = [&](const std::string& from, const std::string& to) {
    const std::size_t at = good.find(from);
    REQUIRE(at != std::string::npos);
    return good.substr(0, at) + to + good.substr(at + from.size());
  };
  struct Case {
    std::string text, context, message;
  };
  const std::vector<Case> cases = {
      {edited("ROOT root", "ROOT"), "x.bvh:2: near 'ROOT'", "a joint name"},
      {edited("JOINT thigh", "JOINT left thigh"), "x.bvh:10: near 'thigh'", "one token"},
      {edited("CHANNELS 3 Zrotation Yrotation Xrotation\n    JOINT thigh", "CHANNELS 7 Zrotation\n    JOINT thigh"),
       "x.bvh:9: near '7'", "0 to 6"},
      {edited("CHANNELS 3 Zrotation Yrotation Xrotation\n    JOINT thigh",
              "CHANNELS 3 Zrotation Zrotation Xrotation\n    JOINT thigh"),
       "x.bvh:9: near 'Zrotation'", "twice"},
      {edited("CHANNELS 3 Zrotation Yrotation Xrotation\n    JOINT thigh",
              "CHANNELS 4 Zrotation Yrotation Xrotation\n    JOINT thigh"),
       "x.bvh:9: near 'Xrotation'", "as many channel names"},
      {edited("OFFSET 1.000000 0.000000 0.000000", "OFFSET 1.000000 0.000000"), "x.bvh:12: near '0.000000'",
       "OFFSET x y z"},
      {edited("OFFSET 1.000000 0.000000 0.000000", "OFFSET 1.000000 nan 0.000000"), "x.bvh:12: near 'nan'", "finite"},
      {edited("        End Site", "        End Site\n        {\n          OFFSET 0 0 0\n        }\n        End Site"),
       "x.bvh:22: near 'End'", "second End Site"},
      {edited("MOTION", "ROOT other\nMOTION"), "x.bvh:26: near 'ROOT'", "one root"},
      {edited("Frame Time: 0.00833333", "Frame Time: 0"), "x.bvh:28: near '0'", "positive"},
      {edited("Frames: 3", "Frames: 2"), "x.bvh:31: near '0.500000'", "more frame lines than Frames: 2"},
      {edited("Frames: 3", "Frames: 4"), "x.bvh:31", "Frames: 4 but 3 frame lines"},
      {edited("Frames: 3", "Frames: -3"), "x.bvh:27: near '-3'", "1 or more"},
      {edited("MOTION", "MOTON"), "x.bvh:26: near 'MOTON'", "expected MOTION"},
      {edited("HIERARCHY", std::string("HIER\0ARCHY", 10)), "x.bvh:1", "binary"},
      {"", "x.bvh:1", "empty BVH file"},
  };
  for (const Case& c : cases) {
    INFO(c.message);
    try {
      ParseBvh(c.text, "x.bvh");
      FAIL("accepted");
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::kParse);
      CHECK(e.context() == c.context);
      CHECK_THAT(e.message(), Catch::Contains(c.message));
    }
  }
}

TEST_CASE("BVH reader: deep nesting is refused without recursion", "[bvh][reader]") {
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n";
  const int depth = 100000;
  for (int i = 1; i < depth; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  try {
    ParseBvh(text, "deep.bvh");
    FAIL("accepted");
  } catch (const Error& e) {
    CHECK_THAT(e.message(), Catch::Contains("nested too deeply"));
  }
  // 200 levels are a legal (if odd) skeleton.
  std::string ok = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int i = 1; i < 200; ++i) ok += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 1\nCHANNELS 0\n";
  for (int i = 0; i < 200; ++i) ok += "}\n";
  ok += "MOTION\nFrames: 2\nFrame Time: 0.1\n1\n2\n";
  const BvhFile b = ParseBvh(ok, "ok.bvh");
  CHECK(b.joints.size() == 200);
  CHECK(b.joints[199].parent == 198);
  CHECK(b.values(1, 0) == 2.0);
}
