// Model configurations as JSON (configs/*.json), strict: unknown keys, wrong types and bad values
// are Error(kConfig) naming the JSON path.
//
// {"name": "cdm-style", "description": "...",
//  "factors": [{"name": "subject", "tie": "subject", "kernel": "linear", "dim": 3},
//              {"name": "content", "tie": "frame", "kernel": "rbf", "dim": 2,
//               "gamma": 1.0, "learn_gamma": true}],
//  "dynamics": {"type": "none" | "gpdm" | "cdm", "weight": 1.0 | "D/d",
//               "alpha": [a1, a2, a3, a4], "learn_alpha": false, "alpha_prior": "inverse" | "uniform"},
//  "noise": {"beta": 100.0, "learn": true},
//  "std_floor": 0.05,
//  "init": {"content": "pca" | "pca_clip_centred", "style": "orthogonal" | "svd", "noise": 0.01},
//  "train": {"max_iterations": 5000, "restarts": 1, "seed": 1, "function_tolerance": 1e-9,
//            "gradient_tolerance": 1e-6, "parameter_tolerance": 1e-10, "progress_every": 50}}
// Only "name" and "factors" are required; defaults are those of model/config.h.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "model/config.h"

namespace mfgp::io {

struct ConfigFile {
  model::ModelConfig model;
  model::TrainOptions train;
};

ConfigFile ParseConfig(const std::string& text, const std::string& file_name);
ConfigFile LoadConfig(const std::string& path);
// Checks the values (Error(kConfig) naming the key); ParseConfig calls it.
void ValidateConfig(const model::ModelConfig& config, const std::string& file_name);

nlohmann::ordered_json ModelConfigToJson(const model::ModelConfig& config);
model::ModelConfig ModelConfigFromJson(const nlohmann::json& j, const std::string& context);
nlohmann::ordered_json TrainOptionsToJson(const model::TrainOptions& options);

}  // namespace mfgp::io
