"""Atomic output files of the report drawers (scripts/mission_report.py, scripts/campaign_report.py):
each file is written to a temporary name next to its destination, flushed, synced and renamed over
it, so a report is never half-written (docs/io.md section 4)."""
import os


def atomic_write(path, data, mode="w"):
    tmp = path + ".tmp%d" % os.getpid()
    with open(tmp, mode) as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def save_png(fig, path, plt):
    """fig (matplotlib) as a PNG at path, then closed with plt.close."""
    tmp = path + ".tmp%d.png" % os.getpid()
    fig.savefig(tmp, format="png", dpi=90)
    plt.close(fig)
    os.replace(tmp, path)
