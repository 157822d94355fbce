#include "fuzz_common.h"

#include "mocap/skeleton.h"

namespace mfgp::fuzz {
namespace {
mocap::Skeleton Load(const char* name) {
  try {
    return mocap::LoadSkeleton(std::string(MFGP_FIXTURE_DIR) + "/" + name);
  } catch (const Error& e) {
    Finding(std::string("cannot load the fixed skeleton: ") + e.what());
  }
}
}  // namespace

const mocap::Skeleton& TinySkeleton() {
  static const mocap::Skeleton s = Load("tiny.asf");
  return s;
}
const mocap::Skeleton& BipedSkeleton() {
  static const mocap::Skeleton s = Load("biped.asf");
  return s;
}

}  // namespace mfgp::fuzz
