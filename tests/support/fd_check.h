// Central finite-difference check of an analytic gradient.
// Relative error per coordinate: |a - n| / max(|a|, |n|, floor). On failure the worst coordinates
// are reported with the name of their slice (via `name_of`).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <sstream>
#include <string>

namespace mfgp::testing {

struct FdResult {
  double max_relative_error = 0.0;
  int worst_index = -1;
  std::string report;
};

inline FdResult CheckGradient(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
                              const Eigen::VectorXd& analytic, double step = 1e-5, double floor = 1e-3,
                              const std::function<std::string(int)>& name_of = nullptr) {
  FdResult r;
  std::ostringstream report;
  Eigen::VectorXd xp = x;
  for (int i = 0; i < x.size(); ++i) {
    const double h = step * std::max(1.0, std::abs(x[i]));
    xp[i] = x[i] + h;
    const double fp = f(xp);
    xp[i] = x[i] - h;
    const double fm = f(xp);
    xp[i] = x[i];
    const double numeric = (fp - fm) / (2 * h);
    const double a = analytic[i];
    const double rel = std::abs(a - numeric) / std::max({std::abs(a), std::abs(numeric), floor});
    if (rel > r.max_relative_error) {
      r.max_relative_error = rel;
      r.worst_index = i;
    }
    if (rel > 1e-4) {
      report << "  [" << i << "] " << (name_of ? name_of(i) : std::string()) << ": analytic " << a << ", numeric "
             << numeric << ", rel " << rel << "\n";
    }
  }
  r.report = report.str();
  return r;
}

}  // namespace mfgp::testing
