#!/usr/bin/env bash
# How far the paper's tables move with the seed: the five configs of [WFH07] Table 1 as shipped
# (configs/*.json, their restarts and ensembles included) trained from K disjoint seed sets, then
# Table 1 (long protocol) on the test clips and on the validation clips, and Table 2 (short) on
# its clips, for every seed; then per model and table the K averages' mean and sd, with the
# baselines and the paper's value. As in the main job, each seed's models get their variance scale
# fitted on the validation clips, and Tables 1 and 2 use it; the validation rows' calibration is
# the models' own, and the leave-one-clip-out calibration with the scale follows them.
# Usage: bench/seed_spread.sh [--data DIR] [--out DIR] [--seeds K] [--jobs J] [--tables "1 v 2"]
#   Seed k (1..K) trains config C from --seed 1 + (k - 1) R, R = C's train.restarts, so no two
#   seeds share a restart. --tables picks the tables (1: Table 1, v: Table 1 on
#   configs/unseen-validation.json, 2: Table 2). About 20 min per seed on the 2-core machine.
set -euo pipefail
source "$(dirname "$0")/../scripts/common.sh"
seeds=8 jobs=$(nproc 2>/dev/null || echo 2) tables="1 v 2"
mfgp_option() {
  case "$1" in
    --seeds) seeds=$2 ;;
    --jobs) jobs=$2 ;;
    --tables) tables=$2 ;;
    *) return 1 ;;
  esac
}
mfgp_options "bench/seed_spread.sh [--data DIR] [--out DIR] [--seeds K] [--jobs J] [--tables \"1 v 2\"]" \
  out/seed-spread "$@"
scripts/setup.sh  # the build dependencies and node (the summary)
mfgp_build mfgp-train mfgp-predict
variants=(gpdm gpdm-style bgpdm bgpdm-style cdm-style)
restarts_of() { node -e 'const c = require(process.argv[1]); console.log((c.train && c.train.restarts) || 1)' "$PWD/configs/$1.json"; }
for seed in $(seq 1 "$seeds"); do
  dir=$out/seed$seed
  mkdir -p "$dir/models"
  for v in "${variants[@]}"; do
    first=$(( 1 + (seed - 1) * $(restarts_of "$v") ))
    [ -f "$dir/models/$v.json" ] || "$bin/mfgp-train" --config "configs/$v.json" --clips configs/paper-train.json \
      -o "$dir/models/$v.json" --seed "$first" --jobs "$jobs" --log-level warn "${data_args[@]}" >/dev/null
  done
  m=$dir/models
  # The validation table first: it fits each model's variance scale (models/scaled), which Tables
  # 1 and 2 then use, as in the main job; without it they use the models as trained.
  [[ " $tables " == *" v "* ]] && m=$dir/models/scaled
  all="$m/gpdm.json,$m/gpdm-style.json,$m/bgpdm.json,$m/bgpdm-style.json,$m/cdm-style.json"
  trained="$dir/models/gpdm.json,$dir/models/gpdm-style.json,$dir/models/bgpdm.json,$dir/models/bgpdm-style.json"
  trained="$trained,$dir/models/cdm-style.json"
  for t in $(for x in $tables; do [ "$x" = v ] && echo v; done) $(for x in $tables; do [ "$x" != v ] && echo "$x"; done); do
    case $t in
      1) args=(--models "$all" --clips configs/paper-test.json --protocol long) ;;
      v) args=(--models "$trained" --clips configs/unseen-validation.json --protocol long
               --fit-variance-scale "$dir/models/scaled") ;;
      2) args=(--models "$m/bgpdm.json,$m/bgpdm-style.json,$m/cdm-style.json" --clips configs/paper-test-short.json
               --protocol short) ;;
    esac
    [ -f "$dir/table$t/table.json" ] || "$bin/mfgp-predict" table "${args[@]}" --jobs "$jobs" -o "$dir/table$t" \
      --log-level warn "${data_args[@]}" >/dev/null
  done
  echo "seed $seed: done ($SECONDS s)"
done
echo
node - "$out" "$seeds" "$tables" <<'EOF'
const fs = require("fs");
const [out, seedsText, tablesText] = process.argv.slice(2);
const seeds = Number(seedsText);
const mean = (x) => x.reduce((s, v) => s + v, 0) / x.length;
const sd = (x) => (x.length > 1 ? Math.sqrt(x.reduce((s, v) => s + (v - mean(x)) ** 2, 0) / (x.length - 1)) : NaN);
const f = (v, d = 3) => (Number.isFinite(v) ? v.toFixed(d) : "");
const names = { 1: "Table 1 (test clips)", v: "Table 1 protocol on the validation clips", 2: "Table 2 (short)" };
for (const t of tablesText.split(" ")) {
  const tables = [];
  for (let s = 1; s <= seeds; ++s) tables.push(JSON.parse(fs.readFileSync(`${out}/seed${s}/table${t}/table.json`)));
  const columns = [...tables[0].models, ...tables[0].baselines];
  const paper = {};
  for (const row of tables[0].rows) for (const [c, v] of Object.entries(row.paper_rms || {})) (paper[c] ||= []).push(v);
  console.log(`## ${names[t]}: averages over ${seeds} seeds, ${tables[0].unit}\n`);
  console.log("| column | mean | sd | min | max | degrees (mean) | within 2 sd (mean) | NLPD (mean) | paper |");
  console.log("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
  for (const c of columns) {
    const a = tables.map((x) => x.average[c]);
    const deg = tables.map((x) => x.average_deg[c]);
    const cov = tables.map((x) => x.average_calibration[c].coverage2).filter((v) => v !== null);
    const nlpd = tables.map((x) => x.average_calibration[c].nlpd).filter((v) => v !== null);
    const p = paper[c] ? mean(paper[c]) : NaN;  // over the paper's rows that are present here
    console.log(`| ${c} | ${f(mean(a))} | ${f(sd(a))} | ${f(Math.min(...a))} | ${f(Math.max(...a))} | ${f(mean(deg), 1)} | ` +
                `${cov.length ? f(mean(cov)) : ""} | ${nlpd.length ? f(mean(nlpd)) : ""} | ${f(p, 2)} |`);
  }
  if (t === "v" && fs.existsSync(`${out}/seed1/models/scaled/variance_scale.json`)) {
    console.log("");
    console.log("| column (variance scale, leave one clip out) | within 2 sd (mean) | NLPD (mean) | NLPD sd |");
    console.log("| --- | ---: | ---: | ---: |");
    const fits = [];
    for (let s = 1; s <= seeds; ++s) fits.push(JSON.parse(fs.readFileSync(`${out}/seed${s}/models/scaled/variance_scale.json`)));
    for (const m of fits[0].models) {
      const of = fits.map((x) => x.models.find((y) => y.column === m.column).average.leave_one_clip_out);
      const n = of.map((x) => x.nlpd);
      console.log(`| ${m.column} | ${f(mean(of.map((x) => x.coverage2)))} | ${f(mean(n))} | ${f(sd(n))} |`);
    }
  }
  console.log("");
  console.log(`Per seed: ${columns.map((c) => `${c} ${tables.map((x) => f(x.average[c])).join(" ")}`).join("; ")}\n`);
}
EOF
