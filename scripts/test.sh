#!/usr/bin/env bash
# The test command: installs what is missing, builds mfgp with warnings as errors and its MPI path
# (MFGP_MPI=ON, Open MPI), runs every test (unit, CLI contracts, independent BVH readers, mpirun
# with 1-3 ranks), then builds the project again without MPI and with AddressSanitizer +
# UndefinedBehaviorSanitizer and runs the tests once more (so the default, MPI-less build is
# built and tested too).
#   scripts/test.sh            # from the checkout; CMU data from $MFGP_DATA or ../shared/cmu
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
# Each stage ends with its wall time, and the run with a summary, so a slow run shows where it went.
stage_name="" stage_start=$SECONDS times=()
stage() {  # stage NAME: ends the running stage (if any) and starts NAME
  if [ -n "$stage_name" ]; then
    times+=("$stage_name: $((SECONDS - stage_start)) s")
    echo "   ($stage_name: $((SECONDS - stage_start)) s)"
  fi
  stage_name=$1 stage_start=$SECONDS
  [ -z "$1" ] || echo "== $1"
}
stage "Setup (scripts/setup.sh)"
scripts/setup.sh --with-node build --with-browser --with-mpi
# mpirun as root (CI runs as root) and oversubscribed (3 ranks on 2 cores) in the MPI tests.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

stage "Format (clang-format, .clang-format)"
if ! git ls-files '*.cc' '*.h' | xargs clang-format --dry-run --Werror; then
  echo "format check failed: run  git ls-files '*.cc' '*.h' | xargs clang-format -i" >&2
  exit 1
fi

stage "Release build (warnings are errors)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMFGP_WERROR=ON -DMFGP_MPI=ON >/dev/null
cmake --build build -j"$jobs"
stage "Tests"
(cd build && ctest --output-on-failure -j"$jobs")

stage "Sanitizer build (address, undefined)"
mkdir -p build-asan
ln -sfn ../build/node build-asan/node
# -O1 -g1 (line tables for the reports): ASan's recommended level, and half the compile time of
# -O2 -g; the benchmark program is not built (nothing tests it); the end-to-end synthesis test
# trains its models for 60 iterations and checks the contracts only (its quality bounds need a
# converged model: the Release pass checks them). The browser test (label viewer) runs in the
# Release pass only: it tests the page's script, and the C++ of `view` is covered by cli/view-*.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DMFGP_WERROR=ON -DMFGP_BUILD_BENCH=OFF -DMFGP_SANITIZE="address;undefined" -DMFGP_E2E_ITERATIONS=60 \
  -DMFGP_MPI=OFF >/dev/null
cmake --build build-asan -j"$jobs"
stage "Tests under the sanitizers"
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --output-on-failure -j"$jobs" -LE "viewer|build")
stage ""
echo "== Done in $SECONDS s: $(IFS=';'; echo "${times[*]}" | sed 's/;/, /g')"
