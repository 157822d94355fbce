#include "io/model_json.h"

#include <cmath>

#include "core/atomic_file.h"
#include "io/config_json.h"
#include "io/json_reader.h"

namespace mfgp::io {

using model::Model;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

ordered_json Vector(const Eigen::VectorXd& v) {
  ordered_json a = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

ordered_json Rows(const Eigen::MatrixXd& m, Eigen::Index first, Eigen::Index count) {
  ordered_json a = ordered_json::array();
  for (Eigen::Index r = first; r < first + count; ++r) a.push_back(Vector(m.row(r).transpose()));
  return a;
}

class ModelReader {
 public:
  explicit ModelReader(const std::string& file) : r_(file, ErrorKind::kModel) {}
  const JsonReader& r() const { return r_; }

  Eigen::VectorXd Vec(const ordered_json& v, const std::string& path, Eigen::Index size) const {
    if (!v.is_array()) r_.Fail(path, "expected an array of numbers");
    if (size >= 0 && static_cast<Eigen::Index>(v.size()) != size) {
      r_.Fail(path, "expected " + std::to_string(size) + " numbers, found " + std::to_string(v.size()));
    }
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) r_.Fail(JsonReader::Index(path, i), "expected a number");
      out[static_cast<Eigen::Index>(i)] = v[i].get<double>();
    }
    return out;
  }

  // rows x cols matrix from an array of arrays.
  void Mat(const ordered_json& v, const std::string& path, Eigen::Index rows, Eigen::Index cols, Eigen::MatrixXd* out,
           Eigen::Index first_row) const {
    if (!v.is_array()) r_.Fail(path, "expected an array of rows");
    if (static_cast<Eigen::Index>(v.size()) != rows) {
      r_.Fail(path, "expected " + std::to_string(rows) + " rows, found " + std::to_string(v.size()));
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      out->row(first_row + static_cast<Eigen::Index>(i)) = Vec(v[i], JsonReader::Index(path, i), cols).transpose();
    }
  }

 private:
  JsonReader r_;
};

}  // namespace

