#!/usr/bin/env bash
# Sparse models end to end on the paper's training clips: mfgp-train --approximation/--inducing and a
# sparse configuration; the model file, a prediction table (the sparse column labelled and finite),
# one clip with variances, a generated motion and the latent plot from the sparse models; and the
# error for more inducing points than frames.
#   sparse_e2e.sh TRAIN PREDICT SYNTH SOURCE_DIR OUT_DIR
set -euo pipefail
train=$1 predict=$2 synth=$3 src=$4 out=$5
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
"$train" --config "$src/configs/cdm-style.json" --clips "$src/configs/paper-train.json" -o "$out/cdm.json" \
  --approximation vfe --inducing 40 --max-iterations 300 --restarts 1 --log-level info 2>"$out/cdm.log" >/dev/null
grep -q "approximation vfe: M = 40 inducing points (kmeans, learned)" "$out/cdm.log" || fail "train log names the approximation"
"$train" --config "$src/configs/bgpdm-style-sparse.json" --clips "$src/configs/paper-train.json" -o "$out/bgpdm.json" \
  --approximation fitc --inducing 30 --max-iterations 100 --log-level warn >/dev/null
node -e 'const m = require(process.argv[1]), n = require(process.argv[2]);
  if (m.config.approximation.type !== "vfe" || m.inducing.mapping.content.length !== 40) process.exit(1);
  if (n.config.approximation.type !== "fitc" || n.inducing.dynamics.length !== 30) process.exit(1);' \
  "$out/cdm.json" "$out/bgpdm.json" || fail "model files hold the approximation and the inducing inputs"
"$predict" table --models "$out/cdm.json,$out/bgpdm.json" --clips "$src/configs/paper-test-short.json" --protocol long \
  --calibration -o "$out/table" --log-level warn >"$out/table.md"
grep -q '| clip | cdm-style \[vfe M=40\] | bgpdm-style-sparse \[fitc M=30\] |' "$out/table.md" || fail "table columns: $(grep '| clip' "$out/table.md" | head -1)"
node -e 'const t = require(process.argv[1]);
  for (const c of t.models) if (!(t.average[c] > 0 && t.average[c] < 3)) { console.log(c, t.average[c]); process.exit(1); }' \
  "$out/table/table.json" || fail "table averages finite and sane"
"$predict" clip --model "$out/bgpdm.json" --asf 07/07.asf --amc 07/07_02.amc -o "$out/clip.csv" --log-level warn >/dev/null
head -1 "$out/clip.csv" | grep -q 'var\.' || fail "clip CSV has variance columns"
"$synth" generate --model "$out/cdm.json" --subject 02 --gait stride --frames 60 -o "$out/g.bvh" --log-level warn >/dev/null
grep -q '^Frames: 60$' "$out/g.bvh" || fail "generated BVH"
"$synth" latent --model "$out/bgpdm.json" -o "$out/latent.svg" --log-level warn
grep -q '<svg' "$out/latent.svg" || fail "latent plot"
set +e
"$train" --config "$src/configs/cdm-style.json" --clips "$src/configs/paper-train.json" -o "$out/big.json" \
  --approximation dtc --inducing 1000 2>"$out/big.err"
rc=$?
set -e
[ "$rc" = 2 ] || fail "M > N: exit $rc, expected 2"
grep -q 'approximation.inducing: 1000 inducing points for 314 training frames' "$out/big.err" || fail "M > N message: $(cat "$out/big.err")"
[ ! -e "$out/big.json" ] || fail "no model written for M > N"
echo "sparse end to end: ok"
