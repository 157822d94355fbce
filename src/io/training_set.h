// From a loaded clip list to the model's training clips: 89-D features per clip, labels, and the
// provenance (files with SHA-256, frame ranges, downsampling) that a model file records.
#pragma once

#include <string>
#include <vector>

#include "core/collective.h"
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

// The same, loaded by several processes (ranks) that train together (model/shared_training.h):
// the root counts every clip's frames (io::CountClipFrames, no parsing), each rank loads and
// encodes only its own clips (model::ShareClips: contiguous, balanced by frames), and the root
// gathers their features and hashes and builds `loaded` exactly as LoadTrainingSet would (the
// same bits: one model, however many ranks). The root then sends every rank the clips' rows and
// the normalisation. On the root `loaded.data` is every clip's and `own_y` is empty; on another
// rank `loaded.data` has every clip's rows and labels and the normalisation but no feature rows
// (0 x D), `own_y` holds its own clips' normalised rows, and `loaded.clips` and `loaded.set` are
// empty. All ranks call it together. A clip whose counted frames differ from its loaded ones is
// Error(kParse) naming its file. Without a collective: LoadTrainingSet, every clip this process's.
struct SharedTrainingSet {
  LoadedTrainingSet loaded;
  Eigen::MatrixXd own_y;
  int first_clip = 0, end_clip = 0;     // this rank's clips
  long long own_frames = 0;             // their feature rows
  std::vector<std::size_t> rank_clips;  // the root: each rank's clips and feature rows
  std::vector<long long> rank_frames;
};
SharedTrainingSet LoadTrainingShare(const ClipList& list, const std::string& data_root, double std_floor,
                                    Collective* collective);

// The inverse, for commands that need a model's training clips again (e.g. the real-motion
// reference figures of mfgp-synth generate): a clip list of the recorded files, frame ranges,
// downsampling and the clips' labels. Error(kModel) when the model records no clips.
ClipList ClipListFromProvenance(const model::Model& model);

// The model's training clips whose label `key` equals `value`, read again from `data_root`
// (clips whose files are absent are skipped).
LoadedClips LoadTrainingClips(const model::Model& model, const std::string& data_root, const std::string& key,
                              const std::string& value);

}  // namespace mfgp::io
