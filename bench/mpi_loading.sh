#!/usr/bin/env bash
# Loading by rank (docs/mpi.md, "Each rank loads its own clips"): mfgp-train's set-up on one
# process and on 2 ranks, for configs/cmu-locomotion.json at downsampling 1 (48 clips, about 17,000
# frames at 120 Hz): per process its peak resident memory, its wall time, and the loading time the
# root logs (counting, parsing and encoding, gathering, normalising). One L-BFGS iteration, so
# that the figures are the set-up's. With MFGP_BIN_BEFORE set, the same runs of the binaries in
# that folder too (e.g. a build of an earlier commit) for a before/after table.
# Usage: bench/mpi_loading.sh [--data DIR] [--out DIR] [--repeats K]   (about 1 minute)
set -euo pipefail
source "$(dirname "$0")/../scripts/common.sh"
repeats=3
mfgp_option() {
  case "$1" in
    --repeats) repeats=$2 ;;
    *) return 1 ;;
  esac
}
mfgp_options "bench/mpi_loading.sh [--data DIR] [--out DIR] [--repeats K]" out/mpi-loading "$@"
scripts/setup.sh --with-mpi
[ -n "${MFGP_BIN:-}" ] || cmake -S . -B build -DMFGP_MPI=ON >/dev/null
mfgp_build mfgp-train
mkdir -p "$out"
sed 's/"downsample": 4/"downsample": 1/' configs/cmu-locomotion.json >"$out/list.json"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
echo "| binaries | processes | rank | peak RSS (MB) | wall (s) | loading, root's log (s) |"
echo "| --- | ---: | ---: | ---: | ---: | ---: |"
for dir in ${MFGP_BIN_BEFORE:+"$MFGP_BIN_BEFORE"} "$bin"; do
  for np in 1 2; do
    for k in $(seq "$repeats"); do
      rm -f "$out"/time.*
      # Each rank's /usr/bin/time report in its own file (OMPI_COMM_WORLD_RANK; 0 without mpirun).
      cmd=(bash -c '/usr/bin/time -f "%M %e" -o "$0/time.${OMPI_COMM_WORLD_RANK:-0}" "$@"' "$out"
        "$dir/mfgp-train" --config configs/cdm-style-sparse.json --clips "$out/list.json" --restarts 1 --ensemble 1
        --max-iterations 1 --threads 1 -o "$out/model.json" "${data_args[@]}")
      if [ "$np" = 1 ]; then "${cmd[@]}" >"$out/log" 2>&1; else
        mpirun -np "$np" --oversubscribe --bind-to none "${cmd[@]}" >"$out/log" 2>&1
      fi
      loading=$(grep -o 'loaded .* in [0-9.]* s' "$out/log" | grep -o 'in [0-9.]* s' | grep -o '[0-9.]*' || echo "-")
      for r in $(seq 0 $((np - 1))); do
        read -r kb seconds <"$out/time.$r"
        printf '| %s | %d | %d | %.0f | %s | %s |\n' "$dir" "$np" "$r" "$(awk -v k="$kb" 'BEGIN { print k / 1024 }')" "$seconds" \
          "$([ "$r" = 0 ] && echo "$loading" || echo "")"
      done
    done
  done
done
