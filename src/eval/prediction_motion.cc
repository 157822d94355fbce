#include "eval/prediction_motion.h"

#include <string>

#include "core/error.h"

namespace mfgp::eval {

PredictionMotions MakePredictionMotions(const mocap::Skeleton& skeleton, const mocap::EncodedClip& clip,
                                        const CaseSpec& c, const Eigen::MatrixXd& predicted_raw, double frame_time) {
  const Eigen::Index end = c.start + c.given + c.predict;  // rows used
  if (c.start < 0 || c.given < 1 || c.predict < 1 || end > clip.features.rows()) {
    throw Error(ErrorKind::kInternal, "", "the prediction case leaves the clip");
  }
  if (predicted_raw.rows() != c.predict || predicted_raw.cols() != clip.features.cols()) {
    throw Error(ErrorKind::kInternal, "",
                "the prediction has " + std::to_string(predicted_raw.rows()) + " x " +
                    std::to_string(predicted_raw.cols()) + " values, the case needs " + std::to_string(c.predict) +
                    " x " + std::to_string(clip.features.cols()));
  }
  // Rows 0 .. end - 1 decode to frames 0 .. end (row r is frame r + 1); the case's rows are the
  // frames start + 1 .. end.
  Eigen::MatrixXd rows = clip.features.topRows(end);
  const mocap::Motion truth = mocap::DecodeFeatures(skeleton, rows, clip.start, frame_time);
  rows.bottomRows(c.predict) = predicted_raw;
  const mocap::Motion predicted = mocap::DecodeFeatures(skeleton, rows, clip.start, frame_time);
  PredictionMotions out;
  out.truth = mocap::FrameRange(truth, c.start + 1, static_cast<int>(end));
  out.predicted = mocap::FrameRange(predicted, c.start + 1, static_cast<int>(end));
  return out;
}

}  // namespace mfgp::eval
