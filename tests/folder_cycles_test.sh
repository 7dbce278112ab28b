#!/usr/bin/env bash
# No two source folders include each other, at any depth (compiler/vision/mask and
# compiler/vision/edges as much as compiler/ and executor/): tsort finds every loop in the graph
# of folder -> included folder. Which folder may include which is include_layers.cmake's check.
# Usage: folder_cycles_test.sh REPO_ROOT
set -euo pipefail
cd "${1:?usage: folder_cycles_test.sh REPO_ROOT}"

edges=$(mktemp)
trap 'rm -f "$edges" "$edges.loop"' EXIT
while IFS= read -r file; do
  from=$(dirname "$file")
  sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$file" | while IFS= read -r included; do
    [ -e "$included" ] || continue  # a system or third-party header
    to=$(dirname "$included")
    [ "$from" = "$to" ] || echo "$from $to"
  done
done < <(git ls-files '*.cpp' '*.hpp' | grep -v '^tests/\|^tools/') | sort -u > "$edges"

if ! tsort "$edges" > /dev/null 2> "$edges.loop"; then
  echo "FAIL: folders include each other (each loop's folders, as tsort lists them):"
  grep -v "input contains a loop" "$edges.loop" | sed 's/^tsort: /  /'
  exit 1
fi
echo "folder cycles: none among $(cut -d' ' -f1 "$edges" | sort -u | wc -l) folders"
