"""What rolldem's plotting scripts share."""
import csv
import os
import tempfile

import matplotlib

matplotlib.use("Agg")


def save_png(fig, path, dpi=110, palette=False):
    """Write atomically: draw to a temporary file beside the target, then rename over it.
    palette: store 256 colours (a picture of thousands of disks shrinks about threefold)."""
    import matplotlib.pyplot as plt

    fd, tmp = tempfile.mkstemp(suffix=".png", dir=os.path.dirname(os.path.abspath(path)))
    os.close(fd)
    fig.savefig(tmp, dpi=dpi)
    plt.close(fig)
    if palette:
        from PIL import Image

        with Image.open(tmp) as image:
            image.convert("RGB").quantize(256).save(tmp, optimize=True)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def read_columns(path):
    """A CSV file with a header row as {column: [float, ...]} ({} when it has no rows)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def view_limits(values, margin=0.02):
    """The span of the bulk of the grains (1st to 99th percentile, widened by a quarter each
    way, plus `margin` m), so that the few grains a collapse throws far out do not shrink the
    picture."""
    ranked = sorted(values)
    lo, hi = ranked[int(0.01 * (len(ranked) - 1))], ranked[int(0.99 * (len(ranked) - 1))]
    spread = hi - lo
    return (max(ranked[0], lo - 0.25 * spread) - margin, min(ranked[-1], hi + 0.25 * spread) + margin)


def grains_outside_view(snapshot):
    """How many grains draw_grains leaves out of the picture."""
    (x0, x1), (y0, y1) = view_limits(snapshot["x"]), view_limits(snapshot["y"])
    return sum(1 for x, y in zip(snapshot["x"], snapshot["y"]) if not (x0 <= x <= x1 and y0 <= y <= y1))


def draw_grains(ax, snapshot, values, cmap, limits):
    """The grains of a snapshot (read_columns of snapshot-*.csv) as disks coloured by `values`,
    on equal axes framing the bulk of the grains (view_limits); `limits`: the colour range
    (low, high) or a matplotlib norm (field_norm). Returns the collection (for a colour bar)."""
    from matplotlib.collections import EllipseCollection

    xy = list(zip(snapshot["x"], snapshot["y"]))
    size = [2 * r for r in snapshot["r"]]
    disks = EllipseCollection(size, size, [0] * len(size), units="x", offsets=xy,
                              offset_transform=ax.transData, cmap=cmap)
    disks.set_array(values)
    if isinstance(limits, tuple):
        disks.set_clim(*limits)
    else:
        disks.set_norm(limits)
    ax.add_collection(disks)
    ax.set_xlim(*view_limits(snapshot["x"]))
    ax.set_ylim(*view_limits(snapshot["y"]))
    ax.set_aspect("equal")
    return disks


def percentile_bound(values, fraction=0.99):
    """The `fraction` quantile of |values|: colour limits that a few wild edge grains do not
    wash out."""
    ranked = sorted(abs(v) for v in values)
    return ranked[int(fraction * (len(ranked) - 1))] or 1e-12


def field_norm(values, signed, decades=1.5):
    """A field map's colour scale and the words for it: linear to percentile_bound (from 0, or
    symmetric about 0 when `signed`) while the values span at most `decades` decades; else
    logarithmic, so that the grains a collapse throws out (nominal strains of tens, rotations of
    many turns) do not paint the intact bulk one colour: from the 1st percentile of the positive
    values to the largest (values below drawn at the low end), or for a signed field
    symmetric-logarithmic, linear within the median magnitude."""
    from matplotlib.colors import LogNorm, Normalize, SymLogNorm

    if signed:
        magnitudes = sorted(abs(v) for v in values)
        top = magnitudes[-1] if magnitudes else 0.0
        typical = magnitudes[int(0.5 * (len(magnitudes) - 1))] if magnitudes else 0.0
        if typical > 0.0 and top > typical * 10**decades:
            return (SymLogNorm(linthresh=typical, vmin=-top, vmax=top, base=10),
                    f"symmetric log scale, linear within +-{typical:.2g}")
        bound = percentile_bound(values) if values else 1e-12
        return Normalize(-bound, bound), ""
    positive = sorted(v for v in values if v > 0.0)
    if positive:
        low, top = positive[int(0.01 * (len(positive) - 1))], positive[-1]
        if top > low * 10**decades:
            return LogNorm(low, top, clip=True), "log scale"
    return Normalize(0.0, percentile_bound(values) if values else 1e-12), ""


def symlog_ticks(norm, most=9):
    """Colour-bar ticks for field_norm's symmetric-log scale: 0 and +-10^k for whole decades
    from the linear range's edge to the top, every other decade when there are too many."""
    import math

    first = math.ceil(math.log10(norm.linthresh))
    last = math.floor(math.log10(norm.vmax))
    step = 1
    while 2 * ((last - first) // step + 1) + 1 > most:
        step += 1
    decades = [10.0**k for k in range(last, first - 1, -step)]
    return [-d for d in decades] + [0.0] + decades[::-1]


def load_curve(folder):
    """A run's load.csv as (displacement in mm, load in kN); empty lists when it has none."""
    path = os.path.join(folder, "load.csv")
    if not os.path.exists(path):
        return [], []
    d = read_columns(path)
    if not d:
        return [], []
    return [u * 1e3 for u in d["displacement"]], [f / 1e3 for f in d["load"]]
