#!/usr/bin/env python3
"""Charts of a rolldem-pair CSV: motion of A, contact loads, and the energy ledger."""
import argparse
import csv
import os

from plot_common import save_png
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("csv")
    ap.add_argument("--out", required=True, help="PNG to write")
    args = ap.parse_args()
    d = read(args.csv)
    t = d["t"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    ax[0, 0].plot(t, d["vx_a"], label="vx_a (m/s)")
    ax[0, 0].set_title("velocity of A")
    ax[0, 0].set_xlabel("t (s)")
    ax[0, 0].legend()
    ax[0, 1].plot(t, d["omega_a"], color="C1")
    ax[0, 1].set_title("angular velocity of A (rad/s)")
    ax[0, 1].set_xlabel("t (s)")
    for key in ("f_n", "f_s", "f_r"):
        ax[1, 0].plot(t, d[key], label=key + " (N)")
    ax[1, 0].plot(t, [m * 1e3 for m in d["m_r"]], label="m_r (mN m)")
    ax[1, 0].set_title("contact loads on A (local frame)")
    ax[1, 0].set_xlabel("t (s)")
    ax[1, 0].legend()
    for key in ("kinetic", "stored", "dissipated"):
        ax[1, 1].plot(t, d[key], label=key)
    ax[1, 1].set_title("energy (J)")
    ax[1, 1].set_xlabel("t (s)")
    ax[1, 1].legend()
    fig.suptitle(os.path.basename(args.csv))
    save_png(fig, args.out)


if __name__ == "__main__":
    main()
