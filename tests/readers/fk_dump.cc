// Test tool: mfgp's forward kinematics of a clip as CSV (frame, bone, start xyz, end xyz, metres),
// for comparison with independent BVH readers.
//   mfgp-test-fk SKELETON.asf CLIP.amc DOWNSAMPLE OUT.csv [--via-features]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "mocap/amc.h"
#include "mocap/features.h"
#include "mocap/kinematics.h"

int main(int argc, char** argv) {
  using namespace mfgp::mocap;
  if (argc < 5) {
    std::fprintf(stderr, "usage: mfgp-test-fk SKELETON.asf CLIP.amc DOWNSAMPLE OUT.csv [--via-features]\n");
    return 1;
  }
  try {
    const Skeleton s = LoadSkeleton(argv[1]);
    Motion m = Downsample(LoadMotion(argv[2], s), std::atoi(argv[3]));
    if (argc > 5 && std::string(argv[5]) == "--via-features") {
      const EncodedClip enc = EncodeFeatures(s, m);
      m = DecodeFeatures(s, enc.features, enc.start, m.frame_time);
    }
    const JointTrajectories j = ComputeJointTrajectories(s, m);
    std::string out = "frame,bone,sx,sy,sz,ex,ey,ez\n";
    char buf[256];
    for (int f = 0; f < m.num_frames(); ++f) {
      for (int b = 0; b < s.num_bones(); ++b) {
        std::snprintf(buf, sizeof buf, "%d,%s,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", f, s.bone(b).name.c_str(),
                      j.start(f, 3 * b), j.start(f, 3 * b + 1), j.start(f, 3 * b + 2), j.end(f, 3 * b),
                      j.end(f, 3 * b + 1), j.end(f, 3 * b + 2));
        out += buf;
      }
    }
    mfgp::WriteFileAtomically(argv[4], out);
  } catch (const mfgp::Error& e) {
    std::fprintf(stderr, "mfgp-test-fk: %s\n", e.what());
    return 2;
  }
  return 0;
}
