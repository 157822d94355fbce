#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/constants.h"
#include "mocap/rotation.h"

using mfgp::kPi;
using namespace mfgp::mocap;

namespace {
const std::array<std::array<int, 3>, 6> kOrders = {{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};

Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Vector3d axis(n(rng), n(rng), n(rng));
  std::uniform_real_distribution<double> a(-kPi, kPi);
  return ExpMap(axis.normalized() * a(rng));
}
}  // namespace

TEST_CASE("axis rotations follow the right-hand rule", "[rotation]") {
  // Rz(90) takes x to y, Rx(90) takes y to z, Ry(90) takes z to x.
  CHECK((AxisRotation(2, kPi / 2) * Vector3d::UnitX() - Vector3d::UnitY()).norm() < 1e-15);
  CHECK((AxisRotation(0, kPi / 2) * Vector3d::UnitY() - Vector3d::UnitZ()).norm() < 1e-15);
  CHECK((AxisRotation(1, kPi / 2) * Vector3d::UnitZ() - Vector3d::UnitX()).norm() < 1e-15);
}

TEST_CASE("Euler decomposition inverts composition in all six orders", "[rotation]") {
  std::mt19937 rng(42);
  for (const auto& order : kOrders) {
    for (int trial = 0; trial < 200; ++trial) {
      const Matrix3d r = RandomRotation(rng);
      const Vector3d e = EulerFromMatrix(r, order);
      CHECK(std::abs(e[1]) <= kPi / 2 + 1e-12);
      CHECK((EulerToMatrix(e, order) - r).norm() < 1e-12);
    }
  }
}

TEST_CASE("Euler decomposition at and near gimbal lock", "[rotation]") {
  for (const auto& order : kOrders) {
    for (double b : {kPi / 2, -kPi / 2, kPi / 2 - 1e-9, -kPi / 2 + 1e-7}) {
      const Vector3d angles(0.3, b, -0.7);
      const Matrix3d r = EulerToMatrix(angles, order);
      const Vector3d e = EulerFromMatrix(r, order);
      INFO("order " << AxisOrderName(order) << " middle " << b);
      CHECK((EulerToMatrix(e, order) - r).norm() < 1e-6);
    }
  }
}

TEST_CASE("docs/formats.md ZYX formulas agree with the general decomposition", "[rotation]") {
  const Vector3d zyx(0.4, -0.2, 1.1);  // z, y, x
  const Matrix3d r = EulerToMatrix(zyx, {2, 1, 0});
  CHECK(std::abs(-std::asin(r(2, 0)) - zyx[1]) < 1e-14);
  CHECK(std::abs(std::atan2(r(2, 1), r(2, 2)) - zyx[2]) < 1e-14);
  CHECK(std::abs(std::atan2(r(1, 0), r(0, 0)) - zyx[0]) < 1e-14);
}

TEST_CASE("exp and log maps are inverse, also near 0 and pi", "[rotation]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double angle : {0.0, 1e-14, 1e-8, 0.5, 2.0, kPi - 1e-6, kPi - 1e-10}) {
    for (int t = 0; t < 20; ++t) {
      const Vector3d axis = Vector3d(n(rng), n(rng), n(rng)).normalized();
      const Vector3d r = axis * angle;
      const Vector3d back = LogMap(ExpMap(r));
      INFO("angle " << angle);
      CHECK((back - r).norm() < 1e-9);
      CHECK((ExpMap(back) - ExpMap(r)).norm() < 1e-12);
    }
  }
  // An exp map matches Euler angles about one axis.
  CHECK((ExpMap(Vector3d(0, 0.3, 0)) - AxisRotation(1, 0.3)).norm() < 1e-15);
}

TEST_CASE("closest equivalent exp map removes the flip at |r| = pi", "[rotation]") {
  const Vector3d axis = Vector3d(1, 2, -1).normalized();
  // A rotation growing through pi: the log map flips, the continuous version does not.
  Vector3d prev = LogMap(ExpMap(axis * (kPi - 0.05)));
  for (double a = kPi - 0.04; a < kPi + 0.5; a += 0.01) {
    const Vector3d raw = LogMap(ExpMap(axis * a));
    CHECK(raw.norm() <= kPi + 1e-12);
    const Vector3d cont = ClosestEquivalentExpMap(raw, prev);
    CHECK((cont - axis * a).norm() < 1e-9);
    CHECK((ExpMap(cont) - ExpMap(raw)).norm() < 1e-12);
    prev = cont;
  }
}

TEST_CASE("heading and unwrapping", "[rotation]") {
  for (double h : {-3.0, -1.0, 0.0, 0.5, 3.1}) {
    const Matrix3d r = AxisRotation(1, h) * AxisRotation(0, 0.3) * AxisRotation(2, -0.2);
    CHECK(std::abs(HeadingY(r) - h) < 0.1);  // tilt changes the projected heading a little
    CHECK(std::abs(HeadingY(AxisRotation(1, h)) - h) < 1e-14);
  }
  CHECK(std::abs(Unwrap(-3.1, 3.1) - (-3.1 + 2 * kPi)) < 1e-15);
  CHECK(std::abs(Unwrap(0.2, 0.1) - 0.2) < 1e-15);
}
