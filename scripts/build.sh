#!/usr/bin/env bash
# Configures and builds the Release tree in build/ (shared by demo.sh and test.sh).
# Usage: scripts/build.sh [cmake --build arguments, e.g. --target tomato]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
jobs="${TOMATO_JOBS:-$(nproc)}"
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >.cmake-configure.log 2>&1 || {
    cat .cmake-configure.log; exit 1; }
  rm -f .cmake-configure.log
fi
# Progress lines are dropped so warnings and errors stand out; pipefail keeps the status.
cmake --build build -j"$jobs" "$@" 2>&1 |
  { grep -vE '^\[ *[0-9]+%\]|^-- |Consolidate compiler generated dependencies' || true; }
