# Independent BVH readers (three.js under node, assimp). scripts/test.sh installs
# three.js into <build>/node with npm.
add_executable(mfgp-test-fk fk_dump.cc)
target_link_libraries(mfgp-test-fk PRIVATE mfgp::mfgp)
mfgp_target_settings(mfgp-test-fk)

add_test(NAME reader/threejs-bvh
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_readers.sh $<TARGET_FILE:mfgp-synth>
          $<TARGET_FILE:mfgp-test-fk> ${MFGP_THREE_DIR} ${MFGP_DEFAULT_DATA_ROOT}
          ${CMAKE_BINARY_DIR}/test-tmp/readers)
set_tests_properties(reader/threejs-bvh PROPERTIES LABELS "reader;cmu" TIMEOUT 600)

add_executable(mfgp-test-model model_check.cc)
target_link_libraries(mfgp-test-model PRIVATE mfgp::mfgp)
mfgp_target_settings(mfgp-test-model)

add_test(NAME reader/threejs-generated
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.sh $<TARGET_FILE:mfgp-synth>
          $<TARGET_FILE:mfgp-test-fk> ${MFGP_THREE_DIR} ${MFGP_DEFAULT_DATA_ROOT}
          ${CMAKE_BINARY_DIR}/test-tmp/cli/synth-e2e/cdm.json ${CMAKE_BINARY_DIR}/test-tmp/readers-generated)
set_tests_properties(reader/threejs-generated PROPERTIES LABELS "reader;cmu" TIMEOUT 600 FIXTURES_REQUIRED synth_models)

add_test(NAME reader/threejs-landing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_landing.sh $<TARGET_FILE:mfgp-synth> ${MFGP_THREE_DIR}
          ${MFGP_DEFAULT_DATA_ROOT} ${CMAKE_BINARY_DIR}/test-tmp/cli/synth-e2e/cdm.json
          ${CMAKE_BINARY_DIR}/test-tmp/readers-landing)
set_tests_properties(reader/threejs-landing PROPERTIES LABELS "reader;cmu" TIMEOUT 600 FIXTURES_REQUIRED synth_models)
