// Run under mpirun -np P: the objective and gradient of a sparse model shared over P ranks
// (model/shared_training.h) against the one-process objective, at random parameter points, for
// every sparse approximation and model type. Prints one line per case; exit 1 when any value, term
// or gradient entry differs in any bit (the sums are split-independent, core/split_sum.h); the
// relative difference printed shows by how much. The sums are the root's (objective.h), so the
// root compares.
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "model/init.h"
#include "model/objective.h"
#include "model/shared_training.h"
#include "mpi/mpi_collective.h"
#include "support/synthetic.h"

namespace {

using namespace mfgp;
using namespace mfgp::model;

// Clips of unequal lengths (so the shares are uneven), from SyntheticData's four.
TrainingData UnevenData() {
  TrainingData data = mfgp::testing::SyntheticData(14, 5);
  std::vector<ClipFeatures> clips;
  const int lengths[] = {14, 9, 12, 7};
  for (std::size_t c = 0; c < data.clips.size(); ++c) {
    ClipFeatures cf;
    cf.name = data.clips[c].name;
    cf.labels = data.clips[c].labels;
    cf.features = data.y.middleRows(data.clips[c].start, lengths[c]);
    clips.push_back(cf);
  }
  return BuildTrainingData(clips, 0.05);
}

}  // namespace

int main(int argc, char** argv) {
  mpi::MpiSession session(&argc, &argv);
  mpi::MpiCollective collective;
  const TrainingData data = UnevenData();
  const std::vector<std::string> names(5, "f");
  const ObjectiveShare share = ShareClips(data.clips, &collective);
  int failures = 0, cases = 0;
  double worst = 0;
  const char* variants[] = {"gplvm", "gpdm", "gpdm-style", "bgpdm", "bgpdm-style", "cdm-style"};
  for (const char* variant : variants) {
    for (Approximation type : {Approximation::kVfe, Approximation::kFitc, Approximation::kDtc}) {
      const std::string name = variant;
      ModelConfig config = mfgp::testing::PaperVariant(name == "gplvm" ? "gpdm" : name);
      if (name == "gplvm") config.dynamics.type = DynamicsType::kNone;
      config.approximation.type = type;
      config.approximation.inducing = 6;
      config.init.noise = 0.3;
      const Model model = InitialModel(config, data, names, 1);
      const MfgpObjective single(model);
      const MfgpObjective shared(model, &share);
      std::mt19937 rng(17);  // the same points on every rank
      std::normal_distribution<double> n(0.0, 0.15);
      for (int point = 0; point < 4; ++point) {
        Eigen::VectorXd p = single.layout().Pack(model);
        for (Eigen::Index i = 0; i < p.size(); ++i) p[i] += n(rng);
        Eigen::VectorXd g1, g2;
        ObjectiveTerms t1, t2;
        const double v1 = single.Evaluate(p, &g1, &t1);
        const double v2 = shared.EvaluateShare(p, &g2, &t2);  // the sums are the root's
        if (!collective.root()) continue;
        const double dv = std::abs(v1 - v2) / std::max(1.0, std::abs(v1));
        const double dg = (g1 - g2).lpNorm<Eigen::Infinity>() / std::max(1.0, g1.norm());
        const double dt = std::max({std::abs(t1.mapping - t2.mapping), std::abs(t1.dynamics - t2.dynamics),
                                    std::abs(t1.prior - t2.prior)}) /
                          std::max(1.0, std::abs(v1));
        const double e = std::max({dv, dg, dt});
        worst = std::max(worst, e);
        ++cases;
        // Every sum over frames is split-independent (core/split_sum.h): the bits must agree.
        const bool ok = v1 == v2 && t1.mapping == t2.mapping && t1.dynamics == t2.dynamics && t1.prior == t2.prior &&
                        g1.size() == g2.size() && (g1.array() == g2.array()).all();
        failures += ok ? 0 : 1;
        if (collective.root() && (!ok || point == 0)) {
          std::printf("%-12s %-4s point %d: value %.12e, relative difference value %.1e, gradient %.1e, terms %.1e%s\n",
                      variant, ApproximationName(type), point, v1, dv, dg, dt, ok ? "" : "  FAILED");
        }
      }
    }
  }
  double counts[2] = {static_cast<double>(failures), static_cast<double>(cases)};
  collective.Broadcast(counts, 2);  // every rank exits with the root's verdict
  failures = static_cast<int>(counts[0]);
  if (collective.root()) {
    std::printf("%d ranks, rank 0 owns clips [%d, %d) of %zu: %d cases, largest relative difference %.2e, %d failed\n",
                collective.ranks(), share.first_clip, share.end_clip, data.clips.size(), cases, worst, failures);
    std::printf("%s\n", failures == 0 ? "objective-check passed" : "objective-check FAILED");
  }
  return failures == 0 ? 0 : 1;
}
