#include "eval/protocol.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/constants.h"
#include "core/error.h"
#include "eval/extrapolate.h"
#include "eval/mixture.h"
#include "mocap/features.h"

namespace mfgp::eval {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kModel:
      return "model";
    case Method::kTrainingMean:
      return "training-mean";
    case Method::kGivenMean:
      return "given-mean";
    case Method::kNearestNeighbour:
      return "nearest-neighbour";
  }
  return "model";
}

CaseSpec LongCase(const std::string& gait, int frames, int start, int given, int predict) {
  CaseSpec c;
  c.start = start;
  if (gait == "run") {
    c.given = 13;  // [WFH07 footnote 4]
    c.predict = 20;
  }
  if (given > 0) c.given = given;
  if (predict > 0) c.predict = predict;
  if (start < 0 || start + c.given + c.predict > frames) {
    throw Error(ErrorKind::kConfig, "",
                "the clip has " + std::to_string(frames) + " frames; the long protocol needs " +
                    std::to_string(c.given + c.predict) + " from frame " + std::to_string(start));
  }
  return c;
}

std::vector<CaseSpec> ShortCases(int frames, int count, unsigned seed, int given, int predict) {
  const int last = frames - given - predict;
  if (last < 0) {
    throw Error(ErrorKind::kConfig, "",
                "the clip has " + std::to_string(frames) + " frames; the short protocol needs " +
                    std::to_string(given + predict));
  }
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, last);
  std::vector<CaseSpec> cases;
  for (int i = 0; i < count; ++i) cases.push_back({pick(rng), given, predict});
  return cases;
}

Calibration Calibrate(const MatrixXd& mean, const MatrixXd& variance, const MatrixXd& truth) {
  Calibration c;
  if (variance.size() != truth.size() || truth.size() == 0) return c;
  const Eigen::ArrayXXd e2 = (truth - mean).array().square();
  const Eigen::ArrayXXd v = variance.array();
  c.coverage2 = (e2 <= 4.0 * v).cast<double>().mean();
  c.nlpd = (0.5 * (kLog2Pi + v.log()) + e2 / (2.0 * v)).mean();
  return c;
}

double RmsNormalised(const MatrixXd& predicted, const MatrixXd& truth) {
  return std::sqrt((predicted - truth).squaredNorm() / static_cast<double>(truth.size()));
}

FeatureGroups RmsByGroup(const MatrixXd& predicted, const MatrixXd& truth) {
  FeatureGroups g;
  if (truth.cols() != mocap::kNumFeatures || truth.rows() == 0) return g;
  const Eigen::Index a = mocap::kNumAngleFeatures, r = mocap::kNumFeatures - 2 * mocap::kNumAngleFeatures;
  g.angles = RmsNormalised(predicted.leftCols(a), truth.leftCols(a));
  g.angle_velocities = RmsNormalised(predicted.middleCols(a, a), truth.middleCols(a, a));
  g.root_velocity = RmsNormalised(predicted.rightCols(r), truth.rightCols(r));
  return g;
}

double RmsDegrees(const model::Model& model, const MatrixXd& predicted, const MatrixXd& truth) {
  return RmsDegrees(model.data.normalisation, predicted, truth);
}

double RmsDegrees(const model::Normalisation& unit, const MatrixXd& predicted, const MatrixXd& truth) {
  const MatrixXd p = unit.Undo(predicted);
  const MatrixXd t = unit.Undo(truth);
  const Eigen::Index cols = t.cols() == mocap::kNumFeatures ? mocap::kNumAngleFeatures : t.cols();
  const double rad =
      std::sqrt((p.leftCols(cols) - t.leftCols(cols)).squaredNorm() / static_cast<double>(t.rows() * cols));
  return rad * 180.0 / kPi;
}

namespace {

// Nearest-neighbour continuation: the training window (within one clip) closest to the last
// `window` frames, continued by the frames that follow it; when the clip ends, match again.
MatrixXd NearestNeighbour(const model::Model& model, const MatrixXd& given, int predict) {
  const MatrixXd& y = model.data.y;
  const int window = static_cast<int>(given.rows());
  MatrixXd history = given;
  MatrixXd out(predict, y.cols());
  int produced = 0;
  while (produced < predict) {
    const int w = std::min<int>(window, static_cast<int>(history.rows()));
    const MatrixXd recent = history.bottomRows(w);
    double best = std::numeric_limits<double>::infinity();
    int best_row = -1, best_end = -1;
    for (const model::ClipRows& c : model.data.clips) {
      for (int s = 0; s + w < c.length; ++s) {  // at least one frame must follow the window
        const double d = (y.middleRows(c.start + s, w) - recent).squaredNorm();
        if (d < best) {
          best = d;
          best_row = c.start + s + w;
          best_end = c.start + c.length;
        }
      }
    }
    if (best_row < 0) throw Error(ErrorKind::kConfig, "", "no training window for the nearest-neighbour baseline");
    const int take = std::min(predict - produced, best_end - best_row);
    out.middleRows(produced, take) = y.middleRows(best_row, take);
    MatrixXd grown(history.rows() + take, y.cols());
    grown << history, y.middleRows(best_row, take);
    history = grown;
    produced += take;
  }
  return out;
}

}  // namespace

MatrixXd ConvertValues(const MatrixXd& y, const model::Normalisation& from, const model::Normalisation& to) {
  const Eigen::ArrayXd scale = from.std.array() / to.std.array();
  const Eigen::ArrayXd shift = (from.mean - to.mean).array() / to.std.array();
  return ((y.array().rowwise() * scale.transpose()).rowwise() + shift.transpose()).matrix();
}

MatrixXd ConvertVariances(const MatrixXd& v, const model::Normalisation& from, const model::Normalisation& to) {
  const Eigen::ArrayXd scale = (from.std.array() / to.std.array()).square();
  return (v.array().rowwise() * scale.transpose()).matrix();
}

