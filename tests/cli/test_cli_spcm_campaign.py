"""The baseline laws on the default scenario, nominal and dispersed (issue 9, "What must be shown" 3).

Long: about 51 missions of 2.5 min of CPU each (an hour on two cores), so it carries the CTest
label `long` and the suite's default run (scripts/run_tests.sh: ctest -LE long) leaves it out;
run it with `ctest --test-dir build -L long` or scripts/run_campaign.sh. The campaign directory
(TITOP_SPCM_CAMPAIGN_DIR, default build/spcm_campaign) is resumed when run again.

Oracles: every requirement of data/scenario.json holds (the `.pass` columns and the values
against the bounds evaluated here from the scenario file's expressions) on the nominal SPCM and on
each of TITOP_SPCM_CAMPAIGN_N (default 50) spacecraft drawn from the parameter distributions,
with no failed run; the summary names the worst case of each requirement with its parameters
(the row of the CSV with the largest value).
"""
import csv
import json
import math
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
CLI = os.environ.get("TITOP_CLI", "titop")
N = int(os.environ.get("TITOP_SPCM_CAMPAIGN_N", "50"))
DIR = os.environ.get("TITOP_SPCM_CAMPAIGN_DIR", os.path.join(ROOT, "build", "spcm_campaign"))
SPEC = os.path.join(ROOT, "data", "spcm.json")
SCEN = os.path.join(ROOT, "data", "scenario.json")
SIM = ["--method", "exprk4", "--step", "0.005"]


def bounds():
    """The requirement bounds (rad) from data/scenario.json's own expressions."""
    sc = json.load(open(SCEN))
    env = {"pi": math.pi, "deg": math.pi / 180, "rpm": math.pi / 30}
    for k, v in sc.get("constants", {}).items():
        env[k] = eval(str(v).replace("^", "**"), {"__builtins__": {}}, env)
    return {r["name"]: float(eval(str(r["bound"]).replace("^", "**"), {"__builtins__": {}}, env))
            for r in sc["requirements"]}


def test_nominal_and_dispersed(tmp_path):
    b = bounds()
    nom = tmp_path / "nominal"
    subprocess.run([CLI, "mission", SPEC, "--scenario", SCEN, *SIM, "--margins", "-1", "--no-report", "--quiet",
                    "-o", str(nom)], check=True)
    res = json.load(open(nom / "results.json"))
    for q in res["requirements"]:
        print("nominal %-6s %.4g\" (bound %.4g\")" % (q["name"], q["value_arcsec"], q["bound_arcsec"]))
        assert q["evaluated"] and q["pass"] and q["value"] <= b[q["name"]], q["name"]
    p = subprocess.run([CLI, "campaign", SPEC, "--scenario", SCEN, "-n", str(N), "--seed", "1", *SIM, "-o", DIR])
    assert p.returncode == 0
    rows = list(csv.DictReader(open(os.path.join(DIR, "results.csv"))))
    assert len(rows) == N
    bad = [r["run"] for r in rows if r["status"].startswith("TITOP_E")]
    assert not bad, "failed runs: %s" % bad
    summ = json.load(open(os.path.join(DIR, "summary.json")))
    for name, bound in b.items():
        v = [float(r[name]) for r in rows]
        worst = max(range(N), key=lambda i: v[i])
        m = next(x for x in summ["metrics"] if x["name"] == name)
        assert m["worst"]["run"] == int(rows[worst]["run"])
        assert m["worst"]["parameters"] and all(float(rows[worst][k]) == x for k, x in m["worst"]["parameters"].items())
        print("%-6s worst %.4g\" in run %s (bound %.4g\"), %d of %d within" % (
            name, v[worst] * 206264.806, rows[worst]["run"], bound * 206264.806, sum(x <= bound for x in v), N))
        assert all(x <= bound for x in v), "%s exceeds its bound in runs %s" % (
            name, [rows[i]["run"] for i in range(N) if v[i] > bound])
        assert all(r[name + ".pass"] == "1" for r in rows)
    assert all(r["all_pass"] == "1" for r in rows)
