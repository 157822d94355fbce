#include "viz/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/motion_checks.h"
#include "core/error.h"
#include "core/text.h"
#include "mocap/kinematics.h"
#include "viz/svg.h"

namespace mfgp::viz {

namespace {

// -1 left, +1 right, 0 centre: a bone is a side's when its mirror name exists ("lfemur"/"rfemur").
int Side(const mocap::Skeleton& s, const std::string& name) {
  if (name.size() < 2) return 0;
  const std::string rest = name.substr(1);
  if (name[0] == 'l' && s.BoneIndex("r" + rest) >= 0) return -1;
  if (name[0] == 'r' && s.BoneIndex("l" + rest) >= 0) return 1;
  return 0;
}

struct View {
  Eigen::Vector2d forward;  // unit, horizontal (x, z)
  double ground = 0, top = 0;
};

View MakeView(const mocap::JointTrajectories& j, int frames) {
  View v;
  const Eigen::Vector2d travel(j.start(frames - 1, 0) - j.start(0, 0), j.start(frames - 1, 2) - j.start(0, 2));
  v.forward = travel.norm() > 0.1 ? Eigen::Vector2d(travel.normalized()) : Eigen::Vector2d(0, 1);
  double lo = 1e300, hi = -1e300;
  for (Eigen::Index c = 1; c < j.end.cols(); c += 3) {
    lo = std::min(lo, std::min(j.end.col(c).minCoeff(), j.start.col(c).minCoeff()));
    hi = std::max(hi, std::max(j.end.col(c).maxCoeff(), j.start.col(c).maxCoeff()));
  }
  v.ground = lo;
  v.top = hi;
  return v;
}

double Along(const View& v, const Eigen::MatrixXd& m, int t, int b) {
  return m(t, 3 * b) * v.forward.x() + m(t, 3 * b + 2) * v.forward.y();
}

// One figure: x0 = pixel of the figure's root, y0 = pixel of the ground, px per metre.
void DrawFigure(Svg* svg, const mocap::Skeleton& s, const mocap::JointTrajectories& j, const View& v, int t, double x0,
                double y0, double scale, double contact_height, double local_ground) {
  const double root = Along(v, j.start, t, 0);
  auto px = [&](const Eigen::MatrixXd& m, int b) { return x0 + scale * (Along(v, m, t, b) - root); };
  auto py = [&](const Eigen::MatrixXd& m, int b) { return y0 - scale * (m(t, 3 * b + 1) - v.ground); };
  for (int pass = 0; pass < 3; ++pass) {  // far side, centre, near side
    for (int b = 1; b < s.num_bones(); ++b) {
      const int side = Side(s, s.bone(b).name);
      if ((pass == 0 && side != -1) || (pass == 1 && side != 0) || (pass == 2 && side != 1)) continue;
      Style style;
      style.stroke = side < 0 ? "#1f77b4" : side > 0 ? "#d62728" : "#333333";
      style.stroke_width = 2.2;
      svg->Line(px(j.start, b), py(j.start, b), px(j.end, b), py(j.end, b), style);
    }
  }
  const int head = s.BoneIndex("head");
  if (head >= 0) {
    Style style;
    style.stroke = "#333333";
    style.stroke_width = 1.5;
    svg->Circle(px(j.end, head), py(j.end, head), 0.09 * scale, style);
  }
  int low = -1;
  for (const std::string& name : analysis::SkateOptions{}.feet) {
    const int b = s.BoneIndex(name);
    if (b >= 0 && (low < 0 || j.end(t, 3 * b + 1) < j.end(t, 3 * low + 1))) low = b;
  }
  if (low >= 0 && j.end(t, 3 * low + 1) - local_ground < contact_height) {
    Style dot;
    dot.stroke = "#2ca02c";
    dot.fill = "#2ca02c";
    svg->Circle(px(j.end, low), py(j.end, low), 3.0, dot);
  }
}

}  // namespace

std::string ContactSheet(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const ContactSheetOptions& o) {
  if (o.figures < 1 || o.columns < 1)
    throw Error(ErrorKind::kUsage, "", "a contact sheet needs at least one figure and one column");
  if (motion.num_frames() < 1) throw Error(ErrorKind::kUsage, "", "a contact sheet needs at least one frame");
  const int frames = motion.num_frames();
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(skeleton, motion);
  const View v = MakeView(j, frames);
  analysis::SkateOptions skate;
  skate.contact_height = o.contact_height;
  const Eigen::VectorXd local = analysis::LocalGround(skeleton, motion, skate);
  const int n = std::min(o.figures, frames);
  std::vector<int> sampled;
  for (int i = 0; i < n; ++i)
    sampled.push_back(n == 1 ? 0 : static_cast<int>(std::lround(i * (frames - 1.0) / (n - 1))));

  const double cell_h = o.cell_height, cell_w = 0.7 * cell_h;
  const double height_m = std::max(v.top - v.ground, 0.5);
  const double scale = 0.82 * cell_h / height_m;
  const int columns = std::min(o.columns, n);
  const int rows = (n + columns - 1) / columns;
  const double width = std::max(columns * cell_w, 480.0);
  const double header = 28.0 + 16.0 * static_cast<double>(o.notes.size()) + 8.0;
  // Strip scale: the whole path fits the width (at most the grid's scale).
  const double first = Along(v, j.start, 0, 0);
  double lo = 0, hi = 0;
  for (int t : sampled) {
    lo = std::min(lo, Along(v, j.start, t, 0) - first);
    hi = std::max(hi, Along(v, j.start, t, 0) - first);
  }
  const double strip_scale = std::min(scale, (width - 0.9 * cell_w) / std::max(hi - lo, 1e-9));
  const double strip_h = strip_scale * height_m * 1.08 + 24;
  Svg svg(width, header + strip_h + rows * (cell_h + 22) + 8);

  svg.Text(10, 20, o.title.empty() ? skeleton.name() : o.title, 15);
  for (std::size_t i = 0; i < o.notes.size(); ++i)
    svg.Text(10, 20 + 16.0 * static_cast<double>(i + 1), o.notes[i], 11, "start", "#444444");

  // Strip: figures at their true places along the direction of travel.
  const double strip_ground = header + strip_h - 24;
  Style ground;
  ground.stroke = "#999999";
  svg.Line(0, strip_ground, width, strip_ground, ground);
  for (int t : sampled) {
    const double x = 0.45 * cell_w + strip_scale * (Along(v, j.start, t, 0) - first - lo);
    DrawFigure(&svg, skeleton, j, v, t, x, strip_ground, strip_scale, o.contact_height, local(t));
  }
  svg.Text(10, strip_ground + 16,
           StringPrintf("along the path: %.2f m travelled in %.2f s (scale %.0f px/m)", hi - lo,
                        (frames - 1) * motion.frame_time, strip_scale),
           11, "start", "#444444");

  // Grid: one figure per cell.
  const double grid_top = header + strip_h;
  for (int i = 0; i < n; ++i) {
    const int t = sampled[static_cast<std::size_t>(i)];
    const double cx = (i % columns) * cell_w, cy = grid_top + (i / columns) * (cell_h + 22);
    Style frame;
    frame.stroke = "#dddddd";
    svg.Rect(cx + 1, cy + 1, cell_w - 2, cell_h + 20, frame);
    svg.Line(cx + 6, cy + cell_h, cx + cell_w - 6, cy + cell_h, ground);
    DrawFigure(&svg, skeleton, j, v, t, cx + 0.5 * cell_w, cy + cell_h, scale, o.contact_height, local(t));
    svg.Text(cx + 0.5 * cell_w, cy + cell_h + 15, StringPrintf("frame %d, %.2f s", t, t * motion.frame_time), 11,
             "middle");
  }
  return svg.str();
}

std::string MotionGrid(const std::vector<GridCell>& cells, const MotionGridOptions& o) {
  const std::size_t rows = o.row_labels.size(), cols = o.column_labels.size();
  if (cells.size() != rows * cols || rows == 0 || o.figures < 1) {
    throw Error(ErrorKind::kUsage, "", "a motion grid needs rows x columns cells and at least one figure");
  }
  const double left = 60, header = 28.0 + 16.0 * static_cast<double>(o.notes.size()) + 24.0;
  Svg svg(left + static_cast<double>(cols) * o.cell_width + 10,
          header + static_cast<double>(rows) * (o.cell_height + 26) + 10);
  svg.Text(10, 20, o.title, 15);
  for (std::size_t i = 0; i < o.notes.size(); ++i)
    svg.Text(10, 20 + 16.0 * static_cast<double>(i + 1), o.notes[i], 11, "start", "#444444");
  for (std::size_t c = 0; c < cols; ++c) {
    svg.Text(left + (static_cast<double>(c) + 0.5) * o.cell_width, header - 6, o.column_labels[c], 14, "middle");
  }
  for (std::size_t r = 0; r < rows; ++r) {
    const double y0 = header + static_cast<double>(r) * (o.cell_height + 26);
    svg.Text(left / 2, y0 + o.cell_height / 2, o.row_labels[r], 14, "middle");
    for (std::size_t c = 0; c < cols; ++c) {
      const GridCell& cell = cells[r * cols + c];
      const double x0 = left + static_cast<double>(c) * o.cell_width;
      Style frame;
      frame.stroke = cell.highlight ? "#ff7f0e" : "#dddddd";
      frame.stroke_width = cell.highlight ? 2.5 : 1.0;
      svg.Rect(x0 + 2, y0, o.cell_width - 4, o.cell_height + 22, frame);
      svg.Text(x0 + o.cell_width / 2, y0 + o.cell_height + 16, cell.caption, 11, "middle",
               cell.highlight ? "#b35900" : "#333333");
      if (cell.skeleton == nullptr || cell.motion == nullptr || cell.motion->num_frames() < 1) continue;
      const int frames = cell.motion->num_frames();
      const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(*cell.skeleton, *cell.motion);
      const View v = MakeView(j, frames);
      const Eigen::VectorXd local = analysis::LocalGround(*cell.skeleton, *cell.motion);
      const int n = std::min(o.figures, frames);
      const double first = Along(v, j.start, 0, 0), path = std::abs(Along(v, j.start, frames - 1, 0) - first);
      const double height_m = std::max(v.top - v.ground, 0.5);
      const double scale =
          std::min(0.85 * o.cell_height / height_m, (o.cell_width - 0.45 * o.cell_height) / std::max(path, 1e-9));
      Style ground;
      ground.stroke = "#999999";
      const double gy = y0 + o.cell_height - 4;
      svg.Line(x0 + 8, gy, x0 + o.cell_width - 8, gy, ground);
      for (int i = 0; i < n; ++i) {
        const int t = n == 1 ? 0 : static_cast<int>(std::lround(i * (frames - 1.0) / (n - 1)));
        DrawFigure(&svg, *cell.skeleton, j, v, t, x0 + 0.22 * o.cell_height + scale * (Along(v, j.start, t, 0) - first),
                   gy, scale, 0.05, local(t));
      }
    }
  }
  return svg.str();
}

}  // namespace mfgp::viz
