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

// The whole pipeline from a clip list to the model's training data: load every listed clip from
// `data_root` (a missing one is Error(kConfig) naming it), its features, labels and provenance,
// stacked and normalised with `std_floor` (model::BuildTrainingData).
struct LoadedTrainingSet {
  LoadedClips clips;  // the parsed skeletons and motions
  TrainingSet set;
  model::TrainingData data;
};
LoadedTrainingSet LoadTrainingSet(const ClipList& list, const std::string& data_root, double std_floor);

// The inverse, for commands that need a model's training clips again (e.g. the real-motion
// reference figures of mfgp-synth generate): a clip list of the recorded files, frame ranges,
// downsampling and the clips' labels. Error(kModel) when the model records no clips.
ClipList ClipListFromProvenance(const model::Model& model);

// The model's training clips whose label `key` equals `value`, read again from `data_root`
// (clips whose files are absent are skipped).
LoadedClips LoadTrainingClips(const model::Model& model, const std::string& data_root, const std::string& key,
                              const std::string& value);

}  // namespace mfgp::io
