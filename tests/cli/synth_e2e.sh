#!/usr/bin/env bash
# mfgp-synth generate end to end on a stylistic CDM and a stylistic GPDM trained on the real
# training clips: the paper's missing combinations, sampled styles, a transition, resampling to
# 120 Hz and a GPDM run; each motion's printed checks and JSON report are checked
# (check_report.mjs), its contact sheet drawn, and the options shown to change the output.
#   synth_e2e.sh TRAIN SYNTH SOURCE_DIR OUT_DIR [ITERATIONS]
# With ITERATIONS > 0 (the sanitizer pass) the models train from one start for at most that many iterations and
# only the contracts are checked (frames, finite values, bone lengths, files, options): the
# quality bounds (cycle frequency, skate, drift) need a converged model and are checked in the
# Release pass.
set -euo pipefail
train=$1 synth=$2 src=$3 out=$4 iterations=${5:-0}
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
quick=0
cap=()
if [ "$iterations" -gt 0 ]; then
  quick=1
  cap=(--max-iterations "$iterations" --restarts 1)
  echo "models trained for at most $iterations iterations: contracts only (quality bounds are checked in the Release pass)"
fi
"$train" --config "$src/configs/cdm-style.json" --clips "$src/configs/paper-train.json" -o "$out/cdm.json" --log-level warn \
  "${cap[@]}" >/dev/null
# The GPDM trains to convergence in the Release pass (about 20 s, 2 restarts at once): its walk's
# root height drift, one of the quality bounds, is 0.03 to 0.11 m when its training is cut at 300
# to 2000 iterations, and 0.000 when it converges.
# (The sanitizer pass cuts it at ITERATIONS, all 4 restarts: its config keeps them as an ensemble.)
gpdm_cap=()
[ "$quick" = 0 ] || gpdm_cap=(--max-iterations "$iterations")
"$train" --config "$src/configs/gpdm-style.json" --clips "$src/configs/paper-train.json" -o "$out/gpdm.json" \
  --jobs 2 "${gpdm_cap[@]}" --log-level warn >/dev/null

gen() {  # name frames check... -- generate args
  local name=$1 frames=$2; shift 2
  local checks=()
  while [ "$1" != "--" ]; do checks+=("$1"); shift; done
  shift
  "$synth" generate --frames "$frames" -o "$out/$name.bvh" --sheet "$out/$name.svg" --report "$out/$name.json" \
    --log-level warn "$@" >"$out/$name.md"
  grep -q '^| foot skate at the learned contacts, mean (m/s) | [0-9]' "$out/$name.md" || fail "$name: no skate row in the printed checks"
  grep -q '^| cycle frequency, measured (Hz) |' "$out/$name.md" || fail "$name: no frequency row"
  grep -q "^Frames: $frames\$" "$out/$name.bvh" || fail "$name: BVH does not hold $frames frames"
  if [ "$quick" = 1 ]; then checks=(contracts); fi
  node "$here/check_report.mjs" "$out/$name.json" "$frames" "${checks[@]}"
  [ "$(grep -c '<text[^>]*>frame [0-9]*, ' "$out/$name.svg")" = 12 ] || fail "$name: contact sheet should label 12 figures"
}
# The three combinations missing from training [WFH07 sec. 4.2], and a learned one.
gen 02-stride 200 frequency skate -- --model "$out/cdm.json" --subject 02 --gait stride
gen 35-stride 200 frequency skate -- --model "$out/cdm.json" --subject 35 --gait stride
gen 08-run 200 frequency skate -- --model "$out/cdm.json" --subject 08 --gait run
gen 02-walk 200 frequency skate -- --model "$out/cdm.json" --subject 02 --gait walk
gen 02-walk-120hz 800 frequency skate -- --model "$out/cdm.json" --subject 02 --gait walk --fps 120
gen sampled-1 200 frequency -- --model "$out/cdm.json" --sample-subject --sample-gait --seed 1
gen sampled-2 200 frequency -- --model "$out/cdm.json" --sample-subject --sample-gait --seed 2
gen walk-run 240 nofrequency -- --model "$out/cdm.json" --subject 02 --transition walk:run:80:160
gen gpdm-35-walk 150 nofrequency -- --model "$out/gpdm.json" --subject 35 --gait walk
grep -q 'real gait walk .* | real gait run ' "$out/walk-run.md" || fail "transition: reference columns of both gaits"
grep -q 'dynamics started at the first content point of training clip 35_01' "$out/gpdm-35-walk.md" || fail "gpdm start clip"

