// A motion generated end to end (synth/generate.h) and its report (synth/report.h), on a GPDM of a
// real walk: decoding, the root from the learned contacts, the foot lock, the checks, the Markdown
// and JSON reports and their reading back.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "core/error.h"
#include "mocap/amc.h"
#include "support/synth_fixtures.h"
#include "support/test_paths.h"
#include "synth/generate.h"
#include "synth/report.h"

using namespace mfgp;
using namespace mfgp::synth;
using mfgp::testing::RealWalkModel;

TEST_CASE("generate: a GPDM run decoded, its root from the learned contacts, locked, checked and reported",
          "[synthesis][generate][cmu]") {
  const mocap::Skeleton s = mocap::LoadSkeleton(testing::CmuRoot() + "/02/02.asf");
  const mocap::Motion walk = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/02/02_01.amc", s), 4);
  const model::Model m = RealWalkModel(s, walk);
  SynthesisRequest request;
  request.frames = 60;
  const Synthesis synthesis = Synthesise(m, request);
  const GeneratedMotion g = GenerateMotion(m, s, synthesis);
  REQUIRE(g.motion.num_frames() == 60);
  CHECK(g.motion.values.allFinite());
  CHECK(g.report.finite);
  CHECK(g.report.bone_length_error < 1e-9);
  // The defaults: root from the learned contacts, then the foot lock, both recorded.
  CHECK(g.root_from_feet);
  CHECK(g.foot_locked);
  REQUIRE(g.contacts.down[0].size() == 60);
  REQUIRE(g.contacts.down[1].size() == 60);
  CHECK(g.footing.pinned_pairs > 0);
  // A GPDM's dtheta is not constant: no expected frequency.
  CHECK(std::isnan(g.expected_frequency_hz));
  // Off switches: the model's root velocity as decoded, no lock.
  GenerationOptions off;
  off.root_from_feet = false;
  off.foot_lock = false;
  const GeneratedMotion raw = GenerateMotion(m, s, synthesis, off);
  CHECK_FALSE(raw.root_from_feet);
  CHECK_FALSE(raw.foot_locked);
  CHECK(raw.report.distance == Approx(raw.model_root.distance));
  CHECK((raw.motion.values - g.motion.values).cwiseAbs().maxCoeff() > 1e-6);

  // The reference figures of the real clip, and the report beside them.
  const ReferenceFigures ref = MeasureReference("gait walk", {{"02_01", &s, &walk}});
  CHECK(ref.clips == std::vector<std::string>{"02_01"});
  CHECK(ref.frequency_hz > 0.7);
  CHECK(ref.frequency_hz < 1.3);
  CHECK(ref.speed > 0.5);
  const std::string markdown = FormatGenerationReport(m, g, {ref});
  CHECK_THAT(markdown, Catch::Contains("gait walk"));
  CHECK_THAT(markdown, Catch::Contains("60"));
  const nlohmann::ordered_json json = GenerationReportJson(m, g, {ref});
  CHECK(json.at("frames") == 60);
  CHECK(json.at("start_clip") == "02_01");
  CHECK(json.at("references").size() == 1);
  CHECK(json.contains("checks"));

  // Reading the styles back: a GPDM has none; a file that is not a report is a parse error.
  const std::string dir = testing::TempDir("generate-report");
  const std::string path = dir + "/report.json";
  std::ofstream(path) << json.dump(1);
  CHECK(ReadReportStyles(path, m).empty());
  std::ofstream(dir + "/bad.json") << "{\"frames\": ";
  CHECK_THROWS_AS(ReadReportStyles(dir + "/bad.json", m), Error);
  // The default skeleton: the recorded ASF of the model's clips (none recorded here).
  CHECK_THROWS_AS(DefaultSkeletonAsf(m, "02"), Error);
}

TEST_CASE("the stride bound: the real range widened, how far a motion lies outside it, redraw seeds",
          "[synthesis][generate]") {
  ReferenceFigures ref;
  ref.stride_min = 1.44;
  ref.stride_max = 1.58;
  const auto [lo, hi] = StrideRange(ref, 0.15);
  CHECK(lo == Approx(1.44 / 1.15));
  CHECK(hi == Approx(1.58 * 1.15));
  GeneratedMotion g;
  g.report.frequency_hz = 1.0;  // stride = speed / frequency
  g.report.speed = 1.5;
  CHECK(StrideOutside(g, ref, 0.15) == 0.0);
  g.report.speed = 2.0;
  CHECK(StrideOutside(g, ref, 0.15) == Approx((2.0 - hi) / hi));
  g.report.speed = 1.0;
  CHECK(StrideOutside(g, ref, 0.15) == Approx((lo - 1.0) / lo));
  CHECK(StrideOutside(g, ref, 1.0) == 0.0);                          // inside a wider bound
  g.report.frequency_hz = std::numeric_limits<double>::quiet_NaN();  // no cycle: never inside
  CHECK(std::isinf(StrideOutside(g, ref, 0.15)));
  ReferenceFigures none;  // no reference range: nothing to bound
  none.stride_min = none.stride_max = std::numeric_limits<double>::quiet_NaN();
  CHECK(StrideOutside(g, none, 0.15) == 0.0);
  // Redraw seeds differ from the first draws of the seeds around, and from each other.
  std::set<unsigned> seeds;
  for (unsigned s = 1; s <= 100; ++s) seeds.insert(s);
  for (unsigned s = 1; s <= 100; ++s)
    for (int k = 1; k <= 20; ++k) seeds.insert(RedrawSeed(s, k));
  CHECK(seeds.size() == 100 + 100 * 20);
  CHECK(RedrawSeed(7, 3) == RedrawSeed(7, 3));
}
