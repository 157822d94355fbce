#include "synth/synthesis.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <utility>

#include "analysis/motion_checks.h"
#include "core/constants.h"
#include "core/error.h"
#include "core/text.h"
#include "mocap/features.h"
#include "model/posterior.h"

namespace mfgp::synth {

using model::DynamicsType;

namespace {

// The request's choice for factor f: a per-clip factor not named in the request takes the mean.
StyleChoice ChoiceFor(const model::ModelConfig& c, int f, const SynthesisRequest& request) {
  const model::FactorConfig& fc = c.factors[static_cast<std::size_t>(f)];
  const auto it = request.styles.find(fc.name);
  if (it != request.styles.end()) return it->second;
  StyleChoice mean;
  mean.kind = StyleChoice::Kind::kMean;
  return mean;
}

std::string FactorNames(const model::ModelConfig& c) {
  std::string names;
  for (int f : TiedFactors(c)) names += (names.empty() ? "" : ", ") + c.factors[static_cast<std::size_t>(f)].name;
  return names.empty() ? "none" : names;
}

// Per output row: the factor's vector under its choice.
// `members`: kHull's learned values to blend (empty: all).
MatrixXd StyleTrack(const model::Model& model, int f, const StyleChoice& choice, SampleWithin within, int rows,
                    const std::vector<bool>& members, std::mt19937_64* rng) {
  const int dim = model.config.factors[static_cast<std::size_t>(f)].dim;
  MatrixXd track(rows, dim);
  switch (choice.kind) {
    case StyleChoice::Kind::kLearned:
      track.rowwise() = model::LearnedValue(model, f, choice.value).transpose();
      break;
    case StyleChoice::Kind::kMean:
      track.rowwise() = model.factors[static_cast<std::size_t>(f)].latent.colwise().mean();
      break;
    case StyleChoice::Kind::kSampled: {
      const MatrixXd& learned = model.factors[static_cast<std::size_t>(f)].latent;
      if (within == SampleWithin::kHull) {
        // Dirichlet(1, ..., 1) weights: normalised Exp(1) draws.
        std::exponential_distribution<double> exponential(1.0);
        VectorXd w(learned.rows());
        for (Eigen::Index i = 0; i < w.size(); ++i) {
          w(i) = exponential(*rng);
          if (!members.empty() && !members[static_cast<std::size_t>(i)]) w(i) = 0.0;  // another group's value
        }
        track.rowwise() = (learned.transpose() * (w / w.sum())).transpose();
      } else {
        track.rowwise() = FitStyleGaussian(learned).Sample(rng).transpose();
      }
      break;
    }
    case StyleChoice::Kind::kTransition: {
      const VectorXd a = model::LearnedValue(model, f, choice.value);
      const VectorXd b = model::LearnedValue(model, f, choice.to);
      // Row r describes output frame r + 1. Linear in the frame between start and end [WFH07 sec. 4.2].
      for (int r = 0; r < rows; ++r) {
        const double t = std::clamp((r + 1.0 - choice.start) / std::max(1, choice.end - choice.start), 0.0, 1.0);
        track.row(r) = ((1 - t) * a + t * b).transpose();
      }
      break;
    }
  }
  return track;
}

// GPDM start clip: the training clip whose labels agree with the most requested learned values.
int ChooseStartClip(const model::Model& model, const SynthesisRequest& request,
                    const std::map<std::string, std::string>& nearest) {
  const auto& clips = model.data.clips;
  if (!request.start_clip.empty()) {
    std::string names;
    for (std::size_t c = 0; c < clips.size(); ++c) {
      if (clips[c].name == request.start_clip) return static_cast<int>(c);
      names += (c ? ", " : "") + clips[c].name;
    }
    throw Error(ErrorKind::kUsage, "SynthesisRequest.start_clip",
                "the model has no training clip '" + request.start_clip + "' (clips: " + names + ")");
  }
  int best = 0, best_score = -1;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    int score = 0;
    for (const auto& [factor, value] : nearest) {
      const int f = model::FindFactor(model.config, factor);
      const std::string* label = model::TieValue(clips[c], model.config.factors[static_cast<std::size_t>(f)].tie);
      score += label != nullptr && *label == value;
    }
    if (score > best_score) best = static_cast<int>(c), best_score = score;
  }
  return best;
}

}  // namespace

