#!/usr/bin/env bash
# The main job: installs what is missing, builds mfgp, and runs the paper's pipeline as far as this
# release goes: converts the training and test clips of [WFH07] to the 89-D features (CSV) and to
# BVH (directly and through the features), trains the paper's five models on the training clips,
# runs Table 1's protocol on the validation clips (configs/unseen-validation.json) and fits each
# model's per-feature variance scale there (out/demo/models/scaled), prints the paper's Tables 1
# and 2 (long and short prediction) with the scaled models and the paper's values beside ours, draws one prediction
# per model family (given frames, truth, predicted mean and +-2 sd) and writes it as BVH,
# synthesises new motions [WFH07 sec. 4.2] (the three subject/gait combinations missing from
# training, two sampled styles, walk -> run and run -> stride transitions for subject 02, a GPDM
# run) as BVH with contact sheets and checks, draws the latent spaces, writes a page that plays the
# new motions beside real training clips (out/demo/viewer.html), and lists the files.
#   scripts/demo.sh [--data DIR] [--out DIR]      (default out/demo)
set -euo pipefail
source "$(dirname "$0")/common.sh"
mfgp_options "scripts/demo.sh [--data DIR] [--out DIR]" out/demo "$@"
start=$(date +%s)
scripts/setup.sh --with-node build
mfgp_build mfgp-train mfgp-synth mfgp-predict
jobs=$(nproc 2>/dev/null || echo 2)  # restarts trained and prediction cases run at once
mkdir -p "$out/bvh" "$out/models"

echo "## 89-D features"
"$bin/mfgp-synth" features --clips configs/paper-train.json -o "$out/paper-train-features.csv" "${data_args[@]}"
"$bin/mfgp-synth" features --clips configs/paper-test.json -o "$out/paper-test-features.csv" "${data_args[@]}"
echo
echo "## BVH (30 Hz; directly and through the 89-D features)"
for list in configs/paper-train.json configs/paper-test.json; do
  # amc and asf of every listed clip, one pair a line
  sed -n 's/.*"amc": "\([^"]*\)", "asf": "\([^"]*\)".*/\1 \2/p' "$list" | while read -r amc asf; do
    clip=$(basename "$amc" .amc)
    if "$bin/mfgp-synth" convert --asf "$asf" --amc "$amc" --downsample 4 -o "$out/bvh/$clip.bvh" \
         "${data_args[@]}" --log-level warn 2>"$out/.err"; then
      "$bin/mfgp-synth" convert --asf "$asf" --amc "$amc" --downsample 4 --via-features \
        -o "$out/bvh/$clip-via-features.bvh" "${data_args[@]}" --log-level warn
    else
      echo "note: $clip skipped: $(cat "$out/.err")"
    fi
  done
done
rm -f "$out/.err"
echo
echo "## Training the five models of [WFH07] Table 1 (configs/*.json, clips configs/paper-train.json)"
for v in gpdm gpdm-style bgpdm bgpdm-style cdm-style; do
  echo
  echo "### $v"
  "$bin/mfgp-train" --config "configs/$v.json" --clips configs/paper-train.json -o "$out/models/$v.json" \
    --progress-every 2000 --jobs "$jobs" "${data_args[@]}"
done
m=$out/models
echo
echo "## Table 1's protocol on the validation clips (configs/unseen-validation.json: subjects 07 and 09, no Table 1 clip)"
echo
echo "Each model's per-feature variance scale is fitted here (docs/results.md), and Tables 1 and 2 use it."
echo
all="$m/gpdm.json,$m/gpdm-style.json,$m/bgpdm.json,$m/bgpdm-style.json,$m/cdm-style.json"
"$bin/mfgp-predict" table --models "$all" --clips configs/unseen-validation.json --protocol long --calibration \
  --jobs "$jobs" -o "$out/validation" --fit-variance-scale "$m/scaled" --log-level warn "${data_args[@]}"
scaled=$m/scaled
echo
echo "## Table 1: long prediction ([WFH07] sec. 4.1; walk 25 given / 40 predicted, run 13 / 20)"
echo
"$bin/mfgp-predict" table --models "$scaled/gpdm.json,$scaled/gpdm-style.json,$scaled/bgpdm.json,$scaled/bgpdm-style.json,$scaled/cdm-style.json" \
  --clips configs/paper-test.json --protocol long --calibration --jobs "$jobs" -o "$out/table1" --log-level warn \
  "${data_args[@]}"
echo
echo "## Table 2: short prediction (10 given / 20 predicted, 24 random starts, seed 1; mean ± standard error)"
echo
"$bin/mfgp-predict" table --models "$scaled/bgpdm.json,$scaled/bgpdm-style.json,$scaled/cdm-style.json" \
  --clips configs/paper-test-short.json --protocol short --calibration --jobs "$jobs" -o "$out/table2" --log-level warn \
  "${data_args[@]}"
