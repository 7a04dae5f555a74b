"""`titop fem cb` and `titop fem titop` (issue 5, "The titop fem command").

Oracles, all outside titop:
- BCSSTK01 / BCSSTM01 (Harwell-Boeing, ../shared/data): the fixed-interface frequencies equal
  the finite generalised eigenvalues of (K_ii, M_ii) from scipy.linalg.eig (LAPACK dggev; the
  massless DOFs give infinite ones), the boundary block of K_cb is the Guyan stiffness
  K_bb - K_bi K_ii^-1 K_ib (numpy solve), M_qq = I and K_qq = diag(omega^2); read back with
  scipy.io.loadmat.
- A free-free 3-D beam written here in numpy (Przemieniecki's 12-DOF element, consistent mass),
  clamped at one end by `fem titop`: Euler-Bernoulli bending, torsion and axial frequencies,
  the rigid mass D_P of the rod (closed form), effective masses below the mass; the spec
  fragment it writes, built by `titop build --clamped`, has the same frequencies.
- Formats: the same matrices as Matrix Market, Harwell-Boeing and, picked by name, DMIG punch;
  an OUTPUT4 file recognised by its content (no extension).
- Bad input: exit 1 with the culprit named, nothing written; usage errors exit 2.
Run by /usr/bin/python3 -m pytest with TITOP_CLI set (CTest cli.fem).
"""
import json
import os
import shutil
import subprocess

import numpy as np
import pytest
import scipy.io
import scipy.linalg

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SHARED = os.environ.get("TITOP_SHARED_DATA", os.path.join(ROOT, "..", "shared", "data"))
HB = os.path.join(SHARED, "harwell-boeing")
NASTRAN = os.path.join(SHARED, "nastran")
CLI = os.environ.get("TITOP_CLI", "titop")

# the beam (SI): aluminium tube along x
L, NE = 2.0, 20
E, G, RHO = 7.0e10, 2.6e10, 2700.0
A, IY, IZ, J = 1.0e-3, 2.0e-7, 3.0e-7, 4.0e-7


def run(*args):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)


def write_mtx(path, m):
    rows, cols = np.nonzero(m)
    with open(path, "w") as f:
        f.write("%%MatrixMarket matrix coordinate real general\n")
        f.write(f"{m.shape[0]} {m.shape[1]} {len(rows)}\n")
        for i, j in zip(rows, cols):
            f.write(f"{i + 1} {j + 1} {m[i, j]:.17g}\n")