ordered_json ModelToJson(const Model& m) {
  ordered_json j;
  j["schema_version"] = kModelSchemaVersion;
  j["mfgp_version"] = m.provenance.mfgp_version;
  j["config"] = ModelConfigToJson(m.config);
  j["feature_names"] = m.feature_names;
  j["normalisation"] = {{"mean", Vector(m.data.normalisation.mean)},
                        {"std", Vector(m.data.normalisation.std)},
                        {"std_floor", m.data.normalisation.std_floor},
                        {"floored", m.data.normalisation.floored}};
  const int content = m.content_factor();
  const bool cdm = m.config.dynamics.type == model::DynamicsType::kCdm;
  ordered_json factors = ordered_json::object();
  for (std::size_t f = 0; f < m.config.factors.size(); ++f) {
    if (static_cast<int>(f) == content) continue;  // content lives with its clips
    ordered_json values = ordered_json::object();
    const model::FactorState& s = m.factors[f];
    for (std::size_t v = 0; v < s.values.size(); ++v) {
      values[s.values[v]] = Vector(s.latent.row(static_cast<Eigen::Index>(v)).transpose());
    }
    factors[m.config.factors[f].name] = values;
  }
  j["factors"] = factors;
  ordered_json clips = ordered_json::array();
  for (std::size_t c = 0; c < m.data.clips.size(); ++c) {
    const model::ClipRows& rows = m.data.clips[c];
    ordered_json cj;
    cj["name"] = rows.name;
    cj["labels"] = rows.labels;
    cj["frames"] = rows.length;
    if (cdm) {
      cj["theta0"] = m.phases[c].theta0;
      cj["dtheta"] = m.phases[c].dtheta;
    } else {
      cj["content"] = Rows(m.factors[static_cast<std::size_t>(content)].latent, rows.start, rows.length);
    }
    cj["features"] = Rows(m.data.y, rows.start, rows.length);
    clips.push_back(cj);
  }
  j["clips"] = clips;
  ordered_json gamma = ordered_json::object();
  for (std::size_t f = 0; f < m.config.factors.size(); ++f) {
    if (m.config.factors[f].kernel == model::KernelType::kRbf) gamma[m.config.factors[f].name] = m.hyper.gamma[f];
  }
  j["hyperparameters"] = {{"beta", m.hyper.beta}, {"gamma", gamma}, {"w", Vector(m.hyper.w)}};
  j["dynamics"] = {{"type", model::DynamicsName(m.config.dynamics.type)},
                   {"weight", m.DynamicsWeight()},
                   {"alpha", {m.hyper.alpha[0], m.hyper.alpha[1], m.hyper.alpha[2], m.hyper.alpha[3]}}};
  if (m.config.approximation.sparse()) {
    ordered_json mapping = ordered_json::object();
    for (std::size_t f = 0; f < m.config.factors.size(); ++f) {
      mapping[m.config.factors[f].name] = Rows(m.inducing[f], 0, m.inducing[f].rows());
    }
    ordered_json ind = {{"mapping", mapping}};
    if (m.dynamics_inducing.size() > 0) ind["dynamics"] = Rows(m.dynamics_inducing, 0, m.dynamics_inducing.rows());
    j["inducing"] = ind;
  }
  const model::TrainSummary& s = m.summary;
  j["training"] = {{"termination", s.termination},
                   {"converged", s.converged},
                   {"interrupted", s.interrupted},
                   {"iterations", s.iterations},
                   {"evaluations", s.evaluations},
                   {"initial_objective", s.initial_objective},
                   {"final_objective", s.final_objective},
                   {"seconds", s.seconds},
                   {"restarts", s.restarts},
                   {"best_restart", s.best_restart},
                   {"seed", s.seed},
                   {"jitter_events", s.jitter_events},
                   {"max_jitter", s.max_jitter}};
  ordered_json prov_clips = ordered_json::array();
  for (const model::ProvenanceClip& c : m.provenance.clips) {
    prov_clips.push_back({{"name", c.name},
                          {"amc", c.amc},
                          {"asf", c.asf},
                          {"amc_sha256", c.amc_sha256},
                          {"asf_sha256", c.asf_sha256},
                          {"first", c.first},
                          {"last", c.last}});
  }
  j["provenance"] = {
      {"clip_list", m.provenance.clip_list}, {"downsample", m.provenance.downsample}, {"clips", prov_clips}};
  return j;
}

