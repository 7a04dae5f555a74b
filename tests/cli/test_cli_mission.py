"""`titop mission` (issue 9, "What must be shown" 4, 5 and 6; docs/mission.md section 7).

The mission of tests/mission/rigid.json (a rigid bus with wheels, thrusters, a noisy star tracker
and gyro) on tests/mission/scenario_rigid.json: slew on thrusters, coarse and fine pointing on
the wheels, flown in about a second. Oracles outside titop:
- The report is complete: every image index.html references exists and is a valid, non-empty PNG
  (signature, IHDR with a non-zero size, IEND; decoded by matplotlib with more than one colour);
  report.md references the same files.
- Every compliance-table value in index.html and report.md equals results.json's (as printed),
  and results.json's values equal an independent numpy evaluation of mission.mat (read by
  scipy.io): APE the order statistic x_(ceil(p n)) of |e| over the window, RPE[pooled] the same of
  the windowed RMS, PDE of the differences of window means dts apart; and `titop metrics` on
  mission.mat gives the same numbers.
- A real browser renders the page: Debian's chromium, headless, takes a screenshot of index.html
  which is not blank (more than 1 % of the pixels not background).
- A user controller library (examples/c/pd_controller.c, reference=mission) flies the same
  mission: it tracks the guidance (the attitude error at the end below 1e-3 of the slew) and
  the report is written.
- The margins and budget tables print results.json's numbers; the classical margins there are
  bounded below by the disk-based ones; the budget's time-domain column is the compliance table's.
- Bad scenario files give exit 1 naming the culprit; usage errors exit 2.
Run by /usr/bin/python3 -m pytest with TITOP_CLI and TITOP_PD_CONTROLLER set (CTest cli.mission).
With TITOP_MISSION_SPCM=1 (the normal build, not the sanitizer one) the SPCM's short timeline
tests/mission/scenario_short.json is flown as well and its report checked the same way.
"""
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest
import scipy.io as sio

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
CLI = os.environ.get("TITOP_CLI", "titop")
PD = os.environ.get("TITOP_PD_CONTROLLER")
SPEC = os.path.join(ROOT, "tests", "mission", "rigid.json")
SCEN = os.path.join(ROOT, "tests", "mission", "scenario_rigid.json")
RAD2AS = 180.0 / math.pi * 3600.0
PNGS = ["attitude.png", "los.png", "wheels.png", "thrusters.png", "fsm.png", "modes.png"]


