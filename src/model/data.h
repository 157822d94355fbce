// Training data of a multifactor GP: the normalised feature matrix Y (one row per frame, all clips
// stacked), each clip's rows and labels, and the normalisation.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "model/config.h"

namespace mfgp::model {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Per-dimension normalisation y_n = (y - mean) / std, fitted on the training set. Standard
// deviations below floor = std_floor * median(std) are raised to the floor (nearly constant
// dimensions would otherwise dominate the normalised error).
struct Normalisation {
  VectorXd mean;
  VectorXd std;
  double std_floor = 0.0;  // the relative floor used
  int floored = 0;         // how many dimensions were raised to the floor

  // Error(kModel) when the number of columns differs from the model's.
  MatrixXd Apply(const MatrixXd& y) const;
  MatrixXd Undo(const MatrixXd& y_normalised) const;
};

Normalisation FitNormalisation(const MatrixXd& y, double std_floor);

struct ClipFeatures {
  std::string name;
  std::map<std::string, std::string> labels;
  MatrixXd features;  // frames x D, raw feature units
};

struct ClipRows {
  std::string name;
  std::map<std::string, std::string> labels;
  int start = 0;   // first row in Y
  int length = 0;  // rows
};

// The value of a factor tied to `tie` for clip c (config.h Tie): its label's value, or for "clip" a
// label named "clip" if the clip has one, else the clip's name; nullptr when the clip lacks the
// label (and for "frame", which has no value per clip).
const std::string* TieValue(const ClipRows& c, const Tie& tie);

struct TrainingData {
  MatrixXd y;  // N x D, normalised
  std::vector<ClipRows> clips;
  Normalisation normalisation;

  int num_points() const { return static_cast<int>(y.rows()); }
  int num_dims() const { return static_cast<int>(y.cols()); }
};

// Stacks the clips (each needs >= 2 rows) and normalises. Error(kConfig) on empty input or
// mismatched dimensions.
TrainingData BuildTrainingData(const std::vector<ClipFeatures>& clips, double std_floor);

}  // namespace mfgp::model
