#include <catch2/catch.hpp>
#include <filesystem>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/json_reader.h"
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

TEST_CASE("atomic outputs: all replaced together, or none when one fails", "[io]") {
  const std::string dir = mfgp::testing::TempDir("atomic_outputs");
  WriteFileAtomically(dir + "/a.txt", std::string("old a"));
  {
    AtomicOutputs outputs;
    outputs.Add(dir + "/a.txt", "new a");
    CHECK_THROWS_WITH(outputs.Add(dir, "x"), Catch::Matchers::Contains("is a directory, not a regular file"));
    // Not committed: the staged temporary file is removed, a.txt is untouched.
  }
  CHECK(ReadFile(dir + "/a.txt") == "old a");
  CHECK(mfgp::testing::ListDir(dir) == std::vector<std::string>{"a.txt"});
  AtomicOutputs outputs;
  outputs.Add(dir + "/a.txt", "new a");
  outputs.Add(dir + "/b.txt", "new b");
  CHECK_THROWS_WITH(outputs.Add(dir + "/a.txt", "again"), Catch::Matchers::Contains("named twice"));
  CHECK(ReadFile(dir + "/a.txt") == "old a");  // nothing renamed before Commit
  CHECK(outputs.Commit() == std::vector<std::string>{dir + "/a.txt", dir + "/b.txt"});
  CHECK(ReadFile(dir + "/a.txt") == "new a");
  CHECK(ReadFile(dir + "/b.txt") == "new b");
  CHECK(mfgp::testing::ListDir(dir) == std::vector<std::string>{"a.txt", "b.txt"});
}

TEST_CASE("inputs must be regular files", "[io]") {
  CHECK_THROWS_WITH(ReadFile("/dev/zero"),
                    Catch::Matchers::Contains("/dev/zero: is a character device, not a regular file"));
  CHECK_THROWS_WITH(ReadFile(mfgp::testing::TempDir("read_dir")), Catch::Matchers::Contains("is a directory"));
}

TEST_CASE("JSON: depth limit, duplicate keys and number overflow are named by path", "[io][json]") {
  using nlohmann::json;
  CHECK(io::ParseJson<json>(R"({"a": [1, {"b": 2}]})", "f.json", ErrorKind::kConfig)["a"][1]["b"] == 2);
  CHECK_THROWS_WITH(io::ParseJson<json>(R"({"a": [1, {"b": 2, "b": 3}]})", "f.json", ErrorKind::kConfig),
                    Catch::Matchers::Equals("f.json: a[1].b: duplicate key"));
  CHECK_THROWS_WITH(io::ParseJson<json>(R"({"a": {"c": [0.5, 1e999]}})", "f.json", ErrorKind::kModel),
                    Catch::Matchers::StartsWith("f.json: a.c[1]: number out of range"));
  CHECK_THROWS_WITH(io::ParseJson<json>(std::string(io::kMaxJsonDepth + 1, '['), "f.json", ErrorKind::kConfig),
                    Catch::Matchers::Contains("nested deeper than 64 levels"));
  CHECK_NOTHROW(io::ParseJson<json>(std::string(io::kMaxJsonDepth - 1, '[') + std::string(io::kMaxJsonDepth - 1, ']'),
                                    "f.json", ErrorKind::kConfig));
  CHECK_THROWS_WITH(io::ParseJson<json>("{\"a\": ", "f.json", ErrorKind::kConfig),
                    Catch::Matchers::Contains("f.json: invalid JSON"));
}

TEST_CASE("JSON: the values and containers of one document are bounded", "[io][json]") {
  using nlohmann::json;
  // One past each bound, refused by the checking pass before any DOM is built (the DOM of 100 MB
  // of "{}," took 3.7 GB).
  std::string arrays = "[";
  for (long i = 0; i <= io::kMaxJsonContainers; ++i) arrays += i ? ",[]" : "[]";
  CHECK_THROWS_WITH(io::ParseJson<json>(arrays + "]", "f.json", ErrorKind::kConfig),
                    Catch::Matchers::Contains("f.json: [1999999]: more than 2000000 JSON arrays and objects"));
  std::string zeros = "[";
  zeros.reserve(2 * static_cast<std::size_t>(io::kMaxJsonValues) + 8);
  for (long i = 0; i <= io::kMaxJsonValues; ++i) zeros += i ? ",0" : "0";
  CHECK_THROWS_WITH(io::ParseJson<json>(zeros + "]", "f.json", ErrorKind::kConfig),
                    Catch::Matchers::Contains("f.json: [19999999]: more than 20000000 JSON values"));
}
