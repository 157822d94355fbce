# The viewer's script (viz/viewer_script.h): viewer.js bundled with the three.js package by esbuild,
# embedded as a string. Without three.js or esbuild the viewer is left out and says so when run.
set(viewer_js ${CMAKE_CURRENT_SOURCE_DIR}/viz/viewer/viewer.js)
set(viewer_embed ${CMAKE_CURRENT_SOURCE_DIR}/viz/viewer/embed.cmake)
set(viewer_cc ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cc)
find_program(MFGP_ESBUILD esbuild)
if(MFGP_ESBUILD AND EXISTS "${MFGP_THREE_DIR}/build/three.module.js")
  get_filename_component(three_parent "${MFGP_THREE_DIR}" DIRECTORY)
  set(bundle ${CMAKE_CURRENT_BINARY_DIR}/viewer.bundle.js)
  add_custom_command(OUTPUT ${viewer_cc}
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${three_parent} ${MFGP_ESBUILD} ${viewer_js} --bundle --format=iife
            --minify --target=es2020 --legal-comments=none --log-level=warning --outfile=${bundle}
    COMMAND ${CMAKE_COMMAND} -DIN=${bundle} -DOUT=${viewer_cc} -P ${viewer_embed}
    DEPENDS ${viewer_js} ${viewer_embed} ${MFGP_THREE_DIR}/package.json
    COMMENT "Bundling the viewer (viewer.js + three.js) with esbuild"
    VERBATIM)
  set(MFGP_HAVE_VIEWER ON PARENT_SCOPE)
  message(STATUS "mfgp: viewer with three.js from ${MFGP_THREE_DIR}")
else()
  add_custom_command(OUTPUT ${viewer_cc}
    COMMAND ${CMAKE_COMMAND} -DIN= -DOUT=${viewer_cc} -P ${viewer_embed}
    DEPENDS ${viewer_embed} VERBATIM)
  set(MFGP_HAVE_VIEWER OFF PARENT_SCOPE)
  message(STATUS "mfgp: no viewer (three.js at ${MFGP_THREE_DIR} or esbuild missing: scripts/setup.sh --with-node build)")
endif()
# A 600 kB string literal: past ISO C++'s minimum length (-Woverlength-strings), and no use to a unity batch.
set_source_files_properties(${viewer_cc} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON COMPILE_OPTIONS -Wno-overlength-strings)

# The precompiled header (MFGP_PCH) every project target reuses: Eigen and nlohmann-json, built
# once on an empty source with only the flags all targets share (-march, -O, sanitizers, OpenMP,
# JSON_DIAGNOSTICS), because GCC rejects a PCH made with a macro the user does not define.
if(MFGP_PCH AND NOT MFGP_FUZZ)
  set(pch_cc ${CMAKE_CURRENT_BINARY_DIR}/pch.cc)
  if(NOT EXISTS ${pch_cc})
    file(WRITE ${pch_cc} "// The object that carries the precompiled header (CMakeLists.txt, MFGP_PCH).\n")
  endif()
  add_library(mfgp_pch OBJECT ${pch_cc})
  target_link_libraries(mfgp_pch PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
  target_compile_definitions(mfgp_pch PRIVATE JSON_DIAGNOSTICS=1)
  target_precompile_headers(mfgp_pch PRIVATE <Eigen/Dense> <nlohmann/json.hpp> <map> <memory> <string> <vector>)
  mfgp_target_settings(mfgp_pch)
endif()

# One static library per module, each linking only the modules it uses, so that the layering
# core <- mocap <- model <- {io, eval}; mocap <- analysis; {analysis, io, model} <- synth;
# {analysis, model} <- viz is a link-time fact: an include of a module a library does not link
# fails to build (its headers are not on the include path of that target's dependencies... and
# its symbols are not linked). mfgp::mfgp is all of them, for the apps and the CLI-level tests.
function(mfgp_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PUBLIC_LIBS" ${ARGN})
  add_library(mfgp_${name} STATIC ${M_SOURCES})
  add_library(mfgp::${name} ALIAS mfgp_${name})
  target_include_directories(mfgp_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(mfgp_${name} PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX ${M_PUBLIC_LIBS})
  foreach(dep IN LISTS M_DEPS)
    target_link_libraries(mfgp_${name} PUBLIC mfgp_${dep})
  endforeach()
  target_compile_definitions(mfgp_${name} PUBLIC JSON_DIAGNOSTICS=1)
  mfgp_target_settings(mfgp_${name})
endfunction()

mfgp_module(core SOURCES core/error.cc core/atomic_file.cc core/text.cc core/parallel.cc core/cycle.cc core/sha256.cc
                    core/split_sum.cc
            PUBLIC_LIBS OpenSSL::Crypto)
mfgp_module(mocap DEPS core
            SOURCES mocap/rotation.cc mocap/asf.cc mocap/skeleton.cc mocap/amc.cc mocap/motion.cc
                    mocap/kinematics.cc mocap/two_bone_ik.cc mocap/features.cc mocap/bvh.cc mocap/bvh_reader.cc)
mfgp_module(model DEPS mocap
            SOURCES model/kernels.cc model/config.cc model/data.cc model/model.cc model/init.cc model/params.cc
                    model/linalg.cc model/sparse.cc model/gplvm.cc model/dynamics.cc model/objective.cc
                    model/train.cc model/shared_training.cc model/ensemble.cc model/posterior.cc
            PUBLIC_LIBS Ceres::ceres)
mfgp_module(io DEPS model
            SOURCES io/data_root.cc io/clip_list.cc io/csv.cc io/config_json.cc io/model_json.cc
                    io/training_set.cc
            PUBLIC_LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(mfgp_io PRIVATE MFGP_DEFAULT_DATA_ROOT="${MFGP_DEFAULT_DATA_ROOT}"
                                           MFGP_VERSION="${PROJECT_VERSION}")
mfgp_module(eval DEPS model
            SOURCES eval/inference.cc eval/extrapolate.cc eval/content_samples.cc eval/moment_matching.cc eval/mixture.cc
                    eval/prediction_motion.cc eval/protocol.cc eval/table.cc eval/experiment.cc
                    eval/variance_scale.cc
            PUBLIC_LIBS nlohmann_json::nlohmann_json)
mfgp_module(analysis DEPS mocap SOURCES analysis/motion_checks.cc analysis/landing.cc analysis/gait_mode.cc)
mfgp_module(synth DEPS analysis io model
            SOURCES synth/synthesis.cc synth/step_model.cc synth/hull.cc synth/generate.cc synth/report.cc synth/grid.cc synth/contacts.cc
                    synth/gait_modes.cc
                    synth/foot_lock.cc synth/motion_edit.cc synth/swing_clearance.cc)
mfgp_module(viz DEPS analysis model
            SOURCES viz/svg.cc viz/contact_sheet.cc viz/latent_plot.cc viz/prediction_plot.cc viz/viewer_page.cc
                    ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cc)

add_library(mfgp INTERFACE)
add_library(mfgp::mfgp ALIAS mfgp)
target_link_libraries(mfgp INTERFACE mfgp_core mfgp_mocap mfgp_model mfgp_io mfgp_eval mfgp_analysis mfgp_synth
                                     mfgp_viz)

# The MPI module (MFGP_MPI=ON): core/collective.h over MPI_COMM_WORLD, for mfgp-train under mpirun.
if(MFGP_MPI)
  mfgp_module(mpi DEPS core SOURCES mpi/mpi_collective.cc PUBLIC_LIBS MPI::MPI_CXX)
endif()
