// Foot contacts of a generated motion, learned from its model's training clips.
//
// A generated motion cannot say itself when a foot is down: a foot that slides is exactly what a
// detector that asks "low and slow?" misses, and a foot that swings low over the floor (a shuffling
// gait) is what "low?" alone mistakes for a contact. Captured motion can: a planted foot there
// does not slide, so the foot lock's own detector (DetectContacts, low and slow) labels it
// reliably. So the labels come from the training clips and are carried to the new motion by the
// model itself:
// 1. Labels: every training clip's feature rows decoded on `skeleton` (mocap::DecodeFeatures; row r
//    is frame r + 1) and labelled per leg by DetectContacts: c_r in {0, 1}.
// 2. Regression: the mapping GP's posterior mean of the labels at the generated rows' inputs, with
//    the model's own kernel and noise, as one more output [WFH07 eq. 6]:
//      p(x*) = 1/2 + k(x*, X) (K + beta^-1 I)^-1 (c - 1/2)
//    (a sparse model through its inducing points, as its mapping). The label is centred on 1/2 so
//    that far from the training data the figure falls back to "don't know".
// 3. A leg is down at a frame when p > 1/2 (frame f takes row max(f - 1, 0)).
// 4. And, once the motion is decoded (DropRaisedContacts), when its lowest foot point is within
//    `max_height` of the local ground: far from the learned styles the regression can say "down"
//    for a foot in the air.
// 5. And where the foot has stopped next to a learned contact (ExtendToStill): the regression's
//    timing comes from the training clips' phase, so at a new style a foot can land a few frames
//    before its learned contact starts (or stay down after it ends); those adjacent frames where
//    the leg's lowest foot point is low and still count as down too, so the lock pins the foot
//    from when it has stopped.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "analysis/motion_checks.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "model/model.h"
#include "synth/foot_lock.h"
#include "synth/synthesis.h"

namespace mfgp::synth {

struct LearnedContacts {
  Eigen::MatrixXd labels;             // N x 2: the training rows' labels (0 / 1), left and right leg
  Eigen::MatrixXd probability;        // frames x 2: p at the generated frames
  LegContactMask down;                // p > 1/2
  double label_fraction[2] = {0, 0};  // of training rows with the leg down
  double down_fraction[2] = {0, 0};   // of generated frames with the leg down (after step 4)
  int raised = 0;                     // (frame, leg) flags step 4 cleared
  int extended = 0;                   // (frame, leg) flags step 5 set
};

// Every training clip's feature rows (model.data.clips order) decoded on `skeleton`
// (mocap::DecodeFeatures at the model's frame time; row r of a clip is frame r + 1). Error(kModel)
// when the model's outputs are not the 89-D feature.
std::vector<mocap::Motion> DecodeTrainingClips(const model::Model& model, const mocap::Skeleton& skeleton);

// Error(kModel) when the model's outputs are not the 89-D feature or the skeleton lacks the legs.
LearnedContacts LearnContacts(const model::Model& model, const mocap::Skeleton& skeleton, const Synthesis& synthesis,
                              const FootLockOptions& options = {});

// Step 4: clears the flags of frames where the leg's lowest foot point (analysis::LegFootBones) is
// more than `max_height` metres above the local ground (analysis::LocalGround) of `motion`, and
// updates down_fraction and raised.
void DropRaisedContacts(const mocap::Skeleton& skeleton, const mocap::Motion& motion, double max_height,
                        LearnedContacts* contacts);

// Step 5: sets the flags of the frames next to a learned contact (repeatedly, so a run grows frame
// by frame) where the leg's lowest foot point is within `max_height` of the local ground and moves
// horizontally slower than `max_speed` m/s over 1/30 s (DetectContacts at that height and speed);
// updates down_fraction and extended.
void ExtendToStill(const mocap::Skeleton& skeleton, const mocap::Motion& motion, double max_height, double max_speed,
                   LearnedContacts* contacts);

// Foot skate at given contacts: for each leg and frame t where the leg is down at t and at t + k
// (k frames = options.interval seconds), the horizontal speed of the leg's lowest foot point (the
// ends of its foot and toes bones) from t to t + k. Unlike analysis::FootSkate it does not decide
// contacts by height, so a low swing does not count and a sliding planted foot does.
analysis::SkateReport SkateAtContacts(const mocap::Skeleton& skeleton, const mocap::Motion& motion,
                                      const LegContactMask& down, const analysis::SkateOptions& options = {});

}  // namespace mfgp::synth
