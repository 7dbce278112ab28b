#!/usr/bin/env bash
# End-to-end path error on the synthetic sample photos: scara-cc compiles each photo, then the
# forward kinematics of the program's pen-down goal ticks is measured against the photo's true
# outline (samples/photos/*.truth.csv). Prints figures; asserts nothing.
#   tests/compiler/planning/bench_end_to_end_path_error.sh BUILD_DIR [scara-cc options...]
set -euo pipefail
build=${1:?usage: bench_end_to_end_path_error.sh BUILD_DIR [scara-cc options...]}
shift
root=$(cd "$(dirname "$0")/../../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for photo in part-with-hole several-objects; do
  echo "== $photo $*"
  "$build/bin/scara-cc" "$root/samples/photos/$photo.jpg" -o "$work/$photo.jprog" \
    --robot "$root/samples/robot/scara.yaml" --calib "$root/samples/calib/reference-camera.yaml" "$@"
  "$build/tests/compiler/planning/planning_program_path_error" "$root/samples/robot/scara.yaml" \
    "$work/$photo.jprog" "$root/samples/photos/$photo.truth.csv"
done
