// Fuzz target: model-configuration JSON through ParseConfig (the path of LoadConfig, with every
// value range-checked), then the configuration written back as mfgp-train --dump-config does and
// parsed again: the same configuration must come out.
#include "fuzz_common.h"
#include "io/config_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mfgp;
  const std::string text = fuzz::Text(data, size);
  fuzz::ExpectNamedErrors("config.json", [&] {
    const io::ConfigFile c = io::ParseConfig(text, "config.json");
    nlohmann::ordered_json j = io::ModelConfigToJson(c.model);
    j["train"] = io::TrainOptionsToJson(c.train);
    const std::string dumped = j.dump(1);
    const io::ConfigFile again = io::ParseConfig(dumped, "config.json (dumped)");
    nlohmann::ordered_json k = io::ModelConfigToJson(again.model);
    k["train"] = io::TrainOptionsToJson(again.train);
    if (k.dump(1) != dumped) fuzz::Finding("the dumped configuration reads back as another:\n" + dumped);
  });
  return 0;
}
