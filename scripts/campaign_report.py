#!/usr/bin/python3
"""Draw the summary report of a `titop campaign` directory: PNG plots, summary.md, index.html.

Reads DIR/summary.json (statistics, worst cases, quantile statements: the numbers the titop
command computed) and DIR/results.csv (one row per run), and writes into DIR:
  hist_<metric>.png     the histogram of each requirement's value (or margin) over the runs that
                        ran, with the requirement's bound and the quantile bounds
  scatter_<metric>.png  the value against the two parameters with the largest rank correlation
                        (Spearman) with it: the most influential ones
  summary.md, index.html   runs done and failed, the per-metric table, the worst cases with their
                        parameters, the quantile statements with the runs they rest on, failures
Every number of the tables is taken from summary.json as it is; the rank correlations (which
parameters to plot) are computed here with numpy.

usage: campaign_report.py DIR
Exit status: 0 written, 1 unreadable input, 2 usage, 3 numpy or matplotlib cannot be imported.
Called by `titop campaign` (src/cli/campaign_store.c). Files are written to a temporary name and
renamed, so a report is never half-written.
"""
import csv
import html
import json
import math
import os
import sys

try:
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report_files import atomic_write, save_png  # noqa: E402

RAD2AS = 180.0 / math.pi * 3600.0


def save(fig, path):
    save_png(fig, path, plt)


def ranks(x):
    order = np.argsort(x, kind="stable")
    r = np.empty(len(x))
    r[order] = np.arange(len(x))
    return r


def spearman(x, y):
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return 0.0
    return float(np.corrcoef(ranks(x), ranks(y))[0, 1])


