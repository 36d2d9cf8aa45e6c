#!/usr/bin/env python3
"""Overlay the load-displacement curves of several scene output folders on one chart.
Usage: compare_loads.py --out chart.png LABEL=FOLDER [LABEL=FOLDER ...] [--title T]"""
import argparse

from plot_common import load_curve, save_png
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("runs", nargs="+", help="LABEL=FOLDER")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--xlabel", default="displacement of the top plate (mm)")
    ap.add_argument("--ylabel", default="load on the top plate (kN)")
    ap.add_argument("--xmax", type=float, help="right end of the displacement axis (mm)")
    ap.add_argument("--log", action="store_true", help="logarithmic load axis")
    args = ap.parse_args()
    fig, ax = plt.subplots(figsize=(7.5, 4.8), constrained_layout=True)
    for run in args.runs:
        label, folder = run.split("=", 1)
        ax.plot(*load_curve(folder), label=label)
    ax.set_xlabel(args.xlabel)
    ax.set_ylabel(args.ylabel)
    if args.xmax is not None:
        ax.set_xlim(0.0, args.xmax)
    ax.set_title(args.title)
    if args.log:
        ax.set_yscale("log")
        ax.set_ylim(bottom=1.0)  # kN; the collapsed panels carry nothing
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save_png(fig, args.out, dpi=100)


if __name__ == "__main__":
    main()
