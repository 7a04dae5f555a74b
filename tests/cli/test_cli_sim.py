"""`titop sim` and `titop linearize` (issue 8, "Interfaces"; What must be shown 5 and 6).

Oracles, all outside titop:
- Open loop, a held wheel torque on a rigid bus (closed form): J_z w' = -Tm, so the bus rate
  w_z = -Tm t / J_z and the wheel speed Omega = Omega_0 + Tm t (1/I_w + 1/J_z) (the closed-form
  case of tests/sim/test_sim_closedform.c, here through the command and its files).
- Closed loop with the example controller library (examples/c/pd_controller.c, a PD law on the
  star tracker and gyro with three wheels): a single-axis rotation of a rigid bus is exactly
  J th'' = T between controller samples (T held), so the sampled response is the recursion
  th_{k+1} = th_k + h w_k + h^2 T_k / (2 J), w_{k+1} = w_k + h T_k / J with
  T_k = -kp 2 sin(th_k / 2) - kd w_k (the star tracker's error 2 q1), written here in numpy;
  and the second-order law's settling: the error after 20 s below 1e-4 of the initial error,
  the overshoot near exp(-zeta pi / sqrt(1 - zeta^2)).
- `titop linearize` against the LFT (`titop eval --set ...` at the same values): frequency
  responses on the shared channels by numpy dense solves, 200 frequencies, error relative to the
  peak <= 1e-5 (issue 8, What must be shown 3).
- Determinism: two runs with the same arguments give byte-identical CSV files (and CVODE, and EXPRK4 at ten
  times the step, agree with them); on the SPCM
  (data/spcm.json, with its sensor noise) the same --seed gives byte-identical histories, another
  seed changes only the noisy sensor outputs (What must be shown 5).
- Bad input: an unknown parameter, an unstable RK4 step, a library that does not load, a
  library without the symbols, a controller returning NaN or failing: exit 1 naming the culprit,
  the histories recorded before the failure kept (CSV and run.mat status). Usage errors exit 2.
Run by /usr/bin/python3 -m pytest with TITOP_CLI (and TITOP_PD_CONTROLLER, TITOP_LIB) set
(CTest cli.sim). The .mat files are read with scipy.io when it is installed, else through the
binding's titop_io_read_mat (A B C D only).
"""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))

CLI = os.environ.get("TITOP_CLI", "titop")
PD = os.environ.get("TITOP_PD_CONTROLLER")

try:
    import scipy.io as sio
except ImportError:  # Debian's interpreter without python3-scipy
    sio = None

# A rigid bus (J = diag(300, 250, 200), centre of mass at its origin), one wheel along z at the
# origin spinning at 50 rad/s: the closed-form case.
SPEC_WHEEL = """{"titop": 1, "name": "wheeltest",
 "bodies": [
  {"name": "bus", "type": "rigid", "mass": 500, "inertia": [300, 250, 200], "ports": {"rw": [0, 0, 0]}},
  {"name": "rw", "type": "wheel", "parent": "bus", "port": "rw", "axis": [0, 0, 1],
   "mass": 6, "axial_inertia": 0.08, "transverse_inertia": 0.05, "speed": 50}],
 "sensors": [{"name": "TACH", "type": "tachometer", "wheel": "rw"}]}
"""

