// A prediction case as motions (mfgp-predict clip --bvh): the given frames followed by the
// predicted ones, and the given frames followed by the true ones, both decoded from 89-D feature
// rows the same way (mocap/features.h DecodeFeatures) from the clip's own start, so they are equal
// on the given frames and the prediction continues from the last given frame: its root position
// integrates the predicted root velocity from there.
#pragma once

#include <Eigen/Core>

#include "eval/protocol.h"
#include "mocap/features.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::eval {

struct PredictionMotions {
  mocap::Motion predicted;  // c.given + c.predict frames: feature rows c.start .. c.start + given + predict - 1
  mocap::Motion truth;      // the same frames of the clip itself
};

// `clip`: the whole clip's encoded features (raw units) and start state; `predicted_raw`:
// c.predict x 89 predicted rows in raw units. Error(kUsage) when the case leaves the clip or the
// shapes disagree.
PredictionMotions MakePredictionMotions(const mocap::Skeleton& skeleton, const mocap::EncodedClip& clip,
                                        const CaseSpec& c, const Eigen::MatrixXd& predicted_raw, double frame_time);

}  // namespace mfgp::eval
