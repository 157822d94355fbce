#include <catch2/catch.hpp>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "support/synthetic.h"
#include "support/test_paths.h"
#include "viz/contact_sheet.h"
#include "viz/latent_plot.h"
#include "viz/prediction_plot.h"
#include "viz/svg.h"
#include "viz/viewer_page.h"
#include "viz/viewer_script.h"

using namespace mfgp;

namespace {

// (No std::regex: GCC 12's <regex> trips -Wmaybe-uninitialized in the sanitizer build.)
constexpr const char* kHead = "stroke=\"#333333\" stroke-width=\"1.50\" fill=\"none\"/>";

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("SVG text: escaped, fixed precision, well-formed ends", "[viz]") {
  viz::Svg svg(100, 50);
  svg.Text(1, 2, "a < b & \"c\"");
  svg.Line(0, 0, 1.0 / 3, 2, {});
  const std::string s = svg.str();
  CHECK(s.find("a &lt; b &amp; &quot;c&quot;") != std::string::npos);
  CHECK(s.find("x2=\"0.33\"") != std::string::npos);
  CHECK(s.rfind("<svg", 200) != std::string::npos);
  CHECK(s.substr(s.size() - 7) == "</svg>\n");
}

TEST_CASE("contact sheet of a real clip: one figure per sample in the strip and the grid", "[cmu][viz]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion m = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  viz::ContactSheetOptions o;
  o.figures = 10;
  o.columns = 5;
  o.title = "02_01 <walk>";
  const std::string svg = viz::ContactSheet(s, m, o);
  CHECK(svg.find("02_01 &lt;walk&gt;") != std::string::npos);
  // Heads are the circles drawn in #333333; each sampled frame is drawn twice (strip and cell).
  CHECK(Count(svg, kHead) == 20);
  CHECK(Count(svg, "frame 0, 0.00 s") == 1);
  CHECK(Count(svg, "<rect") == 1 + 10);      // background + cells
  CHECK(viz::ContactSheet(s, m, o) == svg);  // deterministic
  o.figures = 0;
  CHECK_THROWS_WITH(viz::ContactSheet(s, m, o), Catch::Matchers::Contains("at least one figure and one column"));
}

TEST_CASE("latent plot names every clip and every learned style value", "[viz]") {
  for (const char* variant : {"cdm-style", "gpdm-style"}) {
    const model::Model m = testing::TrainedVariant(variant, 10, 4, 10);
    viz::LatentPlotOptions o;
    o.extra["gait"].emplace_back("sampled-1", Eigen::VectorXd::Ones(3));
    const std::string svg = viz::LatentPlot(m, o);
    for (const char* label : {">a<", ">b<", ">walk<", ">run<", ">stride<", ">sampled-1<"}) {
      INFO(variant << " " << label);
      CHECK(svg.find(label) != std::string::npos);
    }
    CHECK(Count(svg, "<polyline") == 4);  // one content track per clip
    CHECK(Count(svg, "clip3 (gait stride, subject b)") == 1);
  }
}

TEST_CASE("motion grid: one cell per pair, highlighted cells framed, sizes checked", "[cmu][viz]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion m =
      mocap::FrameRange(mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4), 0, 30);
  viz::MotionGridOptions o;
  o.row_labels = {"02", "35"};
  o.column_labels = {"walk", "run"};
  o.figures = 4;
  std::vector<viz::GridCell> cells = {
      {&s, &m, "a", false}, {&s, &m, "b", true}, {nullptr, nullptr, "empty", false}, {&s, &m, "d", false}};
  const std::string svg = viz::MotionGrid(cells, o);
  CHECK(Count(svg, "stroke=\"#ff7f0e\"") == 1);
  CHECK(Count(svg, kHead) == 3 * 4);
  CHECK(svg.find(">empty<") != std::string::npos);
  cells.pop_back();
  CHECK_THROWS_WITH(viz::MotionGrid(cells, o), Catch::Matchers::Contains("rows x columns cells"));
}

