#!/usr/bin/env python3
"""Pictures of a scene's output folder: the load-displacement chart (load.png) and, for every
snapshot-*.csv, maps of effective strain, volumetric strain and rotation with grains drawn as
disks coloured by the value (the paper's figures 4-11 for the panel)."""
import argparse
import csv
import glob
import os
import re

from plot_common import save_png
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402


def read_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def load_chart(folder, title):
    d = read_columns(os.path.join(folder, "load.csv"))
    if not d:
        return
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    ax.plot([u * 100 for u in d["displacement"]], [f / 1e3 for f in d["load"]], color="C0")
    ax.set_xlabel("displacement of the top plate (cm)")
    ax.set_ylabel("load on the top plate (kN)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    save_png(fig, os.path.join(folder, "load.png"))


FIELDS = [
    ("effective_strain", "effective strain", "viridis"),
    ("volumetric_strain", "volumetric strain", "coolwarm"),
    ("rotation", "rotation (rad)", "coolwarm"),
]


def view_limits(values, margin=0.02):
    """The span of the bulk of the grains (1st to 99th percentile, widened by a quarter each
    way), so that the few grains a collapse throws far out do not shrink the picture."""
    ranked = sorted(values)
    lo, hi = ranked[int(0.01 * (len(ranked) - 1))], ranked[int(0.99 * (len(ranked) - 1))]
    spread = hi - lo
    return (max(ranked[0], lo - 0.25 * spread) - margin, min(ranked[-1], hi + 0.25 * spread) + margin)


def field_maps(folder, title):
    for path in sorted(glob.glob(os.path.join(folder, "snapshot-*.csv"))):
        d = read_columns(path)
        if not d:
            continue
        label = re.sub(r"^snapshot-|\.csv$", "", os.path.basename(path))
        xy = list(zip(d["x"], d["y"]))
        size = [2 * r for r in d["r"]]
        x_view, y_view = view_limits(d["x"]), view_limits(d["y"])
        outside = sum(1 for x, y in xy if not (x_view[0] <= x <= x_view[1] and y_view[0] <= y <= y_view[1]))
        note = f" ({outside} grains outside the view)" if outside else ""
        for key, name, cmap in FIELDS:
            values = d[key]
            fig, ax = plt.subplots(figsize=(8, 5.5), constrained_layout=True)
            # Colour limits at the 99th percentile, so a few wild edge grains do not wash it out.
            ranked = sorted(abs(v) for v in values)
            bound = ranked[int(0.99 * (len(ranked) - 1))] or 1e-12
            limits = (-bound, bound) if cmap == "coolwarm" else (0.0, bound)
            disks = EllipseCollection(size, size, [0] * len(size), units="x", offsets=xy,
                                      offset_transform=ax.transData, cmap=cmap)
            disks.set_array(values)
            disks.set_clim(*limits)
            ax.add_collection(disks)
            ax.set_xlim(*x_view)
            ax.set_ylim(*y_view)
            ax.set_aspect("equal")
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
            fig.colorbar(disks, ax=ax, shrink=0.8, label=name)
            ax.set_title(f"{title}: {name} at {label.replace('mm', ' mm')}{note}", fontsize=10)
            save_png(fig, os.path.join(folder, f"{key.replace('_', '-')}-{label}.png"))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("folder")
    ap.add_argument("--kind", default="panel")
    args = ap.parse_args()
    title = os.path.basename(os.path.abspath(args.folder))
    load_chart(args.folder, title)
    field_maps(args.folder, title)


if __name__ == "__main__":
    main()
