#!/usr/bin/env bash
# Careless and hostile use of the compiler's tools: outputs never destroy anything, a failed
# write is exit 7, bad inputs are refused with their documented code (never 70).
# usage: hostile_inputs_test.sh BIN_DIR ROBOT_BIN_DIR SAMPLES_DIR
set -u
bin="$1"; robot_bin="$2"; samples="$3"
source "$(dirname "$0")/../../expect.sh"

robot="$samples/robot/scara.yaml"
calib="$samples/calib/reference-camera.yaml"
photo="$tmp/part.jpg"
cp "$samples/photos/part-with-hole.jpg" "$photo"
cc() { "$bin/scara-cc" "$@" --robot "$robot" --calib "$calib"; }

# ---- outputs ----
expect_code 0 "compile to /dev/null" cc "$photo" -o /dev/null
[ -c /dev/null ] || fail "/dev/null is no longer a character device"
cc "$photo" -o - >/dev/full 2>"$tmp/err"; [ $? -eq 7 ] || fail "scara-cc -o - > /dev/full is not exit 7"
expect_err "cannot write the standard output" "scara-cc > /dev/full"
mkfifo "$tmp/fifo"
cat "$tmp/fifo" >"$tmp/from-fifo" & reader=$!
expect_code 0 "compile into a FIFO" cc "$photo" -o "$tmp/fifo"
wait "$reader"
[ -p "$tmp/fifo" ] || fail "the FIFO was replaced"
head -1 "$tmp/from-fifo" | grep -q '^JPROG' || fail "the FIFO's reader got no program"
echo old >"$tmp/keep.jprog"; chmod 600 "$tmp/keep.jprog"
expect_code 0 "replace a 0600 file" cc "$photo" -o "$tmp/keep.jprog"
[ "$(stat -c %a "$tmp/keep.jprog")" = 600 ] || fail "mode 0600 became $(stat -c %a "$tmp/keep.jprog")"
ln -s keep.jprog "$tmp/link.jprog"
expect_code 0 "write through a symbolic link" cc "$photo" -o "$tmp/link.jprog"
[ -L "$tmp/link.jprog" ] || fail "the symbolic link was replaced by a file"
before=$(sha256sum <"$photo")
expect_code 2 "-o equal to the photo" cc "$photo" -o "$tmp/part.jpg"
expect_err "the output is also the input" "-o equal to the photo"
expect_code 2 "-o equal to the photo by another spelling" cc "$photo" -o "$tmp//./part.jpg"
[ "$(sha256sum <"$photo")" = "$before" ] || fail "the photo was changed"
cp "$robot" "$tmp/robot.yaml"
expect_code 2 "-o equal to the robot" "$bin/scara-cc" "$photo" --robot "$tmp/robot.yaml" --calib "$calib" -o "$tmp/robot.yaml"
cmp -s "$robot" "$tmp/robot.yaml" || fail "the robot file was changed"
expect_code 2 "--preview equal to -o" cc "$photo" -o "$tmp/a.svg" --preview "$tmp/a.svg"
expect_code 2 "--preview equal to the photo" cc "$photo" -o "$tmp/a.jprog" --preview "$photo"
expect_code 2 "-o ''" cc "$photo" -o ''
mkdir "$tmp/folder"
expect_code 7 "-o naming a folder" cc "$photo" -o "$tmp/folder"
[ -d "$tmp/folder" ] || fail "the folder was replaced"

