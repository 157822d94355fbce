#!/usr/bin/env bash
# mfgp-predict end to end on real CMU clips with small iteration counts: trains a small stylistic
# CDM (15 iterations) and a 2-member stylistic GPDM ensemble, runs `table` (long and short) and
# `clip` (CSV, BVH, plot), and checks the outputs' shape.
#   predict_e2e.sh TRAIN PREDICT SOURCE_DIR OUT_DIR
set -euo pipefail
train=$1 predict=$2 src=$3 out=$4
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
"$train" --config "$src/configs/cdm-style.json" --clips "$src/configs/paper-train.json" -o "$out/m.json" \
  --max-iterations 15 --restarts 1 --log-level warn >/dev/null
"$predict" table --models "$out/m.json" --clips "$src/tests/cli/predict-list.json" --protocol long \
  --max-iterations 10 --starts 1 -o "$out/long" >"$out/long.md" 2>"$out/long.err"
cat "$out/long.md"
grep -q '^| 07_02 | [0-9]' "$out/long.md" || fail "no 07_02 row"
grep -q '^| 16_35 | [0-9]' "$out/long.md" || fail "no 16_35 row"
grep -q '^| 07_12 (missing) |' "$out/long.md" || fail "missing clip not marked"
grep -q 'nearest-neighbour' "$out/long.md" || fail "no baseline columns"
grep -q "07_12 .*marked missing" "$out/long.err" || fail "no note about the missing clip"
for key in '"protocol": "long"' '"models": \[' '"rows": \[' '"average": {' '"rms_deg": {'; do
  grep -q "$key" "$out/long/table.json" || fail "table.json lacks $key"
done
[ "$(grep -c '"clip":' "$out/long/table.json")" = 3 ] || fail "table.json should hold 3 rows"
head -1 "$out/long/table.csv" | grep -q '^protocol,clip,missing,column,rms' || fail "table.csv header"
"$predict" table --models "$out/m.json" --clips "$src/tests/cli/predict-list.json" --protocol short --count 3 \
  --max-iterations 5 --starts 1 --no-baselines -o "$out/short" >"$out/short.md" 2>/dev/null
grep -q '^| 07_02 | [0-9.]* ± [0-9.]*' "$out/short.md" || fail "short table lacks mean ± stderr"
grep -q '"stderr": {' "$out/short/table.json" || fail "short table.json lacks stderr"
"$predict" clip --model "$out/m.json" --asf 07/07.asf --amc 07/07_02.amc --given 25 --predict 40 \
  --max-iterations 10 --starts 1 -o "$out/pred.csv" >"$out/clip.md" 2>/dev/null
cat "$out/clip.md"
[ "$(wc -l <"$out/pred.csv")" = 41 ] || fail "pred.csv should hold a header and 40 rows"
head -1 "$out/pred.csv" | grep -q '^clip,frame,source_frame,rms,latent_distance,pred.root.exp_x.*true.root.exp_x.*var.root.exp_x' \
  || fail "pred.csv header"
grep -q '| within 2 sd | NLPD |' "$out/clip.md" || fail "clip summary lacks calibration"
# --condition training keeps the old behaviour: the same content, another posterior, another error.
"$predict" clip --model "$out/m.json" --asf 07/07.asf --amc 07/07_02.amc --given 25 --predict 40 \
  --max-iterations 10 --starts 1 --condition training -o "$out/pred-training.csv" >"$out/clip-training.md" 2>/dev/null
cmp -s "$out/pred.csv" "$out/pred-training.csv" && fail "--condition training changed nothing"
rms_given=$(awk -F'|' '/cdm-style/{print $6}' "$out/clip.md"); rms_training=$(awk -F'|' '/cdm-style/{print $6}' "$out/clip-training.md")
echo "RMS conditioned on training + given:$rms_given, on training only:$rms_training"
# Calibration in the table: the Markdown section with --calibration, and table.json always.
"$predict" table --models "$out/m.json" --clips "$src/tests/cli/predict-list.json" --protocol long \
  --max-iterations 10 --starts 1 --calibration -o "$out/calib" >"$out/calib.md" 2>/dev/null
grep -q '^Calibration: fraction of predicted values within' "$out/calib.md" || fail "no calibration section"
grep -q '^| 07_02 | [0-9.]* / [0-9.-]* |' "$out/calib.md" || fail "calibration row of 07_02"
grep -q '"calibration": {' "$out/calib/table.json" || fail "table.json lacks calibration"
grep -q '"conditioned": "training + given"' "$out/calib/table.json" || fail "table.json lacks the extrapolation details"
# An ensemble of two stylistic GPDM fits (two jobs), sampled future content: the column names the
# fits, the clip's BVH files play the given frames then the prediction (65 frames), the plot has
# one band per feature.
"$train" --config "$src/configs/gpdm-style.json" --clips "$src/configs/paper-train.json" -o "$out/e.json" \
  --max-iterations 15 --restarts 2 --ensemble 2 --jobs 2 --log-level warn >"$out/e.md"
grep -q '"members": \[' "$out/e.json" || fail "the ensemble file holds no members"
grep -q '(member 2)' "$out/e.md" || fail "the training table does not mark the second member"
"$predict" clip --model "$out/e.json" --asf 07/07.asf --amc 07/07_02.amc --given 25 --predict 40 \
  --max-iterations 10 --starts 1 --gpdm-future sample --samples 20 -o "$out/e.csv" --bvh "$out/e-pred.bvh" \
  --truth-bvh "$out/e-true.bvh" --plot "$out/e.svg" >"$out/e-clip.md" 2>/dev/null
