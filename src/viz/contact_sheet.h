// Contact sheet of a motion (as the paper's Figures 2-4): stick figures seen from the side,
// sampled evenly in time. The top strip draws them at their true places along the direction of
// travel; the grid below draws each in its own cell with its frame and time. Left limbs blue,
// right limbs red; a green dot marks the foot point in contact with the local ground
// (analysis/motion_checks.h).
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
std::string ContactSheet(const mocap::Skeleton& skeleton, const mocap::Motion& motion,
                         const ContactSheetOptions& options);

// A grid of motions (as the paper's Figure 2: rows = subjects, columns = gaits): each cell draws
// `figures` stick figures sampled evenly over its motion at their true places along the path,
// with a caption; highlighted cells (e.g. combinations absent from training) get a coloured frame.
struct GridCell {
  const mocap::Skeleton* skeleton = nullptr;  // null: an empty cell
  const mocap::Motion* motion = nullptr;
  std::string caption;
  bool highlight = false;
};
struct MotionGridOptions {
  std::string title;
  std::vector<std::string> notes;
  std::vector<std::string> row_labels, column_labels;
  int figures = 6;
  double cell_height = 170, cell_width = 330;  // pixels
};
// cells: row-major, row_labels.size() x column_labels.size(). Error(kUsage) on a size mismatch.
std::string MotionGrid(const std::vector<GridCell>& cells, const MotionGridOptions& options);

}  // namespace mfgp::viz
