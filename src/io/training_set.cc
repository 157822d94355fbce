#include "io/training_set.h"

#include "core/error.h"
#include "core/sha256.h"
#include "mocap/features.h"

namespace mfgp::io {

TrainingSet BuildTrainingSet(const ClipList& list, const LoadedClips& loaded) {
  TrainingSet set;
  set.provenance.clip_list = list.file;
  set.provenance.downsample = list.downsample;
  set.provenance.mfgp_version = MFGP_VERSION;
  for (const LoadedClip& clip : loaded.clips) {
    model::ClipFeatures cf;
    cf.name = clip.spec.DisplayName();
    cf.labels = clip.spec.labels;
    // Two frames give one feature row (velocities need the frame before); a training clip needs
    // two rows (model::BuildTrainingData), so three frames. Checked here, where the list's file
    // and JSON path can be named.
    if (clip.motion.num_frames() < 3) {
      throw Error(ErrorKind::kConfig, list.file + ": " + clip.spec.json_path,
                  "clip " + clip.spec.DisplayName() + " has " + std::to_string(clip.motion.num_frames()) +
                      " frame(s) after downsampling by " + std::to_string(list.downsample) + " and its frame range; " +
                      "a training clip needs at least 3 (2 rows of the 89-D feature, which has velocities)");
    }
    cf.features = mocap::EncodeFeatures(*clip.skeleton, clip.motion).features;
    set.clips.push_back(std::move(cf));
    model::ProvenanceClip p;
    p.name = clip.spec.DisplayName();
    p.amc = clip.spec.amc;
    p.asf = clip.spec.asf;
    p.amc_sha256 = FileSha256(clip.amc_path);
    p.asf_sha256 = FileSha256(clip.asf_path);
    p.first = clip.spec.first;
    p.last = clip.spec.last;
    set.provenance.clips.push_back(p);
  }
  return set;
}

ClipList ClipListFromProvenance(const model::Model& model) {
  if (model.provenance.clips.empty())
    throw Error(ErrorKind::kModel, "provenance.clips", "the model records no training clips");
  ClipList list;
  list.file = model.provenance.clip_list.empty() ? "model provenance" : model.provenance.clip_list;
  list.downsample = model.provenance.downsample;
  for (std::size_t k = 0; k < model.provenance.clips.size(); ++k) {
    const model::ProvenanceClip& p = model.provenance.clips[k];
    ClipSpec spec;
    spec.json_path = "provenance.clips[" + std::to_string(k) + "]";
    spec.amc = p.amc;
    spec.asf = p.asf;
    spec.name = p.name;
    spec.first = p.first;
    spec.last = p.last;
    for (const model::ClipRows& c : model.data.clips) {
      if (c.name == p.name) spec.labels = c.labels;
    }
    list.clips.push_back(std::move(spec));
  }
  return list;
}

LoadedClips LoadTrainingClips(const model::Model& model, const std::string& data_root, const std::string& key,
                              const std::string& value) {
  ClipList list = ClipListFromProvenance(model);
  std::vector<ClipSpec> chosen;
  for (const ClipSpec& c : list.clips) {
    if (c.Label(key) == value) chosen.push_back(c);
  }
  list.clips = std::move(chosen);
  if (list.clips.empty()) return {};
  return LoadClips(list, data_root, MissingClips::kSkip);
}

LoadedTrainingSet LoadTrainingSet(const ClipList& list, const std::string& data_root, double std_floor) {
  LoadedTrainingSet out;
  out.clips = LoadClips(list, data_root, MissingClips::kError);
  out.set = BuildTrainingSet(list, out.clips);
  out.data = model::BuildTrainingData(out.set.clips, std_floor);
  return out;
}

}  // namespace mfgp::io