namespace {

// One model's prediction of a case, in the model's own normalised units.
struct OwnPrediction {
  MatrixXd mean, variance;  // variance empty for the nearest neighbour
};

OwnPrediction PredictOwn(const model::Model& model, const MatrixXd& clip, const CaseSpec& c, Method method,
                         const PredictionOptions& options, CaseResult* r) {
  const MatrixXd given = clip.middleRows(c.start, c.given);
  OwnPrediction out;
  switch (method) {
    case Method::kModel: {
      InferredClip inferred = InferClip(model, given, options.inference);
      Extrapolation e = Extrapolate(model, inferred, given, c.predict, options.extrapolation);
      out.mean = e.poses.mean;
      out.variance = e.poses.PredictiveVariance();
      if (r != nullptr) {
        r->inferred = std::move(inferred);
        r->extrapolation = e.summary;
        // Distance of each predicted content point to the nearest training content point.
        const int cf = model.config.ContentFactor();
        if (cf >= 0) {
          const MatrixXd train = model.Points(cf);
          r->latent_distance.resize(c.predict);
          for (int t = 0; t < c.predict; ++t) {
            r->latent_distance[t] = std::sqrt((train.rowwise() - e.content.row(t)).rowwise().squaredNorm().minCoeff());
          }
        }
      }
      break;
    }
    case Method::kTrainingMean: {
      out.mean = MatrixXd::Zero(c.predict, clip.cols());  // the mean pose in normalised units
      const MatrixXd centred = model.data.y.rowwise() - model.data.y.colwise().mean();
      const VectorXd var = centred.colwise().squaredNorm().transpose() /
                           std::max<double>(1.0, static_cast<double>(model.data.y.rows() - 1));
      out.variance = var.transpose().replicate(c.predict, 1);
      break;
    }
    case Method::kGivenMean: {
      out.mean = given.colwise().mean().replicate(c.predict, 1);
      const MatrixXd centred = given.rowwise() - given.colwise().mean();
      const VectorXd var =
          (centred.colwise().squaredNorm().transpose() / std::max<double>(1.0, static_cast<double>(c.given - 1)))
              .cwiseMax(1e-4);
      out.variance = var.transpose().replicate(c.predict, 1);
      break;
    }
    case Method::kNearestNeighbour:
      out.mean = NearestNeighbour(model, given, c.predict);
      break;
  }
  return out;
}

void Score(const MatrixXd& truth, const model::Normalisation& unit, CaseResult* r) {
  r->truth = truth;
  r->rms = RmsNormalised(r->predicted, r->truth);
  r->rms_deg = RmsDegrees(unit, r->predicted, r->truth);
  r->groups = RmsByGroup(r->predicted, r->truth);
  r->calibration = Calibrate(r->predicted, r->variance, r->truth);
  r->frame_rms = ((r->predicted - r->truth).rowwise().squaredNorm() / static_cast<double>(truth.cols())).cwiseSqrt();
}

}  // namespace

CaseResult RunCase(const model::Ensemble& ensemble, const MatrixXd& raw_clip, const CaseSpec& c, Method method,
                   const PredictionOptions& options, const model::Normalisation& unit) {
  if (c.start < 0 || c.start + c.given + c.predict > raw_clip.rows()) {
    throw Error(ErrorKind::kConfig, "", "prediction case out of the clip's range");
  }
  CaseResult r;
  const bool model_column = method == Method::kModel;
  const int members = model_column ? ensemble.size() : 1;
  GaussianMixture mixture;
  for (int k = 0; k < members; ++k) {
    const model::Model& m = ensemble.members[static_cast<std::size_t>(k)];
    const model::Normalisation& own = m.data.normalisation;
    PredictionOptions member_options = options;
    member_options.extrapolation.seed = options.extrapolation.seed + static_cast<std::uint64_t>(k);  // own draws
    const OwnPrediction p = PredictOwn(m, own.Apply(raw_clip), c, method, member_options, k == 0 ? &r : nullptr);
    const MatrixXd mean = ConvertValues(p.mean, own, unit);
    if (p.variance.size() == 0) {
      r.predicted = mean;  // the nearest neighbour: a point prediction, no variance
      break;
    }
    mixture.Add(mean, ConvertVariances(p.variance, own, unit));
  }
  if (!mixture.empty()) {
    r.predicted = mixture.Mean();
    r.variance = mixture.Variance();
    // A fitted per-feature variance scale (eval/variance_scale.h); a factor per feature commutes
    // with the affine change to `unit`.
    const model::VarianceScale& scale = ensemble.variance_scale;
    if (model_column && scale.present()) {
      if (scale.factors.size() != r.variance.cols()) {
        throw Error(ErrorKind::kModel, "variance_scale", "has another number of features than the model");
      }
      r.variance = (r.variance.array().rowwise() * scale.factors.transpose().array()).matrix();
    }
  }
  r.members = members;
  Score(unit.Apply(raw_clip.middleRows(c.start + c.given, c.predict)), unit, &r);
  return r;
}

CaseResult RunCase(const model::Model& model, const MatrixXd& clip, const CaseSpec& c, Method method,
                   const PredictionOptions& options) {
  if (c.start < 0 || c.start + c.given + c.predict > clip.rows()) {
    throw Error(ErrorKind::kConfig, "", "prediction case out of the clip's range");
  }
  CaseResult r;
  const OwnPrediction p = PredictOwn(model, clip, c, method, options, &r);
  r.predicted = p.mean;
  r.variance = p.variance;
  Score(clip.middleRows(c.start + c.given, c.predict), model.data.normalisation, &r);
  return r;
}

}  // namespace mfgp::eval