# A rigid bus with three wheels along its axes at its origin (at rest), a gyro and a star
# tracker aligned with the bus: about x, J_x = 300 + the two other housings' transverse inertia.
SPEC_PD = """{"titop": 1, "name": "pdtest",
 "bodies": [
  {"name": "bus", "type": "rigid", "mass": 500, "inertia": [300, 250, 200],
   "ports": {"cx": [0, 0, 0], "cy": [0, 0, 0], "cz": [0, 0, 0]}},
  {"name": "rwx", "type": "wheel", "parent": "bus", "port": "cx", "axis": [1, 0, 0],
   "mass": 5, "axial_inertia": 0.05, "transverse_inertia": 0.03, "speed": 0},
  {"name": "rwy", "type": "wheel", "parent": "bus", "port": "cy", "axis": [0, 1, 0],
   "mass": 5, "axial_inertia": 0.05, "transverse_inertia": 0.03, "speed": 0},
  {"name": "rwz", "type": "wheel", "parent": "bus", "port": "cz", "axis": [0, 0, 1],
   "mass": 5, "axial_inertia": 0.05, "transverse_inertia": 0.03, "speed": 0}],
 "sensors": [{"name": "GYR", "type": "gyro", "body": "bus", "position": [0.1, 0, 0]},
             {"name": "STR", "type": "star_tracker", "body": "bus", "position": [0, 0.2, 0]}]}
"""
JX = 300.0 + 2 * 0.03
WHEELS = "wheel=rwx.Tm:1,0,0 wheel=rwy.Tm:0,1,0 wheel=rwz.Tm:0,0,1"

# tests/sim/sim_specs.h SPEC_FLEX(0.02): bus, flexible array on a sprung torque SADM, two
# skewed wheels, payload on an isolator.
SPEC_FLEX = """{"titop": 1, "name": "simtest",
 "parameters": {
   "sigma_SA": {"nominal": 0, "range": [-1, 1], "kind": "varying"},
   "RW1_speed": {"nominal": 100, "range": [-400, 400], "kind": "varying", "unit": "rad/s"},
   "RW2_speed": {"nominal": -50, "range": [-400, 400], "kind": "varying", "unit": "rad/s"},
   "m_B": {"nominal": 800, "percent": 10, "unit": "kg"}},
 "bodies": [
  {"name": "bus", "type": "rigid", "mass": "m_B", "cog": [0.02, -0.01, 0.03],
   "inertia": [600, 500, 400, 5, -3, 2],
   "ports": {"sa": [0, 1.2, 0.1], "rw1": [0.3, 0.2, -0.4], "rw2": [-0.3, 0.1, -0.4], "iso": [0, 0, 0.9]}},
  {"name": "sa", "type": "flexible", "parent": "bus", "port": "sa",
   "orientation": {"axis": [0, 0, 1], "angle": 0.1},
   "mass": 50, "cog": [0, 2, 0], "inertia": [20, 1, 20],
   "modes": {"omega": [5, 12], "damping": 0.02,
     "participation": [[0, 0, 5, 12, 0, 0], [4, 0, 0, 0, 0, -10]]},
   "joint": {"axis": [0, 1, 0], "mode": "torque", "sigma": "sigma_SA", "stiffness": 30, "damping": 0.02}},
  {"name": "rw1", "type": "wheel", "parent": "bus", "port": "rw1", "axis": [0.6, 0, 0.8],
   "center": [0, 0.01, 0.05], "mass": 5, "axial_inertia": 0.05, "transverse_inertia": 0.03,
   "speed": "RW1_speed"},
  {"name": "rw2", "type": "wheel", "parent": "bus", "port": "rw2", "axis": [0, 0.8, -0.6],
   "orientation": {"axis": [1, 0, 0], "angle": 0.3},
   "center": [0, 0, 0.06], "mass": 4, "axial_inertia": 0.04, "transverse_inertia": 0.025,
   "speed": "RW2_speed"},
  {"name": "iso", "type": "isolator", "parent": "bus", "port": "iso", "center": [0, 0, 0.1],
   "stiffness": [4000, 4500, 6000, 300, 350, 400],
   "damping": [2, 2, 2, 0.2, 0.2, 0.2],
   "mass": 10, "cog": [0.01, 0, 0.15], "inertia": [0.5, 0.6, 0.8],
   "ports": {"top": [0, 0, 0.2]}},
  {"name": "pl", "type": "rigid", "parent": "iso", "port": "top", "mass": 40,
   "cog": [0, 0.02, 0.4], "inertia": [3, 3.5, 2, 0.1, 0, 0]}
 ]}
"""


