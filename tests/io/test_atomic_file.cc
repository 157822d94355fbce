#include <catch2/catch.hpp>
#include <filesystem>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/error.h"
#include "support/test_paths.h"

using namespace mfgp;

TEST_CASE("atomic write: new file, replacement, and no temporary file left", "[io]") {
  const std::string dir = mfgp::testing::TempDir("atomic_write");
  const std::string path = dir + "/out.txt";
  WriteFileAtomically(path, std::string("first"));
  CHECK(ReadFile(path) == "first");
  WriteFileAtomically(path, [](std::ostream& os) { os << "second " << 2; });
  CHECK(ReadFile(path) == "second 2");
  CHECK(mfgp::testing::ListDir(dir) == std::vector<std::string>{"out.txt"});
}

TEST_CASE("atomic write: a failing writer leaves the good file as it was", "[io]") {
  const std::string dir = mfgp::testing::TempDir("atomic_fail");
  const std::string path = dir + "/model.json";
  WriteFileAtomically(path, std::string("good"));
  CHECK_THROWS_WITH(WriteFileAtomically(path,
                                        [](std::ostream& os) {
                                          os << "half";
                                          throw std::runtime_error("crash while writing");
                                        }),
                    Catch::Matchers::Contains("crash while writing"));
  CHECK(ReadFile(path) == "good");
  CHECK(mfgp::testing::ListDir(dir) == std::vector<std::string>{"model.json"});
}

TEST_CASE("atomic write into a missing folder is an i/o error naming the file", "[io]") {
  const std::string path = mfgp::testing::TempDir("atomic_missing") + "/no/such/dir/out.bvh";
  try {
    WriteFileAtomically(path, std::string("x"));
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kIo);
    CHECK(e.context() == path);
  }
  CHECK_THROWS_WITH(ReadFile(path), Catch::Matchers::Contains("cannot open for reading"));
}
