#!/usr/bin/env bash
# How low could a model's NLPD go with its own predicted mean? For every model and clip of a list
# (Table 1's protocol: walks 25 given / 40 predicted, runs 13 / 20, from frame 0), `mfgp-predict
# clip` predicts the clip, and the mean NLPD (normalised units, the models' own normalisation) of
# the values is recomputed with the predicted mean kept and the variance rescaled four ways:
#   as predicted  the model's variance (the table's NLPD, which the script checks it reproduces);
#   by group      times one factor per feature group (the 43 angles, their 43 velocities, the
#                 root's 3 velocities), mean(error^2 / variance) over every clip of the list;
#   by feature    times one factor per feature, the same over every clip;
#   clip's error  each clip's own mean squared error per feature, constant over its frames.
# The factors are fitted on the very clips they are scored on, with the truth: each figure is an
# optimistic bound on what recalibrating that model's variance could give, not a method. A model
# whose "by group" bound is above a baseline's NLPD cannot beat it by any such rescaling; it needs
# a closer mean or a variance that changes from clip to clip. The baselines' NLPD comes from
# `mfgp-predict table` on the same clips.
# Usage: bench/nlpd_bound.sh [--models "A.json B.json"] [--clips L.json] [--data DIR] [--out DIR]
#   default the main job's five models (out/demo/models, as trained), configs/unseen-validation.json,
#   out out/nlpd-bound
set -euo pipefail
source "$(dirname "$0")/../scripts/common.sh"
models="" clips=configs/unseen-validation.json
mfgp_option() {
  case "$1" in
    --models) models=$2 ;;
    --clips) clips=$2 ;;
    *) return 1 ;;
  esac
}
mfgp_options "bench/nlpd_bound.sh [--models \"A.json B.json\"] [--clips L.json] [--data DIR] [--out DIR]" \
  out/nlpd-bound "$@"
[ -n "$models" ] || models="out/demo/models/gpdm.json out/demo/models/gpdm-style.json out/demo/models/bgpdm.json out/demo/models/bgpdm-style.json out/demo/models/cdm-style.json"
scripts/setup.sh  # the build dependencies and node (the summary)
mfgp_build mfgp-predict
mkdir -p "$out"
read -r -a model_files <<<"$models"
"$bin/mfgp-predict" table --models "$(IFS=,; echo "${model_files[*]}")" --clips "$clips" --protocol long \
  -o "$out/table" --log-level warn "${data_args[@]}" >/dev/null
for m in "${model_files[@]}"; do
  name=$(basename "$m" .json)
  mfgp_predict_clips "$m" "$clips" "$out/$name"
done
node - "$out" "$PWD/$clips" "${model_files[@]}" <<'JS'
const fs = require("fs");
const [out, list, ...models] = process.argv.slice(2);
const table = JSON.parse(fs.readFileSync(`${out}/table/table.json`));
const clipNames = require(list).clips.map((c) => c.amc.split("/").pop().replace(".amc", ""));
const log2pi = Math.log(2 * Math.PI);
const group = (n) => (n.startsWith("vel.root") ? 2 : n.startsWith("vel.") ? 1 : 0);
const nlpdOf = (e, v) => 0.5 * (log2pi + Math.log(v) + (e * e) / v);
const f = (x, d = 3) => x.toFixed(d);
console.log(`NLPD per value, normalised units, mean over the ${clipNames.length} clips of ${list.split("/").pop()}\n`);
console.log("| model | as predicted (table) | by group | by feature | clip's error | error^2 / variance: angles / velocities / root |");
console.log("| --- | ---: | ---: | ---: | ---: | --- |");
for (const file of models) {
  const name = file.split("/").pop().replace(".json", "");
  const member = JSON.parse(fs.readFileSync(file)).members?.[0] ?? JSON.parse(fs.readFileSync(file));
  const sd = member.normalisation.std;
  const clips = clipNames.map((c) => {
    const rows = fs.readFileSync(`${out}/${name}/${c}.csv`, "utf8").trim().split("\n");
    const head = rows[0].split(",");
    const names = head.filter((h) => h.startsWith("pred.")).map((h) => h.slice(5));
    const col = (p) => names.map((n) => head.indexOf(p + n));
    const [pi, ti, vi] = [col("pred."), col("true."), col("var.")];
    const data = rows.slice(1).map((r) => r.split(",").map(Number));
    // normalised error and variance per feature d and frame t
    const e = names.map((_, d) => data.map((x) => (x[pi[d]] - x[ti[d]]) / sd[d]));
    const v = names.map((_, d) => data.map((x) => x[vi[d]] / (sd[d] * sd[d])));
    return { names, e, v };
  });
  const names = clips[0].names;
  const ratio = (keep) => {
    let s = 0, n = 0;
    for (const c of clips) for (let d = 0; d < names.length; ++d) if (keep(d))
      for (let t = 0; t < c.e[d].length; ++t) { s += c.e[d][t] ** 2 / c.v[d][t]; ++n; }
    return s / n;
  };
  const byGroup = [0, 1, 2].map((g) => ratio((d) => group(names[d]) === g));
  const byFeature = names.map((_, d) => ratio((k) => k === d));
  const score = (variance) => {  // mean over clips of the mean NLPD over the clip's values
    let total = 0;
    for (const c of clips) {
      let s = 0, n = 0;
      for (let d = 0; d < names.length; ++d)
        for (let t = 0; t < c.e[d].length; ++t) { s += nlpdOf(c.e[d][t], variance(c, d, t)); ++n; }
      total += s / n;
    }
    return total / clips.length;
  };
  const asPredicted = score((c, d, t) => c.v[d][t]);
  const column = table.models.find((m) => m.startsWith(name + " ") || m === name);
  const tableNlpd = table.average_calibration[column].nlpd;
  if (Math.abs(asPredicted - tableNlpd) > 0.005) throw new Error(`${name}: NLPD ${asPredicted} from the CSVs, ${tableNlpd} in the table`);
  const mse = (c, d) => c.e[d].reduce((s, x) => s + x * x, 0) / c.e[d].length;
  console.log(`| ${column} | ${f(asPredicted)} | ${f(score((c, d, t) => c.v[d][t] * byGroup[group(names[d])]))} | ` +
              `${f(score((c, d, t) => c.v[d][t] * byFeature[d]))} | ${f(score((c, d) => mse(c, d)))} | ` +
              `${byGroup.map((x) => f(x, 2)).join(" / ")} |`);
}
for (const b of table.baselines) {
  const cal = table.average_calibration[b];
  if (cal.nlpd !== null) console.log(`| ${b} (baseline) | ${f(cal.nlpd)} | | | | |`);
}
JS
