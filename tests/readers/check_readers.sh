#!/usr/bin/env bash
# Exports whole CMU clips with `mfgp-synth convert` and reads them back with independent BVH
# readers: three.js BVHLoader (joint positions at every frame against mfgp's forward kinematics,
# max error below 1e-4 m; joint and frame counts) and assimp (node and animation-channel counts).
#   check_readers.sh SYNTH FK_TOOL THREE_DIR CMU_ROOT OUT_DIR
set -euo pipefail
synth=$1 fk=$2 three=$3 cmu=${MFGP_DATA:-$4} out=$5
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=assimp_check.sh
source "$here/assimp_check.sh"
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
  assimp_check "$bvh"
  n=$((n + 1))
done
echo "$n passed, 0 failed"
