// From a loaded clip list to the model's training clips: 89-D features per clip, labels, and the
// provenance (files with SHA-256, frame ranges, downsampling) that a model file records.
#pragma once

#include <string>
#include <vector>

#include "io/clip_list.h"
#include "model/data.h"
#include "model/model.h"

namespace mfgp::io {

struct TrainingSet {
  std::vector<model::ClipFeatures> clips;
  model::Provenance provenance;
};

// Paths are recorded as the clip list gives them (relative to the data folder).
TrainingSet BuildTrainingSet(const ClipList& list, const LoadedClips& loaded);

}  // namespace mfgp::io
