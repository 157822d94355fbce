#include "viz/prediction_plot.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "core/text.h"
#include "viz/svg.h"

namespace mfgp::viz {

std::vector<int> LargestVarianceColumns(const Eigen::MatrixXd& values, int among, int count) {
  const int cols = std::min<int>(among, static_cast<int>(values.cols()));
  std::vector<int> order(static_cast<std::size_t>(cols));
  std::iota(order.begin(), order.end(), 0);
  Eigen::VectorXd var(cols);
  for (int c = 0; c < cols; ++c) {
    const Eigen::VectorXd v = values.col(c);
    var[c] = (v.array() - v.mean()).square().sum();
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return var[a] > var[b]; });
  order.resize(static_cast<std::size_t>(std::min(count, cols)));
  return order;
}

std::string PredictionPlot(const PredictionPlotData& d) {
  const Eigen::Index f = d.given.cols();
  const Eigen::Index g = d.given.rows(), p = d.mean.rows();
  if (g == 0 || f == 0 || static_cast<Eigen::Index>(d.feature_names.size()) != f || d.mean.cols() != f ||
      d.sd.rows() != p || d.sd.cols() != f || (d.truth.size() > 0 && (d.truth.rows() != p || d.truth.cols() != f))) {
    throw Error(ErrorKind::kInternal, "", "the prediction plot's matrices do not agree in shape");
  }
  const double panel_w = 520, panel_h = 120, left = 70, top = 40, gap = 28;
  const double width = left + panel_w + 150;
  const double height = top + static_cast<double>(f) * (panel_h + gap) + 20;
  Svg svg(width, height);
  svg.Text(left, 22, d.title, 14);
  const Eigen::Index frames = g + p;
  auto x_of = [&](double t) { return left + panel_w * t / std::max<double>(1.0, static_cast<double>(frames - 1)); };
  for (Eigen::Index c = 0; c < f; ++c) {
    const double y0 = top + static_cast<double>(c) * (panel_h + gap);
    // The value range: given, truth and the band.
    double lo = d.given.col(c).minCoeff(), hi = d.given.col(c).maxCoeff();
    if (p > 0) {
      lo = std::min(lo, (d.mean.col(c) - 2 * d.sd.col(c)).minCoeff());
      hi = std::max(hi, (d.mean.col(c) + 2 * d.sd.col(c)).maxCoeff());
      if (d.truth.size() > 0) {
        lo = std::min(lo, d.truth.col(c).minCoeff());
        hi = std::max(hi, d.truth.col(c).maxCoeff());
      }
    }
    if (!(hi > lo)) hi = lo + 1e-6;
    auto y_of = [&](double v) { return y0 + panel_h * (hi - v) / (hi - lo); };
    svg.Rect(left, y0, panel_w, panel_h, {"#bbbbbb", 0.5, "none", 1.0});
    svg.Text(left + panel_w + 8, y0 + 14, d.feature_names[static_cast<std::size_t>(c)], 11);
    svg.Text(left - 6, y0 + 10, StringPrintf("%.3g", hi), 9, "end", "#666666");
    svg.Text(left - 6, y0 + panel_h, StringPrintf("%.3g", lo), 9, "end", "#666666");
    if (p > 0) {
      // The +-2 sd band, the seam, the mean.
      std::vector<double> band;
      for (Eigen::Index t = 0; t < p; ++t) {
        band.push_back(x_of(static_cast<double>(g + t)));
        band.push_back(y_of(d.mean(t, c) + 2 * d.sd(t, c)));
      }
      for (Eigen::Index t = p - 1; t >= 0; --t) {
        band.push_back(x_of(static_cast<double>(g + t)));
        band.push_back(y_of(d.mean(t, c) - 2 * d.sd(t, c)));
      }
      svg.Polygon(band, {"none", 0.0, "#9ecae1", 0.6});
      svg.Line(x_of(static_cast<double>(g) - 0.5), y0, x_of(static_cast<double>(g) - 0.5), y0 + panel_h,
               {"#888888", 0.8, "none", 1.0});
    }
    std::vector<double> given_xy, truth_xy, mean_xy;
    for (Eigen::Index t = 0; t < g; ++t) {
      given_xy.push_back(x_of(static_cast<double>(t)));
      given_xy.push_back(y_of(d.given(t, c)));
    }
    svg.Polyline(given_xy, {"black", 1.6, "none", 1.0});
    if (d.truth.size() > 0) {
      truth_xy = {given_xy[given_xy.size() - 2], given_xy.back()};
      for (Eigen::Index t = 0; t < p; ++t) {
        truth_xy.push_back(x_of(static_cast<double>(g + t)));
        truth_xy.push_back(y_of(d.truth(t, c)));
      }
      svg.Polyline(truth_xy, {"black", 1.0, "none", 0.8});
    }
    for (Eigen::Index t = 0; t < p; ++t) {
      mean_xy.push_back(x_of(static_cast<double>(g + t)));
      mean_xy.push_back(y_of(d.mean(t, c)));
    }
    if (!mean_xy.empty()) svg.Polyline(mean_xy, {"#d62728", 1.6, "none", 1.0});
  }
  const double ly = height - 8;
  svg.Text(left, ly,
           StringPrintf("frames %d-%d; black: given and true, red: predicted mean, blue: +-2 sd", d.first_frame,
                        d.first_frame + static_cast<int>(frames) - 1),
           10, "start", "#444444");
  return svg.str();
}

}  // namespace mfgp::viz
