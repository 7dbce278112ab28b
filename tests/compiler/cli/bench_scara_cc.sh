#!/usr/bin/env bash
# Whole-process speed of scara-cc against the floor program (decode, threshold, trace; linked the
# same way), and batch throughput. Prints figures; asserts nothing.
#   tests/compiler/cli/bench_scara_cc.sh BUILD_DIR [PHOTO] [CALIB] [RUNS]
set -euo pipefail
build=${1:?usage: bench_scara_cc.sh BUILD_DIR [PHOTO] [CALIB] [RUNS]}
root=$(cd "$(dirname "$0")/../../.." && pwd)
photo=${2:-$root/samples/photos/part-with-hole.jpg}
calib=${3:-$root/samples/calib/reference-camera.yaml}
runs=${4:-15}
cc=$build/compiler/scara-cc
floor=$build/tests/compiler/cli/scara-cc-floor
robot=$root/samples/robot/scara.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median_ms() {  # command... -> median wall time of $runs runs, ms
  local times=()
  for _ in $(seq "$runs"); do
    local t0 t1
    t0=$(date +%s%N)
    "$@" >/dev/null 2>&1
    t1=$(date +%s%N)
    times+=($(( (t1 - t0) / 1000 )))
  done
  printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR]=$1} END {printf "%.1f", (NR % 2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2) / 1000}'
}

echo "photo: $photo ($(identify -format '%wx%h' "$photo" 2>/dev/null || echo 'size unknown'))"
echo "runs: $runs (median wall time, whole process)"
floor_ms=$(median_ms "$floor" "$photo")
cc_ms=$(median_ms "$cc" "$photo" -o "$work/p.jprog" --robot "$robot" --calib "$calib")
contours_ms=$(median_ms "$cc" "$photo" -o "$work/c.csv" --robot "$robot" --calib "$calib" --emit contours)
echo "floor (decode + threshold + trace):   $floor_ms ms"
echo "scara-cc --emit contours:             $contours_ms ms"
echo "scara-cc (program):                   $cc_ms ms"
awk -v a="$cc_ms" -v b="$floor_ms" -v c="$contours_ms" 'BEGIN {printf "ratio program/floor: %.2f   contours/floor: %.2f\n", a / b, c / b}'
echo "per-stage times of one compile (--timings):"
"$cc" "$photo" -o "$work/p.jprog" --robot "$robot" --calib "$calib" --timings 2>&1 | grep '^timings'

count=8
for i in $(seq "$count"); do cp "$photo" "$work/photo$i.${photo##*.}"; done
mkdir -p "$work/out"
for jobs in 1 2; do
  t0=$(date +%s%N)
  "$cc" "$work"/photo*."${photo##*.}" -O "$work/out" --robot "$robot" --calib "$calib" --jobs "$jobs" >/dev/null 2>&1
  t1=$(date +%s%N)
  awk -v n="$count" -v ns="$((t1 - t0))" -v j="$jobs" 'BEGIN {printf "batch of %d photos, --jobs %d: %.2f s, %.2f photos/s\n", n, j, ns / 1e9, n / (ns / 1e9)}'
done
