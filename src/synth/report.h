// The report of a generated motion: what was generated (styles, dtheta, frames, rate) and its
// checks beside the real clips' figures, as Markdown (printed by mfgp-synth generate) and as JSON
// (--report); and the reading of a JSON report back (the styles it used, for the latent plot).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "synth/generate.h"

namespace mfgp::synth {

// Markdown: what was generated, then the checks table with the reference columns beside the
// generated motion's figures.
std::string FormatGenerationReport(const model::Model& model, const GeneratedMotion& motion,
                                   const std::vector<ReferenceFigures>& references);
// JSON: {"frames", "frame_time", "model_frame_time", "styles": {factor: {"nearest", "first",
// "last"}}, "dtheta_first", "dtheta_last", "start_clip", "checks": {...}, "warnings",
// "references": [...]}.
nlohmann::ordered_json GenerationReportJson(const model::Model& model, const GeneratedMotion& motion,
                                            const std::vector<ReferenceFigures>& references);

// JSON for a captured (or any) motion on its skeleton: {"frames", "frame_time", "checks": {"skate",
// "frequency_hz", "speed_m_per_s", "stride_length_m", "clearance_m"}, "landing": {...as in
// GenerationReportJson, at the contacts DetectContacts finds, with their flags in "down"}}.
nlohmann::ordered_json CapturedReportJson(const mocap::Skeleton& skeleton, const mocap::Motion& motion);

// The style vectors at the first frame of a report written by GenerationReportJson, by factor
// name. Error(kParse) when the file is not such a report; Error(kModel) naming "file: styles.<f>"
// when a factor is not the model's or its vector has the wrong size or non-finite values.
std::map<std::string, VectorXd> ReadReportStyles(const std::string& path, const model::Model& model);

}  // namespace mfgp::synth
