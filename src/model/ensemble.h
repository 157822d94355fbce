// An ensemble of MAP fits: several trained models of one configuration on one training set (the
// lowest final objectives of a training's restarts, model/train.h). The MAP objective of the GPDM
// family has many optima of similar value that predict differently (docs/results.md, "Ensembles"),
// so one fit is one draw; the ensemble's prediction is the equal-weight mixture of its members'
// predictive Gaussians (eval/mixture.h). Members are sorted by final objective, lowest first; the
// first is the MAP estimate, and what synthesis and the plots use.
#pragma once

#include <string>
#include <vector>

#include "model/model.h"

namespace mfgp::model {

// A per-feature factor on the predictive variance, fitted on held-out clips (eval/variance_scale.h):
// a prediction's variance of feature d is multiplied by factors[d]; the mean is unchanged. Empty
// factors: the variance as the model predicts it.
struct VarianceScale {
  VectorXd factors;
  std::string fitted_on;  // what it was fitted on (clip list, protocol, number of clips), for the reader
  long values = 0;        // predicted values it was fitted from, per feature
  bool present() const { return factors.size() > 0; }
};

struct Ensemble {
  std::vector<Model> members;
  VarianceScale variance_scale;  // of the ensemble's mixture; none unless fitted

  int size() const { return static_cast<int>(members.size()); }
  const Model& best() const { return members.front(); }
};

// An ensemble of `members` (at least one), sorted by final objective (stable). Error(kModel)
// naming the member when they do not share the configuration's name, the feature layout, the
// normalisation and the training set's size: members of one ensemble are fits of one problem.
Ensemble MakeEnsemble(std::vector<Model> members);

}  // namespace mfgp::model
