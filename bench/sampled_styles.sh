#!/usr/bin/env bash
# Plausibility of sampled styles (issue "motions an animator can use"): `mfgp-synth generate
# --sample-subject --sample-gait` for seeds 1..N (default 100), 240 frames at 30 Hz, from the main
# job's stylistic CDM, for each sampler (--sample-within hull, gaussian, range), with the root
# following the feet; each report also holds the figures with the model's root velocity. Prints,
# per sampler: the cadence range and how many motions leave 0.6..2.0 Hz, the foot skate with the
# model's root and with the root following the feet (mean, 95th percentile, max) and against the
# real clips of the nearest gait, the every-foot skate, and the distance to the learned hull.
# Two more rows: hull with --foot-lock, and the paper's Gaussian with the model's root and --foot-lock.
# Usage: bench/sampled_styles.sh [--model M] [--seeds N] [--data DIR] [--out DIR]   (about 1 min)
set -euo pipefail
cd "$(dirname "$0")/.."
data_args=()
model=out/demo/models/cdm-style.json
seeds=100
out=out/sampled-styles
while [ $# -gt 0 ]; do
  case "$1" in
    --model) model=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --data) data_args=(--data "$2"); shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "usage: bench/sampled_styles.sh [--model M] [--seeds N] [--data DIR] [--out DIR]" >&2; exit 1 ;;
  esac
done
[ -f "$model" ] || { echo "no model at $model: run scripts/demo.sh first (or give --model)" >&2; exit 1; }
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc 2>/dev/null || echo 2)" --target mfgp-synth >/dev/null
rm -rf "$out" && mkdir -p "$out"
for mode in hull gaussian range hull+lock gaussian+model-root+lock; do
  flags=(--sample-within "${mode%%+*}")
  case $mode in *lock) flags+=(--foot-lock) ;; esac
  case $mode in *model-root*) flags+=(--root-from model) ;; esac
  for seed in $(seq 1 "$seeds"); do
    build/apps/mfgp-synth generate --model "$model" --sample-subject --sample-gait --seed "$seed" --frames 240 \
      "${flags[@]}" -o "$out/$mode-$seed.bvh" --report "$out/$mode-$seed.json" --log-level error \
      "${data_args[@]}" >/dev/null
  done
done
node - "$out" "$seeds" <<'JS'
const fs = require('fs');
const [dir, n] = [process.argv[2], Number(process.argv[3])];
const q = (a, p) => { const s = [...a].sort((x, y) => x - y); return s[Math.min(s.length - 1, Math.floor(p * (s.length - 1) + 0.5))]; };
const f = (v, d = 3) => (v === null || v === undefined || Number.isNaN(v) ? 'n/a' : v.toFixed(d));
const stats = (a) => `${f(a.reduce((x, y) => x + y, 0) / a.length)} / ${f(q(a, 0.95))} / ${f(Math.max(...a))}`;
console.log(`Sampled styles, seeds 1..${n}, 240 frames at 30 Hz. Skate: mean / 95th percentile / max over the motions of each motion's mean skate (m/s).\n`);
console.log('| sampler | cadence min..max (Hz) | outside 0.6..2.0 Hz | skate, model root | skate, output | every-foot skate, output | ratio to real clips of the nearest gait, output (max) | over 1.5x | hull distance subject / gait (max) | redrawn | foot lock: p95 hip/knee change (deg), max | max root drop (m) |');
console.log('| --- | --- | ---: | --- | --- | --- | ---: | ---: | --- | ---: | --- | ---: |');
for (const mode of ['hull', 'gaussian', 'range', 'hull+lock', 'gaussian+model-root+lock']) {
  const r = [];
  for (let s = 1; s <= n; ++s) r.push(JSON.parse(fs.readFileSync(`${dir}/${mode}-${s}.json`, 'utf8')));
  const cad = r.map((x) => x.plausibility.cadence_hz).filter((v) => v !== null);
  const outside = r.filter((x) => x.plausibility.cadence_hz === null || x.plausibility.cadence_hz < 0.6 || x.plausibility.cadence_hz > 2.0).length;
  const before = r.map((x) => x.plausibility.skate_model_root_m_per_s);
  const after = r.map((x) => x.plausibility.skate_m_per_s);
  const every = r.map((x) => x.plausibility.skate_every_foot_m_per_s);
  const ratio = r.map((x) => x.plausibility.skate_m_per_s / x.references[0].skate.mean_m_per_s);
  const hs = r.map((x) => x.plausibility.hull_distance.subject), hg = r.map((x) => x.plausibility.hull_distance.gait);
  const redrawn = r.reduce((a, x) => a + x.plausibility.rejected_samples, 0);
  const lock = r.filter((x) => x.plausibility.foot_lock_changes).map((x) => x.plausibility.foot_lock_changes);
  const lockText = lock.length ? `${f(q(lock.map((l) => l.p95_hip_knee_change_deg), 0.95), 1)}, ${f(Math.max(...lock.map((l) => Math.max(l.max_hip_change_deg, l.max_knee_change_deg))), 1)}` : '';
  const dropText = lock.length ? f(Math.max(...lock.map((l) => l.max_root_drop_m))) : '';
  console.log(`| ${mode} | ${f(Math.min(...cad), 2)}..${f(Math.max(...cad), 2)} | ${outside} | ${stats(before)} | ${stats(after)} | ${stats(every)} | ${f(Math.max(...ratio), 2)} | ${ratio.filter((v) => v > 1.5).length} | ${f(Math.max(...hs))} / ${f(Math.max(...hg))} | ${redrawn} | ${lockText} | ${dropText} |`);
}
JS