# 120 Hz: the same motion sampled 4x as often: frame time, and the same cycle and speed.
grep -q 'Frame Time: 0.008333' "$out/02-walk-120hz.bvh" || fail "120 Hz frame time"
grep -q 'Frame Time: 0.033333' "$out/02-walk.bvh" || fail "30 Hz frame time"
quality() { [ "$quick" = 0 ]; }  # the checks below that need a converged model
ratio() {  # a.json b.json key -> a/b
  node -e "const a=require(process.argv[1]).checks, b=require(process.argv[2]).checks; console.log(a[process.argv[3]]/b[process.argv[3]])" "$1" "$2" "$3"
}
within() { node -e "process.exit(Math.abs(Number(process.argv[1]) - Number(process.argv[2])) <= Number(process.argv[3]) ? 0 : 1)" "$@"; }
if quality; then
  within "$(ratio "$out/02-walk-120hz.json" "$out/02-walk.json" speed_m_per_s)" 1 0.02 || fail "120 Hz changes the speed"
  within "$(ratio "$out/02-walk-120hz.json" "$out/02-walk.json" frequency_hz)" 1 0.01 || fail "120 Hz changes the cycle"
fi
# Options change the output: the seed, the skeleton, the speed.
! cmp -s "$out/sampled-1.bvh" "$out/sampled-2.bvh" || fail "--seed does not change the motion"
# Sampled styles lie in the learned values' hull by default; the paper's Gaussian can leave it.
plaus() { node -e "const p=require(process.argv[1]).plausibility; console.log(eval('p.' + process.argv[2]))" "$1" "$2"; }
within "$(plaus "$out/sampled-1.json" hull_distance.subject)" 0 1e-9 || fail "hull sample outside the hull"
within "$(plaus "$out/sampled-1.json" hull_distance.gait)" 0 1e-9 || fail "hull sample outside the hull"
"$synth" generate --model "$out/cdm.json" --sample-subject --sample-gait --seed 1 --sample-within gaussian --frames 200 \
  -o "$out/sampled-1-gaussian.bvh" --report "$out/sampled-1-gaussian.json" --log-level warn >/dev/null
! cmp -s "$out/sampled-1.bvh" "$out/sampled-1-gaussian.bvh" || fail "--sample-within does not change the motion"
# A hull sample blends the gaits of one mode by default (each training clip's own, measured on the
# clip: the walks and the stride walk, the runs run); --hull-blend all blends any of them.
[ "$(plaus "$out/sampled-1.json" 'hull_blend.group >= 0')" = true ] || fail "sampled-1: no gait mode group"
blend=$(plaus "$out/sampled-1.json" 'hull_blend.values.gait.join(",")')
case "$blend" in run | walk,stride) ;; *) fail "sampled-1 blends the gaits $blend" ;; esac
"$synth" generate --model "$out/cdm.json" --sample-subject --sample-gait --seed 1 --hull-blend all --frames 200 \
  -o "$out/sampled-1-all.bvh" --report "$out/sampled-1-all.json" --log-level warn >/dev/null