"$bin/scara-cc" "$photo" --robot "$robot" --calib "$calib" -o "$tmp/p.jprog" 2>/dev/null
cp "$tmp/p.jprog" "$tmp/p-copy.jprog"
expect_code 2 "scara-prog csv -o its input" "$bin/scara-prog" csv "$tmp/p.jprog" -o "$tmp/p.jprog"
cmp -s "$tmp/p.jprog" "$tmp/p-copy.jprog" || fail "scara-prog csv overwrote its input"
"$bin/scara-prog" csv "$tmp/p.jprog" >/dev/full 2>"$tmp/err"; [ $? -eq 7 ] || fail "scara-prog csv > /dev/full is not exit 7"
"$bin/scara-prog" info "$tmp/p.jprog" >/dev/full 2>"$tmp/err"; [ $? -eq 7 ] || fail "scara-prog info > /dev/full is not exit 7"
expect_code 2 "scara-prog plot -o x.png" "$bin/scara-prog" plot "$tmp/p.jprog" -o "$tmp/x.png"
[ -e "$tmp/x.png" ] && fail "plot wrote x.png"
expect_code 2 "scara-prog csv -o ''" "$bin/scara-prog" csv "$tmp/p.jprog" -o ''
"$robot_bin/scara-robot" info "$robot" >/dev/full 2>/dev/null; [ $? -eq 7 ] || fail "scara-robot info > /dev/full is not exit 7"
cp "$samples/calib/paper-points.csv" "$tmp/points.csv"
expect_code 2 "scara-calib -o its points" "$bin/scara-calib" --points "$tmp/points.csv" -o "$tmp/points.csv"
cmp -s "$samples/calib/paper-points.csv" "$tmp/points.csv" || fail "scara-calib overwrote its points"
"$bin/scara-calib" --points "$tmp/points.csv" -o "$tmp/c.yaml" >/dev/full 2>/dev/null
[ $? -eq 7 ] || fail "scara-calib's report on /dev/full is not exit 7"

# ---- photos ----
: >"$tmp/empty.jpg"
expect_code 3 "an empty photo" cc "$tmp/empty.jpg" -o "$tmp/x.jprog"
expect_code 3 "a folder as photo" cc "$tmp/folder" -o "$tmp/x.jprog"
expect_code 3 "/dev/null as photo" cc /dev/null -o "$tmp/x.jprog"
several="$samples/photos/several-objects.jpg"
size=$(stat -c %s "$several")
for percent in 10 50 80 90 99; do
  head -c $((size * percent / 100)) "$several" >"$tmp/cut.jpg"
  expect_code 3 "the photo cut at $percent %" cc "$tmp/cut.jpg" -o "$tmp/x.jprog"
  expect_err "truncated or corrupt image" "the photo cut at $percent %"
done
# Damaged mid-file with the end-of-image marker kept (no 0xFF among the bytes, so no marker
# appears): libjpeg's warning refuses it (a viewer would show the rows it cannot decode as
# grey, and the compiler would trace them).
python3 - "$several" "$tmp" <<'PY'
import random, sys
data = open(sys.argv[1], 'rb').read()
start = data.index(b'\xff\xda') + 2
start += (data[start] << 8) | data[start + 1]
end = data.rindex(b'\xff\xd9')
for seed in range(1, 6):
    rng = random.Random(seed)
    b = bytearray(data)
    at = start + (end - start) * (2 + seed) // 10
    b[at:at + 48] = bytes(rng.randrange(255) for _ in range(48))
    open(f'{sys.argv[2]}/mid{seed}.jpg', 'wb').write(bytes(b))
PY
for seed in 1 2 3 4 5; do
  expect_code 3 "a JPEG damaged mid-file (seed $seed)" cc "$tmp/mid$seed.jpg" -o "$tmp/x.jprog"
  expect_err "truncated or corrupt image (libjpeg: \"Corrupt JPEG data" "a JPEG damaged mid-file (seed $seed)"
done
head -c $((size / 2)) "$several" >"$tmp/cut-marked.jpg"; printf '\377\331' >>"$tmp/cut-marked.jpg"
expect_code 3 "a JPEG cut at 50 % with an end marker appended" cc "$tmp/cut-marked.jpg" -o "$tmp/x.jprog"
expect_err "truncated or corrupt image (libjpeg: " "a JPEG cut at 50 % with an end marker appended"
# Transparency: what lies under a transparent pixel is not what the camera saw.
python3 - "$tmp" <<'PY'
import struct, sys, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
def png(path, alpha):
    rows = b''.join(b'\0' + b''.join(bytes([200, 120, 40, alpha(x, y)]) for x in range(80)) for y in range(60))
    ihdr = struct.pack('>IIBBBBB', 80, 60, 8, 6, 0, 0, 0)
    open(path, 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) + chunk(b'IDAT', zlib.compress(rows)) + chunk(b'IEND', b''))
