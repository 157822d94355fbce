#!/usr/bin/env bash
# mfgp-train under mpirun (MFGP_MPI=ON build): one case per call, each printing "passed" or a FAIL line.
#   train_mpi.sh CASE MPIEXEC TRAIN MODEL_TOOL SOURCE_DIR OUT_DIR
# Cases:
#   equal      2 ranks against one process, 10 iterations of bgpdm-style-sparse on the paper's clips:
#              parameters within 1e-5 relative (rounding differences grow with the iterations:
#              docs/mpi.md), one model file written (by rank 0), its objective re-evaluated in one
#              process equal to the recorded one
#   restarts   3 restarts kept as an ensemble of 2, 8 iterations each, on 2 ranks: the same members as
#              one process (the best within 1e-5), seeds and kept starts in the summary
#   np1        1 rank under mpirun is the one-process program, to the last bit
#   exact      an exact model on 2 ranks: exit 2 naming approximation.type, no model written
#   too-many   7 ranks for the paper's 6 clips: exit 2 naming the ranks and the clips
#   bad-clip   a clip that does not exist: every rank exits with 2 naming the file, the job ends
#   own-clips  each rank loads only its own clips: the root logs each rank's share; a malformed AMC
#              among rank 1's clips is rank 1's parse error (exit 2, its file and line), found by
#              rank 1 alone (the root counts its frames without parsing it), no model written
#   kill       rank 1 killed (SIGKILL) mid-training: mpirun ends within 30 s, non-zero, no model written
#   interrupt  Ctrl-C (SIGINT) to mpirun mid-training (mpirun passes it on to the ranks as SIGTERM):
#              rank 0 writes the model marked interrupted, once, no temporary file
set -u
case_name=$1 mpiexec=$2 train=$3 tool=$4 src=$5 out=$6/$1
rm -rf "$out" && mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
run() {  # run NP ARGS...: mpirun with NP ranks
  local np=$1; shift
  "$mpiexec" -np "$np" --oversubscribe --bind-to none "$train" "$@"
}
fail() { echo "FAIL: $*"; exit 1; }
refused() {  # refused NP PATTERN ARGS...: mpirun exits with 2, its log matches PATTERN, no model is written
  local np=$1 pattern=$2
  shift 2
  run "$np" "$@" -o "$out/model.json" >"$out/log" 2>&1
  local rc=$?
  cat "$out/log"
  [ "$rc" = 2 ] || fail "exit code $rc, expected 2"
  grep -q "$pattern" "$out/log" || fail "no line matches: $pattern"
  [ ! -e "$out/model.json" ] || fail "a model was written"
}
paper=(--clips "$src/configs/paper-train.json" --restarts 1 --ensemble 1)
# The rank-1 process of the job started by mpirun PID (from its environment).
rank1() {
  for p in $(pgrep -f "$out/model.json"); do
    tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1' && echo "$p"
  done
}
wait_for() {  # wait_for PATTERN FILE PID: up to 60 s for PATTERN in FILE
  for _ in $(seq 600); do
    grep -q "$1" "$2" 2>/dev/null && return 0
    kill -0 "$3" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}
