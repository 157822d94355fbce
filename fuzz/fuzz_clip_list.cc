// Fuzz target: clip-list JSON through ParseClipList (the path of LoadClipList). A list whose files
// are all fixtures of data-fixtures/ (plain names such as "biped.amc") is then loaded and turned
// into training data as mfgp-train does (LoadTrainingSet: frame ranges, downsampling, features,
// labels); other paths are not opened, so the target never reads outside the fixtures.
#include "fuzz_common.h"
#include "io/clip_list.h"
#include "io/training_set.h"

namespace {
bool FixtureName(const std::string& name) {
  return name == "tiny.asf" || name == "tiny.amc" || name == "biped.asf" || name == "biped.amc";
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mfgp;
  const std::string text = fuzz::Text(data, size);
  fuzz::ExpectNamedErrors(
      "list.json",
      [&] {
        const io::ClipList list = io::ParseClipList(text, "list.json");
        for (const io::ClipSpec& c : list.clips) {
          if (!FixtureName(c.asf) || !FixtureName(c.amc)) return;
        }
        io::LoadTrainingSet(list, MFGP_FIXTURE_DIR, 0.05);
      },
      MFGP_FIXTURE_DIR);
  return 0;
}
