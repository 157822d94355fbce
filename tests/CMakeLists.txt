find_package(Catch2 REQUIRED)
include(Catch)

set(MFGP_TEST_TMP_DIR "${CMAKE_BINARY_DIR}/test-tmp")
file(MAKE_DIRECTORY "${MFGP_TEST_TMP_DIR}")

add_library(mfgp_catch_main STATIC support/catch_main.cc)
target_link_libraries(mfgp_catch_main PUBLIC Catch2::Catch2 Eigen3::Eigen OpenMP::OpenMP_CXX)

function(mfgp_unit_test name module)
  add_executable(${name} ${ARGN})
  # Its own module, and io (the test support reads clip lists and configurations).
  target_link_libraries(${name} PRIVATE mfgp::${module} mfgp::io mfgp_catch_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    MFGP_FIXTURES_DIR="${CMAKE_SOURCE_DIR}/data-fixtures"
    MFGP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    MFGP_TEST_TMP_DIR="${MFGP_TEST_TMP_DIR}"
    # The default build (the portable -march, Release, no sanitizer): the one whose numbers the
    # reproducibility test stores.
    MFGP_PORTABLE_RELEASE=$<AND:$<NOT:$<BOOL:${MFGP_NATIVE}>>,$<NOT:$<BOOL:${MFGP_SANITIZE}>>,$<CONFIG:Release>>)
  mfgp_target_settings(${name})
  # Hidden test cases ([.], e.g. the fixture writer) are never registered. Test cases tagged [cmu] read the CMU clips (../shared/cmu or $MFGP_DATA): they get the labels
  # "<module>" and "cmu", so `ctest -LE cmu` runs everything that needs no data folder.
  # (Catch2 2.13's catch_discover_tests cannot pass a label list, so a script run after its own
  # sets the second label on the tests it lists.)
  # `--warn NoTests`: a registered test whose name matches no test case fails instead of passing
  # having run nothing (CTest splits a name at ';', so such a test case would never run).
  # A test case that checks nothing fails (support/catch_main.cc: Catch2 2.13 takes one --warn).
  # One that cannot run in this build says "SKIPPED: why" (a WARN) and is reported as skipped.
  catch_discover_tests(${name} TEST_SPEC "~[cmu]~[.]" TEST_PREFIX "${module}/" EXTRA_ARGS --warn NoTests
                       PROPERTIES LABELS "${module}" SKIP_REGULAR_EXPRESSION "SKIPPED: ")
  catch_discover_tests(${name} TEST_SPEC "[cmu]~[.]" TEST_PREFIX "${module}/" EXTRA_ARGS --warn NoTests
                       PROPERTIES LABELS "${module}" SKIP_REGULAR_EXPRESSION "SKIPPED: " TEST_LIST ${name}_cmu_tests)
  set(labels_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_cmu_labels.cmake")
  file(WRITE "${labels_script}"
       "foreach(t IN LISTS ${name}_cmu_tests)\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${module};cmu\")\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_script}")
endfunction()

mfgp_unit_test(test_mocap mocap
  mocap/test_rotation.cc
  mocap/test_asf_amc.cc
  mocap/test_kinematics.cc
  mocap/test_features.cc
  mocap/test_bvh.cc
  mocap/test_two_bone_ik.cc)
mfgp_unit_test(test_model model
  model/test_kernels.cc
  model/test_terms.cc
  model/test_objective.cc
  model/test_train.cc
  model/test_posterior.cc
  model/test_sparse.cc
  model/test_split_sum.cc
  model/test_shared_training.cc)
mfgp_unit_test(test_eval eval
  eval/test_inference.cc
  eval/test_protocol.cc
  eval/test_content_samples.cc
  eval/test_moment_matching.cc
  eval/test_variance_scale.cc)
mfgp_unit_test(test_synth synth
  synth/test_synthesis.cc
  synth/test_step_model.cc
  synth/test_hull.cc
  synth/test_foot_lock.cc
  synth/test_contacts.cc
  synth/test_grid.cc
  synth/test_motion_edit.cc
  synth/test_generate.cc
  synth/test_swing_clearance.cc)
mfgp_unit_test(test_analysis analysis
  analysis/test_motion_checks.cc analysis/test_landing.cc analysis/test_gait_mode.cc)
mfgp_unit_test(test_viz viz
  viz/test_viz.cc)
mfgp_unit_test(test_io io
  io/test_clip_list.cc
  io/test_atomic_file.cc
  io/test_model_json.cc
  io/test_csv.cc)

add_subdirectory(cli)
add_subdirectory(readers)
add_subdirectory(viewer)

# Every relative link of README.md, CHANGELOG.md and docs/ resolves (file and heading).
find_program(MFGP_NODE node)
# README.md and docs/ hold no history phrases ("this release", "since stop 20"): CHANGELOG.md does.
foreach(check links prose)
  if(MFGP_NODE)
    add_test(NAME docs/${check} COMMAND ${MFGP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_${check}.mjs ${CMAKE_SOURCE_DIR})
  else()  # reported as skipped, not passed
    add_test(NAME docs/${check} COMMAND ${CMAKE_COMMAND} -E echo "node not found: the ${check} check is skipped")
    set_tests_properties(docs/${check} PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
  endif()
  set_tests_properties(docs/${check} PROPERTIES LABELS "docs")
endforeach()
add_subdirectory(headers)

# The guard of support/catch_main.cc: a test case that checks nothing makes the run fail.
add_test(NAME unit/empty-test-fails COMMAND test_io "[.empty]")
set_tests_properties(unit/empty-test-fails PROPERTIES LABELS "io"
                     PASS_REGULAR_EXPRESSION "FAILED: test case checked nothing: a test case that checks nothing")

# The MPI path (MFGP_MPI=ON): the shared objective against the one-process one under 1, 2 and 3
# ranks (3 oversubscribed on 2 cores), and mfgp-train under mpirun (tests/mpi/train_mpi.sh). One
# mpirun at a time (RESOURCE_LOCK mpi), so their ranks do not compete for the 2 cores.
if(MFGP_MPI)
  add_executable(mfgp-mpi-objective-check mpi/objective_check.cc)
  target_link_libraries(mfgp-mpi-objective-check PRIVATE mfgp::model mfgp::mpi)
  target_include_directories(mfgp-mpi-objective-check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  mfgp_target_settings(mfgp-mpi-objective-check)
  foreach(np 1 2 3)
    add_test(NAME mpi/objective-np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe --bind-to none
                     $<TARGET_FILE:mfgp-mpi-objective-check>)
    set_tests_properties(mpi/objective-np${np} PROPERTIES LABELS "mpi" PASS_REGULAR_EXPRESSION "objective-check passed"
                         FAIL_REGULAR_EXPRESSION "FAILED" TIMEOUT 120 RESOURCE_LOCK mpi
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
  endforeach()
endif()
if(MFGP_MPI)
  foreach(case equal restarts np1 exact too-many bad-clip own-clips kill interrupt)
    add_test(NAME mpi/train-${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/train_mpi.sh ${case} ${MPIEXEC_EXECUTABLE}
                     $<TARGET_FILE:mfgp-train> $<TARGET_FILE:mfgp-test-model> ${CMAKE_SOURCE_DIR}
                     ${CMAKE_BINARY_DIR}/test-tmp/mpi)
    set_tests_properties(mpi/train-${case} PROPERTIES LABELS "mpi;cmu" PASS_REGULAR_EXPRESSION "^passed|\npassed"
                         FAIL_REGULAR_EXPRESSION "FAIL:" TIMEOUT 180 RESOURCE_LOCK mpi)
  endforeach()
endif()
if(MFGP_MPI AND MFGP_BUILD_BENCH)
  # The benchmark's MPI rows are produced and hold the keys the docs promise (its figures are not checked).
  add_test(NAME mpi/bench-smoke
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe --bind-to none
                   $<TARGET_FILE:mfgp-bench> --only mpi --sizes 2000 --inducing 50 --sparse-models cdm-style
                   --repeats 1 --json)
  set_tests_properties(mpi/bench-smoke PROPERTIES LABELS "mpi" TIMEOUT 120 RESOURCE_LOCK mpi
    PASS_REGULAR_EXPRESSION "\"ranks\": 2,.*\"ms_per_eval\": [0-9.e+-]+,.*\"efficiency\": [0-9.e+-]+,.*\"bytes_per_eval\": [0-9.e+-]+"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
endif()
