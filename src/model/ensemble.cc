#include "model/ensemble.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace mfgp::model {

Ensemble MakeEnsemble(std::vector<Model> members) {
  if (members.empty()) throw Error(ErrorKind::kModel, "", "an ensemble needs at least one member");
  const Model& first = members.front();
  for (std::size_t k = 1; k < members.size(); ++k) {
    const Model& m = members[k];
    const std::string where = "members[" + std::to_string(k) + "]";
    if (m.config.name != first.config.name) {
      throw Error(ErrorKind::kModel, where,
                  "is a fit of '" + m.config.name + "', member 0 of '" + first.config.name + "'");
    }
    if (m.feature_names != first.feature_names || m.data.num_points() != first.data.num_points() ||
        m.data.normalisation.mean != first.data.normalisation.mean ||
        m.data.normalisation.std != first.data.normalisation.std) {
      throw Error(ErrorKind::kModel, where, "was trained on other data than member 0");
    }
  }
  std::stable_sort(members.begin(), members.end(), [](const Model& a, const Model& b) {
    return a.summary.final_objective < b.summary.final_objective;
  });
  Ensemble ensemble;
  ensemble.members = std::move(members);
  return ensemble;
}

}  // namespace mfgp::model
