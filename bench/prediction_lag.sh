#!/usr/bin/env bash
# Does a model's long prediction drift in phase? For every clip of a list (Table 1's protocol:
# walks 25 given / 40 predicted, runs 13 / 20, from frame 0), `mfgp-predict clip` predicts it, and
# per clip and per swing angle (the x rotation of both femurs and both humeri) the shift tau, in
# frames, that best aligns the predicted mean with the truth (least squares of pred(t) against
# truth(t + tau), |tau| <= 6), over the first and over the second half of the predicted frames.
# tau < 0: the prediction lags the truth (its content advances slower than the clip's); a tau
# that grows from the first half to the second is a drift in rate, not a fixed offset.
# Usage: bench/prediction_lag.sh --model M.json [--clips L.json] [--data DIR] [--out DIR]
#   default clips configs/unseen-validation.json, out out/prediction-lag
set -euo pipefail
source "$(dirname "$0")/../scripts/common.sh"
model="" clips=configs/unseen-validation.json
mfgp_option() {
  case "$1" in
    --model) model=$2 ;;
    --clips) clips=$2 ;;
    *) return 1 ;;
  esac
}
usage="bench/prediction_lag.sh --model M.json [--clips L.json] [--data DIR] [--out DIR]"
mfgp_options "$usage" out/prediction-lag "$@"
[ -n "$model" ] || { echo "usage: $usage" >&2; exit 1; }
scripts/setup.sh  # the build dependencies and node (the summary)
mfgp_build mfgp-predict
mfgp_predict_clips "$model" "$clips" "$out"
node - "$out" "$PWD/$clips" <<'JS'
const fs = require("fs");
const [out, list] = process.argv.slice(2);
const angles = ["lfemur.exp_x", "rfemur.exp_x", "lhumerus.exp_x", "rhumerus.exp_x"];
console.log("| clip | gait | " + angles.map((a) => `${a}: first / second half`).join(" | ") + " |");
console.log("| --- | --- |" + angles.map(() => " ---: |").join(""));
for (const c of require(list).clips) {
  const name = c.amc.split("/").pop().replace(".amc", "");
  const lines = fs.readFileSync(`${out}/${name}.csv`, "utf8").trim().split("\n");
  const head = lines[0].split(",");
  const rows = lines.slice(1).map((l) => l.split(",").map(Number));
  const n = rows.length, half = Math.floor(n / 2);
  const cells = angles.map((a) => {
    const p = rows.map((r) => r[head.indexOf("pred." + a)]), t = rows.map((r) => r[head.indexOf("true." + a)]);
    const best = (from, to) => {
      let arg = 0, low = Infinity;
      for (let tau = -6; tau <= 6; ++tau) {
        let e = 0, k = 0;
        for (let i = from; i < to; ++i) {
          const j = i + tau;
          if (j < 0 || j >= n) continue;
          e += (p[i] - t[j]) ** 2;
          ++k;
        }
        if (k >= 3 && e / k < low) { low = e / k; arg = tau; }
      }
      return arg;
    };
    return `${best(0, half)} / ${best(half, n)}`;
  });
  console.log(`| ${name} | ${c.gait} | ${cells.join(" | ")} |`);
}
JS
