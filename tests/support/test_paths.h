// Paths the tests read from and write to.
// - fixtures: data-fixtures/ of the checkout (compile definition MFGP_FIXTURES_DIR);
// - CMU clips: $MFGP_DATA when set, else ../shared/cmu beside the checkout;
// - temporary output: a fresh folder per test under the build tree (MFGP_TEST_TMP_DIR), never a
//   fixed /tmp path and never ../shared (read-only in CI).
#pragma once

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "io/data_root.h"

namespace mfgp::testing {

inline std::string FixturePath(const std::string& name) { return std::string(MFGP_FIXTURES_DIR) + "/" + name; }

inline std::string CmuRoot() {
  const char* env = std::getenv("MFGP_DATA");
  return env != nullptr && *env != '\0' ? std::string(env) : io::DefaultDataRoot();
}

// A fresh, empty folder for one test case: <build>/test-tmp/<name>.
inline std::string TempDir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(MFGP_TEST_TMP_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

inline std::vector<std::string> ListDir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// One row of ../shared/cmu/MANIFEST.tsv.
struct ManifestEntry {
  std::string subject, trial, file;
  long frames = 0;
  std::string description;  // cmu_description, e.g. "walk", "run/jog"
};

// The manifest's rows (fails the test when it cannot be read).
inline std::vector<ManifestEntry> ReadManifest() {
  std::ifstream in(CmuRoot() + "/MANIFEST.tsv");
  REQUIRE(in.good());
  std::vector<ManifestEntry> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, '\t')) cols.push_back(c);
    if (cols.size() < 4) continue;
    ManifestEntry e;
    e.subject = cols[0];
    e.trial = cols[1];
    e.file = cols[2];
    e.frames = cols[3].empty() ? 0 : std::stol(cols[3]);
    if (cols.size() > 6) e.description = cols[6];
    rows.push_back(e);
  }
  return rows;
}

}  // namespace mfgp::testing