case "$case_name" in
  equal)
    # Split-independent sums (core/split_sum.h): 2 ranks train the one-process model to the last bit.
    for cfg in bgpdm-style-sparse cdm-style-sparse; do
      "$train" --config "$src/configs/$cfg.json" "${paper[@]}" --max-iterations 100 -o "$out/one.json" \
        >"$out/one.log" 2>&1 || fail "one process: $(tail -3 "$out/one.log")"
      run 2 --config "$src/configs/$cfg.json" "${paper[@]}" --max-iterations 100 -o "$out/model.json" \
        >"$out/two.log" 2>&1 || fail "2 ranks: $(tail -5 "$out/two.log")"
      grep -q '2 ranks share every evaluation' "$out/two.log" || fail "no shared evaluation logged"
      [ "$(grep -c 'wrote ' "$out/two.log")" = 1 ] || fail "the model was not written exactly once"
      [ "$(ls "$out" | grep -c json)" = 2 ] || fail "unexpected files: $(ls "$out")"
      "$tool" --compare "$out/one.json" "$out/model.json" 0 || fail "$cfg: parameters differ"
      "$tool" "$out/model.json" || fail "the 2-rank model does not re-evaluate to its recorded objective"
      rm -f "$out/model.json" "$out/one.json"
    done
    ;;
  restarts)
    several=(--config "$src/configs/bgpdm-style-sparse.json" --clips "$src/configs/paper-train.json" --restarts 3
             --ensemble 2 --max-iterations 8)
    "$train" "${several[@]}" -o "$out/one.json" >"$out/one.log" 2>&1 || fail "one process"
    run 2 "${several[@]}" -o "$out/model.json" >"$out/two.log" 2>&1 || fail "2 ranks: $(tail -3 "$out/two.log")"
    cat "$out/two.log"
    grep -q '^| 3 (best) | 3 | 8 |' "$out/two.log" || fail "the summary does not keep start 3 as the best"
    grep -q '^| 1 (member 2) | 1 | 8 |' "$out/two.log" || fail "the summary does not keep start 1 as member 2"
    grep -q 'an ensemble of 2 fits' "$out/two.log" || fail "no ensemble written"
    "$tool" --compare "$out/one.json" "$out/model.json" 0 || fail "the best members differ"
    ;;
  np1)
    "$train" --config "$src/configs/cdm-style-sparse.json" "${paper[@]}" --max-iterations 15 -o "$out/one.json" \
      >"$out/one.log" 2>&1 || fail "one process"
    run 1 --config "$src/configs/cdm-style-sparse.json" "${paper[@]}" --max-iterations 15 -o "$out/model.json" \
      >"$out/np1.log" 2>&1 || fail "1 rank: $(tail -3 "$out/np1.log")"
    "$tool" --compare "$out/one.json" "$out/model.json" 0 || fail "1 rank differs from one process"
    ;;
  exact)
    # Every rank finds the error and the first to abort ends the job, so the line may be any rank's
    # (rank 1 prints first: rank 0 logs the set-up before it checks).
    refused 2 'rank [01]/2.*config error: approximation.type: an exact model trains in one process only' \
      --config "$src/configs/bgpdm-style.json" "${paper[@]}"
    ;;
  too-many)
    refused 7 'config error: ranks: 7 ranks for 6 clips: each rank needs a whole clip' \
      --config "$src/configs/bgpdm-style-sparse.json" "${paper[@]}"
    ;;
  bad-clip)
    echo '{"downsample": 4, "clips": [{"amc": "02/02_99.amc", "asf": "02/02.asf", "subject": "02", "gait": "walk"}]}' \
      >"$out/list.json"
    refused 2 'rank [01]/2.*02_99.amc' --config "$src/configs/bgpdm-style-sparse.json" --clips "$out/list.json"
    ;;
  own-clips)
    cmu=${MFGP_DATA:-$src/../shared/cmu}
    mkdir -p "$out/data/02"
    ln -s "$cmu/02/02.asf" "$cmu/02/02_01.amc" "$out/data/02/"
    # 02_02 with one value of frame 3's lfemur line made a word (a copy in the build tree, not committed).
    awk '/^3$/ { f = 1 } f && $1 == "lfemur" { $2 = "oops"; f = 0 } { print }' "$cmu/02/02_02.amc" >"$out/data/02/02_bad.amc"
    bad_line=$(grep -n '^lfemur oops' "$out/data/02/02_bad.amc" | cut -d: -f1)
    [ -n "$bad_line" ] || fail "the malformed copy was not made"
    echo '{"downsample": 4, "clips": [{"amc": "02/02_01.amc", "asf": "02/02.asf", "subject": "02", "gait": "walk"},
           {"amc": "02/02_bad.amc", "asf": "02/02.asf", "subject": "02", "gait": "walk"}]}' >"$out/list.json"
    refused 2 "rank 1/2.*parse error: .*02_bad.amc:$bad_line: near 'oops'" --config "$src/configs/cdm-style-sparse.json" \
      --clips "$out/list.json" --data "$out/data" --inducing 20
    grep -q 'rank 0/2.*parse error' "$out/log" && fail "rank 0 parsed rank 1's clip"
    # A good list: the root names each rank's clips and frames.
    run 2 --config "$src/configs/cdm-style-sparse.json" "${paper[@]}" --max-iterations 2 -o "$out/model.json" \
      >"$out/log" 2>&1 || fail "2 ranks: $(tail -3 "$out/log")"
    grep -q 'each rank loaded its own clips in [0-9.]* s (rank 0: clips 1..3, 157 frames; rank 1: clips 4..6, 157 frames)' \
      "$out/log" || fail "no share line: $(head -3 "$out/log")"
    ;;
  kill)
    run 2 --config "$src/configs/bgpdm-style-sparse.json" "${paper[@]}" --max-iterations 100000 --progress-every 5 \
      -o "$out/model.json" >"$out/log" 2>&1 &
    pid=$!
    wait_for 'iteration    10' "$out/log" "$pid" || fail "training never reached iteration 10: $(tail -3 "$out/log")"
    victim=$(rank1)
    [ -n "$victim" ] || fail "rank 1 not found"
    kill -9 $victim
    start=$SECONDS
    for _ in $(seq 300); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then kill -9 "$pid"; fail "mpirun still running 30 s after rank 1 died"; fi
    wait "$pid"
    rc=$?
    tail -4 "$out/log"
    echo "mpirun exit $rc, $((SECONDS - start)) s after rank 1 was killed"
    [ "$rc" != 0 ] || fail "exit code 0 after a rank died"
    grep -q 'rank 1' "$out/log" || fail "mpirun's message does not name rank 1"
    [ ! -e "$out/model.json" ] || fail "a model was written"
    ;;
  interrupt)
    # A script's background job (and ctest's children) start with SIGINT ignored: mpirun gets the default back.
    env --default-signal=INT "$mpiexec" -np 2 --oversubscribe --bind-to none "$train" --config "$src/configs/bgpdm-style-sparse.json" "${paper[@]}" --max-iterations 100000 --progress-every 5 \
      -o "$out/model.json" >"$out/log" 2>&1 &
    pid=$!
    wait_for 'iteration    10' "$out/log" "$pid" || fail "training never reached iteration 10: $(tail -3 "$out/log")"
    kill -INT "$pid"
    wait "$pid"
    rc=$?
    tail -4 "$out/log"
    echo "mpirun exit $rc"
    grep -q '"interrupted": true' "$out/model.json" || fail "no model marked interrupted"
    [ "$(grep -c 'wrote ' "$out/log")" = 1 ] || fail "the model was not written exactly once"
    [ -z "$(find "$out" -name '.*.tmp-*')" ] || fail "temporary file left"
    "$tool" "$out/model.json" || fail "the interrupted model does not re-evaluate"
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "passed"
