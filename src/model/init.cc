#include "model/init.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/constants.h"
#include "core/cycle.h"
#include "core/error.h"
#include "mocap/motion.h"
#include "model/dynamics.h"
#include "model/sparse.h"

namespace mfgp::model {

namespace {

// Top `q` principal directions of the rows of `y` (centred); returns the projections.
MatrixXd PrincipalProjections(const MatrixXd& y, int q) {
  const MatrixXd centred = y.rowwise() - y.colwise().mean();
  Eigen::BDCSVD<MatrixXd> svd(centred, Eigen::ComputeThinV);
  const int k = std::min<int>(q, static_cast<int>(svd.matrixV().cols()));
  MatrixXd proj = MatrixXd::Zero(y.rows(), q);
  proj.leftCols(k) = centred * svd.matrixV().leftCols(k);
  return proj;
}

MatrixXd ClipCentred(const TrainingData& data) {
  MatrixXd y = data.y;
  for (const ClipRows& c : data.clips) {
    auto block = y.middleRows(c.start, c.length);
    block.rowwise() -= block.colwise().mean();
  }
  return y;
}

// Phase per clip, the CDM's start [WFH07 sec. 3 leaves it open; config.h PhaseMethod]. Both
// methods read the angle a_t of the first two principal components of the clip-centred features,
// shared by all clips so that phase 0 means the same pose everywhere.
//   kAngle:  theta0 + t dtheta is the least-squares line through the unwrapped a_t.
//   kPeriod: |dtheta| = 2 pi / CyclePeriod(clip); the sign s and theta0 maximise
//            |sum_t exp(i (a_t - s |dtheta| t))| (circular regression with a known rate). Clips
//            without a period (shorter than about 1.5 cycles) fall back to kAngle's line.
std::vector<ClipPhase> EstimatePhases(const TrainingData& data, PhaseMethod method) {
  const MatrixXd centred = ClipCentred(data);
  const MatrixXd pcs = PrincipalProjections(centred, 2);
  std::vector<ClipPhase> phases;
  for (const ClipRows& c : data.clips) {
    std::vector<double> angle(static_cast<std::size_t>(c.length));
    for (int t = 0; t < c.length; ++t) {
      double a = std::atan2(pcs(c.start + t, 1), pcs(c.start + t, 0));
      if (t > 0) a += 2 * kPi * std::round((angle[t - 1] - a) / (2 * kPi));
      angle[static_cast<std::size_t>(t)] = a;
    }
    // The clip's cycle (core/cycle.h, kFirstNearHighest); 0 when it has none.
    CyclePeriodOptions cycle;
    cycle.rule = CyclePeriodOptions::Rule::kFirstNearHighest;
    const double found =
        method == PhaseMethod::kPeriod ? mfgp::CyclePeriod(centred.middleRows(c.start, c.length), cycle) : 0.0;
    const double period = found == found ? found : 0.0;
    if (period > 0) {
      const double rate = 2 * kPi / period;
      ClipPhase best;
      double best_r = -1.0;
      for (double sign : {1.0, -1.0}) {
        double sc = 0, ss = 0;
        for (int t = 0; t < c.length; ++t) {
          const double r = angle[static_cast<std::size_t>(t)] - sign * rate * t;
          sc += std::cos(r);
          ss += std::sin(r);
        }
        const double resultant = std::hypot(sc, ss);
        if (resultant > best_r) {
          best_r = resultant;
          best = {std::atan2(ss, sc), sign * rate};
        }
      }
      phases.push_back(best);
      continue;
    }
    // Least squares line through (t, angle).
    double st = 0, sa = 0, stt = 0, sta = 0;
    for (int t = 0; t < c.length; ++t) {
      st += t;
      sa += angle[t];
      stt += static_cast<double>(t) * t;
      sta += t * angle[t];
    }
    const double n = c.length;
    const double slope = (n * sta - st * sa) / std::max(n * stt - st * st, 1e-12);
    phases.push_back({(sa - slope * st) / n, slope});
  }
  return phases;
}

}  // namespace

void CheckFactorLabels(const ModelConfig& config, const TrainingData& data, const std::string& file) {
  for (std::size_t f = 0; f < config.factors.size(); ++f) {
    const FactorConfig& fc = config.factors[f];
    if (fc.tie.is_content()) continue;
    for (const ClipRows& c : data.clips) {
      if (TieValue(c, fc.tie) != nullptr) continue;
      std::string have;
      for (const auto& [key, value] : c.labels) have += (have.empty() ? "" : ", ") + key;
      const std::string path = "factors[" + std::to_string(f) + "].tie";
      throw Error(ErrorKind::kConfig, file.empty() ? path : file + ": " + path,
                  "clip " + c.name + " has no label '" + fc.tie.Name() + "' (factor '" + fc.name +
                      "'; the clip has: " + (have.empty() ? "no labels" : have) + ")");
    }
  }
}

Model ModelFrame(const ModelConfig& config, const TrainingData& data, const std::vector<std::string>& feature_names) {
  Model m;
  m.config = config;
  m.feature_names = feature_names;
  m.data = data;
  int n = 0;
  for (const ClipRows& c : data.clips) n += c.length;
  const int content = config.ContentFactor();
  for (std::size_t f = 0; f < config.factors.size(); ++f) {
    const FactorConfig& fc = config.factors[f];
    FactorState s;
    if (static_cast<int>(f) == content) {
      s.index.resize(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) s.index[static_cast<std::size_t>(i)] = i;
    } else {
      for (const ClipRows& c : data.clips) {
        const std::string* value = TieValue(c, fc.tie);
        if (value == nullptr) CheckFactorLabels(config, data, "");
        int v = -1;
        for (std::size_t k = 0; k < s.values.size(); ++k) {
          if (s.values[k] == *value) v = static_cast<int>(k);
        }
        if (v < 0) {
          v = static_cast<int>(s.values.size());
          s.values.push_back(*value);
        }
        for (int t = 0; t < c.length; ++t) s.index.push_back(v);
      }
    }
    m.factors.push_back(std::move(s));
  }
  m.hyper.beta = config.beta;
  m.hyper.gamma.assign(config.factors.size(), 0.0);
  for (std::size_t f = 0; f < config.factors.size(); ++f) {
    if (config.factors[f].kernel == KernelType::kRbf) m.hyper.gamma[f] = config.factors[f].gamma;
  }
  m.hyper.w = VectorXd::Ones(data.num_dims());
  for (int k = 0; k < 4; ++k) m.hyper.alpha[k] = config.dynamics.alpha[k];
  return m;
}

Model InitialModel(const ModelConfig& config, const TrainingData& data, const std::vector<std::string>& feature_names,
                   unsigned seed) {
  Model m = ModelFrame(config, data, feature_names);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = data.num_points();
  const int content = config.ContentFactor();
  for (std::size_t f = 0; f < config.factors.size(); ++f) {
    const FactorConfig& fc = config.factors[f];
    FactorState& s = m.factors[f];
    if (static_cast<int>(f) == content) {
      if (config.dynamics.type == DynamicsType::kCdm) {
        m.phases = EstimatePhases(data, config.dynamics.phase);
        s.latent = CircleContent(m.phases, data.clips);
      } else if (config.init.content == ContentInit::kPhase) {
        // Every clip on one shared unit circle at its estimated phase (the CDM's estimate), the
        // other dimensions 0: corresponding poses of different clips start at the same content.
        const MatrixXd circle = CircleContent(EstimatePhases(data, PhaseMethod::kAngle), data.clips);
        s.latent = MatrixXd::Zero(n, fc.dim);
        s.latent.leftCols(std::min(2, fc.dim)) = circle.leftCols(std::min(2, fc.dim));
      } else {
        const MatrixXd source = config.init.content == ContentInit::kPcaClipCentred ? ClipCentred(data) : data.y;
        s.latent = PrincipalProjections(source, fc.dim);
        const double sd = std::sqrt(s.latent.col(0).squaredNorm() / std::max(1, n - 1));
        if (sd > 0) s.latent /= sd;
      }
    } else {
      const int num_values = static_cast<int>(s.values.size());
      if (config.init.style == StyleInit::kOrthogonal && num_values <= fc.dim) {
        s.latent = MatrixXd::Zero(num_values, fc.dim);
        for (int v = 0; v < num_values; ++v) s.latent(v, v) = 1.0;
      } else {
        MatrixXd means = MatrixXd::Zero(num_values, data.num_dims());
        VectorXd counts = VectorXd::Zero(num_values);
        for (int i = 0; i < n; ++i) {
          means.row(s.index[static_cast<std::size_t>(i)]) += data.y.row(i);
          counts[s.index[static_cast<std::size_t>(i)]] += 1.0;
        }
        for (int v = 0; v < num_values; ++v) means.row(v) /= counts[v];
        Eigen::BDCSVD<MatrixXd> svd(means, Eigen::ComputeThinU);
        s.latent = MatrixXd::Zero(num_values, fc.dim);
        const int k = std::min<int>(fc.dim, static_cast<int>(svd.matrixU().cols()));
        s.latent.leftCols(k) = svd.matrixU().leftCols(k);
        for (int j = k; j < fc.dim; ++j) s.latent.col(j).setConstant(1.0 / std::sqrt(num_values));
      }
    }
    if (!(static_cast<int>(f) == content && config.dynamics.type == DynamicsType::kCdm)) {
      for (Eigen::Index i = 0; i < s.latent.size(); ++i) s.latent.data()[i] += config.init.noise * normal(rng);
    }
    if (fc.kernel == KernelType::kLinear) NormaliseGauge(&s.latent);
  }
  if (config.dynamics.type == DynamicsType::kCdm) {
    for (ClipPhase& p : m.phases) {
      p.theta0 += config.init.noise * normal(rng);
      p.dtheta *= 1.0 + config.init.noise * normal(rng);
    }
  }
  InitialiseInducing(&m, seed);
  return m;
}

void InitialiseInducing(Model* model, unsigned /*seed*/) {
  const ApproximationConfig& a = model->config.approximation;
  model->inducing.clear();
  model->dynamics_inducing.resize(0, 0);
  if (!a.sparse()) return;
  const std::size_t nf = model->config.factors.size();
  std::vector<MatrixXd> points(nf);
  Eigen::Index cols = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    points[f] = model->Points(static_cast<int>(f));
    cols += points[f].cols();
  }
  const Eigen::Index n = points[0].rows();
  if (a.inducing > n) {
    throw Error(ErrorKind::kConfig, "approximation.inducing",
                std::to_string(a.inducing) + " inducing points for " + std::to_string(n) + " training frames");
  }
  // Joint input rows [z_1(i) | z_2(i) | ...]: each inducing point has a value of every factor.
  MatrixXd joint(n, cols);
  Eigen::Index c = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    joint.middleCols(c, points[f].cols()) = points[f];
    c += points[f].cols();
  }
  const MatrixXd u = a.init == InducingInit::kSubset ? EvenSubset(joint, a.inducing) : KMeansCentres(joint, a.inducing);
  c = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    model->inducing.push_back(u.middleCols(c, points[f].cols()));
    c += points[f].cols();
  }
  const int cf = model->content_factor();
  if (model->config.dynamics.type != DynamicsType::kGpdm || cf < 0) return;
  const int md = a.dynamics_inducing > 0 ? a.dynamics_inducing : a.inducing;
  MatrixXd x_in, x_out;
  SplitTransitions(points[static_cast<std::size_t>(cf)], model->data.clips, &x_in, &x_out);
  if (md > x_in.rows()) {
    throw Error(ErrorKind::kConfig,
                a.dynamics_inducing > 0 ? "approximation.dynamics_inducing" : "approximation.inducing",
                std::to_string(md) + " dynamics inducing points for " + std::to_string(x_in.rows()) + " transitions");
  }
  model->dynamics_inducing = a.init == InducingInit::kSubset ? EvenSubset(x_in, md) : KMeansCentres(x_in, md);
}

}  // namespace mfgp::model
