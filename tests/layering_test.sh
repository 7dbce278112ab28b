#!/usr/bin/env bash
# The folders depend one way: no include cycle between any two source folders, and no include
# from a lower layer into a higher one (the table below; ../README.md's layout says why).
# Usage: layering_test.sh REPO_ROOT
set -euo pipefail
root=${1:?usage: layering_test.sh REPO_ROOT}
cd "$root"

# Each top-level folder and the folders it may include. tests/ and tools/ may include anything.
declare -A may_include=(
  [base]=""
  [robot]="base"
  [formats]="base robot"
  [geometry]="base"
  [executor]="base robot formats"
  [compiler]="base robot formats geometry"
)

failures=0
edges=$(mktemp)
trap 'rm -f "$edges"' EXIT

while IFS= read -r file; do
  from_dir=$(dirname "$file")
  from_top=${file%%/*}
  while IFS= read -r included; do
    [ -e "$included" ] || continue  # a system or third-party header
    to_dir=$(dirname "$included")
    to_top=${included%%/*}
    [ "$from_dir" = "$to_dir" ] || echo "$from_dir $to_dir" >> "$edges"
    [ "$from_top" = "$to_top" ] && continue
    case "$from_top" in tests | tools) continue ;; esac
    if [[ " ${may_include[$from_top]-} " != *" $to_top "* ]]; then
      echo "FAIL: $file includes $included: $from_top/ may include only: ${may_include[$from_top]:-nothing of ours}"
      failures=$((failures + 1))
    fi
  done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$file")
done < <(git ls-files '*.cpp' '*.hpp' | grep -v '^tests/\|^tools/')

# A cycle between folders at any depth: tsort names the folders on it.
if ! sort -u "$edges" | tsort > /dev/null 2> "$edges.loop"; then
  echo "FAIL: folders include each other:"
  grep -v "input contains a loop" "$edges.loop" | sed 's/^tsort: /  /'
  failures=$((failures + 1))
fi
rm -f "$edges.loop"

[ "$failures" -eq 0 ] && echo "layering: every include points one way"
exit $((failures > 0))