StyleGaussian FitStyleGaussian(const MatrixXd& values) {
  if (values.rows() < 1) throw Error(ErrorKind::kModel, "", "no learned values to fit a Gaussian to");
  StyleGaussian g;
  g.mean = values.colwise().mean().transpose();
  const MatrixXd centred = values.rowwise() - g.mean.transpose();
  g.covariance = centred.transpose() * centred / static_cast<double>(values.rows());
  return g;
}

VectorXd StyleGaussian::Sample(std::mt19937_64* rng) const {
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(covariance);
  std::normal_distribution<double> normal(0.0, 1.0);
  VectorXd z(mean.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = normal(*rng);
  const VectorXd scale = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return mean + eig.eigenvectors() * scale.cwiseProduct(z);
}

std::string NearestValue(const model::Model& model, int factor, const VectorXd& v) {
  const model::FactorState& s = model.factors[static_cast<std::size_t>(factor)];
  Eigen::Index best = 0;
  (s.latent.rowwise() - v.transpose()).rowwise().squaredNorm().minCoeff(&best);
  return s.values[static_cast<std::size_t>(best)];
}

bool SynthesisRequest::HasSampledStyle() const {
  for (const auto& [name, choice] : styles)
    if (choice.kind == StyleChoice::Kind::kSampled) return true;
  return false;
}

void SynthesisRequest::Validate(const model::Model& model) const {
  const model::ModelConfig& c = model.config;
  if (frames < 2 || frames > kMaxFrames) {
    throw Error(ErrorKind::kUsage, "SynthesisRequest.frames",
                "need 2.." + std::to_string(kMaxFrames) + " frames, got " + std::to_string(frames));
  }
  if (!(frame_time >= 0) || !std::isfinite(frame_time))
    throw Error(ErrorKind::kUsage, "SynthesisRequest.frame_time", "must be positive and finite");
  for (const auto& [name, choice] : styles) {
    const int f = model::FindFactor(c, name);
    if (f < 0 || c.factors[static_cast<std::size_t>(f)].tie.is_content()) {
      throw Error(ErrorKind::kUsage, "",
                  "the model has no style factor '" + name + "' (style factors: " + FactorNames(c) + ")");
    }
    if (choice.kind == StyleChoice::Kind::kTransition && !(choice.start >= 0 && choice.end > choice.start)) {
      throw Error(ErrorKind::kUsage, "SynthesisRequest.styles." + name,
                  "a transition needs 0 <= START < END, got " + std::to_string(choice.start) + ":" +
                      std::to_string(choice.end));
    }
    if (choice.kind == StyleChoice::Kind::kTransition && choice.start >= frames - 1) {
      throw Error(ErrorKind::kUsage, "SynthesisRequest.styles." + name,
                  "START " + std::to_string(choice.start) + " is not before the last frame " +
                      std::to_string(frames - 1) + ": the transition would never begin");
    }
  }
  for (int f : TiedFactors(c)) {
    const std::string& name = c.factors[static_cast<std::size_t>(f)].name;
    if (!styles.count(name) && c.factors[static_cast<std::size_t>(f)].tie.kind != model::Tie::Kind::kClip)
      throw Error(ErrorKind::kUsage, "SynthesisRequest.styles." + name,
                  "choose a value for the model's style factor '" + name + "'", ErrorProblem::kMissing);
  }
  for (const auto& [name, groups] : hull_groups) {
    const int f = model::FindFactor(c, name);
    if (f < 0 || c.factors[static_cast<std::size_t>(f)].tie.is_content() ||
        groups.size() != model.factors[static_cast<std::size_t>(f)].values.size()) {
      throw Error(ErrorKind::kUsage, "SynthesisRequest.hull_groups",
                  "need one group per learned value of a style factor, got " + std::to_string(groups.size()) +
                      " for '" + name + "'");
    }
    for (int g : groups) {
      if (g < 0) throw Error(ErrorKind::kUsage, "SynthesisRequest.hull_groups", "groups are >= 0");
    }
  }
  if (c.dynamics.type == DynamicsType::kNone) {
    throw Error(ErrorKind::kModel, "", "the model has no dynamics (dynamics.type none): nothing to run forward");
  }
  if (dtheta && c.dynamics.type != DynamicsType::kCdm)
    throw Error(ErrorKind::kUsage, "SynthesisRequest.dtheta", "only for CDM models");
  if (!start_clip.empty() && c.dynamics.type != DynamicsType::kGpdm) {
    throw Error(ErrorKind::kUsage, "SynthesisRequest.start_clip", "only for GPDM models (a CDM starts at theta0)");
  }
  if (dtheta && !(*dtheta > 0 && std::isfinite(*dtheta))) {
    throw Error(ErrorKind::kUsage, "SynthesisRequest.dtheta",
                "the step size must be positive (radians per model frame; the direction is the model's)");
  }
}

namespace {

// The learned direction of the CDM's phase (a gauge: all clips share it) and range of |dtheta|.
struct DthetaRange {
  double sign = 1, mean_abs = 1;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;  // |dtheta|
};
DthetaRange LearnedDtheta(const model::Model& model) {
  DthetaRange d;
  double sum = 0;
  for (const model::ClipPhase& p : model.phases) {
    sum += p.dtheta, d.lo = std::min(d.lo, std::abs(p.dtheta)), d.hi = std::max(d.hi, std::abs(p.dtheta));
  }
  d.sign = sum < 0 ? -1.0 : 1.0;
  d.mean_abs = model.phases.empty() ? 1.0 : std::abs(sum) / static_cast<double>(model.phases.size());
  return d;
}

// Step 1: each tied factor's vector per output row, its nearest learned value and its distance to
// the learned values' hull at row 0. SampleWithin::kRange redraws the sampled factors while the
// bilinear dtheta at row 0 is outside the learned range (widened by the margin).
void StyleTracks(const model::Model& model, const SynthesisRequest& request, int rows, Synthesis* out) {
  const model::ModelConfig& c = model.config;
  std::mt19937_64 rng(request.seed);
  out->style.resize(c.factors.size());
  const std::vector<int> tied = TiedFactors(c), step_factors = StepFactors(c);
  const bool check_range = request.sample_within == SampleWithin::kRange && request.HasSampledStyle() &&
                           c.dynamics.type == DynamicsType::kCdm && step_factors.size() == 2 && !model.phases.empty();
  std::optional<BilinearStepModel> step;
  DthetaRange range;
  if (check_range) step = FitStepModel(model), range = LearnedDtheta(model);
  // kHull's group for this motion (request.hull_groups), and each sampled factor's values.
  std::map<int, std::vector<bool>> members;
  if (request.sample_within == SampleWithin::kHull && !request.hull_groups.empty()) {
    out->hull_group = request.hull_group;
    for (int f : tied) {  // a grouped factor's learned value fixes the group
      const model::FactorConfig& fc = c.factors[static_cast<std::size_t>(f)];
      const auto g = request.hull_groups.find(fc.name);
      const StyleChoice choice = ChoiceFor(c, f, request);
      if (g == request.hull_groups.end() || choice.kind != StyleChoice::Kind::kLearned || out->hull_group >= 0)
        continue;
      const std::vector<std::string>& values = model.factors[static_cast<std::size_t>(f)].values;
      const auto v = std::find(values.begin(), values.end(), choice.value);
      if (v != values.end()) out->hull_group = g->second[static_cast<std::size_t>(v - values.begin())];
    }
    for (int f : tied) {
      const model::FactorConfig& fc = c.factors[static_cast<std::size_t>(f)];
      const auto g = request.hull_groups.find(fc.name);
      if (g == request.hull_groups.end() || ChoiceFor(c, f, request).kind != StyleChoice::Kind::kSampled) continue;
      if (out->hull_group < 0) {  // that of a learned value drawn uniformly
        std::uniform_int_distribution<std::size_t> pick(0, g->second.size() - 1);
        out->hull_group = g->second[pick(rng)];
      }
      std::vector<bool>& m = members[f];
      for (int group : g->second) m.push_back(group == out->hull_group);
      if (std::find(m.begin(), m.end(), true) == m.end()) {
        throw Error(ErrorKind::kUsage, "SynthesisRequest.hull_groups",
                    "factor '" + fc.name + "' has no learned value in group " + std::to_string(out->hull_group));
      }
    }
  }
  for (int f : tied) {
    if (ChoiceFor(c, f, request).kind != StyleChoice::Kind::kSampled || request.sample_within != SampleWithin::kHull)
      continue;
    const std::vector<std::string>& values = model.factors[static_cast<std::size_t>(f)].values;
    std::vector<std::string>& names = out->blended[c.factors[static_cast<std::size_t>(f)].name];
    for (std::size_t v = 0; v < values.size(); ++v)
      if (!members.count(f) || members[f][v]) names.push_back(values[v]);
  }
  constexpr int kMaxDraws = 1000;
  const std::vector<bool> all;
  for (int draw = 0;; ++draw) {
    for (int f : tied) {
      out->style[static_cast<std::size_t>(f)] = StyleTrack(model, f, ChoiceFor(c, f, request), request.sample_within,
                                                           rows, members.count(f) ? members[f] : all, &rng);
    }
    if (!check_range) break;
    const double d =
        range.sign * step->Predict(out->style[static_cast<std::size_t>(step_factors[0])].row(0).transpose(),
                                   out->style[static_cast<std::size_t>(step_factors[1])].row(0).transpose());
    if (d >= range.lo * (1 - request.dtheta_margin) && d <= range.hi * (1 + request.dtheta_margin)) break;
    if (draw + 1 == kMaxDraws) {
      throw Error(ErrorKind::kNumeric, "SynthesisRequest.sample_within",
                  StringPrintf("no Gaussian sample in %d draws has its dtheta within the learned %.4f .. %.4f "
                               "(margin %.0f%%): sample within the hull instead",
                               kMaxDraws, range.sign * range.lo, range.sign * range.hi, 100 * request.dtheta_margin));
    }
    ++out->rejected_samples;
  }
  for (int f : tied) {
    const std::string& name = c.factors[static_cast<std::size_t>(f)].name;
    const VectorXd v = out->style[static_cast<std::size_t>(f)].row(0).transpose();
    out->nearest[name] = NearestValue(model, f, v);
    out->hull_distance[name] = HullDistance(model.factors[static_cast<std::size_t>(f)].latent, v);
  }
}

// Step 2 (CDM): the phase advances by r dtheta per output row, dtheta from the step model at the
// row's style (or the request's); returns the per-row velocity scale (r, times the cadence ratio
// when --dtheta overrides the step model).
VectorXd CdmContent(const model::Model& model, const SynthesisRequest& request, int rows, double r, Synthesis* out) {
  const model::ModelConfig& c = model.config;
  VectorXd velocity_scale = VectorXd::Constant(rows, r);
  const std::vector<int> step_factors = StepFactors(c);
  const bool have_step = step_factors.size() == 2;
  if (have_step) {
    out->step_model = FitStepModel(model);
  } else if (!request.dtheta) {
    throw Error(
        ErrorKind::kModel, "",
        "this CDM has no two style factors (not tied to \"clip\") for the bilinear step model (style factors: " +
            FactorNames(c) + "): give a step size (SynthesisRequest.dtheta)");
  }
  const DthetaRange learned = LearnedDtheta(model);
  const double sign = learned.sign, mean_abs = learned.mean_abs, lo = learned.lo, hi = learned.hi;
  out->learned_dtheta_lo = sign * lo;
  out->learned_dtheta_hi = sign * hi;
  out->dtheta.resize(rows);
  out->content.resize(rows, 2);
  double theta = request.theta0, slowest = std::numeric_limits<double>::infinity(), fastest = -slowest;
  for (int j = 0; j < rows; ++j) {
    const double step =
        have_step ? out->step_model->Predict(out->style[static_cast<std::size_t>(step_factors[0])].row(j).transpose(),
                                             out->style[static_cast<std::size_t>(step_factors[1])].row(j).transpose())
                  : sign * mean_abs;
    slowest = std::min(slowest, step * sign);
    fastest = std::max(fastest, step * sign);
    out->dtheta(j) = request.dtheta ? sign * *request.dtheta : step;
    if (request.dtheta && std::abs(step) > 1e-12) velocity_scale(j) *= *request.dtheta / std::abs(step);
    // Row j describes frame j + 1 and sits at theta0 + j r dtheta, as row 0 of a training clip
    // sits at its theta0 [WFH07 sec. 3, CDM].
    out->content(j, 0) = std::cos(theta);
    out->content(j, 1) = std::sin(theta);
    theta += r * out->dtheta(j);
  }
  // The bilinear model extrapolates freely; say so when it leaves the learned range far behind.
  if (!request.dtheta && slowest <= 0.5 * lo) {
    out->warnings.push_back(StringPrintf(
        "dtheta %.4f from the bilinear model is far below the learned %.4f .. %.4f: the cycle will look frozen%s",
        sign * slowest, sign * lo, sign * hi, slowest <= 0 ? " or reversed" : ""));
  }
  if (!request.dtheta && fastest >= 1.5 * hi) {
    out->warnings.push_back(StringPrintf(
        "dtheta %.4f from the bilinear model is far above the learned %.4f .. %.4f: the cycle will look hurried",
        sign * fastest, sign * lo, sign * hi));
  }
  return velocity_scale;
}

// Step 2 (GPDM): mean prediction of the dynamics from a training clip's first content point at the
// model's rate, sampled at the output rate by linear interpolation.
void GpdmContent(const model::Model& model, const SynthesisRequest& request, int rows, double r, Synthesis* out) {
  const int clip = ChooseStartClip(model, request, out->nearest);
  out->start_clip = model.data.clips[static_cast<std::size_t>(clip)].name;
  const MatrixXd& latent = model.factors[static_cast<std::size_t>(model.config.ContentFactor())].latent;
  const int steps = static_cast<int>(std::ceil(rows * r)) + 2;
  MatrixXd x(steps, latent.cols());
  x.row(0) = latent.row(model.data.clips[static_cast<std::size_t>(clip)].start);
  const model::DynamicsPosterior dynamics(model, &out->jitter);
  for (int k = 1; k < steps; ++k) x.row(k) = dynamics.MeanStep(x.row(k - 1));  // [Wang et al. 2006]
  out->content.resize(rows, latent.cols());
  for (int j = 0; j < rows; ++j) {
    const double t = j * r;  // model frames after the start point (row 0, as in its clip)
    const int k = std::min(static_cast<int>(std::floor(t)), steps - 2);
    const double a = t - k;
    out->content.row(j) = (1 - a) * x.row(k) + a * x.row(k + 1);
  }
}

// Step 3: the posterior mean at (style_j, x_j) [WFH07 eq. 6], in chunks of rows (their matrices
// stay in the cache), un-normalised.
void Poses(const model::Model& model, const model::MappingPosterior& posterior, int rows, Synthesis* out) {
  out->features.resize(rows, model.data.num_dims());
  constexpr int kPoseChunk = 256;
  for (int begin = 0; begin < rows; begin += kPoseChunk) {
    const int n = std::min(kPoseChunk, rows - begin);
    out->features.middleRows(begin, n) =
        model.data.normalisation.Undo(posterior.At(RowInputs(model, *out, begin, n), false).mean);
  }
}

// Step 4: the vertical velocity's drift per row (see Synthesis::vertical_drift).
VectorXd VerticalDrift(const model::Model& model, const model::MappingPosterior& posterior,
                       const VectorXd& velocity_scale, const Synthesis& out) {
  const model::ModelConfig& c = model.config;
  const int rows = static_cast<int>(out.features.rows());
  const int content_factor = c.ContentFactor();
  VectorXd drift(rows);
  if (c.dynamics.type == DynamicsType::kCdm) {
    // Rows whose style differs from the previous row's get the cycle mean at their style: 64
    // phases each, evaluated in chunks of rows.
    constexpr int kPhases = 64, kChunk = 4;  // small chunks: their matrices stay in the cache (and off mmap)
    MatrixXd circle(kPhases, 2);
    for (int k = 0; k < kPhases; ++k) circle.row(k) << std::cos(kTwoPi * k / kPhases), std::sin(kTwoPi * k / kPhases);
    std::vector<int> fresh;
    for (int j = 0; j < rows; ++j) {
      bool same = j > 0;
      for (std::size_t f = 0; same && f < c.factors.size(); ++f)
        same = out.style[f].rows() == 0 || out.style[f].row(j) == out.style[f].row(j - 1);
      if (!same) fresh.push_back(j);
    }
    for (std::size_t begin = 0; begin < fresh.size(); begin += kChunk) {
      const int n = static_cast<int>(std::min<std::size_t>(kChunk, fresh.size() - begin));
      model::Inputs cycle(c.factors.size());
      for (std::size_t f = 0; f < c.factors.size(); ++f) {
        cycle[f].resize(n * kPhases, static_cast<int>(f) == content_factor ? 2 : out.style[f].cols());
        for (int i = 0; i < n; ++i) {
          cycle[f].middleRows(i * kPhases, kPhases) =
              static_cast<int>(f) == content_factor
                  ? circle
                  : MatrixXd(out.style[f].row(fresh[begin + static_cast<std::size_t>(i)]).replicate(kPhases, 1));
        }
      }
      // Un-normalised vertical velocity y = mean + std * y_n of the one column needed.
      const VectorXd vy = (model.data.normalisation.std(mocap::kRootVerticalVelocity) *
                           posterior.At(cycle, false, mocap::kRootVerticalVelocity).mean.col(0))
                              .array() +
                          model.data.normalisation.mean(mocap::kRootVerticalVelocity);
      for (int i = 0; i < n; ++i) {
        const int j = fresh[begin + static_cast<std::size_t>(i)];
        drift(j) = velocity_scale(j) * vy.segment(i * kPhases, kPhases).mean();
      }
    }
    for (int j = 1; j < rows; ++j) {
      if (!std::binary_search(fresh.begin(), fresh.end(), j)) drift(j) = drift(j - 1);
    }
  } else {
    // GPDM: the local cycle mean, a moving average over one period of the content (in output
    // frames), the window kept inside the motion.
    const double period = analysis::CyclePeriod(out.content);
    const int w = std::isfinite(period) ? std::clamp(static_cast<int>(std::lround(period)), 1, rows) : rows;
    const VectorXd v = out.features.col(mocap::kRootVerticalVelocity);
    for (int j = 0; j < rows; ++j) {
      const int begin = std::clamp(j - w / 2, 0, rows - w);
      drift(j) = v.segment(begin, w).mean();
    }
  }
  return drift;
}

}  // namespace

model::Inputs RowInputs(const model::Model& model, const Synthesis& synthesis, int begin, int n) {
  const model::ModelConfig& c = model.config;
  model::Inputs inputs(c.factors.size());
  for (std::size_t f = 0; f < c.factors.size(); ++f) {
    inputs[f] = static_cast<int>(f) == c.ContentFactor() ? MatrixXd(synthesis.content.middleRows(begin, n))
                                                         : MatrixXd(synthesis.style[f].middleRows(begin, n));
  }
  return inputs;
}

Synthesis Synthesise(const model::Model& model, const SynthesisRequest& request) {
  request.Validate(model);
  const int rows = request.frames - 1;
  Synthesis out;
  out.model_frame_time = model::ModelFrameTime(model);
  out.frame_time = request.frame_time > 0 ? request.frame_time : out.model_frame_time;
  const double r = out.frame_time / out.model_frame_time;  // model frames per output frame
  StyleTracks(model, request, rows, &out);
  // Velocity features are differences per model frame; per output frame they scale by r.
  VectorXd velocity_scale = VectorXd::Constant(rows, r);
  if (model.config.dynamics.type == DynamicsType::kCdm) {
    velocity_scale = CdmContent(model, request, rows, r, &out);
  } else {
    GpdmContent(model, request, rows, r, &out);  // Validate refuses dynamics "none"
  }
  const model::MappingPosterior posterior(model, &out.jitter);
  Poses(model, posterior, rows, &out);
  if (out.features.cols() != mocap::kNumFeatures) return out;
  out.features.rightCols(mocap::kNumFeatures - mocap::kNumAngleFeatures).array().colwise() *= velocity_scale.array();
  const VectorXd drift = VerticalDrift(model, posterior, velocity_scale, out);
  out.vertical_drift = drift.sum();
  out.vertical_drift_removed = request.remove_vertical_drift;
  if (request.remove_vertical_drift) out.features.col(mocap::kRootVerticalVelocity) -= drift;
  return out;
}

}  // namespace mfgp::synth
