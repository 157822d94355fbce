#!/usr/bin/env bash
# Builds the seed corpora of the fuzz targets (run by the build, never committed):
#   fuzz/make_seeds.sh OUT_DIR SOURCE_DIR CMU_ROOT
# OUT_DIR/<target>/ gets the project's own fixtures (data-fixtures/, configs/, tests/cli/) and,
# when CMU_ROOT holds the CMU clips, small slices of real files: three whole skeletons (ASF, about
# 9 KB each) and the header plus the first three frames of three clips (AMC). The slices live in
# the build tree only.
set -euo pipefail
out=$1 src=$2 cmu=$3
rm -rf "$out.tmp"
mkdir -p "$out.tmp"/{asf,amc,bvh,roundtrip,clip_list,config,model}
fx=$src/data-fixtures
put() {  # put TARGET FILE...  (copies under a name that keeps the folder: bad_nan.amc)
  local target=$1
  shift
  for f in "$@"; do
    [ -f "$f" ] || continue
    cp "$f" "$out.tmp/$target/$(basename "$(dirname "$f")")_$(basename "$f")"
  done
}
put asf "$fx"/*.asf "$fx"/bad/*.asf
put amc "$fx"/*.amc "$fx"/bad/*.amc
put roundtrip "$fx"/biped.amc
put bvh "$fx"/golden/*.bvh "$fx"/bad/*.bvh
put clip_list "$src"/configs/paper-*.json "$fx"/bad/cliplist_*.json "$src"/tests/cli/*list*.json
put config "$src"/configs/{gpdm,gpdm-style,bgpdm,bgpdm-style,cdm-style}.json "$fx"/bad/config_*.json \
  "$src"/tests/cli/bad-config-*.json
put model "$fx"/models/*.json "$fx"/bad/model_*.json
# Lists over the fixtures, which the clip-list target loads and turns into training data.
cat >"$out.tmp/clip_list/gen_biped.json" <<'J'
{"downsample": 1, "clips": [{"amc": "biped.amc", "asf": "biped.asf", "subject": "a", "gait": "walk"},
 {"amc": "biped.amc", "asf": "biped.asf", "first": 1, "last": 3, "subject": "b", "gait": "run"}]}
J
cat >"$out.tmp/clip_list/gen_labels.json" <<'J'
{"description": "d", "downsample": 2, "clips": [{"amc": "biped.amc", "asf": "biped.asf", "name": "x",
 "stands_in_for": "y", "labels": {"subject": "a", "gait": "walk"}}]}
J
slices=0
if [ -d "$cmu" ]; then
  for s in 07 16 35; do put asf "$cmu/$s/$s.asf"; done
  for c in 07/07_01 16/16_35 35/35_17; do
    [ -f "$cmu/$c.amc" ] || continue
    # The header and frames 1-3: every line before the line that is just "4".
    awk '$0 ~ /^[[:space:]]*4[[:space:]]*$/ {exit} {print}' "$cmu/$c.amc" >"$out.tmp/amc/cmu_$(basename "$c").amc"
    cp "$out.tmp/amc/cmu_$(basename "$c").amc" "$out.tmp/roundtrip/"
    slices=$((slices + 1))
  done
fi
rm -rf "$out"
mv "$out.tmp" "$out"
echo "fuzz seeds: $(find "$out" -type f | wc -l) files in $out ($slices CMU clip slices)"
