// The negative log posterior of a multifactor GP model as a ceres::FirstOrderFunction
// [WFH07 sec. 3]:
//
//   L = L_Y (gplvm.h)                          mapping likelihood over all D outputs (exact, or
//                                              with inducing points: SparseMappingTerm)
//     + lambda L_X (dynamics.h)                GPDM dynamics; lambda = 1 (GPDM) or D/q (B-GPDM)
//     + log beta + sum_f log gamma_f           prior p(beta, gamma) ~ (beta gamma)^-1
//     + sum_k log a_k                          GPDM hyperparameter prior, when learned with it
// Sparse models use SparseMappingTerm and SparseGpdmTerm (sparse.h) with the same priors; their
// inducing inputs have a uniform prior. Everything else has a uniform prior. CDM content is a deterministic function of
// the per-clip phases, so it has no dynamics term. Linear factors go through the scale gauge (params.h). Parameters:
// ParameterLayout order (params.h).
#pragma once

#include <ceres/first_order_function.h>

#include <string>
#include <vector>

#include "core/collective.h"
#include "core/split_sum.h"
#include "model/dynamics.h"
#include "model/gplvm.h"
#include "model/model.h"
#include "model/params.h"

namespace mfgp::model {

struct ObjectiveTerms {
  double mapping = 0.0;
  double dynamics = 0.0;  // weighted
  double prior = 0.0;
  double total() const { return mapping + dynamics + prior; }
};

// One rank's share of an evaluation shared by several processes (model/shared_training.h): its
// clips [first_clip, end_clip) of data.clips, contiguous, so its frames are contiguous rows. Their
// normalised feature rows are the model's data.y rows, or `own_y` when the rank holds only its own
// (io::LoadTrainingShare: the model's data then has the clips' rows and labels and no feature rows).
struct ObjectiveShare {
  Collective* collective = nullptr;
  int first_clip = 0;
  int end_clip = 0;
  const Eigen::MatrixXd* own_y = nullptr;
};

class MfgpObjective : public ceres::FirstOrderFunction {
 public:
  // `model` fixes the structure (configuration, data, factor indices, fixed hyperparameters);
  // its learnable values are overwritten from the parameter vector at each evaluation.
  // With a share (sparse models only; Error(kConfig) otherwise) each rank evaluates the terms of its
  // own clips and the sum over the ranks is returned on the root: the value, the terms and the
  // whole gradient, equal to the last bit to one process's (split-independent sums,
  // core/split_sum.h; each latent's gradient comes from the rank that owns its frame). On the
  // other ranks the returned value and gradient are unspecified, and the finiteness checks are
  // the root's. A sparse model in one process is evaluated clip by clip the same way.
  // On the root, Evaluate first tells the other ranks to evaluate at the same point
  // (shared_training.h, AnnounceEvaluation); they call EvaluateShare.
  explicit MfgpObjective(const Model& model, const ObjectiveShare* share = nullptr);

  // Ceres interface: never throws; a failure (non-finite value, failed Cholesky) returns false
  // and is kept in last_error().
  bool Evaluate(const double* parameters, double* cost, double* gradient) const override;
  int NumParameters() const override { return layout_.size(); }

  // Throws Error on failure. gradient may be null.
  double Evaluate(const Eigen::VectorXd& p, Eigen::VectorXd* gradient, ObjectiveTerms* terms) const;
  // This rank's part of a shared evaluation, without announcing it (the other ranks' side).
  double EvaluateShare(const Eigen::VectorXd& p, Eigen::VectorXd* gradient, ObjectiveTerms* terms) const;

  const ParameterLayout& layout() const { return layout_; }
  const std::string& last_error() const { return last_error_; }
  const JitterLog& jitter() const { return jitter_; }
  int evaluations() const { return evaluations_; }

 private:
  // An exact model's gradient in layout order from the terms' gradients and the priors'.
  void Assemble(const MappingGradient& mg, const MatrixXd& d_content, const double d_log_alpha[4],
                const std::vector<double>& d_log_gamma_prior, const Eigen::VectorXd& p,
                Eigen::VectorXd* gradient) const;

  // The sparse terms over this rank's clips and their sum over every rank (core/split_sum.h): the
  // terms' values into t and, with a gradient, its every entry but the priors', on the root.
  void EvaluateSparse(const std::vector<MatrixXd>& points, const std::vector<KernelType>& kernels,
                      Eigen::VectorXd* gradient, ObjectiveTerms* t) const;
  // One clip's (block >= 0, of this rank's) or the statistics' (block -1) gradient entries: the
  // shared slices' into `shared` (in layout order), the clip's own into `own`.
  void AssembleSparse(int block, const MappingGradient& mg, const DynamicsPart* dynamics, double* shared,
                      Eigen::VectorXd* own) const;
  // The priors' gradient and the linear factors' gauge, on the summed gradient of a sparse model.
  void AddPriorsAndGauge(const std::vector<double>& d_log_gamma_prior, const Eigen::VectorXd& p,
                         Eigen::VectorXd* gradient) const;

  ParameterLayout layout_;
  mutable Model work_;
  ObjectiveShare share_;
  bool shared_ = false;
  std::vector<ClipRows> own_clips_;  // this rank's clips (every clip in one process)
  int first_clip_ = 0;
  Eigen::Index first_row_ = 0, rows_ = 0;
  MatrixXd own_y_;                  // shared: this rank's rows of Y
  std::vector<RowBlock> blocks_;    // own_clips_ as rows of this rank's frames
  std::vector<bool> shared_slice_;  // per layout slice: summed over the clips (else a clip's own)
  mutable SplitSum sum_;
  mutable std::vector<double> totals_;
  mutable std::vector<MappingPart> mapping_parts_;
  mutable MappingPart mapping_root_;
  mutable std::vector<DynamicsPart> dynamics_parts_;
  mutable DynamicsPart dynamics_root_;
  mutable MappingTerm mapping_;
  mutable SparseMappingTerm sparse_mapping_;
  mutable GpdmTerm gpdm_;
  mutable SparseGpdmTerm sparse_gpdm_;
  mutable JitterLog jitter_;
  mutable std::string last_error_;
  mutable int evaluations_ = 0;
};

}  // namespace mfgp::model
