#!/usr/bin/env bash
# Accuracy of the inducing-point models against the exact ones on the paper's training set:
# the five models of [WFH07] Table 1 trained exact and with vfe at each M (inducing points
# learned; the GPDM variants' dynamics get as many), then Table 1 (long protocol) for all of them.
# Usage: bench/sparse_accuracy.sh [--data DIR] [--out DIR] [--inducing "50 100"] [--seeds K]
#   --seeds K  trains every model from seeds 1..K (one Table 1 per seed) and prints, per model and
#              approximation, the K averages, their mean and sd, and the average of the start with
#              the lowest final objective (what `mfgp-train --restarts K` would keep).
# About 4 min per seed on the 2-core machine.
set -euo pipefail
source "$(dirname "$0")/../scripts/common.sh"
inducing="50 100"
seeds=1
mfgp_option() {
  case "$1" in
    --inducing) inducing=$2 ;;
    --seeds) seeds=$2 ;;
    *) return 1 ;;
  esac
}
mfgp_options "bench/sparse_accuracy.sh [--data DIR] [--out DIR] [--inducing \"M...\"] [--seeds K]" out/sparse-accuracy "$@"
scripts/setup.sh  # the build dependencies and node (the summary over seeds)
mfgp_build mfgp-train mfgp-predict
mkdir -p "$out/models"
approximations=(exact)
for m in $inducing; do approximations+=("vfe-$m"); done
for seed in $(seq 1 "$seeds"); do
  suffix=""
  [ "$seeds" -gt 1 ] && suffix="-seed$seed"
  models=()
  for v in gpdm gpdm-style bgpdm bgpdm-style cdm-style; do
    for a in "${approximations[@]}"; do
      args=(--seed "$seed" --restarts 1)  # one start per seed (configs/cdm-style.json keeps the best of 4)
      [ "$a" != exact ] && args+=(--approximation vfe --inducing "${a#vfe-}")
      "$bin/mfgp-train" --config "configs/$v.json" --clips configs/paper-train.json -o "$out/models/$v-$a$suffix.json" \
        "${args[@]}" --threads "$(nproc 2>/dev/null || echo 2)" --log-level warn "${data_args[@]}" | tail -1 |
        cut -d'|' -f4,7,8 | sed "s/^/$v $a seed $seed: iterations, final objective, seconds:/"
      models+=("$out/models/$v-$a$suffix.json")
    done
  done
  echo
  "$bin/mfgp-predict" table --models "$(IFS=,; echo "${models[*]}")" --clips configs/paper-test.json --protocol long \
    -o "$out/table1$suffix" --log-level warn "${data_args[@]}"
done
[ "$seeds" -gt 1 ] || exit 0
echo
echo "## Table 1 averages (normalised units) over seeds 1..$seeds"
echo
node - "$out" "$seeds" "${approximations[@]}" <<'EOF'
const fs = require("fs");
const [out, seedsText, ...approximations] = process.argv.slice(2);
const seeds = Number(seedsText);
const label = (v, a) => (a === "exact" ? v : `${v} [vfe M=${a.slice(4)}]`);
const mean = (x) => x.reduce((s, v) => s + v, 0) / x.length;
const sd = (x) => Math.sqrt(x.reduce((s, v) => s + (v - mean(x)) ** 2, 0) / (x.length - 1));
const tables = [], objectives = {};
for (let s = 1; s <= seeds; ++s) tables.push(JSON.parse(fs.readFileSync(`${out}/table1-seed${s}/table.json`)));
console.log(`| model | approximation | ${tables.map((_, s) => `seed ${s + 1}`).join(" | ")} | mean | sd | best objective's | mean minus exact's |`);
console.log(`| --- | --- | ${tables.map(() => "---:").join(" | ")} | ---: | ---: | ---: | ---: |`);
for (const v of ["gpdm", "gpdm-style", "bgpdm", "bgpdm-style", "cdm-style"]) {
  let exactMean = 0;
  for (const a of approximations) {
    const avg = tables.map((t) => t.average[label(v, a)]);
    const obj = tables.map((_, s) =>
      JSON.parse(fs.readFileSync(`${out}/models/${v}-${a}-seed${s + 1}.json`)).training.final_objective);
    const best = obj.indexOf(Math.min(...obj));
    if (a === "exact") exactMean = mean(avg);
    const diff = a === "exact" ? "" : (mean(avg) - exactMean >= 0 ? "+" : "") + (mean(avg) - exactMean).toFixed(3);
    console.log(`| ${v} | ${a} | ${avg.map((x) => x.toFixed(3)).join(" | ")} | ${mean(avg).toFixed(3)} | ` +
                `${sd(avg).toFixed(3)} | ${avg[best].toFixed(3)} (seed ${best + 1}) | ${diff} |`);
  }
}
const given = tables.map((t) => t.average["given-mean"]);
console.log(`\nBaselines: given mean ${given[0].toFixed(3)}, training mean ${tables[0].average["training-mean"].toFixed(3)}, ` +
            `nearest neighbour ${tables[0].average["nearest-neighbour"].toFixed(3)} (they do not depend on the seed).`);
EOF
