// The motion viewer page of `mfgp-synth view` (docs/viewer.md): one self-contained HTML file that
// plays several BVH motions side by side with three.js, from file:// and with no network.
//
// The page holds the viewer's script (viz/viewer_script.h, three.js bundled in at build time) and
// the motions as JSON in <script id="mfgp-data" type="application/json">:
//   {"title": ..., "motions": [{"label", "source", "frames", "frame_time", "bvh", "report"}]}
// A Content-Security-Policy of default-src 'none' forbids every fetch.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mfgp::viz {

struct ViewerMotion {
  std::string label;
  std::string source;  // the BVH's path, named in errors and shown on the page
  std::string bvh;     // the BVH text
  // A report of `mfgp-synth generate --report` for this motion (null: none). Its "frames" must
  // equal the BVH's; its checks.skate.contact_at frames are marked on the timeline.
  nlohmann::ordered_json report;
  std::string report_source;  // the report's path, for errors
};

struct ViewerOptions {
  std::string title = "mfgp motions";
};

// Checks every BVH with the strict reader (mocap/bvh_reader.h: Error(kParse) naming file, line and
// token) and every report against its BVH (Error(kConfig)) before anything is built; Error(kUsage)
// when there are no motions or this build has no viewer script.
std::string ViewerPage(const std::vector<ViewerMotion>& motions, const ViewerOptions& options);

// JSON as text that is safe inside a <script> element: every '<' written as \u003c.
std::string ScriptSafeJson(const nlohmann::ordered_json& value);

}  // namespace mfgp::viz
