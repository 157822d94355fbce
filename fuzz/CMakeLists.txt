# Fuzz targets (docs/testing.md, "Fuzzing"). Each fuzz_<target>.cc defines LLVMFuzzerTestOneInput.
#   MFGP_FUZZ=ON (clang-15, scripts/fuzz.sh): fuzz_<target> executables linked with libFuzzer.
#   MFGP_BUILD_TESTS=ON (every build): replay_<target>, the same target with replay_main.cc, and
#     the test fuzz/<target>, which replays data-fixtures/fuzz-regressions/<target>/ and the seed
#     corpus through it (label "fuzz"; under the sanitizers in the sanitizer build).
set(MFGP_FUZZ_TARGETS asf amc bvh clip_list config model roundtrip)
set(MFGP_FUZZ_SEEDS "${CMAKE_BINARY_DIR}/fuzz-seeds")
set(MFGP_FUZZ_REGRESSIONS "${CMAKE_SOURCE_DIR}/data-fixtures/fuzz-regressions")

# Seed corpora, made at build time from the fixtures and slices of the CMU clips (never committed).
if(DEFINED ENV{MFGP_DATA})
  set(_seed_cmu "$ENV{MFGP_DATA}")
else()
  set(_seed_cmu "${MFGP_DEFAULT_DATA_ROOT}")
endif()
file(GLOB _seed_inputs CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/data-fixtures/*" "${CMAKE_SOURCE_DIR}/data-fixtures/*/*"
     "${CMAKE_SOURCE_DIR}/configs/*.json" "${CMAKE_SOURCE_DIR}/tests/cli/*.json")
add_custom_command(
  OUTPUT "${MFGP_FUZZ_SEEDS}/.stamp"
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.sh" "${MFGP_FUZZ_SEEDS}" "${CMAKE_SOURCE_DIR}" "${_seed_cmu}"
  COMMAND ${CMAKE_COMMAND} -E touch "${MFGP_FUZZ_SEEDS}/.stamp"
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.sh" ${_seed_inputs}
  COMMENT "Fuzz seed corpora")
add_custom_target(mfgp_fuzz_seeds ALL DEPENDS "${MFGP_FUZZ_SEEDS}/.stamp")

add_library(mfgp_fuzz_common STATIC fuzz_common.cc)
target_link_libraries(mfgp_fuzz_common PUBLIC mfgp::mfgp)
target_compile_definitions(mfgp_fuzz_common PRIVATE MFGP_FIXTURE_DIR="${CMAKE_SOURCE_DIR}/data-fixtures")
mfgp_target_settings(mfgp_fuzz_common)

foreach(t IN LISTS MFGP_FUZZ_TARGETS)
  if(MFGP_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cc)
    target_link_libraries(fuzz_${t} PRIVATE mfgp_fuzz_common)
    target_compile_definitions(fuzz_${t} PRIVATE MFGP_FIXTURE_DIR="${CMAKE_SOURCE_DIR}/data-fixtures")
    mfgp_target_settings(fuzz_${t})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_${t} mfgp_fuzz_seeds)
  endif()
  if(MFGP_BUILD_TESTS)
    add_executable(replay_${t} fuzz_${t}.cc replay_main.cc)
    target_link_libraries(replay_${t} PRIVATE mfgp_fuzz_common)
    target_compile_definitions(replay_${t} PRIVATE MFGP_FIXTURE_DIR="${CMAKE_SOURCE_DIR}/data-fixtures")
    mfgp_target_settings(replay_${t})
    add_test(NAME fuzz/${t} COMMAND replay_${t} "${MFGP_FUZZ_REGRESSIONS}/${t}" "${MFGP_FUZZ_SEEDS}/${t}")
    set_tests_properties(fuzz/${t} PROPERTIES LABELS "fuzz" PASS_REGULAR_EXPRESSION "replayed [0-9]+ inputs")
  endif()
endforeach()
