#!/usr/bin/env bash
# The large training set (issue 11): the sparse stylistic CDM and B-GPDM (200 inducing points, vfe)
# trained on configs/cmu-locomotion.json (48 walk/run/stride clips, 4254 frames at 30 Hz, none of
# subjects 07, 09, 37), then Table 1 (long protocol) on the test clips of those unseen subjects
# (configs/unseen-test.json), beside the paper models trained on the paper's 314 frames.
# Usage: scripts/large.sh [--data DIR] [--out DIR]     (about 10 min on the 2-core machine)
set -euo pipefail
source "$(dirname "$0")/common.sh"
mfgp_options "scripts/large.sh [--data DIR] [--out DIR]" out/large "$@"
scripts/setup.sh --with-node build
mfgp_build mfgp-train mfgp-predict
threads=$(nproc 2>/dev/null || echo 2)
mkdir -p "$out/models"
echo "## Training on the paper's clips (configs/paper-train.json, 314 frames) and on configs/cmu-locomotion.json"
for v in cdm-style bgpdm-style; do
  echo
  echo "### $v (paper set, exact)"
  "$bin/mfgp-train" --config "configs/$v.json" \
    --clips configs/paper-train.json -o "$out/models/$v.json" --threads "$threads" --progress-every 5000 "${data_args[@]}"
  echo
  echo "### $v-sparse (48 clips, vfe, M = 200)"
  "$bin/mfgp-train" --config "configs/$v-sparse.json" \
    --clips configs/cmu-locomotion.json -o "$out/models/$v-sparse.json" --threads "$threads" --progress-every 1000 \
    "${data_args[@]}"
done
m=$out/models
echo
echo "## Table 1 on the unseen subjects' clips (07_02, 07_05 for 07_04, 37_01, 09_07)"
echo
"$bin/mfgp-predict" table --models "$m/cdm-style.json,$m/cdm-style-sparse.json,$m/bgpdm-style.json,$m/bgpdm-style-sparse.json" \
  --clips configs/unseen-test.json --protocol long --calibration -o "$out/table1-unseen" --log-level warn "${data_args[@]}"
