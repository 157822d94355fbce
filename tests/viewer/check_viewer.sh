#!/usr/bin/env bash
# The viewer of `mfgp-synth view` in headless Chromium (viewer_check.mjs): a real clip (02_02 at
# 30 Hz) and a motion generated from the end-to-end test's CDM (with its report), each beside
# mfgp's own forward kinematics of the same motion.
#   check_viewer.sh SYNTH FK_TOOL NODE_DIR CMU_ROOT MODEL OUT_DIR
set -euo pipefail
synth=$1 fk=$2 node_dir=$3 cmu=${MFGP_DATA:-$4} model=$5 out=$6
here=$(cd "$(dirname "$0")" && pwd)
chromium=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chromium" ] || { echo "FAIL: no chromium (scripts/setup.sh --with-browser installs it)" >&2; exit 1; }
[ -f "$node_dir/node_modules/puppeteer-core/package.json" ] ||
  { echo "FAIL: no puppeteer-core in $node_dir (scripts/setup.sh --with-node BUILD --with-browser)" >&2; exit 1; }
[ -f "$model" ] || { echo "FAIL: no model at $model (made by cli/synth-e2e)" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"
"$synth" convert --asf "$cmu/02/02.asf" --amc "$cmu/02/02_02.amc" --downsample 4 -o "$out/02_02.bvh" --log-level warn
"$fk" "$cmu/02/02.asf" "$cmu/02/02_02.amc" 4 "$out/02_02.fk.csv"
"$synth" generate --model "$model" --subject 02 --gait stride --frames 120 -o "$out/02-stride.bvh" \
  --amc "$out/02-stride.amc" --report "$out/02-stride.json" --data "$cmu" --no-reference --log-level warn >/dev/null
"$fk" "$cmu/02/02.asf" "$out/02-stride.amc" 1 "$out/02-stride.fk.csv"
"$synth" generate --model "$model" --subject 08 --gait run --frames 400 --fps 120 -o "$out/08-run-120hz.bvh" \
  --data "$cmu" --no-reference --log-level warn >/dev/null
"$synth" view "$out/02_02.bvh" "$out/02-stride.bvh" "$out/08-run-120hz.bvh" --labels "02_02 (real),02 stride,08 run 120 Hz" \
  --report "$out/02-stride.json" --title "mfgp viewer test" -o "$out/page.html" --log-level warn
echo "page: $out/page.html ($(stat -c %s "$out/page.html") bytes)"
node "$here/viewer_check.mjs" "$node_dir" "$chromium" "$out/page.html" "$out/page.png" "$out/02_02.fk.csv" "$out/02-stride.fk.csv"
