"""`titop campaign` (issue 10, "What must be shown" 1-5; docs/campaign.md).

Campaigns of the rigid test mission (tests/mission/rigid.json: bus mass and inertia uncertain;
tests/mission/scenario_rigid.json, about 0.1 s per mission). Oracles outside the code under test:
- 1: the results table of the in-process run (-j 1) is byte-identical to that of 2 forked workers,
  of `mpirun -np 2 --oversubscribe` and of 3 shards (--shard K/3) merged; scipy reads results.mat
  and its numbers equal the CSV's.
- 2: a campaign killed (SIGKILL) mid-way and resumed gives the byte-identical table.
- 3: runs whose controller commands NaN, or crashes the process (abort), are recorded with their
  error (the NaN named; "worker died: signal 6"); the campaign completes and exits 0.
- 4: `titop campaign rerun DIR --run K` reproduces run K bit-identically, and `--report OUT` runs
  `titop mission` with the drawn --set values and --seed: its results.json equals the row exactly;
  a tampered row is reported as not reproduced (exit 1).
- 5: the quantile statements of summary.json follow the order-statistics rule computed here with
  scipy.stats.binom (the largest k with P(Bin(n, 1 - p) >= k) >= c), and their bounds are the
  k-th largest values of the CSV.
- Bad input: usage errors exit 2, a resume with other settings names the field, a truncated row
  file is named, a merge of different campaigns names the field.
Run by /usr/bin/python3 -m pytest with TITOP_CLI, TITOP_PD_CONTROLLER, TITOP_HAVE_MPI (CTest cli.campaign).
With TITOP_CAMPAIGN_SMALL=1 (the sanitizer build, where a mission costs ten times more) the same
checks run on smaller campaigns: 6 runs instead of 9, 8 instead of 16 for the resume, and the
quantile statements on 12 runs (every bound "too few runs") instead of 60.
"""
import csv
import json
import math
import os
import signal
import subprocess
import time

import numpy as np
import pytest
import scipy.io as sio
from scipy.stats import binom

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
CLI = os.environ.get("TITOP_CLI", "titop")
PD = os.environ.get("TITOP_PD_CONTROLLER")
MPI = os.environ.get("TITOP_HAVE_MPI") == "1"
SPEC = os.path.join(ROOT, "tests", "mission", "rigid.json")
SCEN = os.path.join(ROOT, "tests", "mission", "scenario_rigid.json")
SMALL = os.environ.get("TITOP_CAMPAIGN_SMALL") == "1"
N = 6 if SMALL else 9            # runs of the engine comparisons (3 shards of N / 3)
N_RESUME = 8 if SMALL else 16
N_QUANT = 12 if SMALL else 60     # 60 >= 59: the 95 % statement rests on the worst run


def titop(*args, check=0, env=None):
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, env=env)
    assert p.returncode == check, "exit %d, expected %d\nstdout: %s\nstderr: %s" % (p.returncode, check, p.stdout,
                                                                                    p.stderr)
    return p


def campaign(d, *extra, n=N, seed=5, check=0):
    return titop("campaign", SPEC, "--scenario", SCEN, "-n", n, "--seed", seed, "-o", d, "--quiet", "--no-report",
                 *extra, check=check)


def table(d):
    return open(os.path.join(d, "results.csv"), "rb").read()


def rows(d):
    with open(os.path.join(d, "results.csv")) as f:
        return list(csv.DictReader(f))