Model ModelFromJson(const ordered_json& j, const std::string& file) {
  const ModelReader mr(file);
  const JsonReader& r = mr.r();
  r.Keys(j, "",
         {"schema_version", "mfgp_version", "config", "feature_names", "normalisation", "factors", "clips",
          "hyperparameters", "dynamics", "inducing", "training", "provenance"},
         {"schema_version", "mfgp_version", "config", "feature_names", "normalisation", "factors", "clips",
          "hyperparameters", "dynamics", "training", "provenance"});
  const long long version = r.Int(j, "", "schema_version");
  if (version != kModelSchemaVersion) {
    r.Fail("schema_version", "unsupported schema version " + std::to_string(version) + " (this mfgp reads " +
                                 std::to_string(kModelSchemaVersion) + ")");
  }
  Model m;
  m.provenance.mfgp_version = r.String(j, "", "mfgp_version", true);
  try {
    m.config = ModelConfigFromJson(json::parse(j.at("config").dump()), "");
  } catch (const Error& e) {
    r.Fail("config." + e.context(), e.message());
  }
  const ordered_json& names = r.Array(j, "", "feature_names");
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!names[i].is_string()) r.Fail(JsonReader::Index("feature_names", i), "expected a string");
    m.feature_names.push_back(names[i].get<std::string>());
  }
  const Eigen::Index d = static_cast<Eigen::Index>(m.feature_names.size());
  if (d < 1) r.Fail("feature_names", "must not be empty");
  const ordered_json& norm = j.at("normalisation");
  r.Keys(norm, "normalisation", {"mean", "std", "std_floor", "floored"}, {"mean", "std", "std_floor", "floored"});
  m.data.normalisation.mean = mr.Vec(norm.at("mean"), "normalisation.mean", d);
  m.data.normalisation.std = mr.Vec(norm.at("std"), "normalisation.std", d);
  m.data.normalisation.std_floor = r.Number(norm, "normalisation", "std_floor");
  m.data.normalisation.floored = static_cast<int>(r.Int(norm, "normalisation", "floored"));
  if (!(m.data.normalisation.std.array() > 0).all()) r.Fail("normalisation.std", "must be positive");

  const int content = m.config.ContentFactor();
  const bool cdm = m.config.dynamics.type == model::DynamicsType::kCdm;
  const ordered_json& clips = r.Array(j, "", "clips");
  if (clips.empty()) r.Fail("clips", "must not be empty");
  int n = 0;
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const std::string path = JsonReader::Index("clips", c);
    r.Keys(clips[c], path, {"name", "labels", "frames", "content", "theta0", "dtheta", "features"},
           cdm ? std::set<std::string>{"name", "labels", "frames", "theta0", "dtheta", "features"}
               : std::set<std::string>{"name", "labels", "frames", "content", "features"});
    model::ClipRows rows;
    rows.name = r.String(clips[c], path, "name");
    const ordered_json& labels = clips[c].at("labels");
    if (!labels.is_object()) r.Fail(path + ".labels", "expected an object");
    for (const auto& item : labels.items()) rows.labels[item.key()] = r.String(labels, path + ".labels", item.key());
    rows.length = static_cast<int>(r.Int(clips[c], path, "frames"));
    if (rows.length < 2) r.Fail(path + ".frames", "must be >= 2");
    rows.start = n;
    n += rows.length;
    m.data.clips.push_back(rows);
    if (cdm) m.phases.push_back({r.Number(clips[c], path, "theta0"), r.Number(clips[c], path, "dtheta")});
  }
  m.data.y.resize(n, d);
  m.factors.resize(m.config.factors.size());
  const int content_dim = m.config.factors[static_cast<std::size_t>(content)].dim;
  model::FactorState& cs = m.factors[static_cast<std::size_t>(content)];
  cs.latent.resize(n, content_dim);
  for (int i = 0; i < n; ++i) cs.index.push_back(i);
  for (std::size_t c = 0; c < clips.size(); ++c) {
    const std::string path = JsonReader::Index("clips", c);
    const model::ClipRows& rows = m.data.clips[c];
    mr.Mat(clips[c].at("features"), path + ".features", rows.length, d, &m.data.y, rows.start);
    if (!cdm) mr.Mat(clips[c].at("content"), path + ".content", rows.length, content_dim, &cs.latent, rows.start);
  }
  if (cdm) cs.latent = model::CircleContent(m.phases, m.data.clips);

  const ordered_json& factors = j.at("factors");
  std::set<std::string> expected;
  for (std::size_t f = 0; f < m.config.factors.size(); ++f) {
    if (static_cast<int>(f) != content) expected.insert(m.config.factors[f].name);
  }
  r.Keys(factors, "factors", expected, expected);
  for (std::size_t f = 0; f < m.config.factors.size(); ++f) {
    if (static_cast<int>(f) == content) continue;
    const model::FactorConfig& fc = m.config.factors[f];
    const std::string path = "factors." + fc.name;
    const ordered_json& values = factors.at(fc.name);
    if (!values.is_object() || values.empty()) r.Fail(path, "expected an object of label value -> vector");
    model::FactorState& s = m.factors[f];
    s.latent.resize(static_cast<Eigen::Index>(values.size()), fc.dim);
    for (const auto& item : values.items()) {
      s.latent.row(static_cast<Eigen::Index>(s.values.size())) =
          mr.Vec(item.value(), path + "." + item.key(), fc.dim).transpose();
      s.values.push_back(item.key());
    }
    for (const model::ClipRows& rows : m.data.clips) {
      const std::string* label = model::TieValue(rows, fc.tie);
      if (label == nullptr) r.Fail("clips", "clip " + rows.name + " lacks label '" + fc.tie.Name() + "'");
      int v = -1;
      for (std::size_t k = 0; k < s.values.size(); ++k) {
        if (s.values[k] == *label) v = static_cast<int>(k);
      }
      if (v < 0) r.Fail(path, "no vector for " + fc.tie.Name() + " '" + *label + "' of clip " + rows.name);
      for (int t = 0; t < rows.length; ++t) s.index.push_back(v);
    }
  }

  const ordered_json& hyper = j.at("hyperparameters");
  r.Keys(hyper, "hyperparameters", {"beta", "gamma", "w"}, {"beta", "gamma", "w"});
  m.hyper.beta = r.Number(hyper, "hyperparameters", "beta");
  if (!(m.hyper.beta > 0)) r.Fail("hyperparameters.beta", "must be positive");
  m.hyper.w = mr.Vec(hyper.at("w"), "hyperparameters.w", d);
  m.hyper.gamma.assign(m.config.factors.size(), 0.0);
  const ordered_json& gamma = hyper.at("gamma");
  std::set<std::string> rbf;
  for (const model::FactorConfig& fc : m.config.factors) {
    if (fc.kernel == model::KernelType::kRbf) rbf.insert(fc.name);
  }
  r.Keys(gamma, "hyperparameters.gamma", rbf, rbf);
  for (std::size_t f = 0; f < m.config.factors.size(); ++f) {
    if (m.config.factors[f].kernel == model::KernelType::kRbf) {
      m.hyper.gamma[f] = r.Number(gamma, "hyperparameters.gamma", m.config.factors[f].name);
    }
  }
  const ordered_json& dyn = j.at("dynamics");
  r.Keys(dyn, "dynamics", {"type", "weight", "alpha"}, {"type", "weight", "alpha"});
  if (r.String(dyn, "dynamics", "type") != model::DynamicsName(m.config.dynamics.type)) {
    r.Fail("dynamics.type", "does not match config.dynamics.type");
  }
  r.Number(dyn, "dynamics", "weight");  // derived from the config; checked for type only
  const Eigen::VectorXd alpha = mr.Vec(dyn.at("alpha"), "dynamics.alpha", 4);
  for (int k = 0; k < 4; ++k) m.hyper.alpha[k] = alpha[k];

  const model::ApproximationConfig& approx = m.config.approximation;
  if (approx.sparse() != j.contains("inducing")) {
    r.Fail("inducing",
           approx.sparse() ? "a sparse model needs its inducing inputs" : "an exact model has no inducing inputs");
  }
  if (approx.sparse()) {
    const ordered_json& ind = j.at("inducing");
    const bool gpdm = m.config.dynamics.type == model::DynamicsType::kGpdm;
    r.Keys(ind, "inducing", {"mapping", "dynamics"},
           gpdm ? std::set<std::string>{"mapping", "dynamics"} : std::set<std::string>{"mapping"});
    if (!gpdm && ind.contains("dynamics")) r.Fail("inducing.dynamics", "the model has no GPDM dynamics");
    const ordered_json& mapping = ind.at("mapping");
    std::set<std::string> factor_names;
    for (const model::FactorConfig& fc : m.config.factors) factor_names.insert(fc.name);
    r.Keys(mapping, "inducing.mapping", factor_names, factor_names);
    if (approx.inducing > n) r.Fail("config.approximation.inducing", "more inducing points than training frames");
    for (std::size_t f = 0; f < m.config.factors.size(); ++f) {
      const model::FactorConfig& fc = m.config.factors[f];
      const int dim = static_cast<int>(f) == content && cdm ? 2 : fc.dim;
      Eigen::MatrixXd u(approx.inducing, dim);
      mr.Mat(mapping.at(fc.name), "inducing.mapping." + fc.name, approx.inducing, dim, &u, 0);
      m.inducing.push_back(u);
    }
    if (gpdm) {
      const ordered_json& dz = ind.at("dynamics");
      if (!dz.is_array() || dz.empty()) r.Fail("inducing.dynamics", "expected an array of rows");
      const Eigen::Index md = static_cast<Eigen::Index>(dz.size());
      const Eigen::Index expect = approx.dynamics_inducing > 0 ? approx.dynamics_inducing : approx.inducing;
      if (md != expect) {
        r.Fail("inducing.dynamics", "expected " + std::to_string(expect) + " rows, found " + std::to_string(md));
      }
      m.dynamics_inducing.resize(md, content_dim);
      mr.Mat(dz, "inducing.dynamics", md, content_dim, &m.dynamics_inducing, 0);
    }
  }

  const ordered_json& t = j.at("training");
  const std::set<std::string> tkeys = {
      "termination", "converged", "interrupted",  "iterations", "evaluations",   "initial_objective", "final_objective",
      "seconds",     "restarts",  "best_restart", "seed",       "jitter_events", "max_jitter"};
  r.Keys(t, "training", tkeys, tkeys);
  m.summary.termination = r.String(t, "training", "termination", true);
  m.summary.converged = r.Bool(t, "training", "converged");
  m.summary.interrupted = r.Bool(t, "training", "interrupted");
  m.summary.iterations = static_cast<int>(r.Int(t, "training", "iterations"));
  m.summary.evaluations = static_cast<int>(r.Int(t, "training", "evaluations"));
  m.summary.initial_objective = r.Number(t, "training", "initial_objective");
  m.summary.final_objective = r.Number(t, "training", "final_objective");
  m.summary.seconds = r.Number(t, "training", "seconds");
  m.summary.restarts = static_cast<int>(r.Int(t, "training", "restarts"));
  m.summary.best_restart = static_cast<int>(r.Int(t, "training", "best_restart"));
  m.summary.seed = static_cast<unsigned>(r.Int(t, "training", "seed"));
  m.summary.jitter_events = static_cast<int>(r.Int(t, "training", "jitter_events"));
  m.summary.max_jitter = r.Number(t, "training", "max_jitter");

  const ordered_json& p = j.at("provenance");
  r.Keys(p, "provenance", {"clip_list", "downsample", "clips"}, {"clip_list", "downsample", "clips"});
  m.provenance.clip_list = r.String(p, "provenance", "clip_list", true);
  m.provenance.downsample = static_cast<int>(r.Int(p, "provenance", "downsample"));
  const ordered_json& pc = r.Array(p, "provenance", "clips");
  for (std::size_t i = 0; i < pc.size(); ++i) {
    const std::string path = JsonReader::Index("provenance.clips", i);
    const std::set<std::string> keys = {"name", "amc", "asf", "amc_sha256", "asf_sha256", "first", "last"};
    r.Keys(pc[i], path, keys, keys);
    model::ProvenanceClip c;
    c.name = r.String(pc[i], path, "name");
    c.amc = r.String(pc[i], path, "amc", true);
    c.asf = r.String(pc[i], path, "asf", true);
    c.amc_sha256 = r.String(pc[i], path, "amc_sha256", true);
    c.asf_sha256 = r.String(pc[i], path, "asf_sha256", true);
    c.first = static_cast<int>(r.Int(pc[i], path, "first"));
    c.last = static_cast<int>(r.Int(pc[i], path, "last"));
    m.provenance.clips.push_back(c);
  }
  return m;
}

