#include <catch2/catch.hpp>

#include "core/error.h"
#include "io/clip_list.h"
#include "io/data_root.h"
#include "support/test_paths.h"

using namespace mfgp;
using namespace mfgp::io;
using mfgp::testing::CmuRoot;
using mfgp::testing::FixturePath;

namespace {
std::string ConfigPath(const std::string& name) { return std::string(MFGP_SOURCE_DIR) + "/configs/" + name; }
void ExpectConfigError(const std::string& text, const std::string& context, const std::string& message) {
  try {
    ParseClipList(text, "list.json");
    FAIL("no error for " << text);
  } catch (const Error& e) {
    CHECK(e.context() == context);
    CHECK_THAT(e.message(), Catch::Matchers::Contains(message));
  }
}
}  // namespace

TEST_CASE("the paper's clip lists parse and load from the CMU folder", "[cliplist][cmu]") {
  const ClipList train = LoadClipList(ConfigPath("paper-train.json"));
  CHECK(train.downsample == 4);
  REQUIRE(train.clips.size() == 6);
  CHECK(train.clips[3].DisplayName() == "35_18 (35_17)");
  CHECK(train.clips[5].Label("gait") == "stride");
  const LoadedClips loaded = LoadClips(train, CmuRoot(), MissingClips::kError);
  long frames = 0;
  for (const LoadedClip& c : loaded.clips) frames += c.motion.num_frames() - 1;
  CHECK(frames == 314);  // the paper's training-set size, as feature rows
  const ClipList test = LoadClipList(ConfigPath("paper-test.json"));
  const LoadedClips t = LoadClips(test, CmuRoot(), MissingClips::kSkip);
  CHECK(t.clips.size() == 8);
  REQUIRE(t.missing.size() == 1);
  CHECK(t.missing[0].name == "07_12");
  // Training refuses a list with a missing clip, naming it.
  try {
    LoadClips(test, CmuRoot(), MissingClips::kError);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kConfig);
    CHECK_THAT(e.context(), Catch::Matchers::EndsWith("clips[5]"));
    CHECK_THAT(e.message(), Catch::Matchers::Contains("07_12"));
  }
}

TEST_CASE("clip list errors name the JSON path", "[cliplist][bad]") {
  ExpectConfigError(R"({"clips": [{"amc": "a", "asf": "b"}]})", "list.json: downsample", "missing key");
  ExpectConfigError(R"({"downsample": 4, "clips": [{"amc": "a"}]})", "list.json: clips[0].asf", "missing key");
  ExpectConfigError(R"({"downsample": 4, "clips": [{"amc": "a", "asf": "b", "gaitt": "x"}]})",
                    "list.json: clips[0].gaitt", "unknown key");
  ExpectConfigError(R"({"downsample": "4", "clips": []})", "list.json: downsample", "expected an integer");
  ExpectConfigError(R"({"downsample": 0, "clips": [{"amc": "a", "asf": "b"}]})", "list.json: downsample", ">= 1");
  ExpectConfigError(R"({"downsample": 4, "clips": []})", "list.json: clips", "no clips");
  ExpectConfigError(R"({"downsample": 4, "clips": [{"amc": "a", "asf": "b", "first": 5, "last": 2}]})",
                    "list.json: clips[0].last", "before `first`");
  ExpectConfigError(R"({"downsample": 4, "clips": [{"amc": "a", "asf": "b", "labels": {"x": 3}}]})",
                    "list.json: clips[0].labels.x", "expected a string");
  ExpectConfigError(
      R"({"downsample": 4, "clips": [{"amc": "a", "asf": "b", "subject": "02", "labels": {"subject": "03"}}]})",
      "list.json: clips[0].labels.subject", "label given twice");
  // A list longer than kMaxClips is refused before any clip is read.
  std::string many = R"({"downsample": 1, "clips": [)";
  for (std::size_t i = 0; i <= kMaxClips; ++i) many += std::string(i ? "," : "") + R"({"amc": "a", "asf": "b"})";
  ExpectConfigError(many + "]}", "list.json: clips", "at most 10000 clips");
  try {
    ParseClipList("{\"downsample\": 4,\n \"clips\": [", "broken.json");
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kParse);
    CHECK_THAT(e.message(), Catch::Matchers::Contains("line 2"));
  }
}

