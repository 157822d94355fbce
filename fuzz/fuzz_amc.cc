// Fuzz target: AMC motion text through ParseAmc (the path of LoadMotion) against the two fixed
// skeletons, then the motion's first uses: AMC written back and parsed again (same values to the
// format's 6 decimals), and the frame-range and downsampling steps of clip lists.
#include <cmath>

#include "fuzz_common.h"
#include "mocap/amc.h"
#include "mocap/motion.h"

namespace {
void Check(const mfgp::mocap::Skeleton& s, const std::string& text) {
  using namespace mfgp;
  fuzz::ExpectNamedErrors("input.amc", [&] {
    const mocap::Motion m = mocap::ParseAmc(text, "input.amc", s);
    if (m.values.cols() != s.num_channels()) fuzz::Finding("motion with the wrong channel count");
    if (!m.values.allFinite()) fuzz::Finding("non-finite value accepted");
    const mocap::Motion again = mocap::ParseAmc(mocap::FormatAmc(s, m), "input.amc (written back)", s);
    if (again.num_frames() != m.num_frames()) fuzz::Finding("written-back AMC has another frame count");
    for (int f = 0; f < m.num_frames(); ++f) {
      for (int c = 0; c < m.values.cols(); ++c) {
        const double a = m.values(f, c), b = again.values(f, c);
        if (std::abs(a - b) > 1e-6 * std::max(1.0, std::abs(a))) fuzz::Finding("written-back AMC changed a value");
      }
    }
    mocap::Downsample(mocap::FrameRange(m, 0, -1), 4);
  });
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = mfgp::fuzz::Text(data, size);
  Check(mfgp::fuzz::TinySkeleton(), text);
  Check(mfgp::fuzz::BipedSkeleton(), text);
  return 0;
}
