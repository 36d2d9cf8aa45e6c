#!/usr/bin/env python3
"""The stability map of rolldem-study stability: DIR/stability.csv -> DIR/stability-map.png.

Lattice lines: the measured largest stable dt (markers; the bar up to the smallest unstable dt)
against the parameter the line varies, with rolldem's estimate (dt_critical, solid) and the
paper's eq. 38 (dashed), all divided by sqrt(m/k_n) so that the sphere and disk inertia models
share an axis (eq. 38 is then 0.75). Scenes: the estimate (dt_critical, and dt_uncapped: the
limit without the capped dashpots), eq. 38 and the smallest unstable dt found, each divided by
the measured limit, per dashpot setting."""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import save_png  # noqa: E402

LINES = [
    ("k_s_over_k_n", "k_s / k_n", "linear"),
    ("k_r", "k_r (N/m)", "symlog"),
    ("k_theta", "k_theta (N m/rad)", "symlog"),
    ("c_theta", "c_theta (N m s/rad), c_n = c_s = c_r = 0.4 N s/m", "symlog"),
]
COLOURS = {"sphere": "tab:blue", "disk": "tab:orange"}


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(row, key):
    return float(row[key])


def lattice_panel(ax, rows, varied, label, scale):
    for mass in ("sphere", "disk"):
        line = sorted((r for r in rows if r["varied"] == varied and r["mass_model"] == mass),
                      key=lambda r: number(r, varied))
        if not line:
            continue
        x = [number(r, varied) for r in line]
        # eq. 38 is 0.75 sqrt(m/k_n): the unit of this axis.
        unit = [number(r, "eq38_dt") / 0.75 for r in line]
        measured = [number(r, "dt_measured") / u for r, u in zip(line, unit)]
        unstable = [number(r, "dt_unstable") / u for r, u in zip(line, unit)]
        estimate = [number(r, "estimate_dt_critical") / u for r, u in zip(line, unit)]
        c = COLOURS[mass]
        ax.errorbar(x, measured, yerr=[[0.0] * len(x), [b - a for a, b in zip(measured, unstable)]],
                    fmt="o", color=c, capsize=3, label=f"measured ({mass})")
        ax.plot(x, estimate, "-_", color=c, markersize=14, label=f"rolldem estimate ({mass})")
    ax.axhline(0.75, color="k", ls="--", lw=1, label="paper eq. 38")
    if scale == "symlog":
        positive = sorted({number(r, varied) for r in rows if r["varied"] == varied and number(r, varied) > 0})
        if positive:
            ax.set_xscale("symlog", linthresh=positive[0])
            ax.set_xlim(0.0, 2.0 * positive[-1])
    ax.set_xlabel(label)
    ax.set_ylabel("dt / sqrt(m / k_n)")
    ax.set_title(f"sticking lattice: {varied}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def scenes_panel(ax, rows):
    scenes = [r for r in rows if r["configuration"] != "lattice"]
    names = [f'{r["configuration"]}\n{r["dashpots"]}' for r in scenes]
    series = [("estimate_dt_critical", "estimate dt_critical", "tab:blue"),
              ("estimate_dt_uncapped", "estimate without capped dashpots", "tab:cyan"),
              ("eq38_dt", "paper eq. 38", "tab:red"),
              ("dt_unstable", "smallest unstable dt", "tab:gray")]
    width = 0.8 / len(series)
    for k, (key, label, colour) in enumerate(series):
        xs = [i + (k - 1.5) * width for i in range(len(scenes))]
        ax.bar(xs, [number(r, key) / number(r, "dt_measured") for r in scenes], width, color=colour, label=label)
    ax.axhline(1.0, color="tab:green", lw=2, label="measured limit")
    ax.set_yscale("log")
    ax.set_xticks(range(len(scenes)))
    ax.set_xticklabels(names, fontsize=7)
    ax.set_ylabel("dt / measured largest stable dt")
    ax.set_title("scenes (set-up state; slope also settled): dashpots off / on but c_theta / on")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=7)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="folder holding stability.csv")
    args = parser.parse_args()
    rows = read_rows(os.path.join(args.dir, "stability.csv"))
    if not rows:
        sys.exit(f"plot_study_stability.py: error: no rows in {args.dir}/stability.csv")
    import matplotlib.pyplot as plt

    present = [line for line in LINES if any(r["varied"] == line[0] for r in rows)]
    has_scenes = any(r["configuration"] != "lattice" for r in rows)
    lattice_rows = math.ceil(len(present) / 2)
    grid_rows = lattice_rows + (1 if has_scenes else 0)
    fig = plt.figure(figsize=(13, 4.2 * grid_rows))
    grid = fig.add_gridspec(grid_rows, 2)
    for k, (varied, label, scale) in enumerate(present):
        lattice_panel(fig.add_subplot(grid[k // 2, k % 2]), rows, varied, label, scale)
    if has_scenes:
        scenes_panel(fig.add_subplot(grid[lattice_rows, :]), rows)
    fig.suptitle("Measured largest stable dt (leapfrog) vs rolldem's estimate and eq. 38")
    fig.tight_layout()
    save_png(fig, os.path.join(args.dir, "stability-map.png"))


if __name__ == "__main__":
    main()
