// Fuzz target: BVH text through ParseBvh (the check `mfgp-synth view` makes before it writes a
// page). Properties of what it accepts: one row of values per frame, as many columns as the
// hierarchy has channels, every value finite, parents before children, unique joint names.
#include <cmath>
#include <set>

#include "fuzz_common.h"
#include "mocap/bvh_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mfgp;
  const std::string text = fuzz::Text(data, size);
  fuzz::ExpectNamedErrors("input.bvh", [&] {
    const mocap::BvhFile b = mocap::ParseBvh(text, "input.bvh");
    if (b.values.rows() != b.frames) fuzz::Finding("value rows differ from Frames:");
    std::size_t channels = 0;
    std::set<std::string> names;
    for (std::size_t j = 0; j < b.joints.size(); ++j) {
      channels += b.joints[j].channels.size();
      if (b.joints[j].parent >= static_cast<int>(j)) fuzz::Finding("a child before its parent");
      if ((j == 0) != (b.joints[j].parent < 0)) fuzz::Finding("not exactly one root, first");
      if (!names.insert(b.joints[j].name).second) fuzz::Finding("a joint name twice");
    }
    if (static_cast<std::size_t>(b.values.cols()) != channels) fuzz::Finding("value columns differ from channels");
    if (!b.values.allFinite()) fuzz::Finding("non-finite value accepted");
    if (!(b.frame_time > 0) || !std::isfinite(b.frame_time)) fuzz::Finding("bad frame time accepted");
  });
  return 0;
}
