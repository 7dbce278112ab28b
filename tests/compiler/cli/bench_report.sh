#!/usr/bin/env bash
# Size and render time of `scara-prog report` for a long program (default 360 000 samples, one
# hour at 10 ms) in headless Chromium. Prints figures; asserts nothing.
#   tests/compiler/cli/bench_report.sh BUILD_DIR [SAMPLES] [RUNS]
# Render time: Chromium's wall time for --dump-dom (load, script, layout) and for --screenshot
# (also paint) of the report minus that of an empty page (the browser's start-up), and the page's
# own data-render-ms (navigation start to the end of its script).
set -euo pipefail
build=${1:?usage: bench_report.sh BUILD_DIR [SAMPLES] [RUNS]}
samples=${2:-360000}
runs=${3:-5}
root=$(cd "$(dirname "$0")/../../.." && pwd)
robot=$root/samples/robot/scara.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

chromium_run() {  # MODE FILE: a fresh profile each time
  local profile
  profile=$(mktemp -d "$work/profile.XXXXXX")
  chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$profile" --window-size=1100,4000 $1 "file://$2" 2>/dev/null
}
chromium_dom() { chromium_run --dump-dom "$1"; }
median() { sort -n | awk '{a[NR]=$1} END {printf "%.0f", (NR % 2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
wall_ms() {  # MODE FILE: median wall time of chromium_run over $runs runs
  for _ in $(seq "$runs"); do
    local t0 t1
    t0=$(date +%s%N); chromium_run "$1" "$2" >/dev/null; t1=$(date +%s%N)
    echo $(((t1 - t0) / 1000000))
  done | median
}

"$build/tests/compiler/cli/report-bench-program" "$work/long.jprog" "$samples"
t0=$(date +%s%N)
"$build/bin/scara-prog" report "$work/long.jprog" --robot "$robot" \
  --against "$root/samples/golden/part-with-hole.jprog" -o "$work/long.html"
t1=$(date +%s%N)
echo "program: $samples samples, $(stat -c %s "$work/long.jprog") bytes of JPROG"
echo "report: $(stat -c %s "$work/long.html") bytes, written in $(((t1 - t0) / 1000000)) ms"
echo '<!DOCTYPE html><html><body>empty</body></html>' >"$work/empty.html"
empty=$(wall_ms --dump-dom "$work/empty.html")
report=$(wall_ms --dump-dom "$work/long.html")
empty_shot=$(wall_ms --screenshot="$work/shot.png" "$work/empty.html")
report_shot=$(wall_ms --screenshot="$work/shot.png" "$work/long.html")
page_ms=$(for _ in $(seq "$runs"); do chromium_dom "$work/long.html" | grep -o 'data-render-ms="[0-9]*"' | grep -o '[0-9]*'; done | median)
errors=$(chromium_dom "$work/long.html" | grep -o '<html[^>]*>' | grep -c 'data-script-errors' || true)
echo "chromium --dump-dom (median of $runs): empty page $empty ms, report $report ms, difference $((report - empty)) ms"
echo "chromium --screenshot 1100x4000 (median of $runs): empty page $empty_shot ms, report $report_shot ms, difference $((report_shot - empty_shot)) ms"
echo "page's own data-render-ms (median of $runs): $page_ms ms; pages with script errors: $errors"
