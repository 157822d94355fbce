// Variance scaling: a per-feature factor on a model's predictive variance, fitted on held-out clips
// by maximum likelihood ("std scaling", Levi, Gispan, Giladi & Fetaya 2019, "Evaluating and
// calibrating uncertainty prediction in regression tasks"; "sigma scaling", Laves, Ihler, Fast,
// Kahrs & Ortmaier 2020). For feature d with predicted values (m_i, v_i) and truths y_i,
//   s_d = argmin_s sum_i [1/2 log(2 pi s v_i) + (y_i - m_i)^2 / (2 s v_i)] = mean_i (y_i - m_i)^2 / v_i,
// clamped to [kMinScale, kMaxScale]. The mean prediction is unchanged, so every RMS is too; only
// the coverage and the NLPD move. s_d does not depend on the normalisation the values are in
// (an affine change per feature scales (y - m)^2 and v alike).
//
// Why (docs/results.md, "The variance scale"): on clips of new subjects most models' variance is
// too narrow on the joint angles (a new subject's posture differs from every training subject's),
// the GPDM family's too wide on their velocities; one factor per feature fixes the shape, and
// fitted on the validation clips it lowers every model's NLPD on the Table 1 clips it never saw.
//
// The fit is scored honestly by leave-one-clip-out cross-fitting: each clip's cases are scored
// with the factors fitted on every other clip's, never on its own.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/experiment.h"
#include "eval/protocol.h"
#include "eval/table.h"
#include "model/ensemble.h"

namespace mfgp::eval {

inline constexpr double kMinVarianceScale = 1e-3;
inline constexpr double kMaxVarianceScale = 1e3;

// The cases of one clip (one for the long protocol, several for the short), each with predicted,
// truth and variance of one shape (predict x D).
using ClipCases = std::vector<CaseResult>;

// s_d over every case of every clip in `clips` except `left_out` (-1: none). Error(kUsage) when no
// case is left, a case has no variance, the shapes differ, or a variance is not positive.
Eigen::VectorXd FitVarianceScale(const std::vector<ClipCases>& clips, int left_out = -1);

// The calibration (protocol.h) of one case with its variance multiplied by `scale` per feature.
Calibration ScaledCalibration(const CaseResult& c, const Eigen::VectorXd& scale);

struct CrossFitted {
  std::vector<Calibration> before;            // per clip: as predicted (the mean over its cases)
  std::vector<Calibration> after;             // per clip: with the factors fitted on the other clips
  Calibration average_before, average_after;  // means over the clips
};
// Leave-one-clip-out: needs at least 2 clips.
CrossFitted CrossFit(const std::vector<ClipCases>& clips);

// One model column's fit on a table's clips (mfgp-predict table --fit-variance-scale).
struct ScaleFit {
  std::string column;
  model::VarianceScale scale;      // fitted on every present clip; fitted_on as given
  CrossFitted cross;               // its leave-one-clip-out score
  std::vector<std::string> clips;  // the present clips, in the table's order
};
// For every model column of a RunTable (its column names, clips and model_cases, taken over): the
// scale and its cross-fitted score.
std::vector<ScaleFit> FitScales(const std::vector<std::string>& columns, const std::vector<TestClip>& clips,
                                std::vector<std::vector<std::vector<CaseResult>>> model_cases,
                                const std::string& fitted_on);
// The Markdown section "Variance scale fitted on these clips": per column the coverage and NLPD as
// predicted and leaving one clip out, the factors' medians over the angles, their velocities and
// the root's velocities (89-D layout; over every feature otherwise) and `written_to`; then the
// baselines' calibration from `table`.
std::string FormatScaleFits(const std::vector<ScaleFit>& fits, const Table& table,
                            const std::vector<std::string>& written_to);
// Per column: the file written, the values per feature, the factors by feature name and the
// calibration before and leaving one clip out, per clip and on average.
nlohmann::ordered_json ScaleFitsToJson(const std::vector<ScaleFit>& fits, const std::vector<std::string>& feature_names,
                                       const std::vector<std::string>& written_to);

}  // namespace mfgp::eval
