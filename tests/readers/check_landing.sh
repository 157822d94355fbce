#!/usr/bin/env bash
# The landing figures (analysis/landing.h) recomputed from the BVH alone by three.js's BVHLoader
# (landing_check.mjs) and compared with mfgp's report: three real clips through `mfgp-synth
# convert --report` (a walk and a run at 30 Hz, the walk at 120 Hz; at their detected contacts)
# and a sampled style through `mfgp-synth generate --report`.
#   check_landing.sh SYNTH THREE_DIR CMU_ROOT MODEL OUT_DIR
set -euo pipefail
synth=$1 three=$2 cmu=${MFGP_DATA:-$3} model=$4 out=$5
here=$(cd "$(dirname "$0")" && pwd)
[ -f "$three/examples/jsm/loaders/BVHLoader.js" ] || { echo "FAIL: three.js not found at $three" >&2; exit 1; }
[ -f "$model" ] || { echo "FAIL: no model at $model (made by cli/synth-e2e)" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"
# clip, downsampling (1: the clip's own 120 Hz)
for c in "02/02_01 4" "09/09_01 4" "02/02_01 1"; do
  read -r clip step <<<"$c"
  name=$(basename "$clip")-$step
  "$synth" convert --asf "$(dirname "$clip")/$(dirname "$clip").asf" --amc "$clip.amc" --downsample "$step" \
    -o "$out/$name.bvh" --report "$out/$name.json" --data "$cmu" --log-level warn
  node "$here/landing_check.mjs" "$three" "$out/$name.bvh" "$out/$name.json"
done
"$synth" generate --model "$model" --sample-subject --sample-gait --seed 3 --frames 150 -o "$out/sampled.bvh" \
  --report "$out/sampled.json" --data "$cmu" --no-reference --log-level warn >/dev/null
node "$here/landing_check.mjs" "$three" "$out/sampled.bvh" "$out/sampled.json"
echo "4 motions passed"
