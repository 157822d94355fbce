#include "model/data.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace mfgp::model {

const std::string* TieValue(const ClipRows& c, const Tie& tie) {
  if (tie.is_content()) return nullptr;
  const auto it = c.labels.find(tie.Name());
  if (it != c.labels.end()) return &it->second;
  return tie.kind == Tie::Kind::kClip ? &c.name : nullptr;
}

MatrixXd Normalisation::Apply(const MatrixXd& y) const {
  if (y.cols() != mean.size()) {
    throw Error(
        ErrorKind::kModel, "",
        "the clip has " + std::to_string(y.cols()) + " feature dimensions, the model " + std::to_string(mean.size()));
  }
  return ((y.rowwise() - mean.transpose()).array().rowwise() / std.transpose().array()).matrix();
}

MatrixXd Normalisation::Undo(const MatrixXd& y_normalised) const {
  if (y_normalised.cols() != mean.size()) {
    throw Error(ErrorKind::kModel, "",
                "features have " + std::to_string(y_normalised.cols()) + " dimensions, the model " +
                    std::to_string(mean.size()));
  }
  return ((y_normalised.array().rowwise() * std.transpose().array()).rowwise() + mean.transpose().array()).matrix();
}

Normalisation FitNormalisation(const MatrixXd& y, double std_floor) {
  Normalisation n;
  n.mean = y.colwise().mean().transpose();
  const double denom = y.rows() > 1 ? static_cast<double>(y.rows() - 1) : 1.0;
  n.std = ((y.rowwise() - n.mean.transpose()).colwise().squaredNorm() / denom).cwiseSqrt().transpose();
  std::vector<double> sorted(n.std.data(), n.std.data() + n.std.size());
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.empty() ? 1.0 : sorted[sorted.size() / 2];
  const double floor = std::max(std_floor * median, 1e-12);
  n.std_floor = std_floor;
  for (Eigen::Index d = 0; d < n.std.size(); ++d) {
    if (n.std[d] < floor) {
      n.std[d] = floor;
      ++n.floored;
    }
  }
  return n;
}

TrainingData BuildTrainingData(const std::vector<ClipFeatures>& clips, double std_floor) {
  if (clips.empty()) throw Error(ErrorKind::kConfig, "", "no training clips");
  const Eigen::Index d = clips[0].features.cols();
  Eigen::Index n = 0;
  for (const ClipFeatures& c : clips) {
    if (c.features.cols() != d) {
      throw Error(
          ErrorKind::kConfig, c.name,
          "clip has " + std::to_string(c.features.cols()) + " feature dimensions, expected " + std::to_string(d));
    }
    if (c.features.rows() < 2) {
      throw Error(ErrorKind::kConfig, c.name, "a training clip needs at least 2 feature rows");
    }
    n += c.features.rows();
  }
  MatrixXd raw(n, d);
  TrainingData data;
  int start = 0;
  for (const ClipFeatures& c : clips) {
    raw.middleRows(start, c.features.rows()) = c.features;
    data.clips.push_back({c.name, c.labels, start, static_cast<int>(c.features.rows())});
    start += static_cast<int>(c.features.rows());
  }
  if (!raw.allFinite()) throw Error(ErrorKind::kNumeric, "", "training features hold non-finite values");
  data.normalisation = FitNormalisation(raw, std_floor);
  data.y = data.normalisation.Apply(raw);
  return data;
}

}  // namespace mfgp::model
