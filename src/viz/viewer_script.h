// The viewer's script: viz/viewer/viewer.js bundled with three.js (npm three@0.187.0: the core,
// BVHLoader, OrbitControls) by esbuild when mfgp is built (src/CMakeLists.txt). Empty when the
// build found no three.js package or no esbuild (scripts/setup.sh --with-node installs both).
#pragma once

#include <string_view>

namespace mfgp::viz {

std::string_view ViewerScript();

}  // namespace mfgp::viz
