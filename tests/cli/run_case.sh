#!/usr/bin/env bash
# One process-level contract test.
#   run_case.sh TMP_ROOT NAME EXPECTED_EXIT STDERR_REGEX ABSENT_FILE -- COMMAND...
# Runs COMMAND (with @TMP@ replaced by a fresh folder TMP_ROOT/NAME) and checks: the exit code;
# for a failure, that stderr is exactly one line matching STDERR_REGEX (extended regex); that
# ABSENT_FILE (relative to the folder, "-" for none) was not created, and that no temporary file
# was left in the folder. If @TMP@/keep.txt is named as ABSENT_FILE... (see `keep:` below).
# ABSENT_FILE "keep:F" instead pre-creates F with the text "good" and checks it still says so.
set -u
tmp_root=$1 name=$2 want_rc=$3 regex=$4 absent=$5
shift 5
[ "$1" = "--" ] && shift
dir="$tmp_root/$name"
rm -rf "$dir" && mkdir -p "$dir"
keep=""
if [ "${absent#keep:}" != "$absent" ]; then
  keep=${absent#keep:}
  echo good > "$dir/$keep"
  absent=-
fi
cmd=()
for a in "$@"; do cmd+=("${a//@TMP@/$dir}"); done
"${cmd[@]}" >"$dir.stdout" 2>"$dir.stderr" </dev/null
rc=$?
fail() { echo "FAIL [$name]: $*"; echo "--- command: ${cmd[*]}"; echo "--- stdout:"; cat "$dir.stdout"; echo "--- stderr:"; cat "$dir.stderr"; exit 1; }
[ "$rc" = "$want_rc" ] || fail "exit code $rc, expected $want_rc"
if [ "$regex" != "-" ]; then
  if [ "$want_rc" != 0 ]; then
    lines=$(grep -c '' "$dir.stderr")
    [ "$lines" = 1 ] || fail "stderr has $lines lines, expected one message"
    grep -Eq -- "$regex" "$dir.stderr" || fail "stderr does not match /$regex/"
  else
    grep -Eq -- "$regex" "$dir.stdout" "$dir.stderr" || fail "output does not match /$regex/"
  fi
fi
[ "$absent" = "-" ] || [ ! -e "$dir/$absent" ] || fail "$absent was created"
[ -z "$keep" ] || [ "$(cat "$dir/$keep")" = good ] || fail "$keep was overwritten"
leftover=$(find "$dir" -name '.*.tmp-*' | head -1)
[ -z "$leftover" ] || fail "temporary file left: $leftover"
echo "ok [$name]"
