// Dense linear algebra of the GP terms: Cholesky with a checked status and an explicit jitter
// policy, log-determinants from the factor, and the inverse the gradients need.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace mfgp::model {

// Jitter policy: factorise K as is; if the Cholesky fails, add j I with j = 1e-8 * mean(diag K)
// and retry, multiplying j by 10 each time, at most 6 times (up to 1e-3 * mean(diag K)). Every
// jitter used is counted here (and reported by the training summary); after the last failure
// Error(kNumeric) is thrown.
struct JitterLog {
  int events = 0;
  double max_relative_jitter = 0.0;
  void Add(const JitterLog& other) {
    events += other.events;
    if (other.max_relative_jitter > max_relative_jitter) max_relative_jitter = other.max_relative_jitter;
  }
};

// Factorises `k` in place (lower triangle holds L on return). Returns the jitter added.
double FactoriseWithJitter(Eigen::MatrixXd* k, JitterLog* log);

// log |K| = 2 sum_i log L_ii.
double LogDetFromFactor(const Eigen::MatrixXd& l);

// K^-1 from the lower Cholesky factor in `l` (the gradient of log|K| needs all of K^-1, so here an
// explicit inverse is the point, not a shortcut): L^-1 by a blocked triangular inversion, then
// L^-T L^-1. `inverse` may not alias `l`. With lower_only, only the lower triangle is written.
void InverseFromFactor(const Eigen::MatrixXd& l, Eigen::MatrixXd* inverse, bool lower_only = false);

// Solves K X = B in place with the factor in `l`.
void SolveWithFactor(const Eigen::MatrixXd& l, Eigen::MatrixXd* b);

}  // namespace mfgp::model
