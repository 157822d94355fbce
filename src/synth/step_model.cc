#include "synth/step_model.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"

namespace mfgp::synth {

using model::DynamicsType;

std::vector<int> TiedFactors(const model::ModelConfig& c) {
  std::vector<int> tied;
  for (std::size_t f = 0; f < c.factors.size(); ++f) {
    if (!c.factors[f].tie.is_content()) tied.push_back(static_cast<int>(f));
  }
  return tied;
}

// The style factors of the bilinear step model: the tied factors that are not per clip (a factor
// tied to "clip" describes one trial, not a style one would choose; its vector defaults to the
// mean of the learned ones).
std::vector<int> StepFactors(const model::ModelConfig& c) {
  std::vector<int> step;
  for (int f : TiedFactors(c)) {
    if (c.factors[static_cast<std::size_t>(f)].tie.kind != model::Tie::Kind::kClip) step.push_back(f);
  }
  return step;
}

BilinearStepModel FitStepModel(const model::Model& model) {
  const model::ModelConfig& c = model.config;
  const std::vector<int> step = StepFactors(c);
  if (c.dynamics.type != DynamicsType::kCdm || step.size() != 2) {
    throw Error(ErrorKind::kModel, "",
                std::string("the bilinear step model needs a CDM model with two style factors not tied to \"clip\" "
                            "(this model: ") +
                    model::DynamicsName(c.dynamics.type) + " dynamics, style factors: " + FactorNames(c) + ")");
  }
  const model::FactorState& s = model.factors[static_cast<std::size_t>(step[0])];
  const model::FactorState& g = model.factors[static_cast<std::size_t>(step[1])];
  const Eigen::Index clips = static_cast<Eigen::Index>(model.data.clips.size());
  MatrixXd sv(clips, s.latent.cols()), gv(clips, g.latent.cols());
  VectorXd target(clips);
  for (Eigen::Index k = 0; k < clips; ++k) {
    const std::size_t point = static_cast<std::size_t>(model.data.clips[static_cast<std::size_t>(k)].start);
    sv.row(k) = s.latent.row(s.index[point]);
    gv.row(k) = g.latent.row(g.index[point]);
    target(k) = model.phases[static_cast<std::size_t>(k)].dtheta;
  }
  return FitBilinear(sv, gv, target);
}

namespace {

// Row k of s and g with target(k): one learned pair per row.
void CheckFitInputs(const MatrixXd& s, const MatrixXd& g, const VectorXd& target) {
  const Eigen::Index n = target.size();
  if (s.rows() != n || g.rows() != n || n == 0)
    throw Error(ErrorKind::kModel, "", "bilinear fit: mismatched or empty inputs");
}

// The distinct rows of m (learned values appear once per clip) and, per row of m, its index there.
std::pair<MatrixXd, std::vector<int>> DistinctRows(const MatrixXd& m) {
  std::vector<int> index(static_cast<std::size_t>(m.rows()));
  std::vector<Eigen::Index> first;
  for (Eigen::Index k = 0; k < m.rows(); ++k) {
    std::size_t v = 0;
    while (v < first.size() && m.row(first[v]) != m.row(k)) ++v;
    if (v == first.size()) first.push_back(k);
    index[static_cast<std::size_t>(k)] = static_cast<int>(v);
  }
  MatrixXd values(static_cast<Eigen::Index>(first.size()), m.cols());
  for (std::size_t v = 0; v < first.size(); ++v) values.row(static_cast<Eigen::Index>(v)) = m.row(first[v]);
  return {values, index};
}

}  // namespace

BilinearStepModel FitFullBilinear(const MatrixXd& s, const MatrixXd& g, const VectorXd& target) {
  const Eigen::Index n = target.size(), ds = s.cols(), dg = g.cols();
  CheckFitInputs(s, g, target);
  // Design row k: vec(s_k g_k^T) (row-major), so that row . vec(W) = s_k^T W g_k [WFH07 sec. 4.2].
  MatrixXd design(n, ds * dg);
  for (Eigen::Index k = 0; k < n; ++k) {
    for (Eigen::Index i = 0; i < ds; ++i) {
      for (Eigen::Index j = 0; j < dg; ++j) design(k, i * dg + j) = s(k, i) * g(k, j);
    }
  }
  const Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(design);
  const VectorXd vec_w = cod.solve(target);  // minimum-norm least squares
  BilinearStepModel out;
  out.w =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(vec_w.data(), ds, dg);
  out.rank = static_cast<int>(cod.rank());
  out.rms_residual = std::sqrt((design * vec_w - target).squaredNorm() / static_cast<double>(n));
  return out;
}

BilinearStepModel FitBilinear(const MatrixXd& s, const MatrixXd& g, const VectorXd& target) {
  const BilinearStepModel full = FitFullBilinear(s, g, target);
  if (full.rank == s.cols() * g.cols()) return full;
  // The separable fit needs rates of one sign (log |dtheta|); otherwise the minimum-norm W.
  if (!(target.array() > 0).all() && !(target.array() < 0).all()) return full;
  return FitSeparable(s, g, target);
}

BilinearStepModel FitSeparable(const MatrixXd& s, const MatrixXd& g, const VectorXd& target) {
  const Eigen::Index n = target.size();
  CheckFitInputs(s, g, target);
  const double sign = target(0) < 0 ? -1.0 : 1.0;
  if (!((sign * target.array()) > 0).all())
    throw Error(ErrorKind::kModel, "", "separable step fit: the learned rates must all have one sign");
  const auto [subjects, si] = DistinctRows(s);
  const auto [gaits, gi] = DistinctRows(g);
  const Eigen::Index ns = subjects.rows(), ng = gaits.rows();
  // Tempo x rate per learned value: dtheta_k = sign exp(alpha_subject(k) + beta_gait(k)), so
  // log |dtheta_k| = alpha_i + beta_j, a two-way additive model solved by (minimum-norm) linear
  // least squares; alpha + c, beta - c is the same fit.
  MatrixXd design = MatrixXd::Zero(n, ns + ng);
  for (Eigen::Index k = 0; k < n; ++k) {
    design(k, si[static_cast<std::size_t>(k)]) = 1.0;
    design(k, ns + gi[static_cast<std::size_t>(k)]) = 1.0;
  }
  const VectorXd log_rate = (sign * target.array()).log().matrix();
  const VectorXd effects = Eigen::CompleteOrthogonalDecomposition<MatrixXd>(design).solve(log_rate);
  // The linear functionals a, b that give each learned value its factor: subjects a = tempo,
  // gaits b = sign rate (minimum-norm where the values leave them free). W = a b^T, so
  // dtheta(s, g) = s^T W g = (a^T s)(b^T g) [WFH07 sec. 4.2, a bilinear model of rank 1].
  const VectorXd tempo = effects.head(ns).array().exp().matrix();
  const VectorXd rate = sign * effects.tail(ng).array().exp().matrix();
  const VectorXd a = Eigen::CompleteOrthogonalDecomposition<MatrixXd>(subjects).solve(tempo);
  const VectorXd b = Eigen::CompleteOrthogonalDecomposition<MatrixXd>(gaits).solve(rate);
  BilinearStepModel out;
  out.w = a * b.transpose();
  out.rank = FitFullBilinear(s, g, target).rank;
  out.fit = StepFit::kSeparable;
  out.rms_residual = std::sqrt(((s * a).cwiseProduct(g * b) - target).squaredNorm() / static_cast<double>(n));
  return out;
}

}  // namespace mfgp::synth
