// Error checks for tests: a bad config or model must be refused with an error of the right kind
// that names the key and says why.
#pragma once

#include <catch2/catch.hpp>
#include <string>

#include "core/error.h"
#include "io/config_json.h"
#include "io/model_json.h"

namespace mfgp::testing {

// Replaces the first `from` in `base` by `to`, parses the result as "c.json" and checks that it is
// refused with ErrorKind::kConfig, the context "c.json: <path>" and a message containing `message`.
inline void ExpectConfigError(const std::string& base, const std::string& from, const std::string& to,
                              const std::string& path, const std::string& message) {
  std::string text = base;
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), to);
  try {
    io::ParseConfig(text, "c.json");
    FAIL("no error for " << path);
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kConfig);
    CHECK(e.context() == "c.json: " + path);
    CHECK_THAT(e.message(), Catch::Matchers::Contains(message));
  }
}

// Reads `j` as the model file "m.json" and checks that it is refused with ErrorKind::kModel, the
// context "m.json: <path>" and a message containing `message`.
inline void ExpectModelError(const nlohmann::ordered_json& j, const std::string& path, const std::string& message) {
  try {
    io::ModelFromJson(j, "m.json");
    FAIL("no error for " << path);
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::kModel);
    CHECK(e.context() == "m.json: " + path);
    CHECK_THAT(e.message(), Catch::Matchers::Contains(message));
  }
}

}  // namespace mfgp::testing
