// The subcommands of mfgp-synth, one registration function per group; each adds its subcommand
// and flags to the app and returns the action to run once it is parsed.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace mfgp::apps {

struct Subcommand {
  CLI::App* command = nullptr;
  std::function<int()> run;
};

// generate (synth_generate.cc).
Subcommand AddGenerate(CLI::App* app);
// sheet, latent, grid (synth_pictures.cc).
std::vector<Subcommand> AddPictures(CLI::App* app);
// convert, features (synth_convert.cc).
std::vector<Subcommand> AddConvert(CLI::App* app);
// view (synth_view.cc).
Subcommand AddView(CLI::App* app);

}  // namespace mfgp::apps
