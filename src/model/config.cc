#include "model/config.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "core/error.h"

namespace mfgp::model {

const char* PhaseMethodName(PhaseMethod method) { return method == PhaseMethod::kPeriod ? "period" : "angle"; }

const char* DynamicsName(DynamicsType type) {
  switch (type) {
    case DynamicsType::kNone:
      return "none";
    case DynamicsType::kGpdm:
      return "gpdm";
    case DynamicsType::kCdm:
      return "cdm";
  }
  return "none";
}

Tie Tie::Parse(const std::string& text) {
  if (text == "frame") return Frame();
  if (text == "clip") return Clip();
  return Label(text);
}

std::string Tie::Name() const {
  switch (kind) {
    case Kind::kFrame:
      return "frame";
    case Kind::kClip:
      return "clip";
    case Kind::kLabel:
      break;
  }
  return label;
}

namespace {

// One name table per enum: the only place its strings are written.
template <typename E, std::size_t N>
const char* NameOf(const std::pair<E, const char*> (&table)[N], E v) {
  for (const auto& [value, name] : table) {
    if (value == v) return name;
  }
  return table[0].second;
}

template <typename E, std::size_t N>
bool ParseName(const std::pair<E, const char*> (&table)[N], const std::string& text, E* v) {
  for (const auto& [value, name] : table) {
    if (text == name) {
      *v = value;
      return true;
    }
  }
  return false;
}

const std::pair<ContentInit, const char*> kContentInit[] = {
    {ContentInit::kPca, "pca"}, {ContentInit::kPcaClipCentred, "pca_clip_centred"}, {ContentInit::kPhase, "phase"}};
const std::pair<StyleInit, const char*> kStyleInit[] = {{StyleInit::kOrthogonal, "orthogonal"},
                                                        {StyleInit::kSvd, "svd"}};
const std::pair<InducingInit, const char*> kInducingInit[] = {{InducingInit::kKmeans, "kmeans"},
                                                              {InducingInit::kSubset, "subset"}};
const std::pair<LikelihoodChoice, const char*> kLikelihood[] = {
    {LikelihoodChoice::kAuto, "auto"}, {LikelihoodChoice::kJoint, "joint"}, {LikelihoodChoice::kFrames, "frames"}};

}  // namespace

const char* ContentInitName(ContentInit v) { return NameOf(kContentInit, v); }
bool ParseContentInit(const std::string& text, ContentInit* v) { return ParseName(kContentInit, text, v); }
const char* StyleInitName(StyleInit v) { return NameOf(kStyleInit, v); }
bool ParseStyleInit(const std::string& text, StyleInit* v) { return ParseName(kStyleInit, text, v); }
const char* InducingInitName(InducingInit v) { return NameOf(kInducingInit, v); }
bool ParseInducingInit(const std::string& text, InducingInit* v) { return ParseName(kInducingInit, text, v); }
const char* LikelihoodChoiceName(LikelihoodChoice v) { return NameOf(kLikelihood, v); }
bool ParseLikelihoodChoice(const std::string& text, LikelihoodChoice* v) { return ParseName(kLikelihood, text, v); }

int ModelConfig::ContentFactor() const {
  for (std::size_t f = 0; f < factors.size(); ++f) {
    if (factors[f].tie.is_content()) return static_cast<int>(f);
  }
  return -1;
}

namespace {

[[noreturn]] void Fail(const std::string& key, const std::string& why) { throw Error(ErrorKind::kConfig, key, why); }

std::string Factor(std::size_t i, const char* field) { return "factors[" + std::to_string(i) + "]." + field; }

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Finite and within [lo, hi].
void Range(const std::string& key, double v, double lo, double hi) {
  if (!(std::isfinite(v) && v >= lo && v <= hi))
    Fail(key, "must be in " + Num(lo) + ".." + Num(hi) + ", got " + Num(v));
}

}  // namespace

void ValidateConfig(const ModelConfig& c) {
  if (c.factors.empty()) Fail("factors", "a model needs at least one factor");
  int content = -1;
  for (std::size_t i = 0; i < c.factors.size(); ++i) {
    const FactorConfig& f = c.factors[i];
    for (std::size_t k = 0; k < i; ++k) {
      if (c.factors[k].name == f.name) Fail(Factor(i, "name"), "factor name '" + f.name + "' used twice");
    }
    if (f.name.empty()) Fail(Factor(i, "name"), "must not be empty");
    if (f.dim < 1 || f.dim > 100) Fail(Factor(i, "dim"), "must be 1..100, got " + std::to_string(f.dim));
    if (!(f.gamma > 0) || !std::isfinite(f.gamma))
      Fail(Factor(i, "gamma"), "must be positive and finite, got " + Num(f.gamma));
    Range(Factor(i, "gamma"), f.gamma, 1e-8, 1e8);
    if (f.tie.kind == Tie::Kind::kLabel && f.tie.label.empty()) Fail(Factor(i, "tie"), "must not be empty");
    if (f.tie.is_content()) {
      if (content >= 0) Fail(Factor(i, "tie"), "only one factor may be tied to \"frame\" (the content)");
      content = static_cast<int>(i);
    }
  }
  if (content < 0) Fail("factors", "one factor must be tied to \"frame\" (the content)");
  const FactorConfig& cf = c.factors[static_cast<std::size_t>(content)];
  if (c.dynamics.type == DynamicsType::kCdm) {
    if (cf.kernel != KernelType::kRbf)
      Fail(Factor(static_cast<std::size_t>(content), "kernel"), "CDM content needs an rbf kernel");
    if (cf.dim != 2)
      Fail(Factor(static_cast<std::size_t>(content), "dim"), "CDM content lies on a circle: dim must be 2");
  }
  if (c.dynamics.phase != PhaseMethod::kAngle && c.dynamics.type != DynamicsType::kCdm)
    Fail("dynamics.phase", "only a \"cdm\" has phases");
  Range("dynamics.weight", c.dynamics.weight, 1e-8, 1e8);
  for (int k = 0; k < 4; ++k) Range("dynamics.alpha[" + std::to_string(k) + "]", c.dynamics.alpha[k], 1e-8, 1e8);
  Range("noise.beta", c.beta, 1e-8, 1e12);
  if (!(c.std_floor >= 0 && c.std_floor < 1)) Fail("std_floor", "must be in [0, 1), got " + Num(c.std_floor));
  Range("priors.w_log_sd", c.priors.w_log_sd, 0.0, 1e6);
  Range("priors.gamma_log_sd", c.priors.gamma_log_sd, 0.0, 1e6);
  Range("init.noise", c.init.noise, 0.0, 10.0);
  if (c.approximation.sparse() && c.approximation.inducing < 1) {
    Fail("approximation.inducing", "a sparse model needs at least 1 inducing point");
  }
}

void ValidateTrainOptions(const TrainOptions& o) {
  if (o.max_iterations < 1) Fail("train.max_iterations", "must be >= 1, got " + std::to_string(o.max_iterations));
  if (o.restarts < 1) Fail("train.restarts", "must be >= 1, got " + std::to_string(o.restarts));
  if (o.ensemble < 1 || o.ensemble > o.restarts) {
    Fail("train.ensemble",
         "must be 1..train.restarts (" + std::to_string(o.restarts) + "), got " + std::to_string(o.ensemble));
  }
  if (o.threads < 1) Fail("train.threads", "must be >= 1, got " + std::to_string(o.threads));
  if (o.jobs < 1) Fail("train.jobs", "must be >= 1, got " + std::to_string(o.jobs));
  if (o.progress_every < 1) Fail("train.progress_every", "must be >= 1, got " + std::to_string(o.progress_every));
  Range("train.function_tolerance", o.function_tolerance, 0.0, 1.0);
  Range("train.gradient_tolerance", o.gradient_tolerance, 0.0, 1e6);
  Range("train.parameter_tolerance", o.parameter_tolerance, 0.0, 1.0);
}

}  // namespace mfgp::model
