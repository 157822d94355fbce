#include "model/shared_training.h"

#include <algorithm>
#include <memory>

#include "core/error.h"
#include "model/init.h"

namespace mfgp::model {
namespace {

enum Command { kRestart = 1, kEvaluate = 2, kEvaluateWithGradient = 3, kDone = 4 };

void Announce(Collective* collective, Command command, double argument) {
  double message[2] = {static_cast<double>(command), argument};
  collective->Broadcast(message, 2);
}

}  // namespace

ObjectiveShare ShareClips(const std::vector<ClipRows>& clips, Collective* collective) {
  const int ranks = collective->ranks(), rank = collective->rank();
  const int n = static_cast<int>(clips.size());
  if (ranks > n)
    throw Error(ErrorKind::kConfig, "ranks",
                std::to_string(ranks) + " ranks for " + std::to_string(n) + " clips: each rank needs a whole clip");
  // Boundaries b_0 = 0 < b_1 < ... < b_P = n: b_r is the first clip whose middle frame is at or past
  // r N / P of the frames, moved where needed so that every rank keeps at least one clip.
  std::vector<double> middle(static_cast<std::size_t>(n));
  double frames = 0;
  for (int c = 0; c < n; ++c) {
    middle[static_cast<std::size_t>(c)] = frames + 0.5 * clips[static_cast<std::size_t>(c)].length;
    frames += clips[static_cast<std::size_t>(c)].length;
  }
  std::vector<int> bound(static_cast<std::size_t>(ranks + 1), 0);
  bound[static_cast<std::size_t>(ranks)] = n;
  for (int r = 1; r < ranks; ++r) {
    const double target = frames * r / ranks;
    int c = 0;
    while (c < n && middle[static_cast<std::size_t>(c)] < target) ++c;
    c = std::max(c, bound[static_cast<std::size_t>(r - 1)] + 1);
    c = std::min(c, n - (ranks - r));
    bound[static_cast<std::size_t>(r)] = c;
  }
  ObjectiveShare share;
  share.collective = collective;
  share.first_clip = bound[static_cast<std::size_t>(rank)];
  share.end_clip = bound[static_cast<std::size_t>(rank + 1)];
  return share;
}

void RequireSparse(const ModelConfig& config) {
  if (!config.approximation.sparse())
    throw Error(ErrorKind::kConfig, "approximation.type",
                "an exact model trains in one process only (several ranks need a sparse approximation)");
}

ObjectiveShare PlanShare(const ModelConfig& config, const TrainingData& data, const TrainOptions& options,
                         Collective* collective) {
  ValidateConfig(config);
  ValidateTrainOptions(options);
  RequireSparse(config);
  return ShareClips(data.clips, collective);
}

void AnnounceRestart(Collective* collective, int restart) { Announce(collective, kRestart, restart); }

void AnnounceEvaluation(Collective* collective, const Eigen::VectorXd& parameters, bool gradient) {
  Announce(collective, gradient ? kEvaluateWithGradient : kEvaluate, static_cast<double>(parameters.size()));
  Eigen::VectorXd p = parameters;
  collective->Broadcast(p.data(), static_cast<std::size_t>(p.size()));
}

void AnnounceDone(Collective* collective) { Announce(collective, kDone, 0); }

void ServeTraining(const ModelConfig& config, const TrainingData& data, const std::vector<std::string>& feature_names,
                   const TrainOptions& options, Collective* collective) {
  const ObjectiveShare share = PlanShare(config, data, options, collective);  // as the root's Train does
  std::unique_ptr<MfgpObjective> objective;
  Eigen::VectorXd p, g;
  for (;;) {
    double message[2] = {0, 0};
    collective->Broadcast(message, 2);
    const int command = static_cast<int>(message[0]);
    if (command == kDone) return;
    if (command == kRestart) {
      const unsigned seed = options.seed + static_cast<unsigned>(message[1]);
      const Model model = InitialModel(config, data, feature_names, seed);
      objective = std::make_unique<MfgpObjective>(model, &share);
      continue;
    }
    if ((command != kEvaluate && command != kEvaluateWithGradient) || objective == nullptr)
      throw Error(ErrorKind::kInternal, "ServeTraining", "unexpected command " + std::to_string(command));
    p.resize(static_cast<Eigen::Index>(message[1]));
    if (p.size() != objective->NumParameters())
      throw Error(ErrorKind::kInternal, "ServeTraining",
                  "the root has " + std::to_string(p.size()) + " parameters, this rank " +
                      std::to_string(objective->NumParameters()));
    collective->Broadcast(p.data(), static_cast<std::size_t>(p.size()));
    try {
      objective->EvaluateShare(p, command == kEvaluateWithGradient ? &g : nullptr, nullptr);
    } catch (const Error&) {
      // The root meets the same failure at the same point and reports it.
    }
  }
}

}  // namespace mfgp::model