def run(*args):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def read_csv(path):
    with open(path) as f:
        names = f.readline().rstrip("\n").split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return names, data


def read_ss(path):
    """(A, B, C, D, inputs, outputs) of a .mat file with plain A B C D and names."""
    if sio is not None:
        m = sio.loadmat(str(path))
        names = lambda k: [str(np.asarray(c).ravel()[0]) for c in m[k].ravel()]
        return (m["A"], m["B"], m["C"], m["D"], names("InputName"), names("OutputName"))
    import titop  # the binding reads the file (matio), numpy does the rest

    lft = titop.LFT.read_mat(str(path))
    a, b, c, d = lft.nominal()
    return a, b, c, d, lft.names("inputs"), lft.names("outputs")


def freqresp(a, b, c, d, w):
    n = a.shape[0]
    return np.array([c @ np.linalg.solve(1j * wk * np.eye(n) - a, b) + d for wk in w])


# ---- open loop ------------------------------------------------------------------------------


def test_open_loop_closed_form(tmp_path):
    spec = write(tmp_path, "wheel.json", SPEC_WHEEL)
    out, csv = tmp_path / "run.mat", tmp_path / "csv"
    csv.mkdir()
    r = run("sim", spec, "--duration", 2, "--step", 0.01, "--record", 0.1, "--input", "rw.Tm=0.1",
            "--seed", 7, "-o", out, "--csv", csv)
    assert r.returncode == 0, r.stderr
    assert "real time" in r.stderr and "t = 2 of 2 s" in r.stderr  # the progress line
    assert out.exists()
    xn, x = read_csv(csv / "states.csv")
    yn, y = read_csv(csv / "outputs.csv")
    un, u = read_csv(csv / "inputs.csv")
    assert xn[0] == "t" and yn[0] == "t" and un == ["t", "bus.P.Fx", "bus.P.Fy", "bus.P.Fz", "bus.P.Mx",
                                                   "bus.P.My", "bus.P.Mz", "rw.Tm"]
    t = x[:, 0]
    assert len(t) == 21 and np.allclose(t, np.arange(21) * 0.1, atol=1e-12)
    assert np.all(u[:, un.index("rw.Tm")] == 0.1)
    wz = y[:, yn.index("bus.wz")]
    om = y[:, yn.index("TACH.Omega")]
    assert np.max(np.abs(wz - (-0.1 * t / 200.0))) < 1e-12
    assert np.max(np.abs(om - (50 + 0.1 * t * (1 / 0.08 + 1 / 200.0)))) < 1e-10
    if sio is not None:
        m = sio.loadmat(str(out))
        assert m["t"].shape == (21, 1) and m["x"].shape == (21, len(xn) - 1)
        assert m["y"].shape == (21, len(yn) - 1) and m["u"].shape == (21, len(un) - 1)
        assert str(m["output_names"][0]).split(",") == yn[1:]
        assert str(m["state_names"][0]).split(",") == xn[1:]
        assert str(m["input_names"][0]).split(",") == un[1:]
        assert str(m["status"][0]) == "ok" and str(m["method"][0]) == "rk4"
        assert np.array_equal(m["settings"], [[2, 0.01, 0.1, 7]])
        assert np.max(np.abs(m["y"][:, yn.index("bus.wz") - 1] - wz)) == 0.0