def run(*args, check=True):
    p = subprocess.run([CLI] + list(args), capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError("titop %s: exit %d\n%s\n%s" % (" ".join(args), p.returncode, p.stdout, p.stderr))
    return p


def fly(tmp, spec=SPEC, scen=SCEN, *extra):
    out = str(tmp)
    run("mission", spec, "--scenario", scen, "-o", out, "--quiet", *extra)
    return out


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    return fly(tmp_path_factory.mktemp("mission") / "rep", SPEC, SCEN, "--seed", "5")


def png_ok(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    w, h = struct.unpack(">II", data[16:24])
    assert data[12:16] == b"IHDR" and w > 0 and h > 0, path
    assert data[-8:-4] == b"IEND", path
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    img = mpimg.imread(path)
    assert img.size > 0 and np.ptp(img[..., :3]) > 0, "%s is a single colour" % path
    return img


def check_complete(d):
    html = open(os.path.join(d, "index.html")).read()
    md = open(os.path.join(d, "report.md")).read()
    imgs = re.findall(r'<img src="([^"]+)"', html)
    assert sorted(imgs) == sorted(PNGS)
    assert sorted(re.findall(r"\]\(([^)]+\.png)\)", md)) == sorted(PNGS)
    for f in imgs:
        png_ok(os.path.join(d, f))
    return html, md


def test_report_complete(report):
    check_complete(report)
    for f in ("run.mat", "mission.mat", "results.json"):
        assert os.path.getsize(os.path.join(report, f)) > 0


def fmt(v, spec="%.4g"):
    return "n/a" if v is None else spec % v


def test_tables_equal_results(report):
    res = json.load(open(os.path.join(report, "results.json")))
    html, md = check_complete(report)
    rows = re.findall(r"<tr class=\"[^\"]*\">(.*?)</tr>", html)
    assert len(rows) == len(res["requirements"])
    for r, row in zip(res["requirements"], rows):
        cells = re.findall(r"<td>(.*?)</td>", row)
        assert cells[0] == r["name"] and cells[2] == r["index"]
        assert cells[4] == fmt(r["value_arcsec"]) and cells[5] == fmt(r["bound_arcsec"])
        assert cells[6] == fmt(r["margin"], "%.3f")
        assert cells[8] == ("pass" if r["pass"] else "FAIL") if r["evaluated"] else cells[8] == "not evaluated"
        assert "| %s | %s | %s |" % (r["name"], r["phase"], r["index"]) in md
        assert "| %s | %s |" % (fmt(r["value_arcsec"]), fmt(r["bound_arcsec"])) in md
    assert re.search(r'<span id="science">%s</span>' % re.escape(fmt(res["science_time"], "%.1f")), html)


def test_margins_and_budget_tables(report):
    """results.json's classical margins are bounded below by the disk-based ones; the report's margins
    and budget tables print results.json's numbers; each budget row's time-domain value is the
    compliance table's."""
    res = json.load(open(os.path.join(report, "results.json")))
    html, md = check_complete(report)
    for m in res["margins"]:
        assert m["stable"]
        assert m["classical_gm_up_db"] >= m["gain_margin_db"] and -m["classical_gm_down_db"] >= m["gain_margin_db"]
        assert m["classical_pm_deg"] >= m["phase_margin_deg"] and m["delay_margin_s"] > 0
    assert "Controller margins (disk-based and classical" in md and "bound the classical ones from below" in md
    reqs = {r["name"]: r for r in res["requirements"]}
    nominal = [b for b in res["budget"] if b["sample"] == 0]
    assert sorted(b["requirement"] for b in nominal) == ["APE2", "APE3", "PDE3", "RPE2"]  # the wheel phases'
    table = html.split('<table id="budget">')[1].split("</table>")[0]
    rows = re.findall(r"<tr>(.*?)</tr>", table)[1:]  # after the header
    assert len(rows) == len(nominal)
    for b, row in zip(nominal, rows):
        cells = re.findall(r"<td>(.*?)</td>", row)
        assert b["evaluated"] and b["frequency_domain_arcsec"] > 0
        assert b["time_domain_arcsec"] == reqs[b["requirement"]]["value_arcsec"]
        assert cells[0] == b["requirement"] and cells[4] == fmt(b["time_domain_arcsec"])
        assert cells[5] == fmt(b["frequency_domain_arcsec"]) and cells[10] == fmt(b["bound_arcsec"])
        assert "| %s | %s |" % (fmt(b["time_domain_arcsec"]), fmt(b["frequency_domain_arcsec"])) in md
    assert "Time domain vs frequency-domain budget" in md


def order_stat(x, p):
    x = np.sort(np.abs(np.asarray(x)))
    return x[max(1, math.ceil(p * len(x))) - 1]


def window_means(e, n):
    c = np.concatenate([[0.0], np.cumsum(e)])
    return (c[n:] - c[:-n]) / n


def independent(r, t, e, ts):
    """The requirement's statistic from the samples of its window (numpy, simulation.md C.2)."""
    sel = (t >= r["t0"] - 1e-6 * ts) & (t < r["t1"] - 1e-6 * ts)
    e = e[sel]
    n = int(round(r["dt"] / ts))
    if r["index"] == "APE":
        return order_stat(e, r["probability"]), int(sel.sum())
    if r["index"] == "RPE[pooled]":
        m = window_means(e, n)
        m2 = window_means(e * e, n)
        rms = np.sqrt(np.maximum(m2 - m * m, 0.0))
        return order_stat(rms, r["probability"]), int(sel.sum())
    if r["index"] == "PDE":
        ns = int(round(r["dts"] / ts))
        m = window_means(e, n)
        return order_stat(m[ns:] - m[:-ns], r["probability"]), int(sel.sum())
    raise AssertionError(r["index"])


def test_values_independent(report):
    res = json.load(open(os.path.join(report, "results.json")))
    mat = sio.loadmat(os.path.join(report, "mission.mat"))
    t = mat["t"].ravel()
    names = str(mat["output_names"][0]).split(",")
    y = mat["y"].reshape(len(t), -1)
    ts = t[1] - t[0]
    scen = json.load(open(SCEN))
    axes = {q["name"]: q["axes"] for q in scen["requirements"]}
    worst = 0.0
    for r in res["requirements"]:
        assert r["evaluated"], r["name"]
        vals = []
        for a in axes[r["name"]]:
            v, n = independent(r, t, y[:, names.index("att." + a)], ts)
            assert n == r["samples"]
            vals.append(v)
        ref = max(vals)
        worst = max(worst, abs(r["value"] - ref) / ref)
        # and titop metrics on the same file, same window (--to inclusive: half a sample before t1)
        if r["index"] in ("APE", "RPE[pooled]"):
            a = axes[r["name"]][int(np.argmax(vals))]
            args = ["metrics", os.path.join(report, "mission.mat"), "--signal", "att." + a,
                    "--index", r["index"][:3], "--p", str(r["probability"]),
                    "--from", repr(r["t0"] - 1e-6 * ts), "--to", repr(r["t1"] - 0.5 * ts)]
            if r["index"].startswith("RPE"):
                args += ["--dt", repr(r["dt"]), "--rpe", "pooled"]
            out = run(*args).stdout
            got = [float(x) for x in re.findall(r"quantile ([-+0-9.eE]+)", out)]
            assert got, out
            assert abs(got[0] - r["value"]) <= 1e-8 * r["value"], (out, r)  # printed to 9 digits
    print("results.json vs numpy on mission.mat: worst relative difference %.2e" % worst)
    assert worst < 1e-9


def test_browser_renders(report, tmp_path):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    assert chromium, "chromium is not installed (scripts/install-deps.sh installs it)"
    shot = str(tmp_path / "shot.png")
    p = subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                        "--hide-scrollbars", "--window-size=1200,2400", "--screenshot=" + shot,
                        "file://" + os.path.abspath(os.path.join(report, "index.html"))],
                       capture_output=True, text=True, timeout=120, env=dict(os.environ, HOME=str(tmp_path)))
    assert os.path.exists(shot), p.stderr
    img = png_ok(shot)[..., :3]
    ink = np.mean(np.any(np.abs(img - img[0, 0]) > 0.05, axis=-1))
    print("chromium screenshot %dx%d: %.1f %% of the pixels not background" % (img.shape[1], img.shape[0], 100 * ink))
    assert ink > 0.01


