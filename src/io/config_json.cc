#include "io/config_json.h"

#include "core/atomic_file.h"
#include "io/json_reader.h"

namespace mfgp::io {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

model::FactorConfig FactorFromJson(const JsonReader& r, const json& j, const std::string& path) {
  r.Keys(j, path, {"name", "tie", "kernel", "dim", "gamma", "learn_gamma"}, {"name", "tie", "kernel", "dim"});
  model::FactorConfig f;
  f.name = r.String(j, path, "name");
  f.tie = model::Tie::Parse(r.String(j, path, "tie"));
  const std::string kernel = r.String(j, path, "kernel");
  if (!model::ParseKernel(kernel, &f.kernel))
    r.Fail(JsonReader::Join(path, "kernel"), "expected \"linear\" or \"rbf\"");
  const long long dim = r.Int(j, path, "dim");
  if (dim < 1 || dim > 100) r.Fail(JsonReader::Join(path, "dim"), "must be 1..100, got " + std::to_string(dim));
  f.dim = static_cast<int>(dim);
  if (j.contains("gamma")) f.gamma = r.Number(j, path, "gamma");
  if (j.contains("learn_gamma")) f.learn_gamma = r.Bool(j, path, "learn_gamma");
  if (f.kernel == model::KernelType::kLinear && (j.contains("gamma") || j.contains("learn_gamma"))) {
    r.Fail(JsonReader::Join(path, "gamma"), "a linear kernel has no gamma");
  }
  return f;
}

}  // namespace

