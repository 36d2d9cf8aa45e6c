#!/usr/bin/env python3
"""Comparison charts of a sweep folder (rolldem-sweep; its summary.csv lists the runs):
sweep-loads.png, the load-displacement curves overlaid, and sweep-effective-strain.png, a
small-multiples sheet of the effective-strain maps, each run's snapshot nearest to --maps-at
(default: its last), on one colour scale."""
import argparse
import csv
import glob
import math
import os
import re

from plot_common import draw_grains, load_curve, percentile_bound, read_columns, save_png
import matplotlib.pyplot as plt  # noqa: E402

METRICS = ["status", "exit_code", "peak_load", "peak_displacement", "residual_load", "dissipated",
           "band_fraction", "band_snapshot", "wall_seconds", "folder"]


def runs(folder):
    """(label from the swept values, run folder) for each row of summary.csv."""
    with open(os.path.join(folder, "summary.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    keys = [k for k in (rows[0].keys() if rows else []) if k not in METRICS]
    return [(" ".join(f"{k}={r[k]}" for k in keys) or r["folder"], os.path.join(folder, r["folder"]))
            for r in rows]


def load_chart(folder, listed):
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    for label, run in listed:
        ax.plot(*load_curve(run), label=label)
    ax.set_xlabel("displacement of the top plate (mm)")
    ax.set_ylabel("load on the top plate (kN)")
    ax.set_title(os.path.basename(os.path.abspath(folder)))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    save_png(fig, os.path.join(folder, "sweep-loads.png"))


def nearest_snapshot(run, at):
    """(displacement in m, path) of the run's snapshot nearest to `at` (None: the last)."""
    found = []
    for path in glob.glob(os.path.join(run, "snapshot-*.csv")):
        match = re.search(r"snapshot-([0-9.]+)mm\.csv$", path)
        if match:
            found.append((float(match.group(1)) * 1e-3, path))
    if not found:
        return None
    return max(found) if at is None else min(found, key=lambda s: abs(s[0] - at))


def strain_sheet(folder, listed, at):
    maps = []
    for label, run in listed:
        snapshot = nearest_snapshot(run, at)
        if snapshot:
            maps.append((label, snapshot[0], read_columns(snapshot[1])))
    if not maps:
        return
    bound = percentile_bound([v for _, _, d in maps for v in d["effective_strain"]])
    cols = math.ceil(math.sqrt(len(maps)))
    rows = math.ceil(len(maps) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 2.2 * rows + 0.7), squeeze=False,
                             constrained_layout=True)
    disks = None
    for ax, (label, displacement, d) in zip(axes.flat, maps):
        disks = draw_grains(ax, d, d["effective_strain"], "viridis", (0.0, bound))
        ax.set_title(f"{label} ({displacement * 1e3:.1f} mm)", fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    for ax in axes.flat[len(maps):]:
        ax.axis("off")
    fig.colorbar(disks, ax=axes, shrink=0.8, label="effective strain")
    where = "the last snapshot" if at is None else f"the snapshot nearest {at * 1e3:.3g} mm"
    fig.suptitle(f"{os.path.basename(os.path.abspath(folder))}: effective strain at {where}")
    save_png(fig, os.path.join(folder, "sweep-effective-strain.png"))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("folder")
    ap.add_argument("--maps-at", type=float, default=None, help="displacement, m")
    args = ap.parse_args()
    listed = runs(args.folder)
    load_chart(args.folder, listed)
    strain_sheet(args.folder, listed, args.maps_at)


if __name__ == "__main__":
    main()
