// Fuzz target: ASF skeleton text through ParseAsf and BuildSkeleton (the path of LoadSkeleton),
// then the skeleton's first use downstream: forward kinematics and BVH of its rest pose, and the
// feature check.
#include "fuzz_common.h"
#include "mocap/asf.h"
#include "mocap/bvh.h"
#include "mocap/features.h"
#include "mocap/kinematics.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mfgp;
  const std::string text = fuzz::Text(data, size);
  fuzz::ExpectNamedErrors("input.asf", [&] {
    const mocap::Skeleton s = mocap::BuildSkeleton(mocap::ParseAsf(text, "input.asf"));
    mocap::Motion rest;
    rest.values = mocap::FrameMatrix::Zero(1, s.num_channels());
    rest.source = "input.asf";
    mocap::Pose pose;
    mocap::ForwardKinematics(s, rest.values.row(0).data(), s.metres_per_unit(), &pose);
    const std::string bvh = mocap::FormatBvh(s, rest, mocap::BvhOptions{});
    if (bvh.find("HIERARCHY") != 0) fuzz::Finding("BVH without its HIERARCHY header");
    mocap::CheckFeatureSkeleton(s);
  });
  return 0;
}
