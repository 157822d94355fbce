#include "io/clip_list.h"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/json_reader.h"
#include "mocap/amc.h"

namespace mfgp::io {

namespace fs = std::filesystem;
using nlohmann::json;

std::string ClipSpec::DisplayName() const { return stands_in_for.empty() ? name : stands_in_for + " (" + name + ")"; }

std::string ClipSpec::Label(const std::string& key) const {
  const auto it = labels.find(key);
  return it == labels.end() ? "" : it->second;
}

namespace {
int ClampedInt(const JsonReader& r, const json& object, const std::string& path, const std::string& key) {
  const long long i = r.Int(object, path, key);
  if (i < -2147483647LL || i > 2147483647LL) r.Fail(JsonReader::Join(path, key), "integer out of range");
  return static_cast<int>(i);
}
}  // namespace

ClipList ParseClipList(const std::string& text, const std::string& file_name) {
  const json doc = ParseJson<json>(text, file_name, ErrorKind::kConfig);
  const JsonReader r(file_name, ErrorKind::kConfig);
  r.Keys(doc, "", {"downsample", "description", "clips"}, {"downsample", "clips"});
  ClipList list;
  list.file = file_name;
  list.downsample = ClampedInt(r, doc, "", "downsample");
  if (list.downsample < 1) r.Fail("downsample", "must be >= 1");
  if (doc.contains("description")) list.description = r.String(doc, "", "description");
  const json& clips = doc.at("clips");
  if (!clips.is_array()) r.Fail("clips", "expected an array of clips");
  if (clips.empty()) r.Fail("clips", "the list holds no clips");
  if (clips.size() > kMaxClips) {
    r.Fail("clips", "lists at most " + std::to_string(kMaxClips) + " clips (kMaxClips), this one " +
                        std::to_string(clips.size()));
  }
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const std::string path = "clips[" + std::to_string(i) + "]";
    const json& c = clips[i];
    r.Keys(c, path, {"amc", "asf", "subject", "gait", "labels", "first", "last", "name", "stands_in_for"},
           {"amc", "asf"});
    ClipSpec spec;
    spec.json_path = path;
    spec.amc = r.String(c, path, "amc");
    spec.asf = r.String(c, path, "asf");
    spec.name = c.contains("name") ? r.String(c, path, "name") : fs::path(spec.amc).stem().string();
    if (c.contains("stands_in_for")) spec.stands_in_for = r.String(c, path, "stands_in_for");
    for (const char* key : {"subject", "gait"}) {
      if (c.contains(key)) spec.labels[key] = r.String(c, path, key);
    }
    if (c.contains("labels")) {
      const json& labels = c.at("labels");
      if (!labels.is_object()) r.Fail(path + ".labels", "expected an object of string labels");
      for (const auto& [key, value] : labels.items()) {
        if (spec.labels.count(key)) r.Fail(path + ".labels." + key, "label given twice");
        spec.labels[key] = r.String(labels, path + ".labels", key);
      }
    }
    if (c.contains("first")) spec.first = ClampedInt(r, c, path, "first");
    if (c.contains("last")) spec.last = ClampedInt(r, c, path, "last");
    if (spec.first < 0) r.Fail(path + ".first", "must be >= 0");
    if (spec.last < -1) r.Fail(path + ".last", "must be >= 0, or -1 for the end of the clip");
    if (spec.last >= 0 && spec.last < spec.first) r.Fail(path + ".last", "is before `first`");
    list.clips.push_back(std::move(spec));
  }
  return list;
}

ClipList LoadClipList(const std::string& path) { return ParseClipList(ReadFile(path), path); }

namespace {

// The clip's ASF and AMC paths under `data_root`; false when either file is absent.
bool ClipFiles(const ClipSpec& spec, const std::string& data_root, std::string* asf, std::string* amc) {
  *asf = (fs::path(data_root) / spec.asf).string();
  *amc = (fs::path(data_root) / spec.amc).string();
  std::error_code ec;
  return fs::is_regular_file(*asf, ec) && fs::is_regular_file(*amc, ec);
}

[[noreturn]] void MissingClip(const ClipList& list, const ClipSpec& spec, const std::string& asf,
                              const std::string& amc) {
  std::error_code ec;
  throw Error(ErrorKind::kConfig, list.file + ": " + spec.json_path,
              "clip " + spec.DisplayName() + ": file not found: " + (fs::is_regular_file(asf, ec) ? amc : asf));
}

void CheckListFrames(const ClipList& list, const ClipSpec& spec, long long frames) {
  if (frames > kMaxListFrames) {
    throw Error(ErrorKind::kConfig, list.file + ": " + spec.json_path,
                "the listed clips hold more than " + std::to_string(kMaxListFrames) +
                    " frames after downsampling (kMaxListFrames): split the list");
  }
}

}  // namespace

LoadedClips LoadClips(const ClipList& list, const std::string& data_root, MissingClips policy) {
  LoadedClips out;
  std::map<std::string, std::shared_ptr<const mocap::Skeleton>> skeletons;
  long long frames = 0;
  for (const ClipSpec& spec : list.clips) {
    std::string asf, amc;
    if (!ClipFiles(spec, data_root, &asf, &amc)) {
      if (policy == MissingClips::kSkip) {
        out.missing.push_back(spec);
        continue;
      }
      MissingClip(list, spec, asf, amc);
    }
    auto& skeleton = skeletons[asf];
    if (!skeleton) skeleton = std::make_shared<const mocap::Skeleton>(mocap::LoadSkeleton(asf));
    LoadedClip clip;
    clip.spec = spec;
    clip.asf_path = asf;
    clip.amc_path = amc;
    clip.skeleton = skeleton;
    try {
      clip.motion = mocap::FrameRange(mocap::Downsample(mocap::LoadMotion(amc, *skeleton), list.downsample), spec.first,
                                      spec.last);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::kConfig) throw;
      throw Error(ErrorKind::kConfig, list.file + ": " + spec.json_path, e.what());
    }
    frames += clip.motion.num_frames();
    CheckListFrames(list, spec, frames);
    out.clips.push_back(std::move(clip));
  }
  return out;
}

std::vector<int> CountClipFrames(const ClipList& list, const std::string& data_root) {
  std::vector<int> counts;
  long long frames = 0;
  for (const ClipSpec& spec : list.clips) {
    std::string asf, amc;
    if (!ClipFiles(spec, data_root, &asf, &amc)) MissingClip(list, spec, asf, amc);
    // As LoadClips: every downsample-th frame (mocap::Downsample), then [first, last]
    // (mocap::FrameRange; a range that does not fit is the loading rank's error to report).
    const int all = (mocap::CountAmcFrames(amc) + list.downsample - 1) / list.downsample;
    const int end = spec.last < 0 ? all - 1 : std::min(spec.last, all - 1);
    const int count = std::max(0, end - spec.first + 1);
    frames += count;
    CheckListFrames(list, spec, frames);
    counts.push_back(count);
  }
  return counts;
}

}  // namespace mfgp::io
