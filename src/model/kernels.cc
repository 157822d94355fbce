#include "model/kernels.h"

namespace mfgp::model {

const char* KernelName(KernelType type) { return type == KernelType::kLinear ? "linear" : "rbf"; }

bool ParseKernel(const std::string& text, KernelType* type) {
  if (text == "linear") {
    *type = KernelType::kLinear;
  } else if (text == "rbf") {
    *type = KernelType::kRbf;
  } else {
    return false;
  }
  return true;
}

void LinearKernel(const MatrixXd& x, MatrixXd* k) { k->noalias() = x * x.transpose(); }

void LinearKernelGradient(const MatrixXd& x, const MatrixXd& h, MatrixXd* dx) { dx->noalias() = 2.0 * (h * x); }

MatrixXd CrossKernel(KernelType kernel, double gamma, const MatrixXd& a, const MatrixXd& b) {
  if (kernel == KernelType::kLinear) return a * b.transpose();
  MatrixXd d2 = -2.0 * a * b.transpose();
  d2.colwise() += a.rowwise().squaredNorm();
  d2.rowwise() += b.rowwise().squaredNorm().transpose();
  return (-0.5 * gamma * d2.cwiseMax(0.0).array()).exp().matrix();  // [WFH07 eq. 4]
}

MatrixXd CrossGradient(KernelType kernel, double gamma, const MatrixXd& a, const MatrixXd& b, const MatrixXd& k,
                       const MatrixXd& h) {
  if (kernel == KernelType::kLinear) return h.transpose() * a;
  const MatrixXd w = h.cwiseProduct(k);
  const VectorXd col = w.colwise().sum().transpose();
  return gamma * (w.transpose() * a - (b.array().colwise() * col.array()).matrix());
}

double CrossGradients(KernelType kernel, double gamma, const MatrixXd& a, const MatrixXd& b, const MatrixXd& k,
                      const MatrixXd& h, MatrixXd* da, MatrixXd* db) {
  if (kernel == KernelType::kLinear) {
    if (da != nullptr) da->noalias() = h * b;
    if (db != nullptr) db->noalias() = h.transpose() * a;
    return 0.0;
  }
  return RbfCrossGradientsFromW(gamma, a, b, h.cwiseProduct(k), da, db);
}

double RbfCrossGradientsFromW(double gamma, const MatrixXd& a, const MatrixXd& b, const MatrixXd& w, MatrixXd* da,
                              MatrixXd* db) {
  const VectorXd row = w.rowwise().sum();
  const VectorXd col = w.colwise().sum().transpose();
  const MatrixXd wb = w * b;
  if (da != nullptr) *da = -gamma * (a.array().colwise() * row.array() - wb.array()).matrix();
  if (db != nullptr) {
    db->noalias() = w.transpose() * a;
    *db = gamma * (*db - (b.array().colwise() * col.array()).matrix());
  }
  // sum_ij W_ij |a_i - b_j|^2 = sum_i row_i |a_i|^2 + sum_j col_j |b_j|^2 - 2 sum_i a_i . (W b)_i
  const double s =
      row.dot(a.rowwise().squaredNorm()) + col.dot(b.rowwise().squaredNorm()) - 2.0 * a.cwiseProduct(wb).sum();
  return -0.5 * gamma * s;
}

void SquaredDistances(const MatrixXd& x, MatrixXd* d2) {
  const VectorXd sq = x.rowwise().squaredNorm();
  d2->noalias() = -2.0 * (x * x.transpose());
  d2->colwise() += sq;
  d2->rowwise() += sq.transpose();
  *d2 = d2->cwiseMax(0.0);
  d2->diagonal().setZero();
}

void RbfKernel(const MatrixXd& x, double gamma, MatrixXd* k) {
  SquaredDistances(x, k);
  // k_ij = exp(-gamma/2 |x_i - x_j|^2)  [WFH07 eq. 4]
  *k = (-0.5 * gamma * k->array()).exp().matrix();
}

double RbfKernelGradient(const MatrixXd& x, double gamma, const MatrixXd& k, const MatrixXd& h, MatrixXd* a,
                         MatrixXd* dx) {
  *a = h.cwiseProduct(k);
  const VectorXd row_sum = a->rowwise().sum();
  const MatrixXd ax = (*a) * x;
  *dx = -2.0 * gamma * (x.array().colwise() * row_sum.array() - ax.array()).matrix();
  const double s1 = row_sum.dot(x.rowwise().squaredNorm());
  const double s2 = x.cwiseProduct(ax).sum();
  return -gamma * (s1 - s2);
}

}  // namespace mfgp::model