model::ModelConfig ModelConfigFromJson(const json& j, const std::string& file) {
  const JsonReader r(file, ErrorKind::kConfig);
  r.Keys(j, "",
         {"name", "description", "factors", "dynamics", "noise", "std_floor", "priors", "init", "approximation",
          "inference", "train"},
         {"name", "factors"});
  model::ModelConfig c;
  c.name = r.String(j, "", "name");
  if (j.contains("description")) c.description = r.String(j, "", "description", true);
  const json& factors = r.Array(j, "", "factors");
  for (std::size_t i = 0; i < factors.size(); ++i) {
    c.factors.push_back(FactorFromJson(r, factors[i], JsonReader::Index("factors", i)));
  }
  if (j.contains("dynamics")) {
    const json& d = j.at("dynamics");
    r.Keys(d, "dynamics", {"type", "weight", "alpha", "learn_alpha", "alpha_prior", "phase"}, {"type"});
    const std::string type = r.String(d, "dynamics", "type");
    if (type == "none") {
      c.dynamics.type = model::DynamicsType::kNone;
    } else if (type == "gpdm") {
      c.dynamics.type = model::DynamicsType::kGpdm;
    } else if (type == "cdm") {
      c.dynamics.type = model::DynamicsType::kCdm;
    } else {
      r.Fail("dynamics.type", "expected \"none\", \"gpdm\" or \"cdm\"");
    }
    if (d.contains("weight")) {
      if (d.at("weight").is_string()) {
        if (d.at("weight").get<std::string>() != "D/d") r.Fail("dynamics.weight", "expected a number or \"D/d\"");
        c.dynamics.weight_d_over_q = true;
      } else {
        c.dynamics.weight = r.Number(d, "dynamics", "weight");
      }
    }
    if (d.contains("alpha")) {
      const json& a = r.Array(d, "dynamics", "alpha", 4);
      for (std::size_t k = 0; k < 4; ++k) {
        if (!a[k].is_number()) r.Fail(JsonReader::Index("dynamics.alpha", k), "expected a number");
        c.dynamics.alpha[k] = a[k].get<double>();
      }
    }
    if (d.contains("phase")) {
      const std::string p = r.String(d, "dynamics", "phase");
      if (p == "angle") {
        c.dynamics.phase = model::PhaseMethod::kAngle;
      } else if (p == "period") {
        c.dynamics.phase = model::PhaseMethod::kPeriod;
      } else {
        r.Fail("dynamics.phase", "expected \"angle\" or \"period\"");
      }
    }
    if (d.contains("learn_alpha")) c.dynamics.learn_alpha = r.Bool(d, "dynamics", "learn_alpha");
    if (d.contains("alpha_prior")) {
      const std::string p = r.String(d, "dynamics", "alpha_prior");
      if (p != "inverse" && p != "uniform") r.Fail("dynamics.alpha_prior", "expected \"inverse\" or \"uniform\"");
      c.dynamics.alpha_inverse_prior = p == "inverse";
    }
  }
  if (j.contains("noise")) {
    const json& n = j.at("noise");
    r.Keys(n, "noise", {"beta", "learn"}, {});
    if (n.contains("beta")) c.beta = r.Number(n, "noise", "beta");
    if (n.contains("learn")) c.learn_beta = r.Bool(n, "noise", "learn");
  }
  if (j.contains("std_floor")) c.std_floor = r.Number(j, "", "std_floor");
  if (j.contains("priors")) {
    const json& pr = j.at("priors");
    r.Keys(pr, "priors", {"w_log_sd", "gamma_log_sd"}, {});
    if (pr.contains("w_log_sd")) c.priors.w_log_sd = r.Number(pr, "priors", "w_log_sd");
    if (pr.contains("gamma_log_sd")) c.priors.gamma_log_sd = r.Number(pr, "priors", "gamma_log_sd");
  }
  if (j.contains("init")) {
    const json& in = j.at("init");
    r.Keys(in, "init", {"content", "style", "noise"}, {});
    if (in.contains("content")) {
      const std::string v = r.String(in, "init", "content");
      if (!model::ParseContentInit(v, &c.init.content)) {
        r.Fail("init.content", "expected \"pca\", \"pca_clip_centred\" or \"phase\", got \"" + v + "\"");
      }
    }
    if (in.contains("style")) {
      const std::string v = r.String(in, "init", "style");
      if (!model::ParseStyleInit(v, &c.init.style)) {
        r.Fail("init.style", "expected \"orthogonal\" or \"svd\", got \"" + v + "\"");
      }
    }
    if (in.contains("noise")) c.init.noise = r.Number(in, "init", "noise");
  }
  if (j.contains("approximation")) {
    const json& a = j.at("approximation");
    r.Keys(a, "approximation", {"type", "inducing", "dynamics_inducing", "learn_inducing", "init"}, {"type"});
    const std::string type = r.String(a, "approximation", "type");
    if (!model::ParseApproximation(type, &c.approximation.type)) {
      r.Fail("approximation.type", "expected \"exact\", \"vfe\", \"fitc\" or \"dtc\", got \"" + type + "\"");
    }
    auto count = [&](const char* key, int* out) {
      if (!a.contains(key)) return;
      const long long v = r.Int(a, "approximation", key);
      if (v < 0 || v > 100000) r.Fail(std::string("approximation.") + key, "must be 0..100000");
      *out = static_cast<int>(v);
    };
    count("inducing", &c.approximation.inducing);
    count("dynamics_inducing", &c.approximation.dynamics_inducing);
    if (a.contains("learn_inducing")) c.approximation.learn_inducing = r.Bool(a, "approximation", "learn_inducing");
    if (a.contains("init")) {
      const std::string v = r.String(a, "approximation", "init");
      if (!model::ParseInducingInit(v, &c.approximation.init)) {
        r.Fail("approximation.init", "expected \"kmeans\" or \"subset\", got \"" + v + "\"");
      }
    }
  }
  if (j.contains("inference")) {
    const json& in = j.at("inference");
    r.Keys(in, "inference", {"likelihood"}, {});
    if (in.contains("likelihood")) {
      const std::string v = r.String(in, "inference", "likelihood");
      if (!model::ParseLikelihoodChoice(v, &c.inference_likelihood)) {
        r.Fail("inference.likelihood", "expected \"auto\", \"joint\" or \"frames\", got \"" + v + "\"");
      }
    }
  }
  ValidateConfig(c, file);
  return c;
}

void ValidateConfig(const model::ModelConfig& c, const std::string& file) {
  try {
    model::ValidateConfig(c);
  } catch (const Error& e) {
    throw Error(e.kind(), file.empty() ? e.context() : file + ": " + e.context(), e.message());
  }
}

