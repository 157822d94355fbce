// mfgp-synth generate's flags and their translation into the library's SynthesisRequest, and back:
// the library's errors name its own fields (SynthesisRequest.frames, ...), which become the flags
// the user typed.
#pragma once

#include <string>
#include <vector>

#include "core/error.h"
#include "synth/synthesis.h"

namespace mfgp::apps {

struct GenerateOptions {
  std::string model, output, amc, sheet, report, asf, data, subject, gait, transition, start_clip;
  std::string sample_within = "hull", hull_blend = "modes", root_from = "feet", contacts = "learned";
  std::vector<std::string> styles;  // --style NAME=VALUE
  double dtheta_margin = 0.1;
  double still_speed = 0.5;     // --still-speed (synth::GenerationOptions)
  int stride_redraws = 50;      // --stride-redraws (synth::StrideOutside; 0: off)
  double stride_margin = 0.15;  // --stride-margin
  double swing_clearance = -1;  // --swing-clearance (a percentile; < 0: off)
  bool sample_subject = false, sample_gait = false, no_reference = false, keep_drift = false, foot_lock = true;
  int frames = 0;
  unsigned seed = 1;
  double fps = 0, theta0 = 0, dtheta = 0;
  bool dtheta_given = false;  // else the bilinear step model's
};

// "walk:run:40:80" -> a transition choice; Error(kUsage) naming --transition otherwise.
synth::StyleChoice ParseTransition(const std::string& text);

// The flags as a request (the one place they are translated).
synth::SynthesisRequest MakeRequest(const GenerateOptions& o);

// Rethrows `e` with the library's field replaced by the flag (and the flags to use for a missing
// style choice).
[[noreturn]] void RethrowWithFlags(const Error& e);

}  // namespace mfgp::apps
