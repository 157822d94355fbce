add_library(mfgp_core
  core/error.cc
  core/atomic_file.cc
  core/text.cc
  mocap/rotation.cc
  mocap/asf.cc
  mocap/skeleton.cc
  mocap/amc.cc
  mocap/motion.cc
  mocap/kinematics.cc
  mocap/features.cc
  mocap/bvh.cc
  io/data_root.cc
  io/clip_list.cc
  io/csv.cc
  io/config_json.cc
  model/kernels.cc
  model/config.cc
  model/data.cc
  model/model.cc
  model/params.cc
  model/linalg.cc
  model/gplvm.cc
  model/dynamics.cc
  model/objective.cc
)
add_library(mfgp::core ALIAS mfgp_core)
target_include_directories(mfgp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mfgp_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Ceres::ceres)
target_compile_definitions(mfgp_core PUBLIC JSON_DIAGNOSTICS=1
  PRIVATE MFGP_DEFAULT_DATA_ROOT="${MFGP_DEFAULT_DATA_ROOT}" MFGP_VERSION="${PROJECT_VERSION}")
mfgp_target_settings(mfgp_core)
# GCC 12 reports a false -Warray-bounds inside libstdc++'s red-black tree when nlohmann::json
# objects are built (GCC bug 106199 family); it is not in our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(io/clip_list.cc io/config_json.cc PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
endif()
