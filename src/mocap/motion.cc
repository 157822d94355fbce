#include "mocap/motion.h"

#include "core/error.h"

namespace mfgp::mocap {

Motion Downsample(const Motion& motion, int factor) {
  if (factor < 1) {
    throw Error(ErrorKind::kUsage, motion.source, "downsampling factor must be >= 1, got " + std::to_string(factor));
  }
  Motion out = motion;
  const int n = (motion.num_frames() + factor - 1) / factor;
  out.values.resize(n, motion.values.cols());
  for (int i = 0; i < n; ++i) out.values.row(i) = motion.values.row(i * factor);
  out.frame_time = motion.frame_time * factor;
  out.frame_step = motion.frame_step * factor;
  return out;
}

Motion FrameRange(const Motion& motion, int first, int last) {
  const int n = motion.num_frames();
  const int end = last < 0 ? n - 1 : last;
  if (first < 0 || first >= n || end >= n || end < first || last < -1) {
    throw Error(ErrorKind::kConfig, motion.source,
                "frame range [" + std::to_string(first) + ", " + std::to_string(last) + "] does not fit a clip of " +
                    std::to_string(n) + " frames");
  }
  Motion out = motion;
  out.values = motion.values.middleRows(first, end - first + 1);
  out.first_frame_number = motion.SourceFrame(first);
  return out;
}

}  // namespace mfgp::mocap
