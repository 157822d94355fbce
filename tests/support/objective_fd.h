// The whole objective's analytic gradient at p against central differences (fd_check.h), with each
// coordinate named by its ParameterLayout slice: the check every objective test makes.
#pragma once

#include "model/objective.h"
#include "support/fd_check.h"

namespace mfgp::testing {

inline FdResult CheckObjectiveGradient(const model::MfgpObjective& objective, const Eigen::VectorXd& p) {
  Eigen::VectorXd g;
  objective.Evaluate(p, &g, nullptr);
  auto f = [&](const Eigen::VectorXd& x) { return objective.Evaluate(x, nullptr, nullptr); };
  return CheckGradient(f, p, g, 1e-5, 1e-3, [&](int i) { return objective.layout().SliceAt(i).name; });
}

}  // namespace mfgp::testing
