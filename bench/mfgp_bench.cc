// mfgp-bench: performance figures, printed (not timed tests).
//   parse: read + parse every ASF and AMC in the data folder and compute their 89-D features.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/data_root.h"
#include "mocap/amc.h"
#include "mocap/features.h"

namespace fs = std::filesystem;
using namespace mfgp;
using Clock = std::chrono::steady_clock;

namespace {

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

struct ParseFigures {
  int skeletons = 0, clips = 0;
  long frames = 0, bytes = 0;
  double read_s = 0, parse_s = 0, features_s = 0;
};

ParseFigures RunParse(const std::string& root) {
  ParseFigures fig;
  std::map<std::string, std::vector<std::string>> by_subject;  // asf -> amcs
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.path().extension() == ".amc") {
      const std::string subject = entry.path().parent_path().filename().string();
      by_subject[(entry.path().parent_path() / (subject + ".asf")).string()].push_back(entry.path().string());
    }
  }
  for (auto& [asf, amcs] : by_subject) {
    std::sort(amcs.begin(), amcs.end());
    auto t0 = Clock::now();
    const std::string asf_text = ReadFile(asf);
    auto t1 = Clock::now();
    const mocap::Skeleton skeleton = mocap::BuildSkeleton(mocap::ParseAsf(asf_text, asf));
    auto t2 = Clock::now();
    fig.read_s += Seconds(t0, t1);
    fig.parse_s += Seconds(t1, t2);
    ++fig.skeletons;
    for (const std::string& amc : amcs) {
      t0 = Clock::now();
      const std::string text = ReadFile(amc);
      t1 = Clock::now();
      const mocap::Motion motion = mocap::ParseAmc(text, amc, skeleton);
      t2 = Clock::now();
      const mocap::EncodedClip enc = mocap::EncodeFeatures(skeleton, motion);
      const auto t3 = Clock::now();
      fig.read_s += Seconds(t0, t1);
      fig.parse_s += Seconds(t1, t2);
      fig.features_s += Seconds(t2, t3);
      fig.frames += motion.num_frames();
      fig.bytes += static_cast<long>(text.size());
      ++fig.clips;
      if (enc.features.rows() != motion.num_frames() - 1) std::abort();
    }
  }
  return fig;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mfgp-bench: performance figures", "mfgp-bench"};
  std::string data;
  bool json = false;
  int repeats = 3;
  app.add_option("--data", data, "CMU data folder (default $MFGP_DATA, else ../shared/cmu)");
  app.add_flag("--json", json, "print the figures as a JSON list");
  app.add_option("--repeats", repeats, "runs of each benchmark (the best is reported)")
      ->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);
  try {
    const std::string root = io::ResolveDataRoot(data, std::getenv("MFGP_DATA")).path;
    ParseFigures best;
    double best_total = 1e300;
    for (int r = 0; r < repeats; ++r) {
      const ParseFigures f = RunParse(root);
      const double total = f.read_s + f.parse_s + f.features_s;
      if (total < best_total) {
        best_total = total;
        best = f;
      }
    }
    if (json) {
      std::printf(
          "[{\"benchmark\": \"parse\", \"skeletons\": %d, \"clips\": %d, \"frames\": %ld, "
          "\"megabytes\": %.2f, \"read_s\": %.4f, \"parse_s\": %.4f, \"features_s\": %.4f, "
          "\"total_s\": %.4f}]\n",
          best.skeletons, best.clips, best.frames, static_cast<double>(best.bytes) / 1e6, best.read_s, best.parse_s,
          best.features_s, best_total);
    } else {
      std::printf("| benchmark | skeletons | clips | frames | MB | read s | parse s | features s | total s |\n");
      std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
      std::printf("| parse + featurise (best of %d) | %d | %d | %ld | %.1f | %.3f | %.3f | %.3f | %.3f |\n",
                  repeats, best.skeletons, best.clips, best.frames, static_cast<double>(best.bytes) / 1e6, best.read_s,
                  best.parse_s, best.features_s, best_total);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "mfgp-bench: %s: %s\n", ErrorKindName(e.kind()), e.what());
    return 2;
  }
  return 0;
}
