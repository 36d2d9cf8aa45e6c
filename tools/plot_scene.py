#!/usr/bin/env python3
"""Pictures of a scene's output folder: the load-displacement chart (load.png) and, for every
snapshot-*.csv, maps of effective strain, volumetric strain and rotation with grains drawn as
disks coloured by the value (the paper's figures 4-11 for the panel, 13-16 for the slope).
--kind slope labels the load as the reaction at the footing's point A, adds its rotation and the
snapshots side by side (tools/plot_slope.py)."""
import argparse
import glob
import os
import re

from plot_common import (draw_grains, field_norm, grains_outside_view, read_columns, save_png,
                         symlog_ticks)
from plot_slope import strain_snapshots
import matplotlib.pyplot as plt  # noqa: E402


LOAD_LABELS = {
    "panel": ("displacement of the top plate (cm)", "load on the top plate (kN)"),
    "slope": ("displacement of the footing's point A (cm)", "vertical reaction at A (kN)"),
}


def load_chart(folder, title, kind):
    d = read_columns(os.path.join(folder, "load.csv"))
    if not d:
        return
    x_label, y_label = LOAD_LABELS[kind]
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    u = [v * 100 for v in d["displacement"]]
    ax.plot(u, [f / 1e3 for f in d["load"]], color="C0")
    ax.set_xlabel(x_label)
    ax.set_ylabel(y_label)
    if "footing_rotation" in d:
        turn = ax.twinx()
        turn.plot(u, d["footing_rotation"], color="C3")
        turn.set_ylabel("footing rotation (rad, counter-clockwise)", color="C3")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    save_png(fig, os.path.join(folder, "load.png"))


FIELDS = [
    ("effective_strain", "effective strain", "viridis"),
    ("volumetric_strain", "volumetric strain", "coolwarm"),
    ("rotation", "rotation (rad)", "coolwarm"),
]


def field_maps(folder, title):
    for path in sorted(glob.glob(os.path.join(folder, "snapshot-*.csv"))):
        d = read_columns(path)
        if not d:
            continue
        label = re.sub(r"^snapshot-|\.csv$", "", os.path.basename(path))
        outside = grains_outside_view(d)
        note = f" ({outside} grains outside the view)" if outside else ""
        for key, name, cmap in FIELDS:
            values = d[key]
            fig, ax = plt.subplots(figsize=(8, 5.5), constrained_layout=True)
            norm, scale = field_norm(values, signed=cmap == "coolwarm")
            shown = [max(v, norm.vmin) for v in values] if scale == "log scale" else values
            disks = draw_grains(ax, d, shown, cmap, norm)
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
            bar = fig.colorbar(disks, ax=ax, shrink=0.8, label=f"{name}, {scale}" if scale else name)
            if scale.startswith("symmetric"):
                bar.set_ticks(symlog_ticks(norm))
            ax.set_title(f"{title}: {name} at {label.replace('mm', ' mm')}{note}", fontsize=10)
            save_png(fig, os.path.join(folder, f"{key.replace('_', '-')}-{label}.png"))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("folder")
    ap.add_argument("--kind", default="panel", choices=sorted(LOAD_LABELS))
    args = ap.parse_args()
    title = os.path.basename(os.path.abspath(args.folder))
    load_chart(args.folder, title, args.kind)
    field_maps(args.folder, title)
    if args.kind == "slope":
        strain_snapshots(args.folder)


if __name__ == "__main__":
    main()
