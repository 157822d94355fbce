#include "synth_request.h"

#include <map>

namespace mfgp::apps {

synth::StyleChoice ParseTransition(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ':') parts.push_back(text.substr(begin, i - begin)), begin = i + 1;
  }
  synth::StyleChoice c;
  c.kind = synth::StyleChoice::Kind::kTransition;
  try {
    if (parts.size() != 4 || parts[0].empty() || parts[1].empty()) throw std::invalid_argument("parts");
    std::size_t used = 0;
    c.start = std::stoi(parts[2], &used);
    if (used != parts[2].size()) throw std::invalid_argument("start");
    c.end = std::stoi(parts[3], &used);
    if (used != parts[3].size()) throw std::invalid_argument("end");
  } catch (const std::exception&) {
    throw Error(ErrorKind::kUsage, "--transition",
                "expected FROM:TO:START:END (e.g. walk:run:40:80), got '" + text + "'");
  }
  c.value = parts[0];
  c.to = parts[1];
  return c;
}

synth::SynthesisRequest MakeRequest(const GenerateOptions& o) {
  synth::SynthesisRequest r;
  r.frames = o.frames;
  r.frame_time = o.fps > 0 ? 1.0 / o.fps : 0.0;
  r.seed = o.seed;
  if (o.dtheta_given) r.dtheta = o.dtheta;
  r.theta0 = o.theta0;
  r.start_clip = o.start_clip;
  r.remove_vertical_drift = !o.keep_drift;
  r.sample_within = o.sample_within == "gaussian" ? synth::SampleWithin::kGaussian
                    : o.sample_within == "range"  ? synth::SampleWithin::kRange
                                                  : synth::SampleWithin::kHull;
  r.dtheta_margin = o.dtheta_margin;
  using Kind = synth::StyleChoice::Kind;
  for (const std::string& item : o.styles) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
      throw Error(ErrorKind::kUsage, "--style", "expected NAME=VALUE (e.g. trial=mean), got '" + item + "'");
    const std::string name = item.substr(0, eq), value = item.substr(eq + 1);
    if (r.styles.count(name)) throw Error(ErrorKind::kUsage, "--style", "factor '" + name + "' given twice");
    r.styles[name] = value == "mean"     ? synth::StyleChoice{Kind::kMean, "", "", 0, 0}
                     : value == "sample" ? synth::StyleChoice{Kind::kSampled, "", "", 0, 0}
                                         : synth::StyleChoice{Kind::kLearned, value, "", 0, 0};
  }
  auto once = [&](const std::string& name, const char* flag) {
    if (r.styles.count(name)) throw Error(ErrorKind::kUsage, flag, "factor '" + name + "' is also given by --style");
  };
  if (!o.subject.empty() || o.sample_subject) once("subject", o.sample_subject ? "--sample-subject" : "--subject");
  if (!o.gait.empty() || o.sample_gait || !o.transition.empty())
    once("gait", o.sample_gait ? "--sample-gait" : !o.transition.empty() ? "--transition" : "--gait");
  if (!o.subject.empty()) r.styles["subject"] = {Kind::kLearned, o.subject, "", 0, 0};
  if (o.sample_subject) r.styles["subject"] = {Kind::kSampled, "", "", 0, 0};
  if (!o.gait.empty()) r.styles["gait"] = {Kind::kLearned, o.gait, "", 0, 0};
  if (o.sample_gait) r.styles["gait"] = {Kind::kSampled, "", "", 0, 0};
  if (!o.transition.empty()) r.styles["gait"] = ParseTransition(o.transition);
  return r;
}

// The library names its own fields (SynthesisRequest.frames, ...); the user typed flags.
[[noreturn]] void RethrowWithFlags(const Error& e) {
  static const std::map<std::string, std::string> kFlags = {{"SynthesisRequest.frames", "--frames"},
                                                            {"SynthesisRequest.frame_time", "--fps"},
                                                            {"SynthesisRequest.dtheta", "--dtheta"},
                                                            {"SynthesisRequest.start_clip", "--start-clip"},
                                                            {"SynthesisRequest.sample_within", "--sample-within"},
                                                            {"SynthesisRequest.styles.gait", "--transition"},
                                                            {"provenance.clips", "--asf"}};
  const std::string prefix = "SynthesisRequest.styles.";
  if (e.problem() == ErrorProblem::kMissing && e.context().rfind(prefix, 0) == 0) {
    const std::string factor = e.context().substr(prefix.size());
    if (factor == "subject" || factor == "gait")
      throw Error(e.kind(), "", e.message() + " (--" + factor + " or --sample-" + factor + ")");
    throw Error(e.kind(), "", e.message() + " (--style " + factor + "=VALUE, or =mean, or =sample)");
  }
  const auto it = kFlags.find(e.context());
  throw Error(e.kind(), it == kFlags.end() ? e.context() : it->second, e.message());
}

}  // namespace mfgp::apps