def fmt(v, angle):
    if v is None:
        return "-"
    if isinstance(v, str):
        return v
    return "%.4g\"" % (v * RAD2AS) if angle else "%.4g" % v


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = sys.argv[1]
    try:
        summ = json.load(open(os.path.join(d, "summary.json")))
        with open(os.path.join(d, "results.csv")) as f:
            rows = list(csv.DictReader(f))
    except (OSError, ValueError) as e:
        print("campaign_report.py: %s" % e, file=sys.stderr)
        return 1
    header = list(rows[0].keys()) if rows else []
    ok = [r for r in rows if not r["status"].startswith("TITOP_E")]
    params = header[3:header.index(summ["metrics"][0]["name"])] if rows and summ["metrics"] else []
    plots = []
    for m in summ["metrics"]:
        name = m["name"]
        if name.endswith(".start") or name == "all_pass" or name.endswith(".stable") or not ok:
            continue
        y = np.array([float(r[name]) for r in ok])
        keep = ~np.isnan(y)
        if keep.sum() < 2:
            continue
        angle = "bound" in m  # a requirement: a pointing error in rad
        scale = RAD2AS if angle else 1.0
        fig, ax = plt.subplots(figsize=(6, 3.2))
        ax.hist(y[keep] * scale, bins=min(30, max(5, int(keep.sum() ** 0.5) * 2)), color="#4a7ab0")
        if angle:
            ax.axvline(m["bound"] * scale, color="r", label="bound")
        for q in m.get("quantiles", []):
            if q["bound"] is not None and not isinstance(q["bound"], str):
                ax.axvline(q["bound"] * scale, color="k", ls="--", lw=0.8,
                           label="%g %% quantile bound (%d runs)" % (100 * q["probability"], q["runs"]))
        ax.set_xlabel(name + (" [arcsec]" if angle else ""))
        ax.set_ylabel("runs")
        if ax.get_legend_handles_labels()[0]:  # science_time has neither a bound nor a quantile line
            ax.legend(fontsize=7)
        fig.tight_layout()
        hp = "hist_%s.png" % name.replace(".", "_")
        save(fig, os.path.join(d, hp))
        # the two most influential parameters
        corr = sorted(((abs(spearman(np.array([float(r[p]) for r in ok])[keep], y[keep])), p) for p in params),
                      reverse=True)[:2]
        sp = None
        if corr:
            fig, axs = plt.subplots(1, len(corr), figsize=(6, 3.2), squeeze=False)
            for a, (rho, p) in zip(axs[0], corr):
                a.plot(np.array([float(r[p]) for r in ok])[keep], y[keep] * scale, ".", ms=4)
                if angle:
                    a.axhline(m["bound"] * scale, color="r")
                a.set_xlabel("%s (|rho| = %.2f)" % (p, rho), fontsize=8)
                a.set_ylabel(name, fontsize=8)
            fig.tight_layout()
            sp = "scatter_%s.png" % name.replace(".", "_")
            save(fig, os.path.join(d, sp))
        plots.append((name, hp, sp))

    md = ["# Campaign: %s" % os.path.basename(summ["scenario"]), "",
          "%s campaign on `%s`, seed %d: %d of %d runs done, %d failed, %d meet every requirement." % (
              summ["kind"], os.path.basename(summ["spec"]), summ["seed"], summ["runs_done"], summ["runs_planned"],
              summ["runs_failed"], summ["runs_all_pass"]), "",
          "## Metrics", "",
          "| metric | runs | min | mean | max | bound | runs within | worst run |",
          "|---|---|---|---|---|---|---|---|"]
    for m in summ["metrics"]:
        angle = "bound" in m
        w = m.get("worst")
        md.append("| %s | %d | %s | %s | %s | %s | %s | %s |" % (
            m["name"], m["runs"], fmt(m["min"], angle), fmt(m["mean"], angle), fmt(m["max"], angle),
            fmt(m.get("bound"), angle), m.get("runs_pass", "-"), "%d" % w["run"] if w else "-"))
    md += ["", "## Quantile statements", "",
           "The k-th largest of n runs bounds the p-quantile with confidence c when P(Bin(n, 1 - p) >= k) >= c "
           "(order statistics; k = 1 needs 59 / 299 / 1109 runs for 95 / 99 / 99.73 % at 95 %).", "",
           "| metric | p | confidence | runs | needed | order k | bound | met |", "|---|---|---|---|---|---|---|---|"]
    for m in summ["metrics"]:
        angle = "bound" in m
        for q in m.get("quantiles", []):
            md.append("| %s | %g | %g | %d | %d | %s | %s | %s |" % (
                m["name"], q["probability"], q["confidence"], q["runs"], q["runs_needed"],
                q["order"] or "-", fmt(q["bound"], angle) if q["order"] else "too few runs",
                "-" if q.get("met") is None else ("yes" if q["met"] else "NO")))
    md += ["", "## Worst cases", ""]
    for m in summ["metrics"]:
        w = m.get("worst")
        if w and "bound" in m:
            md.append("- **%s** %s in run %d (seed %d): %s" % (
                m["name"], fmt(w["value"], True), w["run"], w["seed"],
                ", ".join("%s = %.6g" % kv for kv in w["parameters"].items())))
    if summ["failures"]:
        md += ["", "## Failed runs", "", "| run | seed | status | message |", "|---|---|---|---|"]
        for f in summ["failures"]:
            md.append("| %d | %d | %s | %s |" % (f["run"], f["seed"], f["status"], f["message"].replace("|", "/")))
    md += ["", "## Plots", ""]
    for name, hp, sp in plots:
        md.append("![%s](%s)" % (name, hp))
        if sp:
            md.append("![%s against its most influential parameters](%s)" % (name, sp))
    text = "\n".join(md) + "\n"
    atomic_write(os.path.join(d, "summary.md"), text)

    body = []
    for line in md:
        if line.startswith("# "):
            body.append("<h1>%s</h1>" % html.escape(line[2:]))
        elif line.startswith("## "):
            body.append("<h2>%s</h2>" % html.escape(line[3:]))
        elif line.startswith("|---"):
            continue
        elif line.startswith("| "):
            cells = [html.escape(c.strip()) for c in line.strip("|").split("|")]
            tag = "th" if body and not body[-1].startswith("<tr") else "td"
            body.append("<tr>%s</tr>" % "".join("<%s>%s</%s>" % (tag, c, tag) for c in cells))
        elif line.startswith("!["):
            alt, src = line[2:].split("](")
            body.append('<img src="%s" alt="%s">' % (html.escape(src[:-1]), html.escape(alt)))
        elif line.startswith("- "):
            body.append("<li>%s</li>" % html.escape(line[2:]).replace("**", ""))
        elif line:
            body.append("<p>%s</p>" % html.escape(line))
    out, intable = [], False
    for b in body:
        if b.startswith("<tr") and not intable:
            out.append("<table>")
            intable = True
        if not b.startswith("<tr") and intable:
            out.append("</table>")
            intable = False
        out.append(b)
    if intable:
        out.append("</table>")
    page = ("<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>titop campaign</title><style>"
            "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #999;"
            "padding:2px 6px;font-size:90%}img{max-width:48%;margin:4px}</style></head><body>"
            + "\n".join(out) + "</body></html>\n")
    atomic_write(os.path.join(d, "index.html"), page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
