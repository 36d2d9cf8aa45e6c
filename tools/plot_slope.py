#!/usr/bin/env python3
"""The slope's snapshots side by side (the paper's figures 13-16): grains coloured by effective
strain on one colour scale (0 to --clip), the footing's reference line dashed. Writes
strain-snapshots.png into the rolldem-slope output folder."""
import argparse
import glob
import json
import os
import re

from plot_common import draw_grains, read_columns, save_png
import matplotlib.pyplot as plt  # noqa: E402


def strain_snapshots(folder, clip=1.0):
    with open(os.path.join(folder, "run.json")) as f:
        run = json.load(f)
    p = run["parameters"]
    paths = sorted(glob.glob(os.path.join(folder, "snapshot-*.csv")),
                   key=lambda s: float(re.search(r"snapshot-([0-9.]+)mm", s).group(1)))
    if not paths:
        return
    fig, axes = plt.subplots(1, len(paths), figsize=(4.2 * len(paths), 3.4), constrained_layout=True,
                             squeeze=False)
    disks = None
    for ax, path in zip(axes[0], paths):
        d = read_columns(path)
        disks = draw_grains(ax, d, d["effective_strain"], "viridis", (0.0, clip))
        ax.plot([p["b"], p["b"] + p["a"]], [p["H"], p["H"]], "r--", lw=1)
        ax.set_xlim(-0.15 * (p["b"] + p["L"]), 1.05 * (p["b"] + p["L"]))
        ax.set_ylim(-0.02, 1.25 * p["H"])
        mm = re.search(r"snapshot-([0-9.]+)mm", path).group(1)
        ax.set_title(f"{p['mode']}: A down {float(mm) / 10:g} cm", fontsize=9)
        ax.tick_params(labelsize=7)
    fig.colorbar(disks, ax=axes[0].tolist(), shrink=0.8, label="effective strain")
    save_png(fig, os.path.join(folder, "strain-snapshots.png"), dpi=80, palette=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("folder")
    ap.add_argument("--clip", type=float, default=1.0, help="top of the colour scale (effective strain)")
    args = ap.parse_args()
    strain_snapshots(args.folder, args.clip)


if __name__ == "__main__":
    main()
