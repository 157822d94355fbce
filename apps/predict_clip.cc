// mfgp-predict clip: predict one clip from its first frames [WFH07 sec. 4.1] with a model or an
// ensemble; writes per frame the predicted, true and predictive variance of every feature as CSV,
// and on request the given frames followed by the prediction (and by the truth) as BVH and an SVG
// plot of a few features with the +-2 sd band.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli_common.h"
#include "core/atomic_file.h"
#include "core/text.h"
#include "eval/prediction_motion.h"
#include "io/csv.h"
#include "io/data_root.h"
#include "io/model_json.h"
#include "mocap/amc.h"
#include "mocap/asf.h"
#include "mocap/bvh.h"
#include "predict_commands.h"
#include "synth/synthesis.h"
#include "viz/prediction_plot.h"

namespace mfgp::apps {

namespace {

struct ClipFlags {
  PredictionFlags prediction;
  std::string model, asf, amc, output, bvh, truth_bvh, plot;
  std::vector<std::string> plot_features;
  int start = 0, given = 25, predict = 40, downsample = 0;
};

// The plot's columns: the named features, or the six joint angles of largest variance in the clip.
std::vector<int> PlotColumns(const ClipFlags& f, const model::Model& m, const Eigen::MatrixXd& raw) {
  if (f.plot_features.empty()) return viz::LargestVarianceColumns(raw, mocap::kNumAngleFeatures, 6);
  std::vector<int> cols;
  for (const std::string& name : f.plot_features) {
    const auto it = std::find(m.feature_names.begin(), m.feature_names.end(), name);
    if (it == m.feature_names.end()) {
      throw Error(ErrorKind::kUsage, "--plot-features", "no feature '" + name + "' (e.g. lfemur.x, rtibia.rx)");
    }
    cols.push_back(static_cast<int>(it - m.feature_names.begin()));
  }
  return cols;
}

void LogInference(const model::Model& m, const eval::CaseResult& r) {
  const eval::InferenceSummary& is = r.inferred.summary;
  spdlog::debug(
      "inference (member 1 of {}): {} starts (best {}), {} iterations, {} evaluations, objective {:.6g}, {}; jitter "
      "{} times (max {:.1e})",
      r.members, is.starts, is.best_start + 1, is.iterations, is.evaluations, is.objective, is.termination,
      is.jitter.events, is.jitter.max_relative_jitter);
  for (std::size_t f = 0; f < m.config.factors.size(); ++f) {
    const Eigen::VectorXd& v = r.inferred.factor_vectors[f];
    if (v.size() == 0) continue;
    std::string text;
    for (Eigen::Index k = 0; k < v.size(); ++k) text += (k ? ", " : "") + std::to_string(v[k]);
    spdlog::debug("inferred {}: [{}] (norm {:.3f}; nearest learned value {})", m.config.factors[f].name, text, v.norm(),
                  synth::NearestValue(m, static_cast<int>(f), v));
  }
  if (m.config.dynamics.type == model::DynamicsType::kCdm) {
    spdlog::debug("inferred phase: theta0 {:.4f}, dtheta {:.4f}", r.inferred.theta0, r.inferred.dtheta);
  }
  const eval::ExtrapolationSummary& es = r.extrapolation;
  spdlog::debug("extrapolation: content {}, conditioned on {}, {} iterations, {}; jitter {} times", es.content,
                es.conditioned, es.iterations, es.termination.empty() ? "-" : es.termination, es.jitter.events);
  if (es.effective_samples > 0) {
    spdlog::debug("content samples (member 1): worth {:.1f} equally weighted ones", es.effective_samples);
  }
}

int RunClip(const ClipFlags& f) {
  const model::Ensemble ensemble = LoadPredictionModel(f.model, f.prediction);
  const model::Model& m = ensemble.best();
  const std::string root = DataRootFor({f.asf, f.amc}, f.prediction.data);
  const mocap::Skeleton skeleton = mocap::LoadSkeleton(io::ResolveInputPath(f.asf, root));
  const int ds = f.downsample > 0 ? f.downsample : m.provenance.downsample;
  const mocap::Motion motion = mocap::Downsample(mocap::LoadMotion(io::ResolveInputPath(f.amc, root), skeleton), ds);
  const mocap::EncodedClip encoded = mocap::EncodeFeatures(skeleton, motion);
  const eval::CaseSpec c{f.start, f.given, f.predict};
  const model::Normalisation& unit = m.data.normalisation;
  const eval::CaseResult r =
      eval::RunCase(ensemble, encoded.features, c, eval::Method::kModel, PredictionOptionsFrom(f.prediction), unit);
  const Eigen::MatrixXd predicted_raw = unit.Undo(r.predicted);
  const Eigen::VectorXd std2 = unit.std.array().square();
  const Eigen::MatrixXd variance_raw = (r.variance.array().rowwise() * std2.transpose().array()).matrix();
  AtomicOutputs outputs;  // every file or none
  io::FeatureBlock block;
  block.clip = std::filesystem::path(f.amc).stem().string();
  std::vector<std::string> names = {"rms", "latent_distance"};
  for (const char* kind : {"pred.", "true.", "var."}) {
    for (const std::string& n : m.feature_names) names.push_back(kind + n);
  }
  block.values.resize(f.predict, 2 + 3 * m.data.num_dims());
  block.values << r.frame_rms, r.latent_distance, predicted_raw, unit.Undo(r.truth), variance_raw;
  for (int t = 0; t < f.predict; ++t) {
    block.frames.push_back(f.start + f.given + t + 1);
    block.source_frames.push_back(motion.SourceFrame(f.start + f.given + t + 1));
  }
  outputs.Add(f.output, io::FormatFeatureCsv(names, std::vector<io::FeatureBlock>{block}));
  if (!f.bvh.empty() || !f.truth_bvh.empty()) {
    const eval::PredictionMotions motions =
        eval::MakePredictionMotions(skeleton, encoded, c, predicted_raw, motion.frame_time);
    if (!f.bvh.empty()) outputs.Add(f.bvh, mocap::FormatBvh(skeleton, motions.predicted, {}));
    if (!f.truth_bvh.empty()) outputs.Add(f.truth_bvh, mocap::FormatBvh(skeleton, motions.truth, {}));
  }
  if (!f.plot.empty()) {
    const std::vector<int> cols = PlotColumns(f, m, encoded.features.middleRows(f.start, f.given + f.predict));
    viz::PredictionPlotData p;
    p.title = m.config.name + (ensemble.size() > 1 ? " (" + std::to_string(ensemble.size()) + " fits)" : "") + ", " +
              block.clip + ": " + std::to_string(f.given) + " frames given, " + std::to_string(f.predict) +
              " predicted";
    p.first_frame = f.start + 1;
    const Eigen::MatrixXd given = encoded.features.middleRows(f.start, f.given);
    const Eigen::MatrixXd truth = unit.Undo(r.truth);
    p.given.resize(f.given, static_cast<Eigen::Index>(cols.size()));
    p.truth.resize(f.predict, p.given.cols());
    p.mean.resize(f.predict, p.given.cols());
    p.sd.resize(f.predict, p.given.cols());
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const Eigen::Index j = static_cast<Eigen::Index>(k);
      p.feature_names.push_back(m.feature_names[static_cast<std::size_t>(cols[k])]);
      p.given.col(j) = given.col(cols[k]);
      p.truth.col(j) = truth.col(cols[k]);
      p.mean.col(j) = predicted_raw.col(cols[k]);
      p.sd.col(j) = variance_raw.col(cols[k]).cwiseSqrt();
    }
    outputs.Add(f.plot, viz::PredictionPlot(p));
  }
  outputs.Commit();
  std::printf(
      "| model | clip | given | predicted | RMS (normalised) | RMS (degrees) | within 2 sd | NLPD |\n"
      "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n"
      "| %s | %s | %d | %d | %.3f | %.2f | %.3f | %.3f |\n",
      eval::ColumnNames({ensemble})[0].c_str(), block.clip.c_str(), f.given, f.predict, r.rms, r.rms_deg,
      r.calibration.coverage2, r.calibration.nlpd);
  LogInference(m, r);
  spdlog::info(
      "wrote {} (per frame: RMS, latent distance to the training content; predicted, true and predictive variance of "
      "every feature, raw units){}{}{}",
      f.output, f.bvh.empty() ? "" : ", " + f.bvh, f.truth_bvh.empty() ? "" : ", " + f.truth_bvh,
      f.plot.empty() ? "" : ", " + f.plot);
  return kExitOk;
}

}  // namespace

