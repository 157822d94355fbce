#include "io/csv.h"

#include <cstdio>

#include "core/error.h"

namespace mfgp::io {

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string FormatFeatureCsv(const std::vector<std::string>& names, const std::vector<FeatureBlock>& blocks) {
  std::string out = "clip,frame,source_frame";
  for (const std::string& n : names) out += "," + CsvField(n);
  out += '\n';
  char buf[40];
  for (const FeatureBlock& b : blocks) {
    if (b.values.cols() != static_cast<Eigen::Index>(names.size()) ||
        b.frames.size() != static_cast<std::size_t>(b.values.rows()) || b.source_frames.size() != b.frames.size()) {
      throw Error(ErrorKind::kUsage, b.clip, "feature block shape does not match its header");
    }
    const std::string clip = CsvField(b.clip);
    for (Eigen::Index r = 0; r < b.values.rows(); ++r) {
      out += clip + "," + std::to_string(b.frames[r]) + "," + std::to_string(b.source_frames[r]);
      for (Eigen::Index c = 0; c < b.values.cols(); ++c) {
        std::snprintf(buf, sizeof buf, ",%.9g", b.values(r, c));
        out += buf;
      }
      out += '\n';
    }
  }
  return out;
}

}  // namespace mfgp::io
