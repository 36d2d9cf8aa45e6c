#!/usr/bin/env python3
"""rolldem-study two-body's chart: DIR/two_body.png, one panel per case, the relative error
against dt (log-log), one line per integrator through the largest error over the gap phases at
each dt (the envelope the fitted order in the legend is from, DIR/orders.csv), each phase's error
as a faint dot, Box2D's runs as markers. Points without a finite error (unstable runs, no
measure) are left out."""
import argparse
import csv
import math
import os

from plot_common import save_png
import matplotlib.pyplot as plt  # noqa: E402

CASES = ["restitution", "contact-time", "restitution-undamped", "contact-time-undamped",
         "oblique-spin", "oblique-spin-sticking", "roll-stop-distance"]
STYLE = {"leapfrog": ("C0", "o-"), "velocity-verlet": ("C1", "s--"), "euler": ("C3", "^-"),
         "box2d": ("k", "x"), "box2d-threshold-0": ("C2", "+"), "box2d-angular-damping": ("C4", "d")}


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("folder")
    folder = parser.parse_args().folder
    rows = read_rows(os.path.join(folder, "two_body.csv"))
    orders = {(o["case"], o["engine"]): o for o in read_rows(os.path.join(folder, "orders.csv"))}
    fig, axes = plt.subplots(2, 4, figsize=(19, 8), constrained_layout=True)
    axes.flat[-1].set_visible(False)
    for ax, case in zip(axes.flat, CASES):
        engines = sorted({r["engine"] for r in rows if r["case"] == case},
                         key=lambda e: list(STYLE).index(e) if e in STYLE else 99)
        for engine in engines:
            points = [(float(r["dt"]), float(r["rel_error"])) for r in rows
                      if r["case"] == case and r["engine"] == engine
                      and (not r["note"] or engine.startswith("box2d"))]  # Box2D's notes inform
            points = [(dt, err) for dt, err in points if math.isfinite(err) and err > 0.0]
            if not points:
                continue
            colour, marker = STYLE.get(engine, ("grey", "o-"))
            ax.plot([p[0] for p in points], [p[1] for p in points], ".", color=colour, alpha=0.3)
            envelope = {}
            for dt, err in points:
                envelope[dt] = max(envelope.get(dt, 0.0), err)
            points = sorted(envelope.items())
            order = orders.get((case, engine), {}).get("order", "nan")
            label = engine if engine.startswith("box2d") else f"{engine} (slope {float(order):.2f})"
            ax.plot([p[0] for p in points], [p[1] for p in points], marker, color=colour,
                    label=label, markersize=6)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("dt (s)")
        ax.set_ylabel("relative error against the closed form")
        ax.set_title(case)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.suptitle("rolldem-study two-body: error against dt (grain r = 5 mm on a wall, k_n = 5e6 N/m)")
    save_png(fig, os.path.join(folder, "two_body.png"))


if __name__ == "__main__":
    main()
