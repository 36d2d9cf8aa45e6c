"""What rolldem's plotting scripts share."""
import csv
import os
import tempfile

import matplotlib

matplotlib.use("Agg")


def save_png(fig, path, dpi=110):
    """Write atomically: draw to a temporary file beside the target, then rename over it."""
    import matplotlib.pyplot as plt

    fd, tmp = tempfile.mkstemp(suffix=".png", dir=os.path.dirname(os.path.abspath(path)))
    os.close(fd)
    fig.savefig(tmp, dpi=dpi)
    plt.close(fig)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def read_columns(path):
    """A CSV file with a header row as {column: [float, ...]} ({} when it has no rows)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def draw_grains(ax, snapshot, values, cmap, limits):
    """The grains of a snapshot (read_columns of snapshot-*.csv) as disks coloured by `values`,
    on equal axes with a 2 cm margin; returns the collection (for a colour bar)."""
    from matplotlib.collections import EllipseCollection

    xy = list(zip(snapshot["x"], snapshot["y"]))
    size = [2 * r for r in snapshot["r"]]
    disks = EllipseCollection(size, size, [0] * len(size), units="x", offsets=xy,
                              offset_transform=ax.transData, cmap=cmap)
    disks.set_array(values)
    disks.set_clim(*limits)
    ax.add_collection(disks)
    ax.set_xlim(min(snapshot["x"]) - 0.02, max(snapshot["x"]) + 0.02)
    ax.set_ylim(min(snapshot["y"]) - 0.02, max(snapshot["y"]) + 0.02)
    ax.set_aspect("equal")
    return disks


def percentile_bound(values, fraction=0.99):
    """The `fraction` quantile of |values|: colour limits that a few wild edge grains do not
    wash out."""
    ranked = sorted(abs(v) for v in values)
    return ranked[int(fraction * (len(ranked) - 1))] or 1e-12


def load_curve(folder):
    """A run's load.csv as (displacement in mm, load in kN); empty lists when it has none."""
    path = os.path.join(folder, "load.csv")
    if not os.path.exists(path):
        return [], []
    d = read_columns(path)
    if not d:
        return [], []
    return [u * 1e3 for u in d["displacement"]], [f / 1e3 for f in d["load"]]
