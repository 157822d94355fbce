// Walking or running from the motion itself (analysis/gait_mode.h).
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <string>

#include "analysis/gait_mode.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "support/test_paths.h"

using namespace mfgp;
using namespace mfgp::analysis;

TEST_CASE("gait mode: every CMU walk walks and every run runs, by the vault correlation's sign",
          "[analysis][gait][cmu]") {
  // Every clip of the manifest that CMU describes as a walk or a run (its own words), at 30 Hz.
  std::map<std::string, mocap::Skeleton> skeletons;
  int walks = 0, runs = 0;
  double weakest_walk = -1.0, weakest_run = 1.0;
  for (const testing::ManifestEntry& e : testing::ReadManifest()) {
    if (e.trial.empty()) continue;
    const bool run = e.description.find("run") != std::string::npos;
    const bool walk = e.description.find("walk") != std::string::npos;
    if (run == walk) continue;
    if (!skeletons.count(e.subject))
      skeletons.emplace(e.subject,
                        mocap::LoadSkeleton(testing::CmuRoot() + "/" + e.subject + "/" + e.subject + ".asf"));
    const mocap::Skeleton& s = skeletons.at(e.subject);
    const mocap::Motion m = mocap::Downsample(mocap::LoadMotion(testing::CmuRoot() + "/" + e.file, s), 4);
    const double r = VaultCorrelation(s, m);
    INFO(e.trial << " (" << e.description << "): vault correlation " << r);
    CHECK(ClassifyGait(s, m) == (run ? GaitMode::kRun : GaitMode::kWalk));
    if (run) {
      ++runs;
      weakest_run = std::min(weakest_run, r);
    } else {
      ++walks;
      weakest_walk = std::max(weakest_walk, r);
    }
  }
  INFO("walks " << walks << " (largest correlation " << weakest_walk << "), runs " << runs << " (smallest "
                << weakest_run << ")");
  CHECK(walks >= 40);
  CHECK(runs >= 10);
}

TEST_CASE("gait mode: a skeleton without the ankles or a too short motion is a usage error", "[analysis][gait]") {
  mocap::Skeleton s;
  mocap::Motion m;
  CHECK_THROWS_AS(VaultCorrelation(s, m), Error);
}
