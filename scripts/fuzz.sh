#!/usr/bin/env bash
# Fuzzes the scene parser with libFuzzer (clang, -fsanitize=fuzzer,address,undefined) for
# ${FUZZ_SECONDS:-30} s, seeded with every scene under scenes/ and tests/data/scenes/
# (the samples and the broken ones in scenes/errors/). Exits non-zero on any crash, hang
# (-timeout), memory blow-up (-rss_limit_mb) or sanitizer report; the offending input
# is left in build-fuzz/ as crash-*, timeout-*, oom-* or leak-*.
# Needs clang and libclang-rt-14-dev (scripts/install-deps.sh installs them).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
seconds="${FUZZ_SECONDS:-30}"
jobs="${TOMATO_JOBS:-$(nproc)}"

# A separate build tree: everything the fuzz target compiles must be built by clang
# with the sanitizers.
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DTOMATO_FUZZ=ON -DTOMATO_BUILD_BENCH=OFF -DTOMATO_BUILD_STUDIO=OFF >/dev/null
fi
cmake --build "$build" --target fuzz_scene_parser -j"$jobs" >/dev/null

corpus="$build/corpus"
mkdir -p "$corpus"
find "$root/scenes" "$root/tests/data/scenes" -name '*.tomato' -type f -print0 2>/dev/null |
  while IFS= read -r -d '' f; do cp "$f" "$corpus/seed_$(echo "$f" | md5sum | cut -c1-12).tomato"; done

cd "$build"
echo "fuzz: scene parser for ${seconds} s, corpus $(ls "$corpus" | wc -l) files"
./tests/fuzz/fuzz_scene_parser "$corpus" \
  -dict="$root/tests/fuzz/scene.dict" \
  -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=8192 \
  -print_final_stats=1 2>&1 | tail -n 25
status=${PIPESTATUS[0]}
if [ "$status" -ne 0 ]; then
  echo "fuzz: FAILED (status $status); reproducer(s) in $build" >&2
  exit 1
fi
echo "fuzz: no crash, hang or sanitizer report"
