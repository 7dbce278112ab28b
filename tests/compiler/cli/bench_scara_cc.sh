#!/usr/bin/env bash
# Whole-process speed of scara-cc against the floor program (decode, threshold, trace; linked the
# same way), and batch throughput. Prints figures; asserts nothing.
#   tests/compiler/cli/bench_scara_cc.sh BUILD_DIR [PHOTO] [CALIB] [RUNS]
# With SCARA_CC_ROW=1, instead one markdown row of CPU times (user + system, ms) of the floor and
# of scara-cc with SCARA_CC_OPTIONS (default `--emit contours`), run in turn RUNS times: medians
# with the range of each and their ratio. With SCARA_CC_BEFORE set to another scara-cc (e.g. a
# build of main), that one runs in turn with them too (paired, so that the machine's load weighs
# on both alike): its times, the ratios, and whether the outputs are the same bytes.
#   SCARA_CC_ROW=1 tests/compiler/cli/bench_scara_cc.sh BUILD_DIR PHOTO CALIB RUNS
#   SCARA_CC_BEFORE=OTHER/bin/scara-cc tests/compiler/cli/bench_scara_cc.sh BUILD_DIR PHOTO CALIB RUNS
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

if [ -n "${SCARA_CC_BEFORE:-}" ] || [ "${SCARA_CC_ROW:-0}" = 1 ]; then
  TIMEFORMAT='%3U %3S'
  cpu_ms() {  # user + system of one run, ms (getrusage: 1 ms resolution)
    local t
    t=$( { time "$@" >/dev/null 2>&1; } 2>&1 ) || true
    awk '{printf "%d\n", ($1 + $2) * 1000 + 0.5}' <<<"$t"
  }
  read -r -a options <<<"${SCARA_CC_OPTIONS:---emit contours}"
  floors=() befores=() afters=()
  for _ in $(seq "$runs"); do
    floors+=("$(cpu_ms "$floor" "$photo")")
    [ -n "${SCARA_CC_BEFORE:-}" ] && befores+=("$(cpu_ms "$SCARA_CC_BEFORE" "$photo" -o "$work/b.out" --robot "$robot" --calib "$calib" "${options[@]}")")
    afters+=("$(cpu_ms "$cc" "$photo" -o "$work/a.out" --robot "$robot" --calib "$calib" "${options[@]}")")
  done
  stats() {  # "median min max"
    printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {printf "%d %d %d", (NR % 2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2), a[1], a[NR]}'
  }
  read -r fm f0 f1 <<<"$(stats "${floors[@]}")"
  read -r am a0 a1 <<<"$(stats "${afters[@]}")"
  if [ -z "${SCARA_CC_BEFORE:-}" ]; then
    awk -v n="$(basename "$photo")" -v fm="$fm" -v f0="$f0" -v f1="$f1" -v am="$am" -v a0="$a0" -v a1="$a1" 'BEGIN {
      printf "| %s | %d (%d-%d) | %d (%d-%d) | %.1f |\n", n, fm, f0, f1, am, a0, a1, am / fm }'
    exit 0
  fi
  read -r bm b0 b1 <<<"$(stats "${befores[@]}")"
  same=$(cmp -s "$work/b.out" "$work/a.out" && echo same || echo DIFFERENT)
  awk -v n="$(basename "$photo")" -v fm="$fm" -v f0="$f0" -v f1="$f1" -v bm="$bm" -v b0="$b0" -v b1="$b1" \
      -v am="$am" -v a0="$a0" -v a1="$a1" -v same="$same" 'BEGIN {
    printf "| %s | %d (%d-%d) | %d (%d-%d) | %d (%d-%d) | %.2f | %.1f | %.1f | %s |\n", n, fm, f0, f1, bm, b0, b1, am, a0, a1,
           am / bm, bm / fm, am / fm, same }'
  exit 0
fi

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