png(sys.argv[1] + '/clear.png', lambda x, y: 0)
png(sys.argv[1] + '/one-clear.png', lambda x, y: 128 if (x, y) == (5, 7) else 255)
png(sys.argv[1] + '/opaque-alpha.png', lambda x, y: 255)
PY
expect_code 3 "a fully transparent PNG" cc "$tmp/clear.png" -o "$tmp/x.jprog"
expect_err "the photo has transparency (every one of its 4800 pixels not opaque)" "a fully transparent PNG"
expect_code 3 "a PNG with one pixel half transparent" cc "$tmp/one-clear.png" -o "$tmp/x.jprog"
expect_err "transparency (1 of its 4800 pixels not opaque)" "a PNG with one pixel half transparent"
"$bin/scara-cc" "$tmp/opaque-alpha.png" --robot "$robot" --calib "$calib" -o "$tmp/x.jprog" >"$tmp/out" 2>"$tmp/err"
grep -q "transparency" "$tmp/err" && fail "an alpha channel opaque everywhere was refused as transparent"
python3 - "$tmp/huge.png" <<'PY'
import struct, sys, zlib
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', 100000, 100000, 8, 0, 0, 0, 0)) + chunk(b'IEND', b''))
PY
expect_code 3 "a photo of 10^10 pixels" cc "$tmp/huge.png" -o "$tmp/x.jprog"
expect_err "over the limit" "a photo of 10^10 pixels"

# The same photo tagged EXIF Orientation = 6 (rotate for display): the sensor's pixels are compiled.
python3 - "$photo" "$tmp/rotated.jpg" <<'PY'
import struct, sys
b = open(sys.argv[1], 'rb').read()
tiff = b'MM' + struct.pack('>HI', 42, 8) + struct.pack('>H', 1) + struct.pack('>HHIHH', 0x0112, 3, 1, 6, 0) + struct.pack('>I', 0)
app1 = b'Exif\0\0' + tiff
open(sys.argv[2], 'wb').write(b[:2] + b'\xff\xe1' + struct.pack('>H', len(app1) + 2) + app1 + b[2:])
PY
expect_code 0 "an EXIF-rotated photo" cc "$tmp/rotated.jpg" -o "$tmp/rotated.jprog"
expect_err "EXIF orientation 6 ignored" "an EXIF-rotated photo"
"$bin/scara-prog" diff "$tmp/p.jprog" "$tmp/rotated.jprog" --robot "$robot" >"$tmp/out" 2>&1
grep -q "max tool deviation: 0.0000 mm" "$tmp/out" || fail "the EXIF-rotated photo compiled differently: $(grep deviation "$tmp/out")"

# ---- notes ----
expect_code 2 "--note with a tab" cc "$photo" -o "$tmp/x.jprog" --note "$(printf 'a\tb')"
expect_code 2 "--note with invalid UTF-8" cc "$photo" -o "$tmp/x.jprog" --note "$(printf 'a\377b')"
expect_code 2 "--note over 4096 bytes" cc "$photo" -o "$tmp/x.jprog" --note "$(head -c 5000 /dev/zero | tr '\0' a)"

