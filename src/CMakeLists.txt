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
  io/model_json.cc
  io/training_set.cc
  core/sha256.cc
  model/kernels.cc
  model/config.cc
  model/data.cc
  model/model.cc
  model/params.cc
  model/linalg.cc
  model/sparse.cc
  model/gplvm.cc
  model/dynamics.cc
  model/objective.cc
  model/train.cc
  model/posterior.cc
  eval/inference.cc
  eval/extrapolate.cc
  eval/protocol.cc
  eval/table.cc
  eval/experiment.cc
  analysis/motion_checks.cc
  synth/synthesis.cc
  synth/generate.cc
  synth/report.cc
  synth/grid.cc
  viz/svg.cc
  viz/contact_sheet.cc
  viz/latent_plot.cc
)
add_library(mfgp::core ALIAS mfgp_core)
target_include_directories(mfgp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mfgp_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Ceres::ceres OpenSSL::Crypto)
target_compile_definitions(mfgp_core PUBLIC JSON_DIAGNOSTICS=1
  PRIVATE MFGP_DEFAULT_DATA_ROOT="${MFGP_DEFAULT_DATA_ROOT}" MFGP_VERSION="${PROJECT_VERSION}")

target_link_libraries(mfgp_core PUBLIC OpenMP::OpenMP_CXX)
mfgp_target_settings(mfgp_core)
