#!/usr/bin/env python3
"""Draws the log-log plot of error against wall seconds from `tomato study` JSON.

Usage: plot_study.py STUDY.json OUT.png   (one curve per integrator and filter lambda;
unstable runs are left out of the curves and counted in the legend).
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(sys.argv[1]) as f:
        study = json.load(f)
    curves = {}
    for run in study["runs"]:
        key = (run["integrator"], run["lambda"])
        curves.setdefault(key, {"points": [], "unstable": 0})
        if run["stable"] and run["error"] is not None and run["error"] > 0:
            curves[key]["points"].append((run["seconds"], run["error"], run["dt"]))
        else:
            curves[key]["unstable"] += 1
    slopes = {(c["integrator"], c["lambda"]): c for c in study.get("curves", [])}
    fig, ax = plt.subplots(figsize=(8, 5.5), dpi=110)
    for (name, lam), c in sorted(curves.items()):
        pts = sorted(c["points"], key=lambda p: p[2])
        label = name + (f" + filter λ={lam:g}" if lam else "")
        fit = slopes.get((name, lam))
        if fit:  # the method's order: fitted slope of error against dt, expected order
            slope = fit["slope"]
            label += f", slope {slope:.2f}" if slope is not None else ", no slope"
            label += f" (order {fit['expected_order']})"
        if c["unstable"]:
            label += f" ({c['unstable']} unstable)"
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], marker="o", linestyle="--" if lam else "-",
                      label=label)
        else:
            ax.plot([], [], label=label + " — no stable run")
    ref = study["reference"]
    ax.set_xlabel("wall seconds")
    ax.set_ylabel("RMS vertex error vs reference [m]")
    ax.set_title(f"cloth \"{study['cloth']}\", {study['duration']:g} s simulated; "
                 f"reference {ref['integrator']} dt={ref['dt']:.2e} s")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
