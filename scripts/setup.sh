#!/usr/bin/env bash
# Installs what mfgp needs to build, test and run, from Debian packages (and three.js from npm: the
# viewer of `mfgp-synth view` bundles it with esbuild at build time, and the BVH reader test reads
# with it). Idempotent: installs only what is missing. Needs root (or sudo).
#   scripts/setup.sh [--with-node BUILD_DIR] [--with-browser] [--with-fuzz] [--with-mpi]
# --with-node installs three@0.187.0 into BUILD_DIR/node (configure BUILD_DIR afterwards).
# --with-browser adds Debian's chromium and, with --with-node, puppeteer-core (the viewer's browser
#   tests only).
# --with-mpi adds Open MPI (openmpi-bin, libopenmpi-dev): the MFGP_MPI=ON build, mpirun -np P mfgp-train.
# --with-fuzz adds clang-15, libFuzzer and clang's OpenMP (scripts/fuzz.sh only; the test command does not need them).
set -euo pipefail
packages=(build-essential cmake git libeigen3-dev libceres-dev libcli11-dev nlohmann-json3-dev
          libspdlog-dev catch2 libssl-dev clang-format assimp-utils nodejs npm esbuild)
with_fuzz=0 with_browser=0 with_mpi=0 node_dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --with-fuzz) with_fuzz=1 ;;
    --with-browser) with_browser=1 ;;
    --with-mpi) with_mpi=1 ;;
    --with-node) node_dir="$2/node"; shift ;;
    *) echo "setup: unknown option $1" >&2; exit 1 ;;
  esac
  shift
done
[ $with_fuzz = 1 ] && packages+=(clang-15 libfuzzer-15-dev libomp-15-dev)
[ $with_browser = 1 ] && packages+=(chromium)
[ $with_mpi = 1 ] && packages+=(openmpi-bin libopenmpi-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# A node from elsewhere (e.g. nodesource) satisfies nodejs/npm.
if command -v node >/dev/null && command -v npm >/dev/null; then
  missing=("${missing[@]/nodejs}"); missing=("${missing[@]/npm}")
fi
read -r -a missing <<<"${missing[*]}"
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo=sudo
  echo "setup: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
if [ -n "$node_dir" ]; then
  npm_packages=()
  [ -f "$node_dir/node_modules/three/examples/jsm/loaders/BVHLoader.js" ] || npm_packages+=(three@0.187.0)
  if [ $with_browser = 1 ] && [ ! -f "$node_dir/node_modules/puppeteer-core/package.json" ]; then
    npm_packages+=(puppeteer-core@24.30.0)  # drives the system chromium; downloads no browser
  fi
  if [ ${#npm_packages[@]} -gt 0 ]; then
    echo "setup: installing ${npm_packages[*]} (npm) into $node_dir"
    mkdir -p "$node_dir"
    npm install --prefix "$node_dir" --no-audit --no-fund --loglevel=error "${npm_packages[@]}" >/dev/null
  fi
fi
