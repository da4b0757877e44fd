#!/usr/bin/env bash
# Benchmarks of docs/benchmarks.md "Sweeps and checkpoints", each against a baseline
# measured in the same run:
#  1. sweep overhead per variant (expansion, folder, job start) against bare `tomato run`s
#     of the same scene, for the local and GNU-parallel runners and expansion alone;
#  2. checkpoint size and write time of the pour scene at 1e5 particles against its frame
#     time (the report's "checkpoint" stage against its frames' wall_seconds).
# Usage: bench/sweeps_and_checkpoints.sh [path/to/tomato] [variants] [frames]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tomato="${1:-$root/build/src/app/tomato}"
n="${2:-16}"
frames="${3:-3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
scene="$root/tests/data/scenes/small_sheet.tomato"
now() { date +%s.%N; }

values=$(seq -s, 500 10 $((500 + 10 * (n - 1))))
t0=$(now)
for i in $(seq 1 "$n"); do "$tomato" run "$scene" --out "$work/bare_$i" --threads 1 --quiet; done
t1=$(now)
"$tomato" sweep "$scene" --set "cloth.sheet.stretch=$values" --out "$work/dry" \
  --runner slurm --dry-run --quiet
t2=$(now)
"$tomato" sweep "$scene" --set "cloth.sheet.stretch=$values" --out "$work/local" \
  --runner local --jobs 1 --threads 1 --checkpoint-every 0 --quiet
t3=$(now)
if command -v parallel >/dev/null; then
  "$tomato" sweep "$scene" --set "cloth.sheet.stretch=$values" --out "$work/parallel" \
    --runner parallel --jobs 1 --threads 1 --checkpoint-every 0 --quiet
fi
t4=$(now)
python3 - "$n" "$t0" "$t1" "$t2" "$t3" "$t4" <<'PY'
import sys
n = int(sys.argv[1]); t0, t1, t2, t3, t4 = map(float, sys.argv[2:])
bare = (t1 - t0) / n
rows = [("bare `tomato run` (baseline)", bare), ("expansion only (`--dry-run`)", (t2 - t1) / n),
        ("sweep, local runner", (t3 - t2) / n), ("sweep, parallel runner", (t4 - t3) / n)]
print(f"| per variant ({n} variants of small_sheet) | ms | ratio to bare run |")
print("|---|---|---|")
for name, t in rows:
    print(f"| {name} | {1e3 * t:.1f} | {t / bare:.2f} |")
PY

# 2. The pour scene (scenes/pour_on_handkerchief.tomato: the handkerchief, the floor, the
# contact stage) at 1e5 particles: its nozzle reaches that only after a long pour, so the
# water starts as a block of 47^3 = 103 823 particles (the nozzle's spacing and radius
# halved) 5 cm above the cloth, which it reaches in the third frame.
sed -e 's/^    nozzle at .*$/    block min -0.1175 1.05 -0.1175 max 0.1175 1.285 0.1175 spacing 0.005/' \
    -e 's/radius 0.02 /radius 0.01 /' -e 's/^  output { obj ply }$//' \
    "$root/scenes/pour_on_handkerchief.tomato" >"$work/pour1e5.tomato"
"$tomato" run "$work/pour1e5.tomato" --out "$work/pour" --frames "$frames" --checkpoint-every 1 \
  --threads "$(nproc)" --quiet
python3 - "$work/pour/report.json" "$work/pour/checkpoint.bin" "$frames" <<'PY'
import json, os, sys
r = json.load(open(sys.argv[1])); frames = int(sys.argv[3])
ck = next(s["seconds"] for s in r["stages"] if s["name"] == "checkpoint") / frames
frame = sum(f["wall_seconds"] for f in r["frames"]) / len(r["frames"])
size = os.path.getsize(sys.argv[2])
particles = r["frames"][-1]["fluids"][0]["particles"]
print(f"| pour, {particles} particles, {r['threads']} threads | value |")
print("|---|---|")
print(f"| checkpoint.bin size | {size / 2**20:.1f} MiB ({size / particles:.0f} bytes per particle) |")
print(f"| frame time (mean of {frames}, baseline) | {frame:.2f} s |")
print(f"| checkpoint write (encode + atomic write + fsync, mean of {frames}) | {1e3 * ck:.0f} ms |")
print(f"| write / frame time | {100 * ck / frame:.2f} % |")
print(f"| overhead at --checkpoint-every 10 | {100 * ck / (10 * frame):.3f} % of the run |")
PY
