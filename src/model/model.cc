#include "model/model.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/constants.h"
#include "core/cycle.h"
#include "core/error.h"
#include "mocap/motion.h"
#include "model/dynamics.h"

namespace mfgp::model {

MatrixXd CircleContent(const std::vector<ClipPhase>& phases, const std::vector<ClipRows>& clips) {
  int n = 0;
  for (const ClipRows& c : clips) n = std::max(n, c.start + c.length);
  MatrixXd x(n, 2);
  for (std::size_t k = 0; k < clips.size(); ++k) {
    for (int t = 0; t < clips[k].length; ++t) {
      const double theta = phases[k].theta0 + t * phases[k].dtheta;  // [WFH07 sec. 3, CDM]
      x(clips[k].start + t, 0) = std::cos(theta);
      x(clips[k].start + t, 1) = std::sin(theta);
    }
  }
  return x;
}

double NormaliseGauge(MatrixXd* latent) {
  const double norm = latent->norm();
  if (norm <= 0) return 1.0;
  const double scale = std::sqrt(static_cast<double>(latent->rows())) / norm;
  *latent *= scale;
  return scale;
}

MatrixXd Model::Points(int f) const {
  if (f == content_factor() && config.dynamics.type == DynamicsType::kCdm) {
    return CircleContent(phases, data.clips);
  }
  const FactorState& s = factors[static_cast<std::size_t>(f)];
  MatrixXd x(static_cast<Eigen::Index>(s.index.size()), s.latent.cols());
  for (std::size_t i = 0; i < s.index.size(); ++i) x.row(static_cast<Eigen::Index>(i)) = s.latent.row(s.index[i]);
  return x;
}

int Model::ContentDim() const {
  const int c = content_factor();
  if (c < 0) return 0;
  return config.dynamics.type == DynamicsType::kCdm ? 2 : config.factors[c].dim;
}

double Model::DynamicsWeight() const {
  if (!config.dynamics.weight_d_over_q) return config.dynamics.weight;
  return static_cast<double>(data.num_dims()) / std::max(1, ContentDim());
}

int FindFactor(const ModelConfig& config, const std::string& name) {
  for (std::size_t f = 0; f < config.factors.size(); ++f) {
    if (config.factors[f].name == name) return static_cast<int>(f);
  }
  return -1;
}

VectorXd LearnedValue(const Model& model, int factor, const std::string& value) {
  const FactorState& s = model.factors[static_cast<std::size_t>(factor)];
  std::string known;
  for (std::size_t v = 0; v < s.values.size(); ++v) {
    if (s.values[v] == value) return s.latent.row(static_cast<Eigen::Index>(v)).transpose();
    known += (v ? ", " : "") + s.values[v];
  }
  throw Error(ErrorKind::kModel, "",
              "factor '" + model.config.factors[static_cast<std::size_t>(factor)].name + "' has no learned value '" +
                  value + "' (learned: " + known + ")");
}

double ModelFrameTime(const Model& model) { return mocap::kCmuFrameTime * std::max(1, model.provenance.downsample); }

}  // namespace mfgp::model
