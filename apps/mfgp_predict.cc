// mfgp-predict: infer a new clip's style and content from its first frames and predict the rest
// [WFH07 sec. 4.1]. `table` runs the paper's long / short protocols over several models
// (predict_table.cc); `clip` predicts one clip and writes the prediction as CSV, BVH and a plot
// (predict_clip.cc). This file holds main and the flags both share.
#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <string>

#include "cli_common.h"
#include "core/error.h"
#include "io/model_json.h"
#include "predict_commands.h"

namespace mfgp::apps {

namespace {

std::map<std::string, std::string> ParseFixed(const std::vector<std::string>& items) {
  std::map<std::string, std::string> fixed;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw Error(ErrorKind::kUsage, "--fix", "expected FACTOR=VALUE (e.g. subject=08), got '" + item + "'");
    }
    fixed[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return fixed;
}

}  // namespace

eval::PredictionOptions PredictionOptionsFrom(const PredictionFlags& c) {
  eval::PredictionOptions o;
  o.inference.fixed = ParseFixed(c.fix);
  o.inference.max_iterations = c.max_iterations;
  o.inference.starts = c.starts;
  o.inference.refine = c.refine;
  o.inference.screen_iterations = c.screen_iterations;
  eval::FramesLikelihood likelihood;
  if (eval::ParseFramesLikelihood(c.likelihood, &likelihood))
    o.inference.likelihood = likelihood;  // "auto": the model's default
  o.extrapolation.max_iterations = c.max_iterations;
  eval::ParseConditioning(c.condition, &o.extrapolation.condition);  // values checked by CLI11
  eval::ParseFutureContent(c.future, &o.extrapolation.future);
  o.extrapolation.samples = c.samples;
  o.extrapolation.seed = c.sample_seed;
  o.extrapolation.evidence = c.sample_evidence;
  return o;
}

void AddPredictionFlags(CLI::App* cmd, PredictionFlags* c) {
  AddDataOption(cmd, &c->data);
  cmd->add_option("--fix", c->fix,
                  "hold a style factor at a learned value, FACTOR=VALUE (e.g. subject=08); repeatable");
  cmd->add_option("--max-iterations", c->max_iterations, "L-BFGS iterations per inference start")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option(
         "--condition", c->condition,
         "what the posterior conditions on: given (training + the given frames) or training (training frames only)")
      ->check(CLI::IsMember({"given", "training"}))
      ->capture_default_str();
  cmd->add_option("--gpdm-future", c->future,
                  "GPDM variants' future content: sample (trajectories drawn from the dynamics, the poses their "
                  "mixture), mean (dynamics mean prediction), dynamics (optimised under the dynamics), joint "
                  "(optimised under dynamics and mapping), moments (one Gaussian per frame by moment matching, Girard "
                  "et al. 2002)")
      ->check(CLI::IsMember({"sample", "mean", "dynamics", "joint", "moments"}))
      ->capture_default_str();
  cmd->add_option("--samples", c->samples, "--gpdm-future sample: content trajectories per prediction")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--sample-seed", c->sample_seed, "seed of the content trajectories")->capture_default_str();
  cmd->add_option("--sample-evidence", c->sample_evidence,
                  "--gpdm-future sample: weight each trajectory by exp(-E sum_t D/2 log sigma^2(x_t)), the mapping "
                  "term of --gpdm-future joint tempered by E (0: equal weights)")
      ->check(
          [](const std::string& text) {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            return end != text.c_str() && *end == '\0' && std::isfinite(v) && v >= 0.0
                       ? std::string()
                       : "must be a finite number >= 0, got " + text;
          },
          "E >= 0")
      ->capture_default_str();
  cmd->add_option("--likelihood", c->likelihood,
                  "inference's likelihood of the given frames: joint (their joint conditional given the training set), "
                  "frames (each frame's own predictive density given the training set), auto (frames for the GPDM "
                  "family, joint for the CDM)")
      ->check(CLI::IsMember({"auto", "joint", "frames"}))
      ->capture_default_str();
  cmd->add_option("--starts", c->starts, "inference starts (0: one per training clip)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--refine", c->refine,
                  "run every start for --screen-iterations, then only the N lowest on (0: every start to the end)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_option("--screen-iterations", c->screen_iterations, "iterations of every start before --refine picks")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_flag("--no-variance-scale", c->no_variance_scale,
                "ignore a model file's fitted variance scale (table --fit-variance-scale): the variance as the model "
                "predicts it");
}

model::Ensemble LoadPredictionModel(const std::string& path, const PredictionFlags& flags) {
  model::Ensemble e = io::LoadEnsemble(path);
  if (flags.no_variance_scale) e.variance_scale = model::VarianceScale{};
  return e;
}

}  // namespace mfgp::apps

int main(int argc, char** argv) {
  using namespace mfgp;
  CLI::App app{"mfgp-predict: infer a clip's style and content from its first frames and predict the rest",
               "mfgp-predict"};
  apps::CommonOptions common;
  apps::AddCommonOptions(&app, &common);
  app.require_subcommand(1);
  const std::vector<apps::Subcommand> commands = {apps::AddTable(&app), apps::AddClip(&app)};
  int threads = 1;
  app.add_option("--threads", threads, "threads for dense linear algebra (Eigen/OpenMP)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  return apps::RunMain(&app, argc, argv, common, [&] {
    Eigen::setNbThreads(threads);
    for (const apps::Subcommand& s : commands) {
      if (s.command->parsed()) return s.run();
    }
    return apps::kExitUsage;  // not reached: require_subcommand(1)
  });
}
