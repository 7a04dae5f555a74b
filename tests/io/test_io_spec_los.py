"""The SPCM telescope's line of sight from the spec ("optics", issue 6 items 2, 5 and the FSM input).

Built by `titop build` (the command, as users do) and evaluated here with numpy dense solves
C (jwI - A)^-1 B + D of the exported nominal model:
- rigid-body regime: at 1e-3 rad/s, far below every flexible mode, the LOS equals the attitude
  of the optical bench (an attitude sensor added on the bench, its frame the bench frame) for
  every bus wrench input: the frame, orientation and sign wiring of the spec; the fine
  guidance sensor, which measures the telescope (`"telescope": "LOS"`), gives the LOS itself;
- the FSM feedthrough equals the closed form 2 L / F and sqrt(2) L / F (L = FSM to focus,
  F = f1 f2 / (f1 + f2 - d) of the two-mirror telescope, f2 < 0 for the convex secondary);
- isolation (item 5): from the wheel imbalance inputs, the LOS relative to the bus attitude
  (star tracker) is attenuated above the isolator corner frequency (9.56 Hz, the highest
  hexapod mode, data/README.md) compared with the same spacecraft whose payload is mounted
  rigidly (the hexapod replaced by a rigid body of the same mass, inertia and ports);
- bad "optics" fields are named with their JSON path.
Run by /usr/bin/python3 -m pytest with TITOP_CLI set (CTest io.spec_los).
"""
import copy
import json
import os
import subprocess

import numpy as np
import pytest
import scipy.io

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SPCM = os.path.join(ROOT, "data", "spcm.json")
CLI = os.environ.get("TITOP_CLI", "titop")
CORNER = 9.56 * 2 * np.pi  # rad/s: the highest payload-isolator mode (spcm-data.md, data/README.md)


