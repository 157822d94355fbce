#include <catch2/catch.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "mocap/amc.h"
#include "mocap/bvh.h"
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
