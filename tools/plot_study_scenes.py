#!/usr/bin/env python3
"""Charts of rolldem-study scenes (its scenes.csv): for each scene, speed against accuracy
(study-SCENE-pareto.png: the peak-load error and the load curve's L2 error against wall time,
against the slow reference and against quality=reference at the scene's own loading, one point
per run, the Pareto front of the runs that change results, the default run and the quality
presets marked) and the load curves of every run over the reference's
(study-SCENE-loads.png), and the numbers as Markdown tables (scenes.md)."""
import argparse
import csv
import os

from plot_common import load_curve, save_png
import matplotlib.pyplot as plt  # noqa: E402

FLOOR = 1e-6  # errors below this (identical results) are drawn on the floor of the log axis


def number(text):
    return float(text) if text not in ("", None) else float("nan")


def pareto(points):
    """The points (time, error, ...) no other point beats in both time and error."""
    front, best = [], float("inf")
    for p in sorted(points, key=lambda p: (p[0], p[1])):
        if p[1] < best:
            front.append(p)
            best = p[1]
    return front


def label(row):
    return row["knob"] if not row["value"] else f'{row["knob"]}={row["value"]}'


REFERENCES = (("", "the reference (slow loading, small dt)", "reference"),
              ("_same_rate", "quality=reference (the scene's loading, small dt)", "quality=reference"))


def pareto_chart(scene, rows, path):
    fig, axes = plt.subplots(2, 2, figsize=(13, 10), constrained_layout=True)
    for row_axes, (suffix, against, own) in zip(axes, REFERENCES):
        for ax, metric, title in ((row_axes[0], "peak_load_error", "peak load"),
                                  (row_axes[1], "load_error", "load curve (relative L2)")):
            points = []
            for r in rows:
                t, e = number(r["wall_seconds"]), number(r[metric + suffix])
                if label(r) == own or t != t or e != e or r["exit_code"] != "0":
                    continue
                points.append((t, max(e, FLOOR), label(r), r))
            for t, e, name, r in points:
                special = r["knob"] in ("default", "quality")
                speed_only = r["identical_to_default"] != ""
                marker = "*" if r["knob"] == "default" else ("s" if special else ("D" if speed_only else "o"))
                color = "#d62728" if r["knob"] == "default" else ("#2ca02c" if special else "#1f77b4")
                ax.scatter([t], [e], s=90 if special else 36, zorder=3, marker=marker, color=color)
                ax.annotate(name, (t, e), textcoords="offset points", xytext=(5, 4), fontsize=7)
            front = pareto([p for p in points if p[3]["identical_to_default"] == ""])
            if front:
                ax.step([p[0] for p in front], [p[1] for p in front], where="post", color="#ff7f0e",
                        lw=1.5, label="Pareto front")
            for level, style in ((0.01, ":"), (0.05, "--")):
                ax.axhline(level, color="grey", ls=style, lw=0.8, label=f"{100 * level:g}%")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("wall time, s (one thread)")
            ax.set_ylabel(f"relative error of the {title}")
            ax.set_title(f"{scene}: {title} against {against}", fontsize=9)
            ax.legend(loc="lower left", fontsize=7)
    save_png(fig, path)


def loads_chart(scene, rows, folder, path):
    fig, ax = plt.subplots(figsize=(9, 5.5), constrained_layout=True)
    for r in rows:
        if r["identical_to_default"] != "":
            continue
        u, f = load_curve(os.path.join(folder, scene, label(r)))
        if not u:
            continue
        style = {"reference": dict(color="black", lw=2.2, zorder=4),
                 "default": dict(color="#d62728", lw=1.6, zorder=3)}.get(r["knob"], dict(lw=0.9, alpha=0.8))
        ax.plot(u, f, label=label(r), **style)
    ax.set_xlabel("displacement, mm")
    ax.set_ylabel("load, kN")
    ax.set_title(f"{scene}: load curves of the study's runs")
    ax.legend(fontsize=7, ncol=2)
    save_png(fig, path)


def percent(text):
    value = number(text)
    return "" if value != value else f"{100 * value:.2g}%"


def markdown_table(scene, rows):
    """One line per run: time, speed-up, peak, and the errors against both references."""
    head = ("| run | exit | wall s | speed-up | peak, kN | at, mm | peak err. | L2 err. | field err. "
            "| peak err., same rate | L2 err., same rate | field err., same rate | identical |")
    lines = [f"### {scene}", "", head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        lines.append("| " + " | ".join([
            label(r), r["exit_code"], f'{number(r["wall_seconds"]):.1f}', f'{number(r["speedup"]):.2f}',
            f'{number(r["peak_load"]) / 1e3:.4g}', f'{number(r["peak_displacement"]) * 1e3:.3g}',
            percent(r["peak_load_error"]), percent(r["load_error"]), percent(r["field_error"]),
            percent(r["peak_load_error_same_rate"]), percent(r["load_error_same_rate"]),
            percent(r["field_error_same_rate"]), r["identical_to_default"]]) + " |")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("table", help="scenes.csv of rolldem-study scenes")
    args = parser.parse_args()
    with open(args.table, newline="") as f:
        rows = list(csv.DictReader(f))
    folder = os.path.dirname(os.path.abspath(args.table))
    tables = []
    for scene in sorted({r["scene"] for r in rows}):
        mine = [r for r in rows if r["scene"] == scene]
        pareto_chart(scene, mine, os.path.join(folder, f"study-{scene}-pareto.png"))
        loads_chart(scene, mine, folder, os.path.join(folder, f"study-{scene}-loads.png"))
        tables.append(markdown_table(scene, mine))
    path = os.path.join(folder, "scenes.md")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(tables))
    os.replace(path + ".tmp", path)


if __name__ == "__main__":
    main()
