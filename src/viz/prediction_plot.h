// Picture of one prediction (mfgp-predict clip --plot): for a few features, one panel each over
// time: the given frames and the true continuation (black), the predicted mean (colour) and its
// +-2 sd band (the predictive distribution's, shaded), a dashed line at the first predicted frame.
// Values in raw feature units (radians for the joint angles).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace mfgp::viz {

struct PredictionPlotData {
  std::string title;
  std::vector<std::string> feature_names;  // one per column of the matrices
  Eigen::MatrixXd given;                   // given x F
  Eigen::MatrixXd truth;                   // predicted x F (may be empty)
  Eigen::MatrixXd mean;                    // predicted x F
  Eigen::MatrixXd sd;                      // predicted x F, the predictive standard deviation
  int first_frame = 0;                     // frame number of the first given row (the x axis)
};

// Error(kUsage) when the shapes disagree or nothing is given.
std::string PredictionPlot(const PredictionPlotData& data);

// The `count` columns among the first `among` of `values` with the largest variance over its rows
// (the default features of the plot: the six joint angles of largest variance in the clip).
std::vector<int> LargestVarianceColumns(const Eigen::MatrixXd& values, int among, int count);

}  // namespace mfgp::viz
