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

namespace {

// The model's values in one order: each factor's latents, the phases, the hyperparameters, the
// inducing inputs; appended to `out` (kRead), or written from it into the model (kWrite), or only
// counted (kCount). Returns how many.
enum class StateAccess { kCount, kRead, kWrite };
std::size_t StateValues(Model* model, std::vector<double>* out, StateAccess access) {
  std::size_t k = 0;
  auto visit = [&](double* values, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i, ++k) {
      if (access == StateAccess::kWrite) values[i] = (*out)[k];
      if (access == StateAccess::kRead) out->push_back(values[i]);
    }
  };
  for (FactorState& s : model->factors) visit(s.latent.data(), static_cast<std::size_t>(s.latent.size()));
  for (ClipPhase& p : model->phases) {
    visit(&p.theta0, 1);
    visit(&p.dtheta, 1);
  }
  visit(&model->hyper.beta, 1);
  visit(model->hyper.gamma.data(), model->hyper.gamma.size());
  visit(model->hyper.w.data(), static_cast<std::size_t>(model->hyper.w.size()));
  visit(model->hyper.alpha, 4);
  for (MatrixXd& u : model->inducing) visit(u.data(), static_cast<std::size_t>(u.size()));
  visit(model->dynamics_inducing.data(), static_cast<std::size_t>(model->dynamics_inducing.size()));
  return k;
}

// The shapes of the values StateValues visits.
std::vector<double> StateShapes(const Model& model) {
  std::vector<double> shapes;
  for (const FactorState& s : model.factors) {
    shapes.push_back(static_cast<double>(s.latent.rows()));
    shapes.push_back(static_cast<double>(s.latent.cols()));
  }
  shapes.push_back(static_cast<double>(model.phases.size()));
  shapes.push_back(static_cast<double>(model.hyper.gamma.size()));
  shapes.push_back(static_cast<double>(model.hyper.w.size()));
  shapes.push_back(static_cast<double>(model.inducing.size()));
  for (const MatrixXd& u : model.inducing) {
    shapes.push_back(static_cast<double>(u.rows()));
    shapes.push_back(static_cast<double>(u.cols()));
  }
  shapes.push_back(static_cast<double>(model.dynamics_inducing.rows()));
  shapes.push_back(static_cast<double>(model.dynamics_inducing.cols()));
  return shapes;
}

// The shapes StateShapes gives for a model of `frame`'s structure (ModelFrame: configuration,
// clips, factor indices and values): what InitialModel makes of it.
std::vector<double> ExpectedShapes(const Model& frame) {
  const ModelConfig& c = frame.config;
  const int content = c.ContentFactor();
  const bool cdm = c.dynamics.type == DynamicsType::kCdm;
  std::vector<double> shapes, columns;
  for (std::size_t f = 0; f < c.factors.size(); ++f) {
    const bool is_content = static_cast<int>(f) == content;
    shapes.push_back(static_cast<double>(is_content ? frame.factors[f].index.size() : frame.factors[f].values.size()));
    columns.push_back(is_content && cdm ? 2.0 : c.factors[f].dim);
    shapes.push_back(columns.back());
  }
  shapes.push_back(cdm ? static_cast<double>(frame.data.clips.size()) : 0.0);
  shapes.push_back(static_cast<double>(c.factors.size()));
  shapes.push_back(static_cast<double>(frame.data.num_dims()));
  const bool sparse = c.approximation.sparse();
  shapes.push_back(sparse ? static_cast<double>(c.factors.size()) : 0.0);
  for (std::size_t f = 0; sparse && f < c.factors.size(); ++f) {
    shapes.push_back(c.approximation.inducing);
    shapes.push_back(columns[f]);
  }
  const bool dynamics = sparse && c.dynamics.type == DynamicsType::kGpdm && content >= 0;
  shapes.push_back(
      dynamics ? (c.approximation.dynamics_inducing > 0 ? c.approximation.dynamics_inducing : c.approximation.inducing)
               : 0.0);
  shapes.push_back(dynamics ? columns[static_cast<std::size_t>(content)] : 0.0);
  return shapes;
}

}  // namespace

void ShareModelState(Collective* collective, Model* model) {
  std::vector<double> shapes = collective->root() ? StateShapes(*model) : ExpectedShapes(*model);
  const std::vector<double> mine = shapes;
  double count = static_cast<double>(shapes.size());
  collective->Broadcast(&count, 1);
  shapes.resize(static_cast<std::size_t>(count));
  collective->Broadcast(shapes.data(), shapes.size());
  if (shapes != mine)
    throw Error(ErrorKind::kInternal, "ShareModelState", "the root's model has another structure than this rank's");
  std::vector<double> values;
  if (collective->root()) {
    StateValues(model, &values, StateAccess::kRead);
  } else {
    std::size_t k = 0;
    auto next = [&] { return static_cast<Eigen::Index>(shapes[k++]); };
    for (FactorState& s : model->factors) {
      const Eigen::Index rows = next(), cols = next();
      s.latent.resize(rows, cols);
    }
    model->phases.resize(static_cast<std::size_t>(next()));
    model->hyper.gamma.resize(static_cast<std::size_t>(next()));
    model->hyper.w.resize(next());
    model->inducing.resize(static_cast<std::size_t>(next()));
    for (MatrixXd& u : model->inducing) {
      const Eigen::Index rows = next(), cols = next();
      u.resize(rows, cols);
    }
    const Eigen::Index rows = next(), cols = next();
    model->dynamics_inducing.resize(rows, cols);
    values.resize(StateValues(model, nullptr, StateAccess::kCount));
  }
  collective->Broadcast(values.data(), values.size());
  if (!collective->root()) StateValues(model, &values, StateAccess::kWrite);
}

void ServeTraining(const ModelConfig& config, const TrainingData& data, const MatrixXd* own_y,
                   const std::vector<std::string>& feature_names, const TrainOptions& options, Collective* collective) {
  ObjectiveShare share = PlanShare(config, data, options, collective);  // as the root's Train does
  share.own_y = own_y;
  std::unique_ptr<MfgpObjective> objective;
  Eigen::VectorXd p, g;
  for (;;) {
    double message[2] = {0, 0};
    collective->Broadcast(message, 2);
    const int command = static_cast<int>(message[0]);
    if (command == kDone) return;
    if (command == kRestart) {
      // The root's InitialModel(seed + restart), which needs every clip's rows: its values arrive.
      Model model = ModelFrame(config, data, feature_names);
      ShareModelState(collective, &model);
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
