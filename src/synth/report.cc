#include "synth/report.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text.h"
#include "io/json_reader.h"
#include "model/model.h"

namespace mfgp::synth {

namespace {

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  return StringPrintf("%.*f", digits, v);
}

std::string Sci(double v) { return StringPrintf("%.1e", v); }

std::string VectorText(const VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Fixed(v(i), 3);
  return s + "]";
}

// One character per frame: '1' where the leg is down.
std::string Flags(const std::vector<bool>& down) {
  std::string out;
  for (bool d : down) out += d ? '1' : '0';
  return out;
}

double FirstLastDtheta(const GeneratedMotion& g, bool last) {
  const VectorXd& d = g.synthesis.dtheta;
  if (d.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  return last ? d(d.size() - 1) : d(0);
}

nlohmann::ordered_json Num(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

nlohmann::ordered_json LandingJson(const analysis::LandingReport& l) {
  auto list = [](const std::vector<double>& v) {
    std::vector<double> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = std::round(v[i] * 1e4) / 1e4;
    return out;
  };
  return nlohmann::ordered_json{{"low_ankle_speed_m_per_s", Num(l.low_ankle_speed)},
                                {"low_frames", l.low_speeds.size()},
                                {"approach_speed_m_per_s", Num(l.approach_speed)},
                                {"onsets", l.onsets},
                                {"approach_height_m", list(l.approach_height)},
                                {"approach_speed_profile_m_per_s", list(l.approach_speed_profile)},
                                {"down_fraction", {l.down_fraction[0], l.down_fraction[1]}},
                                {"min_down_fraction", l.min_down_fraction}};
}

}  // namespace

nlohmann::ordered_json CapturedReportJson(const mocap::Skeleton& skeleton, const mocap::Motion& motion) {
  const analysis::MotionReport m = analysis::CheckMotion(skeleton, motion);
  const LegContactMask down = DetectContacts(skeleton, motion);
  nlohmann::ordered_json j;
  j["frames"] = motion.num_frames();
  j["frame_time"] = motion.frame_time;
  j["checks"] = {{"skate_m_per_s", Num(m.skate.mean_speed)},
                 {"skate_at_contacts_m_per_s", Num(SkateAtContacts(skeleton, motion, down).mean_speed)},
                 {"frequency_hz", Num(m.frequency_hz)},
                 {"speed_m_per_s", Num(m.speed)},
                 {"stride_length_m", Num(analysis::StrideLength(m))},
                 {"clearance_m", {m.clearance[0], m.clearance[1]}}};
  j["landing"] = LandingJson(analysis::MeasureLanding(skeleton, motion, down));
  j["landing"]["down"] = {Flags(down[0]), Flags(down[1])};
  return j;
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
    out += " (nearest learned value at the start: " + s.nearest.at(name);
    const auto hull = s.hull_distance.find(name);
    if (hull != s.hull_distance.end() && hull->second > 1e-9)
      out += "; distance to the learned values' hull " + Fixed(hull->second, 3);
    const auto blend = s.blended.find(name);
    if (blend != s.blended.end()) {
      std::string values;
      for (const std::string& v : blend->second) values += (values.empty() ? "" : ", ") + v;
      out += "; a blend of " + values;
    }
    out += ")\n";
  }
  if (s.step_model) {
    const BilinearStepModel& step = *s.step_model;
    const std::string entries = std::to_string(step.w.size());
    out += "- bilinear step model: fitted to " + std::to_string(model.data.clips.size()) + " clips, " +
           (step.fit == StepFit::kFull ? "all " + entries + " entries of W"
                                       : "separable W = a b^T (the clips fix " + std::to_string(step.rank) +
                                             " of the " + entries + " entries)") +
           ", RMS residual " + Sci(step.rms_residual) + " rad/frame\n";
  }
  if (s.dtheta.size() > 0) {
    out += "- dtheta: " + Fixed(FirstLastDtheta(g, false), 4);
    if (FirstLastDtheta(g, true) != FirstLastDtheta(g, false)) out += " -> " + Fixed(FirstLastDtheta(g, true), 4);
    out += " rad per model frame (learned " + Fixed(s.learned_dtheta_lo, 4) + " .. " + Fixed(s.learned_dtheta_hi, 4) +
           ")\n";
  }
  if (s.rejected_samples > 0)
    out += "- " + std::to_string(s.rejected_samples) + " Gaussian samples redrawn (dtheta outside the learned range)\n";
  if (std::isfinite(g.stride_lo))
    out += "- stride bound " + Fixed(g.stride_lo, 2) + " .. " + Fixed(g.stride_hi, 2) +
           " m (the nearest gait's real clips, widened): " + std::to_string(g.stride_redraws) + " sample(s) redrawn\n";
  for (const std::string& w : s.warnings) out += "- warning: " + w + "\n";
  if (!s.start_clip.empty())
    out += "- dynamics started at the first content point of training clip " + s.start_clip + "\n";
  out += "- " + std::to_string(g.motion.num_frames()) + " frames at " + Fixed(1.0 / s.frame_time, 2) +
         " Hz (model: " + Fixed(1.0 / s.model_frame_time, 2) + " Hz), " +
         Fixed((g.motion.num_frames() - 1) * s.frame_time, 2) + " s\n\n";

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
  // The skate at the contacts learned from the training clips (synth/contacts.h); the real clips'
  // at their own contacts.
  row("foot skate at the learned contacts, mean (m/s)", Fixed(g.contact_skate.mean_speed, 3),
      [](const ReferenceFigures& r) { return Fixed(r.contact_skate.mean_speed, 3); });
  row("foot skate at the learned contacts with the model's root velocity, mean (m/s)",
      Fixed(g.contact_skate_model_root.mean_speed, 3), none);
  row("height of a foot that is down (learned), 95th percentile (m)", Fixed(g.contact_skate.height_p95, 3),
      [](const ReferenceFigures& r) { return Fixed(r.contact_skate.height_p95, 3); });
  row("frames with the leg down (learned), left / right",
      Fixed(100 * g.contacts.down_fraction[0], 0) + "% / " + Fixed(100 * g.contacts.down_fraction[1], 0) + "%", none);
  row("foot skate of the lowest foot point, mean (m/s)", Fixed(m.skate.mean_speed, 3),
      [](const ReferenceFigures& r) { return Fixed(r.skate.mean_speed, 3); });
  row("foot skate of the lowest foot point, median (m/s)", Fixed(m.skate.median_speed, 3),
      [](const ReferenceFigures& r) { return Fixed(r.skate.median_speed, 3); });
  if (g.root_from_feet) {
    row("foot skate of the lowest foot point with the model's root velocity, mean (m/s)",
        Fixed(g.model_root.skate.mean_speed, 3), none);
  }
  row("foot skate, every foot point in contact, mean (m/s)", Fixed(m.every_foot.mean_speed, 3),
      [](const ReferenceFigures& r) { return Fixed(r.every_foot.mean_speed, 3); });
  auto legs = [](const std::array<double, 2>& c) { return Fixed(c[0], 3) + " / " + Fixed(c[1], 3); };
  row("foot clearance (95th percentile height, m), left / right", legs(m.clearance),
      [&](const ReferenceFigures& r) { return legs(r.clearance); });
  row("frames with a foot on the ground", Fixed(100 * m.skate.contact_fraction, 0) + "%",
      [](const ReferenceFigures& r) { return Fixed(100 * r.skate.contact_fraction, 0) + "%"; });
  // How the feet land (analysis/landing.h): the real clips at their own contacts.
  const analysis::LandingReport& l = g.landing;
  row("lower ankle within 5 cm of its lowest height, median horizontal speed (m/s)", Fixed(l.low_ankle_speed, 3),
      [](const ReferenceFigures& r) { return Fixed(r.landing.low_ankle_speed, 3); });
  row("ankle speed over the last 0.1 s before a contact, mean (m/s)", Fixed(l.approach_speed, 3),
      [](const ReferenceFigures& r) { return Fixed(r.landing.approach_speed, 3); });
  // The approach heights 1/6, 1/10 and 1/30 s before a contact (5, 3 and 1 frames at 30 Hz).
  const double ft = s.frame_time;
  auto before = [ft](const std::vector<double>& v) {
    std::string text;
    for (double seconds : {1.0 / 6, 0.1, 1.0 / 30}) {
      const std::size_t i = static_cast<std::size_t>(std::max(1L, std::lround(seconds / ft)) - 1);
      text += (text.empty() ? "" : " / ") + Fixed(i < v.size() ? v[i] : std::nan(""), 3);
    }
    return text;
  };
  row("ankle height 1/6, 1/10 and 1/30 s before a contact (m)", before(l.approach_height),
      [&](const ReferenceFigures& r) { return before(r.landing.approach_height); });
  row("frames with the leg down (detected: low and slow), the less of the two legs",
      Fixed(100 * l.min_down_fraction, 0) + "%",
      [](const ReferenceFigures& r) { return Fixed(100 * r.landing.min_down_fraction, 0) + "%"; });
  row("stride length, speed / cycle frequency (m)", Fixed(analysis::StrideLength(m), 2),
      [](const ReferenceFigures& r) { return Fixed(r.stride_min, 2) + " .. " + Fixed(r.stride_max, 2); });
  row("cycle frequency, measured (Hz)", Fixed(m.frequency_hz, 3),
      [](const ReferenceFigures& r) { return Fixed(r.frequency_hz, 3); });
  row("cycle frequency from dtheta (Hz)", Fixed(g.expected_frequency_hz, 3), none);
  row("root height, last cycle minus first (m)", Fixed(m.root_height_drift, 3), none);
  row(std::string("rise from the vertical velocity's bias (m), ") + (s.vertical_drift_removed ? "removed" : "kept"),
      Fixed(s.vertical_drift, 3), none);
  row("distance travelled (m)", Fixed(m.distance, 2), none);
  row(g.root_from_feet ? "mean speed, root following the feet (m/s)" : "mean speed (m/s)", Fixed(m.speed, 3),
      [](const ReferenceFigures& r) { return Fixed(r.speed, 3); });
  if (g.root_from_feet) row("mean speed with the model's root velocity (m/s)", Fixed(g.model_root.speed, 3), none);
  return out;
}

nlohmann::ordered_json GenerationReportJson(const model::Model& model, const GeneratedMotion& g,
                                            const std::vector<ReferenceFigures>& references) {
  auto s_dtheta_range = [&](double lo, double hi) {
    return lo == 0 && hi == 0 ? nlohmann::ordered_json() : nlohmann::ordered_json::array({lo, hi});
  };
  auto landing = [](const analysis::LandingReport& l) { return LandingJson(l); };
  auto skate = [&](const analysis::SkateReport& s) {
    return nlohmann::ordered_json{{"mean_m_per_s", Num(s.mean_speed)},
                                  {"median_m_per_s", Num(s.median_speed)},
                                  {"contact_fraction", s.contact_fraction},
                                  {"contact_frames", s.contact_frames}};
  };
  // The motion's own contacts, frame by frame (the viewer marks them on its timeline).
  auto contacts = [&](const analysis::SkateReport& s) {
    nlohmann::ordered_json j = skate(s);
    std::vector<double> speeds(s.speeds.size());
    for (std::size_t i = 0; i < speeds.size(); ++i) speeds[i] = std::round(s.speeds[i] * 1e4) / 1e4;
    j["contact_at"] = s.contact_at;
    j["speeds_m_per_s"] = speeds;
    return j;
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
    for (Eigen::Index k = 0; k < t.cols(); ++k)
      first[static_cast<std::size_t>(k)] = t(0, k), last[static_cast<std::size_t>(k)] = t(t.rows() - 1, k);
    styles[model.config.factors[f].name]["first"] = first;
    styles[model.config.factors[f].name]["last"] = last;
  }
  j["styles"] = styles;
  j["dtheta_first"] = Num(FirstLastDtheta(g, false));
  j["dtheta_last"] = Num(FirstLastDtheta(g, true));
  j["start_clip"] = g.synthesis.start_clip;
  const analysis::MotionReport& m = g.report;
  j["checks"] = {{"finite", m.finite},
                 {"bone_length_error_m", m.bone_length_error},
                 {"skate", contacts(m.skate)},
                 {"period_frames", Num(m.period_frames)},
                 {"frequency_hz", Num(m.frequency_hz)},
                 {"expected_frequency_hz", Num(g.expected_frequency_hz)},
                 {"root_height_drift_m", Num(m.root_height_drift)},
                 {"vertical_velocity_bias_rise_m", g.synthesis.vertical_drift},
                 {"vertical_drift_removed", g.synthesis.vertical_drift_removed},
                 {"distance_m", m.distance},
                 {"speed_m_per_s", Num(m.speed)}};
  j["warnings"] = g.synthesis.warnings;
  nlohmann::ordered_json refs = nlohmann::ordered_json::array();
  for (const ReferenceFigures& r : references) {
    refs.push_back({{"label", r.label},
                    {"clips", r.clips},
                    {"skate", skate(r.skate)},
                    {"skate_every_foot_m_per_s", Num(r.every_foot.mean_speed)},
                    {"skate_at_contacts_m_per_s", Num(r.contact_skate.mean_speed)},
                    {"clearance_m", {r.clearance[0], r.clearance[1]}},
                    {"frequency_hz", Num(r.frequency_hz)},
                    {"speed_m_per_s", Num(r.speed)},
                    {"landing", landing(r.landing)},
                    {"stride_length_m", {Num(r.stride_min), Num(r.stride_max)}}});
  }
  j["references"] = refs;
  // What an animator would check first: skate before and after the root follows the feet, the
  // cadence, dtheta against the learned range, how far sampled styles are from the learned ones.
  nlohmann::ordered_json hull = nlohmann::ordered_json::object();
  for (const auto& [factor, d] : g.synthesis.hull_distance) hull[factor] = d;
  // The learned values each hull-sampled factor blends, and the mode group chosen (-1: none).
  nlohmann::ordered_json blended = {{"group", g.synthesis.hull_group}, {"values", nlohmann::ordered_json::object()}};
  for (const auto& [factor, values] : g.synthesis.blended) blended["values"][factor] = values;
  const double d0 = FirstLastDtheta(g, false);
  const double lo = g.synthesis.learned_dtheta_lo, hi = g.synthesis.learned_dtheta_hi;
  j["plausibility"] = {
      {"root_from_feet", g.root_from_feet},
      {"skate_model_root_m_per_s", Num(g.model_root.skate.mean_speed)},
      {"skate_m_per_s", Num(g.report.skate.mean_speed)},
      {"skate_every_foot_model_root_m_per_s", Num(g.model_root.every_foot.mean_speed)},
      {"skate_every_foot_m_per_s", Num(g.report.every_foot.mean_speed)},
      {"skate_at_learned_contacts_model_root_m_per_s", Num(g.contact_skate_model_root.mean_speed)},
      {"skate_at_learned_contacts_m_per_s", Num(g.contact_skate.mean_speed)},
      {"learned_contact_height_p95_m", Num(g.contact_skate.height_p95)},
      {"learned_contact_skate", contacts(g.contact_skate)},
      {"clearance_m", {g.report.clearance[0], g.report.clearance[1]}},
      {"learned_contacts",
       {{"label_fraction", {g.contacts.label_fraction[0], g.contacts.label_fraction[1]}},
        {"down_fraction", {g.contacts.down_fraction[0], g.contacts.down_fraction[1]}},
        {"raised_dropped", g.contacts.raised},
        {"grown_still", g.contacts.extended},
        {"down", {Flags(g.contacts.down[0]), Flags(g.contacts.down[1])}}}},
      {"speed_model_root_m_per_s", Num(g.model_root.speed)},
      {"speed_m_per_s", Num(g.report.speed)},
      {"root_offset_max_m", g.footing.max_offset},
      {"cadence_hz", Num(g.report.frequency_hz)},
      {"stride_length_m", Num(analysis::StrideLength(g.report))},
      {"landing", landing(g.landing)},
      {"landing_model_root", landing(g.landing_model_root)},
      {"dtheta", Num(d0)},
      {"learned_dtheta", s_dtheta_range(lo, hi)},
      {"dtheta_in_learned_range",
       std::isfinite(d0) && lo != 0 && std::abs(d0) >= std::abs(lo) - 1e-12 && std::abs(d0) <= std::abs(hi) + 1e-12},
      {"hull_distance", hull},
      {"hull_blend", blended},
      {"rejected_samples", g.synthesis.rejected_samples},
      {"stride_bound", {{"lo_m", Num(g.stride_lo)}, {"hi_m", Num(g.stride_hi)}, {"redraws", g.stride_redraws}}},
      {"bone_length_error_m", g.report.bone_length_error}};
  j["plausibility"]["landing"]["down"] = {Flags(g.landing_contacts[0]), Flags(g.landing_contacts[1])};
  if (g.swing_clearance) {
    nlohmann::ordered_json floor = nlohmann::ordered_json::array();
    for (double h : g.clearance_floor.before_onset) floor.push_back(h);
    j["plausibility"]["swing_clearance"] = {{"floor_before_onset_m", floor},
                                            {"floor_frame_time_s", g.clearance_floor.frame_time},
                                            {"floor_swing_m", g.clearance_floor.swing},
                                            {"real_onsets", g.clearance_floor.onsets},
                                            {"frames_lifted", g.clearance.frames_lifted},
                                            {"max_lift_m", g.clearance.max_lift},
                                            {"max_miss_m", g.clearance.max_miss},
                                            {"max_hip_change_deg", g.clearance.max_hip_change_deg},
                                            {"max_knee_change_deg", g.clearance.max_knee_change_deg}};
  }
  if (g.foot_locked) {
    const FootLockReport& l = g.lock;
    j["plausibility"]["before_foot_lock"] = {
        {"skate_m_per_s", Num(g.before_lock.skate.mean_speed)},
        {"skate_every_foot_m_per_s", Num(g.before_lock.every_foot.mean_speed)},
        {"skate_at_learned_contacts_m_per_s", Num(g.contact_skate_before_lock.mean_speed)},
        {"landing", landing(g.landing_before_lock)}};
    j["plausibility"]["foot_lock_changes"] = {{"contacts", l.contacts},
                                              {"frames_changed", l.frames_changed},
                                              {"max_hip_change_deg", l.max_hip_change_deg},
                                              {"max_knee_change_deg", l.max_knee_change_deg},
                                              {"max_ankle_change_deg", l.max_ankle_change_deg},
                                              {"p95_hip_knee_change_deg", l.p95_hip_knee_change_deg},
                                              {"max_root_drop_m", l.max_root_drop},
                                              {"unreachable", l.unreachable},
                                              {"max_target_miss_m", l.max_target_miss}};
  }
  return j;
}

std::map<std::string, VectorXd> ReadReportStyles(const std::string& path, const model::Model& model) {
  nlohmann::json j;
  try {
    j = io::ParseJson<nlohmann::json>(ReadFile(path), path, ErrorKind::kParse);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::kParse) throw;
    j = nullptr;  // not JSON at all: the message below says what was expected
  }
  if (!j.is_object() || !j.contains("styles") || !j["styles"].is_object()) {
    throw Error(ErrorKind::kParse, path, "not an mfgp-synth generate --report file (no \"styles\" object)");
  }
  std::map<std::string, VectorXd> out;
  for (const auto& [factor, style] : j["styles"].items()) {
    const int f = model::FindFactor(model.config, factor);
    const std::string where = path + ": styles." + factor;
    if (f < 0) throw Error(ErrorKind::kModel, where, "the model has no factor '" + factor + "'");
    const int dim = model.config.factors[static_cast<std::size_t>(f)].dim;
    if (!style.is_object() || !style.contains("first") || !style["first"].is_array() ||
        style["first"].size() != static_cast<std::size_t>(dim)) {
      throw Error(ErrorKind::kModel, where,
                  "needs \"first\": a list of " + std::to_string(dim) + " numbers (the factor's dimension)");
    }
    VectorXd v(dim);
    for (int k = 0; k < dim; ++k) {
      const auto& x = style["first"][static_cast<std::size_t>(k)];
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw Error(ErrorKind::kModel, where + ".first", "expected finite numbers");
      v[k] = x.get<double>();
    }
    out[factor] = v;
  }
  return out;
}

}  // namespace mfgp::synth
