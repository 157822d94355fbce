# The viewer of `mfgp-synth view` in headless Chromium (puppeteer-core; scripts/setup.sh
# --with-node BUILD --with-browser installs both). Label "viewer".
if(MFGP_HAVE_VIEWER)
  add_test(NAME viewer/chromium
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_viewer.sh $<TARGET_FILE:mfgp-synth> $<TARGET_FILE:mfgp-test-fk>
            ${CMAKE_BINARY_DIR}/node ${MFGP_DEFAULT_DATA_ROOT}
            ${CMAKE_BINARY_DIR}/test-tmp/cli/synth-e2e/cdm.json ${CMAKE_BINARY_DIR}/test-tmp/viewer)
  set_tests_properties(viewer/chromium PROPERTIES LABELS "viewer;cmu" TIMEOUT 300 FIXTURES_REQUIRED synth_models)
else()
  # A build without the viewer must say so rather than pass silently.
  add_test(NAME viewer/chromium COMMAND ${CMAKE_COMMAND} -E echo "viewer not built: three.js or esbuild missing")
  set_tests_properties(viewer/chromium PROPERTIES LABELS "viewer" WILL_FAIL ON)
endif()
