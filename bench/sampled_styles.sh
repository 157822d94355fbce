#!/usr/bin/env bash
# Plausibility of sampled styles (issue "motions an animator can use"): `mfgp-synth generate
# --sample-subject --sample-gait` for seeds 1..N (default 100), 240 frames at 30 Hz, from the main
# job's stylistic CDM, for each sampler (--sample-within hull, gaussian, range), with the root
# following the feet at the contacts learned from the training clips and the foot lock pinning them
# (the defaults; synth/contacts.h); each report also holds the figures with the model's root
# velocity and before the lock. Prints, per variant: the cadence range and how many motions leave
# 0.6..2.0 Hz, the foot skate at the learned contacts with the model's root and of the output (mean,
# 95th percentile, max) and against the real clips of the nearest gait at their own contacts, the
# lowest-point and every-foot skate, the foot clearance, the distance to the learned hull and what
# the lock changed; then how the feet land (analysis/landing.h) against the real clips of the
# nearest gait: the low-ankle speed, the approach speed, the stride length and the time a leg is
# down, with the targets of issue 27. Variants: +nolock (--no-foot-lock), +detected (--contacts detected: the root
# follows the lowest foot point, the lock pins what it detects), +model-root (--root-from model), +nostill (--still-speed 0: learned contacts as regressed), +all (--hull-blend all: walk/run blends too), +nobound (--stride-redraws 0: no stride bound), +clear05 / +clear25 (--swing-clearance 0.05 / 0.25: swinging ankles kept above that percentile of the real clips').
# Usage: bench/sampled_styles.sh [--model M] [--seeds N] [--first F] [--data DIR] [--out DIR]   (about 3 min)
#   seeds F..F+N-1 (default 1..100; the options were chosen on 101..200: --first 101)
set -euo pipefail
source "$(dirname "$0")/../scripts/common.sh"
model=out/demo/models/cdm-style.json
seeds=100
first=1
mfgp_option() {
  case "$1" in
    --model) model=$2 ;;
    --seeds) seeds=$2 ;;
    --first) first=$2 ;;
    *) return 1 ;;
  esac
}
mfgp_options "bench/sampled_styles.sh [--model M] [--seeds N] [--first F] [--data DIR] [--out DIR]" out/sampled-styles "$@"
[ -f "$model" ] || { echo "no model at $model: run scripts/demo.sh first (or give --model)" >&2; exit 1; }
mfgp_build mfgp-synth
rm -rf "$out" && mkdir -p "$out"
modes=(hull hull+nobound hull+clear05 hull+clear25 hull+all hull+nostill hull+nolock hull+detected hull+detected+nolock gaussian gaussian+nolock range
       gaussian+model-root gaussian+model-root+nolock)
for mode in "${modes[@]}"; do
  flags=(--sample-within "${mode%%+*}")
  case $mode in *nolock*) flags+=(--no-foot-lock) ;; esac
  case $mode in *model-root*) flags+=(--root-from model) ;; esac
  case $mode in *detected*) flags+=(--contacts detected) ;; esac
  case $mode in *nostill*) flags+=(--still-speed 0) ;; esac
  case $mode in *+all*) flags+=(--hull-blend all) ;; esac
  case $mode in *nobound*) flags+=(--stride-redraws 0) ;; esac
  case $mode in *clear05*) flags+=(--swing-clearance 0.05) ;; *clear25*) flags+=(--swing-clearance 0.25) ;; esac
  for seed in $(seq "$first" $((first + seeds - 1))); do
    "$bin/mfgp-synth" generate --model "$model" --sample-subject --sample-gait --seed "$seed" --frames 240 \
      "${flags[@]}" -o "$out/$mode-$seed.bvh" --report "$out/$mode-$seed.json" --log-level error \
      "${data_args[@]}" >/dev/null
  done