std::string FormatModel(const Model& model) { return ModelToJson(model).dump(1) + "\n"; }

void SaveModel(const std::string& path, const Model& model) { WriteFileAtomically(path, FormatModel(model)); }

Model ParseModel(const std::string& text, const std::string& file_name) {
  const ordered_json j = ParseJson<ordered_json>(text, file_name, ErrorKind::kModel);
  if (j.is_object() && j.contains("members")) return std::move(EnsembleFromJson(j, file_name).members.front());
  return ModelFromJson(j, file_name);
}

Model LoadModel(const std::string& path) { return ParseModel(ReadFile(path), path); }

ordered_json EnsembleToJson(const model::Ensemble& e) {
  if (e.size() == 1 && !e.variance_scale.present()) return ModelToJson(e.best());
  ordered_json j;
  j["schema_version"] = kModelSchemaVersion;
  j["ensemble"] = {{"weighting", "equal"}};
  if (e.variance_scale.present()) {
    j["variance_scale"] = {{"fitted_on", e.variance_scale.fitted_on},
                           {"values", e.variance_scale.values},
                           {"factors", Vector(e.variance_scale.factors)}};
  }
  j["members"] = ordered_json::array();
  for (const Model& m : e.members) j["members"].push_back(ModelToJson(m));
  return j;
}

