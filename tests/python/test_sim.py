#!/usr/bin/python3
"""titop.Sim, the binding of the nonlinear simulator (issue 8, "Interfaces": run a simulation and
get numpy arrays).

Oracles, outside titop:
- the closed-form wheel case: a held motor torque Tm on a wheel along z of a rigid bus (J_z = 200,
  I_w = 0.08) gives w_z = -Tm t / J_z and Omega = Omega_0 + Tm t (1/I_w + 1/J_z);
- a Python controller (a constant torque from t = 0) gives the same histories bit for bit as the
  held input, and the history of its commands is that constant;
- linearize(): the B column of the wheel torque at rest has dw_z/dt = -1/J_z, the rows of the bus
  angular acceleration <root>.P.alz match; the only non-zero poles are the gyroscopic nutation
  +-j I_w Omega / sqrt(J_x J_y) (rigid spacecraft, no stiffness), and the names follow the LFT's;
- the example controller library (examples/c/pd_controller.c) through load_controller: the bus
  attitude error decays as the sampled double-integrator recursion written here (1e-8);
- `titop sim` (which advances in pieces for its progress report) gives the same histories bit for
  bit as one titop.Sim.run;
- errors raise titop.Error with the culprit named (an unknown parameter, a Python controller that
  raises), the histories recorded before a failure stay readable.
Run by /usr/bin/python3 -m pytest with TITOP_LIB (and TITOP_PD_CONTROLLER) set (CTest python.sim).
"""
import math
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
import titop  # noqa: E402

PD = os.environ.get("TITOP_PD_CONTROLLER")

SPEC_WHEEL = """{"titop": 1, "name": "wheeltest",
 "parameters": {"RW_speed": {"nominal": 50, "range": [-400, 400], "kind": "varying", "unit": "rad/s"}},
 "bodies": [
  {"name": "bus", "type": "rigid", "mass": 500, "inertia": [300, 250, 200], "ports": {"rw": [0, 0, 0]}},
  {"name": "rw", "type": "wheel", "parent": "bus", "port": "rw", "axis": [0, 0, 1],
   "mass": 6, "axial_inertia": 0.08, "transverse_inertia": 0.05, "speed": "RW_speed"}],
 "sensors": [{"name": "TACH", "type": "tachometer", "wheel": "rw"}]}
"""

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


def wheel_sim(**values):
    s = titop.Sim(titop.Spec(text=SPEC_WHEEL), values)
    s.set_method("rk4", step=0.01)
    s.set_record_interval(0.1)
    return s


def test_run_history_closed_form():
    s = wheel_sim(RW_speed=80.0)
    assert s.dims()["nu"] == 7 and s.names("inputs")[-1] == "rw.Tm" and abs(s.step - 0.01) < 1e-15
    s.set_input("rw.Tm", 0.1)
    s.run(1.0)
    s.run(1.0)  # a second run continues the same histories
    t, y, u, x = s.history("t"), s.history("y"), s.history("u"), s.history("x")
    yn = s.names("outputs")
    assert t.shape == (21,) and y.shape == (21, len(yn)) and u.shape == (21, 7) and x.shape == (21, s.dims()["nx"])
    assert np.allclose(t, np.arange(21) * 0.1, atol=1e-12) and abs(s.time - 2.0) < 1e-12
    assert np.max(np.abs(y[:, yn.index("bus.wz")] + 0.1 * t / 200.0)) < 1e-12
    assert np.max(np.abs(y[:, yn.index("TACH.Omega")] - (80 + 0.1 * t * (1 / 0.08 + 1 / 200.0)))) < 1e-10
    assert np.all(u[:, 6] == 0.1)


def test_exprk4_closed_form():
    # the same closed form through the binding's "exprk4" (docs/simulator.md S7b): bus rate and wheel speed
    s = titop.Sim(titop.Spec(text=SPEC_WHEEL), {"RW_speed": 80.0})
    s.set_method("exprk4", step=0.01)
    s.set_record_interval(0.1)
    s.set_input("rw.Tm", 0.1)
    s.run(2.0)
    t, y, yn = s.history("t"), s.history("y"), s.names("outputs")
    assert t.shape == (21,)
    assert np.max(np.abs(y[:, yn.index("bus.wz")] + 0.1 * t / 200.0)) < 1e-12
    assert np.max(np.abs(y[:, yn.index("TACH.Omega")] - (80 + 0.1 * t * (1 / 0.08 + 1 / 200.0)))) < 1e-10