def test_user_controller(tmp_path):
    assert PD, "TITOP_PD_CONTROLLER is not set (the example library examples/c/pd_controller.c)"
    b = math.atan(math.sqrt(2.0))
    wheels = " ".join("wheel=rw%d.Tm:%.17g,%.17g,%.17g" % (k + 1, math.sin(b) * math.cos(math.radians(45 + 90 * k)),
                                                           math.sin(b) * math.sin(math.radians(45 + 90 * k)), math.cos(b))
                      for k in range(4))
    mount = "mount=%.17g,0,%.17g,0" % (math.cos(math.radians(-15)), math.sin(math.radians(-15)))
    # wn = 0.3 rad/s, zeta = 0.8 on J_xx = 300 kg m^2
    ctl = "reference=mission gyro=GYR kp=27 kd=144 %s %s" % (mount, wheels)
    d = fly(tmp_path / "user", SPEC, SCEN, "--controller", PD, "--controller-args", ctl)
    res = json.load(open(os.path.join(d, "results.json")))
    assert res["controller"] == PD and res["status"] == "ok"
    check_complete(d)
    mat = sio.loadmat(os.path.join(d, "mission.mat"))
    names = str(mat["output_names"][0]).split(",")
    y = mat["y"].reshape(len(mat["t"].ravel()), -1)
    err = np.max(np.abs(y[-50:, [names.index("att." + a) for a in "xyz"]]))
    print("user controller: final attitude error %.3g arcsec (slew 3600 arcsec)" % (err * RAD2AS))
    assert err < 1e-3 * math.radians(1.0)
    run_ = sio.loadmat(os.path.join(d, "run.mat"))
    un = str(run_["input_names"][0]).split(",")
    u = run_["u"].reshape(len(run_["t"].ravel()), -1)
    assert np.max(np.abs(u[:, un.index("rw1.Tm")])) > 0


