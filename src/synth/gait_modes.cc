#include "synth/gait_modes.h"

#include "model/data.h"

namespace mfgp::synth {

std::map<std::string, std::vector<int>> ModeGroups(const model::Model& model,
                                                   const std::map<std::string, analysis::GaitMode>& modes) {
  std::map<std::string, std::vector<int>> out;
  for (std::size_t f = 0; f < model.config.factors.size(); ++f) {
    const model::FactorConfig& fc = model.config.factors[f];
    if (fc.tie.is_content()) continue;
    const std::vector<std::string>& values = model.factors[f].values;
    std::vector<int> group(values.size(), -1);
    bool split = true;
    for (const model::ClipRows& clip : model.data.clips) {
      const auto mode = modes.find(clip.name);
      const std::string* value = model::TieValue(clip, fc.tie);
      if (mode == modes.end() || value == nullptr) continue;
      for (std::size_t v = 0; v < values.size(); ++v) {
        if (values[v] != *value) continue;
        const int m = static_cast<int>(mode->second);
        if (group[v] >= 0 && group[v] != m) split = false;  // this value walks and runs
        group[v] = m;
      }
    }
    bool walk = false, run = false;
    for (int g : group) {
      split = split && g >= 0;
      walk = walk || g == 0;
      run = run || g == 1;
    }
    if (split && walk && run) out[fc.name] = group;
  }
  return out;
}

}  // namespace mfgp::synth
