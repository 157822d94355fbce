#include "analysis/gait_mode.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "mocap/kinematics.h"

namespace mfgp::analysis {

const char* GaitModeName(GaitMode m) { return m == GaitMode::kRun ? "run" : "walk"; }

double VaultCorrelation(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const GaitModeOptions& o) {
  const int left = skeleton.BoneIndex(o.ankles[0]), right = skeleton.BoneIndex(o.ankles[1]);
  const int root = skeleton.BoneIndex(o.root);
  if (left < 0 || right < 0 || root < 0) {
    throw Error(ErrorKind::kUsage, "",
                std::string("the gait mode needs the bones ") + o.ankles[0] + ", " + o.ankles[1] + " and " + o.root);
  }
  const int n = motion.num_frames();
  if (n < 3) throw Error(ErrorKind::kUsage, "", "the gait mode needs at least 3 frames");
  const mocap::JointTrajectories j = mocap::ComputeJointTrajectories(skeleton, motion);
  Eigen::VectorXd height(n), apart(n);
  for (int t = 0; t < n; ++t) {
    height[t] = j.start(t, 3 * root + 1);
    apart[t] =
        std::hypot(j.start(t, 3 * left) - j.start(t, 3 * right), j.start(t, 3 * left + 2) - j.start(t, 3 * right + 2));
  }
  const int half = o.detrend > 0 ? static_cast<int>(std::lround(0.5 * o.detrend / motion.frame_time)) : 0;
  const auto detrend = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd out = v;
    for (int t = 0; half > 0 && t < n; ++t) {
      const int a = std::max(0, t - half), b = std::min(n - 1, t + half);
      out[t] = v[t] - v.segment(a, b - a + 1).mean();
    }
    return Eigen::VectorXd(out.array() - out.mean());
  };
  const Eigen::VectorXd h = detrend(height), d = detrend(apart);
  const double denom = std::sqrt(h.squaredNorm() * d.squaredNorm());
  return denom > 0.0 ? h.dot(d) / denom : 0.0;
}

GaitMode GaitModeOf(double vault_correlation) { return vault_correlation > 0.0 ? GaitMode::kRun : GaitMode::kWalk; }

GaitMode ClassifyGait(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const GaitModeOptions& o) {
  return GaitModeOf(VaultCorrelation(skeleton, motion, o));
}

}  // namespace mfgp::analysis
