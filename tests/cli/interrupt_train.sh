#!/usr/bin/env bash
# Ctrl-C during mfgp-train: SIGINT after 2 s must stop at the current iterate, write the model
# marked "interrupted": true, exit with code 130, and leave no temporary file.
#   interrupt_train.sh TRAIN SOURCE_DIR OUT_DIR MODEL_TOOL
set -u
train=$1 src=$2 out=$3 tool=$4
rm -rf "$out" && mkdir -p "$out"
"$train" --config "$src/configs/gpdm.json" --clips "$src/configs/paper-train.json" -o "$out/model.json" \
  --log-level warn >"$out/stdout" 2>"$out/stderr" &
pid=$!
sleep 2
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
