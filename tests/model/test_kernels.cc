#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <random>

#include "core/error.h"
#include "model/kernels.h"
#include "model/linalg.h"
#include "support/fd_check.h"
#include "support/random.h"

using namespace mfgp;
using namespace mfgp::model;
using mfgp::testing::CheckGradient;
using mfgp::testing::RandomMatrix;

namespace {

MatrixXd RandomSymmetric(int n, std::mt19937& rng) {
  const MatrixXd a = RandomMatrix(n, n, rng);
  return 0.5 * (a + a.transpose());
}

// L(x, log gamma) = sum_ij H_ij K_ij for a fixed symmetric H: its gradient is the contraction.
Eigen::VectorXd Flatten(const MatrixXd& x, double extra) {
  Eigen::VectorXd v(x.size() + 1);
  v.head(x.size()) = Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
  v[x.size()] = extra;
  return v;
}

}  // namespace

TEST_CASE("linear kernel gradient matches central differences", "[grad][kernel]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    const MatrixXd x = RandomMatrix(7, 3, rng);
    const MatrixXd h = RandomSymmetric(7, rng);
    auto f = [&](const Eigen::VectorXd& v) {
      const MatrixXd xv = Eigen::Map<const MatrixXd>(v.data(), 7, 3);
      MatrixXd k;
      LinearKernel(xv, &k);
      return h.cwiseProduct(k).sum();
    };
    MatrixXd dx;
    LinearKernelGradient(x, h, &dx);
    const auto r = CheckGradient(f, Flatten(x, 0).head(21), Flatten(dx, 0).head(21));
    INFO(r.report);
    CHECK(r.max_relative_error < 1e-6);
  }
}

TEST_CASE("RBF kernel gradient (points and log gamma) matches central differences", "[grad][kernel]") {
  std::mt19937 rng(12);
  for (double gamma : {0.3, 1.0, 4.0}) {
    const MatrixXd x = RandomMatrix(8, 2, rng);
    const MatrixXd h = RandomSymmetric(8, rng);
    auto f = [&](const Eigen::VectorXd& v) {
      const MatrixXd xv = Eigen::Map<const MatrixXd>(v.data(), 8, 2);
      MatrixXd k;
      RbfKernel(xv, std::exp(v[16]), &k);
      return h.cwiseProduct(k).sum();
    };
    MatrixXd k, a, dx;
    RbfKernel(x, gamma, &k);
    const double dlg = RbfKernelGradient(x, gamma, k, h, &a, &dx);
    const auto r = CheckGradient(f, Flatten(x, std::log(gamma)), Flatten(dx, dlg));
    INFO("gamma " << gamma << "\n" << r.report);
    CHECK(r.max_relative_error < 1e-6);
  }
}

TEST_CASE("product kernels: symmetric, positive definite with noise, L L^T = K", "[kernel][linalg]") {
  std::mt19937 rng(13);
  const MatrixXd s = RandomMatrix(30, 3, rng);
  const MatrixXd x = RandomMatrix(30, 3, rng);
  MatrixXd ks, kx;
  LinearKernel(s, &ks);
  RbfKernel(x, 1.0, &kx);
  MatrixXd k = ks.cwiseProduct(kx);
  k.diagonal().array() += 0.01;
  CHECK((k - k.transpose()).cwiseAbs().maxCoeff() < 1e-14);
  MatrixXd l = k;
  JitterLog log;
  CHECK(FactoriseWithJitter(&l, &log) == 0.0);
  CHECK(log.events == 0);
  const MatrixXd lower = l.triangularView<Eigen::Lower>();
  CHECK((lower * lower.transpose() - k).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("inverse from the Cholesky factor, at sizes around the recursion block", "[linalg]") {
  std::mt19937 rng(14);
  for (int n : {1, 5, 64, 65, 130, 257}) {
    const MatrixXd a = RandomMatrix(n, n, rng);
    MatrixXd k = a * a.transpose() + n * MatrixXd::Identity(n, n);
    MatrixXd l = k;
    FactoriseWithJitter(&l, nullptr);
    MatrixXd inv;
    InverseFromFactor(l, &inv);
    INFO("n = " << n);
    CHECK((inv * k - MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff() < 1e-10);
    CHECK((inv - inv.transpose()).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(LogDetFromFactor(l) ==
          Approx(k.partialPivLu().matrixLU().diagonal().array().abs().log().sum()).epsilon(1e-10));
  }
}

TEST_CASE("jitter escalates on a singular matrix, and fails clearly on an indefinite one", "[linalg]") {
  MatrixXd k = MatrixXd::Ones(6, 6);  // rank 1
  JitterLog log;
  const double j = FactoriseWithJitter(&k, &log);
  CHECK(j > 0.0);
  CHECK(log.events == 1);
  CHECK(log.max_relative_jitter >= 1e-8);
  CHECK(log.max_relative_jitter <= 1e-3);
  MatrixXd bad = -MatrixXd::Identity(4, 4);
  CHECK_THROWS_WITH(FactoriseWithJitter(&bad, &log),
                    Catch::Matchers::Contains("Cholesky factorisation failed even with jitter 1e-3"));
  MatrixXd nan = MatrixXd::Identity(3, 3);
  nan(1, 1) = std::nan("");
  CHECK_THROWS_WITH(FactoriseWithJitter(&nan, &log), Catch::Matchers::Contains("kernel matrix is not finite"));
}
