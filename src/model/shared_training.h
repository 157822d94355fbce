// Training shared by several processes (ranks; MPI in src/mpi/), data-parallel over the clips:
// each rank owns a contiguous run of whole clips (so a GPDM's transitions stay on one rank), and
// every evaluation of the objective is the sum over the ranks of their frames' terms
// (objective.h ObjectiveShare; the inducing-point statistics are summed inside, sparse.h).
//
// The root runs the optimiser (train.h Train with a collective) and tells the others what to do
// with one broadcast per step: start restart r (the root builds InitialModel(seed + r) and sends
// its values, ShareModelState: the other ranks may hold their own clips' feature rows only),
// evaluate at the parameters that follow (with or without the gradient), or stop. The other ranks
// run ServeTraining until told to stop.
#pragma once

#include <string>
#include <vector>

#include "core/collective.h"
#include "model/config.h"
#include "model/data.h"
#include "model/objective.h"

namespace mfgp::model {

// Rank r's clips: contiguous, balanced by frames (clip c goes to the rank whose equal share of the
// frames holds the clip's middle frame), every rank at least one. Error(kConfig) when there are
// more ranks than clips.
ObjectiveShare ShareClips(const std::vector<ClipRows>& clips, Collective* collective);

// Error(kConfig) naming approximation.type when the model is exact: several ranks need a sparse one.
void RequireSparse(const ModelConfig& config);

// Every rank's checks before any collective, in one order so that all ranks fail alike
// (ValidateConfig, ValidateTrainOptions, RequireSparse), then this rank's ShareClips.
ObjectiveShare PlanShare(const ModelConfig& config, const TrainingData& data, const TrainOptions& options,
                         Collective* collective);

// The root's commands (every other rank must be in ServeTraining).
void AnnounceRestart(Collective* collective, int restart);
void AnnounceEvaluation(Collective* collective, const Eigen::VectorXd& parameters, bool gradient);
void AnnounceDone(Collective* collective);

// The root's model values (every factor's latents, the phases, the hyperparameters, the inducing
// inputs) copied to every rank's `model`, which has the structure (ModelFrame) and gets the shapes
// too; Error(kInternal) when the structures differ. All ranks call it together.
void ShareModelState(Collective* collective, Model* model);

// A rank other than the root: follows the root's commands, with the models the root's
// Train(config, data, feature_names, options, callbacks, collective) builds, until told to stop.
// `data` gives every clip's rows and labels; its feature rows are `own_y` (this rank's clips'
// normalised rows, io::LoadTrainingShare) or, when that is null, data.y (every clip's).
// Evaluation errors are the root's to report (they happen on every rank alike: the statistics and
// the parameters are the same everywhere).
void ServeTraining(const ModelConfig& config, const TrainingData& data, const MatrixXd* own_y,
                   const std::vector<std::string>& feature_names, const TrainOptions& options, Collective* collective);

}  // namespace mfgp::model
