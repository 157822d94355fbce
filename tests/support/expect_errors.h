// Error checks for tests: a bad config or model must be refused with an error of the right kind
// that names the key and says why.
#pragma once

#include <catch2/catch.hpp>
#include <string>

#include "core/error.h"
#include "io/config_json.h"
#include "io/model_json.h"

namespace mfgp::testing {

// Runs `call` and checks that it throws an Error of `kind` with the context `context` and a
// message containing `message`; `what` names the case in the failure report.
template <typename Call>
void ExpectError(Call&& call, ErrorKind kind, const std::string& context, const std::string& message,
                 const std::string& what) {
  try {
    call();
    FAIL("no error for " << what);
  } catch (const Error& e) {
    CHECK(e.kind() == kind);
    CHECK(e.context() == context);
    CHECK_THAT(e.message(), Catch::Matchers::Contains(message));
  }
}

// Replaces the first `from` in `base` by `to`, parses the result as "c.json" and checks that it is
// refused with ErrorKind::kConfig, the context "c.json: <path>" and a message containing `message`.
inline void ExpectConfigError(const std::string& base, const std::string& from, const std::string& to,
                              const std::string& path, const std::string& message) {
  std::string text = base;
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), to);
  ExpectError([&] { io::ParseConfig(text, "c.json"); }, ErrorKind::kConfig, "c.json: " + path, message, path);
}

// Reads `j` as the model file "m.json" and checks that it is refused with ErrorKind::kModel, the
// context "m.json: <path>" and a message containing `message`.
inline void ExpectModelError(const nlohmann::ordered_json& j, const std::string& path, const std::string& message) {
  ExpectError([&] { io::ModelFromJson(j, "m.json"); }, ErrorKind::kModel, "m.json: " + path, message, path);
}

}  // namespace mfgp::testing