ConfigFile ParseConfig(const std::string& text, const std::string& file) {
  const json j = ParseJson<json>(text, file, ErrorKind::kConfig);
  ConfigFile out;
  out.model = ModelConfigFromJson(j, file);
  if (j.contains("train")) {
    const JsonReader r(file, ErrorKind::kConfig);
    const json& t = j.at("train");
    r.Keys(t, "train",
           {"max_iterations", "restarts", "ensemble", "seed", "function_tolerance", "gradient_tolerance",
            "parameter_tolerance", "progress_every"},
           {});
    auto positive_int = [&](const char* key, int* out_value) {
      if (!t.contains(key)) return;
      const long long v = r.Int(t, "train", key);
      if (v < 1 || v > 100000000) r.Fail(std::string("train.") + key, "must be a positive integer");
      *out_value = static_cast<int>(v);
    };
    positive_int("max_iterations", &out.train.max_iterations);
    positive_int("restarts", &out.train.restarts);
    positive_int("ensemble", &out.train.ensemble);
    positive_int("progress_every", &out.train.progress_every);
    if (t.contains("seed")) {
      const long long s = r.Int(t, "train", "seed");
      if (s < 0 || s > 4294967295LL) r.Fail("train.seed", "must be in 0..2^32-1");
      out.train.seed = static_cast<unsigned>(s);
    }
    if (t.contains("function_tolerance")) out.train.function_tolerance = r.Number(t, "train", "function_tolerance");
    if (t.contains("gradient_tolerance")) out.train.gradient_tolerance = r.Number(t, "train", "gradient_tolerance");
    if (t.contains("parameter_tolerance")) out.train.parameter_tolerance = r.Number(t, "train", "parameter_tolerance");
  }
  try {
    model::ValidateTrainOptions(out.train);
  } catch (const Error& e) {
    throw Error(e.kind(), file + ": " + e.context(), e.message());
  }
  return out;
}

ConfigFile LoadConfig(const std::string& path) { return ParseConfig(ReadFile(path), path); }

ordered_json ModelConfigToJson(const model::ModelConfig& c) {
  ordered_json j;
  j["name"] = c.name;
  j["description"] = c.description;
  j["factors"] = ordered_json::array();
  for (const model::FactorConfig& f : c.factors) {
    ordered_json fj;
    fj["name"] = f.name;
    fj["tie"] = f.tie.Name();
    fj["kernel"] = model::KernelName(f.kernel);
    fj["dim"] = f.dim;
    if (f.kernel == model::KernelType::kRbf) {
      fj["gamma"] = f.gamma;
      fj["learn_gamma"] = f.learn_gamma;
    }
    j["factors"].push_back(fj);
  }
  ordered_json d;
  d["type"] = model::DynamicsName(c.dynamics.type);
  if (c.dynamics.weight_d_over_q) {
    d["weight"] = "D/d";
  } else {
    d["weight"] = c.dynamics.weight;
  }
  d["alpha"] = {c.dynamics.alpha[0], c.dynamics.alpha[1], c.dynamics.alpha[2], c.dynamics.alpha[3]};
  d["learn_alpha"] = c.dynamics.learn_alpha;
  d["alpha_prior"] = c.dynamics.alpha_inverse_prior ? "inverse" : "uniform";
  // Absent means "angle", so models written before the key existed stay byte-identical.
  if (c.dynamics.phase != model::PhaseMethod::kAngle) d["phase"] = model::PhaseMethodName(c.dynamics.phase);
  j["dynamics"] = d;
  j["noise"] = {{"beta", c.beta}, {"learn", c.learn_beta}};
  j["std_floor"] = c.std_floor;
  // Absent means the paper's priors, so models written before the key existed stay byte-identical.
  if (c.priors.any()) j["priors"] = {{"w_log_sd", c.priors.w_log_sd}, {"gamma_log_sd", c.priors.gamma_log_sd}};
  j["init"] = {{"content", model::ContentInitName(c.init.content)},
               {"style", model::StyleInitName(c.init.style)},
               {"noise", c.init.noise}};
  if (c.approximation.sparse()) {  // absent means exact (schema v1 models have no such block)
    j["approximation"] = {{"type", model::ApproximationName(c.approximation.type)},
                          {"inducing", c.approximation.inducing},
                          {"dynamics_inducing", c.approximation.dynamics_inducing},
                          {"learn_inducing", c.approximation.learn_inducing},
                          {"init", model::InducingInitName(c.approximation.init)}};
  }
  if (c.inference_likelihood != model::LikelihoodChoice::kAuto) {
    j["inference"] = {{"likelihood", model::LikelihoodChoiceName(c.inference_likelihood)}};
  }
  return j;
}

ordered_json TrainOptionsToJson(const model::TrainOptions& t) {
  ordered_json j;
  j["max_iterations"] = t.max_iterations;
  j["restarts"] = t.restarts;
  j["ensemble"] = t.ensemble;
  j["seed"] = t.seed;
  j["function_tolerance"] = t.function_tolerance;
  j["gradient_tolerance"] = t.gradient_tolerance;
  j["parameter_tolerance"] = t.parameter_tolerance;
  j["progress_every"] = t.progress_every;
  return j;
}

}  // namespace mfgp::io