def beam_element(h):
    """Stiffness and consistent mass of a 3-D Euler-Bernoulli element along x (Przemieniecki,
    Theory of Matrix Structural Analysis, 1968, eq. 5.116 and 11.41), DOFs [u v w tx ty tz] x 2."""
    k = np.zeros((12, 12))
    m = np.zeros((12, 12))
    ax, to = E * A / h, G * J / h
    for (a, b), s in {(0, 0): ax, (0, 6): -ax, (6, 6): ax, (3, 3): to, (3, 9): -to, (9, 9): to}.items():
        k[a, b] = k[b, a] = s
    # bending in x-y (v, tz: E I_z) and x-z (w, ty: E I_y, the rotation sign flips)
    for (v, t, ei, sg) in ((1, 5, E * IZ, 1.0), (2, 4, E * IY, -1.0)):
        idx = [v, t, v + 6, t + 6]
        kb = ei / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                                   [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
        mb = RHO * A * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                           [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
        s = np.diag([1.0, sg, 1.0, sg])
        k[np.ix_(idx, idx)] += s @ kb @ s
        m[np.ix_(idx, idx)] += s @ mb @ s
    ma, mt = RHO * A * h / 6, RHO * (IY + IZ) * h / 6
    for (a, b), s in {(0, 0): 2 * ma, (0, 6): ma, (6, 6): 2 * ma, (3, 3): 2 * mt, (3, 9): mt, (9, 9): 2 * mt}.items():
        m[a, b] += s
        if a != b:
            m[b, a] += s
    return k, m


@pytest.fixture(scope="module")
def beam(tmp_path_factory):
    d = tmp_path_factory.mktemp("beam")
    n = 6 * (NE + 1)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    ke, me = beam_element(L / NE)
    for e in range(NE):
        s = slice(6 * e, 6 * e + 12)
        K[s, s] += ke
        M[s, s] += me
    write_mtx(d / "K.mtx", K)
    write_mtx(d / "M.mtx", M)
    return d, K, M


def test_cb_bcsstk01_against_scipy(tmp_path):
    out = tmp_path / "cb.mat"
    r = run("fem", "cb", "--K", os.path.join(HB, "bcsstk01.rsa"), "--M", os.path.join(HB, "bcsstm01_converted.mtx"),
            "--boundary", "1-6", "--modes", 10, "-o", out)
    assert r.returncode == 0, r.stderr
    f = scipy.io.loadmat(out)
    K = scipy.io.mmread(os.path.join(HB, "bcsstk01_converted.mtx")).toarray()
    M = scipy.io.mmread(os.path.join(HB, "bcsstm01_converted.mtx")).toarray()
    b, i = np.arange(6), np.arange(6, 48)
    lam = scipy.linalg.eig(K[np.ix_(i, i)], M[np.ix_(i, i)], right=False)
    lam = np.sort(lam[np.isfinite(lam)].real)[:10]
    w = f["omega"].ravel()
    assert np.max(np.abs(w**2 - lam) / lam) < 1e-9
    kc, mc = f["K_cb"], f["M_cb"]
    guyan = K[np.ix_(b, b)] - K[np.ix_(b, i)] @ np.linalg.solve(K[np.ix_(i, i)], K[np.ix_(i, b)])
    assert np.max(np.abs(kc[:6, :6] - guyan)) < 1e-9 * np.max(np.abs(guyan))
    assert np.max(np.abs(mc[6:, 6:] - np.eye(10))) < 1e-10
    assert np.max(np.abs(kc[6:, 6:] - np.diag(w**2))) < 1e-9 * np.max(w**2)
    assert np.max(np.abs(kc[:6, 6:])) < 1e-9 * np.max(np.abs(guyan))
    dm = f["dofmap"]
    assert dm.shape == (16, 3)
    assert list(dm[:6, 0]) == [0] * 6 and list(dm[:6, 1]) == [1, 2, 3, 4, 5, 6]
    assert list(dm[6:, 0]) == [2] * 10 and list(dm[6:, 1]) == list(range(1, 11))
    assert str(f["meta"]["content"][0, 0][0]) == "fem_cb"


def test_formats_agree(tmp_path):
    """RSA, Matrix Market and a copy without extension (recognised by content) give the same
    reduction; DMIG matrices are picked by name."""
    outs = []
    hb_noext = tmp_path / "stiffness"
    shutil.copy(os.path.join(HB, "bcsstk01.rsa"), hb_noext)
    for kfile in (os.path.join(HB, "bcsstk01.rsa"), os.path.join(HB, "bcsstk01_converted.mtx"), hb_noext):
        out = tmp_path / f"cb{len(outs)}.mat"
        r = run("fem", "cb", "--K", kfile, "--M", os.path.join(HB, "bcsstm01_converted.mtx"), "--boundary",
                "1-6", "--modes", 8, "-o", out)
        assert r.returncode == 0, r.stderr
        outs.append(scipy.io.loadmat(out))
    for o in outs[1:]:
        assert np.max(np.abs(o["omega"] - outs[0]["omega"])) <= 1e-12 * np.max(outs[0]["omega"])
    pch = os.path.join(NASTRAN, "dmig", "dmig.pch")
    r = run("fem", "cb", "--K", pch + ":KAAX", "--M", pch + ":MAAX", "--boundary", "1", "--modes", 4,
            "-o", tmp_path / "d.mat")
    assert r.returncode == 0, r.stderr
    r = run("fem", "cb", "--K", pch, "--M", pch + ":MAAX", "--boundary", "1", "-o", tmp_path / "e.mat")
    assert r.returncode == 1 and "name the one to read" in r.stderr and "KAAX" in r.stderr
    assert not (tmp_path / "e.mat").exists()


def test_op4_by_content(tmp_path):
    src = os.path.join(NASTRAN, "op4_formats", "mat_b_dn.op4")
    noext = tmp_path / "matrices"
    shutil.copy(src, noext)
    # the file holds several matrices: naming one that is absent lists those present
    r = run("fem", "cb", "--K", f"{noext}:NOPE", "--M", f"{noext}:NOPE", "--boundary", "1", "-o", tmp_path / "o.mat")
    assert r.returncode == 1
    assert "NOPE" in r.stderr and "EYE10" in r.stderr, r.stderr


def test_titop_beam(beam, tmp_path):
    d, K, M = beam
    out, frag = tmp_path / "body.mat", tmp_path / "arm.json"
    tip = 6 * NE + 1
    r = run("fem", "titop", "--K", d / "K.mtx", "--M", d / "M.mtx", "--parent", "1-6@0,0,0",
            "--child", f"tip={tip}-{tip + 5}@{L},0,0", "--modes", 40, "--keep", 12, "--damping", 0.002,
            "-o", out, "--spec", frag, "--name", "arm")
    assert r.returncode == 0, r.stderr
    f = scipy.io.loadmat(out)
    w = f["omega"].ravel()
    assert len(w) == 12
    m = RHO * A * L
    # Euler-Bernoulli cantilever: bending (1.8751^2, 4.6941^2) sqrt(EI / (rho A L^4)),
    # torsion (pi / 2) sqrt(G J / (rho I_p L^2)), axial (pi / 2) sqrt(E / rho) / L
    expect = sorted([b**2 * np.sqrt(E * i / (RHO * A * L**4)) for b in (1.87510407, 4.69409113, 7.85475744)
                     for i in (IY, IZ)] + [np.pi / 2 * np.sqrt(G * J / (RHO * (IY + IZ) * L**2)),
                                           np.pi / 2 * np.sqrt(E / RHO) / L])[:6]
    assert np.max(np.abs(w[:6] - expect) / expect) < 1e-4, (w[:6], expect)
    # rigid mass at P of the rod: m, first moments m L / 2, inertia m L^2 / 3 in bending
    dp = f["D_P"]
    cx = L / 2
    exact = np.zeros((6, 6))
    exact[:3, :3] = m * np.eye(3)
    sk = m * np.array([[0, 0, 0], [0, 0, -cx], [0, cx, 0]])  # m [c x]^T blocks: D = [m I, -m c^x; m c^x, J_P]
    exact[3:, :3] = sk
    exact[:3, 3:] = sk.T
    exact[3:, 3:] = np.diag([RHO * (IY + IZ) * L, m * L * L / 3, m * L * L / 3])
    assert np.max(np.abs(dp - exact)) < 1e-9 * np.max(np.abs(exact)), dp
    # effective masses: positive residual mass D_P - L^T L
    lp = f["L_P"]
    assert lp.shape == (12, 6)
    assert np.min(np.linalg.eigvalsh(dp - lp.T @ lp)) > -1e-9 * m
    assert f["Phi_tip"].shape == (12, 6)
    # the fragment is a valid flexible body with the same frequencies
    body = json.loads(frag.read_text())
    assert body["type"] == "flexible" and body["name"] == "arm"
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"titop": 1, "bodies": [body]}))
    r = run("info", spec, "--clamped")
    assert r.returncode == 0, r.stderr
    r = run("build", spec, "--clamped", "-o", tmp_path / "model.mat")
    assert r.returncode == 0, r.stderr
    g = scipy.io.loadmat(tmp_path / "model.mat")
    ev = np.linalg.eigvals(g["A"])
    wn = np.sort(np.abs(ev[ev.imag > 0]))
    assert len(wn) == 12
    # damped poles: |lambda| = omega exactly for s^2 + 2 xi omega s + omega^2
    assert np.max(np.abs(wn - w) / w) < 1e-9


