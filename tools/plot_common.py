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
