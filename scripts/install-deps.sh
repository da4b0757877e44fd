#!/usr/bin/env bash
# Installs the Debian packages Tomato builds and tests with, only those missing.
# Idempotent and quiet when everything is already there.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  flex bison
  libeigen3-dev libsuitesparse-dev libopenblas-dev
  libassimp-dev libpng-dev
  libepoxy-dev libegl-dev libosmesa6-dev libgl-dev libegl-mesa0
  libcli11-dev nlohmann-json3-dev libnanoflann-dev
  libgtest-dev libgmock-dev libbenchmark-dev libomp-dev
  clang libclang-rt-14-dev clang-format
  libbullet-dev
  libgmp-dev  # the exact rational oracle of tests/test_contact_ccd.cpp
  python3 python3-matplotlib
  # Pixie (../shared/tools/pixie/build.sh), which renders the RIB files in the tests
  autoconf automake libtool libtiff-dev zlib1g-dev libjpeg-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "tomato: installing missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
