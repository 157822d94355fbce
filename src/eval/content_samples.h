// Monte Carlo future content of a GPDM [WFH07 eq. 16; Wang et al. 2006]: trajectories drawn from
// the dynamics GP's predictive, so that the uncertainty of the content itself reaches the poses.
//
// The dynamics x_{t+1} = h(x_t) + e, e ~ N(0, a4^-1 I), with h a GP (q independent outputs sharing
// the kernel k_X of DynamicsPosterior) conditioned on the training transitions and on the given
// clip's own (the posterior P0). A trajectory x_{g+1..g+P} from x_g is drawn ancestrally, each step
// from the predictive given P0 *and the trajectory's own earlier transitions* (one function h per
// trajectory, so a trajectory that revisits a region agrees with itself):
//   x_{t+1} | x_{0..t} ~ N(m, (v + a4^-1) I),
//   m = m0(x_t) + c^T Q^-1 r,   v = v0(x_t) - c^T Q^-1 c,
// where m0, v0 are P0's mean and variance at x_t, c = C0(A, x_t) is P0's posterior covariance
// between the trajectory's earlier inputs A = x_{0..t-1} and x_t, Q = C0(A, A) + a4^-1 I, and
// r = x_{1..t} - m0(A) [Rasmussen & Williams 2006, eq. 2.19-2.24 applied to the augmented set].
// Q's Cholesky factor L grows by one row per step: [u^T, sqrt(v + a4^-1)] with u = L^-1 c, and
// L^-1 r grows by the step's standard normal draw, so a step costs one solve with P0 (batched over
// the samples: O(n^2 S)) plus O(t n) per sample. This is the exact joint predictive of the
// trajectory (Girard et al. 2002 sample it with independent steps instead).
//
// A weighted dynamics term lambda L_X (the B-GPDM's lambda = D/q [Urtasun et al. 2006a]) raises
// each step's Gaussian density to the power lambda: same mean, variance (v + a4^-1) / lambda. The
// sampler draws from those steps (lambda = 1: the GPDM); the conditioning algebra (Q, L) is the
// GP's own.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "model/posterior.h"

namespace mfgp::eval {

// `samples` trajectories of `steps` rows each (steps x q), the first row x_{g+1}, from `start`
// (x_g, 1 x q), with dynamics weight `lambda` (> 0). Deterministic for a seed (std::mt19937_64,
// std::normal_distribution). Error(kUsage) for steps or samples < 1, lambda <= 0 or a start of the
// wrong width.
std::vector<Eigen::MatrixXd> SampleTrajectories(const model::DynamicsPosterior& dynamics,
                                                const Eigen::RowVectorXd& start, int steps, int samples,
                                                std::uint64_t seed, double lambda = 1.0);

}  // namespace mfgp::eval
