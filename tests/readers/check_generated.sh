#!/usr/bin/env bash
# Motions made by `mfgp-synth generate` read back by independent BVH readers: three.js BVHLoader
# (joint and frame counts; every joint position at every frame against mfgp's forward kinematics
# of the same motion written as AMC, max error below 1e-4 m) and assimp (node and
# animation-channel counts).
#   check_generated.sh SYNTH FK_TOOL THREE_DIR CMU_ROOT MODEL OUT_DIR
set -euo pipefail
synth=$1 fk=$2 three=$3 cmu=${MFGP_DATA:-$4} model=$5 out=$6
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=assimp_check.sh
source "$here/assimp_check.sh"
[ -f "$three/examples/jsm/loaders/BVHLoader.js" ] || { echo "FAIL: three.js not found at $three" >&2; exit 1; }
[ -f "$model" ] || { echo "FAIL: no model at $model (made by cli/synth-e2e)" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"
# name, skeleton, frames, generate flags
cases=(
  "02-stride 02/02.asf 150 --subject 02 --gait stride"
  "35-stride-on-08 08/08.asf 120 --subject 35 --gait stride --asf $cmu/08/08.asf"
  "walk-run-120hz 02/02.asf 400 --subject 02 --transition walk:run:100:300 --fps 120"
  "sampled 02/02.asf 90 --sample-subject --sample-gait --seed 5 --asf $cmu/02/02.asf"
)
for c in "${cases[@]}"; do
  read -r name skel frames flags <<<"$c"
  bvh="$out/$name.bvh" amc="$out/$name.amc" csv="$out/$name.fk.csv"
  # shellcheck disable=SC2086
  "$synth" generate --model "$model" $flags --frames "$frames" -o "$bvh" --amc "$amc" --data "$cmu" --no-reference --log-level warn >/dev/null
  grep -q "^Frames: $frames\$" "$bvh" || { echo "FAIL: $bvh does not say Frames: $frames" >&2; exit 1; }
  "$fk" "$cmu/$skel" "$amc" 1 "$csv"
  node "$here/bvh_check.mjs" "$three" "$bvh" "$csv" 1e-4
  assimp_check "$bvh"
done
echo "${#cases[@]} generated motions passed"
