#!/usr/bin/env bash
# One command on a fresh machine: install what is missing, check the formatting, build
# everything (and Pixie into build/pixie when ../shared/tools/pixie is there), run every
# test with ctest, then fuzz the scene parser for ${FUZZ_SECONDS:-30} s.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/install-deps.sh
scripts/check-format.sh
scripts/build.sh
# Pixie renders the RIB files in the tests (test_io_rib); they skip, saying so, without it.
pixie="$root/../shared/tools/pixie/build.sh"
if [ -f "$pixie" ]; then
  JOBS="${TOMATO_JOBS:-$(nproc)}" bash "$pixie" "$root/build/pixie"
fi
(cd build && ctest --output-on-failure -j"${TOMATO_JOBS:-$(nproc)}" --timeout 900)
if [ -x scripts/fuzz.sh ] && [ "${FUZZ_SECONDS:-30}" != "0" ]; then
  scripts/fuzz.sh
fi
