// mfgp-train: learns a multifactor GP model [WFH07] from a clip list and writes it as JSON.
#include <spdlog/spdlog.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "cli_common.h"
#include "core/error.h"
#include "core/text.h"
#include "io/clip_list.h"
#include "io/config_json.h"
#include "io/model_json.h"
#include "io/training_set.h"
#include "mocap/features.h"
#include "model/init.h"
#include "model/shared_training.h"
#include "model/train.h"
#include "train_ranks.h"

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void OnSigint(int) { g_interrupted = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace mfgp;
  const apps::Ranks ranks(&argc, &argv);  // under mpirun: this process's rank (apps/train_ranks.h)
  CLI::App app{
      "mfgp-train: learn a multifactor GP model of motion from a clip list. Under mpirun -np P (a build "
      "with MFGP_MPI=ON), P processes share every evaluation of a sparse model (vfe, fitc, dtc), each "
      "loading and owning a contiguous share of the clips; an exact model trains in one process",
      "mfgp-train" + ranks.Tag()};
  apps::CommonOptions common;
  apps::AddCommonOptions(&app, &common);
  std::string config_path, clips_path, output, data;
  int seed = -1, restarts = 0, ensemble = 0, jobs = 1, max_iterations = 0, threads = 1, progress_every = 0;
  app.add_option("--config", config_path, "model configuration (JSON, e.g. configs/cdm-style.json)")
      ->required()
      ->check(CLI::ExistingFile);
  bool dump_config = false;
  auto* clips_opt = app.add_option("--clips", clips_path, "training clip list (JSON)")->check(CLI::ExistingFile);
  auto* output_opt = app.add_option("-o,--output", output, "model file to write (JSON, atomically)");
  auto* dump = app.add_flag("--dump-config", dump_config,
                            "print the effective configuration (every default filled in, the options above applied) as "
                            "JSON and exit without training");
  clips_opt->excludes(dump);
  output_opt->excludes(dump);
  apps::AddDataOption(&app, &data);
  app.add_option("--seed", seed, "random seed of the first start (default: the config's train.seed)")
      ->check(CLI::Range(0, 2147483647));
  app.add_option("--restarts", restarts, "starts from seeds seed, seed+1, ...; the best is kept")
      ->check(CLI::Range(1, 1000));
  app.add_option("--ensemble", ensemble,
                 "keep the K lowest objectives of the restarts as an ensemble of K members (K <= restarts; default: "
                 "the config's train.ensemble)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--jobs", jobs, "restarts run at once, one thread each (jobs x threads <= cores)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--max-iterations", max_iterations, "L-BFGS iteration cap per start")->check(CLI::Range(1, 100000000));
  app.add_option("--threads", threads, "threads for dense linear algebra (Eigen/OpenMP)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--progress-every", progress_every, "iterations between progress lines")
      ->check(CLI::Range(1, 1000000));
  std::string approximation, name;
  int inducing = 0;
  auto* name_opt = app.add_option("--name", name,
                                  "override the config's name (the model's column in prediction tables), e.g. to "
                                  "tell two trainings of one config apart");
  app.add_option("--approximation", approximation,
                 "override the config's approximation.type: exact, vfe, fitc or dtc (inducing points)")
      ->check(CLI::IsMember({"exact", "vfe", "fitc", "dtc"}));
  app.add_option("--inducing", inducing, "override approximation.inducing (and dynamics_inducing): M")
      ->check(CLI::Range(1, 100000));

  return ranks.Fail(apps::RunMain(&app, argc, argv, common, [&] {
    // Installed before anything is loaded: a Ctrl-C at any point stops at the current iterate (or
    // at the start, if training has not begun) and writes the model marked interrupted.
    std::signal(SIGINT, OnSigint);
    // Under mpirun a Ctrl-C reaches the ranks as SIGTERM (mpirun's own SIGINT ends the job): the same stop.
    if (ranks.collective() != nullptr) std::signal(SIGTERM, OnSigint);
    if (!ranks.root()) spdlog::set_level(spdlog::level::warn);  // the root reports
    Eigen::setNbThreads(threads);
    io::ConfigFile config = io::LoadConfig(config_path);
    if (seed >= 0) config.train.seed = static_cast<unsigned>(seed);
    if (restarts > 0) config.train.restarts = restarts;
    if (ensemble > 0) config.train.ensemble = ensemble;
    config.train.jobs = jobs;
    if (max_iterations > 0) config.train.max_iterations = max_iterations;
    if (progress_every > 0) config.train.progress_every = progress_every;
    config.train.threads = threads;
    if (name_opt->count() > 0) {
      if (name.empty()) throw Error(ErrorKind::kUsage, "--name", "must not be empty");
      config.model.name = name;
    }
    if (!approximation.empty()) model::ParseApproximation(approximation, &config.model.approximation.type);
    if (inducing > 0) {
      config.model.approximation.inducing = inducing;
      config.model.approximation.dynamics_inducing = 0;
    }
    io::ValidateConfig(config.model, config_path);
    if (dump_config) {
      nlohmann::ordered_json j = io::ModelConfigToJson(config.model);
      j["train"] = io::TrainOptionsToJson(config.train);
      std::cout << j.dump(2) << "\n";
      return apps::kExitOk;
    }
    if (clips_path.empty()) throw Error(ErrorKind::kUsage, "--clips", "required (unless --dump-config)");
    if (output.empty()) throw Error(ErrorKind::kUsage, "--output", "required (unless --dump-config)");
    const io::ClipList list = io::LoadClipList(clips_path);
    // Under mpirun each rank loads its own clips only (io::LoadTrainingShare); an exact model is
    // refused first, before anything is loaded.
    if (ranks.collective() != nullptr) model::RequireSparse(config.model);
    const auto load_start = std::chrono::steady_clock::now();
    const io::SharedTrainingSet shared =
        io::LoadTrainingShare(list, apps::DataRootFrom(data), config.model.std_floor, ranks.collective());
    const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
    const io::LoadedTrainingSet& loaded = shared.loaded;
    const model::TrainingData& training = loaded.data;
    model::CheckFactorLabels(config.model, training, config_path);
    if (ranks.root() && ranks.collective() != nullptr) {
      std::string parts;
      for (std::size_t r = 0, first = 1; r < shared.rank_clips.size(); first += shared.rank_clips[r], ++r) {
        parts += StringPrintf("%srank %zu: clips %zu..%zu, %lld frames", r == 0 ? "" : "; ", r, first,
                              first + shared.rank_clips[r] - 1, shared.rank_frames[r]);
      }
      spdlog::info("each rank loaded its own clips in {:.2f} s ({})", load_seconds, parts);
    } else if (ranks.root()) {
      spdlog::info("loaded {} clips, {} frames, in {:.2f} s", list.clips.size(), shared.own_frames, load_seconds);
    }
    if (!ranks.root()) {
      model::ServeTraining(config.model, training, &shared.own_y, mocap::FeatureNames(), config.train,
                           ranks.collective());
      return g_interrupted.load() ? apps::kExitInterrupted : apps::kExitOk;
    }
    spdlog::info(
        "model '{}': {} clips, N = {} frames, D = {}; {} restart(s) ({} at once), at most {} iterations each{}",
        config.model.name, training.clips.size(), training.num_points(), training.num_dims(), config.train.restarts,
        ranks.collective() != nullptr ? 1 : std::min(config.train.jobs, config.train.restarts),
        config.train.max_iterations,
        config.train.ensemble > 1 ? "; the " + std::to_string(config.train.ensemble) + " best kept as an ensemble"
                                  : "");
    if (config.model.approximation.sparse()) {
      spdlog::info("approximation {}: M = {} inducing points ({}{})",
                   model::ApproximationName(config.model.approximation.type), config.model.approximation.inducing,
                   model::InducingInitName(config.model.approximation.init),
                   config.model.approximation.learn_inducing ? ", learned" : ", fixed");
    }
    model::TrainCallbacks callbacks;
    callbacks.progress = [](const model::ProgressReport& r) {
      spdlog::info("start {}/{}  iteration {:5d}  objective {:.6e}  |gradient| {:.3e}  {:.1f} s", r.restart + 1,
                   r.restarts, r.iteration, r.objective, r.gradient_norm, r.seconds);
    };
    callbacks.should_stop = [] { return g_interrupted.load(); };
    if (ranks.collective() != nullptr) {
      spdlog::info("{} ranks share every evaluation, {} thread(s) each", ranks.collective()->ranks(), threads);
    }
    model::TrainResult result =
        model::Train(config.model, training, mocap::FeatureNames(), config.train, callbacks, ranks.collective());
    for (model::Model& m : result.members) m.provenance = loaded.set.provenance;
    result.model.provenance = loaded.set.provenance;
    auto kept = [&](std::size_t r) {  // "(best)", "(member 2)" or ""
      for (std::size_t k = 0; k < result.members.size(); ++k) {
        if (result.members[k].summary.best_restart == static_cast<int>(r)) {
          return k == 0 ? std::string(" (best)") : " (member " + std::to_string(k + 1) + ")";
        }
      }
      return std::string();
    };

    std::cout
        << "| start | seed | iterations | evaluations | initial objective | final objective | seconds | termination |\n"
        << "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n";
    for (std::size_t r = 0; r < result.restarts.size(); ++r) {
      const model::TrainSummary& s = result.restarts[r];
      std::cout << StringPrintf("| %zu%s | %u | %d | %d | %.6e | %.6e | %.2f | %s |\n", r + 1, kept(r).c_str(), s.seed,
                                s.iterations, s.evaluations, s.initial_objective, s.final_objective, s.seconds,
                                s.termination.c_str());
    }
    io::SaveEnsemble(output, model::MakeEnsemble(result.members));
    spdlog::info("wrote {} ({}{} training frames, objective {:.6e}, {:.2f} s in all{})", output,
                 result.members.size() > 1 ? "an ensemble of " + std::to_string(result.members.size()) + " fits, " : "",
                 training.num_points(), result.model.summary.final_objective, result.model.summary.seconds,
                 result.model.summary.jitter_events > 0 ? ", jitter used" : "");
    if (result.model.summary.interrupted) {
      spdlog::warn("interrupted: the model holds the iterate at the interruption and is marked so");
      return apps::kExitInterrupted;
    }
    return apps::kExitOk;
  }));
}
