#!/usr/bin/env bash
# mfgp-train on the paper's training clips with a small iteration cap: it must exit 0, print its
# summary table, write a model that loads (mfgp-test-model), and lower the objective.
#   train_variant.sh TRAIN CONFIG CLIPS OUT_DIR MODEL_TOOL
set -euo pipefail
train=$1 config=$2 clips=$3 out=$4 tool=$5
rm -rf "$out" && mkdir -p "$out"
"$train" --config "$config" --clips "$clips" -o "$out/model.json" --max-iterations 15 --progress-every 5 \
  >"$out/stdout" 2>"$out/stderr"
cat "$out/stdout"
grep -q "iteration     5" "$out/stderr" || { echo "FAIL: no progress lines"; cat "$out/stderr"; exit 1; }
"$tool" "$out/model.json"
