// Picture of a trained model's latent space: one panel with the content trajectory of every
// training clip (CDM: each clip's phases on the unit circle, drawn at its own radius; GPDM: the
// first two principal axes of the content latent, a dot at each clip's start), and one panel per
// style factor with the learned vectors and their labels (projected on their first two
// principal axes), plus optional extra labelled vectors (e.g. sampled styles).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "model/model.h"

namespace mfgp::viz {

struct LatentPlotOptions {
  std::string title;
  // factor name -> (label, vector) drawn as hollow markers in that factor's panel.
  std::map<std::string, std::vector<std::pair<std::string, Eigen::VectorXd>>> extra;
};

std::string LatentPlot(const model::Model& model, const LatentPlotOptions& options = {});

}  // namespace mfgp::viz