model::Ensemble EnsembleFromJson(const ordered_json& j, const std::string& file) {
  const JsonReader r(file, ErrorKind::kModel);
  if (!j.is_object()) r.Fail("", "expected an object");
  if (!j.contains("members")) return model::MakeEnsemble({ModelFromJson(j, file)});
  r.Keys(j, "", {"schema_version", "ensemble", "variance_scale", "members"}, {"schema_version", "ensemble", "members"});
  if (r.Int(j, "", "schema_version") != kModelSchemaVersion) {
    r.Fail("schema_version", "expected " + std::to_string(kModelSchemaVersion));
  }
  const ordered_json& e = j.at("ensemble");
  r.Keys(e, "ensemble", {"weighting"}, {"weighting"});
  if (r.String(e, "ensemble", "weighting") != "equal") r.Fail("ensemble.weighting", "expected \"equal\"");
  const ordered_json& members = r.Array(j, "", "members");
  const bool scaled = j.contains("variance_scale");
  if (members.size() < (scaled ? 1u : 2u)) {
    r.Fail("members", scaled ? "expected at least 1 member" : "an ensemble file holds at least 2 members");
  }
  std::vector<Model> models;
  for (std::size_t k = 0; k < members.size(); ++k) {
    models.push_back(ModelFromJson(members[k], file + ": " + JsonReader::Index("members", k)));
  }
  model::VarianceScale scale;
  if (scaled) {
    const ordered_json& v = j.at("variance_scale");
    r.Keys(v, "variance_scale", {"fitted_on", "values", "factors"}, {"fitted_on", "values", "factors"});
    scale.fitted_on = r.String(v, "variance_scale", "fitted_on", true);
    scale.values = static_cast<long>(r.Int(v, "variance_scale", "values"));
    const Eigen::Index dims = static_cast<Eigen::Index>(models.front().feature_names.size());
    scale.factors = ModelReader(file).Vec(v.at("factors"), "variance_scale.factors", dims);
    for (Eigen::Index d = 0; d < dims; ++d) {
      if (!(std::isfinite(scale.factors[d]) && scale.factors[d] > 0)) {
        r.Fail(JsonReader::Index("variance_scale.factors", static_cast<std::size_t>(d)), "expected a positive number");
      }
    }
  }
  try {
    model::Ensemble out = model::MakeEnsemble(std::move(models));
    out.variance_scale = std::move(scale);
    return out;
  } catch (const Error& err) {
    throw Error(err.kind(), file + ": " + err.context(), err.message());
  }
}

std::string FormatEnsemble(const model::Ensemble& e) { return EnsembleToJson(e).dump(1) + "\n"; }

void SaveEnsemble(const std::string& path, const model::Ensemble& e) { WriteFileAtomically(path, FormatEnsemble(e)); }

model::Ensemble ParseEnsemble(const std::string& text, const std::string& file_name) {
  return EnsembleFromJson(ParseJson<ordered_json>(text, file_name, ErrorKind::kModel), file_name);
}

model::Ensemble LoadEnsemble(const std::string& path) { return ParseEnsemble(ReadFile(path), path); }

}  // namespace mfgp::io
