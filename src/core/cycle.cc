#include "core/cycle.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace mfgp {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Vertex of the parabola through (l - 1, l, l + 1) of r.
double Refine(const std::vector<double>& r, Eigen::Index l) {
  const double a = r[static_cast<std::size_t>(l - 1)], b = r[static_cast<std::size_t>(l)],
               c = r[static_cast<std::size_t>(l + 1)];
  const double den = a - 2 * b + c;
  return den < 0 ? static_cast<double>(l) + 0.5 * (a - c) / den : static_cast<double>(l);
}

double FirstNearHighest(const Eigen::MatrixXd& centred, double near) {
  const Eigen::Index n = centred.rows();
  const double energy = centred.squaredNorm() / static_cast<double>(n);
  if (!(energy > 0)) return kNan;
  const Eigen::Index max_lag = (2 * n) / 3;  // at least a third of the clip overlaps
  if (max_lag < 3) return kNan;
  std::vector<double> r(static_cast<std::size_t>(max_lag + 1));
  for (Eigen::Index lag = 0; lag <= max_lag; ++lag) {
    const Eigen::Index m = n - lag;
    r[static_cast<std::size_t>(lag)] =
        (centred.topRows(m).cwiseProduct(centred.bottomRows(m))).sum() / (static_cast<double>(m) * energy);
  }
  Eigen::Index first = 1;
  while (first < max_lag && r[static_cast<std::size_t>(first)] > 0) ++first;
  double best = 0.0;
  for (Eigen::Index lag = first; lag < max_lag; ++lag) best = std::max(best, r[static_cast<std::size_t>(lag)]);
  if (!(best > 0)) return kNan;
  for (Eigen::Index lag = first; lag < max_lag; ++lag) {  // first >= 1, so r[lag - 1] exists
    const double v = r[static_cast<std::size_t>(lag)];
    if (v < near * best || v < r[static_cast<std::size_t>(lag - 1)] || v < r[static_cast<std::size_t>(lag + 1)]) {
      continue;
    }
    return Refine(r, lag);
  }
  return kNan;
}

double Highest(const Eigen::MatrixXd& signal, double min_peak) {
  const Eigen::Index n = signal.rows();
  if (n < 8) return kNan;
  const Eigen::MatrixXd x = signal.rowwise() - signal.colwise().mean();
  const double energy = x.squaredNorm();
  if (!(energy > 0)) return kNan;
  const Eigen::Index max_lag = 2 * n / 3;
  std::vector<double> r(static_cast<std::size_t>(max_lag + 2));
  for (Eigen::Index l = 0; l < max_lag + 2 && l < n; ++l) {
    r[static_cast<std::size_t>(l)] = (x.topRows(n - l).array() * x.bottomRows(n - l).array()).sum() / energy;
  }
  Eigen::Index l = 1;
  while (l < max_lag && r[static_cast<std::size_t>(l)] > 0) ++l;
  Eigen::Index best = -1;
  for (; l <= max_lag; ++l) {
    const double v = r[static_cast<std::size_t>(l)];
    if (v > r[static_cast<std::size_t>(l - 1)] && v >= r[static_cast<std::size_t>(l + 1)] &&
        (best < 0 || v > r[static_cast<std::size_t>(best)])) {
      best = l;
    }
  }
  if (best < 0 || r[static_cast<std::size_t>(best)] < min_peak) return kNan;
  return Refine(r, best);
}

}  // namespace

double CyclePeriod(const Eigen::MatrixXd& signal, const CyclePeriodOptions& options) {
  return options.rule == CyclePeriodOptions::Rule::kFirstNearHighest ? FirstNearHighest(signal, options.near)
                                                                     : Highest(signal, options.min_peak);
}

}  // namespace mfgp
