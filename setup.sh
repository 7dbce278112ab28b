#!/usr/bin/env bash
# Set-up for a fresh Debian 12 machine. Idempotent: installs only missing packages,
# rebuilds only what changed.
#   ./setup.sh        install, build (Release), compile the bundled sample photo into out/
#   ./setup.sh test   install, build, run every test through ctest
#   ./setup.sh build  install and build only
# SCARA_WERROR=ON turns warnings into errors (CI); SCARA_BUILD_DIR picks the build folder.
set -euo pipefail
cd "$(dirname "$0")"

packages=(
  cmake ninja-build g++ pkg-config
  libyaml-cpp-dev libeigen3-dev libssl-dev libboost-program-options-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopencv-dev libcgal-dev
  libjpeg62-turbo-dev libpng-dev libtiff-dev libwebp-dev
  chromium
)

install_packages() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "setup: installing ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build_dir="${SCARA_BUILD_DIR:-build}"

build() {
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSCARA_WERROR="${SCARA_WERROR:-OFF}"
  cmake --build "$build_dir" -j"$(nproc)"
}

# The bundled sample photo compiled into a program and its preview, in out/.
main_job() {
  mkdir -p out
  "$build_dir/bin/scara-cc" samples/photos/several-objects.jpg \
    --robot samples/robot/scara.yaml --calib samples/calib/reference-camera.yaml \
    -o out/several-objects.jprog --preview out/several-objects.svg --timings
  "$build_dir/bin/scara-prog" info out/several-objects.jprog
  echo "setup: wrote out/several-objects.jprog (the program) and out/several-objects.svg (its preview)"
}

case "${1:-run}" in
  run) install_packages; build; main_job ;;
  test) install_packages; build; ctest --test-dir "$build_dir" --output-on-failure --timeout 300 -j"$(nproc)" ;;
  build) install_packages; build ;;
  *) echo "usage: ./setup.sh [run|test|build]" >&2; exit 2 ;;
esac