def test_determinism_and_cvode(tmp_path):
    spec = write(tmp_path, "flex.json", SPEC_FLEX)
    dirs = []
    for k in range(2):
        d = tmp_path / f"c{k}"
        d.mkdir()
        r = run("sim", spec, "--set", "sigma_SA=0.3", "--duration", 0.5, "--step", 1e-3, "--record", 0.01,
                "--input", "rw1.Tm=0.01", "--seed", 3, "--csv", d, "--quiet")
        assert r.returncode == 0, r.stderr
        assert r.stderr == ""  # --quiet
        dirs.append(d)
    for f in ("states.csv", "outputs.csv", "inputs.csv"):
        assert (dirs[0] / f).read_bytes() == (dirs[1] / f).read_bytes()
    # CVODE on the same grid agrees with RK4 (both converged: 1e-6 of the peak bus rate)
    d = tmp_path / "cv"
    d.mkdir()
    r = run("sim", spec, "--set", "sigma_SA=0.3", "--duration", 0.5, "--method", "cvode", "--step", 1e-3,
            "--record", 0.01, "--rtol", 1e-10, "--atol", 1e-12, "--input", "rw1.Tm=0.01", "--csv", d, "--quiet")
    assert r.returncode == 0, r.stderr
    yn, y1 = read_csv(dirs[0] / "outputs.csv")
    _, y2 = read_csv(d / "outputs.csv")
    cols = [yn.index(n) for n in ("bus.wx", "bus.wy", "bus.wz")]
    assert y1.shape == y2.shape
    assert np.max(np.abs(y1[:, cols] - y2[:, cols])) < 1e-6 * np.max(np.abs(y1[:, cols]))
    # EXPRK4 at ten times the step agrees with RK4 as well (docs/simulator.md S7b; 1e-6 of the peak bus rate)
    d = tmp_path / "ex"
    d.mkdir()
    r = run("sim", spec, "--set", "sigma_SA=0.3", "--duration", 0.5, "--method", "exprk4", "--step", 1e-2,
            "--record", 0.01, "--input", "rw1.Tm=0.01", "--csv", d, "--quiet")
    assert r.returncode == 0, r.stderr
    _, y3 = read_csv(d / "outputs.csv")
    assert y1.shape == y3.shape
    assert np.max(np.abs(y1[:, cols] - y3[:, cols])) < 1e-6 * np.max(np.abs(y1[:, cols]))


ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def test_seed_spcm(tmp_path):
    runs = {}
    for tag, seed in (("a", 1), ("b", 1), ("c", 2)):
        d = tmp_path / tag
        d.mkdir()
        r = run("sim", os.path.join(ROOT, "data", "spcm.json"), "--duration", 0.05, "--step", 5e-4, "--record", 0.01,
                "--seed", seed, "--csv", d, "--quiet")
        assert r.returncode == 0, r.stderr
        runs[tag] = {f: (d / f).read_bytes() for f in ("states.csv", "outputs.csv", "inputs.csv")}
    assert runs["a"] == runs["b"]
    assert runs["a"]["states.csv"] == runs["c"]["states.csv"]  # open loop: the noise does not act on the states
    yn, ya = read_csv(tmp_path / "a" / "outputs.csv")
    _, yc = read_csv(tmp_path / "c" / "outputs.csv")
    changed = {yn[j] for j in range(len(yn)) if np.any(ya[:, j] != yc[:, j])}
    assert changed and all(n.split(".")[0] in ("STR", "GYRc", "GYRf", "FGS") for n in changed), changed
    assert not any(n.startswith("bus.") for n in changed)


def test_bad_input(tmp_path):
    spec = write(tmp_path, "flex.json", SPEC_FLEX)
    out = tmp_path / "run.mat"
    r = run("sim", spec, "--set", "nosuch=1", "-o", out)
    assert r.returncode == 1 and "nosuch" in r.stderr and not out.exists()
    r = run("sim", spec, "--input", "rw9.Tm=1", "-o", out)
    assert r.returncode == 1 and "rw9.Tm" in r.stderr and not out.exists()
    r = run("sim", spec, "--step", 0.5, "--duration", 1, "-o", out)  # beyond RK4's stability limit
    assert r.returncode == 1 and "unstable" in r.stderr and "must be <" in r.stderr
    r = run("sim", spec, "--duration", 0.0015, "--step", 1e-3, "-o", out)
    assert r.returncode == 1 and "whole number of steps" in r.stderr
    assert run("sim", spec).returncode == 2  # no output asked
    assert run("sim", spec, "--method", "euler", "-o", out).returncode == 2
    assert run("sim", spec, "--set", "sigma_SA", "-o", out).returncode == 2
    assert run("sim", "-o", out).returncode == 2
    assert run("linearize", spec).returncode == 2
    assert run("linearize", spec, "--duration", 1, "-o", out).returncode == 2
    r = run("linearize", tmp_path / "missing.json", "-o", out)
    assert r.returncode == 1 and "missing.json" in r.stderr


