// Trained models as JSON files (schema in docs/model-schema.md). Strict loading: unknown keys,
// missing fields and wrong shapes are Error(kModel) naming the JSON path. Saving is atomic and
// deterministic: save -> load -> save gives the same bytes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "model/model.h"

namespace mfgp::io {

inline constexpr int kModelSchemaVersion = 1;

nlohmann::ordered_json ModelToJson(const model::Model& model);
// Parse with nlohmann::ordered_json: the order of label values is part of the model.
model::Model ModelFromJson(const nlohmann::ordered_json& j, const std::string& file_name);

std::string FormatModel(const model::Model& model);  // 1-space indented JSON + newline
void SaveModel(const std::string& path, const model::Model& model);
// The text of a model file; `file_name` names it in messages. LoadModel reads the file and calls it.
model::Model ParseModel(const std::string& text, const std::string& file_name);
model::Model LoadModel(const std::string& path);

}  // namespace mfgp::io
