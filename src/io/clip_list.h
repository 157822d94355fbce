// Clip lists: which clips a command works on, as JSON.
//
//   {"downsample": 4,
//    "description": "optional text",
//    "clips": [{"amc": "35/35_01.amc", "asf": "35/35.asf", "subject": "35", "gait": "walk",
//               "first": 0, "last": -1, "name": "35_01", "stands_in_for": "35_18",
//               "labels": {"session": "a"}}]}
//
// Required: downsample (integer >= 1), clips (non-empty), and per clip amc and asf (paths relative
// to the data root). Optional per clip: subject and gait (labels), labels (more string labels),
// first / last (frame range counted after downsampling, inclusive; last = -1 means to the end;
// defaults 0 and -1), name (shown in tables; default the AMC file's stem), stands_in_for (the clip
// this one substitutes, shown as "07_04 (07_05)"). Unknown keys are errors, named by JSON path.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::io {

// Bounds that keep memory in check whatever a list says: at most kMaxClips entries, and at most
// kMaxListFrames frames in all once loaded (after downsampling and frame ranges; 62 channels a
// frame, so about 0.5 GB of motion). Past either, Error(kConfig) naming the list.
inline constexpr std::size_t kMaxClips = 10000;
inline constexpr long long kMaxListFrames = 1000000;

struct ClipSpec {
  std::string json_path;  // e.g. "clips[2]", for messages
  std::string amc;
  std::string asf;
  std::string name;
  std::string stands_in_for;
  std::map<std::string, std::string> labels;  // subject, gait and any others
  int first = 0;
  int last = -1;

  // "07_04 (07_05)" for a substitute, else the name.
  std::string DisplayName() const;
  // The label's value, or "" when the clip has none.
  std::string Label(const std::string& key) const;
};

struct ClipList {
  std::string file;
  std::string description;
  int downsample = 1;
  std::vector<ClipSpec> clips;
};

// Error(kParse) for JSON syntax (with line and column), Error(kConfig) naming the JSON path for
// missing, mistyped or unknown keys.
ClipList ParseClipList(const std::string& text, const std::string& file_name);
ClipList LoadClipList(const std::string& path);

struct LoadedClip {
  ClipSpec spec;
  std::string amc_path;
  std::string asf_path;
  std::shared_ptr<const mocap::Skeleton> skeleton;
  mocap::Motion motion;  // downsampled, then cut to [first, last]
};

enum class MissingClips { kError, kSkip };

struct LoadedClips {
  std::vector<LoadedClip> clips;
  std::vector<ClipSpec> missing;  // listed clips whose AMC or ASF file is absent (kSkip only)
};

// Loads every clip of the list from `data_root`; skeletons are read once per ASF file. A clip
// whose file is absent is an Error(kConfig) naming it and its JSON path (kError), or is recorded
// in `missing` (kSkip). Malformed files are always errors.
LoadedClips LoadClips(const ClipList& list, const std::string& data_root, MissingClips policy);

// Each listed clip's frames after downsampling and its frame range, counted from the AMC files'
// frame-number lines without parsing them (mocap::CountAmcFrames): what LoadClips would load, for
// planning which process loads which clip. A missing file and a list past kMaxListFrames are the
// errors LoadClips gives; a frame range that does not fit counts the frames that do (loading
// reports it).
std::vector<int> CountClipFrames(const ClipList& list, const std::string& data_root);

}  // namespace mfgp::io
