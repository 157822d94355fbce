#define CATCH_CONFIG_RUNNER
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <iostream>
#include <string>
#include <vector>

namespace {

// A test case that checks nothing fails the run (Catch2 2.13 takes one --warn, which the ctest
// registration spends on NoTests): every test case must make at least one assertion, unless it
// says why it cannot run in this build with a WARN starting "SKIPPED: " (ctest then reports the
// test as skipped, tests/CMakeLists.txt).
std::vector<std::string> g_empty;

struct NoAssertionsListener : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  bool skipped_ = false;
  void testCaseStarting(Catch::TestCaseInfo const& info) override {
    skipped_ = false;
    TestEventListenerBase::testCaseStarting(info);
  }
  bool assertionEnded(Catch::AssertionStats const& stats) override {
    for (const Catch::MessageInfo& m : stats.infoMessages) {
      if (m.message.rfind("SKIPPED: ", 0) == 0) skipped_ = true;
    }
    return TestEventListenerBase::assertionEnded(stats);
  }
  void testCaseEnded(Catch::TestCaseStats const& stats) override {
    if (stats.totals.assertions.total() == 0 && !skipped_) g_empty.push_back(stats.testInfo.name);
    TestEventListenerBase::testCaseEnded(stats);
  }
};

}  // namespace

CATCH_REGISTER_LISTENER(NoAssertionsListener)

int main(int argc, char* argv[]) {
  // One thread for Eigen's OpenMP kernels: ctest runs test processes in parallel, and OpenMP's
  // spinning threads on a busy core slow small products by an order of magnitude.
  Eigen::setNbThreads(1);
  const int result = Catch::Session().run(argc, argv);
  for (const std::string& name : g_empty) std::cerr << "FAILED: test case checked nothing: " << name << "\n";
  return result != 0 ? result : (g_empty.empty() ? 0 : 1);
}
