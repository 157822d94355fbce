// The paper's Figure 2 as a plan: every learned subject x gait pair of a model, one cycle each,
// and whether the pair is in the training data.
#pragma once

#include <string>
#include <vector>

#include "model/model.h"
#include "synth/synthesis.h"

namespace mfgp::synth {

struct GridPair {
  std::string subject, gait;
  SynthesisRequest request;  // a learned subject and gait, `frames` frames
  bool in_training = false;  // some training clip has this subject and gait
};

struct GridPlan {
  std::vector<std::string> subjects, gaits;  // learned values, rows and columns
  std::vector<GridPair> pairs;               // row-major: subjects x gaits
};

// frames > 0: that many frames per pair; 0: one cycle of a CDM (2 pi / |dtheta| + 1 frames, from
// the bilinear step model, clamped to 2..400), else 36. Error(kModel) unless the model has style
// factors named "subject" and "gait".
GridPlan PlanGrid(const model::Model& model, int frames);

// "02 stride: NEW, not in training (36 frames, 1.17 s)" for a generated pair.
std::string GridLabel(const GridPair& pair, int frames, double frame_time);

}  // namespace mfgp::synth
