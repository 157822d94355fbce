#include "eval/variance_scale.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/text.h"
#include "mocap/features.h"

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

std::string Fixed(double v, int digits) { return StringPrintf("%.*f", digits, v); }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string FactorMedians(const Eigen::VectorXd& s) {
  std::vector<double> all(s.data(), s.data() + s.size());
  if (s.size() != mocap::kNumFeatures) return Fixed(Median(all), 2);
  const auto part = [&](int first, int count) {
    return Fixed(Median(std::vector<double>(all.begin() + first, all.begin() + first + count)), 2);
  };
  const int a = mocap::kNumAngleFeatures;
  return part(0, a) + " / " + part(a, a) + " / " + part(2 * a, mocap::kNumFeatures - 2 * a);
}

nlohmann::ordered_json CalibrationJson(const Calibration& c) { return {{"coverage2", c.coverage2}, {"nlpd", c.nlpd}}; }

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
  const auto add = [](Calibration* sum, const Calibration& c) {
    sum->coverage2 += c.coverage2;
    sum->nlpd += c.nlpd;
  };
  const auto divide = [](Calibration* sum, std::size_t n) {
    sum->coverage2 /= static_cast<double>(n);
    sum->nlpd /= static_cast<double>(n);
  };
  CrossFitted out;
  out.average_before = out.average_after = Calibration{0.0, 0.0};
  for (std::size_t i = 0; i < clips.size(); ++i) {
    if (clips[i].empty()) {
      throw Error(ErrorKind::kUsage, "", "cross-fitting: clip " + std::to_string(i) + " has no case");
    }
    const Eigen::VectorXd scale = FitVarianceScale(clips, static_cast<int>(i));
    const Eigen::VectorXd none = Eigen::VectorXd::Ones(scale.size());
    Calibration before{0.0, 0.0}, after{0.0, 0.0};  // means over the clip's cases
    for (const CaseResult& c : clips[i]) {
      add(&before, ScaledCalibration(c, none));
      add(&after, ScaledCalibration(c, scale));
    }
    divide(&before, clips[i].size());
    divide(&after, clips[i].size());
    out.before.push_back(before);
    out.after.push_back(after);
    add(&out.average_before, before);
    add(&out.average_after, after);
  }
  divide(&out.average_before, clips.size());
  divide(&out.average_after, clips.size());
  return out;
}

std::vector<ScaleFit> FitScales(const std::vector<std::string>& columns, const std::vector<TestClip>& clips,
                                std::vector<std::vector<std::vector<CaseResult>>> model_cases,
                                const std::string& fitted_on) {
  if (model_cases.size() != columns.size()) throw Error(ErrorKind::kUsage, "", "one case list per model column");
  std::vector<ScaleFit> fits;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    ScaleFit fit;
    fit.column = columns[k];
    std::vector<ClipCases> per_clip;
    for (std::size_t i = 0; i < clips.size() && i < model_cases[k].size(); ++i) {
      if (clips[i].missing) continue;
      for (const CaseResult& r : model_cases[k][i]) fit.scale.values += static_cast<long>(r.truth.rows());
      per_clip.push_back(std::move(model_cases[k][i]));  // moved, not copied
      fit.clips.push_back(clips[i].name);
    }
    fit.cross = CrossFit(per_clip);
    fit.scale.factors = FitVarianceScale(per_clip);
    fit.scale.fitted_on = fitted_on;
    fits.push_back(std::move(fit));
  }
  return fits;
}

std::string FormatScaleFits(const std::vector<ScaleFit>& fits, const Table& table,
                            const std::vector<std::string>& written_to) {
  std::ostringstream md;
  md << "\n## Variance scale fitted on these clips (within 2 sd / NLPD)\n\n"
     << "Each model's predictive variance times one factor per feature, the factor fitted by maximum likelihood on "
        "every clip above. Leave one clip out: each clip scored with the factors fitted on the other clips only.\n\n"
     << "| column | as predicted | leave one clip out | factors, median: angles / velocities / root | written to |\n"
     << "| --- | --- | --- | --- | --- |\n";
  for (std::size_t k = 0; k < fits.size(); ++k) {
    const CrossFitted& c = fits[k].cross;
    md << "| " << fits[k].column << " | " << Fixed(c.average_before.coverage2, 2) << " / "
       << Fixed(c.average_before.nlpd, 3) << " | " << Fixed(c.average_after.coverage2, 2) << " / "
       << Fixed(c.average_after.nlpd, 3) << " | " << FactorMedians(fits[k].scale.factors) << " | "
       << (k < written_to.size() ? written_to[k] : "") << " |\n";
  }
  for (const std::string& b : table.baselines) {
    const auto it = table.average.find(b);
    if (it == table.average.end() || !(it->second.nlpd == it->second.nlpd)) continue;  // no variance
    md << "| " << b << " (baseline) | " << Fixed(it->second.coverage2, 2) << " / " << Fixed(it->second.nlpd, 3)
       << " | | | |\n";
  }
  return md.str();
}

nlohmann::ordered_json ScaleFitsToJson(const std::vector<ScaleFit>& fits, const std::vector<std::string>& feature_names,
                                       const std::vector<std::string>& written_to) {
  nlohmann::ordered_json models = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < fits.size(); ++k) {
    const ScaleFit& f = fits[k];
    nlohmann::ordered_json m;
    m["column"] = f.column;
    m["written_to"] = k < written_to.size() ? written_to[k] : "";
    m["fitted_on"] = f.scale.fitted_on;
    m["values_per_feature"] = f.scale.values;
    m["average"] = {{"before", CalibrationJson(f.cross.average_before)},
                    {"leave_one_clip_out", CalibrationJson(f.cross.average_after)}};
    m["clips"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < f.clips.size(); ++i) {
      m["clips"].push_back({{"clip", f.clips[i]},
                            {"before", CalibrationJson(f.cross.before[i])},
                            {"leave_one_clip_out", CalibrationJson(f.cross.after[i])}});
    }
    m["factors"] = nlohmann::ordered_json::object();
    for (std::size_t d = 0; d < feature_names.size() && static_cast<Eigen::Index>(d) < f.scale.factors.size(); ++d) {
      m["factors"][feature_names[d]] = f.scale.factors[static_cast<Eigen::Index>(d)];
    }
    models.push_back(m);
  }
  return models;
}

}  // namespace mfgp::eval
