#include "io/data_root.h"

#include <filesystem>

#include "core/error.h"

namespace mfgp::io {

namespace fs = std::filesystem;

std::string DefaultDataRoot() { return MFGP_DEFAULT_DATA_ROOT; }

DataRoot ResolveDataRoot(const std::string& cli_value, const char* env_value) {
  DataRoot root;
  if (!cli_value.empty()) {
    root = {cli_value, "--data"};
  } else if (env_value != nullptr && *env_value != '\0') {
    root = {env_value, "$MFGP_DATA"};
  } else {
    root = {DefaultDataRoot(), "default"};
  }
  std::error_code ec;
  if (fs::is_directory(root.path, ec)) return root;
  const std::string env = env_value == nullptr ? "(unset)" : "'" + std::string(env_value) + "'";
  throw Error(ErrorKind::kConfig, root.path,
              "CMU data folder not found (taken from " + root.origin + "). mfgp looks in: 1) --data DIR " +
                  (cli_value.empty() ? "(not given)" : "'" + cli_value + "'") + ", 2) $MFGP_DATA " + env +
                  ", 3) the default '" + DefaultDataRoot() +
                  "'. Download the ASF skeletons and AMC clips from the CMU Graphics Lab Motion Capture "
                  "Database (http://mocap.cs.cmu.edu, 'subjects' pages) into the layout SS/SS.asf and "
                  "SS/SS_TT.amc (e.g. 35/35.asf, 35/35_01.amc) and pass that folder with --data.");
}

std::string ResolveInputPath(const std::string& path, const std::string& data_root) {
  std::error_code ec;
  if (fs::exists(path, ec) || fs::path(path).is_absolute()) return path;
  return (fs::path(data_root) / path).string();
}

}  // namespace mfgp::io
