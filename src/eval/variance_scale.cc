#include "eval/variance_scale.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace mfgp::eval {

namespace {

void CheckCase(const CaseResult& c, Eigen::Index dims) {
  if (c.variance.size() == 0) throw Error(ErrorKind::kUsage, "", "variance scaling needs a predictive variance");
  if (c.predicted.rows() != c.truth.rows() || c.predicted.cols() != c.truth.cols() ||
      c.variance.rows() != c.truth.rows() || c.variance.cols() != c.truth.cols() || c.truth.cols() != dims) {
    throw Error(ErrorKind::kUsage, "", "variance scaling: the cases' shapes differ");
  }
  if (!(c.variance.array() > 0.0).all()) {
    throw Error(ErrorKind::kUsage, "", "variance scaling: a predictive variance is not positive");
  }
}

}  // namespace

Eigen::VectorXd FitVarianceScale(const std::vector<ClipCases>& clips, int left_out) {
  Eigen::Index dims = -1;
  for (const ClipCases& cases : clips) {
    if (!cases.empty()) dims = cases.front().truth.cols();
  }
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(std::max<Eigen::Index>(dims, 0));
  double rows = 0;
  for (std::size_t i = 0; i < clips.size(); ++i) {
    if (static_cast<int>(i) == left_out) continue;
    for (const CaseResult& c : clips[i]) {
      CheckCase(c, dims);
      // s_d = mean (y - m)^2 / v: the maximum-likelihood factor [Levi et al. 2019, sec. 4]
      sum += ((c.truth - c.predicted).array().square() / c.variance.array()).colwise().sum().matrix().transpose();
      rows += static_cast<double>(c.truth.rows());
    }
  }
  if (rows == 0) throw Error(ErrorKind::kUsage, "", "variance scaling: no case to fit on");
  return (sum / rows).cwiseMax(kMinVarianceScale).cwiseMin(kMaxVarianceScale);
}

Calibration ScaledCalibration(const CaseResult& c, const Eigen::VectorXd& scale) {
  CheckCase(c, scale.size());
  const Eigen::MatrixXd v = (c.variance.array().rowwise() * scale.transpose().array()).matrix();
  return Calibrate(c.predicted, v, c.truth);
}

CrossFitted CrossFit(const std::vector<ClipCases>& clips) {
  if (clips.size() < 2) throw Error(ErrorKind::kUsage, "", "cross-fitting needs at least 2 clips");
  CrossFitted out;
  out.average_before = out.average_after = Calibration{0.0, 0.0};
  for (std::size_t i = 0; i < clips.size(); ++i) {
    if (clips[i].empty())
      throw Error(ErrorKind::kUsage, "", "cross-fitting: clip " + std::to_string(i) + " has no case");
    const Eigen::VectorXd scale = FitVarianceScale(clips, static_cast<int>(i));
    const Eigen::VectorXd none = Eigen::VectorXd::Ones(scale.size());
    Calibration before{0.0, 0.0}, after{0.0, 0.0};
    for (const CaseResult& c : clips[i]) {
      const Calibration b = ScaledCalibration(c, none), a = ScaledCalibration(c, scale);
      before.coverage2 += b.coverage2;
      before.nlpd += b.nlpd;
      after.coverage2 += a.coverage2;
      after.nlpd += a.nlpd;
    }
    const double n = static_cast<double>(clips[i].size());
    for (Calibration* x : {&before, &after}) {
      x->coverage2 /= n;
      x->nlpd /= n;
    }
    out.before.push_back(before);
    out.after.push_back(after);
    out.average_before.coverage2 += before.coverage2;
    out.average_before.nlpd += before.nlpd;
    out.average_after.coverage2 += after.coverage2;
    out.average_after.nlpd += after.nlpd;
  }
  const double n = static_cast<double>(clips.size());
  for (Calibration* x : {&out.average_before, &out.average_after}) {
    x->coverage2 /= n;
    x->nlpd /= n;
  }
  return out;
}

}  // namespace mfgp::eval