# ---- calibrations ----
sed 's/^  - \[1.2437068147451946e-06,/  - [1e308,/' "$calib" >"$tmp/c308.yaml"
grep -q 1e308 "$tmp/c308.yaml" || fail "test setup: no 1e308 in the calibration"
expect_code 3 "a calibration entry of 1e308" "$bin/scara-cc" "$photo" --robot "$robot" --calib "$tmp/c308.yaml" -o "$tmp/x.jprog"
expect_err "not finite or beyond" "a calibration entry of 1e308"
sed 's/^  - \[1.2437068147451946e-06,/  - [1e100,/' "$calib" >"$tmp/c100.yaml"
expect_code 3 "a calibration entry of 1e100" "$bin/scara-cc" "$photo" --robot "$robot" --calib "$tmp/c100.yaml" -o "$tmp/x.jprog"
rm -f "$tmp/c.yaml"
printf 'px,py,x_mm,y_mm\n1,2,1e300,4\n5,6,7,8\n9,1,3,4\n' >"$tmp/absurd.csv"
expect_code 3 "scara-calib points near 1e300" "$bin/scara-calib" --points "$tmp/absurd.csv" -o "$tmp/c.yaml"
[ -e "$tmp/c.yaml" ] && fail "scara-calib wrote a calibration from absurd points"
awk 'BEGIN { print "px,py,x_mm,y_mm"; for (i = 0; i < 1001; ++i) print i, ",", (i * 7) % 1001, ",", i, ",", (i * 7) % 1001 }' >"$tmp/many.csv"
expect_code 3 "scara-calib with 1001 points" "$bin/scara-calib" --points "$tmp/many.csv" -o "$tmp/c.yaml"
expect_code 2 "chessboard --pattern 99999x99999" "$bin/scara-calib" --chessboard "$tmp/*.jpg" --pattern 99999x99999 --square-mm 10 -o "$tmp/cam.yaml"

# ---- another robot, binary config ----
sed 's/^name: reference-scara/name: other-arm/' "$robot" >"$tmp/other.yaml"
expect_code 0 "plot with another robot" "$bin/scara-prog" plot "$tmp/p.jprog" -o "$tmp/p.svg" --robot "$tmp/other.yaml"
expect_err "warning: .* was made for robot 'reference-scara'" "plot with another robot"
expect_code 0 "diff with another robot" "$bin/scara-prog" diff "$tmp/p.jprog" "$tmp/p-copy.jprog" --robot "$tmp/other.yaml"
expect_err "warning:" "diff with another robot"
printf 'feed = 20\n\033[2J\001\002binary\n' >"$tmp/binary.cfg"
expect_code 3 "a binary --config" cc "$photo" -o "$tmp/x.jprog" --config "$tmp/binary.cfg"
expect_err ":2: a control byte" "a binary --config"
grep -q "$(printf '\033')" "$tmp/err" && fail "a binary --config echoed an escape byte"
expect_code 3 "a folder as --config" cc "$photo" -o "$tmp/x.jprog" --config "$tmp/folder"

# ---- endless inputs are refused, not read forever ----
expect_code 3 "--robot /dev/zero" "$bin/scara-cc" "$photo" --robot /dev/zero --calib "$calib" -o "$tmp/x.jprog"
expect_code 3 "--calib /dev/zero" "$bin/scara-cc" "$photo" --robot "$robot" --calib /dev/zero -o "$tmp/x.jprog"
expect_code 3 "--config /dev/zero" cc "$photo" -o "$tmp/x.jprog" --config /dev/zero
expect_code 3 "scara-prog info /dev/zero" "$bin/scara-prog" info /dev/zero
expect_code 3 "scara-calib --points /dev/zero" "$bin/scara-calib" --points /dev/zero -o "$tmp/c.yaml"
expect_code 3 "scara-robot info /dev/zero" "$robot_bin/scara-robot" info /dev/zero

