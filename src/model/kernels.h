// Factor kernels of the multifactor GP [WFH07 eq. 13-15], on expanded point matrices X (one row
// per training point, q columns), with their gradient contractions.
//
// For a scalar objective L with upstream matrix H = dL/dK (symmetric), the gradient helpers return
// dL/dX (rows of points) and dL/d(log hyperparameter) by the chain rule through K.
#pragma once

#include <Eigen/Core>
#include <string>

namespace mfgp::model {

using Eigen::MatrixXd;
using Eigen::VectorXd;

enum class KernelType { kLinear, kRbf };
const char* KernelName(KernelType type);
bool ParseKernel(const std::string& text, KernelType* type);

// Linear kernel k(x, x') = x^T x'  [WFH07 eq. 11, k_1(s, s') = s^T s'].
void LinearKernel(const MatrixXd& x, MatrixXd* k);
// dL/dX = (H + H^T) X = 2 H X for symmetric H.
void LinearKernelGradient(const MatrixXd& x, const MatrixXd& h, MatrixXd* dx);

// RBF kernel k(x, x') = exp(-gamma/2 |x - x'|^2)  [WFH07 eq. 4].
void RbfKernel(const MatrixXd& x, double gamma, MatrixXd* k);
// With A = H o K (elementwise; K the RBF matrix):
//   dL/dx_i = -2 gamma (x_i sum_j A_ij - (A X)_i)
//   dL/dlog(gamma) = gamma * sum_ij A_ij (-|x_i - x_j|^2 / 2)
//                  = -gamma (sum_i |x_i|^2 sum_j A_ij - sum_i x_i . (A X)_i)
// `a` is overwritten with H o K. Returns dL/dlog(gamma).
double RbfKernelGradient(const MatrixXd& x, double gamma, const MatrixXd& k, const MatrixXd& h, MatrixXd* a,
                         MatrixXd* dx);

// Cross-kernel between the rows of a (n x q) and of b (m x q): linear a b^T, or RBF
// exp(-gamma/2 |a_i - b_j|^2) [WFH07 eq. 4]; n x m.
MatrixXd CrossKernel(KernelType kernel, double gamma, const MatrixXd& a, const MatrixXd& b);

// dL/d(b) through a cross kernel B = k(a_i, b_j) (n x m) with upstream H = dL/dB: linear H^T A;
// RBF gamma (A'^T A - diag(colsum A') B) with A' = H o B  [WFH07 eq. 4]. `k` is B itself (RBF only).
MatrixXd CrossGradient(KernelType kernel, double gamma, const MatrixXd& a, const MatrixXd& b, const MatrixXd& k,
                       const MatrixXd& h);

// Both sides of a cross kernel B = k(a_i, b_j) (n x m, `k` is B) with upstream H = dL/dB: fills
// dL/da (n x q) and dL/db (m x q) (either may be null) and returns dL/dlog(gamma) (RBF; 0 linear).
//   linear: dL/da = H b, dL/db = H^T a
//   RBF, W = H o B: dL/da_i = -gamma (a_i sum_j W_ij - (W b)_i), dL/db_j = gamma ((W^T a)_j - b_j sum_i W_ij),
//   dL/dlog gamma = -gamma/2 sum_ij W_ij |a_i - b_j|^2   [WFH07 eq. 4]
double CrossGradients(KernelType kernel, double gamma, const MatrixXd& a, const MatrixXd& b, const MatrixXd& k,
                      const MatrixXd& h, MatrixXd* da, MatrixXd* db);

// The RBF case of CrossGradients from W = H o B directly (a product kernel's factors all share it).
double RbfCrossGradientsFromW(double gamma, const MatrixXd& a, const MatrixXd& b, const MatrixXd& w, MatrixXd* da,
                              MatrixXd* db);

// Squared distances |x_i - x_j|^2 (clamped at 0 against rounding).
void SquaredDistances(const MatrixXd& x, MatrixXd* d2);

}  // namespace mfgp::model