def build(spec, tmp_path, name):
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps(spec))
    out = tmp_path / f"{name}.mat"
    r = subprocess.run([CLI, "build", str(path), "-o", str(out), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    m = scipy.io.loadmat(out)
    names = lambda key: [str(x[0]) for x in m[key].ravel()]  # noqa: E731
    return m["A"], m["B"], m["C"], m["D"], names("InputName"), names("OutputName")


def response(model, ins, outs, w):
    a, b, c, d, iname, oname = model
    ii = [iname.index(x) for x in ins]
    oo = [oname.index(x) for x in outs]
    eye = np.eye(a.shape[0])
    return np.array([c[oo] @ np.linalg.solve(1j * wk * eye - a, b[:, ii]) + d[np.ix_(oo, ii)] for wk in w])


def sigma_max(g):
    return np.array([np.linalg.svd(x, compute_uv=False)[0] for x in g])


@pytest.fixture(scope="module")
def spcm():
    with open(SPCM) as f:
        spec = json.load(f)
    assert '"file"' not in json.dumps(spec)  # no data file: the copies below may live anywhere
    return spec


@pytest.fixture(scope="module")
def models(spcm, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("los")
    rigid = copy.deepcopy(spcm)
    for b in rigid["bodies"]:
        if b["name"] == "iso":
            b.pop("hexapod")
            b["type"] = "rigid"
            b["description"] = "the payload mounted rigidly (no isolator)"
    probe = copy.deepcopy(spcm)
    probe["sensors"].append({"name": "BENCH", "type": "fgs", "body": "iso", "position": [0, 0, 0.5]})
    probe["outputs"].append("BENCH.*")
    return build(probe, tmp, "iso"), build(rigid, tmp, "rigid")


def test_los_equals_bench_attitude_in_the_rigid_body_regime(models):
    iso, _ = models
    ins = ["bus.P.Fx", "bus.P.Fy", "bus.P.Fz", "bus.P.Mx", "bus.P.My", "bus.P.Mz"]
    g_los = response(iso, ins, ["LOS.thx", "LOS.thy"], [1e-3])[0]
    g_bench = response(iso, ins, ["BENCH.thx", "BENCH.thy"], [1e-3])[0]
    err = np.abs(g_los - g_bench).max() / np.abs(g_bench).max()
    print(f"LOS vs bench attitude at 1e-3 rad/s: {err:.2e}")
    assert err < 1e-8
    # the FGS in the focal plane measures the line of sight itself, at every frequency
    a, b, c, d, iname, oname = iso
    for x, y in (("FGS.thx", "LOS.thx"), ("FGS.thy", "LOS.thy")):
        assert np.array_equal(c[oname.index(x)], c[oname.index(y)]) and np.array_equal(d[oname.index(x)], d[oname.index(y)])
    # the torque about x turns the LOS about x: the sign convention (thx = +rotation about x)
    assert g_los[0, 3].real < 0 and abs(g_los[0, 3]) > 100 * abs(g_los[0, 4])


def test_fsm_feedthrough(models):
    iso, _ = models
    d = response(iso, ["LOS.fsm_tip", "LOS.fsm_tilt"], ["LOS.thx", "LOS.thy"], [1e6])[0].real
    f1, f2, sep, bfd, fsm = 5.52 / 2, -0.679 / 2, 2.4530355, 0.75, 0.375
    focal = f1 * f2 / (f1 + f2 - sep)
    lever = bfd - fsm
    expect = np.array([[0.0, -np.sqrt(2) * lever / focal], [2 * lever / focal, 0.0]])
    print(f"F = {focal:.6f} m; FSM gain {d.tolist()}")
    # the detector sits 6.4e-5 m (2e-5 of the M2-to-focus distance) short of the paraxial focus
    # (docs/optics.md): the plate scale there, hence the gain, differs from 1/F by that fraction
    assert np.abs(d - expect).max() < 1e-4 * 2 * lever / focal


def test_isolator_attenuates_the_los(models):
    iso, rigid = models
    ins = [x for x in iso[4] if ".imb." in x]
    assert len(ins) == 16
    w = np.linspace(3 * CORNER, 10 * CORNER, 50)
    los_i = sigma_max(response(iso, ins, ["LOS.thx", "LOS.thy"], w))
    los_r = sigma_max(response(rigid, ins, ["LOS.thx", "LOS.thy"], w))
    bus_i = sigma_max(response(iso, ins, ["STR.thx", "STR.thy"], w))
    bus_r = sigma_max(response(rigid, ins, ["STR.thx", "STR.thy"], w))
    trans = (los_i / bus_i) / (los_r / bus_r)
    print(f"3-10 x corner: LOS/bus isolated over rigid, max {trans.max():.3f}; LOS ratio max {(los_i / los_r).max():.3f}")
    assert trans.max() < 0.2
    assert (los_i / los_r).max() < 0.5
    # well below the corner the isolator is rigid: the two models agree
    low = [0.1 * CORNER / 10]
    lo_i = sigma_max(response(iso, ins, ["LOS.thx", "LOS.thy"], low))
    lo_r = sigma_max(response(rigid, ins, ["LOS.thx", "LOS.thy"], low))
    assert abs(lo_i[0] / lo_r[0] - 1) < 0.01


def bad(spcm, edit):
    spec = copy.deepcopy(spcm)
    edit(spec["optics"][0], spec)
    return spec


BAD = [
    ("unknown body", lambda o, s: o["m1"].update(body="nobody"), "optics[0].m1.body", "unknown body"),
    ("fold along the axis", lambda o, s: o["telescope"].update(fold=[0, 0, 1]), "optics[0].telescope", "fold"),
    ("across a joint", lambda o, s: o.update(detector={"body": "sa1", "position": [1, 0, 0]}), "optics[0].detector",
     "joint"),
    ("frame port carrying a body", lambda o, s: o["frame"].update(port="tel"), "optics[0].frame.port", "carries body"),
    ("negative radius", lambda o, s: o["telescope"].update(r1=-5.52), "optics[0].telescope", "r1"),
    ("duplicate name", lambda o, s: s["optics"].append(copy.deepcopy(o)), "optics[1].name", "another telescope"),
    ("unknown field", lambda o, s: o.update(m3={"body": "tel", "port": "m1"}), "optics[0].m3", "unknown field"),
    ("FGS on an unknown telescope", lambda o, s: [x.update(telescope="HST") for x in s["sensors"] if x["name"] == "FGS"],
     "telescope", "no telescope 'HST'"),
    ("gyro on a telescope", lambda o, s: [x.update(telescope="LOS") for x in s["sensors"] if x["name"] == "GYRf"],
     "telescope", "only a fine guidance sensor"),
]


@pytest.mark.parametrize("what,edit,path,phrase", BAD, ids=[b[0] for b in BAD])
def test_bad_optics(spcm, tmp_path, what, edit, path, phrase):
    spec = bad(spcm, edit)
    f = tmp_path / "bad.json"
    f.write_text(json.dumps(spec))
    r = subprocess.run([CLI, "validate", str(f)], capture_output=True, text=True)
    assert r.returncode == 1, (what, r.stdout)
    assert path in r.stderr and phrase in r.stderr, r.stderr
