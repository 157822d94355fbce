// ceres::GradientProblem takes ownership of its FirstOrderFunction; the prediction code solves
// several problems over one objective that it keeps. This wrapper lends the objective without
// handing it over.
#pragma once

#include <ceres/first_order_function.h>

namespace mfgp::eval {

class BorrowedFunction : public ceres::FirstOrderFunction {
 public:
  explicit BorrowedFunction(const ceres::FirstOrderFunction& f) : f_(f) {}
  bool Evaluate(const double* p, double* cost, double* gradient) const override {
    return f_.Evaluate(p, cost, gradient);
  }
  int NumParameters() const override { return f_.NumParameters(); }

 private:
  const ceres::FirstOrderFunction& f_;
};

}  // namespace mfgp::eval
