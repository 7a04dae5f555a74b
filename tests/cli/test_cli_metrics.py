"""`titop metrics` on recorded histories (issue 9, "Library API, CLI and Python").

Oracles computed here with numpy, by the definitions of simulation.md C.2 and the order
statistic x_(ceil(p n)) for the quantile: APE of a sine plus noise, MPE and RPE[end] of 10 s
windows by cumulative sums, RPE[pooled] as numpy's standard deviation of every window, PDE of
a drift; the 2-axis angle as the norm of two channels; a .mat run file written by scipy in the
layout of `titop sim` (t, y, output_names) and a CSV. Bad input: unknown channel, non-uniform
time, missing --dt, a window longer than the record, a missing file.
Run by /usr/bin/python3 -m pytest with TITOP_CLI set (CTest cli.metrics).
"""
import math
import os
import re
import subprocess

import numpy as np
import pytest
import scipy.io

CLI = os.environ.get("TITOP_CLI", "titop")
TS, N = 0.1, 3000


def run(*args):
    return subprocess.run([CLI, "metrics", *map(str, args)], capture_output=True, text=True)


def value(out):
    m = re.search(r"-quantile ([0-9.eE+-]+)", out)
    assert m, out
    return float(m.group(1))


def quantile(x, p):
    return np.sort(np.abs(x))[math.ceil(p * x.size) - 1]


def window_means(e, m):
    c = np.concatenate([[0.0], np.cumsum(e)])
    return (c[m:] - c[:-m]) / m


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("metrics")
    rng = np.random.default_rng(3)
    t = np.arange(N) * TS
    a = 2e-6 * np.sin(2 * np.pi * t / 23.0) + 3e-7 * rng.standard_normal(N) + 1e-6 * t / t[-1]
    b = 1e-6 * np.cos(2 * np.pi * t / 41.0) + 2e-7 * rng.standard_normal(N)
    y = np.column_stack([a, b, 5 * a])
    scipy.io.savemat(d / "run.mat", {"t": t[:, None], "y": y, "output_names": "LOS.thx,LOS.thy,other"})
    with open(d / "run.csv", "w") as f:
        f.write("t,LOS.thx,LOS.thy,other\n")
        for k in range(N):
            f.write(f"{t[k]:.17g},{a[k]:.17g},{b[k]:.17g},{5 * a[k]:.17g}\n")
    return d, t, a, b


@pytest.mark.parametrize("kind", ["run.mat", "run.csv"])
def test_indices_against_definitions(files, kind):
    d, t, a, b = files
    f = d / kind
    rel = lambda got, want: abs(got - want) / want  # noqa: E731
    assert rel(value(run(f, "--signal", "LOS.thx", "--index", "APE").stdout), quantile(a, 0.95)) < 1e-6
    m = 100
    out = run(f, "--signal", "LOS.thx", "--index", "MPE", "--dt", 10, "--p", 0.9).stdout
    assert rel(value(out), quantile(window_means(a, m), 0.9)) < 1e-6
    out = run(f, "--signal", "LOS.thx", "--index", "RPE", "--dt", 10, "--rpe", "end").stdout
    assert "RPE[end]" in out
    assert rel(value(out), quantile(a[m - 1:] - window_means(a, m), 0.95)) < 1e-6
    out = run(f, "--signal", "LOS.thx", "--index", "RPE", "--dt", 10).stdout
    assert "RPE[pooled]" in out
    pooled = np.array([a[j:j + m].std() for j in range(N - m + 1)])
    assert rel(value(out), quantile(pooled, 0.95)) < 1e-6
    out = run(f, "--signal", "LOS.thx", "--index", "PDE", "--dt", 10, "--dts", 100).stdout
    wm = window_means(a, m)
    assert rel(value(out), quantile(wm[1000:] - wm[:-1000], 0.95)) < 1e-6
    # the 2-axis angle and a time window
    out = run(f, "--signal", "LOS.thx,LOS.thy", "--index", "APE", "--from", 100, "--to", 200).stdout
    sel = (t >= 100) & (t <= 200)
    assert rel(value(out), quantile(np.hypot(a[sel], b[sel]), 0.95)) < 1e-6
    # a bound
    out = run(f, "--signal", "LOS.thx", "--index", "APE", "--bound", 1e-5).stdout
    assert "PASS" in out
    assert "FAIL" in run(f, "--signal", "other", "--index", "APE", "--bound", 1e-6).stdout


def test_bad_input(files, tmp_path):
    d, t, a, b = files
    f = d / "run.mat"
    r = run(f, "--signal", "LOS.thz", "--index", "APE")
    assert r.returncode == 1 and "no channel 'LOS.thz'" in r.stderr
    r = run(f, "--signal", "LOS.thx", "--index", "RPE")
    assert r.returncode == 2 and "--dt" in r.stderr
    r = run(f, "--signal", "LOS.thx", "--index", "MPE", "--dt", 1000)
    assert r.returncode == 1 and "longer" in r.stderr, r.stderr
    r = run(tmp_path / "none.mat", "--signal", "LOS.thx", "--index", "APE")
    assert r.returncode == 1
    g = tmp_path / "jitter.csv"
    g.write_text("t,x\n0,1\n0.1,2\n0.25,3\n0.3,4\n")
    r = run(g, "--signal", "x", "--index", "APE")
    assert r.returncode == 1 and "uniformly" in r.stderr
    g.write_text("t,x\n0,1\n0.1,oops\n")
    r = run(g, "--signal", "x", "--index", "APE")
    assert r.returncode == 1 and "line 3" in r.stderr
