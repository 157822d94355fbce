// Test tool: loads a model file, re-evaluates its objective at the stored state, and checks that it
// equals the recorded final objective and is below the recorded initial one.
//   mfgp-test-model MODEL.json
// With --compare, checks that two models of one structure hold the same parameters: every entry of
// the packed parameter vectors within TOL relative (|a - b| <= TOL max(|a|, |b|, 1e-3)).
//   mfgp-test-model --compare A.json B.json TOL
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "io/model_json.h"
#include "model/objective.h"
#include "model/params.h"

namespace {

int Compare(const char* a_path, const char* b_path, double tolerance) {
  const mfgp::model::Model a = mfgp::io::LoadModel(a_path), b = mfgp::io::LoadModel(b_path);
  const mfgp::model::ParameterLayout la(a), lb(b);
  const Eigen::VectorXd pa = la.Pack(a), pb = lb.Pack(b);
  if (pa.size() != pb.size()) {
    std::printf("FAIL: %ld and %ld parameters\n", static_cast<long>(pa.size()), static_cast<long>(pb.size()));
    return 1;
  }
  double worst = 0;
  Eigen::Index at = 0;
  for (Eigen::Index i = 0; i < pa.size(); ++i) {
    const double scale = std::max({std::abs(pa[i]), std::abs(pb[i]), 1e-3});
    const double e = std::abs(pa[i] - pb[i]) / scale;
    if (e > worst) worst = e, at = i;
  }
  std::printf(
      "%ld parameters: largest relative difference %.3e (parameter %ld: %.12e vs %.12e); objectives %.12e vs %.12e\n",
      static_cast<long>(pa.size()), worst, static_cast<long>(at), pa[at], pb[at], a.summary.final_objective,
      b.summary.final_objective);
  if (worst > tolerance) {
    std::printf("FAIL: above %.1e\n", tolerance);
    return 1;
  }
  std::printf("same parameters\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--compare") {
    try {
      return Compare(argv[2], argv[3], std::atof(argv[4]));
    } catch (const mfgp::Error& e) {
      std::printf("FAIL: %s\n", e.what());
      return 2;
    }
  }
  if (argc != 2) {
    std::fprintf(stderr, "usage: mfgp-test-model MODEL.json\n");
    return 1;
  }
  try {
    const mfgp::model::Model m = mfgp::io::LoadModel(argv[1]);
    const mfgp::model::MfgpObjective objective(m);
    const double value = objective.Evaluate(objective.layout().Pack(m), nullptr, nullptr);
    const auto& s = m.summary;
    std::printf("%s: %d parameters, objective %.9e (recorded %.9e, initial %.9e), %d iterations\n", argv[1],
                objective.NumParameters(), value, s.final_objective, s.initial_objective, s.iterations);
    if (std::abs(value - s.final_objective) > 1e-8 * std::max(1.0, std::abs(value))) {
      std::printf("FAIL: re-evaluated objective differs from the recorded one\n");
      return 1;
    }
    if (!(s.final_objective < s.initial_objective)) {
      std::printf("FAIL: training did not lower the objective\n");
      return 1;
    }
  } catch (const mfgp::Error& e) {
    std::printf("FAIL: %s\n", e.what());
    return 2;
  }
  return 0;
}