// The viewer page (viz/viewer_page.h). What the page does in a browser is tested in headless
// Chromium (tests/viewer); here, what is written into it.
TEST_CASE("Viewer page: motions as script-safe JSON, one script, no way out to the network", "[viz][viewer]") {
  const std::string bvh = ReadFile(testing::FixturePath("golden/tiny.bvh"));
  std::vector<viz::ViewerMotion> motions(2);
  motions[0] = {"walk </script><b>", "a.bvh", bvh, nullptr, ""};
  nlohmann::ordered_json report = {{"frames", 3}, {"checks", {{"skate", {{"mean_m_per_s", 0.5}}}}}};
  motions[1] = {"b", "b.bvh", bvh, report, "b.json"};
  viz::ViewerOptions options;
  options.title = "T <&> \"q\"";
  if (viz::ViewerScript().empty()) {
    // A build without three.js says so (the browser test fails in such a build too).
    CHECK_THROWS_WITH(viz::ViewerPage(motions, options), Catch::Contains("this build has no viewer"));
    return;
  }
  const std::string page = viz::ViewerPage(motions, options);
  CHECK(page.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(Count(page, "<title>T &lt;&amp;&gt; &quot;q&quot;</title>") == 1);
  CHECK(Count(page, "default-src 'none'") == 1);
  // Exactly the two script elements end: the label's "</script>" is written as \u003c/script>.
  CHECK(Count(page, "</script>") == 2);
  CHECK(Count(page, "\\u003c/script>\\u003cb>") == 1);
  CHECK(Count(page, "<script src") == 0);
  CHECK(Count(page, "https://") == 0);
  // The data reads back as the motions.
  const std::string open = "<script id=\"mfgp-data\" type=\"application/json\">";
  const std::size_t from = page.find(open) + open.size();
  const auto data = nlohmann::json::parse(page.substr(from, page.find("</script>", from) - from));
  REQUIRE(data["motions"].size() == 2);
  CHECK(data["motions"][0]["label"] == "walk </script><b>");
  CHECK(data["motions"][0]["bvh"] == bvh);
  CHECK(data["motions"][0]["frames"] == 3);
  CHECK(data["motions"][0]["frame_time"] == 0.00833333);
  CHECK(data["motions"][0]["report"].is_null());
  CHECK(data["motions"][1]["report"]["checks"]["skate"]["mean_m_per_s"] == 0.5);
  CHECK(data["title"] == "T <&> \"q\"");
}

TEST_CASE("Viewer page: a bad BVH or a report of another motion is refused", "[viz][viewer]") {
  const std::string bvh = ReadFile(testing::FixturePath("golden/tiny.bvh"));
  if (viz::ViewerScript().empty()) {
    WARN("SKIPPED: this build has no viewer (the test above checks that it refuses to write a page)");
    return;
  }
  std::vector<viz::ViewerMotion> motions(1);
  motions[0] = {"a", "a.bvh", bvh.substr(0, bvh.size() - 20), nullptr, ""};
  try {
    viz::ViewerPage(motions, {});
    FAIL("accepted");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kParse);
    CHECK_THAT(e.context(), Catch::StartsWith("a.bvh:"));
  }
  motions[0] = {"a", "a.bvh", bvh, nlohmann::ordered_json{{"frames", 240}}, "a.json"};
  try {
    viz::ViewerPage(motions, {});
    FAIL("accepted");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kConfig);
    CHECK(e.context() == "a.json: frames");
    CHECK_THAT(e.message(), Catch::Contains("240 frames, a.bvh has 3"));
  }
  CHECK_THROWS_WITH(viz::ViewerPage({}, {}), Catch::Contains("no motions"));
}

namespace {

// The points="x,y x,y ..." of the first element of `tag` after position `from` whose attributes
// contain `marker`, as (x, y) pairs.
std::vector<std::pair<double, double>> Points(const std::string& svg, const std::string& tag, const std::string& marker,
                                              std::size_t* from) {
  for (std::size_t at = svg.find("<" + tag + " ", *from); at != std::string::npos;
       at = svg.find("<" + tag + " ", at + 1)) {
    const std::size_t end = svg.find("/>", at);
    const std::string element = svg.substr(at, end - at);
    if (element.find(marker) == std::string::npos) continue;
    *from = end;
    const std::size_t q = element.find("points=\"") + 8;
    std::string list = element.substr(q, element.find('"', q) - q);
    std::vector<std::pair<double, double>> out;
    std::size_t pos = 0;
    while (pos < list.size()) {
      std::size_t next = list.find(' ', pos);
      if (next == std::string::npos) next = list.size();
      const std::string pair = list.substr(pos, next - pos);
      const std::size_t comma = pair.find(',');
      out.emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
      pos = next + 1;
    }
    return out;
  }
  return {};
}

}  // namespace

TEST_CASE("prediction plot: one panel per feature, the band contains its mean at every frame", "[viz]") {
  viz::PredictionPlotData d;
  d.title = "m, c: 5 given, 7 predicted";
  d.feature_names = {"lfemur.x", "rtibia.rx"};
  d.given = Eigen::MatrixXd::Random(5, 2);
  d.truth = Eigen::MatrixXd::Random(7, 2);
  d.mean = Eigen::MatrixXd::Random(7, 2);
  d.sd = Eigen::MatrixXd::Random(7, 2).cwiseAbs() * 0.3;
  d.sd(3, 1) = 0.0;  // a zero-width band still holds the mean
  const std::string svg = viz::PredictionPlot(d);
  CHECK(Count(svg, "<polygon ") == 2);
  CHECK(svg.find("lfemur.x") != std::string::npos);
  CHECK(svg.find("rtibia.rx") != std::string::npos);
  std::size_t from = 0;
  for (int panel = 0; panel < 2; ++panel) {
    INFO("panel " << panel);
    const auto band = Points(svg, "polygon", "fill=\"#9ecae1\"", &from);
    const auto mean = Points(svg, "polyline", "stroke=\"#d62728\"", &from);
    REQUIRE(band.size() == 14);  // upper edge forward, lower edge back
    REQUIRE(mean.size() == 7);
    for (std::size_t t = 0; t < 7; ++t) {
      const auto& upper = band[t];
      const auto& lower = band[13 - t];
      CHECK(upper.first == Approx(mean[t].first));
      CHECK(lower.first == Approx(mean[t].first));
      // y grows downwards: upper edge above (smaller y), lower below, to the SVG's 0.01 px.
      CHECK(upper.second <= mean[t].second + 0.011);
      CHECK(lower.second >= mean[t].second - 0.011);
    }
  }
  viz::PredictionPlotData bad = d;
  bad.sd.resize(6, 2);
  CHECK_THROWS_AS(viz::PredictionPlot(bad), Error);
  // The default features: the columns of largest variance among the first `among`.
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(4, 5);
  v.col(1) << 0, 1, 0, 1;
  v.col(3) << 0, 5, 0, 5;
  v.col(4) << 0, 9, 0, 9;  // not among the first 4
  CHECK(viz::LargestVarianceColumns(v, 4, 2) == std::vector<int>{3, 1});
}
