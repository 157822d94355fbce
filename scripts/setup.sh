#!/usr/bin/env bash
# Installs what mfgp needs to build, test and run, from Debian packages (and three.js from npm for
# the BVH reader test). Idempotent: installs only what is missing. Needs root (or sudo).
#   scripts/setup.sh [--with-node BUILD_DIR] [--with-fuzz]
# --with-fuzz adds clang-15, libFuzzer and clang's OpenMP (scripts/fuzz.sh only; the test command does not need them).
set -euo pipefail
packages=(build-essential cmake git libeigen3-dev libceres-dev libcli11-dev nlohmann-json3-dev
          libspdlog-dev catch2 libssl-dev clang-format assimp-utils nodejs npm)
with_fuzz=0
for a in "$@"; do [ "$a" = "--with-fuzz" ] && with_fuzz=1; done
[ $with_fuzz = 1 ] && packages+=(clang-15 libfuzzer-15-dev libomp-15-dev)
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
if [ "${1:-}" = "--with-node" ]; then
  dir="$2/node"
  if [ ! -f "$dir/node_modules/three/examples/jsm/loaders/BVHLoader.js" ]; then
    echo "setup: installing three@0.187.0 (npm) into $dir"
    mkdir -p "$dir"
    npm install --prefix "$dir" --no-audit --no-fund --loglevel=error three@0.187.0 >/dev/null
  fi
fi
