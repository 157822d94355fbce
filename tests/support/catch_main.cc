#define CATCH_CONFIG_RUNNER
#include <Eigen/Core>
#include <catch2/catch.hpp>

int main(int argc, char* argv[]) {
  // One thread for Eigen's OpenMP kernels: ctest runs test processes in parallel, and OpenMP's
  // spinning threads on a busy core slow small products by an order of magnitude.
  Eigen::setNbThreads(1);
  return Catch::Session().run(argc, argv);
}
