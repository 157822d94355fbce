// Where the CMU clips are: `--data DIR`, else $MFGP_DATA, else ../shared/cmu beside the checkout
// (compiled in). Files inside follow the CMU layout `SS/SS.asf`, `SS/SS_TT.amc`.
#pragma once

#include <string>

namespace mfgp::io {

struct DataRoot {
  std::string path;
  std::string origin;  // "--data", "$MFGP_DATA" or "default"
};

// `cli_value` is the --data option ("" when not given); `env_value` is $MFGP_DATA (nullptr when
// unset). Error(kConfig) naming all three places, and how to get the files, when the chosen one
// does not exist.
DataRoot ResolveDataRoot(const std::string& cli_value, const char* env_value);

// The compiled-in default (../shared/cmu beside the checkout).
std::string DefaultDataRoot();

// `path` as given when it exists (absolute or relative to the working directory), else
// data_root/path. Used for --asf/--amc arguments.
std::string ResolveInputPath(const std::string& path, const std::string& data_root);

}  // namespace mfgp::io
