// A motion generated end to end (synth/generate.h) and its report (synth/report.h), on a GPDM of a
// real walk: decoding, the root from the learned contacts, the foot lock, the checks, the Markdown
// and JSON reports and their reading back.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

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
