// The paper's Figure 2 as a plan (synth/grid.h).
#include <catch2/catch.hpp>

#include "core/error.h"
#include "support/synth_fixtures.h"
#include "synth/grid.h"

using namespace mfgp;
using namespace mfgp::synth;

TEST_CASE("grid plan: every learned subject x gait pair, marked when a training clip has it", "[synthesis][grid]") {
  const model::Model m = mfgp::testing::SynthesisModel("cdm-style", 6);
  const GridPlan plan = PlanGrid(m, 0);
  // SyntheticData: subjects a, b; gaits walk, run, stride; clips (a walk), (a run), (b walk), (b stride).
  REQUIRE(plan.subjects == std::vector<std::string>{"a", "b"});
  REQUIRE(plan.gaits == std::vector<std::string>{"walk", "run", "stride"});
  REQUIRE(plan.pairs.size() == 6);
  int in_training = 0;
  for (const GridPair& p : plan.pairs) {
    in_training += p.in_training;
    CHECK(p.request.styles.at("subject").value == p.subject);
    CHECK(p.request.styles.at("gait").value == p.gait);
    CHECK(p.request.frames >= 2);
    CHECK(p.request.frames <= 400);
  }
  CHECK(in_training == 4);
  CHECK_FALSE(plan.pairs[2].in_training);  // (a, stride)
  CHECK_FALSE(plan.pairs[4].in_training);  // (b, run)
  // A fixed length for every pair; a GPDM has no step model and takes it too.
  for (const GridPair& p : PlanGrid(m, 50).pairs) CHECK(p.request.frames == 50);
  const model::Model gpdm = mfgp::testing::SynthesisModel("gpdm", 6);
  CHECK_THROWS_AS(PlanGrid(gpdm, 0), Error);  // no style factors named subject and gait
  const std::string label = GridLabel(plan.pairs[2], 36, 1.0 / 30.0);
  CHECK_THAT(label, Catch::Contains("a stride"));
  CHECK_THAT(label, Catch::Contains("not in training"));
  CHECK_THAT(label, Catch::Contains("36 frames"));
}
