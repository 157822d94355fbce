// The configuration of a multifactor GP model: which factors, which kernels, which dynamics, and
// how learning starts and stops. Read from JSON by io/config_json.h; every field has a documented
// default, and ValidateConfig / ValidateTrainOptions name the offending key by its path in the
// configuration format (e.g. "factors[0].dim", "noise.beta", "train.gradient_tolerance").
#pragma once

#include <string>
#include <vector>

#include "model/kernels.h"
#include "model/sparse.h"

namespace mfgp::model {

// What a factor's vectors are tied to (config key "tie"): "frame", one vector per frame (the
// content); "clip", one per training clip (a per-trial factor; a clip label named "clip" takes
// precedence, so a clip list can still group clips); or any other name, a clip label, one vector per
// value of that label (e.g. "subject").
struct Tie {
  enum class Kind { kFrame, kClip, kLabel };
  Kind kind = Kind::kFrame;
  std::string label;  // kLabel only

  static Tie Frame() { return {Kind::kFrame, ""}; }
  static Tie Clip() { return {Kind::kClip, ""}; }
  static Tie Label(std::string name) { return {Kind::kLabel, std::move(name)}; }
  static Tie Parse(const std::string& text);  // "frame", "clip" or a label
  std::string Name() const;                   // as written in a configuration
  bool is_content() const { return kind == Kind::kFrame; }
  bool operator==(const Tie& o) const { return kind == o.kind && label == o.label; }
  bool operator!=(const Tie& o) const { return !(*this == o); }
};

struct FactorConfig {
  std::string name;  // e.g. "subject", "gait", "content"
  Tie tie = Tie::Frame();
  KernelType kernel = KernelType::kRbf;
  int dim = 3;
  double gamma = 1.0;       // RBF inverse width, initial (or fixed) value
  bool learn_gamma = true;  // RBF only; prior p(gamma) ~ 1/gamma when learned [WFH07 sec. 3]
};

enum class DynamicsType { kNone, kGpdm, kCdm };
const char* DynamicsName(DynamicsType type);

// How the CDM's phases start and are held in the optimiser [WFH07 sec. 3 leaves both open].
//   kAngle  (mfgp 0.1, the paper configs): the rate is the least-squares slope of the unwrapped
//           angle in the first two principal components shared by every clip; held as dtheta.
//   kPeriod (the large-set configs): the rate is 2 pi over the clip's own cycle period
//           (autocorrelation), the sign and theta0 by circular regression on that shared angle;
//           held as the clip's whole phase advance (T - 1) dtheta, on theta0's scale. With 48
//           clips one plane no longer shows every cycle, and dtheta's gradient (about T times
//           theta0's) let L-BFGS's first steps throw the rates to aliases (docs/sparse.md).
enum class PhaseMethod { kAngle, kPeriod };
const char* PhaseMethodName(PhaseMethod method);

struct DynamicsConfig {
  DynamicsType type = DynamicsType::kNone;
  PhaseMethod phase = PhaseMethod::kAngle;  // CDM only
  // Weight of the dynamics log-likelihood: 1 for the GPDM; D/d for the B-GPDM [Urtasun et al.
  // 2006a]. weight_d_over_q = true means "D / content dimension" (set by "weight": "D/d").
  double weight = 1.0;
  bool weight_d_over_q = false;
  // GPDM dynamics kernel k(x, x') = a1 exp(-a2/2 |x - x'|^2) + a3 x^T x' + 1/a4 delta
  // [Wang et al. 2006, eq. 11]; initial (or fixed) values.
  double alpha[4] = {1.0, 1.0, 0.1, 100.0};
  bool learn_alpha = false;
  bool alpha_inverse_prior = true;  // p(alpha) ~ prod 1/alpha_i when learned [Wang et al. 2006]
};

// Content of GPDM variants and plain GPLVMs ("init.content"): PCA of the normalised features
// ("pca") or of the features with each clip's mean removed ("pca_clip_centred"), scaled to unit
// variance; or "phase" (the first two principal components' angle, as the CDM's phases).
enum class ContentInit { kPca, kPcaClipCentred, kPhase };
const char* ContentInitName(ContentInit v);
bool ParseContentInit(const std::string& text, ContentInit* v);
// Style vectors ("init.style"): "orthogonal" (value v starts at the unit vector e_v, needs values
// <= dim) or "svd" (principal directions of the per-value mean features); then the gauge.
enum class StyleInit { kOrthogonal, kSvd };
const char* StyleInitName(StyleInit v);
bool ParseStyleInit(const std::string& text, StyleInit* v);
// Where inducing inputs start ("approximation.init"): k-means centres or an evenly spaced subset.
enum class InducingInit { kKmeans, kSubset };
const char* InducingInitName(InducingInit v);
bool ParseInducingInit(const std::string& text, InducingInit* v);
// How mfgp-predict's inference weighs a new clip's given frames when asked for "auto"
// ("inference.likelihood"): kAuto (the joint conditional for the CDM, each frame's own density for
// the GPDM family; eval/inference.h), kJoint or kFrames.
enum class LikelihoodChoice { kAuto, kJoint, kFrames };
const char* LikelihoodChoiceName(LikelihoodChoice v);
bool ParseLikelihoodChoice(const std::string& text, LikelihoodChoice* v);

struct InitConfig {
  ContentInit content = ContentInit::kPca;
  StyleInit style = StyleInit::kOrthogonal;
  double noise = 0.01;  // std of the seeded random perturbation added to every latent at start
};

// Inducing-point approximation of the mapping GP and of the GPDM dynamics (sparse.h). "exact"
// is the paper's model. Each inducing point of the mapping has its own value of every factor (a
// row in the model's joint input space); the dynamics has its own inducing points in the content
// space. Both start from k-means centres of the training inputs ("kmeans") or an evenly spaced
// subset of them ("subset"), and are learned with the rest unless learn_inducing is false.
struct ApproximationConfig {
  Approximation type = Approximation::kExact;
  int inducing = 100;         // M of the mapping
  int dynamics_inducing = 0;  // M of the GPDM dynamics; 0: the same as `inducing`
  bool learn_inducing = true;
  InducingInit init = InducingInit::kKmeans;
  bool sparse() const { return type != Approximation::kExact; }
};

// Priors the paper does not have, to fix scales the likelihood leaves free (docs/model.md, "Scale
// priors"). 0 means the paper's choice.
//   w_log_sd:     log w_d ~ N(0, w_log_sd^2): the signal variance w_d^-2 of eq. 15 near the
//                 normalised data's variance 1 (the paper: uniform).
//   gamma_log_sd: a learned RBF gamma gets log gamma ~ N(log gamma_init, gamma_log_sd^2) on top of
//                 the paper's 1/gamma, i.e. a log-normal prior on gamma.
struct PriorConfig {
  double w_log_sd = 0.0;
  double gamma_log_sd = 0.0;
  bool any() const { return w_log_sd > 0 || gamma_log_sd > 0; }
};

struct ModelConfig {
  std::string name;
  std::string description;
  std::vector<FactorConfig> factors;
  DynamicsConfig dynamics;
  double beta = 100.0;     // initial noise precision (normalised features)
  bool learn_beta = true;  // prior p(beta) ~ 1/beta [WFH07 sec. 3]
  // Feature standard deviations below std_floor * (median standard deviation) are raised to it
  // before normalising, so nearly constant dimensions do not blow up.
  double std_floor = 0.05;
  PriorConfig priors;
  InitConfig init;
  ApproximationConfig approximation;
  LikelihoodChoice inference_likelihood = LikelihoodChoice::kAuto;  // "inference": {"likelihood"}

  // Index of the factor tied to "frame" (the content); -1 if none.
  int ContentFactor() const;
};

struct TrainOptions {
  int max_iterations = 5000;
  int restarts = 1;  // runs from perturbed starts (seeds seed, seed + 1, ...); the best is kept
  // Members of the trained model (1..restarts): the `ensemble` lowest final objectives of the
  // restarts, kept as one ensemble whose prediction is the equal mixture of theirs (ensemble.h).
  int ensemble = 1;
  unsigned seed = 1;
  int threads = 1;  // Eigen threads per restart
  int jobs = 1;     // restarts run at once (one thread each); jobs x threads <= cores
  double function_tolerance = 1e-9;
  double gradient_tolerance = 1e-6;
  double parameter_tolerance = 1e-10;
  int progress_every = 50;  // iterations between progress reports
};

// Error(kConfig) with the key's path as context when a value is out of range or inconsistent
// (finite, positive where it must be, one content factor, CDM content rbf of dim 2, ...).
void ValidateConfig(const ModelConfig& config);
void ValidateTrainOptions(const TrainOptions& options);

}  // namespace mfgp::model