[ "$(plaus "$out/sampled-1-all.json" 'hull_blend.values.gait.join(",")')" = walk,run,stride ] || fail "--hull-blend all"
! cmp -s "$out/sampled-1.bvh" "$out/sampled-1-all.bvh" || fail "--hull-blend does not change the motion"
# A sampled gait strides within the real clips' of its nearest gait, widened by 15% (--stride-margin):
# it is redrawn in its mode group while it does not (--stride-redraws); 0 keeps the first draw.
outside=0
for seed in 1 2; do
  "$synth" generate --model "$out/cdm.json" --sample-subject --sample-gait --seed $seed --frames 200 --stride-redraws 0 \
    -o "$out/sampled-$seed-first.bvh" --report "$out/sampled-$seed-first.json" --log-level warn >/dev/null
  [ "$(plaus "$out/sampled-$seed-first.json" 'stride_bound.redraws')" = 0 ] || fail "--stride-redraws 0 redraws"
  [ "$(plaus "$out/sampled-$seed-first.json" 'stride_bound.lo_m')" = null ] || fail "--stride-redraws 0 has a bound"
  [ "$(plaus "$out/sampled-$seed.json" 'hull_blend.group')" = "$(plaus "$out/sampled-$seed-first.json" 'hull_blend.group')" ] ||
    fail "sampled-$seed: a redraw left the first draw's mode group"
  inside=$(plaus "$out/sampled-$seed.json" 'stride_length_m >= p.stride_bound.lo_m && p.stride_length_m <= p.stride_bound.hi_m')
  [ "$quick" = 1 ] || [ "$inside" = true ] || fail "sampled-$seed: stride $(plaus "$out/sampled-$seed.json" stride_length_m) outside the bound"
  redraws=$(plaus "$out/sampled-$seed.json" 'stride_bound.redraws')
  if [ "$redraws" -gt 0 ]; then
    outside=$((outside + 1))
    ! cmp -s "$out/sampled-$seed.bvh" "$out/sampled-$seed-first.bvh" || fail "sampled-$seed: redrawn, yet the first draw"
  else
    cmp -s "$out/sampled-$seed.bvh" "$out/sampled-$seed-first.bvh" || fail "sampled-$seed: not redrawn, yet another motion"
  fi
done
[ "$quick" = 1 ] || [ "$outside" -gt 0 ] || fail "neither seed's first draw was outside the bound: the test checks nothing"
# The root follows the feet by default, at the contacts learned from the training clips: a leg that
# is down alone does not slide (in double support the root follows the mean of the two, so a little
# remains). With --contacts detected it follows the lowest foot point, which then does not slide.
# With --root-from model the same motion keeps the regressed root velocity, and skates.
[ "$(plaus "$out/02-stride.json" root_from_feet)" = true ] || fail "root from feet is not the default"
within "$(plaus "$out/02-stride.json" skate_at_learned_contacts_m_per_s)" 0 0.05 || fail "root from feet: the planted feet still slide"
"$synth" generate --model "$out/cdm.json" --subject 02 --gait stride --frames 200 --contacts detected --no-foot-lock \
  -o "$out/02-stride-detected.bvh" --report "$out/02-stride-detected.json" --log-level warn >/dev/null
within "$(plaus "$out/02-stride-detected.json" skate_m_per_s)" 0 1e-6 || fail "--contacts detected: the lowest foot still slides"
# The foot lock is on by default and pins the contacts; --no-foot-lock leaves the legs alone.
[ "$(plaus "$out/02-stride.json" 'foot_lock_changes !== undefined')" = true ] || fail "the foot lock is not the default"
[ "$(plaus "$out/02-stride-detected.json" 'foot_lock_changes === undefined')" = true ] || fail "--no-foot-lock still locks"
# Learned contacts grow back over the still frames before them by default; --still-speed 0 keeps
# them as regressed, and the motion changes (the root and the lock follow the contacts).
# (A model cut short in the sanitizer pass may grow none; the converged one does.)
grown=$(plaus "$out/02-stride.json" 'learned_contacts.grown_still')
[ "$quick" = 1 ] || [ "$grown" -gt 0 ] || fail "no learned contact grew"
"$synth" generate --model "$out/cdm.json" --subject 02 --gait stride --frames 200 --still-speed 0 \
  -o "$out/02-stride-nostill.bvh" --report "$out/02-stride-nostill.json" --log-level warn >/dev/null
[ "$(plaus "$out/02-stride-nostill.json" 'learned_contacts.grown_still')" = 0 ] || fail "--still-speed 0 still grows contacts"
[ "$grown" = 0 ] || ! cmp -s "$out/02-stride.bvh" "$out/02-stride-nostill.bvh" || fail "--still-speed does not change the motion"
# How the feet land is in every report, measured at the motion's own contacts.
[ "$(plaus "$out/02-stride.json" 'landing.onsets > 0 && p.landing.down[0].length === 200')" = true ] \
  || fail "the report has no landing figures"
"$synth" generate --model "$out/cdm.json" --subject 02 --gait stride --frames 200 --root-from model --no-foot-lock \
  -o "$out/02-stride-model-root.bvh" --report "$out/02-stride-model-root.json" --log-level warn >/dev/null
