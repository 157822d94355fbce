// A multifactor GP model's state: configuration, training data, learned latent factors and
// hyperparameters [WFH07 sec. 2.3, 3].
//
// Kernel for output dimension d [WFH07 eq. 15, general form eq. 13-14]:
//   k_d(i, j) = w_d^-2 ( prod_f k_f(z_f(i), z_f(j)) + beta^-1 delta_ij )
// where z_f(i) is factor f's vector for training point i: the vector of the point's clip label
// value (tied factors, e.g. subject) or the point's own content vector (factor tied to "frame").
// With CDM dynamics the content is x_t = [cos theta_t, sin theta_t], theta_t = theta0 + t dtheta
// per clip.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "model/config.h"
#include "model/data.h"

namespace mfgp::model {

struct FactorState {
  std::vector<std::string> values;  // label values, in order of first appearance (tied factors)
  MatrixXd latent;                  // values x dim (tied), or N x dim (content)
  std::vector<int> index;           // per training point: row of `latent`
};

struct ClipPhase {
  double theta0 = 0.0;
  double dtheta = 0.0;
};

struct Hyperparameters {
  double beta = 100.0;
  std::vector<double> gamma;                 // per factor (RBF factors; 0 for linear)
  VectorXd w;                                // D output scales
  double alpha[4] = {1.0, 1.0, 0.1, 100.0};  // GPDM dynamics kernel
};

struct TrainSummary {
  std::string termination = "not trained";
  bool converged = false;
  bool interrupted = false;
  int iterations = 0;
  int evaluations = 0;
  double initial_objective = 0.0;
  double final_objective = 0.0;
  double seconds = 0.0;
  int restarts = 0;
  int best_restart = 0;
  unsigned seed = 0;
  int jitter_events = 0;
  double max_jitter = 0.0;
};

struct ProvenanceClip {
  std::string name, amc, asf, amc_sha256, asf_sha256;
  int first = 0, last = -1;
};

struct Provenance {
  int downsample = 1;
  std::string clip_list;
  std::string mfgp_version;
  std::vector<ProvenanceClip> clips;
};

struct Model {
  ModelConfig config;
  std::vector<std::string> feature_names;
  TrainingData data;
  std::vector<FactorState> factors;  // parallel to config.factors
  std::vector<ClipPhase> phases;     // per clip, CDM only
  Hyperparameters hyper;
  // Sparse models only (config.approximation): the mapping's M inducing inputs, one M x dim block
  // per factor (row i of every block together is inducing point i), and the GPDM's own inducing
  // inputs in the content space (M_X x ContentDim()).
  std::vector<MatrixXd> inducing;
  MatrixXd dynamics_inducing;
  TrainSummary summary;
  Provenance provenance;

  int content_factor() const { return config.ContentFactor(); }
  // Point matrix of factor f (N x dim): latent rows by index, or the CDM circle.
  MatrixXd Points(int f) const;
  // Content dimension used by the dynamics and the B-GPDM weight (2 for the CDM circle).
  int ContentDim() const;
  // The dynamics weight actually applied (1, a number, or D / ContentDim()).
  double DynamicsWeight() const;
};

// CDM content on the unit circle: x_t = [cos theta_t, sin theta_t], theta_t = theta0 + t dtheta,
// t = 0 .. length-1 for each clip [WFH07 sec. 3].
MatrixXd CircleContent(const std::vector<ClipPhase>& phases, const std::vector<ClipRows>& clips);

// Index of the factor named `name`, or -1.
int FindFactor(const ModelConfig& config, const std::string& name);

// The learned vector of a tied factor's value; Error(kModel) "factor 'subject' has no learned
// value 'zz' (learned: 02, 35, 08)" when the model does not know it.
VectorXd LearnedValue(const Model& model, int factor, const std::string& value);

// Seconds between the model's frames: CMU's 1/120 s times the training clips' downsampling.
double ModelFrameTime(const Model& model);

// Gauge of a linear factor (docs/model.md, "Scale gauge"): rows rescaled so that their mean squared norm
// is 1, s = sqrt(V) z / ||z||_F. Returns the scale applied.
double NormaliseGauge(MatrixXd* latent);

}  // namespace mfgp::model