def test_bad_scenarios(tmp_path):
    base = json.load(open(SCEN))
    cases = [("phase", lambda s: s["requirements"][0].update(phase="cruise"), "cruise"),
             ("duration", lambda s: s.update(duration=-5), "duration"),
             ("window", lambda s: s["requirements"][0].update(length=500), "requirements[0]")]
    for name, edit, needle in cases:
        s = json.loads(json.dumps(base))
        edit(s)
        s["spec"] = SPEC
        path = tmp_path / ("bad_%s.json" % name)
        path.write_text(json.dumps(s))
        p = run("mission", SPEC, "--scenario", str(path), "-o", str(tmp_path / name), check=False)
        assert p.returncode == 1 and needle in p.stderr, (name, p.stderr)
    assert run("mission", SPEC, "-o", str(tmp_path / "x"), check=False).returncode == 2
    assert run("mission", SPEC, "--scenario", SCEN, check=False).returncode == 2


@pytest.mark.skipif(os.environ.get("TITOP_MISSION_SPCM") != "1", reason="the SPCM timeline runs in the normal build only")
def test_spcm_short(tmp_path):
    d = fly(tmp_path / "spcm", os.path.join(ROOT, "data", "spcm.json"),
            os.path.join(ROOT, "tests", "mission", "scenario_short.json"), "--margins", "2")
    check_complete(d)
    res = json.load(open(os.path.join(d, "results.json")))
    assert [p["name"] for p in res["phases"]] == ["slew", "coarse", "fine"]
    assert all(p["start"] is not None for p in res["phases"])
    # the margins table: the two wheel phases, nominal and 2 samples each
    assert sorted({m["phase"] for m in res["margins"]}) == ["coarse", "fine"] and len(res["margins"]) == 6
    assert "Controller margins" in open(os.path.join(d, "report.md")).read()


def test_sim_scenario(tmp_path, report):
    """`titop sim --scenario`: the same timeline through the simulator's command; its histories are the
    mission's (same seed, same commands), the thrusters act only in the slew, the wheels only after."""
    out = str(tmp_path / "run.mat")
    run("sim", SPEC, "--scenario", SCEN, "--seed", "5", "-o", out, "--quiet")
    a, b = sio.loadmat(out), sio.loadmat(os.path.join(report, "run.mat"))
    assert np.array_equal(a["t"], b["t"]) and np.array_equal(a["y"], b["y"]) and np.array_equal(a["u"], b["u"])
    assert a["x"].shape[0] == len(a["t"].ravel())
    res = json.load(open(os.path.join(report, "results.json")))
    t_sw = res["phases"][1]["start"]
    t = a["t"].ravel()
    un = str(a["input_names"][0]).split(",")
    thr = np.abs(a["u"][:, [i for i, n in enumerate(un) if n.startswith("THR")]]).max(axis=1)
    rw = np.abs(a["u"][:, [i for i, n in enumerate(un) if n.endswith(".Tm")]]).max(axis=1)
    assert thr[t < t_sw - 1e-9].max() > 0 and thr[t >= t_sw - 1e-9].max() == 0
    assert rw[t < t_sw - 1e-9].max() == 0 and rw[t >= t_sw - 1e-9].max() > 0
    assert run("sim", SPEC, "--scenario", SCEN, "--duration", "5", "-o", out, check=False).returncode == 2
