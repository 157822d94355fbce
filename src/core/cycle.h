// The period of the dominant cycle of a multichannel signal (rows = frames), from its
// autocorrelation, with the peak rule as an option. Two users with two rules:
//   kFirstNearHighest (the CDM's phase start, model/model.cc): r(lag) normalised per lag,
//     r(l) = sum_{t<n-l} x(t).x(t+l) / ((n - l) E), E = |x|^2 / n, on an already centred signal;
//     lags before the first r < 0 skipped; the first local maximum within `near` (0.9) of the
//     largest one (multiples of the period peak as high on a clean cycle, the usual rule of pitch
//     detectors). Lags 1 .. 2n/3 - 1.
//   kHighest (the motion checks, analysis/motion_checks.h): channels centred, biased
//     r(l) = sum_t x(t).x(t+l) / |x|^2; lags before the first r < 0 skipped; the highest local
//     maximum, accepted if at least `min_peak` (0.2). Lags 1 .. 2n/3; at least 8 frames.
// Both refine the peak by the vertex of the parabola through it and its neighbours. No period:
// NaN.
#pragma once

#include <Eigen/Core>

namespace mfgp {

struct CyclePeriodOptions {
  enum class Rule { kFirstNearHighest, kHighest };
  Rule rule = Rule::kHighest;
  double near = 0.9;      // kFirstNearHighest
  double min_peak = 0.2;  // kHighest
};

double CyclePeriod(const Eigen::MatrixXd& signal, const CyclePeriodOptions& options);

}  // namespace mfgp
