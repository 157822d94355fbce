#!/usr/bin/env bash
# The large training set (issue 11): the sparse stylistic CDM and B-GPDM (200 inducing points, vfe)
# trained on configs/cmu-locomotion.json (48 walk/run/stride clips, 4254 frames at 30 Hz, none of
# subjects 07, 09, 37), and the sparse CDM also on configs/cmu-locomotion-pairs.json (the first clip
# of each of its 8 subject-gait pairs); then Table 1 (long protocol) on the test clips of those
# unseen subjects (configs/unseen-test.json) and on their other clips (configs/unseen-validation.json),
# beside the paper models trained on the paper's 314 frames: first with each model's own inference
# likelihood, then with every model on `joint` and on `frames` (docs/sparse.md, The large set).
# The sparse CDM on the 48 clips is trained a second time over MPI, on 2 ranks of one thread each
# (cdm-style-sparse-2ranks; docs/mpi.md), and sits in the tables beside the one-process model (of
# one thread too), whose every parameter it equals to the last bit; the script checks that.
# Usage: scripts/large.sh [--data DIR] [--out DIR]     (about 20 min on the 2-core machine)
set -euo pipefail
source "$(dirname "$0")/common.sh"
mfgp_options "scripts/large.sh [--data DIR] [--out DIR]" out/large "$@"
scripts/setup.sh --with-node build --with-mpi
[ -n "${MFGP_BIN:-}" ] || cmake -S . -B build -DMFGP_MPI=ON >/dev/null
mfgp_build mfgp-train mfgp-predict
threads=$(nproc 2>/dev/null || echo 2)
mkdir -p "$out/models"
m=$out/models
train() {  # config clip-list output progress-every [threads]: the model is named after its output file
  echo
  echo "### $(basename "$3" .json) ($(basename "$2"))"
  "$bin/mfgp-train" --config "$1" --clips "$2" -o "$3" --name "$(basename "$3" .json)" --threads "${5:-$threads}" \
    --progress-every "$4" "${data_args[@]}"
}
echo "## Training on the paper's clips (configs/paper-train.json, 314 frames), on configs/cmu-locomotion.json and on configs/cmu-locomotion-pairs.json"
train configs/cdm-style.json configs/paper-train.json "$m/cdm-style.json" 5000
# One thread, as each of the 2 ranks below has: the same operations, so the same model to the last bit.
train configs/cdm-style-sparse.json configs/cmu-locomotion.json "$m/cdm-style-sparse.json" 1000 1
train configs/cdm-style-sparse.json configs/cmu-locomotion-pairs.json "$m/cdm-style-sparse-pairs.json" 1000
echo
echo "### cdm-style-sparse-2ranks (cmu-locomotion.json, mpirun -np 2)"
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 --bind-to none \
  "$bin/mfgp-train" --config configs/cdm-style-sparse.json --clips configs/cmu-locomotion.json \
  -o "$m/cdm-style-sparse-2ranks.json" --name cdm-style-sparse-2ranks --threads 1 --progress-every 1000 "${data_args[@]}"
train configs/bgpdm-style.json configs/paper-train.json "$m/bgpdm-style.json" 5000
train configs/bgpdm-style-sparse.json configs/cmu-locomotion.json "$m/bgpdm-style-sparse.json" 1000
if [ -x build/tests/readers/mfgp-test-model ]; then
  build/tests/readers/mfgp-test-model --compare "$m/cdm-style-sparse.json" "$m/cdm-style-sparse-2ranks.json" 0
fi
models="$m/cdm-style.json,$m/cdm-style-sparse.json,$m/cdm-style-sparse-2ranks.json,$m/cdm-style-sparse-pairs.json"
models="$models,$m/bgpdm-style.json,$m/bgpdm-style-sparse.json"
table() {  # clip-list output-name title [--likelihood L]
  local clips=$1 name=$2 title=$3
  shift 3
  echo
  echo "## $title"
  echo
  "$bin/mfgp-predict" table --models "$models" --clips "$clips" --protocol long --calibration -o "$out/$name" \
    --threads "$threads" --log-level warn "$@" "${data_args[@]}"
}
table configs/unseen-test.json table1-unseen \
  "Table 1 on the unseen subjects' test clips (07_02, 07_05 for 07_04, 37_01, 09_07), each model's own inference likelihood"
table configs/unseen-validation.json table1-validation \
  "Table 1 on the unseen subjects' other clips (configs/unseen-validation.json), each model's own inference likelihood"
for l in joint frames; do
  table configs/unseen-test.json "table1-unseen-$l" "Test clips, every model with --likelihood $l" --likelihood "$l"
  table configs/unseen-validation.json "table1-validation-$l" "Validation clips, every model with --likelihood $l" \
    --likelihood "$l"
done
