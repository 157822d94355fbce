// Test tool: loads a model file, re-evaluates its objective at the stored state, and checks that it
// equals the recorded final objective and is below the recorded initial one.
//   mfgp-test-model MODEL.json
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "io/model_json.h"
#include "model/objective.h"

int main(int argc, char** argv) {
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
