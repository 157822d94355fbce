// What the three apps share: the error-to-exit-code contract, logging set-up, common options.
//
// Exit codes (README and docs/cli.md, "Exit codes"):
//   0 success; 1 usage error (bad or missing command-line arguments); 2 bad input (malformed or
//   inconsistent file, missing data); 3 numerical failure; 4 i/o failure (cannot write output);
//   5 internal error (a bug in mfgp: please report it with the command);
//   130 interrupted by Ctrl-C (the output written holds the state at the interruption).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "model/model.h"

namespace mfgp::apps {

inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNumeric = 3;
inline constexpr int kExitIo = 4;
inline constexpr int kExitInternal = 5;
inline constexpr int kExitInterrupted = 130;  // Ctrl-C: best-so-far output written, marked interrupted

struct CommonOptions {
  std::string log_level = "info";
};

// Adds --log-level and --version to `app`.
void AddCommonOptions(CLI::App* app, CommonOptions* options);

// Parses the command line and runs `body`; turns every mfgp::Error and CLI11 error into one line
// on stderr ("program: kind: context: message") and its exit code.
// Keeps freed large blocks in the process (glibc mallopt: no mmap per allocation, no trimming), so that
// the M x N temporaries of a sparse evaluation do not cost fresh page faults at every evaluation
// (measured: 29% of an N = 20000, M = 200 evaluation). Called by RunMain and mfgp-bench.
void KeepFreedMemory();

int RunMain(CLI::App* app, int argc, char** argv, const CommonOptions& options, const std::function<int()>& body);

// A numeric option's value must be a finite number: CLI11's Range lets NaN through (every
// comparison with NaN is false), and "inf" would pass a one-sided bound.
extern const CLI::Validator kFinite;

// --data DIR option (the data root, see io/data_root.h).
void AddDataOption(CLI::App* app, std::string* data);
// Resolves the data root from --data, $MFGP_DATA and the default; logs which one is used.
std::string DataRootFrom(const std::string& data_option);
// The data root for input paths that may be given as they are: "" when every path exists as given
// and --data was not given (the data folder is then not needed), else DataRootFrom. Resolve each
// path with io::ResolveInputPath.
std::string DataRootFor(const std::vector<std::string>& paths, const std::string& data_option);

// The one model a command that uses one model works with (synthesis, pictures): the file's model,
// or an ensemble's first member (its lowest objective, the MAP fit), said at info level.
model::Model LoadOneModel(const std::string& path);

}  // namespace mfgp::apps
