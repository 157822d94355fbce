#!/usr/bin/env bash
# Ctrl-C during mfgp-train: SIGINT once training has logged its first iterations must stop at the
# current iterate, write the model marked "interrupted": true, exit with code 130, and leave no
# temporary file. (The signal is sent after the progress lines appear, not after a fixed delay, so
# a slow machine or a sanitizer build cannot race the handler.)
#   interrupt_train.sh TRAIN SOURCE_DIR OUT_DIR MODEL_TOOL
set -u
train=$1 src=$2 out=$3 tool=$4
rm -rf "$out" && mkdir -p "$out"
"$train" --config "$src/configs/gpdm.json" --clips "$src/configs/paper-train.json" -o "$out/model.json" \
  --progress-every 5 >"$out/stdout" 2>"$out/stderr" &
pid=$!
for _ in $(seq 600); do  # up to 60 s for iteration 10 to be logged
  grep -q 'iteration    10' "$out/stderr" 2>/dev/null && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
grep -q 'iteration    10' "$out/stderr" || { cat "$out/stderr"; echo "FAIL: training never reached iteration 10"; kill "$pid"; exit 1; }
kill -INT "$pid"
wait "$pid"
rc=$?
cat "$out/stdout" "$out/stderr"
[ "$rc" = 130 ] || { echo "FAIL: exit code $rc, expected 130"; exit 1; }
grep -q '"interrupted": true' "$out/model.json" || { echo "FAIL: model not marked interrupted"; exit 1; }
grep -q 'interrupted (Ctrl-C)' "$out/model.json" || { echo "FAIL: termination reason missing"; exit 1; }
[ -z "$(find "$out" -name '.*.tmp-*')" ] || { echo "FAIL: temporary file left"; exit 1; }
"$tool" "$out/model.json" || exit 1
echo "1 passed, 0 failed"