def test_python_controller_equals_held_input():
    a = wheel_sim()
    a.set_input("rw.Tm", 0.1)
    a.run(1.0)
    b = wheel_sim()
    calls = []

    def law(t, y):
        calls.append(t)
        u = np.zeros(7)
        u[6] = 0.1
        return u

    b.set_controller(law, rate=10.0)
    b.run(1.0)
    assert len(calls) == 11 and abs(calls[-1] - 1.0) < 1e-12
    assert np.array_equal(a.history("x"), b.history("x")) and np.array_equal(a.history("u"), b.history("u"))


def test_linearize():
    s = wheel_sim()
    A, B, C, D = s.linearize()
    n = s.linearize_names()
    assert "rw.Tm" in n["inputs"] and "bus.thz" in n["states"] and "bus.P.alz" in n["outputs"]
    j = n["inputs"].index("rw.Tm")
    assert abs(B[n["states"].index("bus.wz"), j] + 1 / 200.0) < 1e-9
    assert abs(D[n["outputs"].index("bus.P.alz"), j] + 1 / 200.0) < 1e-9
    # the only non-zero poles: the gyroscopic nutation of the rotor's momentum h = I_w Omega about z,
    # w_n = h / sqrt(J_x J_y) with J_x, J_y the bus plus the housing's transverse inertia
    lam = np.linalg.eigvals(A)
    wn = 0.08 * 50.0 / math.sqrt(300.05 * 250.05)
    big = np.sort(np.abs(lam[np.abs(lam) > 1e-6]))
    assert big.size == 2 and np.max(np.abs(big / wn - 1)) < 1e-6 and np.max(np.abs(lam.real)) < 1e-9


@pytest.mark.skipif(not PD, reason="TITOP_PD_CONTROLLER not set")
def test_controller_library():
    s = titop.Sim(titop.Spec(text=SPEC_PD))
    s.set_method("rk4", step=0.01)
    s.set_record_interval(0.05)
    th0, jx, kp, kd, h = 0.01, 300.06, 300.06, 420.084, 0.05
    s.set_state(**{"bus.q0": math.cos(th0 / 2), "bus.q1": math.sin(th0 / 2)})
    s.load_controller(PD, f"kp={kp} kd={kd} rate=20 wheel=rwx.Tm:1,0,0 wheel=rwy.Tm:0,1,0 wheel=rwz.Tm:0,0,1")
    s.run(10.0)
    y, yn = s.history("y"), s.names("outputs")
    th = 2 * np.arctan2(y[:, yn.index("bus.q1")], y[:, yn.index("bus.q0")])
    ref, w = [th0], 0.0
    for _ in range(len(th) - 1):
        tq = -kp * 2 * math.sin(ref[-1] / 2) - kd * w
        ref.append(ref[-1] + h * w + h * h * tq / (2 * jx))
        w += h * tq / jx
    assert np.max(np.abs(th - np.array(ref))) < 1e-8 * th0


def test_errors():
    with pytest.raises(titop.Error, match="nosuch"):
        titop.Sim(titop.Spec(text=SPEC_WHEEL), {"nosuch": 1.0})
    s = wheel_sim()

    def law(t, y):
        if t > 0.45:
            raise ValueError("boom")
        return None

    s.set_controller(law, rate=10.0)
    with pytest.raises(titop.Error) as e:
        s.run(1.0)
    assert isinstance(e.value.__cause__, ValueError)
    assert len(s.history("t")) == 5  # 0 .. 0.4 s kept
    with pytest.raises(titop.Error, match="cannot load"):
        s.load_controller("/nonexistent/libctl.so")


@pytest.mark.skipif(not os.environ.get("TITOP_CLI"), reason="TITOP_CLI not set")
def test_cli_equals_one_run(tmp_path):
    """`titop sim` advances in pieces (for its progress report): bit-identical to one run here."""
    import subprocess

    spec = tmp_path / "wheel.json"
    spec.write_text(SPEC_WHEEL)
    subprocess.run([os.environ["TITOP_CLI"], "sim", str(spec), "--set", "RW_speed=80", "--duration", "3", "--step",
                    "0.01", "--record", "0.1", "--input", "rw.Tm=0.1", "--csv", str(tmp_path), "--quiet"], check=True)
    x = np.loadtxt(tmp_path / "states.csv", delimiter=",", skiprows=1)
    s = wheel_sim(RW_speed=80.0)
    s.set_input("rw.Tm", 0.1)
    s.run(3.0)
    assert np.array_equal(x[:, 0], s.history("t")) and np.array_equal(x[:, 1:], s.history("x"))
