// Shared by the fuzz targets (fuzz/fuzz_*.cc, docs/testing.md "Fuzzing").
//
// Each target feeds its input to the loader the programs use. The contract it checks: bad input
// may raise mfgp::Error, and that error names the input (its context starts with the file name
// given to the parser) and says something. Anything else is a finding and aborts, so that
// libFuzzer, or the replay driver of the test command, reports the input: another exception type
// (an nlohmann or std exception reaching the apps' "internal error" handler), a sanitizer report,
// a broken round-trip property, or a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "mocap/skeleton.h"

namespace mfgp::fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "mfgp fuzz finding: %s\n", what.c_str());
  std::abort();
}

// Runs `body`; an Error is the expected answer to bad input but must name the input (its context
// starts with `file`, or with `other_file` when that is not empty: a file the input refers to) and
// say what is wrong.
template <class Body>
void ExpectNamedErrors(const std::string& file, Body&& body, const std::string& other_file = "") {
  try {
    body();
  } catch (const Error& e) {
    const bool named =
        e.context().rfind(file, 0) == 0 || (!other_file.empty() && e.context().rfind(other_file, 0) == 0);
    if (!named) Finding("an error that does not name the input: " + std::string(e.what()));
    if (e.message().empty()) Finding("an error without a message: " + std::string(e.what()));
  }
}

// The fixed skeletons of the AMC and round-trip targets (data-fixtures/, made by the project):
// tiny.asf (3 bones) and biped.asf (the CMU bone names and DOFs, the 89-D feature's needs).
const mocap::Skeleton& TinySkeleton();
const mocap::Skeleton& BipedSkeleton();

}  // namespace mfgp::fuzz
