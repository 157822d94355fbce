#!/usr/bin/env bash
# Coverage-guided fuzzing of every input reader (docs/testing.md, "Fuzzing").
#   scripts/fuzz.sh [SECONDS] [TARGET...]     # default: 60 s for each of the seven targets
#   FUZZ_JOBS=2 scripts/fuzz.sh 600           # two targets at a time (one per core)
# Installs clang-15 and libFuzzer (Debian) when missing, builds build-fuzz/ (clang, ASan + UBSan +
# libFuzzer instrumentation, MFGP_FUZZ=ON), then runs each target for SECONDS with its dictionary
# (fuzz/dict/), a 10 s per-input timeout and a 2 GB RSS limit, on build-fuzz/corpus/<target>/
# (kept between runs) seeded from the build's seed corpus. A crash, hang, leak, sanitizer report or
# broken round-trip property is minimised and stored as data-fixtures/fuzz-regressions/<target>/
# crash-<sha1> (commit it with the fix: the test command replays that folder). Prints a Markdown
# table (runs, exec/s, libFuzzer's cov: and ft:, corpus size, peak RSS, findings) and writes it as CSV to
# build-fuzz/fuzz-summary.csv. Exit status 1 when any target found something.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(asf amc bvh clip_list config model roundtrip)
jobs=${FUZZ_JOBS:-1}
scripts/setup.sh --with-fuzz
dir=build-fuzz
cmake -S . -B $dir -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-15 -DCMAKE_CXX_COMPILER=clang++-15 \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DMFGP_FUZZ=ON -DMFGP_BUILD_TESTS=OFF -DMFGP_BUILD_BENCH=OFF \
  -DMFGP_NATIVE=OFF -DMFGP_SANITIZE="address;undefined" >/dev/null
cmake --build $dir -j"$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}")
mkdir -p $dir/logs $dir/artifacts

run_one() {
  local t=$1 dict=fuzz/dict/json.dict
  case $t in asf) dict=fuzz/dict/asf.dict ;; amc | roundtrip) dict=fuzz/dict/amc.dict ;; bvh) dict=fuzz/dict/bvh.dict ;; esac
  mkdir -p $dir/corpus/$t $dir/artifacts/$t
  local start=$SECONDS
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    $dir/fuzz/fuzz_$t -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -dict=$dict -artifact_prefix=$dir/artifacts/$t/ $dir/corpus/$t $dir/fuzz-seeds/$t >$dir/logs/$t.log 2>&1 || true
  echo $((SECONDS - start)) >$dir/logs/$t.seconds  # less than asked when a finding stopped it
}
running=0
for t in "${targets[@]}"; do
  echo "fuzz: $t for $seconds s (log $dir/logs/$t.log)"
  run_one "$t" &
  running=$((running + 1))
  if [ $running -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
done
wait

found=0
echo
echo "| target | seconds | runs | exec/s | cov | ft | corpus | peak RSS MB | findings |"
echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |"
echo "target,seconds,runs,exec_per_s,cov,ft,corpus,peak_rss_mb,findings" >$dir/fuzz-summary.csv
for t in "${targets[@]}"; do
  log=$dir/logs/$t.log
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  rss=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  last=$(grep -E '^#[0-9]+' "$log" | grep 'cov:' | tail -1)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*' || echo 0)
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*' || echo 0)
  corp=$(echo "$last" | grep -o 'corp: [0-9]*' | grep -o '[0-9]*' || echo 0)
  findings=""
  for a in $dir/artifacts/$t/*; do
    [ -f "$a" ] || continue
    name=$(basename "$a")
    mkdir -p data-fixtures/fuzz-regressions/$t
    out=data-fixtures/fuzz-regressions/$t/$name
    # Minimise (libFuzzer keeps the smallest input that still fails; -runs bounds its loop), then
    # store. An input grown from a CMU slice must be rewritten on the fixtures before it is
    # committed (data-fixtures/ holds no CMU data): the message below says so.
    ASAN_OPTIONS=detect_leaks=1 timeout 300 $dir/fuzz/fuzz_$t -minimize_crash=1 -runs=20000 -timeout=10 \
      -exact_artifact_path="$out" "$a" >$dir/logs/$t.minimise.log 2>&1 || true
    [ -f "$out" ] || cp "$a" "$out"
    rm -f "$a"
    findings="$findings $out"
    found=1
  done
  [ -n "$findings" ] || findings="none"
  ran=$(cat $dir/logs/$t.seconds 2>/dev/null || echo "$seconds")
  echo "| $t | $ran | $runs | $rate | $cov | $ft | $corp | $rss | $findings |"
  echo "$t,$ran,$runs,$rate,$cov,$ft,$corp,$rss,$findings" >>$dir/fuzz-summary.csv
done
if [ $found = 1 ]; then
  echo "fuzz: findings stored under data-fixtures/fuzz-regressions/ (logs in $dir/logs/). Before committing" >&2
  echo "one, check that it holds no CMU data (the seeds include CMU slices): rewrite it on data-fixtures/." >&2
  exit 1
fi