# A stray ',' made yaml-cpp's LoadAll produce empty documents until memory ran out. Under
# AddressSanitizer (SCARA_SANITIZE) an address-space limit stops the sanitizer itself, so the
# limit is left out there.
limit_memory() { [ "${SCARA_SANITIZED:-0}" = 1 ] || ulimit -v "$1"; }
printf ',\n' >"$tmp/comma.yaml"
( limit_memory 2000000; "$robot_bin/scara-robot" info "$tmp/comma.yaml" ) >"$tmp/out" 2>"$tmp/err"
[ $? -eq 3 ] || fail "a robot file of one ',': not exit 3"
expect_err "second YAML document" "a robot file of one ','"
( limit_memory 2000000; "$bin/scara-cc" "$photo" --robot "$robot" --calib "$tmp/comma.yaml" -o "$tmp/x.jprog" ) >"$tmp/out" 2>"$tmp/err"
[ $? -eq 3 ] || fail "a calibration file of one ',': not exit 3"
expect_err "second YAML document" "a calibration file of one ','"

# ---- file-size limit, empty and conflicting options, ranges before any input ----
( ulimit -f 1; cc "$several" -o "$tmp/fsize.jprog" ) >"$tmp/out" 2>"$tmp/err"
code=$?
[ "$code" -eq 7 ] || fail "scara-cc past ulimit -f: exit $code, expected 7 (SIGXFSZ ignored)"
expect_err "File too large" "scara-cc past ulimit -f"
( ulimit -f 1; "$bin/scara-prog" csv "$tmp/p.jprog" -o "$tmp/fsize.csv" ) >"$tmp/out" 2>"$tmp/err"
code=$?
[ "$code" -eq 7 ] || fail "scara-prog csv past ulimit -f: exit $code, expected 7"
ls -A "$tmp" | grep -q '\.tmp-' && fail "a temporary file was left behind past ulimit -f: $(ls -A "$tmp" | grep '\.tmp-')"
expect_code 7 "-o failing with --preview" cc "$photo" -o "$tmp/folder" --preview "$tmp/pv.svg"
[ -e "$tmp/pv.svg" ] && fail "--preview was written although -o failed"
expect_code 2 "--jobs -1" cc "$photo" -o "$tmp/x.jprog" --jobs -1
printf 'feed =\n' >"$tmp/empty-value.cfg"
expect_code 2 "a config line with an empty value" cc "$photo" -o "$tmp/x.jprog" --config "$tmp/empty-value.cfg"
expect_err "feed has an empty value" "a config line with an empty value"
expect_code 2 "--threshold with --vision threshold=" cc "$photo" -o "$tmp/x.jprog" --threshold otsu --vision threshold=auto
expect_err "both given" "--threshold with --vision threshold="
expect_code 2 "--outline with --vision outline=" cc "$photo" -o "$tmp/x.jprog" --outline subpixel --vision outline=harris
expect_code 2 "--vision threshold= twice" cc "$photo" -o "$tmp/x.jprog" --vision threshold=otsu --vision threshold=auto
expect_code 2 "scara-calib -o ''" "$bin/scara-calib" --points "$tmp/points.csv" -o ''
expect_code 2 "scara-calib marks --mark-mm 0.1" "$bin/scara-calib" marks --robot "$robot" --mark-mm 0.1 -o "$tmp/m.jprog"
expect_err "mark" "scara-calib marks --mark-mm 0.1"
printf 'px,py,x_mm,y_mm\n100,200,0,0\n300,210,10,5\n120,400,20,10\n310,420,30,15\n' >"$tmp/line.csv"
printf 'px,py,x_mm,y_mm\n100,200,5,5\n300,210,5,5\n120,400,5,5\n310,420,5,5\n' >"$tmp/same.csv"
for model in paper affine homography; do
  expect_code 3 "scara-calib --points all at one robot point ($model)" "$bin/scara-calib" --points "$tmp/same.csv" --model $model -o "$tmp/c.yaml"
done
expect_code 3 "scara-calib --points on one robot line (affine)" "$bin/scara-calib" --points "$tmp/line.csv" --model affine -o "$tmp/c.yaml"
expect_err "singular" "scara-calib --points on one robot line (affine)"
expect_code 3 "scara-calib --points on one robot line (homography)" "$bin/scara-calib" --points "$tmp/line.csv" --model homography -o "$tmp/c.yaml"
for opt in "--stroke-max-width-px 0" "--stroke-max-width-px 100000" "--stroke-min-contrast -5"; do
  # shellcheck disable=SC2086
  expect_code 2 "scara-verify $opt (before the photo is read)" "$bin/scara-verify" "$tmp/p.jprog" --robot "$robot" --calib "$calib" --photo "$tmp/no-such.jpg" $opt
