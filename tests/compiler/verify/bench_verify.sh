#!/usr/bin/env bash
# Whole-process speed of scara-verify on a 1280x720 after-photo against scara-cc compiling the
# same photo, runs interleaved, medians side by side. Prints figures; asserts nothing.
#   tests/compiler/verify/bench_verify.sh BUILD_DIR [RUNS]
set -euo pipefail
build=${1:?usage: bench_verify.sh BUILD_DIR [RUNS]}
root=$(cd "$(dirname "$0")/../../.." && pwd)
runs=${2:-15}
robot=$root/samples/robot/scara.yaml
program=$root/samples/golden/part-with-hole.jprog
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/tests/compiler/verify/scara-make-after-photo" "$program" "$robot" "$work"
photo=$work/after.jpg
cc=("$build/bin/scara-cc" "$photo" -o "$work/p.jprog" --robot "$robot" --calib "$work/calib.yaml"
    --camera "$work/camera.yaml" --threshold grey:150)
verify=("$build/bin/scara-verify" "$program" --robot "$robot" --calib "$work/calib.yaml" --camera "$work/camera.yaml"
        --photo "$photo" --csv "$work/err.csv" --summary "$work/summary.json" --plot "$work/err.svg")
"${cc[@]}" >/dev/null 2>&1 || { echo "scara-cc failed on the after-photo"; exit 1; }
"${verify[@]}" >/dev/null || { echo "scara-verify failed"; exit 1; }

# One timing: "WALL_MS CPU_MS" (CPU = user + system), from bash's time at 1 ms resolution.
time_ms() {
  local TIMEFORMAT='%3R %3U %3S'
  { time "$@" >/dev/null 2>&1; } 2>"$work/time"
  awk '{printf "%.0f %.0f\n", $1 * 1000, ($2 + $3) * 1000}' "$work/time"
}
: >"$work/cc"; : >"$work/verify"
for _ in $(seq "$runs"); do
  time_ms "${cc[@]}" >>"$work/cc"
  time_ms "${verify[@]}" >>"$work/verify"
done
median() { sort -n | awk '{a[NR]=$1} END {printf "%.0f", (NR % 2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
cc_wall=$(cut -d' ' -f1 "$work/cc" | median); cc_cpu=$(cut -d' ' -f2 "$work/cc" | median)
v_wall=$(cut -d' ' -f1 "$work/verify" | median); v_cpu=$(cut -d' ' -f2 "$work/verify" | median)
echo "photo: 1280x720 synthetic after-photo of $(basename "$program"); $runs runs each, interleaved; medians"
printf '%-52s %8s %8s\n' "" "wall ms" "cpu ms"
printf '%-52s %8s %8s\n' "scara-cc PHOTO (program)" "$cc_wall" "$cc_cpu"
printf '%-52s %8s %8s\n' "scara-verify PROG --photo PHOTO (csv, summary, plot)" "$v_wall" "$v_cpu"
awk -v a="$v_wall" -v b="$cc_wall" -v c="$v_cpu" -v d="$cc_cpu" 'BEGIN {printf "ratio verify/compile: wall %.2f, cpu %.2f\n", a / b, c / d}'
"${verify[@]}" | head -1
