# Sourced by the reader checks: assimp_check FILE.bvh -- assimp reads FILE.bvh with one node per
# joint and End Site and one animation channel per joint (exit 1 otherwise).
assimp_check() {
  local bvh=$1 info nodes channels joints ends
  if ! command -v assimp >/dev/null 2>&1; then
    echo "FAIL: assimp not installed (scripts/test.sh installs assimp-utils)" >&2
    exit 1
  fi
  info=$(assimp info "$bvh" 2>&1 | grep -v '%')
  nodes=$(awk '/^Nodes:/{print $2}' <<<"$info")
  channels=$(awk '/^Animation Channels:/{print $3}' <<<"$info")
  joints=$(grep -cE '^ *(ROOT|JOINT) ' "$bvh")
  ends=$(grep -c 'End Site' "$bvh")
  echo "assimp info $(basename "$bvh"): ${nodes:-?} nodes, ${channels:-?} animation channels"
  if [ "${nodes:-0}" != $((joints + ends)) ] || [ "${channels:-0}" != "$joints" ]; then
    echo "FAIL: assimp read ${nodes:-no} nodes / ${channels:-no} channels from $bvh" \
         "(expected $((joints + ends)) / $joints)" >&2
    exit 1
  fi
}
