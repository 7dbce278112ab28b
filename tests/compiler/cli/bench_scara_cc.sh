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
cc=$build/bin/scara-cc
floor=$build/tests/compiler/cli/scara-cc-floor
robot=$root/samples/robot/scara.yaml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Median of $runs runs of a command: "WALL_MS CPU_MS" (CPU = user + system, less sensitive than
# wall time to other processes on a shared machine).
median_ms() {
  local walls=() cpus=()
  for _ in $(seq "$runs"); do
    local t
    /usr/bin/time -o "$work/time" -f '%e %U %S' "$@" >/dev/null 2>&1 || true
    t=$(tail -1 "$work/time")
    walls+=($(awk '{printf "%d", $1 * 1000}' <<<"$t"))
    cpus+=($(awk '{printf "%d", ($2 + $3) * 1000}' <<<"$t"))
  done
  local med='{a[NR]=$1} END {printf "%.0f", (NR % 2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'
  echo "$(printf '%s\n' "${walls[@]}" | sort -n | awk "$med") $(printf '%s\n' "${cpus[@]}" | sort -n | awk "$med")"
}

echo "photo: $photo ($(identify -format '%wx%h' "$photo" 2>/dev/null || echo 'size unknown'))"
echo "runs: $runs (medians, whole process; /usr/bin/time resolution 10 ms)"
floor_ms=$(median_ms "$floor" "$photo")
cc_ms=$(median_ms "$cc" "$photo" -o "$work/p.jprog" --robot "$robot" --calib "$calib")
contours_ms=$(median_ms "$cc" "$photo" -o "$work/c.csv" --robot "$robot" --calib "$calib" --emit contours)
printf '%-40s %8s %8s\n' "" "wall ms" "cpu ms"
printf '%-40s %8s %8s\n' "floor (decode + threshold + trace)" $floor_ms
printf '%-40s %8s %8s\n' "scara-cc --emit contours" $contours_ms
printf '%-40s %8s %8s\n' "scara-cc (program)" $cc_ms
awk -v a="$cc_ms" -v b="$floor_ms" -v c="$contours_ms" 'BEGIN {
  split(a, x, " "); split(b, y, " "); split(c, z, " ");
  printf "ratio program/floor: wall %.2f, cpu %.2f   contours/floor: wall %.2f, cpu %.2f\n", x[1] / y[1], x[2] / y[2], z[1] / y[1], z[2] / y[2] }'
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
