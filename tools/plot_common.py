"""What rolldem's plotting scripts share."""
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
