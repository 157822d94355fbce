#!/usr/bin/env bash
# Accuracy of the inducing-point models against the exact ones on the paper's training set:
# the five models of [WFH07] Table 1 trained exact and with vfe at M = 50 and 100 (inducing points
# learned; the GPDM variants' dynamics get as many), then Table 1 (long protocol) for all fifteen.
# Usage: bench/sparse_accuracy.sh [--data DIR] [--out DIR]   (about 15 min on the 2-core machine)
set -euo pipefail
source "$(dirname "$0")/../scripts/common.sh"
mfgp_options "bench/sparse_accuracy.sh [--data DIR] [--out DIR]" out/sparse-accuracy "$@"
mfgp_build mfgp-train mfgp-predict
mkdir -p "$out/models"
models=()
for v in gpdm gpdm-style bgpdm bgpdm-style cdm-style; do
  for a in exact vfe-50 vfe-100; do
    args=()
    [ "$a" != exact ] && args=(--approximation vfe --inducing "${a#vfe-}")
    start=$(date +%s)
    "$bin/mfgp-train" --config "configs/$v.json" --clips configs/paper-train.json -o "$out/models/$v-$a.json" \
      "${args[@]}" --threads "$(nproc 2>/dev/null || echo 2)" --log-level warn "${data_args[@]}" | tail -1 | cut -d'|' -f4,7,8 |
      sed "s/^/$v $a: iterations, final objective, seconds:/"
    models+=("$out/models/$v-$a.json")
  done
done
echo
"$bin/mfgp-predict" table --models "$(IFS=,; echo "${models[*]}")" --clips configs/paper-test.json --protocol long \
  -o "$out/table1" --log-level warn "${data_args[@]}"