BAD = [
    (["--parent", "1-6@0,0"], "a group is DOFS@x,y,z"),
    (["--parent", "0-6@0,0,0"], "1-based"),
    (["--parent", "1-6@0,0,0", "--child", "tip=200-205@2,0,0"], "up to 126"),
    (["--parent", "1-6@0,0,0", "--child", "tip=x@2,0,0"], "'x' is not a DOF item"),
    (["--parent", "101:123456@0,0,0"], "needs a matrix with DOF labels"),
    (["--parent", "1-6@0,0,0", "--child", "121-126@2,0,0"], "NAME=DOFS@x,y,z"),
    (["--parent", "1-6@0,0,0", "--keep", "500"], "cantilever modes"),
]


@pytest.mark.parametrize("extra,phrase", BAD, ids=[b[1] for b in BAD])
def test_bad_input(beam, tmp_path, extra, phrase):
    d, _, _ = beam
    out = tmp_path / "o.mat"
    r = run("fem", "titop", "--K", d / "K.mtx", "--M", d / "M.mtx", "--modes", 6, *extra, "-o", out)
    assert r.returncode == 1, (r.returncode, r.stderr)
    assert phrase in r.stderr, r.stderr
    assert not out.exists()


def test_bad_files_and_usage(beam, tmp_path):
    d, _, _ = beam
    r = run("fem", "cb", "--K", tmp_path / "nothere.mtx", "--M", d / "M.mtx", "--boundary", "1-6", "-o", tmp_path / "o.mat")
    assert r.returncode == 1 and "nothere.mtx" in r.stderr
    r = run("fem", "cb", "--K", os.path.join(HB, "bcsstk01.rsa"), "--M", d / "M.mtx", "--boundary", "1-6",
            "-o", tmp_path / "o.mat")
    assert r.returncode == 1 and "48" in r.stderr and "126" in r.stderr, r.stderr
    for args in (["fem"], ["fem", "xx"], ["fem", "cb", "--K", "k.mtx"], ["fem", "titop", "--K", "a", "--M", "b", "-o", "c"],
                 ["fem", "cb", "--K", "a", "--M", "b", "--boundary", "1", "--modes", "0", "-o", "c"]):
        r = run(*args)
        assert r.returncode == 2, (args, r.stderr)
