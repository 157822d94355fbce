#include "synth/generate.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "core/error.h"
#include "mocap/features.h"
#include "core/constants.h"

namespace mfgp::synth {

GeneratedMotion GenerateMotion(const model::Model& model, const mocap::Skeleton& skeleton, Synthesis synthesis) {
  if (model.data.num_dims() != mocap::kNumFeatures) {
    throw Error(ErrorKind::kModel, "", "the model has " + std::to_string(model.data.num_dims()) + " output dimensions; decoding a motion needs the " +
                                           std::to_string(mocap::kNumFeatures) + "-D pose feature");
  }
  mocap::CheckFeatureSkeleton(skeleton);
  GeneratedMotion g;
  g.synthesis = std::move(synthesis);
  if (!g.synthesis.features.allFinite()) throw Error(ErrorKind::kNumeric, "", "the synthesised features have non-finite values");
  g.motion = mocap::DecodeFeatures(skeleton, g.synthesis.features, mocap::StartState{}, g.synthesis.frame_time);
  if (!g.motion.values.allFinite()) throw Error(ErrorKind::kNumeric, "", "the decoded motion has non-finite values");
  analysis::PlaceOnGround(skeleton, 0.0, &g.motion);
  g.report = analysis::CheckMotion(skeleton, g.motion);
  const VectorXd& d = g.synthesis.dtheta;
  g.expected_frequency_hz = d.size() > 0 && d.maxCoeff() - d.minCoeff() <= 1e-12 * std::abs(d(0))
                                ? std::abs(d(0)) / (kTwoPi * g.synthesis.model_frame_time)
                                : std::numeric_limits<double>::quiet_NaN();
  return g;
}

std::string DefaultSkeletonAsf(const model::Model& model, const std::string& subject) {
  if (model.provenance.clips.empty()) throw Error(ErrorKind::kModel, "provenance.clips", "the model records no training clips (give --asf)");
  for (const model::ProvenanceClip& p : model.provenance.clips) {
    for (const model::ClipRows& c : model.data.clips) {
      const auto it = c.labels.find("subject");
      if (c.name == p.name && it != c.labels.end() && it->second == subject) return p.asf;
    }
  }
  return model.provenance.clips.front().asf;
}

}  // namespace mfgp::synth