# ---- a controller library -------------------------------------------------------------------

needs_pd = pytest.mark.skipif(not PD, reason="TITOP_PD_CONTROLLER not set (examples not built)")


def pd_oracle(th0, kp, kd, h, n):
    """The exact sampled single-axis response (module docstring)."""
    th, w, out = th0, 0.0, [th0]
    for _ in range(n):
        tq = -kp * 2 * math.sin(th / 2) - kd * w
        th, w = th + h * w + h * h * tq / (2 * JX), w + h * tq / JX
        out.append(th)
    return np.array(out)


@needs_pd
def test_pd_closed_loop(tmp_path):
    spec = write(tmp_path, "pd.json", SPEC_PD)
    wn, zeta, th0, rate, T = 1.0, 0.7, 0.01, 20.0, 20.0
    kp, kd = JX * wn * wn, 2 * zeta * wn * JX
    csv = tmp_path / "csv"
    csv.mkdir()
    r = run("sim", spec, "--duration", T, "--step", 0.01, "--record", 1 / rate,
            "--state", f"bus.q0={math.cos(th0 / 2)!r}", "--state", f"bus.q1={math.sin(th0 / 2)!r}",
            "--controller", PD, "--controller-args", f"kp={kp!r} kd={kd!r} rate={rate} {WHEELS}",
            "-o", tmp_path / "run.mat", "--csv", csv)
    assert r.returncode == 0, r.stderr
    assert "controller" in r.stderr
    yn, y = read_csv(csv / "outputs.csv")
    un, u = read_csv(csv / "inputs.csv")
    q0, q1 = y[:, yn.index("bus.q0")], y[:, yn.index("bus.q1")]
    th = 2 * np.arctan2(q1, q0)
    ref = pd_oracle(th0, kp, kd, 1 / rate, len(th) - 1)
    err = np.max(np.abs(th - ref)) / th0
    print(f"PD closed loop vs the sampled single-axis recursion: {err:.2e} of the initial error")
    assert err < 1e-8
    # the other axes stay at rest; the wheel torque is -T_c about x (T_c = -kp 2 q1 at t = 0)
    assert np.max(np.abs(y[:, [yn.index("bus.q2"), yn.index("bus.q3")]])) < 1e-12
    assert abs(u[0, un.index("rwx.Tm")] - kp * 2 * math.sin(th0 / 2)) < 1e-12 * kp
    # the second-order law: settled, overshoot as exp(-zeta pi / sqrt(1 - zeta^2)) (4.6 %)
    assert abs(th[-1]) < 1e-4 * th0
    over = -np.min(th) / th0
    assert abs(over - math.exp(-zeta * math.pi / math.sqrt(1 - zeta * zeta))) < 0.01


