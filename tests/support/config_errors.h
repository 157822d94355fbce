// Config-error checks for tests: one edit of a config's text must fail to parse with a config
// error that names the key and says why.
#pragma once

#include <catch2/catch.hpp>
#include <string>

#include "core/error.h"
#include "io/config_json.h"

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

}  // namespace mfgp::testing
