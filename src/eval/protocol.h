// The prediction protocols of [WFH07] sec. 4.1 and their error measures, for a model and for the
// baselines a reader asks for.
//
// Long: from the clip's start frame, walking clips 25 frames given / 40 predicted, running clips
// (gait label "run") 13 / 20 [WFH07 footnote 4]. Short: 10 given / 20 predicted from 24 random
// start frames drawn with a fixed seed [WFH07 footnote 5]; mean and standard error.
// Errors: RMS over all predicted frames and all D feature dimensions in one normalisation, the
// case's `unit` (a table's: its first model's, or one the user names; predicting that model's
// training mean pose scores about 1), and the RMS of the 43 joint angles in degrees (raw feature
// units). A model predicts in its own normalisation; its mean and variance are carried to the unit
// exactly (the normalisations are affine per dimension).
// An ensemble (model/ensemble.h) predicts the equal mixture of its members' predictive Gaussians
// (mixture.h); member k draws its content samples with seed + k. The baselines use its first
// member's training set.
// An ensemble with a fitted variance scale (model::VarianceScale, variance_scale.h) multiplies
// its mixture's variance per feature by it; the mean, and so every RMS, is unchanged.
// Calibration of a predictive N(m, v) per value (normalised units): the fraction of predicted
// values within m +- 2 sqrt(v) (ideal 0.954 for a calibrated Gaussian), and the mean negative log
// predictive density 1/2 log(2 pi v) + (y - m)^2 / (2 v). The model's v is the posterior predictive
// variance (extrapolate.h); the training-mean baseline's is the training variance per dimension,
// the given-mean baseline's the given frames' variance per dimension (floored at 1e-4); the
// nearest neighbour has none.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "eval/extrapolate.h"
#include "eval/feature_groups.h"
#include "eval/inference.h"
#include "model/ensemble.h"
#include "model/model.h"

namespace mfgp::eval {

enum class Method { kModel, kTrainingMean, kGivenMean, kNearestNeighbour };
const char* MethodName(Method method);  // "model", "training-mean", "given-mean", "nearest-neighbour"

struct CaseSpec {
  int start = 0;
  int given = 25;
  int predict = 40;
};

struct PredictionOptions {
  InferenceOptions inference;
  ExtrapolationOptions extrapolation;
  void Validate() const {
    inference.Validate();
    extrapolation.Validate();
  }
};

struct Calibration {
  double coverage2 = std::numeric_limits<double>::quiet_NaN();  // fraction within +- 2 sd
  double nlpd = std::numeric_limits<double>::quiet_NaN();       // mean negative log predictive density
  bool present() const { return coverage2 == coverage2; }
};
Calibration Calibrate(const MatrixXd& mean, const MatrixXd& variance, const MatrixXd& truth);

struct CaseResult {
  double rms = 0.0;      // normalised units
  double rms_deg = 0.0;  // joint angles, degrees
  FeatureGroups groups;  // normalised RMS per feature group (RmsByGroup)
  Calibration calibration;
  MatrixXd predicted;  // predict x D, normalised
  MatrixXd truth;      // predict x D, normalised
  MatrixXd variance;   // predict x D predictive variance, normalised (empty for the nearest neighbour)
  VectorXd frame_rms;  // predict: RMS of each predicted frame (normalised)
  // Model only: distance of each predicted frame's content to the nearest training content point
  // (a prediction that leaves the training latents shows it growing), and what inference and
  // extrapolation did.
  VectorXd latent_distance;
  InferredClip inferred;  // of the first member
  ExtrapolationSummary extrapolation;
  int members = 1;  // ensemble members that predicted
};

// The long-protocol case for a clip of `frames` feature rows (given / predict > 0 override the
// paper's lengths); Error(kConfig) when the clip is too short.
CaseSpec LongCase(const std::string& gait, int frames, int start, int given = 0, int predict = 0);
// `count` short-protocol cases (start frames uniform over those that leave room), seeded.
std::vector<CaseSpec> ShortCases(int frames, int count, unsigned seed, int given = 10, int predict = 20);

// raw_clip: all feature rows of the clip, raw feature units; errors, means and variances in `unit`.
CaseResult RunCase(const model::Ensemble& ensemble, const MatrixXd& raw_clip, const CaseSpec& c, Method method,
                   const PredictionOptions& options, const model::Normalisation& unit);
// One model, the clip in its normalised units, errors in them too.
CaseResult RunCase(const model::Model& model, const MatrixXd& clip, const CaseSpec& c, Method method,
                   const PredictionOptions& options);

// Normalised values and variances of `from` expressed in `to`: y_to = (y_from std_from + mean_from -
// mean_to) / std_to, v_to = v_from (std_from / std_to)^2, per dimension.
MatrixXd ConvertValues(const MatrixXd& y, const model::Normalisation& from, const model::Normalisation& to);
MatrixXd ConvertVariances(const MatrixXd& v, const model::Normalisation& from, const model::Normalisation& to);

double RmsNormalised(const MatrixXd& predicted, const MatrixXd& truth);
// FeatureGroups of a prediction (all NaN unless the layout is the 89-D one).
FeatureGroups RmsByGroup(const MatrixXd& predicted, const MatrixXd& truth);
// RMS in degrees over the 43 angle features (columns 0..42 of the 89-D layout; all columns for
// another layout), after undoing the normalisation.
double RmsDegrees(const model::Model& model, const MatrixXd& predicted, const MatrixXd& truth);
double RmsDegrees(const model::Normalisation& unit, const MatrixXd& predicted, const MatrixXd& truth);

}  // namespace mfgp::eval
