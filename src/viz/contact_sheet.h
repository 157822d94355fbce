// Contact sheet of a motion (as the paper's Figures 2-4): stick figures seen from the side,
// sampled evenly in time. The top strip draws them at their true places along the direction of
// travel; the grid below draws each in its own cell with its frame and time. Left limbs blue,
// right limbs red; a green dot marks the foot point in ground contact (eval/motion_checks.h).
#pragma once

#include <string>
#include <vector>

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::viz {

struct ContactSheetOptions {
  int figures = 12;
  int columns = 6;
  double cell_height = 180;  // pixels
  std::string title;
  std::vector<std::string> notes;  // lines under the title
  double contact_height = 0.05;    // metres, as SkateOptions
};

// SVG text. Error(kUsage) for fewer than 1 figure or column.
std::string ContactSheet(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const ContactSheetOptions& options);

}  // namespace mfgp::viz
