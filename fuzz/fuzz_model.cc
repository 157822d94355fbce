// Fuzz target: model JSON through ParseModel (the path of LoadModel, the strict loader), then
// the model's first uses: written back (FormatModel) and read again to the same text, and the
// mapping posterior at the training inputs (the set-up of every mfgp-predict and mfgp-synth run).
#include "fuzz_common.h"
#include "io/model_json.h"
#include "model/posterior.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mfgp;
  const std::string text = fuzz::Text(data, size);
  fuzz::ExpectNamedErrors("model.json", [&] {
    const model::Model m = io::ParseModel(text, "model.json");
    const std::string written = io::FormatModel(m);
    if (io::FormatModel(io::ParseModel(written, "model.json (written back)")) != written) {
      fuzz::Finding("the written model reads back as another");
    }
    const model::Posterior p = model::PredictAt(m, model::TrainingInputs(m));
    if (!p.mean.allFinite()) fuzz::Finding("a non-finite posterior mean from a model the loader accepted");
  });
  return 0;
}
