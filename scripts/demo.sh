#!/usr/bin/env bash
# One command on a fresh machine: install what is missing, build, and run the default
# scene (scenes/handkerchief.tomato) headless into out/: geometry, report.json and the
# frames drawn off-screen as PNG (docs/rendering.md; no display needed).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/install-deps.sh
scripts/build.sh --target tomato
scene="${1:-scenes/handkerchief.tomato}"
build/src/app/tomato run "$scene" --out out --png
echo "demo: frames and report.json are in $root/out"
echo "demo: rendered frames: $root/out/frame_0001.png ... (video: docs/rendering.md)"
