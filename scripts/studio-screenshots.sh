#!/usr/bin/env bash
# Makes the pictures of docs/studio.md: tomato-studio --screenshot under Xvfb.
# Usage: scripts/studio-screenshots.sh [build dir, default build]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
studio="$build/ui/tomato-studio"
[ -x "$studio" ] || { echo "no $studio: build with Qt 6 installed (scripts/install-deps.sh)" >&2; exit 1; }
command -v xvfb-run >/dev/null || { echo "xvfb-run is missing (Debian: xvfb)" >&2; exit 1; }
mkdir -p "$root/docs/images"
xvfb-run -a -s "-screen 0 1280x1024x24" "$studio" "$root/scenes/handkerchief.tomato" \
  --screenshot "$root/docs/images/studio.png" --frames 20
