// Variance scaling: a per-feature factor on a model's predictive variance, fitted on held-out clips
// by maximum likelihood ("std scaling", Levi, Gispan, Giladi & Fetaya 2019, "Evaluating and
// calibrating uncertainty prediction in regression tasks"; "sigma scaling", Laves, Ihler, Fast,
// Kahrs & Ortmaier 2020). For feature d with predicted values (m_i, v_i) and truths y_i,
//   s_d = argmin_s sum_i [1/2 log(2 pi s v_i) + (y_i - m_i)^2 / (2 s v_i)] = mean_i (y_i - m_i)^2 / v_i,
// clamped to [kMinScale, kMaxScale]. The mean prediction is unchanged, so every RMS is too; only
// the coverage and the NLPD move. s_d does not depend on the normalisation the values are in
// (an affine change per feature scales (y - m)^2 and v alike).
//
// Why (docs/results.md, "Predictive uncertainty"): on clips of new subjects every model's variance
// is too narrow on the joint angles (a new subject's posture differs from every training subject's)
// and too wide on their velocities; one factor per feature fixes the shape, and fitted on the
// validation clips it lowers every model's NLPD on the Table 1 clips it never saw.
//
// The fit is scored honestly by leave-one-clip-out cross-fitting: each clip's cases are scored
// with the factors fitted on every other clip's, never on its own.
#pragma once

#include <vector>

#include "eval/protocol.h"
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

}  // namespace mfgp::eval
