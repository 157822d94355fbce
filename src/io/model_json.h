// Trained models as JSON files (schema in docs/model-schema.md). Strict loading: unknown keys,
// missing fields and wrong shapes are Error(kModel) naming the JSON path. Saving is atomic and
// deterministic: save -> load -> save gives the same bytes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "model/ensemble.h"
#include "model/model.h"

namespace mfgp::io {

inline constexpr int kModelSchemaVersion = 1;

nlohmann::ordered_json ModelToJson(const model::Model& model);
// Parse with nlohmann::ordered_json: the order of label values is part of the model.
model::Model ModelFromJson(const nlohmann::ordered_json& j, const std::string& file_name);

std::string FormatModel(const model::Model& model);  // 1-space indented JSON + newline
void SaveModel(const std::string& path, const model::Model& model);
// The text of a model file; `file_name` names it in messages. LoadModel reads the file and calls it.
// A file holding an ensemble (below) gives its first member, the lowest objective.
model::Model ParseModel(const std::string& text, const std::string& file_name);
model::Model LoadModel(const std::string& path);

// Ensemble files (docs/model-schema.md): {"schema_version": 1, "ensemble": {"weighting": "equal"},
// "members": [model, ...]}, each member a whole model object as above, lowest objective first. An
// ensemble of one member is written as a plain model file, and a plain model file loads as an
// ensemble of one. Errors in a member name it ("file: members[2]: config.name: ...").
nlohmann::ordered_json EnsembleToJson(const model::Ensemble& ensemble);
model::Ensemble EnsembleFromJson(const nlohmann::ordered_json& j, const std::string& file_name);
std::string FormatEnsemble(const model::Ensemble& ensemble);
void SaveEnsemble(const std::string& path, const model::Ensemble& ensemble);
model::Ensemble ParseEnsemble(const std::string& text, const std::string& file_name);
model::Ensemble LoadEnsemble(const std::string& path);

}  // namespace mfgp::io