done
node - "$out" "$seeds" "$first" "${modes[@]}" <<'JS'
const fs = require('fs');
const [dir, n, first] = [process.argv[2], Number(process.argv[3]), Number(process.argv[4])];
const last = first + n - 1;
const q = (a, p) => { const s = [...a].sort((x, y) => x - y); return s[Math.min(s.length - 1, Math.floor(p * (s.length - 1) + 0.5))]; };
const f = (v, d = 3) => (v === null || v === undefined || Number.isNaN(v) ? 'n/a' : v.toFixed(d));
const stats = (a) => `${f(a.reduce((x, y) => x + y, 0) / a.length)} / ${f(q(a, 0.95))} / ${f(Math.max(...a))}`;
console.log(`Sampled styles, seeds ${first}..${last}, 240 frames at 30 Hz. Skate: mean / 95th percentile / max over the motions of each motion's mean skate (m/s).\n`);
console.log('| sampler | cadence min..max (Hz) | outside 0.6..2.0 Hz | skate at the learned contacts, model root | skate at the learned contacts, output | ratio to real clips of the nearest gait at their contacts, output (max) | over 1.5x | lowest-point skate, output | every-foot skate, output | hull distance subject / gait (max) | redrawn | clearance, min of the two legs: mean / min (m) | foot lock: p95 hip/knee change (deg), max | max root drop (m) |');
console.log('| --- | --- | ---: | --- | --- | ---: | ---: | --- | --- | --- | ---: | --- | --- | ---: |');
for (const mode of process.argv.slice(5)) {
  const r = [];
  for (let s = first; s <= last; ++s) r.push(JSON.parse(fs.readFileSync(`${dir}/${mode}-${s}.json`, 'utf8')));
  const cad = r.map((x) => x.plausibility.cadence_hz).filter((v) => v !== null);
  const outside = r.filter((x) => x.plausibility.cadence_hz === null || x.plausibility.cadence_hz < 0.6 || x.plausibility.cadence_hz > 2.0).length;
  const before = r.map((x) => x.plausibility.skate_at_learned_contacts_model_root_m_per_s);
  const after = r.map((x) => x.plausibility.skate_at_learned_contacts_m_per_s);
  const lowest = r.map((x) => x.plausibility.skate_m_per_s);
  const every = r.map((x) => x.plausibility.skate_every_foot_m_per_s);
  const ratio = r.map((x) => x.plausibility.skate_at_learned_contacts_m_per_s / x.references[0].skate_at_contacts_m_per_s);
  const hs = r.map((x) => x.plausibility.hull_distance.subject), hg = r.map((x) => x.plausibility.hull_distance.gait);
  const clear = r.map((x) => Math.min(...x.plausibility.clearance_m));
  const redrawn = r.reduce((a, x) => a + x.plausibility.rejected_samples + x.plausibility.stride_bound.redraws, 0);
  const lock = r.filter((x) => x.plausibility.foot_lock_changes).map((x) => x.plausibility.foot_lock_changes);
  const lockText = lock.length ? `${f(q(lock.map((l) => l.p95_hip_knee_change_deg), 0.95), 1)}, ${f(Math.max(...lock.map((l) => Math.max(l.max_hip_change_deg, l.max_knee_change_deg))), 1)}` : '';
  const dropText = lock.length ? f(Math.max(...lock.map((l) => l.max_root_drop_m))) : '';
  console.log(`| ${mode} | ${f(Math.min(...cad), 2)}..${f(Math.max(...cad), 2)} | ${outside} | ${stats(before)} | ${stats(after)} | ${f(Math.max(...ratio), 2)} | ${ratio.filter((v) => v > 1.5).length} | ${stats(lowest)} | ${stats(every)} | ${f(Math.max(...hs))} / ${f(Math.max(...hg))} | ${redrawn} | ${f(clear.reduce((a, b) => a + b, 0) / clear.length)} / ${f(Math.min(...clear))} | ${lockText} | ${dropText} |`);
}
// How the feet land (analysis/landing.h), against the real clips of the nearest gait.
console.log(`\nHow the feet land against the real clips of each motion's nearest gait (ratios sample / real; targets: every low-ankle ratio within 1.5x and the median within 1.1x, approach within 1.5x, stride inside the real range widened by 15%, no walk or stride with a leg down under 15% of the frames, skate at the learned contacts at most 0.01 m/s).\n`);
console.log('| sampler | low-ankle speed ratio: median / max | over 1.5x | approach speed ratio: median / max | over 1.5x | stride outside the widened range | walks and strides with a leg down < 15%: detected / learned | skate at the learned contacts, max (m/s) |');
console.log('| --- | --- | ---: | --- | ---: | ---: | --- | ---: |');
for (const mode of process.argv.slice(5)) {
  const low = [], appr = [];
  let strideOut = 0, downDetected = 0, downLearned = 0, skateMax = 0;
  for (let s = first; s <= last; ++s) {
    const x = JSON.parse(fs.readFileSync(`${dir}/${mode}-${s}.json`, 'utf8'));
    const p = x.plausibility, ref = x.references[0];
    low.push(p.landing.low_ankle_speed_m_per_s / ref.landing.low_ankle_speed_m_per_s);
    appr.push(p.landing.approach_speed_m_per_s / ref.landing.approach_speed_m_per_s);
    const [lo, hi] = ref.stride_length_m;
    if (!(p.stride_length_m >= lo / 1.15 && p.stride_length_m <= hi * 1.15)) ++strideOut;
    if (x.styles.gait.nearest !== 'run') {
      if (p.landing.min_down_fraction < 0.15) ++downDetected;
      if (Math.min(...p.learned_contacts.down_fraction) < 0.15) ++downLearned;
    }
    skateMax = Math.max(skateMax, p.skate_at_learned_contacts_m_per_s);
  }
  const fin = (a) => a.filter((v) => Number.isFinite(v));
  console.log(`| ${mode} | ${f(q(fin(low), 0.5), 2)} / ${f(Math.max(...fin(low)), 2)} | ${low.filter((v) => !(v <= 1.5)).length} | ${f(q(fin(appr), 0.5), 2)} / ${f(Math.max(...fin(appr)), 2)} | ${appr.filter((v) => !(v <= 1.5)).length} | ${strideOut} | ${downDetected} / ${downLearned} | ${f(skateMax)} |`);
}
// Stride length (speed / cadence) per nearest gait, against its real clips' range widened by 15%.
console.log('\nStride length (m) per nearest gait: the real clips\' range widened by 15% (lo / 1.15 .. hi x 1.15) and the samples\'.\n');
console.log('| sampler | nearest gait | samples | widened real range | samples: min .. max | outside |');
console.log('| --- | --- | ---: | --- | --- | ---: |');
for (const mode of process.argv.slice(5).filter((m) => ['hull', 'hull+nobound', 'hull+all', 'gaussian'].includes(m))) {
  const by = new Map();
  for (let s = first; s <= last; ++s) {
    const x = JSON.parse(fs.readFileSync(`${dir}/${mode}-${s}.json`, 'utf8'));
    const g = x.styles.gait.nearest;
    if (!by.has(g)) by.set(g, { range: x.references[0].stride_length_m, strides: [] });
    by.get(g).strides.push(x.plausibility.stride_length_m);
  }
  for (const [g, { range, strides }] of [...by].sort()) {
    const [lo, hi] = range, ok = strides.filter((v) => Number.isFinite(v));
    const out = strides.filter((v) => !(v >= lo / 1.15 && v <= hi * 1.15)).length;
    console.log(`| ${mode} | ${g} | ${strides.length} | ${f(lo / 1.15, 2)} .. ${f(hi * 1.15, 2)} | ${f(Math.min(...ok), 2)} .. ${f(Math.max(...ok), 2)} | ${out} |`);
  }
}
const refs = new Map();
for (let s = first; s <= last; ++s) {
  for (const x of JSON.parse(fs.readFileSync(`${dir}/hull-${s}.json`, 'utf8')).references) refs.set(x.label, x);
}
console.log('\nThe real training clips of each gait (the references of the reports): skate at their own contacts / of the lowest point / of every foot point (m/s), clearance left / right (m); how their feet land at their detected contacts: low-ankle speed, approach speed (m/s), onsets, ankle height 5 / 3 / 1 frames before a contact (m), stride length range (m), the less of the legs\' down fractions.\n');
console.log('| clips | skate at contacts | lowest point | every foot | clearance | low-ankle speed | approach speed | onsets | approach height 5 / 3 / 1 | stride | leg down |');
console.log('| --- | ---: | ---: | ---: | --- | ---: | ---: | ---: | --- | --- | ---: |');
for (const [label, x] of [...refs].sort()) {
  const l = x.landing, h = l.approach_height_m;
  console.log(`| ${label} (${x.clips.join(', ')}) | ${f(x.skate_at_contacts_m_per_s)} | ${f(x.skate.mean_m_per_s)} | ${f(x.skate_every_foot_m_per_s)} | ${f(x.clearance_m[0])} / ${f(x.clearance_m[1])} | ${f(l.low_ankle_speed_m_per_s)} | ${f(l.approach_speed_m_per_s)} | ${l.onsets} | ${f(h[4])} / ${f(h[2])} / ${f(h[0])} | ${f(x.stride_length_m[0], 2)} .. ${f(x.stride_length_m[1], 2)} | ${f(100 * l.min_down_fraction, 0)}% |`);
}
JS
