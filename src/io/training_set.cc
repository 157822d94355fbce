#include "io/training_set.h"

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

}  // namespace mfgp::io
