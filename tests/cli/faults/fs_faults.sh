#!/usr/bin/env bash
# File-system faults and hostile paths, on mfgp-synth convert of the tiny fixture: each case checks
# the exit code, one stderr line matching the expected message, and that nothing that was there is
# damaged (and no temporary file is left). Prints one table row per case.
#   fs_faults.sh SYNTH ENOSPC_SHIM FIXTURES_DIR OUT_DIR
set -u
synth=$1 shim=$2 fix=$3 out=$4
rm -rf "$out" && mkdir -p "$out"
conv=("$synth" convert --asf "$fix/tiny.asf" --amc "$fix/tiny.amc")
failed=0
echo "| case | exit | message | what was there |"
echo "| --- | ---: | --- | --- |"
# case NAME WANT_RC REGEX CHECK -- COMMAND...   (CHECK: a shell test run afterwards)
case_() {
  local name=$1 want=$2 regex=$3 check=$4
  shift 5
  timeout 20 "$@" >"$out/$name.stdout" 2>"$out/$name.stderr" </dev/null
  local rc=$? lines msg
  lines=$(grep -c '' "$out/$name.stderr")
  msg=$(head -c 160 "$out/$name.stderr" | head -1)
  local ok=1
  [ "$rc" = "$want" ] || ok=0
  if [ "$want" != 0 ]; then
    [ "$lines" = 1 ] || ok=0
    grep -Eq -- "$regex" "$out/$name.stderr" || ok=0
  fi
  eval "$check" || ok=0
  [ -z "$(find "$out" /tmp -maxdepth 1 -name '.*.tmp-*' -newer "$out/.start" 2>/dev/null | head -1)" ] || ok=0
  echo "| $name | $rc | ${msg:-(none)} | $([ "$ok" = 1 ] && echo "intact" || echo "FAILED") |"
  [ "$ok" = 1 ] || { failed=1; echo "FAIL [$name]: exit $rc (want $want), stderr:"; cat "$out/$name.stderr"; }
}
touch "$out/.start"

echo good > "$out/full.bvh"
case_ enospc 4 "cannot write: No space left on device" '[ "$(cat "$out/full.bvh")" = good ]' -- \
  env LD_PRELOAD="$shim" ASAN_OPTIONS="${ASAN_OPTIONS:-}:verify_asan_link_order=0" "${conv[@]}" -o "$out/full.bvh"
case_ dev-full 4 "/dev/full: is a character device, not a regular file: not replaced" '[ -c /dev/full ]' -- \
  "${conv[@]}" -o /dev/full
mkfifo "$out/fifo.bvh"
case_ fifo-output 4 "is a FIFO, not a regular file: not replaced" '[ -p "$out/fifo.bvh" ]' -- "${conv[@]}" -o "$out/fifo.bvh"
mkdir "$out/dir.bvh"
case_ directory-output 4 "is a directory, not a regular file: not replaced" '[ -d "$out/dir.bvh" ]' -- \
  "${conv[@]}" -o "$out/dir.bvh"
case_ unwritable-folder 4 "cannot create a temporary file in '/proc'" '[ ! -e /proc/mfgp-fault.bvh ]' -- \
  "${conv[@]}" -o /proc/mfgp-fault.bvh
echo good > "$out/real.bvh"
ln -s real.bvh "$out/link.bvh"
case_ symlink-followed 0 - '[ -L "$out/link.bvh" ] && grep -q "^HIERARCHY" "$out/real.bvh"' -- "${conv[@]}" -o "$out/link.bvh"
case_ dev-zero-input 4 "/dev/zero: is a character device, not a regular file" 'true' -- \
  "$synth" convert --asf "$fix/tiny.asf" --amc /dev/zero -o "$out/z.bvh"
mkfifo "$out/fifo.amc"
case_ fifo-input 4 "fifo.amc: is a FIFO, not a regular file" '[ ! -e "$out/f.bvh" ]' -- \
  "$synth" convert --asf "$fix/tiny.asf" --amc "$out/fifo.amc" -o "$out/f.bvh"
# A model whose features nest 100000 arrays deep (it crashed the readers' recursive copies).
{ printf '{"schema_version": 1, "x": '; head -c 100000 /dev/zero | tr '\0' '['; } > "$out/deep.json"
case_ deep-json 2 "deep.json: x(\\[0\\])+: nested deeper than 64 levels" 'true' -- \
  "$synth" latent --model "$out/deep.json" -o "$out/latent.svg"
exit $failed
