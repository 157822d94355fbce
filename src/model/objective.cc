#include "model/objective.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "model/shared_training.h"

namespace mfgp::model {

MfgpObjective::MfgpObjective(const Model& model, const ObjectiveShare* share) : layout_(model), work_(model) {
  if (share == nullptr || share->collective == nullptr) {
    first_row_ = 0;
    rows_ = work_.data.y.rows();
    own_clips_ = work_.data.clips;
  } else {
    RequireSparse(work_.config);
    const int clips = static_cast<int>(work_.data.clips.size());
    if (share->first_clip < 0 || share->end_clip > clips || share->first_clip >= share->end_clip)
      throw Error(ErrorKind::kInternal, "ObjectiveShare",
                  "clips [" + std::to_string(share->first_clip) + ", " + std::to_string(share->end_clip) + ") of " +
                      std::to_string(clips));
    share_ = *share;
    shared_ = true;
    first_clip_ = share->first_clip;
    own_clips_.assign(work_.data.clips.begin() + share->first_clip, work_.data.clips.begin() + share->end_clip);
    first_row_ = own_clips_.front().start;
    rows_ = own_clips_.back().start + own_clips_.back().length - first_row_;
    if (share->own_y != nullptr) {
      if (share->own_y->rows() != rows_ || share->own_y->cols() != work_.data.num_dims())
        throw Error(ErrorKind::kInternal, "ObjectiveShare.own_y",
                    std::to_string(share->own_y->rows()) + " x " + std::to_string(share->own_y->cols()) +
                        " rows for clips of " + std::to_string(rows_) + " frames");
      own_y_ = *share->own_y;
    } else {
      own_y_ = work_.data.y.middleRows(first_row_, rows_);
    }
  }
  for (const ClipRows& c : own_clips_) blocks_.push_back(RowBlock{c.start - first_row_, c.length});
  // A slice is a clip's own (its entries come from that clip's frames only, so they are summed as
  // they are) when it holds phases or a per-frame factor; a tied factor's values (style vectors)
  // and a linear factor (whose gauge mixes every row) are shared, like the hyperparameters.
  Eigen::Index n = 0;  // every clip's frames (a rank with its own rows only has no data.y rows)
  for (const ClipRows& c : work_.data.clips) n += c.length;
  for (const Slice& s : layout_.slices()) {
    bool own = s.kind == SliceKind::kPhase;
    if (s.kind == SliceKind::kFactor) {
      const FactorState& fs = work_.factors[static_cast<std::size_t>(s.factor)];
      bool frame_wise = fs.latent.rows() == n && static_cast<Eigen::Index>(fs.index.size()) == n;
      for (std::size_t i = 0; frame_wise && i < fs.index.size(); ++i) frame_wise = fs.index[i] == static_cast<int>(i);
      own = frame_wise && work_.config.factors[static_cast<std::size_t>(s.factor)].kernel != KernelType::kLinear;
    }
    shared_slice_.push_back(!own);
  }
}

bool MfgpObjective::Evaluate(const double* parameters, double* cost, double* gradient) const {
  try {
    const Eigen::Map<const Eigen::VectorXd> p(parameters, layout_.size());
    Eigen::VectorXd g;
    *cost = Evaluate(p, gradient != nullptr ? &g : nullptr, nullptr);
    if (gradient != nullptr) Eigen::Map<Eigen::VectorXd>(gradient, layout_.size()) = g;
    return true;
  } catch (const Error& e) {
    last_error_ = e.what();
    return false;
  } catch (const std::exception& e) {
    last_error_ = e.what();
    return false;
  }
}

double MfgpObjective::Evaluate(const Eigen::VectorXd& p, Eigen::VectorXd* gradient, ObjectiveTerms* terms) const {
  if (shared_ && share_.collective->root()) AnnounceEvaluation(share_.collective, p, gradient != nullptr);
  return EvaluateShare(p, gradient, terms);
}

double MfgpObjective::EvaluateShare(const Eigen::VectorXd& p, Eigen::VectorXd* gradient, ObjectiveTerms* terms) const {
  ++evaluations_;
  if (!p.allFinite()) throw Error(ErrorKind::kNumeric, "", "non-finite parameters");
  layout_.Unpack(p, &work_);
  const ModelConfig& c = work_.config;
  const std::size_t m = c.factors.size();
  const int content = c.ContentFactor();

  std::vector<MatrixXd> points(m);
  std::vector<KernelType> kernels(m);
  for (std::size_t f = 0; f < m; ++f) {
    points[f] = work_.Points(static_cast<int>(f));
    kernels[f] = c.factors[f].kernel;
  }
  MappingGradient mg;
  ObjectiveTerms t;
  const bool sparse = c.approximation.sparse();
  Collective* collective = shared_ ? share_.collective : nullptr;
  const bool root = collective == nullptr || collective->root();  // the priors are the root's share
  if (sparse) {
    EvaluateSparse(points, kernels, gradient, &t);
  } else {
    t.mapping = mapping_.Evaluate(work_.data.y, points, kernels, work_.hyper.gamma, work_.hyper.beta, work_.hyper.w,
                                  gradient != nullptr ? &mg : nullptr, &jitter_);
  }
  MatrixXd d_content;
  double d_log_alpha[4] = {0, 0, 0, 0};
  const double lambda = work_.DynamicsWeight();
  if (c.dynamics.type == DynamicsType::kGpdm && !sparse) {
    const MatrixXd& x = points[static_cast<std::size_t>(content)];
    t.dynamics = lambda * gpdm_.Evaluate(x, work_.data.clips, work_.hyper.alpha,
                                         gradient != nullptr ? &d_content : nullptr, d_log_alpha, &jitter_);
  }
  // Priors: p(beta, gamma) ~ (beta gamma)^-1 -> + log beta + log gamma  [WFH07 sec. 3]
  if (c.learn_beta) t.prior += std::log(work_.hyper.beta);
  // Scale priors (config.h PriorConfig; docs/model.md): with u = log gamma - log gamma_0 and
  // s = gamma_log_sd, + u^2 / (2 s^2), so that with the 1/gamma above gamma ~ LogNormal(log gamma_0, s^2);
  // with s_w = w_log_sd, + sum_d (log w_d)^2 / (2 s_w^2), log w_d ~ N(0, s_w^2).
  const double gamma_sd = c.priors.gamma_log_sd;
  std::vector<double> d_log_gamma_prior(m, 0.0);
  for (std::size_t f = 0; f < m; ++f) {
    if (c.factors[f].kernel == KernelType::kRbf && c.factors[f].learn_gamma) {
      const double log_gamma = std::log(work_.hyper.gamma[f]);
      t.prior += log_gamma;
      d_log_gamma_prior[f] = 1.0;
      if (gamma_sd > 0) {
        const double u = log_gamma - std::log(c.factors[f].gamma);
        t.prior += 0.5 * u * u / (gamma_sd * gamma_sd);
        d_log_gamma_prior[f] += u / (gamma_sd * gamma_sd);
      }
    }
  }
  const double w_sd = c.priors.w_log_sd;
  if (w_sd > 0) t.prior += 0.5 * work_.hyper.w.array().log().square().sum() / (w_sd * w_sd);
  const bool alpha_prior =
      c.dynamics.type == DynamicsType::kGpdm && c.dynamics.learn_alpha && c.dynamics.alpha_inverse_prior;
  if (alpha_prior) {
    for (int k = 0; k < 4; ++k) t.prior += std::log(work_.hyper.alpha[k]);
  }
  // The priors are the root's share of a shared evaluation.
  const double own = root ? 1.0 : 0.0;
  t.prior *= own;
  if (gradient != nullptr && !sparse) Assemble(mg, d_content, d_log_alpha, d_log_gamma_prior, p, gradient);
  if (gradient != nullptr && sparse && root) AddPriorsAndGauge(d_log_gamma_prior, p, gradient);
  if (!root) return t.total();  // a shared evaluation's sums are the root's
  const double value = t.total();
  if (!std::isfinite(value)) throw Error(ErrorKind::kNumeric, "", "objective is not finite");
  if (terms != nullptr) *terms = t;
  if (gradient != nullptr && !gradient->allFinite()) throw Error(ErrorKind::kNumeric, "", "gradient is not finite");
  return value;
}

void MfgpObjective::Assemble(const MappingGradient& mg, const MatrixXd& d_content, const double d_log_alpha[4],
                             const std::vector<double>& d_log_gamma_prior, const Eigen::VectorXd& p,
                             Eigen::VectorXd* gradient) const {
  const ModelConfig& c = work_.config;
  const int content = c.ContentFactor();
  const double lambda = work_.DynamicsWeight();
  const double w_sd = c.priors.w_log_sd;
  const bool alpha_prior =
      c.dynamics.type == DynamicsType::kGpdm && c.dynamics.learn_alpha && c.dynamics.alpha_inverse_prior;
  Eigen::VectorXd& g = *gradient;
  g.setZero(layout_.size());
  for (const Slice& s : layout_.slices()) {
    double* out = g.data() + s.offset;
    if (s.kind == SliceKind::kPhase) {
      std::vector<double> theta0, dtheta;
      for (const ClipPhase& ph : work_.phases) {
        theta0.push_back(ph.theta0);
        dtheta.push_back(ph.dtheta);
      }
      CircleBackprop(theta0, dtheta, work_.data.clips, mg.d_points[static_cast<std::size_t>(s.factor)], out);
      for (std::size_t k = 0; k < work_.data.clips.size(); ++k)
        out[2 * k + 1] /= PhaseScale(work_.config, work_.data.clips[k]);
    } else if (s.kind == SliceKind::kFactor) {
      const std::size_t f = static_cast<std::size_t>(s.factor);
      MatrixXd d_points = mg.d_points[f];
      if (static_cast<int>(f) == content && c.dynamics.type == DynamicsType::kGpdm) d_points += lambda * d_content;
      // Tied factors: a value's gradient is the sum over its points.
      const FactorState& fs = work_.factors[f];
      MatrixXd d_latent = MatrixXd::Zero(fs.latent.rows(), fs.latent.cols());
      for (std::size_t i = 0; i < fs.index.size(); ++i)
        d_latent.row(fs.index[i]) += d_points.row(static_cast<Eigen::Index>(i));
      if (c.factors[f].kernel == KernelType::kLinear) {
        // Gauge s = a z / |z| (a = sqrt(V)): dL/dz = (a/|z|) (g - (g . zhat) zhat), row-major z.
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> z(
            p.data() + s.offset, fs.latent.rows(), fs.latent.cols());
        const double norm = z.norm();
        const double a = std::sqrt(static_cast<double>(fs.latent.rows()));
        const MatrixXd zhat = z / norm;
        const double proj = d_latent.cwiseProduct(zhat).sum();
        d_latent = (a / norm) * (d_latent - proj * zhat);
      }
      for (Eigen::Index r = 0; r < d_latent.rows(); ++r) {
        for (Eigen::Index k = 0; k < d_latent.cols(); ++k) *out++ = d_latent(r, k);
      }
    } else if (s.kind == SliceKind::kLogBeta) {
      *out = mg.d_log_beta + 1.0;
    } else if (s.kind == SliceKind::kLogGamma) {
      *out = mg.d_log_gamma[static_cast<std::size_t>(s.factor)] + d_log_gamma_prior[static_cast<std::size_t>(s.factor)];
    } else if (s.kind == SliceKind::kLogW) {
      for (Eigen::Index d = 0; d < mg.d_log_w.size(); ++d) {
        out[d] = mg.d_log_w[d] + (w_sd > 0 ? std::log(work_.hyper.w[d]) / (w_sd * w_sd) : 0.0);
      }
    } else if (s.kind == SliceKind::kLogAlpha) {
      for (int k = 0; k < 4; ++k) out[k] = lambda * d_log_alpha[k] + (alpha_prior ? 1.0 : 0.0);
    }
  }
}

void MfgpObjective::EvaluateSparse(const std::vector<MatrixXd>& points, const std::vector<KernelType>& kernels,
                                   Eigen::VectorXd* gradient, ObjectiveTerms* t) const {
  const ModelConfig& c = work_.config;
  const std::size_t m = c.factors.size();
  Collective* collective = shared_ ? share_.collective : nullptr;
  const bool root = collective == nullptr || collective->root();
  const bool want = gradient != nullptr;
  const int clips = static_cast<int>(work_.data.clips.size());
  std::vector<MatrixXd> own_points;
  if (shared_) {
    own_points.resize(m);
    for (std::size_t f = 0; f < m; ++f) own_points[f] = points[f].middleRows(first_row_, rows_);
  }
  sparse_mapping_.Evaluate(c.approximation.type, shared_ ? own_y_ : work_.data.y, shared_ ? own_points : points,
                           blocks_, clips, work_.inducing, kernels, work_.hyper.gamma, work_.hyper.beta, work_.hyper.w,
                           want, root, &mapping_parts_, &mapping_root_, &jitter_, collective);
  const bool gpdm = c.dynamics.type == DynamicsType::kGpdm;
  const double lambda = work_.DynamicsWeight();
  if (gpdm) {
    sparse_gpdm_.Evaluate(c.approximation.type, points[static_cast<std::size_t>(c.ContentFactor())], own_clips_, clips,
                          work_.dynamics_inducing, work_.hyper.alpha, want, root, &dynamics_parts_, &dynamics_root_,
                          &jitter_, collective);
  }
  // One term per clip and one for the statistics (the root's), summed by SplitSum so that the bits
  // do not depend on the split: the two values, then every shared slice's entries; a clip's own
  // entries (its latents) travel as they are, in the gradient itself.
  std::vector<std::size_t> segments = {2};
  if (want) {
    for (std::size_t k = 0; k < shared_slice_.size(); ++k) {
      if (shared_slice_[k]) segments.push_back(static_cast<std::size_t>(layout_.slices()[k].size));
    }
    gradient->setZero(layout_.size());
  }
  sum_.Reset(segments, clips + 1);
  for (std::size_t b = 0; b < own_clips_.size(); ++b) {
    double* term = sum_.NewTerm();
    term[0] = mapping_parts_[b].value;
    term[1] = gpdm ? lambda * dynamics_parts_[b].value : 0.0;
    if (want)
      AssembleSparse(static_cast<int>(b), mapping_parts_[b].grad, gpdm ? &dynamics_parts_[b] : nullptr, term + 2,
                     gradient);
  }
  if (root) {
    double* term = sum_.NewTerm();
    term[0] = mapping_root_.value;
    term[1] = gpdm ? lambda * dynamics_root_.value : 0.0;
    if (want) AssembleSparse(-1, mapping_root_.grad, gpdm ? &dynamics_root_ : nullptr, term + 2, nullptr);
  }
  totals_.resize(sum_.size());
  sum_.Finish(collective, /*all=*/false, totals_.data(), want ? gradient->data() : nullptr,
              want ? static_cast<std::size_t>(gradient->size()) : 0);
  t->mapping = totals_[0];
  t->dynamics = totals_[1];
  if (!want) return;
  const double* in = totals_.data() + 2;
  for (std::size_t k = 0; k < shared_slice_.size(); ++k) {
    if (!shared_slice_[k]) continue;
    const Slice& s = layout_.slices()[k];
    std::copy(in, in + s.size, gradient->data() + s.offset);
    in += s.size;
  }
}

void MfgpObjective::AssembleSparse(int block, const MappingGradient& mg, const DynamicsPart* dynamics, double* shared,
                                   Eigen::VectorXd* own) const {
  const ModelConfig& c = work_.config;
  const int content = c.ContentFactor();
  const double lambda = work_.DynamicsWeight();
  const std::vector<Slice>& slices = layout_.slices();
  for (std::size_t k = 0; k < slices.size(); ++k) {
    const Slice& s = slices[k];
    double* out = shared_slice_[k] ? shared : (own != nullptr ? own->data() + s.offset : nullptr);
    if (shared_slice_[k]) shared += s.size;
    switch (s.kind) {
      case SliceKind::kPhase: {
        if (block < 0) break;
        // The clip's two phase entries [theta0_c, dtheta_c] (dynamics.h CircleBackprop).
        const int clip = first_clip_ + block;
        const ClipRows& rows = work_.data.clips[static_cast<std::size_t>(clip)];
        const ClipPhase& ph = work_.phases[static_cast<std::size_t>(clip)];
        ClipRows local = rows;
        local.start = 0;
        CircleBackprop({ph.theta0}, {ph.dtheta}, {local}, mg.d_points[static_cast<std::size_t>(s.factor)],
                       out + 2 * clip);
        out[2 * clip + 1] /= PhaseScale(c, rows);
        break;
      }
      case SliceKind::kFactor: {
        if (block < 0) break;
        const std::size_t f = static_cast<std::size_t>(s.factor);
        MatrixXd d = mg.d_points[f];
        if (static_cast<int>(f) == content && dynamics != nullptr) d += lambda * dynamics->dx;
        const FactorState& fs = work_.factors[f];
        const Eigen::Index cols = fs.latent.cols();
        const int start = own_clips_[static_cast<std::size_t>(block)].start;
        for (Eigen::Index r = 0; r < d.rows(); ++r) {
          // Tied factors: a value's gradient is the sum over its points.
          const Eigen::Index row =
              shared_slice_[k] ? fs.index[static_cast<std::size_t>(start + r)] : static_cast<Eigen::Index>(start + r);
          for (Eigen::Index j = 0; j < cols; ++j) out[row * cols + j] += d(r, j);
        }
        break;
      }
      case SliceKind::kLogBeta:
        *out = mg.d_log_beta;
        break;
      case SliceKind::kLogGamma:
        *out = mg.d_log_gamma[static_cast<std::size_t>(s.factor)];
        break;
      case SliceKind::kLogW:
        for (Eigen::Index d = 0; d < mg.d_log_w.size(); ++d) out[d] = mg.d_log_w[d];
        break;
      case SliceKind::kLogAlpha:
        if (dynamics != nullptr) {
          for (int a = 0; a < 4; ++a) out[a] = lambda * dynamics->d_log_alpha[a];
        }
        break;
      case SliceKind::kInducing:
        for (const MatrixXd& du : mg.d_inducing) {
          for (Eigen::Index r = 0; r < du.rows(); ++r) {
            for (Eigen::Index j = 0; j < du.cols(); ++j) *out++ = du(r, j);
          }
        }
        break;
      case SliceKind::kDynamicsInducing:
        if (dynamics != nullptr) {
          for (Eigen::Index r = 0; r < dynamics->dz.rows(); ++r) {
            for (Eigen::Index j = 0; j < dynamics->dz.cols(); ++j) *out++ = lambda * dynamics->dz(r, j);
          }
        }
        break;
    }
  }
}

void MfgpObjective::AddPriorsAndGauge(const std::vector<double>& d_log_gamma_prior, const Eigen::VectorXd& p,
                                      Eigen::VectorXd* gradient) const {
  const ModelConfig& c = work_.config;
  const double w_sd = c.priors.w_log_sd;
  const bool alpha_prior =
      c.dynamics.type == DynamicsType::kGpdm && c.dynamics.learn_alpha && c.dynamics.alpha_inverse_prior;
  for (const Slice& s : layout_.slices()) {
    double* out = gradient->data() + s.offset;
    if (s.kind == SliceKind::kLogBeta) {
      *out += 1.0;
    } else if (s.kind == SliceKind::kLogGamma) {
      *out += d_log_gamma_prior[static_cast<std::size_t>(s.factor)];
    } else if (s.kind == SliceKind::kLogW) {
      if (w_sd > 0) {
        for (Eigen::Index d = 0; d < work_.hyper.w.size(); ++d) out[d] += std::log(work_.hyper.w[d]) / (w_sd * w_sd);
      }
    } else if (s.kind == SliceKind::kLogAlpha) {
      if (alpha_prior) {
        for (int k = 0; k < 4; ++k) out[k] += 1.0;
      }
    } else if (s.kind == SliceKind::kFactor &&
               c.factors[static_cast<std::size_t>(s.factor)].kernel == KernelType::kLinear) {
      // Gauge s = a z / |z| (a = sqrt(V)): dL/dz = (a/|z|) (g - (g . zhat) zhat), row-major z.
      const FactorState& fs = work_.factors[static_cast<std::size_t>(s.factor)];
      using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      Eigen::Map<const RowMajor> z(p.data() + s.offset, fs.latent.rows(), fs.latent.cols());
      Eigen::Map<RowMajor> g(out, fs.latent.rows(), fs.latent.cols());
      const double norm = z.norm();
      const double a = std::sqrt(static_cast<double>(fs.latent.rows()));
      const RowMajor zhat = z / norm;
      const double proj = g.cwiseProduct(zhat).sum();
      g = (a / norm) * (g - proj * zhat);
    }
  }
}

}  // namespace mfgp::model
