#include "viz/latent_plot.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/text.h"
#include "viz/svg.h"

namespace mfgp::viz {

namespace {

constexpr double kPanel = 340, kTop = 40, kMargin = 30;

// Centred projection on the two leading principal axes of `basis_rows`.
struct Projection {
  Eigen::VectorXd mean;
  Eigen::MatrixXd axes;  // dim x 2 (zero columns when dim < 2)
  Eigen::Vector2d operator()(const Eigen::VectorXd& v) const { return axes.transpose() * (v - mean); }
};

Projection Principal(const Eigen::MatrixXd& rows) {
  Projection p;
  p.mean = rows.colwise().mean().transpose();
  const Eigen::MatrixXd c = rows.rowwise() - p.mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c.transpose() * c);
  p.axes = Eigen::MatrixXd::Zero(rows.cols(), 2);
  for (Eigen::Index k = 0; k < std::min<Eigen::Index>(2, rows.cols()); ++k)
    p.axes.col(k) = eig.eigenvectors().col(rows.cols() - 1 - k);
  return p;
}

// Maps points in [lo, hi]^2 (equal aspect) into the panel at offset x0.
struct Frame {
  double x0, lo_x, lo_y, scale;
  double X(double x) const { return x0 + kMargin + (x - lo_x) * scale; }
  double Y(double y) const { return kTop + kPanel - kMargin - (y - lo_y) * scale; }
};

Frame Fit(double x0, const std::vector<Eigen::Vector2d>& pts) {
  Eigen::Vector2d lo = pts.front(), hi = pts.front();
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double span = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-9});
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  const double scale = (kPanel - 2 * kMargin) / (1.25 * span);
  return {x0, mid.x() - 0.5 * (kPanel - 2 * kMargin) / scale, mid.y() - 0.5 * (kPanel - 2 * kMargin) / scale, scale};
}

void PanelBox(Svg* svg, double x0, const std::string& title) {
  Style box;
  box.stroke = "#cccccc";
  svg->Rect(x0 + 4, kTop, kPanel - 8, kPanel, box);
  svg->Text(x0 + kPanel / 2, kTop + 16, title, 12, "middle");
}

}  // namespace

std::string LatentPlot(const model::Model& model, const LatentPlotOptions& options) {
  const model::ModelConfig& c = model.config;
  const int content = c.ContentFactor();
  std::vector<int> tied;
  for (std::size_t f = 0; f < c.factors.size(); ++f) {
    if (static_cast<int>(f) != content) tied.push_back(static_cast<int>(f));
  }
  const int panels = static_cast<int>(tied.size()) + (content >= 0 ? 1 : 0);
  const auto& clips = model.data.clips;
  const double legend_h = 16.0 * static_cast<double>(clips.size()) + 20;
  Svg svg(std::max(1, panels) * kPanel + 10, kTop + kPanel + legend_h);
  svg.Text(10, 22, options.title.empty() ? "latent space of " + c.name : options.title, 15);
  double x0 = 0;

  if (content >= 0) {
    const bool cdm = c.dynamics.type == model::DynamicsType::kCdm;
    const Eigen::MatrixXd points = model.Points(content);
    std::vector<std::vector<Eigen::Vector2d>> tracks(clips.size());
    const Projection proj = Principal(points);
    std::vector<Eigen::Vector2d> all;
    for (std::size_t k = 0; k < clips.size(); ++k) {
      const double radius = 1.0 + 0.12 * static_cast<double>(k);
      for (int t = 0; t < clips[k].length; ++t) {
        const Eigen::VectorXd x = points.row(clips[k].start + t).transpose();
        tracks[k].push_back(cdm ? Eigen::Vector2d(radius * x(0), radius * x(1)) : proj(x));
        all.push_back(tracks[k].back());
      }
    }
    const Frame fr = Fit(x0, all);
    PanelBox(&svg, x0, cdm ? "content: phase of each clip (one ring per clip)" : "content: first two principal axes");
    for (std::size_t k = 0; k < clips.size(); ++k) {
      std::vector<double> xy;
      for (const auto& p : tracks[k]) xy.push_back(fr.X(p.x())), xy.push_back(fr.Y(p.y()));
      Style line;
      line.stroke = SeriesColour(static_cast<int>(k));
      line.stroke_width = 1.6;
      svg.Polyline(xy, line);
      Style dot = line;
      dot.fill = line.stroke;
      svg.Circle(xy[0], xy[1], 3.0, dot);
      std::string labels;
      for (const auto& [key, value] : clips[k].labels) labels += (labels.empty() ? "" : ", ") + key + " " + value;
      const std::string buf =
          cdm ? StringPrintf("%s (%s): %d frames, dtheta %.3f rad/frame", clips[k].name.c_str(), labels.c_str(),
                             clips[k].length, model.phases[k].dtheta)
              : StringPrintf("%s (%s): %d frames", clips[k].name.c_str(), labels.c_str(), clips[k].length);
      const double ly = kTop + kPanel + 18 + 16.0 * static_cast<double>(k);
      svg.Line(10, ly - 4, 30, ly - 4, line);
      svg.Text(36, ly, buf, 11);
    }
    x0 += kPanel;
  }

  for (int f : tied) {
    const model::FactorState& s = model.factors[static_cast<std::size_t>(f)];
    const std::string& name = c.factors[static_cast<std::size_t>(f)].name;
    const Projection proj = Principal(s.latent);
    std::vector<Eigen::Vector2d> pts;
    for (Eigen::Index v = 0; v < s.latent.rows(); ++v) pts.push_back(proj(s.latent.row(v).transpose()));
    const auto extra = options.extra.find(name);
    std::vector<std::pair<std::string, Eigen::Vector2d>> extras;
    if (extra != options.extra.end()) {
      for (const auto& [label, vec] : extra->second)
        extras.emplace_back(label, proj(vec)), pts.push_back(extras.back().second);
    }
    pts.push_back(Eigen::Vector2d::Zero());  // the origin of the projection (mean of the learned values)
    const Frame fr = Fit(x0, pts);
    PanelBox(
        &svg, x0,
        StringPrintf("%s vectors (%d-D, principal plane)", name.c_str(), c.factors[static_cast<std::size_t>(f)].dim));
    Style cross;
    cross.stroke = "#bbbbbb";
    svg.Line(fr.X(0) - 6, fr.Y(0), fr.X(0) + 6, fr.Y(0), cross);
    svg.Line(fr.X(0), fr.Y(0) - 6, fr.X(0), fr.Y(0) + 6, cross);
    for (Eigen::Index v = 0; v < s.latent.rows(); ++v) {
      Style dot;
      dot.stroke = SeriesColour(static_cast<int>(v));
      dot.fill = dot.stroke;
      const Eigen::Vector2d& p = pts[static_cast<std::size_t>(v)];
      svg.Circle(fr.X(p.x()), fr.Y(p.y()), 5.0, dot);
      svg.Text(fr.X(p.x()) + 8, fr.Y(p.y()) + 4, s.values[static_cast<std::size_t>(v)], 13);
    }
    for (const auto& [label, p] : extras) {
      Style ring;
      ring.stroke = "#333333";
      ring.stroke_width = 1.5;
      svg.Circle(fr.X(p.x()), fr.Y(p.y()), 5.0, ring);
      svg.Text(fr.X(p.x()) + 8, fr.Y(p.y()) + 4, label, 11, "start", "#333333");
    }
    x0 += kPanel;
  }
  return svg.str();
}

}  // namespace mfgp::viz