@needs_pd
def test_controller_errors(tmp_path):
    spec = write(tmp_path, "pd.json", SPEC_PD)
    out = tmp_path / "run.mat"
    base = ["sim", spec, "--duration", 2, "--step", 0.01, "--record", 0.1, "-o", out]
    # a library that does not load
    bad = write(tmp_path, "libbad.so", "not an ELF file\n")
    r = run(*base, "--controller", bad)
    assert r.returncode == 1 and "cannot load the controller" in r.stderr and "libbad.so" in r.stderr
    assert not out.exists()
    # a library without the ABI's symbols (the C math library)
    r = run(*base, "--controller", "libm.so.6")
    assert r.returncode == 1 and "does not export titop_controller_init" in r.stderr
    # init refuses its arguments: the controller's own message
    r = run(*base, "--controller", PD, "--controller-args", "kp=abc")
    assert r.returncode == 1 and "titop_controller_init returned 1" in r.stderr and "kp" in r.stderr
    # an actuator the simulation does not have
    r = run(*base, "--controller", PD, "--controller-args", "wheel=rwx.Tm:1,0,0 wheel=rwy.Tm:0,1,0 wheel=rwq.Tm:0,0,1")
    assert r.returncode == 1 and "rwq.Tm" in r.stderr
    # NaN commands at t = 1 s: the run stops, the histories up to then are written
    csv = tmp_path / "csv"
    csv.mkdir()
    r = run(*base, "--csv", csv, "--controller", PD, "--controller-args", f"kp=10 kd=50 nan_at=1 {WHEELS}",
            "--state", "bus.q1=0.001")
    assert r.returncode == 1
    assert "pd_controller" in r.stderr and "nan" in r.stderr and "rwx.Tm" in r.stderr and "t = 1" in r.stderr
    assert "histories recorded so far" in r.stderr
    _, x = read_csv(csv / "states.csv")
    assert x.shape[0] == 10 and abs(x[-1, 0] - 0.9) < 1e-12  # samples 0 .. 0.9 s
    if sio is not None:
        m = sio.loadmat(str(out))
        assert m["t"].shape == (10, 1) and "nan" in str(m["status"][0])
    # a step that fails (non-zero return), its message kept
    out.unlink()
    r = run(*base, "--controller", PD, "--controller-args", f"fail_at=0.5 {WHEELS}")
    assert r.returncode == 1 and "titop_controller_step returned 2 at t = 0.5" in r.stderr
    assert "fail_at reached" in r.stderr and out.exists()


# ---- linearize against the LFT -----------------------------------------------------------------


@pytest.mark.parametrize("values", [("sigma_SA=0.3", "RW1_speed=150", "RW2_speed=-80"),
                                    ("sigma_SA=-0.7", "RW1_speed=-300", "m_B=850")])
def test_linearize_equals_lft(tmp_path, values):
    spec = write(tmp_path, "flex.json", SPEC_FLEX)
    lin, lft = tmp_path / "lin.mat", tmp_path / "lft.mat"
    sets = [a for v in values for a in ("--set", v)]
    r = run("linearize", spec, *sets, "-o", lin)
    assert r.returncode == 0, r.stderr
    assert "wrote" in r.stdout
    r = run("eval", spec, *sets, "-o", lft)
    assert r.returncode == 0, r.stderr
    a1, b1, c1, d1, in1, out1 = read_ss(lin)
    a2, b2, c2, d2, in2, out2 = read_ss(lft)
    ins = [n for n in in2 if n in in1]
    outs = [n for n in out2 if n in out1]
    assert {"rw1.Tm", "rw2.Tm", "sa.joint.T", "bus.P.Mx"} <= set(ins)
    assert {"bus.P.ax", "bus.P.alx", "bus.P.alz"} <= set(outs)
    sel = lambda b, c, d, i, o: (b[:, [i.index(n) for n in ins]], c[[o.index(n) for n in outs], :],
                                 d[np.ix_([o.index(n) for n in outs], [i.index(n) for n in ins])])
    w = np.logspace(-2, 2, 200)
    g1 = freqresp(a1, *sel(b1, c1, d1, in1, out1), w)
    g2 = freqresp(a2, *sel(b2, c2, d2, in2, out2), w)
    peak = max(np.linalg.norm(g, 2) for g in g2)
    err = max(np.linalg.norm(e, 2) for e in g1 - g2) / peak
    print(f"linearize vs eval at {values}: {err:.2e} of the peak ({len(ins)} inputs, {len(outs)} outputs)")
    assert err < 1e-5
