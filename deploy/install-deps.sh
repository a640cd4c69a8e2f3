#!/usr/bin/env bash
# Installs every Debian package Mimic needs to build, test, benchmark and run
# its demo. Idempotent: packages already present are not touched, and apt's
# index is refreshed only when something is missing.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libopencv-dev opencv-data
  libeigen3-dev libboost-dev
  protobuf-compiler libprotobuf-dev
  libglfw3-dev libepoxy-dev libgl-dev libgl1-mesa-dri
  libsodium-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth
  ffmpeg
  help2man man-db
  clang libclang-rt-14-dev
  iproute2 python3
  libpng-dev
  libdlib-dev libdlib-data nlohmann-json3-dev
  facedetect
  fonts-dejavu-core libfreetype-dev xdotool
  liblo-dev liblo-tools
  janus chromium chromium-driver python3-selenium python3-pil
  libcodec2-dev libopus-dev portaudio19-dev espeak-ng python3-numpy
)

missing=()
# Node.js may come from elsewhere with its own npm; only ask Debian for npm
# when no npm is on the PATH (Debian's npm conflicts with such a nodejs).
if ! command -v npm >/dev/null 2>&1; then
  PACKAGES+=(nodejs npm)
fi
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
