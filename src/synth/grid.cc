#include "synth/grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "core/constants.h"
#include "core/error.h"
#include "core/text.h"

namespace mfgp::synth {

GridPlan PlanGrid(const model::Model& model, int frames) {
  const int sf = model::FindFactor(model.config, "subject"), gf = model::FindFactor(model.config, "gait");
  if (sf < 0 || gf < 0)
    throw Error(ErrorKind::kModel, model.config.name, "a grid needs style factors named 'subject' and 'gait'");
  GridPlan plan;
  plan.subjects = model.factors[static_cast<std::size_t>(sf)].values;
  plan.gaits = model.factors[static_cast<std::size_t>(gf)].values;
  const bool cdm = model.config.dynamics.type == model::DynamicsType::kCdm;
  // A pointer rather than std::optional: GCC 12 reports a false -Wmaybe-uninitialized for an
  // optional Eigen member at -march=x86-64-v3.
  const std::unique_ptr<const BilinearStepModel> step =
      cdm ? std::make_unique<const BilinearStepModel>(FitStepModel(model)) : nullptr;
  for (const std::string& s : plan.subjects) {
    for (const std::string& g : plan.gaits) {
      GridPair pair;
      pair.subject = s;
      pair.gait = g;
      pair.request.styles["subject"] = {StyleChoice::Kind::kLearned, s, "", 0, 0};
      pair.request.styles["gait"] = {StyleChoice::Kind::kLearned, g, "", 0, 0};
      pair.request.frames = frames > 0 ? frames : 36;
      if (frames == 0 && step) {  // one cycle: 2 pi / |dtheta| frames
        const double dtheta = step->Predict(model::LearnedValue(model, sf, s), model::LearnedValue(model, gf, g));
        pair.request.frames = std::clamp(static_cast<int>(std::lround(kTwoPi / std::abs(dtheta))) + 1, 2, 400);
      }
      for (const model::ClipRows& c : model.data.clips) {
        const auto cs = c.labels.find("subject"), cg = c.labels.find("gait");
        pair.in_training =
            pair.in_training || (cs != c.labels.end() && cs->second == s && cg != c.labels.end() && cg->second == g);
      }
      plan.pairs.push_back(std::move(pair));
    }
  }
  return plan;
}

std::string GridLabel(const GridPair& pair, int frames, double frame_time) {
  return StringPrintf("%s %s: %s (%d frames, %.2f s)", pair.subject.c_str(), pair.gait.c_str(),
                      pair.in_training ? "in training" : "NEW, not in training", frames, (frames - 1) * frame_time);
}

}  // namespace mfgp::synth
