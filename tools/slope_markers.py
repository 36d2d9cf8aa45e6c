#!/usr/bin/env python3
"""Markers that tell the slope's failure modes apart, from a rolldem-slope output folder
(reference.csv, the configuration at the start of loading, and snapshot-*.csv). Per snapshot:

  above       fraction of grains whose effective strain exceeds --threshold
  top10_share share of the summed effective strain carried by the 10% most strained grains
              (1 = all of it in a tenth of the grains: localised; 0.1 = uniform)
  band_width  width of the high-strain region, m: its area (grains above the threshold, each
              2 sqrt(3) r^2 of the packing) over its length sqrt(12 var) along its principal axis
              (exact for one straight band; several bands read as one wider)
  opened      fraction of the reference contacts (gap below 1% of r_a + r_b) now apart by more
              than --open-gap of r_a + r_b: cracks
  opened_vertical  the same, only for contacts with a near-horizontal branch (within 30 degrees)
              under the footing (x in [b, b + a]): these open along a vertical crack
  moved_1cm   fraction of grains displaced by more than 1 cm: how much of the slope flows

Writes markers.csv into the folder and prints it. The effective strain includes the pairs' rigid
rotation (eqs. 39-48 as the paper defines them), so a block that turns counts as strained."""
import argparse
import csv
import glob
import json
import math
import os
import re


def read_rows(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def reference_contacts(ref, tolerance=1e-2):
    """Pairs closer than (r_a + r_b)(1 + tolerance), by a grid of cell 2 r_max."""
    cell = 2.0 * max(g["r"] for g in ref) * (1 + tolerance)
    grid = {}
    for i, g in enumerate(ref):
        grid.setdefault((int(g["x"] // cell), int(g["y"] // cell)), []).append(i)
    pairs = []
    for (cx, cy), members in grid.items():
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for j in grid.get((cx + dx, cy + dy), []):
                    for i in members:
                        if j <= i:
                            continue
                        a, b = ref[i], ref[j]
                        d = math.hypot(a["x"] - b["x"], a["y"] - b["y"])
                        if d <= (a["r"] + b["r"]) * (1 + tolerance):
                            pairs.append((i, j))
    return pairs


def markers(ref, snap, pairs, params, threshold, open_gap):
    n = len(snap)
    strain = [g["effective_strain"] for g in snap]
    above = [g for g in snap if g["effective_strain"] > threshold]
    ranked = sorted(strain, reverse=True)
    total = sum(ranked) or 1e-300
    top10 = sum(ranked[: max(1, n // 10)]) / total
    band_width = 0.0
    if len(above) >= 3:
        mx = sum(g["x"] for g in above) / len(above)
        my = sum(g["y"] for g in above) / len(above)
        sxx = sum((g["x"] - mx) ** 2 for g in above) / len(above)
        syy = sum((g["y"] - my) ** 2 for g in above) / len(above)
        sxy = sum((g["x"] - mx) * (g["y"] - my) for g in above) / len(above)
        major = 0.5 * (sxx + syy) + math.sqrt(0.25 * (sxx - syy) ** 2 + sxy ** 2)
        area = sum(2 * math.sqrt(3) * g["r"] ** 2 for g in above)
        band_width = area / math.sqrt(12 * major)
    x0, x1 = params["b"], params["b"] + params["a"]
    opened = opened_vertical = under = 0
    for i, j in pairs:
        a, b = snap[i], snap[j]
        apart = math.hypot(a["x"] - b["x"], a["y"] - b["y"]) > (a["r"] + b["r"]) * (1 + open_gap)
        opened += apart
        ra, rb = ref[i], ref[j]
        angle = math.degrees(math.atan2(abs(ra["y"] - rb["y"]), abs(ra["x"] - rb["x"])))
        if angle < 30 and x0 <= 0.5 * (ra["x"] + rb["x"]) <= x1:
            under += 1
            opened_vertical += apart
    moved = sum(1 for g in snap if g["displacement"] > 0.01) / n
    return {
        "above": len(above) / n,
        "top10_share": top10,
        "band_width": band_width,
        "opened": opened / max(1, len(pairs)),
        "opened_vertical": opened_vertical / max(1, under),
        "moved_1cm": moved,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder")
    ap.add_argument("--threshold", type=float, default=0.5, help="effective strain counted as high, -")
    ap.add_argument("--open-gap", type=float, default=0.1,
                    help="a reference contact is open beyond this gap over r_a + r_b, -")
    args = ap.parse_args()
    with open(os.path.join(args.folder, "run.json")) as f:
        params = json.load(f)["parameters"]
    ref = read_rows(os.path.join(args.folder, "reference.csv"))
    pairs = reference_contacts(ref)
    names = ["above", "top10_share", "band_width", "opened", "opened_vertical", "moved_1cm"]
    lines = ["snapshot_mm," + ",".join(names)]
    snaps = glob.glob(os.path.join(args.folder, "snapshot-*.csv"))
    for path in sorted(snaps, key=lambda p: float(re.search(r"snapshot-([0-9.]+)mm", p).group(1))):
        mm = re.search(r"snapshot-([0-9.]+)mm", path).group(1)
        m = markers(ref, read_rows(path), pairs, params, args.threshold, args.open_gap)
        lines.append(mm + "," + ",".join(f"{m[k]:.4g}" for k in names))
    text = "\n".join(lines) + "\n"
    with open(os.path.join(args.folder, "markers.csv"), "w") as f:
        f.write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
