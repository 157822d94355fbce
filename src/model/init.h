// The initial state of a model before training [WFH07 sec. 3 leaves it open; docs/model.md,
// "Initialisation"]: factor values from the clips' labels, content by PCA or the CDM's phase
// estimate, style vectors, hyperparameters, a seeded perturbation; and the inducing inputs of a
// sparse model.
#pragma once

#include <string>
#include <vector>

#include "model/config.h"
#include "model/data.h"
#include "model/model.h"

namespace mfgp::model {

// The model's structure without its values: configuration, feature names, `data`, each factor's
// index over the frames and its label values (Error(kConfig) naming factors[i].tie when a clip
// lacks the label), and the configured hyperparameters. It needs no feature rows: a rank that
// holds only its own clips' rows builds it from the clips' rows and labels (shared_training.h) and
// receives the values. The factors' latents, the phases and the inducing inputs are empty.
Model ModelFrame(const ModelConfig& config, const TrainingData& data, const std::vector<std::string>& feature_names);

// Builds the model structure for `data` (ModelFrame): factor values from the clips' labels (Error(kConfig)
// naming factors[i].tie when a clip lacks the label), and the initial state (content by PCA or
// CDM phase estimate, style vectors, hyperparameters), with a seeded perturbation.
Model InitialModel(const ModelConfig& config, const TrainingData& data, const std::vector<std::string>& feature_names,
                   unsigned seed);

// Sets the inducing inputs of a sparse model from its current latent state (config.approximation.init:
// k-means centres of the joint training inputs, or an evenly spaced subset of them), and clears them
// for an exact model. Error(kConfig) "approximation.inducing" when M exceeds the training points (or
// the GPDM's transitions).
void InitialiseInducing(Model* model, unsigned seed);

// Error(kConfig) with context "<file>: factors[i].tie" when a clip lacks a factor's label.
void CheckFactorLabels(const ModelConfig& config, const TrainingData& data, const std::string& file);

}  // namespace mfgp::model
