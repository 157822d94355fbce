// A motion clip: one row of channel values per frame, channels in the skeleton's frame order
// (Skeleton::ChannelNames). Rotations in radians, translations in the skeleton file's units.
#pragma once

#include <Eigen/Core>
#include <string>

#include "mocap/skeleton.h"

namespace mfgp::mocap {

using FrameMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

inline constexpr double kCmuFrameTime = 1.0 / 120.0;  // CMU clips: 120 frames per second

struct Motion {
  FrameMatrix values;                 // frames x channels
  double frame_time = kCmuFrameTime;  // seconds between rows
  long first_frame_number = 1;        // source frame number of row 0
  int frame_step = 1;                 // source frames between consecutive rows
  std::string source;                 // file it came from, for messages

  int num_frames() const { return static_cast<int>(values.rows()); }
  // Source frame number (as in the AMC file) of row `row`.
  long SourceFrame(int row) const { return first_frame_number + static_cast<long>(row) * frame_step; }
};

// Keeps rows 0, factor, 2 factor, ... (the paper downsamples 120 Hz by 4). factor >= 1.
Motion Downsample(const Motion& motion, int factor);

// Rows first..last inclusive; last = -1 means to the end. Error(kConfig) when out of range.
Motion FrameRange(const Motion& motion, int first, int last);

}  // namespace mfgp::mocap