! cmp -s "$out/02-stride.bvh" "$out/02-stride-model-root.bvh" || fail "--root-from does not change the motion"
within "$(plaus "$out/02-stride-model-root.json" skate_m_per_s)" "$(plaus "$out/02-stride.json" skate_model_root_m_per_s)" 1e-9 \
  || fail "--root-from model: its skate differs from the model-root figure of the default run"
"$synth" generate --model "$out/cdm.json" --subject 02 --gait stride --frames 200 --asf 35/35.asf -o "$out/02-on-35.bvh" --log-level warn >/dev/null
! cmp -s "$out/02-on-35.bvh" "$out/02-stride.bvh" || fail "--asf does not change the skeleton"
"$synth" generate --model "$out/cdm.json" --subject 02 --gait stride --frames 200 --dtheta 0.3 -o "$out/fast.bvh" \
  --report "$out/fast.json" --log-level warn >/dev/null
node -e "const r=require('$out/fast.json'); const f=r.checks.expected_frequency_hz; if (Math.abs(f-0.3/(2*Math.PI)*30)>1e-9) process.exit(1)" \
  || fail "--dtheta not used"
# --dtheta sets the cadence, and at the same stride the speed: both scale with |dtheta|. The
# model's root velocity scales exactly (its features are rescaled); the travel of the root that
# follows the feet does so as far as the legs' contacts are the same, which needs a converged model.
# The tolerances are relative (3% of the expected ratio): at 0.3 rad/frame a cycle has about 21
# frames, so the contacts are placed on a coarser grid than at the model's own step.
step=$(node -e "console.log(Math.abs(require('$out/02-stride.json').dtheta_first))")
expected=$(node -e "console.log(0.3/$step)")
tolerance=$(node -e "console.log(0.03*$expected)")
model_speed() { node -e "console.log(require(process.argv[1]).plausibility.speed_model_root_m_per_s)" "$1"; }
within "$(node -e "console.log($(model_speed "$out/fast.json") / $(model_speed "$out/02-stride.json"))")" \
  "$expected" "$tolerance" || fail "--dtheta does not scale the model's root speed"
if quality; then
  within "$(ratio "$out/fast.json" "$out/02-stride.json" speed_m_per_s)" "$expected" "$tolerance" || fail "--dtheta does not scale the speed"
  within "$(ratio "$out/fast.json" "$out/02-stride.json" frequency_hz)" "$expected" "$tolerance" || fail "--dtheta does not scale the cycle"
fi
"$synth" generate --model "$out/cdm.json" --subject 02 --gait stride --frames 200 -o "$out/02-stride.amc" --log-level warn >/dev/null
grep -q ':DEGREES' "$out/02-stride.amc" || fail "AMC output"
# The latent-space picture, with the sampled styles drawn in.
"$synth" latent --model "$out/cdm.json" --styles "$out/sampled-1.json" "$out/sampled-2.json" -o "$out/latent.svg" --log-level warn
for label in '>02<' '>35<' '>08<' '>walk<' '>run<' '>stride<' '>sampled-1<' '02_02 (gait walk, subject 02)'; do
  grep -q "$label" "$out/latent.svg" || fail "latent plot lacks $label"
done
# The Figure 2 grid: 9 pairs, the 3 missing from training highlighted.
"$synth" grid --model "$out/cdm.json" -o "$out/grid.svg" --log-level warn
[ "$(grep -c ': in training (' "$out/grid.svg")" = 6 ] || fail "grid: 6 trained pairs"
for pair in '02 stride' '35 stride' '08 run'; do
  grep -q ">$pair: NEW, not in training" "$out/grid.svg" || fail "grid: $pair not marked new"
done
# A real clip's contact sheet.
"$synth" sheet --asf 02/02.asf --amc 02/02_01.amc -o "$out/02_01.svg" --figures 8 --log-level warn
[ "$(grep -c '<text[^>]*>frame [0-9]*, ' "$out/02_01.svg")" = 8 ] || fail "real clip sheet should label 8 figures"
if [ "$quick" = 1 ]; then echo "synth e2e: contracts passed (quality bounds not checked in this pass)"; else echo "synth e2e: all passed"; fi
