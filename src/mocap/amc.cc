#include "mocap/amc.h"

#include <cmath>
#include <cstdio>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text.h"
#include "mocap/rotation.h"

namespace mfgp::mocap {

Motion ParseAmc(const std::string& text, const std::string& file, const Skeleton& skeleton) {
  auto fail = [&](int line, std::string_view token, const std::string& message) -> void {
    throw Error(ErrorKind::kParse, FileLineToken(file, line, std::string(token)), message);
  };
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw Error(ErrorKind::kParse, FileLine(file, 1), "empty AMC file");
  }
  if (LooksBinary(text)) {
    throw Error(ErrorKind::kParse, FileLine(file, 1), "not an AMC text file (binary data)");
  }
  std::unordered_map<std::string_view, int> bone_index;
  for (int b = 0; b < skeleton.num_bones(); ++b) bone_index[skeleton.bone(b).name] = b;
  const int channels = skeleton.num_channels();
  int bones_with_dofs = 0;
  for (const Bone& b : skeleton.bones()) bones_with_dofs += b.dofs.empty() ? 0 : 1;

  bool degrees = skeleton.file_angles_in_degrees();
  std::vector<double> data;
  data.reserve(static_cast<std::size_t>(channels) * 512);
  std::vector<int> seen_line(skeleton.num_bones(), 0);
  int seen_count = 0;
  long first_frame = 0;
  long frame = 0;
  int frame_line = 0;
  bool in_frames = false;

  auto finish_frame = [&](int line) {
    if (!in_frames) return;
    if (seen_count != bones_with_dofs) {
      for (int b = 0; b < skeleton.num_bones(); ++b) {
        if (!skeleton.bone(b).dofs.empty() && seen_line[b] == 0) {
          throw Error(ErrorKind::kParse, FileLine(file, line),
                      "frame " + std::to_string(frame) + " (line " + std::to_string(frame_line) + ") lacks bone '" +
                          skeleton.bone(b).name + "'");
        }
      }
    }
  };

  LineCursor cursor(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  while (cursor.Next(&line)) {
    const int ln = cursor.line_number();
    Tokenize(line, &tokens);
    if (tokens.empty()) continue;
    const std::string_view first = tokens[0];
    if (first[0] == '#') continue;
    if (first[0] == ':') {
      if (in_frames) fail(ln, first, "header keyword after the first frame");
      const std::string key = ToLower(first);
      if (key == ":degrees") {
        degrees = true;
      } else if (key == ":radians") {
        degrees = false;
      } else if (key != ":fully-specified") {
        fail(ln, first, "unknown AMC header keyword");
      }
      continue;
    }
    long number;
    if (tokens.size() == 1 && ParseInt(first, &number)) {
      finish_frame(ln);
      if (in_frames && number != frame + 1) {
        fail(ln, first, "frame numbers must be consecutive: expected " + std::to_string(frame + 1));
      }
      if (!in_frames) first_frame = number;
      in_frames = true;
      frame = number;
      frame_line = ln;
      std::fill(seen_line.begin(), seen_line.end(), 0);
      seen_count = 0;
      data.resize(data.size() + static_cast<std::size_t>(channels), 0.0);
      continue;
    }
    if (!in_frames) fail(ln, first, "expected a frame number before bone values");
    const auto it = bone_index.find(first);
    if (it == bone_index.end()) fail(ln, first, "unknown bone (not in the skeleton)");
    const int b = it->second;
    const Bone& bone = skeleton.bone(b);
    if (seen_line[b] != 0) {
      fail(ln, first,
           "bone appears twice in frame " + std::to_string(frame) + " (first on line " + std::to_string(seen_line[b]) +
               ")");
    }
    const std::size_t expected = bone.dofs.size();
    if (tokens.size() - 1 != expected) {
      fail(ln, tokens.size() - 1 > expected ? tokens[expected + 1] : tokens.back(),
           "bone '" + bone.name + "' needs " + std::to_string(expected) + " value(s), found " +
               std::to_string(tokens.size() - 1));
    }
    double* row = data.data() + data.size() - static_cast<std::size_t>(channels);
    for (std::size_t k = 0; k < expected; ++k) {
      double v;
      if (!ParseDouble(tokens[k + 1], &v)) fail(ln, tokens[k + 1], "not a number");
      if (!std::isfinite(v)) fail(ln, tokens[k + 1], "non-finite value (NaN or inf)");
      if (degrees && IsRotation(bone.dofs[k])) v = DegToRad(v);
      row[bone.first_channel + static_cast<int>(k)] = v;
    }
    seen_line[b] = ln;
    ++seen_count;
  }
  if (!in_frames) throw Error(ErrorKind::kParse, FileLine(file, cursor.line_number()), "no frames in AMC file");
  finish_frame(cursor.line_number());

  Motion motion;
  motion.source = file;
  motion.first_frame_number = first_frame;
  motion.values = Eigen::Map<const FrameMatrix>(data.data(), frame - first_frame + 1, channels);
  return motion;
}

Motion LoadMotion(const std::string& path, const Skeleton& skeleton) {
  return ParseAmc(ReadFile(path), path, skeleton);
}

int CountAmcFrames(const std::string& path) {
  const std::string text = ReadFile(path);
  LineCursor cursor(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  int frames = 0;
  long number = 0;
  while (cursor.Next(&line)) {
    Tokenize(line, &tokens);
    if (tokens.size() == 1 && ParseInt(tokens[0], &number)) ++frames;  // as ParseAmc's frame lines
  }
  return frames;
}

std::string FormatAmc(const Skeleton& skeleton, const Motion& motion) {
  if (motion.values.cols() != skeleton.num_channels()) {
    throw Error(ErrorKind::kUsage, motion.source,
                "motion has " + std::to_string(motion.values.cols()) + " channels, skeleton has " +
                    std::to_string(skeleton.num_channels()));
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(motion.num_frames()) * 1200 + 100);
  out += "# written by mfgp\n:FULLY-SPECIFIED\n:DEGREES\n";
  char buf[64];
  for (int f = 0; f < motion.num_frames(); ++f) {
    out += std::to_string(motion.first_frame_number + f);
    out += '\n';
    for (const Bone& bone : skeleton.bones()) {
      if (bone.dofs.empty()) continue;
      out += bone.name;
      for (std::size_t k = 0; k < bone.dofs.size(); ++k) {
        double v = motion.values(f, bone.first_channel + static_cast<int>(k));
        if (IsRotation(bone.dofs[k])) v = RadToDeg(v);
        std::snprintf(buf, sizeof buf, " %.10g", v);
        out += buf;
      }
      out += '\n';
    }
  }
  return out;
}

void WriteAmc(const std::string& path, const Skeleton& skeleton, const Motion& motion) {
  WriteFileAtomically(path, FormatAmc(skeleton, motion));
}

}  // namespace mfgp::mocap
