#include <catch2/catch.hpp>
#include <random>

#include "model/dynamics.h"
#include "model/gplvm.h"
#include "model/model.h"
#include "support/fd_check.h"
#include "support/random.h"

using namespace mfgp::model;
using mfgp::testing::CheckGradient;

using mfgp::testing::RandomMatrix;

TEST_CASE("GPLVM mapping term: gradient of every input matches central differences", "[grad][gplvm]") {
  std::mt19937 rng(21);
  const int n = 12, d = 4;
  const std::vector<KernelType> kernels = {KernelType::kLinear, KernelType::kRbf, KernelType::kRbf};
  const std::vector<int> dims = {2, 3, 2};
  for (int trial = 0; trial < 3; ++trial) {
    const MatrixXd y = RandomMatrix(n, d, rng);
    // Flat vector: points of each factor (col-major), log gamma (2 RBF factors), log beta, log w.
    std::vector<MatrixXd> points;
    Eigen::VectorXd v(0);
    auto append = [&](const Eigen::VectorXd& more) {
      Eigen::VectorXd w(v.size() + more.size());
      w << v, more;
      v = w;
    };
    for (int dim : dims) {
      points.push_back(RandomMatrix(n, dim, rng));
      append(Eigen::Map<const Eigen::VectorXd>(points.back().data(), points.back().size()));
    }
    const double log_gamma1 = std::log(0.5 + trial), log_gamma2 = std::log(1.5), log_beta = std::log(20.0);
    append((Eigen::VectorXd(3) << log_gamma1, log_gamma2, log_beta).finished());
    append(RandomMatrix(d, 1, rng, 0.3).col(0));
    auto unpack = [&](const Eigen::VectorXd& x, std::vector<MatrixXd>* pts, std::vector<double>* gamma, double* beta,
                      VectorXd* w) {
      int off = 0;
      pts->clear();
      for (int dim : dims) {
        pts->push_back(Eigen::Map<const MatrixXd>(x.data() + off, n, dim));
        off += n * dim;
      }
      *gamma = {0.0, std::exp(x[off]), std::exp(x[off + 1])};
      *beta = std::exp(x[off + 2]);
      *w = x.segment(off + 3, d).array().exp();
    };
    MappingTerm term;
    auto f = [&](const Eigen::VectorXd& x) {
      std::vector<MatrixXd> pts;
      std::vector<double> gamma;
      double beta;
      VectorXd w;
      unpack(x, &pts, &gamma, &beta, &w);
      return term.Evaluate(y, pts, kernels, gamma, beta, w, nullptr, nullptr);
    };
    std::vector<MatrixXd> pts;
    std::vector<double> gamma;
    double beta;
    VectorXd w;
    unpack(v, &pts, &gamma, &beta, &w);
    MappingGradient g;
    const double value = term.Evaluate(y, pts, kernels, gamma, beta, w, &g, nullptr);
    CHECK(value == Approx(f(v)));
    Eigen::VectorXd analytic(v.size());
    int off = 0;
    for (std::size_t k = 0; k < dims.size(); ++k) {
      analytic.segment(off, g.d_points[k].size()) =
          Eigen::Map<const Eigen::VectorXd>(g.d_points[k].data(), g.d_points[k].size());
      off += static_cast<int>(g.d_points[k].size());
    }
    analytic[off] = g.d_log_gamma[1];
    analytic[off + 1] = g.d_log_gamma[2];
    analytic[off + 2] = g.d_log_beta;
    analytic.segment(off + 3, d) = g.d_log_w;
    const auto r = CheckGradient(f, v, analytic);
    INFO(r.report);
    CHECK(r.max_relative_error < 1e-5);
  }
}

TEST_CASE("GPDM dynamics term: gradient wrt content and log alpha matches central differences", "[grad][dynamics]") {
  std::mt19937 rng(22);
  const std::vector<ClipRows> clips = {{"a", {}, 0, 6}, {"b", {}, 6, 5}, {"c", {}, 11, 4}};
  const int n = 15, q = 3;
  for (int trial = 0; trial < 3; ++trial) {
    const MatrixXd x = RandomMatrix(n, q, rng);
    const double alpha0[4] = {0.8 + 0.3 * trial, 1.2, 0.2, 30.0};
    Eigen::VectorXd v(n * q + 4);
    v.head(n * q) = Eigen::Map<const Eigen::VectorXd>(x.data(), n * q);
    for (int k = 0; k < 4; ++k) v[n * q + k] = std::log(alpha0[k]);
    GpdmTerm term;
    auto f = [&](const Eigen::VectorXd& p) {
      const MatrixXd xp = Eigen::Map<const MatrixXd>(p.data(), n, q);
      double a[4];
      for (int k = 0; k < 4; ++k) a[k] = std::exp(p[n * q + k]);
      return term.Evaluate(xp, clips, a, nullptr, nullptr, nullptr);
    };
    MatrixXd dx;
    double dla[4];
    term.Evaluate(x, clips, alpha0, &dx, dla, nullptr);
    Eigen::VectorXd analytic(v.size());
    analytic.head(n * q) = Eigen::Map<const Eigen::VectorXd>(dx.data(), n * q);
    for (int k = 0; k < 4; ++k) analytic[n * q + k] = dla[k];
    const auto r = CheckGradient(f, v, analytic);
    INFO(r.report);
    CHECK(r.max_relative_error < 1e-5);
  }
}

TEST_CASE("CDM circle: chain rule from content to phases matches central differences", "[grad][dynamics]") {
  std::mt19937 rng(23);
  const std::vector<ClipRows> clips = {{"a", {}, 0, 7}, {"b", {}, 7, 5}};
  const MatrixXd upstream = RandomMatrix(12, 2, rng);  // L = sum upstream o X(theta)
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd v = RandomMatrix(4, 1, rng).col(0);
    auto f = [&](const Eigen::VectorXd& p) {
      const std::vector<ClipPhase> ph = {{p[0], p[1]}, {p[2], p[3]}};
      return upstream.cwiseProduct(CircleContent(ph, clips)).sum();
    };
    Eigen::VectorXd analytic(4);
    CircleBackprop({v[0], v[2]}, {v[1], v[3]}, clips, upstream, analytic.data());
    const auto r = CheckGradient(f, v, analytic);
    INFO(r.report);
    CHECK(r.max_relative_error < 1e-6);
  }
}

TEST_CASE("scale gauge of linear factors: the likelihood cannot tell c s, c w, beta / c^2 apart", "[gauge]") {
  // The degenerate direction the gauge removes [docs/model.md, Degenerate directions]: scaling a
  // linear factor by c, w by c and the noise variance by c^2 leaves L_Y unchanged, so fixing the
  // factor's norm loses no fit.
  std::mt19937 rng(24);
  const int n = 10, d = 3;
  const MatrixXd y = RandomMatrix(n, d, rng);
  const MatrixXd s = RandomMatrix(n, 2, rng);
  const MatrixXd x = RandomMatrix(n, 2, rng);
  const VectorXd w = VectorXd::Constant(d, 1.3);
  MappingTerm term;
  const std::vector<KernelType> kernels = {KernelType::kLinear, KernelType::kRbf};
  const double base = term.Evaluate(y, {s, x}, kernels, {0.0, 1.0}, 10.0, w, nullptr, nullptr);
  for (double c : {0.1, 3.0, 17.0}) {
    const double scaled = term.Evaluate(y, {c * s, x}, kernels, {0.0, 1.0}, 10.0 / (c * c), c * w, nullptr, nullptr);
    CHECK(scaled == Approx(base).epsilon(1e-10));
  }
}
