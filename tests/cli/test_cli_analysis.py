"""The analysis verbs of the titop command (issue 7): freq, norm, margins, reduce, mu.

Every model is written by scipy.io.savemat as plain A B C D (or, for mu, as the Ap Bp Cp Dp nw
blk of docs/io.md section 1), so the file reader's [io-read-2] path is exercised too. Oracles,
all independent of titop:
  - the Octave control package's documented values (../shared/data/README.md and issue 7):
    sigma of the 2x2 example at w = 2, 3, 4; H2 0.7071 and Hinf 1 of ss(-1,1,1,0); gain margin
    2.50 at 3.32 rad/s and phase margin 35.43 deg at 2.06 rad/s of 24/(s^3+6s^2+11s+6);
  - numpy dense solves of C (jwI - A)^-1 B + D, their SVDs, and dense sweeps refined by
    golden-section search (H-infinity norms, disk margins, balanced-truncation errors);
  - closed forms: the gain margin of the third-order loop (w^2 = 11, L = -0.4), its phase
    margin from the roots of |den(jw)|^2 = 24^2, H2 = 1/sqrt(2);
  - scipy.linalg Lyapunov solves for the Hankel singular values;
  - a parameter sweep of the closed-loop eigenvalues for mu of a one-parameter LFT.
Bad input: exit 1 and the culprit in stderr; usage errors exit 2; failed runs leave no file.
Run by /usr/bin/python3 -m pytest with TITOP_CLI set (CTest cli.analysis).
"""
import csv
import io
import math
import os
import re
import subprocess

import numpy as np
import pytest
import scipy.io as sio
import scipy.linalg as sla
import scipy.signal as ssig

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
CLI = os.environ.get("TITOP_CLI", "titop")


def run(*args, code=0):
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    assert r.returncode == code, (args, r.returncode, r.stdout, r.stderr)
    return r


def names(prefix, n):
    cell = np.empty((n, 1), dtype=object)
    for i in range(n):
        cell[i, 0] = f"{prefix}{i + 1}"
    return cell


def save_ss(path, a, b, c, d, inames=None, onames=None):
    v = {"A": np.atleast_2d(a).astype(float), "B": np.atleast_2d(b).astype(float),
         "C": np.atleast_2d(c).astype(float), "D": np.atleast_2d(d).astype(float)}
    if inames is not None:
        v["InputName"] = inames
    if onames is not None:
        v["OutputName"] = onames
    sio.savemat(str(path), v)
    return str(path)


def resp(a, b, c, d, w):
    """G(jw) by a dense complex solve (the oracle)."""
    n = a.shape[0]
    return c @ np.linalg.solve(1j * w * np.eye(n) - a, b.astype(complex)) + d


def resp_grid(a, b, c, d, w):
    """G(jw_k) for every w_k at once: stacked dense solves (the oracle, vectorised)."""
    n = a.shape[0]
    s = 1j * np.asarray(w, dtype=float)[:, None, None] * np.eye(n) - a
    return c @ np.linalg.solve(s, np.broadcast_to(b.astype(complex), (len(w),) + b.shape)) + d


def sigma_max(a, b, c, d, w):
    return np.linalg.svd(resp(a, b, c, d, w), compute_uv=False)[0]


def sigma_max_grid(a, b, c, d, w):
    return np.linalg.svd(resp_grid(a, b, c, d, w), compute_uv=False)[:, 0]


def golden_max(f, lo, hi, iters=80):
    g = (math.sqrt(5) - 1) / 2
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = f(x1), f(x2)
    for _ in range(iters):
        if f1 > f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - g * (hi - lo)
            f1 = f(x1)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + g * (hi - lo)
            f2 = f(x2)
    return max(f1, f2)


def sweep_peak(f, w, fgrid=None):
    """max of f over the grid w (fgrid: f of the whole grid at once), refined by golden section
    around the best grid point."""
    vals = fgrid(w) if fgrid else np.array([f(x) for x in w])
    k = int(np.argmax(vals))
    lo, hi = w[max(k - 1, 0)], w[min(k + 1, len(w) - 1)]
    return max(vals[k], golden_max(f, lo, hi))


