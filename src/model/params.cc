#include "model/params.h"

#include <algorithm>
#include <cmath>

namespace mfgp::model {

double PhaseScale(const ModelConfig& config, const ClipRows& clip) {
  return config.dynamics.phase == PhaseMethod::kPeriod ? std::max(1.0, static_cast<double>(clip.length - 1)) : 1.0;
}

ParameterLayout::ParameterLayout(const Model& model) {
  const ModelConfig& c = model.config;
  auto add = [&](SliceKind kind, const std::string& name, int size, int factor) {
    slices_.push_back({name, size_, size, factor, kind});
    size_ += size;
  };
  const int content = c.ContentFactor();
  for (std::size_t f = 0; f < c.factors.size(); ++f) {
    if (static_cast<int>(f) == content && c.dynamics.type == DynamicsType::kCdm) {
      add(SliceKind::kPhase, "phase", 2 * static_cast<int>(model.phases.size()), static_cast<int>(f));
    } else {
      add(SliceKind::kFactor, "factor:" + c.factors[f].name, static_cast<int>(model.factors[f].latent.size()),
          static_cast<int>(f));
    }
  }
  if (c.learn_beta) add(SliceKind::kLogBeta, "log_beta", 1, -1);
  for (std::size_t f = 0; f < c.factors.size(); ++f) {
    if (c.factors[f].kernel == KernelType::kRbf && c.factors[f].learn_gamma) {
      add(SliceKind::kLogGamma, "log_gamma:" + c.factors[f].name, 1, static_cast<int>(f));
    }
  }
  add(SliceKind::kLogW, "log_w", static_cast<int>(model.hyper.w.size()), -1);
  if (c.dynamics.type == DynamicsType::kGpdm && c.dynamics.learn_alpha) add(SliceKind::kLogAlpha, "log_alpha", 4, -1);
  if (c.approximation.sparse() && c.approximation.learn_inducing) {
    int total = 0;
    for (const Eigen::MatrixXd& u : model.inducing) total += static_cast<int>(u.size());
    add(SliceKind::kInducing, "inducing", total, -1);
    if (model.dynamics_inducing.size() > 0) {
      add(SliceKind::kDynamicsInducing, "dynamics_inducing", static_cast<int>(model.dynamics_inducing.size()), -1);
    }
  }
}

const Slice& ParameterLayout::SliceAt(int i) const {
  for (const Slice& s : slices_) {
    if (i >= s.offset && i < s.offset + s.size) return s;
  }
  return slices_.back();
}

int ParameterLayout::Offset(const std::string& name) const {
  for (const Slice& s : slices_) {
    if (s.name == name) return s.offset;
  }
  return -1;
}

namespace {
// Row-major copy of a matrix into / out of the flat vector.
void ToFlat(const Eigen::MatrixXd& m, double* out) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index k = 0; k < m.cols(); ++k) *out++ = m(r, k);
  }
}
void FromFlat(const double* in, Eigen::MatrixXd* m) {
  for (Eigen::Index r = 0; r < m->rows(); ++r) {
    for (Eigen::Index k = 0; k < m->cols(); ++k) (*m)(r, k) = *in++;
  }
}
}  // namespace

Eigen::VectorXd ParameterLayout::Pack(const Model& model) const {
  Eigen::VectorXd p(size_);
  for (const Slice& s : slices_) {
    double* out = p.data() + s.offset;
    if (s.kind == SliceKind::kPhase) {
      for (std::size_t c = 0; c < model.phases.size(); ++c) {
        *out++ = model.phases[c].theta0;
        *out++ = model.phases[c].dtheta * PhaseScale(model.config, model.data.clips[c]);
      }
    } else if (s.kind == SliceKind::kFactor) {
      ToFlat(model.factors[static_cast<std::size_t>(s.factor)].latent, out);
    } else if (s.kind == SliceKind::kLogBeta) {
      *out = std::log(model.hyper.beta);
    } else if (s.kind == SliceKind::kLogGamma) {
      *out = std::log(model.hyper.gamma[static_cast<std::size_t>(s.factor)]);
    } else if (s.kind == SliceKind::kLogW) {
      for (Eigen::Index d = 0; d < model.hyper.w.size(); ++d) out[d] = std::log(model.hyper.w[d]);
    } else if (s.kind == SliceKind::kLogAlpha) {
      for (int k = 0; k < 4; ++k) out[k] = std::log(model.hyper.alpha[k]);
    } else if (s.kind == SliceKind::kInducing) {
      for (const Eigen::MatrixXd& u : model.inducing) {
        ToFlat(u, out);
        out += u.size();
      }
    } else if (s.kind == SliceKind::kDynamicsInducing) {
      ToFlat(model.dynamics_inducing, out);
    }
  }
  return p;
}

void ParameterLayout::Unpack(const Eigen::VectorXd& p, Model* model) const {
  for (const Slice& s : slices_) {
    const double* in = p.data() + s.offset;
    if (s.kind == SliceKind::kPhase) {
      for (std::size_t c = 0; c < model->phases.size(); ++c) {
        model->phases[c].theta0 = *in++;
        model->phases[c].dtheta = *in++ / PhaseScale(model->config, model->data.clips[c]);
      }
    } else if (s.kind == SliceKind::kFactor) {
      FactorState& f = model->factors[static_cast<std::size_t>(s.factor)];
      FromFlat(in, &f.latent);
      if (model->config.factors[static_cast<std::size_t>(s.factor)].kernel == KernelType::kLinear) {
        NormaliseGauge(&f.latent);
      }
    } else if (s.kind == SliceKind::kLogBeta) {
      model->hyper.beta = std::exp(*in);
    } else if (s.kind == SliceKind::kLogGamma) {
      model->hyper.gamma[static_cast<std::size_t>(s.factor)] = std::exp(*in);
    } else if (s.kind == SliceKind::kLogW) {
      for (Eigen::Index d = 0; d < model->hyper.w.size(); ++d) model->hyper.w[d] = std::exp(in[d]);
    } else if (s.kind == SliceKind::kLogAlpha) {
      for (int k = 0; k < 4; ++k) model->hyper.alpha[k] = std::exp(in[k]);
    } else if (s.kind == SliceKind::kInducing) {
      for (Eigen::MatrixXd& u : model->inducing) {
        FromFlat(in, &u);
        in += u.size();
      }
    } else if (s.kind == SliceKind::kDynamicsInducing) {
      FromFlat(in, &model->dynamics_inducing);
    }
  }
}

}  // namespace mfgp::model
