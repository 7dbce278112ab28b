#!/usr/bin/env bash
# Property: no bad option value and no bad input file makes a tool exit 70 (a bug) or die by a
# signal. Inputs are the samples damaged in fixed ways (empty, cut, bytes flipped with a fixed
# seed, random bytes, a folder, /dev/null); options get values out of every range, empty values
# and settings given twice; the tools run under memory limits and get stop signals mid-run.
# usage: no_internal_error_test.sh BIN_DIR ROBOT_BIN_DIR SAMPLES_DIR
set -u
bin="$1"; robot_bin="$2"; samples="$3"
source "$(dirname "$0")/../../expect.sh"
runs=0
run() {  # description command...
  local what="$1"; shift
  runs=$((runs + 1))
  timeout 120 "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
  local code=$?
  if [ "$code" -eq 70 ] || [ "$code" -ge 124 ]; then fail "$what: exit $code ($(head -c 300 "$tmp/err"))"; fi
}

robot="$samples/robot/scara.yaml"
calib="$samples/calib/reference-camera.yaml"
camera="$samples/calib/opencv-left-camera.yaml"
photo="$samples/photos/part-with-hole.jpg"
program="$samples/golden/part-with-hole.jprog"
points="$samples/calib/paper-points.csv"

# Damaged copies of every kind of input file.
mkdir "$tmp/damaged" "$tmp/folder"
python3 - "$tmp/damaged" "$robot" "$calib" "$camera" "$photo" "$program" "$points" <<'PY'
import os, random, sys
out = sys.argv[1]
rng = random.Random(20261216)
mid_rng = random.Random(20261225)  # its own, so the other variants stay as they were
for path in sys.argv[2:]:
    data = open(path, 'rb').read()
    base = os.path.basename(path)
    variants = {'empty': b'', 'random': bytes(rng.randrange(256) for _ in range(4096))}
    for percent in (1, 10, 50, 90, 99):
        variants[f'cut{percent}'] = data[:len(data) * percent // 100]
    for k in range(12):
        b = bytearray(data)
        for _ in range(1 + k):
            b[rng.randrange(len(b))] = rng.randrange(256)
        variants[f'flip{k}'] = bytes(b)
    if base.endswith('.jpg'):  # mid-file damage, the end-of-image marker kept (no 0xFF written)
        start = data.index(b'\xff\xda') + 2
        start += (data[start] << 8) | data[start + 1]
        end = data.rindex(b'\xff\xd9')
        for k in range(6):
            b = bytearray(data)
            at = start + (end - start) * (2 + k) // 10
            b[at:at + 32] = bytes(mid_rng.randrange(255) for _ in range(32))
            variants[f'mid{k}'] = bytes(b)
    for name, bytes_ in variants.items():
        open(os.path.join(out, f'{name}.{base}'), 'wb').write(bytes_)
PY
damaged() { for f in "$tmp"/damaged/*."$(basename "$1")"; do echo "$f"; done; echo "$tmp/folder"; echo /dev/null; }

for f in $(damaged "$photo"); do run "photo $f" "$bin/scara-cc" "$f" --robot "$robot" --calib "$calib" -o "$tmp/x.jprog"; done
# A photo damaged mid-file is refused as bad input, never compiled.
for f in "$tmp"/damaged/mid*."$(basename "$photo")"; do
  run "photo $f" "$bin/scara-cc" "$f" --robot "$robot" --calib "$calib" -o "$tmp/x.jprog"
  grep -q "truncated or corrupt image" "$tmp/err" || fail "photo $f: not refused as damaged ($(head -c 300 "$tmp/err"))"
done
for f in $(damaged "$robot"); do run "robot $f" "$bin/scara-cc" "$photo" --robot "$f" --calib "$calib" -o "$tmp/x.jprog"; done
for f in $(damaged "$robot"); do run "scara-robot info $f" "$robot_bin/scara-robot" info "$f"; done
for f in $(damaged "$calib"); do run "calibration $f" "$bin/scara-cc" "$photo" --robot "$robot" --calib "$f" -o "$tmp/x.jprog"; done
for f in $(damaged "$camera"); do run "camera $f" "$bin/scara-calib" --points "$points" --camera "$f" -o "$tmp/c.yaml"; done
for f in $(damaged "$calib"); do run "marks --cover $f" "$bin/scara-calib" marks --robot "$robot" --cover "$f" -o "$tmp/m.jprog"; done
for f in $(damaged "$points"); do run "points $f" "$bin/scara-calib" --points "$f" -o "$tmp/c.yaml"; done
for f in $(damaged "$program"); do
  for command in info csv; do run "scara-prog $command $f" "$bin/scara-prog" "$command" "$f"; done
  run "scara-prog check $f" "$bin/scara-prog" check "$f" --robot "$robot"
  run "scara-prog diff $f" "$bin/scara-prog" diff "$program" "$f"
done
for f in $(damaged "$robot"); do run "config $f" "$bin/scara-cc" "$photo" --robot "$robot" --calib "$calib" -o "$tmp/x.jprog" --config "$f"; done

# Option values out of every range.
long=$(head -c 5000 /dev/zero | tr '\0' 9)
bad_values=("" "-1" "0" "1e308" "-1e308" "1e-300" "nan" "inf" "abc" "1,2,3,4" "$long" "$(printf '\001\033')")
for option in feed tol period-ms phi phi-tol elbow place scale tool-radius draw-z travel-z corners order threshold emit jobs; do
  for value in "${bad_values[@]}"; do
    run "--$option '${value:0:20}'" "$bin/scara-cc" "$photo" --robot "$robot" --calib "$calib" -o "$tmp/x.jprog" "--$option=$value"
  done
done
for key in threshold hue grey_level adaptive_block_px open_px min_area_mm2 border outline harris_quality simplify_tolerance_mm; do
  for value in "${bad_values[@]}"; do
    run "--vision $key='${value:0:20}'" "$bin/scara-cc" "$photo" --robot "$robot" --calib "$calib" -o "$tmp/x.jprog" --vision "$key=$value"
  done
done
for value in "${bad_values[@]}"; do
  run "scara-calib --model '${value:0:20}'" "$bin/scara-calib" --points "$points" --model "$value" -o "$tmp/c.yaml"
  run "scara-calib --pattern '${value:0:20}'" "$bin/scara-calib" --chessboard "$tmp/none*.jpg" --pattern "$value" --square-mm 10 -o "$tmp/c.yaml"
  run "scara-calib --square-mm '${value:0:20}'" "$bin/scara-calib" --chessboard "$tmp/none*.jpg" --square-mm "$value" -o "$tmp/c.yaml"
  for option in tol tol-deg tol-s; do run "scara-prog diff --$option '${value:0:20}'" "$bin/scara-prog" diff "$program" "$program" "--$option=$value"; done
  run "scara-robot fk '${value:0:20}'" "$robot_bin/scara-robot" fk "$robot" "$value" 0 0 0
  run "scara-robot ik '${value:0:20}'" "$robot_bin/scara-robot" ik "$robot" "$value" 100 5 0
done

# An empty value is a usage error (2) for every option, never "not given".
for option in output robot calib camera config emit preview note jobs feed tol threshold outline vision; do
  runs=$((runs + 1))
  "$bin/scara-cc" "$photo" --robot "$robot" --calib "$calib" -o "$tmp/x.jprog" "--$option=" >"$tmp/out" 2>"$tmp/err"
  code=$?
  [ "$code" -eq 2 ] || fail "scara-cc --$option='': exit $code, expected 2"
done
# A setting given twice, directly or through --vision, is a usage error (2): never one silently winning.
for pair in "--feed=10 --feed=20" "--threshold=otsu --vision=threshold=auto" "--outline=subpixel --vision=outline=harris" \
            "--vision=open_px=1 --vision=open_px=2"; do
  runs=$((runs + 1))
  # shellcheck disable=SC2086
  "$bin/scara-cc" "$photo" --robot "$robot" --calib "$calib" -o "$tmp/x.jprog" $pair >"$tmp/out" 2>"$tmp/err"
  code=$?
  [ "$code" -eq 2 ] || fail "scara-cc $pair: exit $code, expected 2"
done

# Memory limits: out of memory is 3 with a message (or the run fits), never 70 or a signal.
if [ "${SCARA_SANITIZED:-0}" != 1 ]; then  # an address-space limit stops the sanitizer itself
  several="$samples/photos/several-objects.jpg"
  # Below some limit the tools cannot even load their libraries (the loader's 127, or a
  # std::bad_alloc in a library's static initialisation before main): the limits start there.
  floor=100000
  while [ "$floor" -lt 1000000 ] && ! ( ulimit -v "$floor"; "$bin/scara-cc" --help && "$bin/scara-prog" --help ) >/dev/null 2>&1; do
    floor=$((floor + 5000))
  done
  for kib in $floor $((floor + 5000)) $((floor + 10000)) $((floor + 20000)) $((floor + 40000)) $((floor + 80000)); do
    run "scara-cc under ulimit -v $kib" bash -c 'ulimit -v "$1"; shift; exec "$@"' _ "$kib" \
      "$bin/scara-cc" "$several" --robot "$robot" --calib "$calib" -o "$tmp/x.jprog"
    run "scara-cc batch under ulimit -v $kib" bash -c 'ulimit -v "$1"; shift; exec "$@"' _ "$kib" \
      "$bin/scara-cc" "$several" "$photo" --robot "$robot" --calib "$calib" -O "$tmp/folder" --jobs 2
    run "scara-prog report under ulimit -v $kib" bash -c 'ulimit -v "$1"; shift; exec "$@"' _ "$kib" \
      "$bin/scara-prog" report "$program" -o "$tmp/r.html" --robot "$robot"
  done
fi

# A stop signal at any moment of a compile leaves no temporary file beside the output.
mkdir "$tmp/signalled"
for delay in 0.05 0.1 0.2 0.3 0.5 0.8; do
  for signal in TERM INT HUP; do
    runs=$((runs + 1))
    "$bin/scara-cc" "$samples/photos/several-objects.jpg" --robot "$robot" --calib "$calib" -o "$tmp/signalled/x.jprog" \
      --preview "$tmp/signalled/x.png" >/dev/null 2>&1 &
    pid=$!
    sleep "$delay"
    kill -"$signal" "$pid" 2>/dev/null
    wait "$pid"
    leftover=$(ls -A "$tmp/signalled" | grep '\.tmp-')
    [ -z "$leftover" ] || fail "SIG$signal after $delay s left $leftover"
    rm -f "$tmp/signalled"/.*.tmp-* "$tmp/signalled"/x.*
  done
done

finish "$runs runs, $failures failures"