def test_engines_identical(tmp_path):
    serial, forked, merged = tmp_path / "serial", tmp_path / "forked", tmp_path / "merged"
    campaign(serial, "-j", 1)
    campaign(forked, "-j", 2)
    assert table(serial) == table(forked)
    shards = []
    for k in (1, 2, 3):
        shards.append(tmp_path / ("shard%d" % k))
        campaign(shards[-1], "--shard", "%d/3" % k, "-j", 1)
        assert len(rows(shards[-1])) == N // 3
    titop("campaign", "merge", "-o", merged, *shards, "--quiet", "--no-report")
    assert table(serial) == table(merged)
    if MPI:
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                   OMPI_MCA_btl="self,vader")
        # OpenMPI keeps its own allocations to the end of the process: no leak check under mpirun
        env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + ":detect_leaks=0"
        mpi = tmp_path / "mpi"
        p = subprocess.run(["mpirun", "-np", "2", "--oversubscribe", CLI, "campaign", SPEC, "--scenario", SCEN, "-n",
                            str(N), "--seed", "5", "-o", str(mpi), "--quiet", "--no-report"],
                           capture_output=True, text=True, env=env)
        assert p.returncode == 0, p.stderr
        assert table(serial) == table(mpi)
    # the .mat holds the same numbers (scipy as the reader)
    m = sio.loadmat(os.path.join(serial, "results.mat"))
    r = rows(serial)
    pn = str(m["parameter_names"][0]).split(",")
    mn = str(m["metric_names"][0]).split(",")
    assert pn == ["m_bus", "J_xx", "J_yy", "J_zz"] and mn[0] == "APE1" and mn[-1] == "all_pass"
    assert np.array_equal(m["run"].ravel(), [int(x["run"]) for x in r])
    assert np.array_equal(m["seed"].ravel(), [int(x["seed"]) for x in r])
    P = np.array([[float(x[p]) for p in pn] for x in r])
    M = np.array([[float(x[c]) for c in mn] for x in r])
    assert np.array_equal(m["parameters"], P)
    fin = m["metrics_finite"].astype(bool)
    assert np.array_equal(fin, np.isfinite(M)) and np.array_equal(m["metrics"][fin], M[fin])
    # each run's own seed and spacecraft: all different, inside the declared ranges
    assert len({x["seed"] for x in r}) == len(r)
    assert np.all((P[:, 0] >= 475) & (P[:, 0] <= 525) & (P[:, 1] >= 270) & (P[:, 1] <= 330))


