// Inference of a new clip's hidden factors from its first frames, with the model fixed
// [WFH07 sec. 4.1]: maximise the joint posterior of the new unknowns (style vectors, content)
// given the observed frames and the training data.
//
// The objective is the model's own negative log posterior over the training set augmented by the
// new clip, as a function of the new unknowns only (the training part is a constant):
//   -log p(Y*, X* | Y, X, theta) = L_Y([Y; Y*], [X; X*]) - L_Y(Y, X)
//                                  + lambda (L_X(clips + new clip) - L_X(clips)),
// i.e. the exact joint Gaussian conditional of the new frames (not frame by frame), evaluated in
// O(N^2 k) per step from the training posterior (model/posterior.h, GpPosterior::ConditionalNll).
//
// Unknowns: one vector per tied factor (new by default; a factor may be fixed to a learned value,
// e.g. subject "08"), and the content: a latent trajectory (GPDM / no dynamics) or theta0, dtheta
// (CDM).
#pragma once

#include <ceres/first_order_function.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/model.h"
#include "model/posterior.h"

namespace mfgp::eval {

using model::MatrixXd;
using model::VectorXd;

// How the given frames' mapping likelihood is formed (InferenceOptions::likelihood).
//   kJoint:  the exact joint Gaussian conditional of all given frames given the training set
//            (GpPosterior::ConditionalNll), cross-covariances of the new frames included;
//   kFrames: the product of each frame's own predictive density given the training set,
//            prod_t N(y_t; mu(x_t, s, g), sigma^2(x_t, s, g) W^-2 + noise), the likelihood GPLVM
//            inference and GPDM tracking maximise for new poses [Lawrence 2005, sec. 6; Urtasun et
//            al. 2006a, eq. 6; Wang et al. 2008, sec. 5]. The new frames must then be explained
//            by the training poses through the style, not by a new function of their own: under
//            kJoint a style a little outside the training styles makes the new clip's mapping a
//            fresh GP that fits its given frames by itself (measured: ~700-1300 nats better than
//            any training style on every test clip), and its extrapolation overshoots.
enum class FramesLikelihood { kJoint, kFrames };
const char* FramesLikelihoodName(FramesLikelihood l);  // "joint", "frames"
bool ParseFramesLikelihood(const std::string& text, FramesLikelihood* l);

struct InferenceOptions {
  // Unset: kFrames for the GPDM family, kJoint for the CDM (Table 1 measured both ways, docs/results.md).
  std::optional<FramesLikelihood> likelihood;
  // Factor name -> learned label value to hold that factor at (instead of estimating a new vector).
  std::map<std::string, std::string> fixed;
  int max_iterations = 300;  // L-BFGS iterations per start, >= 1
  int starts = 0;            // 0: one start per training clip (its style, its nearest content); else at most this many
  double function_tolerance = 1e-9;  // >= 0
  // Screening: with refine > 0 (and fewer than the starts), every start runs screen_iterations,
  // and only the `refine` lowest objectives carry on to max_iterations in all; 0: every start
  // runs to max_iterations. Chosen on the validation clips (docs/model.md, "Inference"): 2 halves
  // the time of the six starts and predicts as well (B-GPDM+style, 4 fits: 1.012 / 1.003 against
  // 1.024 / 0.999; CDM 0.652 both).
  int refine = 2;
  int screen_iterations = 30;
  // Error(kUsage) naming the field ("InferenceOptions.max_iterations: must be >= 1").
  void Validate() const;
};

struct InferenceSummary {
  int starts = 0;                  // starts run
  int best_start = 0;              // 0-based index of the kept start
  int iterations = 0;              // of the kept start
  int evaluations = 0;             // objective evaluations over all starts
  double initial_objective = 0.0;  // of the kept start
  double objective = 0.0;          // final, of the kept start
  std::string likelihood;          // "joint" or "frames"
  std::string termination;         // Ceres's termination of the kept start
  int failed_starts = 0;           // starts whose solve failed (non-finite objective)
  model::JitterLog jitter;         // every factorisation of every evaluation
};

struct InferredClip {
  std::vector<VectorXd> factor_vectors;  // per factor (tied factors; empty for the content)
  MatrixXd content;                      // frames x dim (GPDM / none); CDM: the circle points
  double theta0 = 0.0, dtheta = 0.0;     // CDM
  InferenceSummary summary;
};

class InferenceObjective : public ceres::FirstOrderFunction {
 public:
  // y_new: frames x D in normalised units. The model must outlive the objective.
  InferenceObjective(const model::Model& model, const MatrixXd& y_new, const InferenceOptions& options);
  InferenceObjective(model::Model&&, const MatrixXd&, const InferenceOptions&) = delete;

  // Ceres interface: never throws; the reason of a failure is kept in last_error().
  bool Evaluate(const double* parameters, double* cost, double* gradient) const override;
  int NumParameters() const override { return num_parameters_; }
  double Evaluate(const VectorXd& p, VectorXd* gradient) const;  // throws Error

  // Parameter vector of a state, and back.
  VectorXd Pack(const InferredClip& state) const;
  InferredClip Unpack(const VectorXd& p) const;
  // Starting states (one per training clip, see InferenceOptions::starts).
  std::vector<InferredClip> Starts() const;

  const std::string& last_error() const { return last_error_; }
  const model::JitterLog& jitter() const { return jitter_; }
  int evaluations() const { return evaluations_; }

 private:
  const model::Model& model_;
  MatrixXd y_new_;
  InferenceOptions options_;
  FramesLikelihood likelihood_ = FramesLikelihood::kJoint;  // options_.likelihood or the model's default
  std::vector<int> free_offset_;       // per factor: offset of its free vector, -1 if fixed / content
  std::vector<VectorXd> fixed_value_;  // per factor: the fixed learned vector
  model::JitterLog setup_jitter_;
  model::MappingPosterior mapping_;                   // conditioned on the training frames
  std::optional<model::DynamicsPosterior> dynamics_;  // GPDM: on the training transitions
  int content_offset_ = 0;
  int num_parameters_ = 0;
  int frames_ = 0;
  mutable model::JitterLog jitter_;
  mutable std::string last_error_;
  mutable int evaluations_ = 0;
};

// The likelihood inference uses for `model` when InferenceOptions::likelihood is unset: the
// model config's "inference": {"likelihood"} when it names one, else joint for the CDM and frames
// for the GPDM family.
FramesLikelihood DefaultFramesLikelihood(const model::Model& model);

// Several starts, L-BFGS each, the best kept. Error(kModel) when the features do not fit the model
// (dimension) or a fixed label is unknown; Error(kNumeric) when every start fails.
InferredClip InferClip(const model::Model& model, const MatrixXd& y_new_normalised, const InferenceOptions& options);

}  // namespace mfgp::eval
