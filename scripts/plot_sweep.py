#!/usr/bin/env python3
"""Draws one column of a sweep's results.json against another (tomato sweep collect --plot X Y).

Usage: plot_sweep.py results.json X Y out.png
X and Y are parameter paths (cloth.hanky.stretch) or result columns (wall_seconds, steps,
final_energy, max_error_estimate, leaks). Rows without both values are left out.
Exit status 2 when a column does not exist.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLUMNS = ("wall_seconds", "steps", "final_energy", "max_error_estimate", "leaks")


def value(row, column):
    if column in row.get("parameters", {}):
        try:
            return float(row["parameters"][column])
        except ValueError:
            return None
    v = row.get(column)
    return float(v) if isinstance(v, (int, float)) else None


def main():
    path, x, y, out = sys.argv[1:5]
    with open(path) as f:
        results = json.load(f)
    known = set(results.get("parameters", [])) | set(COLUMNS)
    for c in (x, y):
        if c not in known:
            print(f"plot_sweep: no column '{c}' (columns: {', '.join(sorted(known))})", file=sys.stderr)
            return 2
    points = sorted(
        (value(r, x), value(r, y)) for r in results["rows"] if r.get("status") == "ok"
    )
    points = [(a, b) for a, b in points if a is not None and b is not None]
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    ax.plot([p[0] for p in points], [p[1] for p in points], "o-")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(f"{y} against {x} ({len(points)} runs)")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