echo
echo "## One prediction per model family (07_02, 25 frames given, 40 predicted): plots and BVH"
echo
pred=$out/predict
mkdir -p "$pred"
for v in bgpdm-style cdm-style; do
  "$bin/mfgp-predict" clip --model "$scaled/$v.json" --asf 07/07.asf --amc 07/07_02.amc -o "$pred/$v-07_02.csv" \
    --bvh "$pred/$v-07_02.bvh" --truth-bvh "$pred/07_02-truth.bvh" --plot "$pred/$v-07_02.svg" --log-level warn \
    "${data_args[@]}"
done
echo
echo "## Synthesis ([WFH07] sec. 4.2): mfgp-synth generate on the stylistic CDM"
syn=$out/synth
mkdir -p "$syn"
generate() {  # name frames args...
  local name=$1 frames=$2; shift 2
  echo
  echo "### $name"
  echo
  "$bin/mfgp-synth" generate --frames "$frames" -o "$syn/$name.bvh" --sheet "$syn/$name.svg" --report "$syn/$name.json" \
    --log-level warn "${data_args[@]}" "$@"
}
generate 02-stride 240 --model "$m/cdm-style.json" --subject 02 --gait stride
generate 35-stride 240 --model "$m/cdm-style.json" --subject 35 --gait stride
generate 08-run 240 --model "$m/cdm-style.json" --subject 08 --gait run
generate sampled-1 240 --model "$m/cdm-style.json" --sample-subject --sample-gait --seed 1
generate sampled-2 240 --model "$m/cdm-style.json" --sample-subject --sample-gait --seed 2
generate 02-walk-to-run 300 --model "$m/cdm-style.json" --subject 02 --transition walk:run:90:210
generate 02-run-to-stride 300 --model "$m/cdm-style.json" --subject 02 --transition run:stride:90:210
generate 02-stride-120hz 960 --model "$m/cdm-style.json" --subject 02 --gait stride --fps 120
generate gpdm-style-35-walk 240 --model "$m/gpdm-style.json" --subject 35 --gait walk
echo
echo "### Summary of the generated motions"
echo
node -e '
const fs = require("fs"), dir = process.argv[1];
const f = (v, d) => (v === null || v === undefined ? "n/a" : v.toFixed(d));
console.log("Plausibility ([WFH07] sec. 4.2 motions; real clips of the same gait beside them). Skate at the learned contacts: mean horizontal speed of each leg\x27s lowest foot point while the model says that leg is down (contacts learned from the training clips, docs/synthesis.md); the real clips\x27 at their own contacts. Lowest point: of the lowest foot point whenever it is within 5 cm of the floor; every-foot: of every foot point within 5 cm (both also count a foot that swings low). The root follows the learned contacts (mfgp-synth generate --root-from feet, the default); the model-root column is the same motion with the regressed root velocity.");
console.log("");
console.log("| motion | frames | Hz | cycle measured (Hz) | cycle from dtheta (Hz) | dtheta (learned range) | skate at the learned contacts, model root (m/s) | skate at the learned contacts, root from feet (m/s) | legs down (learned) L / R | lowest-point skate (m/s) | every-foot skate (m/s) | real clips: at contacts / lowest point / every-foot (m/s) | hull distance subject / gait |");
console.log("| --- | ---: | ---: | ---: | ---: | --- | ---: | ---: | --- | ---: | ---: | --- | --- |");
for (const name of process.argv.slice(2)) {
  const r = JSON.parse(fs.readFileSync(`${dir}/${name}.json`, "utf8")), c = r.checks, p = r.plausibility;
  const refs = r.references.map((x) => `${x.label} ${f(x.skate_at_contacts_m_per_s, 3)} / ${f(x.skate.mean_m_per_s, 3)} / ${f(x.skate_every_foot_m_per_s, 3)}`).join(", ");
  const range = p.learned_dtheta ? `${f(p.dtheta, 3)} (${f(p.learned_dtheta[0], 3)}..${f(p.learned_dtheta[1], 3)})` : "n/a";
  const hull = `${f(p.hull_distance.subject, 3)} / ${f(p.hull_distance.gait, 3)}`;
  const down = p.learned_contacts.down_fraction.map((v) => `${f(100 * v, 0)}%`).join(" / ");
  console.log(`| ${name} | ${r.frames} | ${f(1 / r.frame_time, 0)} | ${f(c.frequency_hz, 3)} | ${f(c.expected_frequency_hz, 3)} | ${range} | ${f(p.skate_at_learned_contacts_model_root_m_per_s, 3)} | ${f(p.skate_at_learned_contacts_m_per_s, 3)} | ${down} | ${f(p.skate_m_per_s, 3)} | ${f(p.skate_every_foot_m_per_s, 3)} | ${refs} | ${hull} |`);
}
console.log("");
console.log("How the feet land (docs/synthesis.md): the lower ankle\x27s median horizontal speed where it is within 5 cm of its lowest height, the ankle\x27s mean speed over the last 3 frames before a contact, the stride length (speed / cycle frequency) and the less of the legs\x27 down fractions, each at the contacts the motion itself shows (low and slow), beside the real clips of its gait (the first reference).");
console.log("");
console.log("| motion | low-ankle speed (m/s) | approach speed (m/s) | stride length (m) | leg down | real: low-ankle / approach / stride / leg down |");
console.log("| --- | ---: | ---: | ---: | ---: | --- |");
for (const name of process.argv.slice(2)) {
  const r = JSON.parse(fs.readFileSync(`${dir}/${name}.json`, "utf8")), l = r.plausibility.landing;
  const x = r.references[0], rl = x && x.landing;
  const real = rl ? `${x.label} ${f(rl.low_ankle_speed_m_per_s, 3)} / ${f(rl.approach_speed_m_per_s, 2)} / ${f(x.stride_length_m[0], 2)}..${f(x.stride_length_m[1], 2)} / ${f(100 * rl.min_down_fraction, 0)}%` : "";
  console.log(`| ${name} | ${f(l.low_ankle_speed_m_per_s, 3)} | ${f(l.approach_speed_m_per_s, 2)} | ${f(r.plausibility.stride_length_m, 2)} | ${f(100 * l.min_down_fraction, 0)}% | ${real} |`);
}' "$syn" 02-stride 35-stride 08-run sampled-1 sampled-2 02-walk-to-run 02-run-to-stride 02-stride-120hz gpdm-style-35-walk
echo
echo "## Pictures of real clips and of the latent spaces"
for clip in 02/02_01 08/08_07 35/35_01; do
  subject=${clip%%/*}
  "$bin/mfgp-synth" sheet --asf "$subject/$subject.asf" --amc "$clip.amc" -o "$syn/real-$(basename "$clip").svg" "${data_args[@]}"
done
"$bin/mfgp-synth" grid --model "$m/cdm-style.json" -o "$syn/grid-cdm-style.svg" "${data_args[@]}"
"$bin/mfgp-synth" latent --model "$m/cdm-style.json" --styles "$syn/sampled-1.json" "$syn/sampled-2.json" -o "$syn/latent-cdm-style.svg"
"$bin/mfgp-synth" latent --model "$m/gpdm-style.json" -o "$syn/latent-gpdm-style.svg"
echo
echo "## Viewer: the new motions beside real training clips of the same subject or gait"
echo
b=$out/bvh
"$bin/mfgp-synth" view --title "mfgp: motions from the stylistic CDM beside real training clips" \
  "$b/02_02.bvh" "$syn/02-stride.bvh" "$syn/sampled-2.bvh" "$syn/02-walk-to-run.bvh" \
  "$b/02_03.bvh" "$syn/08-run.bvh" \
  "$b/08_07.bvh" "$syn/sampled-1.bvh" "$syn/35-stride.bvh" "$syn/02-run-to-stride.bvh" \
  "$pred/07_02-truth.bvh" "$pred/bgpdm-style-07_02.bvh" "$pred/cdm-style-07_02.bvh" \
  --labels "real 02_02 (02 walk),02 stride (new),sampled 2 (nearest 02 walk),02 walk to run,real 02_03 (02 run),08 run (new),real 08_07 (08 stride),sampled 1 (nearest 08 stride),35 stride (new),02 run to stride,07_02 (real),07_02 predicted by B-GPDM+style (frames 26-65),07_02 predicted by CDM+style (frames 26-65)" \
  --report "$syn/02-stride.json" "$syn/sampled-2.json" "$syn/02-walk-to-run.json" "$syn/08-run.json" \
           "$syn/sampled-1.json" "$syn/35-stride.json" "$syn/02-run-to-stride.json" \
  -o "$out/viewer.html" --log-level warn
echo "$out/viewer.html: open it in a web browser (one file, works offline; space plays/pauses, arrow keys step)"
echo
echo "## Files"
find "$out" -type f | sort | while read -r f; do printf '%8s  %s\n' "$(du -h "$f" | cut -f1)" "$f"; done
echo
echo "Done in $(( $(date +%s) - start )) s. Contact sheets and latent plots are SVG: open them in any web browser."
