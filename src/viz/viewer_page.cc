#include "viz/viewer_page.h"

#include "core/error.h"
#include "mocap/bvh_reader.h"
#include "viz/svg.h"
#include "viz/viewer_script.h"

namespace mfgp::viz {

std::string ScriptSafeJson(const nlohmann::ordered_json& value) {
  // Replace invalid UTF-8 rather than throw: labels and paths come from the user.
  const std::string text = value.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + text.size() / 64);
  for (char c : text) {
    if (c == '<') {
      out += "\\u003c";  // only inside strings: JSON has no '<' elsewhere
    } else {
      out += c;
    }
  }
  return out;
}

std::string ViewerPage(const std::vector<ViewerMotion>& motions, const ViewerOptions& options) {
  const std::string_view script = ViewerScript();
  if (script.empty()) {
    throw Error(ErrorKind::kUsage, "mfgp-synth view",
                "this build has no viewer: three.js or esbuild was missing when mfgp was configured "
                "(scripts/setup.sh --with-node build, then build again)");
  }
  if (motions.empty()) throw Error(ErrorKind::kUsage, "mfgp-synth view", "no motions to show");
  nlohmann::ordered_json data;
  data["title"] = options.title;
  data["motions"] = nlohmann::ordered_json::array();
  for (const ViewerMotion& m : motions) {
    const mocap::BvhFile bvh = mocap::ParseBvh(m.bvh, m.source);
    if (!m.report.is_null()) {
      const auto frames = m.report.find("frames");
      if (!m.report.is_object() || frames == m.report.end() || !frames->is_number_integer()) {
        throw Error(ErrorKind::kConfig, m.report_source + ": frames",
                    "not a report of mfgp-synth generate (no frames)");
      }
      if (frames->get<long>() != bvh.frames) {
        throw Error(ErrorKind::kConfig, m.report_source + ": frames",
                    "the report is of " + std::to_string(frames->get<long>()) + " frames, " + m.source + " has " +
                        std::to_string(bvh.frames));
      }
    }
    data["motions"].push_back({{"label", m.label},
                               {"source", m.source},
                               {"frames", bvh.frames},
                               {"frame_time", bvh.frame_time},
                               {"bvh", m.bvh},
                               {"report", m.report}});
  }
  std::string page;
  page.reserve(script.size() + 4096);
  page +=
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
      "style-src 'unsafe-inline'; img-src data: blob:\">\n"
      "<meta name=\"generator\" content=\"mfgp-synth view\">\n<title>";
  page += EscapeXml(options.title);
  page += "</title>\n</head>\n<body>\n<script id=\"mfgp-data\" type=\"application/json\">";
  page += ScriptSafeJson(data);
  page += "</script>\n<script>\n";
  page += script;
  page += "\n</script>\n</body>\n</html>\n";
  return page;
}

}  // namespace mfgp::viz
