#include "model/config.h"

namespace mfgp::model {

const char* DynamicsName(DynamicsType type) {
  switch (type) {
    case DynamicsType::kNone: return "none";
    case DynamicsType::kGpdm: return "gpdm";
    case DynamicsType::kCdm: return "cdm";
  }
  return "none";
}

int ModelConfig::ContentFactor() const {
  for (std::size_t f = 0; f < factors.size(); ++f) {
    if (factors[f].tie == kTieFrame) return static_cast<int>(f);
  }
  return -1;
}

}  // namespace mfgp::model
