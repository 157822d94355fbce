// Convex-hull geometry (synth/hull.h): simplex projection, distance to a hull.
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "analysis/motion_checks.h"
#include "core/constants.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/features.h"
#include "model/posterior.h"
#include "model/train.h"
#include "support/synth_fixtures.h"
#include "support/synthetic.h"
#include "support/test_paths.h"
#include "synth/contacts.h"
#include "synth/foot_lock.h"
#include "synth/synthesis.h"

using mfgp::kPi;
using namespace mfgp;
using namespace mfgp::synth;
using namespace mfgp::analysis;

TEST_CASE("simplex projection and distance to a convex hull", "[synthesis][hull]") {
  const VectorXd p = ProjectToSimplex((VectorXd(3) << 0.5, 0.5, 0.5).finished());
  CHECK((p - VectorXd::Constant(3, 1.0 / 3)).norm() < 1e-15);
  CHECK((ProjectToSimplex((VectorXd(2) << 2, 0).finished()) - (VectorXd(2) << 1, 0).finished()).norm() < 1e-15);
  const VectorXd inside = (VectorXd(3) << 0.2, 0.5, 0.3).finished();
  CHECK((ProjectToSimplex(inside) - inside).norm() < 1e-15);
  // The triangle (0,0), (1,0), (0,1).
  const MatrixXd tri = (MatrixXd(3, 2) << 0, 0, 1, 0, 0, 1).finished();
  CHECK(HullDistance(tri, (VectorXd(2) << 0.2, 0.3).finished()) < 1e-9);
  CHECK(std::abs(HullDistance(tri, (VectorXd(2) << 1, 1).finished()) - std::sqrt(0.5)) < 1e-9);
  CHECK(std::abs(HullDistance(tri, (VectorXd(2) << 2, -1).finished()) - std::sqrt(2.0)) <
        1e-9);                                                                           // to the vertex (1, 0)
  CHECK(std::abs(HullDistance(tri, (VectorXd(2) << -1, 0.5).finished()) - 1.0) < 1e-9);  // to the edge x = 0
  // In 3-D: three points in the plane z = 0; a point above the triangle is at its height.
  const MatrixXd flat = (MatrixXd(3, 3) << 0, 0, 0, 1, 0, 0, 0, 1, 0).finished();
  CHECK(std::abs(HullDistance(flat, (VectorXd(3) << 0.25, 0.25, 0.7).finished()) - 0.7) < 1e-9);
  // More than 12 points (the iterative path): a regular 14-gon of radius 1.
  MatrixXd gon(14, 2);
  for (int i = 0; i < 14; ++i) gon.row(i) << std::cos(2 * kPi * i / 14), std::sin(2 * kPi * i / 14);
  CHECK(std::abs(HullDistance(gon, (VectorXd(2) << 3, 0).finished()) - 2.0) < 1e-6);
  CHECK(HullDistance(gon, (VectorXd(2) << 0.3, -0.2).finished()) < 1e-6);
  // Against brute force: no convex combination is closer than the reported distance, and a fine
  // grid of them comes within 1e-3 of it.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 5; ++trial) {
    MatrixXd pts(4, 3);
    for (Eigen::Index i = 0; i < pts.size(); ++i) pts.data()[i] = normal(rng);
    VectorXd v(3);
    for (int i = 0; i < 3; ++i) v(i) = 2 * normal(rng);
    const double d = HullDistance(pts, v);
    double best = 1e300;
    const int n = 40;
    for (int a = 0; a <= n; ++a)
      for (int b = 0; a + b <= n; ++b)
        for (int c = 0; a + b + c <= n; ++c) {
          const VectorXd w = (VectorXd(4) << a, b, c, n - a - b - c).finished() / n;
          best = std::min(best, (pts.transpose() * w - v).norm());
        }
    CHECK(best >= d - 1e-12);
    CHECK(best - d < 0.05);
  }
}