def test_resume_after_kill(tmp_path):
    ref, cut = tmp_path / "ref", tmp_path / "cut"
    campaign(ref, "-j", 1, n=N_RESUME)
    p = subprocess.Popen([CLI, "campaign", SPEC, "--scenario", SCEN, "-n", str(N_RESUME), "--seed", "5", "-o", str(cut),
                          "--quiet", "--no-report", "-j", "2"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    runs = os.path.join(cut, "runs")
    t0 = time.time()
    while time.time() - t0 < 60:
        if os.path.isdir(runs) and len([f for f in os.listdir(runs) if f.endswith(".json")]) >= N_RESUME // 4:
            break
        time.sleep(0.02)
    p.send_signal(signal.SIGKILL)
    p.wait()
    time.sleep(0.3)  # the workers die with the master (PR_SET_PDEATHSIG)
    done = len([f for f in os.listdir(runs) if f.endswith(".json")])
    time.sleep(0.5)
    assert len([f for f in os.listdir(runs) if f.endswith(".json")]) == done, "a worker outlived its master"
    print("killed after %d of %d runs" % (done, N_RESUME))
    assert N_RESUME // 4 <= done < N_RESUME
    q = titop("campaign", SPEC, "--scenario", SCEN, "-n", N_RESUME, "--seed", 5, "-o", cut, "--no-report", "-j", 2)
    assert "%d of %d runs to do" % (N_RESUME - done, N_RESUME) in q.stderr
    assert table(ref) == table(cut)
    # resuming a finished campaign does nothing and changes nothing
    q = titop("campaign", SPEC, "--scenario", SCEN, "-n", N_RESUME, "--seed", 5, "-o", cut, "--no-report")
    assert "0 of %d runs to do" % N_RESUME in q.stderr and table(ref) == table(cut)


def pd_args(extra):
    """examples/c/pd_controller.c flying the rigid mission (as tests/cli/test_cli_mission.py), plus extra."""
    b = math.atan(math.sqrt(2.0))
    wheels = " ".join("wheel=rw%d.Tm:%.17g,%.17g,%.17g" % (k + 1, math.sin(b) * math.cos(math.radians(45 + 90 * k)),
                                                           math.sin(b) * math.sin(math.radians(45 + 90 * k)), math.cos(b))
                      for k in range(4))
    mount = "mount=%.17g,0,%.17g,0" % (math.cos(math.radians(-15)), math.sin(math.radians(-15)))
    return "reference=mission gyro=GYR kp=27 kd=144 %s %s %s" % (mount, wheels, extra)


def test_failures_recorded(tmp_path):
    assert PD, "TITOP_PD_CONTROLLER is not set (examples/c/pd_controller.c)"
    d = tmp_path / "nan"
    campaign(d, "--controller", PD, "--controller-args", pd_args("nan_at=2"), "-j", 2, n=4)
    r = rows(d)
    assert len(r) == 4 and all(x["status"] == "TITOP_E_NONFINITE" for x in r)
    assert all("NaN" in x["message"] or "nan" in x["message"].lower() for x in r), r[0]["message"]
    assert all(x["APE1"] == "nan" for x in r)
    s = json.load(open(os.path.join(d, "summary.json")))
    assert s["runs_failed"] == 4 and [f["run"] for f in s["failures"]] == [0, 1, 2, 3]
    print("a NaN command:", r[0]["message"])
    # a controller that aborts its process: the worker dies, its run is recorded, the rest go on
    d = tmp_path / "abort"
    campaign(d, "--controller", PD, "--controller-args", pd_args("abort_at=2"), "-j", 2, n=3)
    r = rows(d)
    assert len(r) == 3 and all(x["status"] == "TITOP_E_STATE" and "worker died" in x["message"] for x in r)
    print("a crash:", r[0]["message"])
    # a failed run is reproduced as such
    assert "bit-identically" in titop("campaign", "rerun", tmp_path / "nan", "--run", 1).stdout


def test_rerun(tmp_path):
    d = tmp_path / "c"
    campaign(d, "-j", 2, n=6)
    p = titop("campaign", "rerun", d, "--run", 4)
    assert "run 4 reproduced bit-identically" in p.stdout
    out = tmp_path / "worst"
    titop("campaign", "rerun", d, "--run", 4, "--report", out, "--quiet")
    res = json.load(open(os.path.join(out, "results.json")))
    row = rows(d)[4]
    for q in res["requirements"]:
        assert q["value"] == float(row[q["name"]]), q["name"]  # the same bits through --set and --seed
    assert res["science_time"] == float(row["science_time"]) and int(res["seed"]) == int(row["seed"])
    assert os.path.getsize(os.path.join(out, "attitude.png")) > 1000
    # a tampered row is not reproduced
    f = os.path.join(d, "runs", "run_000002.json")
    j = json.load(open(f))
    j["metrics"]["APE1"] *= 1.0 + 1e-15
    json.dump(j, open(f, "w"), indent="\t")
    p = titop("campaign", "rerun", d, "--run", 2, check=1)
    assert "DIFFERS" in p.stdout and "NOT reproduced" in p.stdout


def test_quantile_statements(tmp_path):
    d = tmp_path / "q"
    titop("campaign", SPEC, "--scenario", SCEN, "-n", N_QUANT, "--seed", 9, "-o", d, "--quiet")  # with the report
    s = json.load(open(os.path.join(d, "summary.json")))
    r = rows(d)
    checked = 0
    for m in s["metrics"]:
        for q in m.get("quantiles", []):
            n, p, c = q["runs"], q["probability"], q["confidence"]
            assert n == N_QUANT
            k = 0
            for j in range(n, 0, -1):
                if binom.sf(j - 1, n, 1 - p) >= c:  # P(X >= j)
                    k = j
                    break
            assert q["order"] == k, (m["name"], p)
            need = next(j for j in range(1, 5000) if 1 - p ** j >= c)
            assert q["runs_needed"] == need
            v = np.array([float(x[m["name"]]) for x in r])
            if k:
                want = np.sort(v)[::-1][k - 1] if q["side"] == "upper" else np.sort(v)[k - 1]
                assert q["bound"] == want
                if "bound" in m:
                    assert q["met"] == (want <= m["bound"])
            else:
                assert q["bound"] is None
            checked += 1
    assert checked >= 15
    assert [q["runs_needed"] for q in s["metrics"][0]["quantiles"]] == [59, 299, 1109]
    assert [q["order"] for q in s["metrics"][0]["quantiles"]] == ([0, 0, 0] if SMALL else [1, 0, 0])
    # the worst case is the largest value, with its parameters
    ape = next(m for m in s["metrics"] if m["name"] == "APE1")
    w = max(r, key=lambda x: float(x["APE1"]))
    assert ape["worst"]["run"] == int(w["run"]) and ape["worst"]["parameters"]["J_xx"] == float(w["J_xx"])
    md = open(os.path.join(d, "summary.md")).read()
    assert "Quantile statements" in md
    assert ("| APE1 | 0.95 | 0.95 | 12 | 59 | - | too few runs |" if SMALL else "| APE1 | 0.95 | 0.95 | 60 | 59 | 1 |") in md
    for name in ("hist_APE1.png", "scatter_APE1.png", "index.html"):
        assert os.path.getsize(os.path.join(d, name)) > 500


def test_linear(tmp_path):
    d = tmp_path / "lin"
    titop("campaign", "--linear", SPEC, "--scenario", SCEN, "-n", 4, "-o", d, "--quiet", "--no-report", "-j", 2)
    r = rows(d)
    assert len(r) == 4 and all(x["status"] == "TITOP_OK" for x in r)
    for x in r:
        for ph in ("coarse", "fine"):
            assert x[ph + ".stable"] == "1"
            assert 0 < float(x[ph + ".disk_alpha"]) < 2 and float(x[ph + ".gm_db"]) > 6
            # the disk-based phase margin bounds the classical one from below
            assert float(x[ph + ".classical_pm_deg"]) >= float(x[ph + ".pm_deg"]) and float(x[ph + ".delay_margin_s"]) > 0
        for q in ("APE2", "RPE2", "APE3", "PDE3"):  # the frequency-domain budget: within the bounds, not zero
            assert 0 < float(x[q + ".fd"]) < math.radians(5 / 3600)
        # the law is the nominal's: a heavier x axis lowers the x loop's gain and its margin moves
    alphas = [float(x["coarse.disk_alpha"]) for x in r]
    assert np.ptp(alphas) > 1e-4  # the dispersed plants against one law: the margins vary


def test_bad_input(tmp_path):
    titop("campaign", SPEC, "--scenario", SCEN, "-n", 0, "-o", tmp_path / "a", check=2)
    titop("campaign", SPEC, "-n", 3, "-o", tmp_path / "a", check=2)
    titop("campaign", SPEC, "--scenario", SCEN, "-n", 3, "-o", tmp_path / "a", "--shard", "4/3", check=2)
    titop("campaign", "--linear", SPEC, "--scenario", SCEN, "-n", 3, "-o", tmp_path / "a", "--method", "rk4", check=2)
    d = tmp_path / "c"
    campaign(d, n=3)
    p = campaign(d, n=3, seed=6, check=2)
    assert "seed" in p.stderr and str(d) in p.stderr
    p = campaign(d, n=4, check=2)
    assert "runs (-n)" in p.stderr
    other = tmp_path / "other"
    campaign(other, n=3, seed=6)
    p = titop("campaign", "merge", "-o", tmp_path / "m", d, other, check=1)
    assert "seed" in p.stderr and str(other) in p.stderr
    # a truncated row: named, nothing else written
    f = os.path.join(d, "runs", "run_000001.json")
    text = open(f).read()
    open(f, "w").write(text[: len(text) // 2])
    p = campaign(d, n=3, check=1)
    assert "run_000001.json" in p.stderr and "truncated" in p.stderr
    p = titop("campaign", "rerun", tmp_path / "nothing", "--run", 0, check=1)
    assert "campaign.json" in p.stderr
    open(f, "w").write(text)
    p = titop("campaign", "rerun", d, "--run", 7, check=2)
    assert "runs 0 to 2" in p.stderr


def test_slurm_scripts(tmp_path):
    """docs/cluster.md's batch scripts, run by bash as Slurm would (its environment variables; srun
    played by mpirun): the array's slices merged and the MPI job give the serial table."""
    scripts = os.path.join(ROOT, "scripts", "slurm")
    serial = tmp_path / "serial"
    campaign(serial, "-j", 1)
    env = dict(os.environ, TITOP=CLI, SLURM_ARRAY_TASK_COUNT="3", SLURM_CPUS_PER_TASK="2")
    out = tmp_path / "array"
    for k in (1, 2, 3):
        env["SLURM_ARRAY_TASK_ID"] = str(k)
        p = subprocess.run(["bash", os.path.join(scripts, "campaign_array.sbatch"), SPEC, SCEN, str(N), "5", str(out),
                            "--quiet"], capture_output=True, text=True, env=env)
        assert p.returncode == 0, p.stderr
    p = subprocess.run(["bash", os.path.join(scripts, "campaign_merge.sbatch"), str(out)], capture_output=True,
                       text=True, env=env)
    assert p.returncode == 0, p.stderr
    assert table(serial) == table(out / "merged")
    p = subprocess.run(["bash", os.path.join(scripts, "campaign_array.sbatch"), SPEC], capture_output=True, text=True)
    assert p.returncode == 2 and "usage" in p.stderr
    if MPI:
        fake = tmp_path / "bin"
        fake.mkdir()
        (fake / "srun").write_text("#!/bin/sh\nexec mpirun -np \"$SLURM_NTASKS\" --oversubscribe \"$@\"\n")
        os.chmod(fake / "srun", 0o755)
        env = dict(os.environ, TITOP=CLI, SLURM_NTASKS="3", PATH="%s:%s" % (fake, os.environ["PATH"]),
                   OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_btl="self,vader")
        env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + ":detect_leaks=0"
        p = subprocess.run(["bash", os.path.join(scripts, "campaign_mpi.sbatch"), SPEC, SCEN, str(N), "5",
                            str(tmp_path / "mpi"), "--quiet", "--no-report"], capture_output=True, text=True, env=env)
        assert p.returncode == 0, p.stderr
        assert table(serial) == table(tmp_path / "mpi")