cat "$out/e-clip.md"
grep -q '| gpdm-style \[2 fits\] | 07_02 |' "$out/e-clip.md" || fail "the clip summary does not name the ensemble"
for f in e-pred.bvh e-true.bvh; do
  grep -q '^Frames: 65$' "$out/$f" || fail "$f should hold 25 given + 40 predicted frames"
done
[ "$(grep -c '<polygon ' "$out/e.svg")" = 6 ] || fail "the plot should draw six bands"
# --sample-evidence changes the prediction (0: equal weights), and the table records it.
"$predict" clip --model "$out/e.json" --asf 07/07.asf --amc 07/07_02.amc --given 25 --predict 40 \
  --max-iterations 10 --starts 1 --gpdm-future sample --samples 20 --sample-evidence 0 -o "$out/e0.csv" \
  >/dev/null 2>&1 || fail "the prediction with --sample-evidence 0 failed"
cmp -s "$out/e.csv" "$out/e0.csv" && fail "--sample-evidence 0 predicts the same as the default"
# --gpdm-future moments predicts, and otherwise than the samples.
"$predict" clip --model "$out/e.json" --asf 07/07.asf --amc 07/07_02.amc --given 25 --predict 40 \
  --max-iterations 10 --starts 1 --gpdm-future moments -o "$out/mm.csv" \
  >/dev/null 2>&1 || fail "the prediction with --gpdm-future moments failed"
[ "$(wc -l <"$out/mm.csv")" = "$(wc -l <"$out/e.csv")" ] || fail "--gpdm-future moments wrote another number of rows"
cmp -s "$out/e.csv" "$out/mm.csv" && fail "--gpdm-future moments predicts the same as the samples"
"$predict" table --models "$out/e.json,$out/m.json" --clips "$src/tests/cli/predict-list.json" --protocol long \
  --max-iterations 5 --starts 1 --gpdm-future sample --samples 10 --unit 2 --no-baselines -o "$out/unit" \
  >"$out/unit.md" 2>/dev/null
grep -q '^RMS in the normalisation of cdm-style' "$out/unit.md" || fail "the table does not say its unit"
grep -q '"unit": "the normalisation of cdm-style' "$out/unit/table.json" || fail "table.json does not say its unit"
grep -q '"sample_evidence": 0.002' "$out/unit/table.json" || fail "table.json does not record the sample evidence"
# --fit-variance-scale: fitted on the table's clips (07_02 and 16_35; 07_12 is missing), the scaled
# copies predict the same means with other variances, the table records the scale, and
# --no-variance-scale restores the model's own.
"$predict" table --models "$out/m.json,$out/e.json" --clips "$src/tests/cli/predict-list.json" --protocol long \
  --max-iterations 10 --starts 1 --samples 10 -o "$out/vs-table" --fit-variance-scale "$out/vs" \
  >"$out/vs.md" 2>"$out/vs.err" || fail "--fit-variance-scale failed: $(tail -3 "$out/vs.err")"
grep -q '^## Variance scale fitted on these clips' "$out/vs.md" || fail "no variance-scale section"
grep -q "^| cdm-style | [0-9.]* / [0-9.-]* | [0-9.]* / [0-9.-]* | [0-9.]* / [0-9.]* / [0-9.]* | $out/vs/m.json |" "$out/vs.md" \
  || fail "variance-scale row of cdm-style: $(grep '^| cdm-style' "$out/vs.md")"
grep -q '| given-mean (baseline) |' "$out/vs.md" || fail "the variance-scale section lacks the baselines"
for f in m.json e.json variance_scale.json; do [ -s "$out/vs/$f" ] || fail "no $f"; done
grep -q '"fitted_on": "predict-list.json, long protocol, 2 clips"' "$out/vs/m.json" || fail "the scaled model does not say what it was fitted on"
grep -q '"leave_one_clip_out": {' "$out/vs/variance_scale.json" || fail "variance_scale.json lacks the cross-fitted scores"
"$predict" clip --model "$out/vs/m.json" --asf 07/07.asf --amc 07/07_02.amc --given 25 --predict 40 \
  --max-iterations 10 --starts 1 -o "$out/vs-pred.csv" >/dev/null 2>&1 || fail "the scaled model does not predict"
"$predict" clip --model "$out/vs/m.json" --asf 07/07.asf --amc 07/07_02.amc --given 25 --predict 40 \
  --max-iterations 10 --starts 1 --no-variance-scale -o "$out/vs-off.csv" >/dev/null 2>&1 || fail "--no-variance-scale failed"
cmp -s "$out/vs-off.csv" "$out/pred.csv" || fail "--no-variance-scale does not give the model's own prediction"
cmp -s "$out/vs-pred.csv" "$out/pred.csv" && fail "the scaled model predicts the same variances"
pred_cols() { cut -d, -f1-94 "$1"; }  # clip, frame, source frame, RMS, latent distance and the 89 means
[ "$(pred_cols "$out/vs-pred.csv")" = "$(pred_cols "$out/pred.csv")" ] || fail "the scale changed the predicted means"
"$predict" table --models "$out/vs/m.json" --clips "$src/tests/cli/predict-list.json" --protocol long \
  --max-iterations 10 --starts 1 -o "$out/vs-scaled" >/dev/null 2>&1 || fail "the table of the scaled model failed"
grep -q '"cdm-style": "predict-list.json, long protocol, 2 clips"' "$out/vs-scaled/table.json" \
  || fail "table.json does not record the variance scale"
echo "10 passed, 0 failed"