def read_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def random_stable(rng, n, m, p):
    """A random stable system with well separated, moderately damped poles."""
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    lam = -rng.uniform(0.2, 5.0, n)
    a = q @ np.diag(lam) @ q.T + 0.3 * (q @ np.triu(rng.standard_normal((n, n)), 1) @ q.T)
    return a, rng.standard_normal((n, m)), rng.standard_normal((p, n)), rng.standard_normal((p, m))


def flexible(wn, zeta, gains):
    """Modal model: modes wn, damping zeta, force input, position output."""
    n = len(wn)
    a = np.zeros((2 * n, 2 * n))
    for k, (w, z) in enumerate(zip(wn, zeta)):
        a[2 * k:2 * k + 2, 2 * k:2 * k + 2] = [[0, 1], [-w * w, -2 * z * w]]
    b = np.zeros((2 * n, 1))
    c = np.zeros((1, 2 * n))
    for k, g in enumerate(gains):
        b[2 * k + 1, 0], c[0, 2 * k] = g, g
    return a, b, c, np.zeros((1, 1))


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("analysis")


@pytest.fixture(scope="module")
def ex2(work):
    """The Octave sigma example (../shared/data/README.md)."""
    a, b = np.array([[1., 2], [3, 4]]), np.array([[5., 6], [7, 8]])
    c, d = np.array([[4., 3], [2, 1]]), np.array([[8., 7], [6, 5]])
    return save_ss(work / "ex2.mat", a, b, c, d), (a, b, c, d)


@pytest.fixture(scope="module")
def third(work):
    """24/(s^3 + 6 s^2 + 11 s + 6): Octave's margin example."""
    a, b, c, d = ssig.tf2ss([24.0], [1.0, 6, 11, 6])
    return save_ss(work / "third.mat", a, b, c, d), (a, b, c, d)


# ---- freq ------------------------------------------------------------------------------

def test_sigma_octave_example(ex2):
    path, (a, b, c, d) = ex2
    head, t = read_csv(run("freq", path, "--w", "2:4:3").stdout)  # no -o: the CSV on stdout
    assert head == ["w_rad_s", "sigma1", "sigma2"]
    assert np.array_equal(t[:, 0], [2, 3, 4])
    octave = np.array([[7.9176, 8.6275, 9.4393], [0.6985, 0.6086, 0.5195]]).T  # 4 decimals documented
    assert np.max(np.abs(t[:, 1:] - octave)) < 0.6e-4
    dense = np.array([np.linalg.svd(resp(a, b, c, d, w), compute_uv=False) for w in (2, 3, 4)])
    assert np.max(np.abs(t[:, 1:] - dense) / dense) < 1e-12


def test_freq_mag_phase_random(work):
    rng = np.random.default_rng(7)
    a, b, c, d = random_stable(rng, 40, 3, 2)
    path = save_ss(work / "rand.mat", a, b, c, d, names("in", 3), names("out", 2))
    out = work / "resp.csv"
    r = run("freq", path, "--from", "in3,1", "--to", "out*", "--w", "0.01:100:60", "--log", "--mag", "--phase",
            "-o", out)
    assert "wrote" in r.stdout and "40 states" in r.stdout
    head, t = read_csv(out.read_text())
    # pairs in column-major order of the selection: inputs [in3, in1], outputs [out1, out2]
    pairs = [(j, i) for j in (2, 0) for i in (0, 1)]
    assert head[0] == "w_rad_s" and head[1:3] == ["mag:in3->out1", "phase_deg:in3->out1"]
    assert len(head) == 1 + 2 * len(pairs)
    assert np.allclose(t[:, 0], np.geomspace(0.01, 100, 60), rtol=1e-14, atol=0)
    g = resp_grid(a, b, c, d, t[:, 0])
    for k, (j, i) in enumerate(pairs):
        ref = g[:, i, j]
        assert np.max(np.abs(t[:, 1 + 2 * k] - np.abs(ref)) / np.abs(ref)) < 1e-10
        dphi = (t[:, 2 + 2 * k] - np.degrees(np.angle(ref)) + 180) % 360 - 180
        assert np.max(np.abs(dphi)) < 1e-8


