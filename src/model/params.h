// The flat parameter vector that L-BFGS optimises, as named slices of a Model.
//
// Order (slices present only when learned):
//   for each factor f, in configuration order:
//     "factor:<name>"  its latent vectors, row-major (values x dim, or N x dim for the content);
//                      for linear factors these are the unnormalised z of the gauge
//                      s = sqrt(V) z / ||z||_F (model.h, NormaliseGauge)
//     "phase"          instead, for CDM content: theta0 and dtheta per clip, or with
//                      "dynamics": {"phase": "period"} theta0 and (T - 1) dtheta for a clip of T
//                      frames (its whole phase advance, on theta0's scale; config.h PhaseMethod)
//   "log_beta"         log noise precision
//   "log_gamma:<name>" log RBF inverse width, per RBF factor with learn_gamma
//   "log_w"            log output scales w_d, D values
//   "log_alpha"        log GPDM dynamics hyperparameters a1..a4 (learn_alpha)
//   "inducing"         sparse models with learn_inducing: the mapping's inducing inputs, factor by
//                      factor, each block M x dim row-major (Model::inducing)
//   "dynamics_inducing" and the GPDM's, M_X x q row-major (Model::dynamics_inducing)
// Positive parameters live in log space.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/model.h"

namespace mfgp::model {

enum class SliceKind { kFactor, kPhase, kLogBeta, kLogGamma, kLogW, kLogAlpha, kInducing, kDynamicsInducing };

struct Slice {
  std::string name;  // as listed above, for reports
  int offset = 0;
  int size = 0;
  int factor = -1;  // factor index for factor/phase/gamma slices
  SliceKind kind = SliceKind::kFactor;
};

// What the phase slice holds dtheta times: T - 1 for a clip of T frames (at least 1) with
// PhaseMethod::kPeriod, else 1.
double PhaseScale(const ModelConfig& config, const ClipRows& clip);

class ParameterLayout {
 public:
  explicit ParameterLayout(const Model& model);

  int size() const { return size_; }
  const std::vector<Slice>& slices() const { return slices_; }
  // The slice holding flat index i (for finite-difference reports).
  const Slice& SliceAt(int i) const;
  // -1 when absent.
  int Offset(const std::string& name) const;

  Eigen::VectorXd Pack(const Model& model) const;
  // Writes the parameters into `model` (applying the gauge to linear factors).
  void Unpack(const Eigen::VectorXd& p, Model* model) const;

 private:
  std::vector<Slice> slices_;
  int size_ = 0;
};

}  // namespace mfgp::model
