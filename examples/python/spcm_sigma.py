#!/usr/bin/python3
"""spcm_sigma.py -- the SPCM from Python: build it from its spec, export it, and draw the singular
values of three transfers to PNG (the figures of the benchmark paper's kind).

Problem. data/spcm.json through the binding (titop.Spec(...).build()); the model written to
spcm_py.mat; sigma plots (titop's frequency response, 0.001 to 1000 rad/s) of
  1. the external torque on the bus -> star-tracker attitude   (bus.P.Mx..Mz -> STR.th*)
  2. the four wheel motor torques   -> FGS angles              (rw?.Tm -> FGS.th*)
  3. the wheels' imbalance forces   -> FGS angles              (rw?.imb.F* -> FGS.th*)
at the nominal parameters and at 20 Monte Carlo samples of the uncertain box.
Check (independent oracle). Below the lowest flexible mode the spacecraft is a rigid body: the
torque -> attitude transfer tends to J^-1 / w^2 with J the composite inertia about the centre of
mass. The largest singular value at 1e-4 rad/s (times w^2) must equal the largest eigenvalue of
J^-1, J computed here with numpy from the static gain of bus.P.F,M -> bus.P.a (the inverse of the
6 x 6 rigid mass matrix: J at the CoM is its Schur complement), to 1e-3 relative (the slosh modes
at 0.07 rad/s are 700 times above). Exits 1 on a mismatch.
Usage: TITOP_LIB=build/libtitop.so /usr/bin/python3 examples/python/spcm_sigma.py [OUTDIR]
"""
import os
import sys

import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "python"))
import titop  # noqa: E402

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(out, exist_ok=True)
    model, info = titop.Spec(os.path.join(ROOT, "data", "spcm.json")).build()
    model.write_mat(os.path.join(out, "spcm_py.mat"), source="examples/python/spcm_sigma.py")
    print(f"SPCM: {info['nx']} states, {info['nw']} Delta channels, {info['nu']} inputs, {info['ny']} outputs")
    ins, outs = model.names("inputs"), model.names("outputs")
    w = np.logspace(-3, 3, 600)
    cases = [("bus torque -> star-tracker attitude", [i for i in ins if i.startswith("bus.P.M")],
              [o for o in outs if o.startswith("STR.")], "rad/(N m)"),
             ("wheel motor torques -> FGS angles", [i for i in ins if i.endswith(".Tm")],
              [o for o in outs if o.startswith("FGS.")], "rad/(N m)"),
             ("wheel imbalance forces -> FGS angles", [i for i in ins if ".imb.F" in i],
              [o for o in outs if o.startswith("FGS.")], "rad/N")]
    samples = model.sample(20, 2024)
    blocks = [b["name"] for b in model.blocks()]
    for k, (title, cin, cout, unit) in enumerate(cases):
        sub = model.select(cout, cin)
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for s in samples:
            sv = sub.sigma(w, **dict(zip(blocks, s)))
            ax.loglog(w, sv[0], color="0.75", lw=0.6)
        sv = sub.sigma(w)
        for i in range(sv.shape[0]):
            ax.loglog(w, sv[i], color="C0", lw=1.2, label="nominal" if i == 0 else None)
        ax.set_xlabel("frequency (rad/s)")
        ax.set_ylabel(f"singular values ({unit})")
        ax.set_title(f"SPCM: {title}\n(grey: 20 samples of the uncertain box)")
        ax.grid(True, which="both", lw=0.3)
        ax.legend()
        path = os.path.join(out, f"spcm_sigma_{k + 1}.png")
        fig.savefig(path, dpi=110, bbox_inches="tight")
        plt.close(fig)
        print(f"wrote {path}")
    # check: the rigid-body asymptote of torque -> attitude against the composite inertia
    rigid = model.select([o for o in outs if o.startswith("bus.P.a")], [i for i in ins if i.startswith("bus.P.")])
    a, b, c, d = rigid.nominal()
    # quasi-static gain at 1e-3 rad/s: the flexible modes (the first at 7.1 rad/s) contribute
    # (w / w1)^2 = 2e-8 there, while a lower w would amplify the round-off couplings of the
    # reduced realisation's rigid-body integrators by 1 / w^2 (1e12 at 1e-6 rad/s)
    g0 = np.real(c @ np.linalg.solve(1j * 1e-3 * np.eye(a.shape[0]) - a, b) + d)
    dp = np.linalg.inv(g0)                                                           # rigid mass at the bus point
    m, mr = dp[0, 0], dp[3:, :3]
    j_cm = dp[3:, 3:] - mr @ mr.T / m                                                # inertia about the CoM
    ref = np.max(np.linalg.eigvalsh(np.linalg.inv(j_cm)))
    sub = model.select(cases[0][2], cases[0][1])
    got = sub.sigma([1e-4])[0, 0] * 1e-4 ** 2
    err = abs(got - ref) / ref
    print(f"rigid asymptote: sigma_max(w) w^2 = {got:.6e} at 1e-4 rad/s, max eig J_cm^-1 = {ref:.6e}, "
          f"relative error {err:.2e}")
    ok = err < 1e-3
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
