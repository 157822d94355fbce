#include "io/training_set.h"

#include <cstring>

#include "core/error.h"
#include "core/sha256.h"
#include "mocap/features.h"
#include "model/shared_training.h"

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

namespace {

// A rank's clips as bytes for the root: per clip its rows and columns (8 bytes each), its raw
// features (column-major doubles) and its two SHA-256 digests (64 hex characters each).
void AppendBytes(const void* data, std::size_t n, std::string* out) { out->append(static_cast<const char*>(data), n); }
std::string PackClips(const TrainingSet& set) {
  std::string out;
  for (std::size_t k = 0; k < set.clips.size(); ++k) {
    const Eigen::MatrixXd& f = set.clips[k].features;
    const long long shape[2] = {f.rows(), f.cols()};
    AppendBytes(shape, sizeof shape, &out);
    AppendBytes(f.data(), sizeof(double) * static_cast<std::size_t>(f.size()), &out);
    for (const std::string* digest : {&set.provenance.clips[k].amc_sha256, &set.provenance.clips[k].asf_sha256}) {
      if (digest->size() != 64)
        throw Error(
            ErrorKind::kInternal, "LoadTrainingShare",
            "a SHA-256 digest of " + std::to_string(digest->size()) + " characters for clip " + set.clips[k].name);
      out += *digest;
    }
  }
  return out;
}
class Unpacker {
 public:
  explicit Unpacker(const std::string& bytes) : bytes_(bytes) {}
  void Read(void* data, std::size_t n) {
    if (at_ + n > bytes_.size()) throw Error(ErrorKind::kInternal, "LoadTrainingShare", "a rank sent too few bytes");
    std::memcpy(data, bytes_.data() + at_, n);
    at_ += n;
  }
  std::string Text(std::size_t n) {
    std::string t(n, '\0');
    Read(t.data(), n);
    return t;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  const std::string& bytes_;
  std::size_t at_ = 0;
};

}  // namespace

SharedTrainingSet LoadTrainingShare(const ClipList& list, const std::string& data_root, double std_floor,
                                    Collective* collective) {
  const std::size_t n = list.clips.size();
  if (collective == nullptr) {
    SharedTrainingSet one;
    one.loaded = LoadTrainingSet(list, data_root, std_floor);
    one.end_clip = static_cast<int>(n);
    one.own_frames = one.loaded.data.num_points();
    one.rank_clips = {n};
    one.rank_frames = {one.own_frames};
    return one;
  }
  // Frames per clip, counted by the root; each clip's rows are one fewer (velocities, BuildTrainingSet).
  std::vector<double> counts(n, 0.0);
  if (collective->root()) {
    const std::vector<int> frames = CountClipFrames(list, data_root);
    for (std::size_t c = 0; c < n; ++c) counts[c] = frames[c];
  }
  collective->Broadcast(counts.data(), n);
  std::vector<model::ClipRows> planned(n);
  int start = 0;
  for (std::size_t c = 0; c < n; ++c) {
    planned[c].name = list.clips[c].DisplayName();
    planned[c].start = start;
    planned[c].length = std::max(0, static_cast<int>(counts[c]) - 1);
    start += planned[c].length;
  }
  const model::ObjectiveShare share = model::ShareClips(planned, collective);
  SharedTrainingSet out;
  out.first_clip = share.first_clip;
  out.end_clip = share.end_clip;
  ClipList mine = list;
  mine.clips.assign(list.clips.begin() + share.first_clip, list.clips.begin() + share.end_clip);
  LoadedClips clips = LoadClips(mine, data_root, MissingClips::kError);
  TrainingSet set = BuildTrainingSet(mine, clips);
  for (std::size_t k = 0; k < set.clips.size(); ++k) {
    const long long rows = set.clips[k].features.rows();
    const ClipSpec& spec = mine.clips[k];
    if (rows != planned[static_cast<std::size_t>(share.first_clip) + k].length)
      throw Error(ErrorKind::kParse, clips.clips[k].amc_path,
                  "clip " + spec.DisplayName() + ": " + std::to_string(rows + 1) + " frames loaded, " +
                      std::to_string(planned[static_cast<std::size_t>(share.first_clip) + k].length + 1) +
                      " counted from its frame-number lines");
    out.own_frames += rows;
  }
  const std::vector<std::string> gathered = collective->GatherToRoot(PackClips(set));
  double dims = 0;
  if (collective->root()) {
    TrainingSet& all = out.loaded.set;
    all.provenance = set.provenance;  // the list's file, downsampling and version; the clips follow
    all.provenance.clips.clear();
    std::size_t c = 0;
    for (const std::string& bytes : gathered) {
      Unpacker in(bytes);
      out.rank_clips.push_back(0);
      out.rank_frames.push_back(0);
      while (!in.done()) {
        if (c >= n) throw Error(ErrorKind::kInternal, "LoadTrainingShare", "the ranks sent more clips than listed");
        const ClipSpec& spec = list.clips[c++];
        long long shape[2] = {0, 0};
        in.Read(shape, sizeof shape);
        ++out.rank_clips.back();
        out.rank_frames.back() += shape[0];
        model::ClipFeatures cf;
        cf.name = spec.DisplayName();
        cf.labels = spec.labels;
        cf.features.resize(static_cast<Eigen::Index>(shape[0]), static_cast<Eigen::Index>(shape[1]));
        in.Read(cf.features.data(), sizeof(double) * static_cast<std::size_t>(cf.features.size()));
        model::ProvenanceClip p;
        p.name = spec.DisplayName();
        p.amc = spec.amc;
        p.asf = spec.asf;
        p.amc_sha256 = in.Text(64);
        p.asf_sha256 = in.Text(64);
        p.first = spec.first;
        p.last = spec.last;
        all.clips.push_back(std::move(cf));
        all.provenance.clips.push_back(std::move(p));
      }
    }
    if (c != n) throw Error(ErrorKind::kInternal, "LoadTrainingShare", "the ranks sent fewer clips than listed");
    out.loaded.clips = std::move(clips);
    out.loaded.data = model::BuildTrainingData(all.clips, std_floor);
    dims = out.loaded.data.num_dims();
  }
  // Every clip's rows and the normalisation, from the root.
  collective->Broadcast(&dims, 1);
  const auto d = static_cast<Eigen::Index>(dims);
  std::vector<double> shared(n + 2 * static_cast<std::size_t>(d) + 2, 0.0);
  if (collective->root()) {
    const model::TrainingData& data = out.loaded.data;
    for (std::size_t c = 0; c < n; ++c) shared[c] = data.clips[c].length;
    std::copy(data.normalisation.mean.data(), data.normalisation.mean.data() + d, shared.begin() + n);
    std::copy(data.normalisation.std.data(), data.normalisation.std.data() + d, shared.begin() + n + d);
    shared[n + 2 * d] = data.normalisation.std_floor;
    shared[n + 2 * d + 1] = data.normalisation.floored;
  }
  collective->Broadcast(shared.data(), shared.size());
  if (collective->root()) return out;
  model::TrainingData& data = out.loaded.data;
  start = 0;
  for (std::size_t c = 0; c < n; ++c) {
    model::ClipRows rows;
    rows.name = list.clips[c].DisplayName();
    rows.labels = list.clips[c].labels;
    rows.start = start;
    rows.length = static_cast<int>(shared[c]);
    start += rows.length;
    data.clips.push_back(std::move(rows));
  }
  data.normalisation.mean = Eigen::Map<const Eigen::VectorXd>(shared.data() + n, d);
  data.normalisation.std = Eigen::Map<const Eigen::VectorXd>(shared.data() + n + d, d);
  data.normalisation.std_floor = shared[n + 2 * d];
  data.normalisation.floored = static_cast<int>(shared[n + 2 * d + 1]);
  data.y.resize(0, d);
  // This rank's rows, normalised as BuildTrainingData normalises every row (elementwise: the same bits).
  out.own_y.resize(out.own_frames, d);
  Eigen::Index row = 0;
  for (const model::ClipFeatures& cf : set.clips) {
    out.own_y.middleRows(row, cf.features.rows()) = data.normalisation.Apply(cf.features);
    row += cf.features.rows();
  }
  return out;
}

}  // namespace mfgp::io
