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
shot() {  # shot OUT SCENE FRAMES [studio options]
  local out="$1" scene="$2" frames="$3"
  shift 3
  QT_QPA_PLATFORM=xcb xvfb-run -a -s "-screen 0 1280x1024x24" "$studio" "$root/scenes/$scene" \
    --screenshot "$root/docs/images/$out" --frames "$frames" "$@"
}
shot studio.png handkerchief.tomato 20 --select cloth:0
shot studio-wireframe.png handkerchief.tomato 20 --view wireframe --select output:0
shot studio-surface.png dam_break.tomato 15 --view "fluid surface" --select obstacle:0
