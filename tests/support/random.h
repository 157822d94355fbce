// Seeded random matrices for tests.
#pragma once

#include <Eigen/Core>
#include <random>

namespace mfgp::testing {

// r x c entries drawn from N(0, scale^2).
inline Eigen::MatrixXd RandomMatrix(int r, int c, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
  return m;
}

}  // namespace mfgp::testing
