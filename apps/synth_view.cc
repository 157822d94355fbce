// mfgp-synth view: BVH motions (with their generation reports) as one self-contained HTML page
// that plays them side by side in the browser (viz/viewer_page.h, docs/viewer.md).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <map>
#include <memory>

#include "cli_common.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "io/json_reader.h"
#include "synth_commands.h"
#include "viz/viewer_page.h"

namespace mfgp::apps {

namespace {

struct ViewOptions {
  std::vector<std::string> bvh, labels, reports;
  std::string output, title = "mfgp motions";
};

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

int View(const ViewOptions& o) {
  if (!o.labels.empty() && o.labels.size() != o.bvh.size()) {
    throw Error(ErrorKind::kUsage, "--labels",
                std::to_string(o.labels.size()) + " labels for " + std::to_string(o.bvh.size()) + " BVH files");
  }
  std::vector<viz::ViewerMotion> motions(o.bvh.size());
  std::map<std::string, std::size_t> by_stem;
  for (std::size_t i = 0; i < o.bvh.size(); ++i) {
    motions[i].source = o.bvh[i];
    motions[i].label = o.labels.empty() ? Stem(o.bvh[i]) : o.labels[i];
    motions[i].bvh = ReadFile(o.bvh[i]);
    by_stem.emplace(Stem(o.bvh[i]), i);
  }
  // A report belongs to the BVH of the same name (02-stride.json to 02-stride.bvh), as generate
  // writes them.
  for (const std::string& r : o.reports) {
    const auto it = by_stem.find(Stem(r));
    if (it == by_stem.end()) {
      throw Error(ErrorKind::kUsage, r, "no BVH named " + Stem(r) + ".bvh among the motions for this report");
    }
    viz::ViewerMotion& m = motions[it->second];
    if (!m.report.is_null()) throw Error(ErrorKind::kUsage, r, "a second report for " + m.source);
    m.report = io::ParseJson<nlohmann::ordered_json>(ReadFile(r), r, ErrorKind::kConfig);
    m.report_source = r;
  }
  viz::ViewerOptions options;
  options.title = o.title;
  const std::string page = viz::ViewerPage(motions, options);
  WriteFileAtomically(o.output, page);
  spdlog::info("wrote {} ({} motions, {} reports, {} bytes)", o.output, motions.size(), o.reports.size(), page.size());
  return kExitOk;
}

}  // namespace

Subcommand AddView(CLI::App* app) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* view = app->add_subcommand(
      "view", "BVH motions as one self-contained HTML page that plays them side by side (no network needed)");
  view->add_option("bvh", o->bvh, "BVH files, shown in this order")->required()->check(CLI::ExistingFile);
  view->add_option("-o,--output", o->output, "output .html (written atomically)")->required();
  view->add_option("--labels", o->labels, "one label per BVH, comma-separated (default: the file names)")
      ->delimiter(',');
  view->add_option("--title", o->title, "the page's title")->capture_default_str();
  view->add_option("--report", o->reports,
                   "reports of `generate --report` (JSON), each for the BVH of the same file name: marks its foot "
                   "contacts on the timeline and shows its figures")
      ->check(CLI::ExistingFile);
  return {view, [o] { return View(*o); }};
}

}  // namespace mfgp::apps