done
expect_code 2 "scara-verify --csv ''" "$bin/scara-verify" "$tmp/p.jprog" --robot "$robot" --log "$tmp/none.csv" --csv ''
sed 's/l2_mm: 130/l2_mm: 1e300/' "$robot" >"$tmp/absurd-robot.yaml"
expect_code 3 "a robot with l2_mm 1e300" "$robot_bin/scara-robot" info "$tmp/absurd-robot.yaml"
expect_err "links.l2_mm" "a robot with l2_mm 1e300"

# Program_options loops forever on its own %placeholders% inside a reported value.
expect_code 2 "scara-cc --%canonical_option%" timeout 20 "$bin/scara-cc" --%canonical_option%
expect_code 2 "scara-cc --jobs=%value%" timeout 20 "$bin/scara-cc" "$photo" --jobs=%value%
expect_code 2 "scara-prog info --%option%" timeout 20 "$bin/scara-prog" info --%option%
expect_code 2 "scara-calib --%prefix%" timeout 20 "$bin/scara-calib" --%prefix%
expect_code 2 "scara-calib marks --%canonical_option%" timeout 20 "$bin/scara-calib" marks --%canonical_option%
expect_code 2 "scara-calib target --%canonical_option%" timeout 20 "$bin/scara-calib" target --%canonical_option%
expect_code 2 "scara-verify --%canonical_option%" timeout 20 "$bin/scara-verify" --%canonical_option%
cp "$samples/golden/part-with-hole.jprog" "$tmp/verify.jprog"
expect_code 2 "scara-verify --csv over its program" timeout 20 "$bin/scara-verify" "$tmp/verify.jprog" --robot "$robot" --log "$tmp/none.csv" --csv "$tmp/verify.jprog"
cmp -s "$samples/golden/part-with-hole.jprog" "$tmp/verify.jprog" || fail "scara-verify --csv over its program changed it"
expect_code 2 "scara-robot info --%canonical_option%" timeout 20 "$robot_bin/scara-robot" info --%canonical_option%
printf 'x %%invalid_line%%\n' >"$tmp/placeholder.cfg"
expect_code 3 "a config line holding %invalid_line%" timeout 20 "$bin/scara-cc" "$photo" --robot "$robot" --calib "$calib" -o "$tmp/x.jprog" --config "$tmp/placeholder.cfg"
expect_code 0 "a note with a plain percent" cc "$photo" -o "$tmp/x.jprog" --note "50% of the outline"

# ---- planning options and resources ----
expect_code 2 "--feed 0.001 (71 million samples)" cc "$several" -o "$tmp/x.jprog" --feed 0.001
expect_err "samples; the limit is" "--feed 0.001"
expect_code 2 "--feed 1e-300" cc "$several" -o "$tmp/x.jprog" --feed 1e-300
expect_code 2 "--tol 1e-12" cc "$several" -o "$tmp/x.jprog" --tol 1e-12
expect_code 2 "--scale 1e-300" cc "$several" -o "$tmp/x.jprog" --scale 1e-300
if [ "${SCARA_SANITIZED:-0}" != 1 ]; then  # needs the address-space limit
  ( ulimit -v 400000; cc "$several" -o "$tmp/x.jprog" --feed 0.04 ) >"$tmp/out" 2>"$tmp/err"
  code=$?
  [ "$code" -eq 3 ] || fail "out of memory: exit $code, expected 3 ($(tail -c 300 "$tmp/err"))"
  expect_err "out of memory" "out of memory"
fi

finish "hostile-input checks: $failures failed"
