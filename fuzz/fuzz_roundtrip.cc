// Fuzz target, round trip: AMC text on the fixed biped skeleton -> motion -> 89-D features
// (EncodeFeatures) -> motion again (DecodeFeatures) -> BVH (FormatBvh), re-read by our own checks:
//   - the decoded motion puts every kept bone where the original did (the property of
//     mocap/features.h; the clavicles, which the feature leaves out, at rest), for motions of plausible magnitude
//     (|angle| < 1e4 degrees, |translation| < 1e4 file units; past that the comparison would measure floating-point
//     cancellation);
//   - the BVH declares one joint per bone, and its MOTION section has the declared frame count,
//     frame time and one finite number per declared channel on every line.
#include <cmath>
#include <sstream>

#include "fuzz_common.h"
#include "mocap/amc.h"
#include "mocap/bvh.h"
#include "mocap/features.h"
#include "mocap/kinematics.h"
#include "mocap/rotation.h"

namespace {
using namespace mfgp;

void CheckBvh(const std::string& bvh, const mocap::Skeleton& s, int frames) {
  std::istringstream in(bvh);
  std::string token;
  int joints = 0, channels = 0;
  while (in >> token && token != "MOTION") {
    if (token == "ROOT" || token == "JOINT") ++joints;
    if (token == "CHANNELS") {
      int n = 0;
      if (!(in >> n) || n < 0) fuzz::Finding("BVH: bad CHANNELS count");
      channels += n;
    }
  }
  if (joints != s.num_bones()) fuzz::Finding("BVH: joint count differs from the bone count");
  std::string frames_word, time_word, time_word2;
  int declared = -1;
  double frame_time = 0;
  in >> frames_word >> declared >> time_word >> time_word2 >> frame_time;
  if (frames_word != "Frames:" || declared != frames || time_word != "Frame" || !(frame_time > 0)) {
    fuzz::Finding("BVH: bad MOTION header");
  }
  std::string line;
  std::getline(in, line);
  int lines = 0;
  while (std::getline(in, line)) {
    std::istringstream values(line);
    double v = 0;
    int n = 0;
    while (values >> v) {
      if (!std::isfinite(v)) fuzz::Finding("BVH: non-finite value");
      ++n;
    }
    if (n != channels || !values.eof()) {
      fuzz::Finding("BVH: frame line " + std::to_string(lines + 1) + " has " + std::to_string(n) + " numbers before '" +
                    line.substr(std::min(line.size(), static_cast<std::size_t>(values.tellg())), 40) + "', for " +
                    std::to_string(channels) + " channels");
    }
    ++lines;
  }
  if (lines != frames) fuzz::Finding("BVH: frame lines differ from Frames:");
}

bool Plausible(const mocap::Skeleton& s, const mocap::Motion& m) {
  for (const mocap::Bone& b : s.bones()) {
    for (std::size_t k = 0; k < b.dofs.size(); ++k) {
      const double limit = mocap::IsRotation(b.dofs[k]) ? mocap::DegToRad(1e4) : 1e4;
      if (m.values.col(b.first_channel + static_cast<int>(k)).cwiseAbs().maxCoeff() >= limit) return false;
    }
  }
  return true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::Text(data, size);
  const mocap::Skeleton& s = fuzz::BipedSkeleton();
  fuzz::ExpectNamedErrors("input.amc", [&] {
    const mocap::Motion m = mocap::ParseAmc(text, "input.amc", s);
    if (m.num_frames() < 2) return;
    const mocap::EncodedClip enc = mocap::EncodeFeatures(s, m);
    if (!enc.features.allFinite()) fuzz::Finding("non-finite features");
    const mocap::Motion back = mocap::DecodeFeatures(s, enc.features, enc.start, m.frame_time);
    if (back.num_frames() != m.num_frames()) fuzz::Finding("decode changed the frame count");
    if (Plausible(s, m)) {
      // The feature leaves out the clavicles (docs/formats.md): they decode to their rest pose,
      // so the decoded motion is compared with the original at clavicle DOFs zero.
      mocap::Motion reference = m;
      for (const char* name : {"lclavicle", "rclavicle"}) {
        const mocap::Bone& b = s.bone(s.BoneIndex(name));
        reference.values.middleCols(b.first_channel, static_cast<int>(b.dofs.size())).setZero();
      }
      const mocap::JointTrajectories a = mocap::ComputeJointTrajectories(s, reference);
      const mocap::JointTrajectories b = mocap::ComputeJointTrajectories(s, back);
      const double scale = 1.0 + a.end.cwiseAbs().maxCoeff();
      for (const std::string& name : mocap::FeatureKeptBones(s)) {
        const int bone = s.BoneIndex(name);
        const double err = (a.end.middleCols(3 * bone, 3) - b.end.middleCols(3 * bone, 3)).cwiseAbs().maxCoeff();
        if (!(err <= 1e-6 * scale)) {
          fuzz::Finding("encode -> decode moved " + name + " by " + std::to_string(err) + " m");
        }
      }
    }
    CheckBvh(mocap::FormatBvh(s, back, mocap::BvhOptions{}), s, back.num_frames());
  });
  return 0;
}
