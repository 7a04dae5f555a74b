#!/usr/bin/python3
"""Draw the report of a `titop mission` directory: PNG plots, report.md and index.html.

Reads DIR/results.json (phases, compliance table, science time: the numbers the library
computed), DIR/mission.mat (t and the mission channels: true and measured attitude and LOS errors,
guidance, phase) and DIR/run.mat (the simulator's outputs y and commands u with their names), and
writes into DIR:
  attitude.png  |attitude error| per axis, log scale, with each attitude requirement's bound over
                its evaluation window
  los.png       the 2-axis line-of-sight error, log scale, with the LOS requirements' bounds
  wheels.png    wheel speeds (rpm) and motor torque commands (N m)
  thrusters.png thruster commands (mean thrust per modulation period, N)
  fsm.png       fast-steering-mirror commands (rad)
  modes.png     the mode timeline (active phase)
  report.md, index.html   the summary, the compliance table, the phases, the plots
Every number of the tables is taken from results.json as it is (no recomputation here).

usage: mission_report.py DIR
Exit status: 0 written, 1 unreadable input, 2 usage, 3 numpy, scipy or matplotlib cannot be
imported (the titop command reports it as such). Called by `titop mission` (src/cli/cli_file.c).
Files are written to a temporary name and renamed, so a report is never half-written.
"""
import html
import json
import math
import os
import sys

try:
    import numpy as np
    import scipy.io
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report_files import atomic_write, save_png  # noqa: E402

RAD2AS = 180.0 / math.pi * 3600.0  # arcsec per rad
PLOTS = [("attitude.png", "Attitude error per axis"), ("los.png", "Line-of-sight error"),
         ("wheels.png", "Reaction wheels"), ("thrusters.png", "Thrusters"),
         ("fsm.png", "Fast steering mirror"), ("modes.png", "Mode timeline")]


def names(mat, key):
    v = mat.get(key)
    if v is None:
        return []
    s = str(np.asarray(v).ravel()[0]) if np.asarray(v).size else ""
    return [x for x in s.split(",") if x]