Subcommand AddClip(CLI::App* app) {
  auto f = std::make_shared<ClipFlags>();
  CLI::App* clip = app->add_subcommand(
      "clip", "Predict one clip; write predicted, true and variance features as CSV (and BVH, a plot)");
  clip->add_option("--model", f->model, "model file (a model or an ensemble)")->required()->check(CLI::ExistingFile);
  clip->add_option("--asf", f->asf, "skeleton (.asf); a path, or relative to the data folder")->required();
  clip->add_option("--amc", f->amc, "motion (.amc); a path, or relative to the data folder")->required();
  clip->add_option("--start", f->start, "first given frame (after downsampling)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  clip->add_option("--given", f->given, "frames given")->check(CLI::Range(2, 100000))->capture_default_str();
  clip->add_option("--predict", f->predict, "frames predicted")->check(CLI::Range(1, 100000))->capture_default_str();
  clip->add_option("--downsample", f->downsample, "downsampling (default: the model's)")->check(CLI::Range(1, 1000));
  clip->add_option("-o,--output", f->output, "output CSV (written atomically)")->required();
  clip->add_option("--bvh", f->bvh, "also write the given frames followed by the predicted ones as BVH");
  clip->add_option("--truth-bvh", f->truth_bvh, "also write the given frames followed by the true ones as BVH");
  clip->add_option("--plot", f->plot,
                   "also write an SVG plot of given, true and predicted values with the +-2 sd band");
  clip->add_option("--plot-features", f->plot_features,
                   "features to plot, comma-separated names (default: the six joint angles of largest variance)")
      ->delimiter(',');
  AddPredictionFlags(clip, &f->prediction);
  return {clip, [f] { return RunClip(*f); }};
}

}  // namespace mfgp::apps