def test_freq_png(work, ex2):
    path, _ = ex2
    d = work / "png"
    d.mkdir()
    r = run("freq", path, "--w", "0.1:100:50", "--log", "-o", d / "s.csv", "--png", d / "s.png")
    assert (d / "s.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "wrote" in r.stdout
    run("freq", path, "--w", "0.1:100:20", "--log", "--png", d / "only.png")  # the CSV only feeds the plot
    assert sorted(os.listdir(d)) == ["only.png", "s.csv", "s.png"]


def test_freq_csv_quoting(work):
    """Channel names holding a comma or a quote are quoted as RFC 4180 in the CSV header."""
    onames = np.empty((2, 1), dtype=object)
    onames[0, 0], onames[1, 0] = "a,b", 'say "x"'
    path = save_ss(work / "quote.mat", -np.eye(2), np.eye(2)[:, :1], np.eye(2), np.zeros((2, 1)), onames=onames)
    head, t = read_csv(run("freq", path, "--to", "2,1", "--w", "1:2:2", "--mag").stdout)
    assert head == ["w_rad_s", 'mag:u1->say "x"', "mag:u1->a,b"]
    assert np.all(t[:, 1] == 0) and np.allclose(t[:, 2], 1 / np.hypot(1, t[:, 0]), rtol=1e-14, atol=0)


def test_freq_spcm(work):
    """The real model: wheel torques -> star-tracker attitude, against a dense solve of the
    nominal A B C D that `titop build` exports (the same spec, the same default reduction)."""
    spec = os.path.join(ROOT, "data", "spcm.json")
    mat = work / "spcm.mat"
    run("build", spec, "-o", mat, "--quiet")
    out = work / "spcm_sigma.csv"
    run("freq", spec, "--from", "rw*.Tm", "--to", "STR.thx,STR.thy,STR.thz", "--w", "0.01:1000:200", "--log",
        "-o", out)
    head, t = read_csv(out.read_text())
    assert head == ["w_rad_s", "sigma1", "sigma2", "sigma3"]
    m = sio.loadmat(str(mat), uint16_codec="utf-16-le")
    inn = [str(x[0]) for x in m["InputName"].ravel()]
    outn = [str(x[0]) for x in m["OutputName"].ravel()]
    ii = [inn.index(f"rw{k}.Tm") for k in (1, 2, 3, 4)]
    oi = [outn.index(f"STR.th{x}") for x in "xyz"]
    a, b, c, d = m["A"], m["B"][:, ii], m["C"][oi, :], m["D"][np.ix_(oi, ii)]
    s = np.linalg.svd(resp_grid(a, b, c, d, t[:, 0]), compute_uv=False)
    worst = np.max(np.max(np.abs(t[:, 1:] - s), axis=1) / s[:, 0])
    assert worst < 1e-8, worst  # measured 1.5e-11: lightly damped modes, condition ~1e3 of the solves


# ---- norm ------------------------------------------------------------------------------

def parse_norms(text):
    out = {}
    for line in text.splitlines():
        f = line.split()
        out[f[0]] = (float(f[1]), float(f[3]) if len(f) > 3 else None)
    return out


def test_norms_octave(work):
    path = save_ss(work / "first.mat", -1, 1, 1, 0)
    n = parse_norms(run("norm", path, "--h2", "--hinf", "--linf").stdout)
    assert abs(n["h2"][0] - 0.7071) < 0.5e-4 and abs(n["h2"][0] - 1 / math.sqrt(2)) < 1e-14
    assert abs(n["hinf"][0] - 1) < 1e-12 and n["hinf"][1] == 0
    assert n["linf"][0] == n["hinf"][0]


def test_hinf_linf_dense_sweep(work):
    rng = np.random.default_rng(11)
    a, b, c, d = flexible([1.0, 3.7, 9.0], [0.01, 0.02, 0.005], [1.0, 0.7, 0.4])
    path = save_ss(work / "flex.mat", a, b, c, d)
    gamma, wp = parse_norms(run("norm", path, "--hinf").stdout)["hinf"]
    ref = sweep_peak(lambda w: sigma_max(a, b, c, d, w), np.geomspace(0.1, 100, 4000),
                     lambda w: sigma_max_grid(a, b, c, d, w))
    assert ref <= gamma * (1 + 1e-9) and gamma <= ref * (1 + 1e-6)
    assert abs(wp - 1.0) < 1e-2
    # an unstable system: L-infinity only
    au = np.diag([0.5, -2.0]) + np.array([[0, 1.0], [0, 0]])
    bu, cu, du = rng.standard_normal((2, 2)), rng.standard_normal((2, 2)), 0.1 * rng.standard_normal((2, 2))
    pu = save_ss(work / "unstable.mat", au, bu, cu, du)
    lval, _ = parse_norms(run("norm", pu, "--linf").stdout)["linf"]
    ref = sweep_peak(lambda w: sigma_max(au, bu, cu, du, w), np.concatenate([[0.0], np.geomspace(1e-3, 1e3, 3000)]),
                     lambda w: sigma_max_grid(au, bu, cu, du, w))
    assert ref <= lval * (1 + 1e-9) and lval <= ref * (1 + 1e-6)
    r = run("norm", pu, "--hinf", code=1)
    assert "unstable.mat" in r.stderr and "stable" in r.stderr


# ---- margins ---------------------------------------------------------------------------

def margin_values(text):
    gm = re.search(r"gain margin: (\S+) \(.*\) at (\S+) rad/s", text)
    pm = re.search(r"phase margin: (\S+) deg at (\S+) rad/s", text)
    dm = re.search(r"delay margin: (\S+) s at (\S+) rad/s", text)
    return [tuple(map(float, m.groups())) for m in (gm, pm, dm)]


def test_margins_octave(third):
    path, _ = third
    r = run("margins", path)
    assert "closed loop: stable" in r.stdout
    (gm, wgm), (pm, wpm), (dm, wdm) = margin_values(r.stdout)
    # Octave documented values (3 significant digits)
    assert abs(gm - 2.50) < 0.005 and abs(wgm - 3.32) < 0.005
    assert abs(pm - 35.43) < 0.005 and abs(wpm - 2.06) < 0.005
    # closed forms: Im den(jw) = 11 w - w^3 = 0 -> w^2 = 11, L = 24/(6 - 66) = -0.4
    assert abs(gm - 2.5) < 1e-9 and abs(wgm - math.sqrt(11)) < 1e-9
    # |den(jw)|^2 = (6 - 6 w^2)^2 + (11 w - w^3)^2 = 576: a cubic in x = w^2
    x = [r_.real for r_ in np.roots([1, 14, 49, 36 - 576]) if abs(r_.imag) < 1e-12 and r_.real > 0][0]
    w0 = math.sqrt(x)
    den = complex(6 - 6 * x, 11 * w0 - w0 ** 3)
    pm0 = math.degrees(math.pi + np.angle(24 / den))
    assert abs(wpm - w0) < 1e-9 and abs(pm - pm0) < 1e-8
    assert abs(dm - math.radians(pm0) / w0) < 1e-9 and wdm == wpm


def test_margins_loop_selection(work, third):
    _, (a, b, c, d) = third
    # the loop sits at input 2 -> output 1 of a 2x2 block-diagonal model
    z = np.zeros((3, 3))
    a2 = np.block([[a, z], [z, -2 * np.eye(3)]])
    b2 = np.block([[np.zeros((3, 1)), b], [np.ones((3, 1)), np.zeros((3, 1))]])
    c2 = np.block([[c, np.zeros((1, 3))], [np.zeros((1, 3)), np.ones((1, 3))]])
    path = save_ss(work / "two.mat", a2, b2, c2, np.zeros((2, 2)), names("u", 2), names("y", 2))
    by_name = margin_values(run("margins", path, "--loop", "u2,y1").stdout)
    by_index = margin_values(run("margins", path, "--loop", "2,1").stdout)
    assert by_name == by_index
    assert abs(by_name[0][0] - 2.5) < 1e-9
    r = run("margins", path, code=1)
    assert "--loop" in r.stderr


def disk_alpha(a, b, c, d, sigma=0.0):
    """Loop-at-a-time disk margin of a SISO L: 1 / sup |S + (sigma - 1)/2| by a dense sweep."""
    def f(w):
        l = resp(a, b, c, d, w)[0, 0]
        return abs(1 / (1 + l) + (sigma - 1) / 2)

    def fgrid(w):
        return np.abs(1 / (1 + resp_grid(a, b, c, d, w)[:, 0, 0]) + (sigma - 1) / 2)
    return 1 / max(sweep_peak(f, np.geomspace(1e-3, 1e3, 4000), fgrid), f(0.0))


def test_disk_margins(work, third):
    path, (a, b, c, d) = third
    r = run("margins", path, "--disk")
    alphas = [float(x) for x in re.findall(r"alpha (\S+)  gain", r.stdout)]
    ref = disk_alpha(a, b, c, d)
    assert abs(alphas[0] - ref) < 1e-6 * ref
    # disk-based margins of a balanced disk (skew 0): [(2 - a)/(2 + a), (2 + a)/(2 - a)], 2 atan(a/2)
    gm = re.search(r"gain margin \[(\S+), (\S+)\].*phase margin (\S+) deg", r.stdout).groups()
    al = alphas[0]
    assert abs(float(gm[0]) - (2 - al) / (2 + al)) < 1e-8 and abs(float(gm[1]) - (2 + al) / (2 - al)) < 1e-8
    assert abs(float(gm[2]) - math.degrees(2 * math.atan(al / 2))) < 1e-6
    # two decoupled loops: the multi-loop margin is the smaller loop margin
    a1, b1, c1, d1 = ssig.tf2ss([2.0], [1.0, 1.0, 1.0])
    z = np.zeros((3, 2))
    la = np.block([[a, z], [z.T, a1]])
    lb = np.block([[b, np.zeros((3, 1))], [np.zeros((2, 1)), b1]])
    lc = np.block([[c, np.zeros((1, 2))], [np.zeros((1, 3)), c1]])
    pth = save_ss(work / "diag.mat", la, lb, lc, np.zeros((2, 2)))
    r = run("margins", pth, "--disk")
    got = [float(x) for x in re.findall(r"alpha (\S+)  gain", r.stdout)]
    ref2 = disk_alpha(a1, b1, c1, d1)
    assert abs(got[0] - ref) < 1e-6 * ref and abs(got[1] - ref2) < 1e-6 * ref2
    assert abs(got[2] - min(ref, ref2)) < 1e-4 * min(ref, ref2)


# ---- reduce ----------------------------------------------------------------------------

def test_reduce_bt(work):
    rng = np.random.default_rng(3)
    a, b, c, d = random_stable(rng, 12, 2, 2)
    path = save_ss(work / "big.mat", a, b, c, d)
    small = work / "small.mat"
    r = run("reduce", path, "--order", "4", "-o", small)
    hsv = [float(x) for x in re.findall(r"^\s+\d+ [* ] (\S+)$", r.stdout, re.M)]
    p = sla.solve_continuous_lyapunov(a, -b @ b.T)
    q = sla.solve_continuous_lyapunov(a.T, -c.T @ c)
    ref = np.sort(np.sqrt(np.abs(np.linalg.eigvals(p @ q))))[::-1]
    assert len(hsv) == 12 and np.max(np.abs(np.array(hsv) - ref)) < 1e-8 * ref[0]
    bound = float(re.search(r"<= (\S+) \(twice", r.stdout).group(1))
    assert abs(bound - 2 * ref[4:].sum()) < 1e-8 * ref[0]
    m = sio.loadmat(str(small))
    ar, br, cr, dr = m["A"], m["B"], m["C"], m["D"]
    assert ar.shape == (4, 4) and np.array_equal(dr, d)
    err = lambda w: np.linalg.svd(resp(a, b, c, d, w) - resp(ar, br, cr, dr, w), compute_uv=False)[0]
    err_grid = lambda w: np.linalg.svd(resp_grid(a, b, c, d, w) - resp_grid(ar, br, cr, dr, w), compute_uv=False)[:, 0]
    e = max(sweep_peak(err, np.geomspace(1e-3, 1e3, 3000), err_grid), err(0.0))
    assert ref[4] * (1 - 1e-6) <= e <= bound * (1 + 1e-9)
    r = run("reduce", path, "--tol", ref[6] * 1.0001, "--balfree")
    assert "12 -> 6" in r.stdout


def test_reduce_modal_minreal(work):
    a, b, c, d = flexible([1.0, 4.0, 20.0], [0.01, 0.02, 0.01], [1.0, 1.0, 1.0])
    path = save_ss(work / "modes.mat", a, b, c, d)
    out = work / "modal.mat"
    run("reduce", path, "--method", "modal", "--order", "4", "-o", out, "--dc")
    m = sio.loadmat(str(out))
    kept = np.sort(np.abs(np.linalg.eigvals(m["A"])))
    assert np.allclose(kept, [1, 1, 4, 4], rtol=1e-12)
    g0 = resp(a, b, c, d, 0.0)
    assert abs(resp(m["A"], m["B"], m["C"], m["D"], 0.0) - g0)[0, 0] < 1e-12 * abs(g0[0, 0])  # --dc: G(0) kept
    r = run("reduce", path, "--method", "modal", "--order", "3", code=1)
    assert "--order 3" in r.stderr and "2 and 4" in r.stderr
    # minreal: an unobservable and an uncontrollable state added
    an = sla.block_diag(a, -1.0, -2.0)
    bn = np.vstack([b, [[1.0]], [[0.0]]])
    cn = np.hstack([c, [[0.0, 1.0]]])
    pn = save_ss(work / "nonmin.mat", an, bn, cn, d)
    out = work / "min.mat"
    r = run("reduce", pn, "--method", "minreal", "-o", out)
    assert "8 -> 6" in r.stdout
    m = sio.loadmat(str(out))
    for w in (0.3, 1.0, 7.0):
        assert abs(resp(m["A"], m["B"], m["C"], m["D"], w) - resp(an, bn, cn, d, w))[0, 0] < 1e-9


# ---- mu --------------------------------------------------------------------------------

K, C0, H = 4.0, 0.4, 0.5  # x'' + c x' + k x = u, c in [C0 - H, C0 + H]: unstable where c <= 0


def save_msd(path, c0=C0):
    """The one-parameter LFT: w = d z with z = x', x'' = -k x - c0 x' - H w + u (docs/io.md section 1)."""
    blk = {"name": "c", "kind": "uncertain", "reps": 1.0, "nominal": c0, "lo": c0 - H, "hi": c0 + H,
           "center": c0, "halfwidth": H, "unit": "N s/m", "offset": 1.0, "dist": "uniform", "sigma": 0.0}
    sio.savemat(str(path), {"Ap": np.array([[0, 1], [-K, -c0]]), "Bp": np.array([[0.0, 0], [-H, 1]]),
                            "Cp": np.array([[0.0, 1], [1, 0]]), "Dp": np.zeros((2, 2)), "nw": 1.0, "blk": blk})
    return str(path)


def test_mu_one_parameter(work):
    path = save_msd(work / "msd.mat")
    out = work / "mu.csv"
    r = run("mu", path, "--w", "0.1:10:41", "--log", "-o", out)
    # the oracle: the smallest |d| making A(d) = [0 1; -k -(c0 + H d)] unstable, by a sweep and bisection
    unstable = lambda dd: np.max(np.linalg.eigvals(np.array([[0, 1], [-K, -(C0 + H * dd)]])).real) >= 0
    grid = np.linspace(0, 3, 3001)
    hit = next(x for x in grid if unstable(-x) or unstable(x))
    lo, hi = hit - grid[1], hit
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if unstable(-mid) or unstable(mid) else (mid, hi)
    radius = hi
    km = re.search(r"robust stability margin: (\S+) <= k_m <= (\S+)", r.stdout).groups()
    assert float(km[0]) <= radius * (1 + 1e-6) and float(km[1]) >= radius * (1 - 1e-6)
    assert abs(float(km[0]) - radius) < 1e-4 * radius
    wcrit = float(re.search(r"destabilising parameters \(at (\S+) rad/s\)", r.stdout).group(1))
    assert abs(wcrit - math.sqrt(K)) < 1e-4
    cval = float(re.search(r"^\s+c\s+(\S+)", r.stdout, re.M).group(1))
    assert abs(cval) < 1e-6  # the destabilising damping is 0
    head, t = read_csv(out.read_text())
    assert head == ["w_rad_s", "mu_upper", "mu_lower"]
    # exact mu of the scalar M11(jw) = -H jw / (k - w^2 + c0 jw): 1/|d| for real d only, 0 otherwise
    for w, ub, lb in t:
        m11 = -H * 1j * w / (K - w * w + C0 * 1j * w)
        exact = abs(m11) if abs(m11.imag) < 1e-12 * abs(m11) else 0.0
        assert lb <= ub * (1 + 1e-9) and lb <= exact * (1 + 1e-9) + 1e-12 and exact <= ub * (1 + 1e-6) + 1e-12


# ---- bad input ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def models(work, ex2):
    p = {"ex2": ex2[0]}
    p["wide"] = save_ss(work / "wide.mat", -np.eye(2), np.ones((2, 3)), np.ones((2, 2)), np.zeros((2, 3)))
    p["unstable"] = save_ss(work / "unst.mat", [[1.0]], [[1.0]], [[1.0]], [[0.0]])
    p["stable_d"] = save_ss(work / "std.mat", [[-1.0]], [[1.0]], [[1.0]], [[2.0]])
    p["msd_unstable"] = save_msd(work / "msd_unst.mat", c0=-0.1)
    return p


BAD = [  # (id, args with {name} placeholders, exit code, substrings of stderr)
    ("missing file", ["freq", "{dir}/nope.mat", "--w", "1:2:3"], 1, ["nope.mat"]),
    ("missing spec", ["norm", "{dir}/nope.json", "--h2"], 1, ["nope.json"]),
    ("unknown input", ["freq", "{ex2}", "--from", "u1,thrust", "--w", "1:2:3"], 1, ["--from", "thrust"]),
    ("index out of range", ["freq", "{ex2}", "--to", "3", "--w", "1:2:3"], 1, ["--to", "index 3", "1..2"]),
    ("glob matches nothing", ["freq", "{ex2}", "--to", "z*", "--w", "1:2:3"], 1, ["z*"]),
    ("wmin >= wmax", ["freq", "{ex2}", "--w", "10:1:50"], 1, ["WMIN = 10 >= WMAX = 1"]),
    ("N < 2", ["freq", "{ex2}", "--w", "1:10:1"], 1, ["N = 1"]),
    ("empty grid", ["freq", "{ex2}", "--w", "1:10:0"], 1, ["empty grid"]),
    ("negative wmin", ["mu", "{msd_unstable}", "--w", "-1:10:5"], 1, ["WMIN = -1 < 0"]),
    ("log from 0", ["freq", "{ex2}", "--w", "0:10:5", "--log"], 1, ["--log needs WMIN > 0"]),
    ("malformed grid", ["freq", "{ex2}", "--w", "1:10"], 2, ["WMIN:WMAX:N", "usage: titop freq"]),
    ("grid missing", ["freq", "{ex2}"], 2, ["--w"]),
    ("no norm chosen", ["norm", "{ex2}"], 2, ["--h2"]),
    ("hinf of unstable", ["norm", "{unstable}", "--hinf"], 1, ["unst.mat", "stable"]),
    ("h2 with feedthrough", ["norm", "{stable_d}", "--h2"], 1, ["std.mat", "d(0,0) = 2 is nonzero"]),
    ("margins not siso", ["margins", "{wide}"], 1, ["wide.mat", "--loop"]),
    ("disk not square", ["margins", "{wide}", "--disk"], 1, ["wide.mat", "2 x 3", "square"]),
    ("disk closed loop unstable", ["margins", "{unstable}", "--disk"], 1, ["unst.mat", "unstable"]),
    ("loop malformed", ["margins", "{ex2}", "--loop", "u1"], 2, ["IN,OUT"]),
    ("loop unknown channel", ["margins", "{ex2}", "--loop", "u1,q"], 1, ["'q'"]),
    ("bt of unstable", ["reduce", "{unstable}", "--order", "1"], 1, ["unst.mat", "stable"]),
    ("order too large", ["reduce", "{ex2}", "--order", "9"], 1, ["--order 9", "2 states"]),
    ("order and tol", ["reduce", "{ex2}", "--order", "1", "--tol", "1e-3"], 2, ["not both"]),
    ("unknown method", ["reduce", "{ex2}", "--method", "pade", "--order", "1"], 2, ["pade"]),
    ("mu without parameters", ["mu", "{ex2}", "--w", "1:2:3"], 1, ["ex2.mat", "no parameters"]),
    ("mu unstable centre", ["mu", "{msd_unstable}", "--w", "1:2:3"], 1, ["msd_unst.mat", "unstable"]),
    ("unknown option", ["norm", "{ex2}", "--h3"], 2, ["--h3"]),
    ("output directory missing", ["freq", "{ex2}", "--w", "1:2:3", "-o", "{dir}/no/such/dir/x.csv"], 1,
     ["no/such/dir/x.csv"]),
]


@pytest.mark.parametrize("case", BAD, ids=[c[0] for c in BAD])
def test_bad_input(work, models, case):
    _, args, code, culprits = case
    sub = dict(models, dir=str(work))
    r = run(*[x.format(**sub) for x in args], code=code)
    for s in culprits:
        assert s in r.stderr, (s, r.stderr)


def test_failed_run_leaves_files_alone(work, ex2):
    d = work / "atomic"
    d.mkdir()
    old = d / "old.csv"
    old.write_text("an existing file")
    run("freq", ex2[0], "--from", "nope", "--w", "1:2:3", "-o", old, "--png", d / "p.png", code=1)
    run("freq", ex2[0], "--w", "1:2:3", "-o", old, "--png", d / "no" / "p.png", code=1)
    assert old.read_text() == "an existing file"
    assert sorted(os.listdir(d)) == ["old.csv"]
    # the plot fails: neither the CSV nor the PNG is written
    failing = d / "fail.py"
    failing.write_text("import sys\nsys.exit(3)\n")
    for script, text in ((failing, "matplotlib is not available"), (d / "none.py", "plotting script")):
        env = dict(os.environ, TITOP_PLOT_SCRIPT=str(script))
        r = subprocess.run([CLI, "freq", ex2[0], "--w", "1:2:3", "-o", old, "--png", d / "p.png"],
                           capture_output=True, text=True, env=env)
        assert r.returncode == 1 and text in r.stderr, r.stderr
    assert old.read_text() == "an existing file"
    assert sorted(os.listdir(d)) == ["fail.py", "old.csv"]
