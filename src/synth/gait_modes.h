// Walking and running are two modes of locomotion, not the ends of a continuum: a walk always has a
// foot on the ground, a run has a flight phase, and people switch from one to the other abruptly,
// with no gait between [Alexander 1989, "Optimization and gaits in the locomotion of vertebrates",
// Physiol. Rev. 69(4); Diedrich & Warren 1995, "Why change gaits? Dynamics of the walk-run
// transition", J. Exp. Psychol. Hum. Percept. Perform. 21(1)]. A convex blend of a walk's and a run's
// style vectors has neither timing: the hull samples whose landing ankle skimmed the floor fastest
// were all walk/run blends (docs/synthesis.md). So the hull sampler can blend learned values of one
// mode only (SynthesisRequest::hull_groups), each training clip's mode measured on the clip itself
// (analysis/gait_mode.h).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "analysis/gait_mode.h"
#include "model/model.h"

namespace mfgp::synth {

// The style factors whose learned values split the training clips by mode: every clip of a value
// that has a mode in `modes` (by ClipRows::name; clips absent from it are left out) has the same
// one, every value has one, and both modes occur. For each such factor, per learned value (in
// model.factors[f].values order), its mode's group: 0 walk, 1 run. Other factors (a subject who
// walks and runs) are absent.
std::map<std::string, std::vector<int>> ModeGroups(const model::Model& model,
                                                   const std::map<std::string, analysis::GaitMode>& modes);

}  // namespace mfgp::synth
