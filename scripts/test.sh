#!/usr/bin/env bash
# One command on a fresh machine: install what is missing, check the formatting, build
# everything, run every test with ctest, then fuzz the scene parser for
# ${FUZZ_SECONDS:-30} s.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/install-deps.sh
scripts/check-format.sh
scripts/build.sh
(cd build && ctest --output-on-failure -j"${TOMATO_JOBS:-$(nproc)}" --timeout 900)
if [ -x scripts/fuzz.sh ] && [ "${FUZZ_SECONDS:-30}" != "0" ]; then
  scripts/fuzz.sh
fi
