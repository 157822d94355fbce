cmake_minimum_required(VERSION 3.20)
project(mfgp VERSION 0.10.0 LANGUAGES C CXX)

option(MFGP_BUILD_TESTS "Build the test suite" ON)
option(MFGP_WERROR "Treat warnings in the project's own targets as errors" OFF)
# The instruction-set baseline every build targets, so that trained models and tables are the same
# on every x86-64 machine that can run the build (x86-64-v3: AVX2 + FMA, Haswell 2013 / Zen 2015
# and later). MFGP_NATIVE=ON compiles for this machine's CPU instead (-march=native, e.g. AVX-512):
# faster on some machines, but its models and tables are its own (docs/results.md, Reproducibility).
set(MFGP_ARCH "x86-64-v3" CACHE STRING "-march= of the default (portable) build")
option(MFGP_NATIVE "Compile for this machine's CPU (-march=native) instead of MFGP_ARCH" OFF)
option(MFGP_BUILD_BENCH "Build the benchmark program (bench/)" ON)
option(MFGP_UNITY "Unity build (sources compiled in batches): about a third less compile time on 2 cores" ON)
option(MFGP_PCH "Precompile the heavy third-party headers (Eigen, nlohmann-json) once, for every project target" ON)
option(MFGP_MPI "Build mfgp-train's MPI path (Open MPI: libopenmpi-dev; mpirun -np P mfgp-train ...)" OFF)
option(MFGP_FUZZ "Build the libFuzzer targets fuzz/fuzz_* (clang only; scripts/fuzz.sh)" OFF)
set(MFGP_SANITIZE "" CACHE STRING "Sanitizers for the project's targets, e.g. address;undefined")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(MFGP_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

if(MFGP_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MFGP_FUZZ needs clang (libFuzzer): configure with CXX=clang++-15 CC=clang-15, as scripts/fuzz.sh does")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.0 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(OpenMP REQUIRED)
if(MFGP_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# Where the CMU clips live when neither --data nor $MFGP_DATA is given: ../shared/cmu beside the
# checkout (the layout of the development and CI machines).
get_filename_component(MFGP_DEFAULT_DATA_ROOT "${CMAKE_SOURCE_DIR}/../shared/cmu" ABSOLUTE)

# The three.js npm package (scripts/setup.sh --with-node BUILD_DIR installs it there): bundled into
# the viewer (src/CMakeLists.txt) and used by the reader and browser tests.
set(MFGP_THREE_DIR "${CMAKE_BINARY_DIR}/node/node_modules/three" CACHE PATH "three.js package folder")

# Warnings and sanitizers for the project's own targets only.
function(mfgp_target_settings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                            -Wno-sign-conversion)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports a false -Warray-bounds inside libstdc++'s red-black tree whenever
    # nlohmann::json objects are built (GCC bug 106199 family); it is not in our code.
    target_compile_options(${target} PRIVATE -Wno-array-bounds)
  endif()
  if(NOT MFGP_NATIVE AND MFGP_ARCH)
    target_compile_options(${target} PRIVATE -march=${MFGP_ARCH})
  endif()
  # No fused multiply-adds the compiler forms on its own: where it would contract a * b + c depends
  # on inlining, so moving a function to another file changed trained models in the last bit
  # (tests/model/test_train.cc, "reproducible"). Eigen's own kernels still use FMA explicitly.
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  if(MFGP_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # GCC 12's own AVX-512 intrinsics (_mm512_undefined_*) trip -W(maybe-)uninitialized inside
      # Eigen's kernels. The sanitizer build, where speed does not matter, leaves AVX-512 off and
      # keeps both warnings (as errors in CI), so our code is still checked for them.
      if(MFGP_SANITIZE)
        target_compile_options(${target} PRIVATE -mno-avx512f)
      else()
        target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
      endif()
    endif()
  endif()
  if(MFGP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(MFGP_SANITIZE)
    string(REPLACE ";" "," _san "${MFGP_SANITIZE}")
    target_compile_options(${target} PRIVATE -fsanitize=${_san} -fno-omit-frame-pointer
                                              -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${_san})
  endif()
  if(MFGP_PCH AND NOT MFGP_FUZZ AND NOT target STREQUAL "mfgp_pch")
    target_precompile_headers(${target} REUSE_FROM mfgp_pch)  # src/CMakeLists.txt
  endif()
  if(MFGP_FUZZ)
    # Coverage instrumentation for libFuzzer in every project target; the fuzz executables add
    # -fsanitize=fuzzer at link time (fuzz/CMakeLists.txt).
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

add_subdirectory(src)
add_subdirectory(apps)
if(MFGP_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(MFGP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MFGP_BUILD_TESTS OR MFGP_FUZZ)
  add_subdirectory(fuzz)
endif()