TEST_CASE("bad clip list fixtures", "[cliplist][bad]") {
  const std::string root = FixturePath("");
  CHECK_THROWS_WITH(LoadClipList(FixturePath("bad/cliplist_missing_key.json")),
                    Catch::Matchers::Contains("clips[0].asf: missing key"));
  CHECK_THROWS_WITH(LoadClipList(FixturePath("bad/cliplist_unknown_key.json")),
                    Catch::Matchers::Contains("clips[0].gaitt: unknown key"));
  CHECK_THROWS_WITH(LoadClipList(FixturePath("bad/cliplist_bad_type.json")),
                    Catch::Matchers::Contains("downsample: expected an integer"));
  CHECK_THROWS_WITH(LoadClipList(FixturePath("bad/cliplist_bad_json.json")), Catch::Matchers::Contains("invalid JSON"));
  const ClipList list = LoadClipList(FixturePath("bad/cliplist_missing_file.json"));
  CHECK_THROWS_WITH(LoadClips(list, root, MissingClips::kError),
                    Catch::Matchers::Contains("clips[1]") && Catch::Matchers::Contains("no_such_clip.amc"));
  const LoadedClips skipped = LoadClips(list, root, MissingClips::kSkip);
  CHECK(skipped.clips.size() == 1);
  CHECK(skipped.missing.size() == 1);
}

TEST_CASE("frame ranges count frames after downsampling", "[cliplist][cmu]") {
  const ClipList list = ParseClipList(
      R"({"downsample": 4, "clips": [{"amc": "02/02_02.amc", "asf": "02/02.asf", "first": 2, "last": 5}]})",
      "inline.json");
  const LoadedClips loaded = LoadClips(list, CmuRoot(), MissingClips::kError);
  REQUIRE(loaded.clips.size() == 1);
  const auto& m = loaded.clips[0].motion;
  CHECK(m.num_frames() == 4);
  CHECK(m.SourceFrame(0) == 9);  // AMC frames 1, 5, 9, ...: row 2 is frame 9
  const ClipList too_long = ParseClipList(
      R"({"downsample": 4, "clips": [{"amc": "02/02_02.amc", "asf": "02/02.asf", "last": 500}]})", "x.json");
  CHECK_THROWS_WITH(LoadClips(too_long, CmuRoot(), MissingClips::kError),
                    Catch::Matchers::Contains("clips[0]") && Catch::Matchers::Contains("does not fit"));
}

TEST_CASE("frames counted from the AMC frame lines are the frames LoadClips loads", "[cliplist][cmu]") {
  for (const char* name : {"paper-train.json", "unseen-validation.json", "unseen-test.json"}) {
    ClipList list = LoadClipList(ConfigPath(name));
    for (int downsample : {1, 3, list.downsample}) {
      list.downsample = downsample;
      const std::vector<int> counts = CountClipFrames(list, CmuRoot());
      const LoadedClips loaded = LoadClips(list, CmuRoot(), MissingClips::kError);
      REQUIRE(counts.size() == loaded.clips.size());
      for (std::size_t k = 0; k < counts.size(); ++k) {
        INFO(name << " clip " << k << " downsample " << downsample);
        CHECK(counts[k] == loaded.clips[k].motion.num_frames());
      }
    }
  }
  // A frame range whose end is past the clip counts the frames that are there (loading refuses it).
  const ClipList too_long = ParseClipList(
      R"({"downsample": 4, "clips": [{"amc": "02/02_02.amc", "asf": "02/02.asf", "first": 20, "last": 500}]})",
      "x.json");
  CHECK(
      CountClipFrames(too_long, CmuRoot())[0] ==
      LoadClips(ParseClipList(R"({"downsample": 4, "clips": [{"amc": "02/02_02.amc", "asf": "02/02.asf"}]})", "y.json"),
                CmuRoot(), MissingClips::kError)
              .clips[0]
              .motion.num_frames() -
          20);
  // A missing clip is LoadClips' error: the list's JSON path and the clip.
  try {
    CountClipFrames(LoadClipList(ConfigPath("paper-test.json")), CmuRoot());
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kConfig);
    CHECK_THAT(e.context(), Catch::Matchers::EndsWith("clips[5]"));
    CHECK_THAT(e.message(), Catch::Matchers::Contains("07_12"));
  }
}

TEST_CASE("data root: --data, then $MFGP_DATA, then the default, else one clear error", "[dataroot]") {
  const std::string fixtures = FixturePath("");
  CHECK(ResolveDataRoot(fixtures, "/nonexistent").origin == "--data");
  CHECK(ResolveDataRoot("", fixtures.c_str()).origin == "$MFGP_DATA");
  try {
    ResolveDataRoot("/no/such/folder", nullptr);
    FAIL("no error");
  } catch (const Error& e) {
    const std::string m = e.message();
    CHECK_THAT(m, Catch::Matchers::Contains("--data") && Catch::Matchers::Contains("$MFGP_DATA") &&
                      Catch::Matchers::Contains(DefaultDataRoot()) && Catch::Matchers::Contains("mocap.cs.cmu.edu") &&
                      Catch::Matchers::Contains("SS/SS_TT.amc"));
  }
}

// Checks nothing, on purpose: hidden ([.]), run only by the ctest test unit/empty-test-fails, which
// expects the run to fail (support/catch_main.cc fails a test case that makes no assertion).
TEST_CASE("a test case that checks nothing", "[.empty]") {}
