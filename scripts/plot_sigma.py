#!/usr/bin/python3
"""Draw the curves of a titop frequency CSV file (titop freq, titop mu) into a PNG file.

The first column is the frequency in rad/s, every other column a curve (its header is the
legend label); columns whose header starts with "phase" are left out (angles are not drawn on a
magnitude axis). Values are drawn in dB (20 log10; zeros and negatives are gaps) with --db, the
default, and as they are with --lin (mu bounds).

usage: plot_sigma.py CSV PNG [--title TEXT] [--ylabel TEXT] [--xlog|--xlin] [--db|--lin]
Exit status: 0 written, 1 unreadable CSV, 2 usage, 3 matplotlib cannot be imported (the titop
command reports it as such). Called by the titop command (src/cli/cli_file.c) with PNG a
temporary name, so the format is given explicitly and not guessed from the extension.
"""
import argparse
import csv
import math
import sys

MAX_LEGEND = 12  # more curves than this: no legend (it would hide the plot)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2 or len(rows[0]) < 2:
        raise ValueError(f"{path}: expected a header and at least one row of two columns")
    head = rows[0]
    cols = [[] for _ in head]
    for k, row in enumerate(rows[1:], start=2):
        if len(row) != len(head):
            raise ValueError(f"{path}: line {k}: {len(row)} fields, the header has {len(head)}")
        for j, v in enumerate(row):
            cols[j].append(float(v))
    return head, cols


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--title", default="")
    ap.add_argument("--ylabel", default="singular values")
    ap.add_argument("--xlog", dest="xlog", action="store_true", default=True)
    ap.add_argument("--xlin", dest="xlog", action="store_false")
    ap.add_argument("--db", dest="db", action="store_true", default=True)
    ap.add_argument("--lin", dest="db", action="store_false")
    a = ap.parse_args()
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"plot_sigma.py: {e}", file=sys.stderr)
        return 3
    try:
        head, cols = read_csv(a.csv)
    except (OSError, ValueError) as e:
        print(f"plot_sigma.py: {e}", file=sys.stderr)
        return 1
    w = cols[0]
    fig, ax = plt.subplots(figsize=(8, 5), dpi=120)
    ncurves = 0
    for name, y in zip(head[1:], cols[1:]):
        if name.startswith("phase"):
            continue
        if a.db:
            y = [20.0 * math.log10(v) if v > 0 else math.nan for v in y]
        ax.plot(w, y, label=name, linewidth=1.2)
        ncurves += 1
    if a.xlog and min(w) > 0:
        ax.set_xscale("log")
    ax.set_xlabel("frequency (rad/s)")
    ax.set_ylabel(f"{a.ylabel} (dB)" if a.db else a.ylabel)
    if a.title:
        ax.set_title(a.title)
    ax.grid(True, which="both", linewidth=0.4, alpha=0.6)
    if 0 < ncurves <= MAX_LEGEND:
        ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(a.png, format="png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
