// Walking or running, from the motion itself. Walking vaults the body over a stiff stance leg like an
// inverted pendulum, so the hips are highest at mid-stance and lowest in double support; running
// bounces on a compressed leg like a spring, so they are lowest at mid-stance and highest in flight
// [Cavagna, Heglund & Taylor 1977, "Mechanical work in terrestrial locomotion: two basic mechanisms
// for minimizing energy expenditure", Am. J. Physiol. 233(5)]. At mid-stance the swinging foot
// passes the standing one, so the feet are closest; in double support and in flight they are
// furthest apart. The sign of the correlation between the root's height and the horizontal distance
// between the ankles tells the two modes apart: negative walks, positive runs. It needs no contact
// labels and no floor height, which the captured clips do not all give cleanly (CMU subject 08's
// walk 08_01 has both feet more than 5 cm above its lowest ankle height in 32 of its 61 frames at
// 30 Hz, so "a foot is always down" does not hold there).
#pragma once

#include "mocap/motion.h"
#include "mocap/skeleton.h"

namespace mfgp::analysis {

enum class GaitMode { kWalk = 0, kRun = 1 };
const char* GaitModeName(GaitMode m);  // "walk", "run"

struct GaitModeOptions {
  const char* ankles[2] = {"lfoot", "rfoot"};  // bones whose start is the ankle
  const char* root = "lhipjoint";              // a bone whose start is the root
  // Both signals less their centred moving average over this many seconds (0: none), so that a
  // clip's slow changes (a run that starts from a stand, a slope) do not swamp the steps.
  double detrend = 1.0;
};

// Pearson correlation over the frames between the root's height and the horizontal distance between
// the ankles, both detrended. Error(kUsage) for a skeleton without those bones or fewer than 3
// frames; 0 when either does not vary.
double VaultCorrelation(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const GaitModeOptions& o = {});

// The mode a vault correlation says: kRun when it is > 0, else kWalk.
GaitMode GaitModeOf(double vault_correlation);
// GaitModeOf(VaultCorrelation(...)).
GaitMode ClassifyGait(const mocap::Skeleton& skeleton, const mocap::Motion& motion, const GaitModeOptions& o = {});

}  // namespace mfgp::analysis
