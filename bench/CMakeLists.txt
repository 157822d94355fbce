add_executable(mfgp-bench mfgp_bench.cc)
target_link_libraries(mfgp-bench PRIVATE mfgp::core CLI11::CLI11)
target_compile_definitions(mfgp-bench PRIVATE MFGP_VERSION="${PROJECT_VERSION}" MFGP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
mfgp_target_settings(mfgp-bench)
