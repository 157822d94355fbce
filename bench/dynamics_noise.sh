#!/usr/bin/env bash
# How the GPDM family's fixed dynamics noise precision a4 (alpha[3]) moves Table 1's protocol on the
# validation clips (configs/unseen-validation.json, never the test clips): each config in --configs,
# as shipped except alpha[3], for each a4 in --a4, trained from seed sets 1-4 and 5-8 (--seed 1 and
# 5; 4 restarts, the 4-fit ensemble), then its validation table; prints per config and a4 the
# RMS / within 2 sd / NLPD of each seed set and their mean, with the baselines.
# Usage: bench/dynamics_noise.sh [--data DIR] [--out DIR] [--configs "gpdm gpdm-style bgpdm bgpdm-style"]
#          [--a4 "100 300 1000 3000"] [--max-iterations N]   (about 50 min for the defaults)
set -euo pipefail
source "$(dirname "$0")/../scripts/common.sh"
configs="gpdm gpdm-style bgpdm bgpdm-style" a4s="100 300 1000 3000" iterations=""
mfgp_option() {
  case "$1" in
    --configs) configs=$2 ;;
    --a4) a4s=$2 ;;
    --max-iterations) iterations=$2 ;;
    *) return 1 ;;
  esac
}
mfgp_options "bench/dynamics_noise.sh [--data DIR] [--out DIR] [--configs \"...\"] [--a4 \"...\"] [--max-iterations N]" \
  out/dynamics-noise "$@"
scripts/setup.sh  # the build dependencies and node
mfgp_build mfgp-train mfgp-predict
jobs=$(nproc 2>/dev/null || echo 2)
extra=()
[ -z "$iterations" ] || extra=(--max-iterations "$iterations")
mkdir -p "$out"
for c in $configs; do
  for a in $a4s; do
    cfg=$out/$c-a$a.json
    node -e 'const fs = require("fs"); const c = JSON.parse(fs.readFileSync(process.argv[1], "utf8"));
      c.dynamics.alpha[3] = Number(process.argv[2]); c.name += "-a" + process.argv[2];
      fs.writeFileSync(process.argv[3], JSON.stringify(c, null, 2));' "$PWD/configs/$c.json" "$a" "$cfg"
    for seed in 1 5; do
      m=$out/$c-a$a-s$seed
      [ -f "$m.json" ] || "$bin/mfgp-train" --config "$cfg" --clips configs/paper-train.json -o "$m.json" --seed "$seed" \
        --jobs "$jobs" "${extra[@]}" --log-level warn "${data_args[@]}" >/dev/null
      [ -f "$m/table.json" ] || "$bin/mfgp-predict" table --models "$m.json" --clips configs/unseen-validation.json \
        --protocol long --calibration --jobs "$jobs" -o "$m" --log-level warn "${data_args[@]}" >/dev/null
    done
    echo "$c a4 = $a: done ($SECONDS s)"
  done
done
node - "$out" "$configs" "$a4s" <<'JS'
const fs = require('fs');
const [out, configs, a4s] = process.argv.slice(2);
const f = (v, d = 3) => (Number.isFinite(v) ? v.toFixed(d) : 'n/a');
const read = (dir) => JSON.parse(fs.readFileSync(`${dir}/table.json`, 'utf8'));
const figures = (t, key) => [t.average[key], t.average_calibration[key].coverage2, t.average_calibration[key].nlpd];
const text = (x) => `${f(x[0])} / ${f(x[1], 2)} / ${f(x[2], 2)}`;
console.log('Validation clips (configs/unseen-validation.json), long protocol: RMS / within 2 sd / NLPD.\n');
console.log('| config | a4 | seeds 1-4 | seeds 5-8 | mean |');
console.log('| --- | ---: | --- | --- | --- |');
let baselines = null;
for (const c of configs.split(' ')) {
  for (const a of a4s.split(' ')) {
    const sets = [1, 5].map((s) => {
      const t = read(`${out}/${c}-a${a}-s${s}`);
      const key = Object.keys(t.average).find((k) => !['given-mean', 'training-mean', 'nearest-neighbour'].includes(k));
      if (!baselines) baselines = ['given-mean', 'training-mean'].map((b) => [b, figures(t, b)]);
      return figures(t, key);
    });
    const mean = sets[0].map((v, i) => (v + sets[1][i]) / 2);
    console.log(`| ${c} | ${a} | ${text(sets[0])} | ${text(sets[1])} | ${text(mean)} |`);
  }
}
for (const [b, x] of baselines) console.log(`| ${b} (baseline) | | | | ${text(x)} |`);
JS
