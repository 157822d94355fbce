# Sourced by the project's long-running scripts (scripts/demo.sh, scripts/large.sh, bench/*.sh):
# the options every one of them takes and the Release build they run from.
#   source "$(dirname "$0")/../scripts/common.sh"
#   mfgp_options "scripts/demo.sh [--data DIR] [--out DIR]" out/demo "$@"
#   mfgp_build mfgp-train mfgp-synth
# After mfgp_options: the working directory is the repository's root, `out` holds --out (or the
# default), `data_args` holds (--data DIR) or nothing, and `bin` is build/apps. A script with more
# options defines mfgp_option NAME VALUE before calling it: it returns 0 when it took NAME (which
# takes one value), 1 otherwise. With MFGP_BIN set, the programs come from that folder and nothing
# is built (a long benchmark keeps its binaries while the checkout is rebuilt).
cd "$(dirname "${BASH_SOURCE[0]}")/.."
data_args=()
bin=${MFGP_BIN:-build/apps}

mfgp_options() {
  local usage=$1
  out=$2
  shift 2
  while [ $# -gt 0 ]; do
    if [ $# -lt 2 ]; then
      echo "usage: $usage" >&2
      exit 1
    fi
    case "$1" in
      --data) data_args=(--data "$2") ;;
      --out) out=$2 ;;
      *)
        if ! declare -F mfgp_option >/dev/null || ! mfgp_option "$1" "$2"; then
          echo "usage: $usage" >&2
          exit 1
        fi
        ;;
    esac
    shift 2
  done
}

# The Release build of the given targets, quietly.
mfgp_build() {
  [ -z "${MFGP_BIN:-}" ] || return 0
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j"$(nproc 2>/dev/null || echo 2)" --target "$@" >/dev/null
}

# Table 1's long-protocol prediction of every clip of a list by one model (walks 25 given / 40
# predicted, runs 13 / 20, from frame 0), as `mfgp-predict clip` CSVs OUT_DIR/<clip>.csv.
#   mfgp_predict_clips MODEL.json LIST.json OUT_DIR
mfgp_predict_clips() {
  local model=$1 list=$2 dir=$3 asf amc given predict
  mkdir -p "$dir"
  node -e 'const l = require(process.argv[1]);
    for (const c of l.clips) console.log(c.asf, c.amc, c.gait === "run" ? "13 20" : "25 40");' "$PWD/$list" |
  while read -r asf amc given predict; do
    "$bin/mfgp-predict" clip --model "$model" --asf "$asf" --amc "$amc" --given "$given" --predict "$predict" \
      -o "$dir/$(basename "$amc" .amc).csv" --log-level warn "${data_args[@]}" >/dev/null
  done
}