namespace mfgp::synth {

namespace {

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string Sci(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.1e", v);
  return buf;
}

std::string VectorText(const VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Fixed(v(i), 3);
  return s + "]";
}

double FirstLastDtheta(const GeneratedMotion& g, bool last) {
  const VectorXd& d = g.synthesis.dtheta;
  if (d.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  return last ? d(d.size() - 1) : d(0);
}

}  // namespace

ReferenceFigures MeasureReference(const std::string& label, const std::vector<ReferenceClip>& clips) {
  ReferenceFigures r;
  r.label = label;
  std::vector<analysis::SkateReport> skates;
  double sum = 0, distance = 0, seconds = 0;
  int n = 0;
  for (const ReferenceClip& c : clips) {
    const analysis::MotionReport m = analysis::CheckMotion(*c.skeleton, *c.motion);
    r.clips.push_back(c.name);
    skates.push_back(m.skate);
    if (std::isfinite(m.frequency_hz)) sum += m.frequency_hz, ++n;
    distance += m.distance;
    seconds += (c.motion->num_frames() - 1) * c.motion->frame_time;
  }
  r.speed = seconds > 0 ? distance / seconds : std::numeric_limits<double>::quiet_NaN();
  r.skate = analysis::PoolSkate(skates);
  r.frequency_hz = n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
  return r;
}

std::string FormatGenerationReport(const model::Model& model, const GeneratedMotion& g,
                                   const std::vector<ReferenceFigures>& references) {
  const Synthesis& s = g.synthesis;
  std::string out;
  for (std::size_t f = 0; f < s.style.size(); ++f) {
    if (s.style[f].rows() == 0) continue;
    const std::string& name = model.config.factors[f].name;
    out += "- " + name + ": " + VectorText(s.style[f].row(0).transpose());
    if (s.style[f].rows() > 1 && (s.style[f].row(0) - s.style[f].row(s.style[f].rows() - 1)).norm() > 0) {
      out += " -> " + VectorText(s.style[f].row(s.style[f].rows() - 1).transpose());
    }
    out += " (nearest learned value at the start: " + s.nearest.at(name) + ")\n";
  }
  if (s.step_model) {
    out += "- bilinear step model: fitted to " + std::to_string(model.data.clips.size()) + " clips, rank " +
           std::to_string(s.step_model->rank) + ", RMS residual " + Sci(s.step_model->rms_residual) + " rad/frame\n";
  }
  if (s.dtheta.size() > 0) {
    out += "- dtheta: " + Fixed(FirstLastDtheta(g, false), 4);
    if (FirstLastDtheta(g, true) != FirstLastDtheta(g, false)) out += " -> " + Fixed(FirstLastDtheta(g, true), 4);
    out += " rad per model frame\n";
  }
  for (const std::string& w : s.warnings) out += "- warning: " + w + "\n";
  if (!s.start_clip.empty()) out += "- dynamics started at the first content point of training clip " + s.start_clip + "\n";
  out += "- " + std::to_string(g.motion.num_frames()) + " frames at " + Fixed(1.0 / s.frame_time, 2) + " Hz (model: " +
         Fixed(1.0 / s.model_frame_time, 2) + " Hz), " + Fixed((g.motion.num_frames() - 1) * s.frame_time, 2) + " s\n\n";

  const analysis::MotionReport& m = g.report;
  out += "| check | generated";
  for (const ReferenceFigures& r : references) {
    out += " | real " + r.label + " (" + std::to_string(r.clips.size()) + (r.clips.size() == 1 ? " clip)" : " clips)");
  }
  out += " |\n| --- | ---:";
  for (std::size_t i = 0; i < references.size(); ++i) out += " | ---:";
  out += " |\n";
  auto row = [&](const std::string& name, const std::string& value, auto ref) {
    out += "| " + name + " | " + value;
    for (const ReferenceFigures& r : references) out += " | " + ref(r);
    out += " |\n";
  };
  auto none = [](const ReferenceFigures&) { return std::string(); };
  row("all values finite", m.finite ? "yes" : "NO", none);
  row("bone length error (m)", Sci(m.bone_length_error), none);
  row("foot skate, mean (m/s)", Fixed(m.skate.mean_speed, 3), [](const ReferenceFigures& r) { return Fixed(r.skate.mean_speed, 3); });
  row("foot skate, median (m/s)", Fixed(m.skate.median_speed, 3), [](const ReferenceFigures& r) { return Fixed(r.skate.median_speed, 3); });
  row("frames with a foot on the ground", Fixed(100 * m.skate.contact_fraction, 0) + "%",
      [](const ReferenceFigures& r) { return Fixed(100 * r.skate.contact_fraction, 0) + "%"; });
  row("cycle frequency, measured (Hz)", Fixed(m.frequency_hz, 3), [](const ReferenceFigures& r) { return Fixed(r.frequency_hz, 3); });
  row("cycle frequency from dtheta (Hz)", Fixed(g.expected_frequency_hz, 3), none);
  row("root height, last cycle minus first (m)", Fixed(m.root_height_drift, 3), none);
  row(std::string("rise from the vertical velocity's bias (m), ") + (s.vertical_drift_removed ? "removed" : "kept"), Fixed(s.vertical_drift, 3), none);
  row("distance travelled (m)", Fixed(m.distance, 2), none);
  row("mean speed (m/s)", Fixed(m.speed, 3), [](const ReferenceFigures& r) { return Fixed(r.speed, 3); });
  return out;
}

nlohmann::ordered_json GenerationReportJson(const model::Model& model, const GeneratedMotion& g,
                                            const std::vector<ReferenceFigures>& references) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  auto skate = [&](const analysis::SkateReport& s) {
    return nlohmann::ordered_json{{"mean_m_per_s", num(s.mean_speed)}, {"median_m_per_s", num(s.median_speed)},
                                  {"contact_fraction", s.contact_fraction}, {"contact_frames", s.contact_frames}};
  };
  nlohmann::ordered_json j;
  j["frames"] = g.motion.num_frames();
  j["frame_time"] = g.synthesis.frame_time;
  j["model_frame_time"] = g.synthesis.model_frame_time;
  nlohmann::ordered_json styles = nlohmann::ordered_json::object();
  for (std::size_t f = 0; f < g.synthesis.style.size(); ++f) {
    if (g.synthesis.style[f].rows() == 0) continue;
    const MatrixXd& t = g.synthesis.style[f];
    styles[model.config.factors[f].name] = {{"nearest", g.synthesis.nearest.at(model.config.factors[f].name)}};
    std::vector<double> first(static_cast<std::size_t>(t.cols())), last(static_cast<std::size_t>(t.cols()));
    for (Eigen::Index k = 0; k < t.cols(); ++k) first[static_cast<std::size_t>(k)] = t(0, k), last[static_cast<std::size_t>(k)] = t(t.rows() - 1, k);
    styles[model.config.factors[f].name]["first"] = first;
    styles[model.config.factors[f].name]["last"] = last;
  }
  j["styles"] = styles;
  j["dtheta_first"] = num(FirstLastDtheta(g, false));
  j["dtheta_last"] = num(FirstLastDtheta(g, true));
  j["start_clip"] = g.synthesis.start_clip;
  const analysis::MotionReport& m = g.report;
  j["checks"] = {{"finite", m.finite},
                 {"bone_length_error_m", m.bone_length_error},
                 {"skate", skate(m.skate)},
                 {"period_frames", num(m.period_frames)},
                 {"frequency_hz", num(m.frequency_hz)},
                 {"expected_frequency_hz", num(g.expected_frequency_hz)},
                 {"root_height_drift_m", num(m.root_height_drift)},
                 {"vertical_velocity_bias_rise_m", g.synthesis.vertical_drift},
                 {"vertical_drift_removed", g.synthesis.vertical_drift_removed},
                 {"distance_m", m.distance},
                 {"speed_m_per_s", num(m.speed)}};
  j["warnings"] = g.synthesis.warnings;
  nlohmann::ordered_json refs = nlohmann::ordered_json::array();
  for (const ReferenceFigures& r : references) {
    refs.push_back({{"label", r.label}, {"clips", r.clips}, {"skate", skate(r.skate)}, {"frequency_hz", num(r.frequency_hz)},
                    {"speed_m_per_s", num(r.speed)}});
  }
  j["references"] = refs;
  return j;
}

}  // namespace mfgp::synth
