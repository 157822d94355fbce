// Analytic multiple-step-ahead prediction of a GPDM by exact moment matching [Girard, Rasmussen,
// Quinonero-Candela & Murray-Smith, NIPS 2002, "Gaussian process priors with uncertain inputs:
// application to multiple-step ahead time series forecasting", sec. 2-3]: the future content is
// one Gaussian N(m_t, S_t) per frame, and the poses the mapping's exact mean and variance under it.
//
// A GP f with kernel k, weights b = K^-1 Y and posterior solve K^-1 (gp().Solve), at an uncertain
// input x ~ N(m, S), the law of total expectation and variance over x (the Gaussian approximation of
// Girard et al. 2002, whose equation numbers are not cited here: the formulas below were derived
// for this kernel and are tested against Monte Carlo, tests/eval/test_moment_matching.cc):
//   E[f_a(x)]          = l^T b_a,                         l_i   = E[k(x, x_i)]
//   Cov[f_a(x), f_b(x)] = b_a^T L b_b - E[f_a] E[f_b] + delta_ab E[sigma^2(x)],
//   E[sigma^2(x)]       = E[k(x, x)] - tr(K^-1 L),         L_ij = E[k(x, x_i) k(x, x_j)]
// The expectations of k(x, x') = a1 exp(-g/2 |x - x'|^2) + a3 x^T x' (the dynamics kernel [Wang et
// al. 2006, eq. 11]; the mapping's RBF or linear content kernel with a1 = 1 or a3 = 1), with
// u_i = m - x_i, P = (S + I/g)^-1 and z_ij = (x_i + x_j) / 2:
//   E[exp(-g/2 |x - x_i|^2)]     = r_i = |I + g S|^-1/2 exp(-u_i^T P u_i / 2)
//   E[exp(-g/2 |x - x_i|^2) x]   = r_i mu_i,  mu_i = m + S P (x_i - m)
//   E[rbf_i rbf_j]               = |I + 2 g S|^-1/2 exp(-g/4 |x_i - x_j|^2) exp(-(m - z_ij)^T (S + I/(2g))^-1 (m -
//   z_ij) / 2) E[x^T x_i x^T x_j]           = x_i^T (S + m m^T) x_j E[k(x, x)]                   = a1 + a3 (tr S + m^T
//   m)
// (the RBF terms are Gaussian integrals of products of Gaussians [Rasmussen & Williams 2006, eq.
// A.7]; the linear terms the first and second moments of a Gaussian).
//
// Each step treats x_t as independent of the function that maps it (Girard's approximation): unlike
// the sampled trajectories (content_samples.h) a trajectory does not condition on its own earlier
// transitions. The B-GPDM's dynamics weight lambda tempers each step's noise as in the sampler:
// E[sigma^2] + a4^-1 becomes (E[sigma^2] + a4^-1) / lambda.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/posterior.h"

namespace mfgp::eval {

struct GaussianInput {
  Eigen::VectorXd mean;  // q
  Eigen::MatrixXd cov;   // q x q, symmetric positive semi-definite
};

// l, L and E[k(x, x)] above for the rows x_i of `points` (n x q), without noise.
struct KernelExpectations {
  Eigen::VectorXd l;   // n
  Eigen::MatrixXd ll;  // n x n
  double self = 0.0;
};
KernelExpectations RbfLinearExpectations(const Eigen::MatrixXd& points, double a1, double gamma, double a3,
                                         const GaussianInput& x);

// The content x_{g+1} .. x_{g+steps} from the point x_g = start (1 x q), one Gaussian per step.
// Error(kNumeric) when a covariance is not finite.
std::vector<GaussianInput> MomentTrajectory(const model::Model& model, const model::DynamicsPosterior& dynamics,
                                            const Eigen::RowVectorXd& start, int steps, double lambda);

// The poses at each content Gaussian with the style fixed: mean (k x D) and the latent function's
// variance (k x D; the noise is the mapping's own, in `noise`). Error(kUsage) for a model whose
// content kernel is neither RBF nor linear.
model::Posterior MappingMoments(const model::Model& model, const model::MappingPosterior& mapping,
                                const std::vector<Eigen::VectorXd>& style, const std::vector<GaussianInput>& content);

}  // namespace mfgp::eval
