// The subcommands of mfgp-predict and the inference / prediction options they share; each
// registration function adds its subcommand and flags and returns the action to run.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "eval/protocol.h"
#include "synth_commands.h"

namespace mfgp::apps {

// The flags of inference and extrapolation, as given.
struct PredictionFlags {
  std::string data;
  std::vector<std::string> fix;
  int max_iterations = 300, starts = 0;
  int refine = eval::InferenceOptions{}.refine;
  int screen_iterations = eval::InferenceOptions{}.screen_iterations;
  std::string condition = "given";
  std::string future = eval::FutureContentName(eval::ExtrapolationOptions{}.future);
  std::string likelihood = "auto";
  int samples = eval::ExtrapolationOptions{}.samples;
  std::uint64_t sample_seed = 1;
  double sample_evidence = eval::ExtrapolationOptions{}.evidence;
  bool no_variance_scale = false;
};

// Adds the flags to a subcommand.
void AddPredictionFlags(CLI::App* cmd, PredictionFlags* flags);
// The library's options from the flags (the one place they are translated).
eval::PredictionOptions PredictionOptionsFrom(const PredictionFlags& flags);

// A model or ensemble file for prediction; without its variance scale under --no-variance-scale.
model::Ensemble LoadPredictionModel(const std::string& path, const PredictionFlags& flags);

// table (predict_table.cc).
Subcommand AddTable(CLI::App* app);
// clip (predict_clip.cc).
Subcommand AddClip(CLI::App* app);

}  // namespace mfgp::apps
