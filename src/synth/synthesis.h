// Synthesis of new motions from a trained model [WFH07 sec. 4.2].
//
// Styles: every tied factor (subject, gait, ...) gets, per output frame, a vector that is a learned
// value, a sample of the Gaussian fitted to the learned values, or a linear interpolation between
// two learned values over a frame span (a transition).
// Content:
//   CDM:  theta_{j+1} = theta_j + r dtheta(s_j, g_j), x_j = [cos theta_j, sin theta_j], with
//         dtheta from the bilinear step model (or given) and r = output frame time / model frame
//         time, so the motion is sampled at the output rate from the model's continuous phase.
//   GPDM: x_{k+1} = k_X(x_k, X_in)^T K_X^-1 X_out (mean prediction of the dynamics GP [Wang et al.
//         2006]) from the first content point of a training clip, at the model's rate; output
//         frames take the content linearly interpolated at their time.
// Poses are the GP posterior mean at (style_j, x_j) [WFH07 eq. 6], un-normalised; velocity
// features (per model frame) are rescaled to per output frame by r.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "model/linalg.h"
#include "model/model.h"
#include "model/posterior.h"
#include "synth/hull.h"
#include "synth/step_model.h"

namespace mfgp::synth {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Maximum-likelihood Gaussian of the learned values of a factor (rows of `values`): mean and
// covariance (1/n); samples mean + V diag(sqrt(lambda)) z, z ~ N(0, I), from the eigen-
// decomposition (the covariance of 3 vectors is singular, so no Cholesky).
struct StyleGaussian {
  VectorXd mean;
  MatrixXd covariance;
  VectorXd Sample(std::mt19937_64* rng) const;
};
StyleGaussian FitStyleGaussian(const MatrixXd& values);

// How sampled styles are drawn (SynthesisRequest::sample_within).
enum class SampleWithin {
  kHull,      // a convex combination of the learned values, weights uniform on the simplex
              // (Dirichlet(1, ..., 1)): inside their convex hull, where [WFH07 sec. 4.2] finds
              // "convex combinations of styles produce reasonable motions"
  kGaussian,  // the paper's: the maximum-likelihood Gaussian of the learned values (StyleGaussian)
  kRange,     // the paper's Gaussian, redrawn (up to 1000 times) while the bilinear dtheta of the
              // sampled styles lies outside the learned range widened by `dtheta_margin` (CDM)
};

struct StyleChoice {
  // kMean: the mean of the learned vectors (the default of a factor tied to "clip").
  enum class Kind { kLearned, kSampled, kTransition, kMean };
  Kind kind = Kind::kLearned;
  std::string value;       // kLearned; kTransition: from
  std::string to;          // kTransition
  int start = 0, end = 0;  // kTransition: output frames; value up to start, `to` from end on
};

// The longest motion one request makes: 100000 frames (55 minutes at 30 Hz, 14 at 120 Hz).
inline constexpr int kMaxFrames = 100000;

struct SynthesisRequest {
  std::map<std::string, StyleChoice> styles;  // by factor name; one for every tied factor (a factor
                                              // tied to "clip" may be left out: kMean)
  int frames = 0;                             // output frames, 2..kMaxFrames
  double frame_time = 0;                      // seconds; 0 = the model's
  unsigned seed = 1;                          // for sampled styles
  // CDM: |dtheta| in radians per model frame, in the learned direction of the phase; the velocity
  // features scale by |dtheta| / |dtheta_step| (faster cadence, same stride). Default: the step
  // model's dtheta at each frame's style.
  std::optional<double> dtheta;
  double theta0 = 0;                                 // CDM start phase
  std::string start_clip;                            // GPDM: start at this training clip ("" = chosen)
  bool remove_vertical_drift = true;                 // see Synthesis::vertical_drift
  SampleWithin sample_within = SampleWithin::kHull;  // for kSampled styles
  double dtheta_margin = 0.1;  // kRange: |dtheta| within [lo (1 - margin), hi (1 + margin)] of the learned
  // kHull: per factor, a group per learned value (model.factors[f].values order; gait_modes.h
  // ModeGroups: 0 walk, 1 run). One group is chosen per motion: that of a grouped factor's learned
  // value when one is requested, else that of a learned value of the first sampled grouped factor
  // drawn uniformly; every sampled grouped factor then blends only its values of that group. Empty:
  // every sample blends all the learned values.
  std::map<std::string, std::vector<int>> hull_groups;
  // kHull with hull_groups: the group to blend (e.g. a redraw's: the first draw's group), instead of
  // choosing one as above; -1: choose.
  int hull_group = -1;
  // Error(kUsage) naming the problem.
  void Validate(const model::Model& model) const;
  bool HasSampledStyle() const;  // some factor's choice is kSampled
};

struct Synthesis {
  MatrixXd features;            // (frames - 1) x D raw feature units, per output frame
  MatrixXd content;             // (frames - 1) x content dim
  std::vector<MatrixXd> style;  // per factor: (frames - 1) x dim (empty for the content)
  VectorXd dtheta;              // CDM: per feature row, radians per model frame
  double frame_time = 0, model_frame_time = 0;
  std::optional<BilinearStepModel> step_model;
  std::map<std::string, std::string> nearest;  // per tied factor: nearest learned value at row 0
  std::string start_clip;                      // GPDM
  std::vector<std::string> warnings;           // e.g. a sampled style whose dtheta is far outside the learned range
  std::map<std::string, double>
      hull_distance;         // per tied factor: HullDistance of its row-0 vector to the learned values
  int rejected_samples = 0;  // SampleWithin::kRange: draws refused before the one used
  // kHull: per sampled factor, the learned values its convex weights range over.
  std::map<std::string, std::vector<std::string>> blended;
  int hull_group = -1;  // the group of request.hull_groups chosen (-1: none)
  // CDM: the learned |dtheta| range of the training clips (radians per model frame; signed as the
  // model's phase direction, lo closer to 0).
  double learned_dtheta_lo = 0, learned_dtheta_hi = 0;
  // Vertical drift: the root's height integrates the predicted vertical velocity, whose mean over
  // a gait cycle is not exactly 0 (GP regression error), so the figure would rise or sink.
  // Removed (request.remove_vertical_drift): CDM subtracts the cycle mean of the vertical velocity
  // at each row's style (64 phases); GPDM subtracts its moving average over one cycle of the content
  // (analysis::CyclePeriod; the whole motion when no cycle is found). The height change
  // it removed over the whole motion, in metres:
  double vertical_drift = 0;
  bool vertical_drift_removed = false;
  model::JitterLog jitter;  // factorisations of the mapping and dynamics posteriors
};

// The motion's feature rows; decoding them (mocap::DecodeFeatures) gives `frames` frames.
Synthesis Synthesise(const model::Model& model, const SynthesisRequest& request);

// The mapping's inputs of rows [begin, begin + n) of a synthesis: per factor, its style rows or the
// content rows.
model::Inputs RowInputs(const model::Model& model, const Synthesis& synthesis, int begin, int n);

// Nearest learned value of factor f to vector v (Euclidean).
std::string NearestValue(const model::Model& model, int factor, const VectorXd& v);

}  // namespace mfgp::synth