def table(title, note, head, rows):
    """A report.md section: its title, its note and a table (nothing when there are no rows)."""
    if not rows:
        return []
    return (["", "## " + title, "", note, "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
            + ["| " + " | ".join(r) + " |" for r in rows])


def save(fig, path):
    save_png(fig, path, plt)


def phase_spans(ax, phases):
    colours = ["#f2e6d9", "#e0ecf4", "#e5f5e0", "#fde0dd"]
    for i, p in enumerate(phases):
        if p["start"] is None or p["end"] is None:
            continue
        ax.axvspan(p["start"], p["end"], color=colours[i % len(colours)], alpha=0.6, lw=0)
        ax.text(p["start"], 1.0, " " + p["name"], transform=ax.get_xaxis_transform(), va="top", fontsize=8)


def bound_lines(ax, reqs, signal):
    for r in reqs:
        if r["signal"] != signal or r["t0"] is None or r["t1"] is None or r["bound_arcsec"] is None:
            continue
        ax.plot([r["t0"], r["t1"]], [r["bound_arcsec"]] * 2, "k--", lw=1)
        ax.text(r["t0"], r["bound_arcsec"], " %s %.3g\"" % (r["name"], r["bound_arcsec"]), fontsize=7, va="bottom")


def logplot(ax, t, v, label):
    a = np.abs(np.asarray(v, dtype=float)) * RAD2AS
    a[~np.isfinite(a)] = np.nan
    a[a <= 0] = np.nan
    ax.semilogy(t, a, lw=0.8, label=label)


def main(argv):
    if len(argv) != 2:
        sys.stderr.write("usage: mission_report.py DIR\n")
        return 2
    d = argv[1]
    try:
        res = json.load(open(os.path.join(d, "results.json")))
        mis = scipy.io.loadmat(os.path.join(d, "mission.mat"))
        run = scipy.io.loadmat(os.path.join(d, "run.mat"))
    except (OSError, ValueError) as e:
        sys.stderr.write("mission_report.py: %s\n" % e)
        return 1
    mt = np.asarray(mis["t"], dtype=float).ravel()
    my = np.asarray(mis["y"], dtype=float).reshape(len(mt), -1)
    mn = names(mis, "output_names")
    ch = {n: my[:, i] for i, n in enumerate(mn)}
    rt = np.asarray(run["t"], dtype=float).ravel()
    ry = np.asarray(run["y"], dtype=float).reshape(len(rt), -1)
    ru = np.asarray(run["u"], dtype=float).reshape(len(rt), -1)
    yn, un = names(run, "output_names"), names(run, "input_names")
    phases, reqs = res["phases"], res["requirements"]
    seed = "the spec's" if res["seed"] is None else str(res["seed"])

    fig, ax = plt.subplots(figsize=(9, 4))
    phase_spans(ax, phases)
    for a in "xyz":
        logplot(ax, mt, ch["att." + a], "att." + a)
    bound_lines(ax, reqs, "attitude")
    ax.set_xlabel("t [s]"), ax.set_ylabel("|error| [arcsec]"), ax.legend(fontsize=8), ax.grid(True, which="both", alpha=0.3)
    ax.set_title("True attitude error of the LOS frame")
    save(fig, os.path.join(d, "attitude.png"))

    fig, ax = plt.subplots(figsize=(9, 4))
    phase_spans(ax, phases)
    if "los.x" in ch:
        los = np.hypot(ch["los.x"], ch["los.y"])
        logplot(ax, mt, los, "|LOS|")
        bound_lines(ax, reqs, "los")
        ax.set_ylabel("|LOS error| [arcsec]")
    else:
        ax.text(0.5, 0.5, "the spacecraft has no line-of-sight output", ha="center", transform=ax.transAxes)
    ax.set_xlabel("t [s]"), ax.grid(True, which="both", alpha=0.3)
    ax.set_title("True line-of-sight error (2-axis)")
    save(fig, os.path.join(d, "los.png"))

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, n in enumerate(yn):
        if n.endswith(".Omega") and not n.startswith("TACH"):
            a1.plot(rt, ry[:, i] * 30.0 / math.pi, lw=0.8, label=n)
    for i, n in enumerate(un):
        if n.endswith(".Tm"):
            a2.plot(rt, ru[:, i], lw=0.8, label=n)
    a1.set_ylabel("speed [rpm]"), a2.set_ylabel("torque command [N m]"), a2.set_xlabel("t [s]")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=7, ncol=4)
    a1.set_title("Reaction wheels")
    save(fig, os.path.join(d, "wheels.png"))

    fig, ax = plt.subplots(figsize=(9, 4))
    thr = [i for i, n in enumerate(un) if n.startswith("THR")]
    for i in thr:
        ax.plot(rt, ru[:, i], lw=0.8, label=un[i])
    if not thr:
        ax.text(0.5, 0.5, "no thruster", ha="center", transform=ax.transAxes)
    else:
        ax.legend(fontsize=7, ncol=6)
    ax.set_xlabel("t [s]"), ax.set_ylabel("mean thrust command [N]"), ax.grid(True, alpha=0.3)
    ax.set_title("Thruster activity")
    save(fig, os.path.join(d, "thrusters.png"))

    fig, ax = plt.subplots(figsize=(9, 4))
    fsm = [i for i, n in enumerate(un) if ".fsm_" in n]
    for i in fsm:
        ax.plot(rt, ru[:, i] * RAD2AS, lw=0.8, label=un[i])
    if not fsm:
        ax.text(0.5, 0.5, "no FSM command", ha="center", transform=ax.transAxes)
    else:
        ax.legend(fontsize=8)
    ax.set_xlabel("t [s]"), ax.set_ylabel("command [arcsec]"), ax.grid(True, alpha=0.3)
    ax.set_title("Fast steering mirror commands")
    save(fig, os.path.join(d, "fsm.png"))

    fig, ax = plt.subplots(figsize=(9, 2.5))
    ax.step(mt, ch["mission.phase"], where="post")
    ax.set_yticks(range(len(phases)))
    ax.set_yticklabels([p["name"] for p in phases])
    ax.set_xlabel("t [s]"), ax.grid(True, alpha=0.3)
    ax.set_title("Mode timeline")
    save(fig, os.path.join(d, "modes.png"))

    def fmt(v, spec="%.4g"):
        return "n/a" if v is None else spec % v

    rows = []
    for r in reqs:
        verdict = "not evaluated" if not r["evaluated"] else ("pass" if r["pass"] else "FAIL")
        rows.append([r["name"], r["phase"], r["index"], r["signal"], fmt(r["value_arcsec"]), fmt(r["bound_arcsec"]),
                     fmt(r["margin"], "%.3f"), "%.2f" % r["probability"], verdict])
    head = ["requirement", "phase", "index", "signal", "value [arcsec]", "bound [arcsec]", "margin", "P", "result"]
    prow = [[p["name"], p["controller"], fmt(p["start"], "%.1f"), fmt(p["end"], "%.1f")] for p in phases]
    science = fmt(res["science_time"], "%.1f")
    verdict = "every requirement met" if res["all_pass"] else "some requirements not met"

    md = ["# Mission report: %s" % res["scenario"], "",
          "- spacecraft spec: `%s`; scenario: `%s`" % (res["spec"], res["scenario_file"]),
          "- controller: %s; seed: %s; status: %s" % (res["controller"], seed, res["status"]),
          "- timeline %.0f s flown in %.1f s of wall time; **science time %s s**; %s" %
          (res["duration"], res["wall_time"], science, verdict), "",
          "## Compliance", "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    md += ["| " + " | ".join(r) + " |" for r in rows]
    md += ["", "## Phases", "", "| phase | controller | start [s] | end [s] |", "|---|---|---|---|"]
    md += ["| " + " | ".join(r) + " |" for r in prow]
    mg = res.get("margins", [])
    mrows = []
    for ph in sorted({x["phase"] for x in mg}, key=lambda n: [p["name"] for p in phases].index(n)):
        xs = [x for x in mg if x["phase"] == ph]
        nom = [x for x in xs if x["sample"] == 0][0]
        worst = min(xs, key=lambda x: (x["stable"], x["disk_alpha"] or 0.0))
        ok = all(x["meets_6db_30deg"] for x in xs)
        mrows.append([ph, "%d" % (len(xs) - 1), fmt(nom["gain_margin_db"], "%.1f"), fmt(nom["phase_margin_deg"], "%.1f"),
                      fmt(nom["disk_alpha"], "%.3f"), fmt(nom.get("classical_gm_down_db"), "%+.1f"),
                      fmt(nom.get("classical_gm_up_db"), "%+.1f"), fmt(nom.get("classical_pm_deg"), "%.1f"),
                      fmt(nom.get("delay_margin_s"), "%.3g"), fmt(worst["gain_margin_db"], "%.1f"),
                      fmt(worst["phase_margin_deg"], "%.1f"), fmt(worst["disk_alpha"], "%.3f"),
                      fmt(worst.get("classical_gm_down_db"), "%+.1f"), fmt(worst.get("classical_gm_up_db"), "%+.1f"),
                      fmt(worst.get("classical_pm_deg"), "%.1f"), "%d" % worst["sample"], "yes" if ok else "NO"])
    mhead = ["phase", "samples", "disk GM nominal [dB]", "disk PM nominal [deg]", "disk alpha nominal",
             "GM- nominal [dB]", "GM+ nominal [dB]", "PM nominal [deg]", "DM nominal [s]", "disk GM worst [dB]",
             "disk PM worst [deg]", "disk alpha worst", "GM- worst [dB]", "GM+ worst [dB]", "PM worst [deg]",
             "worst sample", ">= 6 dB, 30 deg (disk)"]
    mnote = ("Loop-at-a-time per body axis (the other two closed), the worst axis shown. Disk-based (balanced) "
             "gain and phase margins bound the classical ones from below: GM+ >= disk GM, -GM- >= disk GM, "
             "PM >= disk PM. GM-/GM+: the classical gain-reduction and gain-increase margins at the phase "
             "crossings nearest 1; PM, DM: the classical phase and delay margins (titop_margins_siso).")
    md += table("Controller margins (disk-based and classical, loop-at-a-time, on the LFT)", mnote, mhead, mrows)
    bg = res.get("budget", [])
    brows = []
    for b in [x for x in bg if x["sample"] == 0]:
        xs = [x for x in bg if x["requirement"] == b["requirement"] and x["evaluated"]]
        worst = max(xs, key=lambda x: x["frequency_domain_arcsec"]) if xs else None
        brows.append([b["requirement"], b["phase"], b["index"], b["signal"], fmt(b["time_domain_arcsec"]),
                      fmt(b["frequency_domain_arcsec"]), fmt(b["factor"], "%.3f"), b["worst_axis"] or "n/a",
                      fmt(worst["frequency_domain_arcsec"]) if worst and len(xs) > 1 else "n/a",
                      "%d" % (len([x for x in bg if x["requirement"] == b["requirement"]]) - 1),
                      fmt(b["bound_arcsec"])])
    bhead = ["requirement", "phase", "index", "signal", "time domain [arcsec]", "frequency domain [arcsec]", "factor",
             "axis", "frequency domain, worst sample [arcsec]", "samples", "bound [arcsec]"]
    bnote = ("Frequency-domain budget (titop_mission_budget, docs/mission.md 5.6): the closed loop of the phase's law "
             "on the LFT driven by the sensors' random noise (star tracker and FGS NEA, gyro ARW, white density and bias "
             "instability), the index's variance with its sampled weighting, times n_P(p) per axis, the Rayleigh factor "
             "for the 2-axis LOS, 1 for RPE[pooled] (a windowed RMS). Not in the budget: sensor biases and the star "
             "tracker's LFE, wheel imbalance and harmonics, friction, the array drives, environment torques, latency, "
             "and the transients the time domain sees (slew, hand-over, sloshing).")
    md += table("Time domain vs frequency-domain budget", bnote, bhead, brows)
    md += ["", "## Plots", ""] + ["### %s\n\n![%s](%s)\n" % (t, t, f) for f, t in PLOTS]
    atomic_write(os.path.join(d, "report.md"), "\n".join(md) + "\n")

    e = html.escape
    h = ["<!DOCTYPE html>", "<html><head><meta charset=\"utf-8\"><title>%s</title>" % e(res["scenario"]),
         "<style>body{font-family:sans-serif;margin:2em;background:#fff;color:#111}"
         "table{border-collapse:collapse}td,th{border:1px solid #999;padding:3px 8px}"
         ".FAIL{background:#f8d0d0}.pass{background:#d8f0d0}img{max-width:100%}</style></head><body>",
         "<h1>Mission report: %s</h1>" % e(res["scenario"]),
         "<p>spacecraft spec <code>%s</code>, scenario <code>%s</code>, controller %s, seed %s, status %s</p>" %
         (e(res["spec"]), e(res["scenario_file"]), e(res["controller"]), e(seed), e(res["status"])),
         "<p>timeline %.0f s flown in %.1f s of wall time; <b>science time <span id=\"science\">%s</span> s</b>; %s</p>" %
         (res["duration"], res["wall_time"], science, verdict),
         "<h2>Compliance</h2><table id=\"compliance\"><tr>" + "".join("<th>%s</th>" % e(x) for x in head) + "</tr>"]
    for r in rows:
        h.append("<tr class=\"%s\">" % e(r[-1].split()[0]) + "".join("<td>%s</td>" % e(x) for x in r) + "</tr>")
    h += ["</table>", "<h2>Phases</h2><table><tr><th>phase</th><th>controller</th><th>start [s]</th><th>end [s]</th></tr>"]
    h += ["<tr>" + "".join("<td>%s</td>" % e(x) for x in r) + "</tr>" for r in prow]
    if mrows:
        h += ["</table>", "<h2>Controller margins (disk-based and classical, loop-at-a-time, on the LFT)</h2>",
              "<p>%s</p><table id=\"margins\"><tr>" % e(mnote) + "".join("<th>%s</th>" % e(x) for x in mhead) + "</tr>"]
        h += ["<tr>" + "".join("<td>%s</td>" % e(x) for x in r) + "</tr>" for r in mrows]
    if brows:
        h += ["</table>", "<h2>Time domain vs frequency-domain budget</h2>",
              "<p>%s</p><table id=\"budget\"><tr>" % e(bnote) + "".join("<th>%s</th>" % e(x) for x in bhead) + "</tr>"]
        h += ["<tr>" + "".join("<td>%s</td>" % e(x) for x in r) + "</tr>" for r in brows]
    h += ["</table>", "<h2>Plots</h2>"]
    h += ["<h3>%s</h3><img src=\"%s\" alt=\"%s\">" % (e(t), e(f), e(t)) for f, t in PLOTS]
    h += ["</body></html>"]
    atomic_write(os.path.join(d, "index.html"), "\n".join(h) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
