#!/usr/bin/env bash
# Exports whole CMU clips with `mfgp-synth convert` and reads them back with independent BVH
# readers: three.js BVHLoader (joint positions at every frame against mfgp's forward kinematics,
# max error below 1e-4 m; joint and frame counts) and assimp (node and animation-channel counts).
#   check_readers.sh SYNTH FK_TOOL THREE_DIR CMU_ROOT OUT_DIR
set -euo pipefail
synth=$1 fk=$2 three=$3 cmu=${MFGP_DATA:-$4} out=$5
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -f "$three/examples/jsm/loaders/BVHLoader.js" ]; then
  echo "FAIL: three.js not found at $three (scripts/test.sh installs it with npm)" >&2
  exit 1
fi
mkdir -p "$out"
# clip, downsample, extra convert flags
cases=(
  "02/02 02_01 1 "
  "07/07 07_02 1 "
  "16/16 16_35 1 "
  "35/35 35_17 1 "
  "09/09 09_07 1 "
  "08/08 08_05 1 "
  "37/37 37_01 4 --via-features"
)
n=0
for c in "${cases[@]}"; do
  read -r skel clip ds flags <<<"$c"
  subject=${skel%%/*}
  asf="$cmu/$skel.asf" amc="$cmu/$subject/$clip.amc"
  bvh="$out/$clip${flags:+-features}.bvh" csv="$out/$clip${flags:+-features}.fk.csv"
  "$synth" convert --asf "$asf" --amc "$amc" --downsample "$ds" $flags -o "$bvh" --log-level warn
  "$fk" "$asf" "$amc" "$ds" "$csv" $flags
  node "$here/bvh_check.mjs" "$three" "$bvh" "$csv" 1e-4
  if ! command -v assimp >/dev/null 2>&1; then
    echo "FAIL: assimp not installed (scripts/test.sh installs assimp-utils)" >&2
    exit 1
  fi
  if true; then
    info=$(assimp info "$bvh" 2>&1 | grep -v '%')
    nodes=$(awk '/^Nodes:/{print $2}' <<<"$info")
    channels=$(awk '/^Animation Channels:/{print $3}' <<<"$info")
    joints=$(grep -cE '^ *(ROOT|JOINT) ' "$bvh")
    ends=$(grep -c 'End Site' "$bvh")
    echo "assimp info $(basename "$bvh"): ${nodes:-?} nodes, ${channels:-?} animation channels"
    if [ "${nodes:-0}" != $((joints + ends)) ] || [ "${channels:-0}" != "$joints" ]; then
      echo "FAIL: assimp read ${nodes:-no} nodes / ${channels:-no} channels from $bvh" \
           "(expected $((joints + ends)) / $joints)" >&2
      exit 1
    fi
  fi
  n=$((n + 1))
done
echo "$n passed, 0 failed"
