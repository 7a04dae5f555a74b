"""The metrics binding (titop.metrics) against independent oracles computed here with numpy
and scipy: window means by cumulative sums, the RPE and PDE series by their definitions,
the Gaussian and Rayleigh factors and the Wilks run count in closed form, and the frequency-domain
variances of an Ornstein-Uhlenbeck error 1/(s + a) driven by white noise against the closed
forms of its variance and of its window mean's variance. Run by /usr/bin/python3 -m pytest
(CTest python.metrics)."""
import math
import os
import sys

import numpy as np
import pytest
import scipy.stats

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
import titop  # noqa: E402
from titop import metrics  # noqa: E402

TS, N, DT = 0.1, 2000, 10.0  # 100-sample windows


@pytest.fixture(scope="module")
def record():
    rng = np.random.default_rng(7)
    t = np.arange(N) * TS
    return 1e-5 * np.sin(2 * np.pi * t / 37.0) + 1e-6 * rng.standard_normal(N) + 2e-6 * t / t[-1]


def window_means(e, m):
    c = np.concatenate([[0.0], np.cumsum(e)])
    return (c[m:] - c[:-m]) / m


def test_series_against_definitions(record):
    m = int(round(DT / TS))
    assert np.array_equal(metrics.series(record, "APE", TS), record)
    assert np.max(np.abs(metrics.series(record, "MPE", TS, dt=DT) - window_means(record, m))) < 1e-18
    # RPE pooled: the RMS of each window's deviations from its mean (numpy's std of the window)
    rpe = metrics.series(record, "RPE", TS, dt=DT, rpe="pooled")
    ref = np.array([record[j:j + m].std() for j in range(N - m + 1)])
    assert rpe.shape == ref.shape and np.max(np.abs(rpe - ref)) < 1e-12 * np.max(ref)
    end = metrics.series(record, "RPE", TS, dt=DT, rpe="end")
    assert np.max(np.abs(end - (record[m - 1:] - window_means(record, m)))) < 1e-18
    # PDE: the window mean dts later minus this one
    k = int(round(300.0 / TS)) if N > 3000 else int(round(50.0 / TS))
    pde = metrics.series(record, "PDE", TS, dt=DT, dts=k * TS)
    wm = window_means(record, m)
    assert np.max(np.abs(pde - (wm[k:] - wm[:-k]))) < 1e-18
    assert metrics.label("RPE", rpe="centre") == "RPE[centre]"


def test_statistics(record):
    runs = np.stack([record, -2 * record, 0.5 * record])
    r = metrics.evaluate(runs, "APE", TS, p=0.9, interpretation="temporal")
    per_run = [np.sort(np.abs(x))[math.ceil(0.9 * N) - 1] for x in runs]
    assert r["value"] == max(per_run) and r["worst"] == 1 and r["label"] == "APE"
    mixed = metrics.evaluate(runs, "APE", TS, p=0.9, interpretation="mixed")["value"]
    assert mixed == np.sort(np.abs(runs).ravel())[math.ceil(0.9 * runs.size) - 1]
    assert metrics.quantile(np.arange(1.0, 101.0), 0.95) == 95.0
    los = metrics.evaluate(np.stack([record, record[::-1]], axis=-1)[None], "APE", TS, p=0.5)
    assert abs(los["value"] - np.median(np.hypot(record, record[::-1]))) <= np.max(np.abs(record)) * 2e-3
    assert abs(metrics.gauss_factor(0.95) - scipy.stats.norm.ppf(0.975)) < 1e-12
    assert abs(metrics.rayleigh_factor(0.95) - math.sqrt(-2 * math.log(0.05))) < 1e-12
    assert abs(metrics.rayleigh_factor(0.9973) - math.sqrt(-2 * math.log(0.0027))) < 1e-12
    assert metrics.wilks_runs(0.95, 0.95) == math.ceil(math.log(0.05) / math.log(0.95)) == 59


def test_frequency_domain_ornstein_uhlenbeck():
    a, q, dt = 0.5, 3.0, 4.0  # x' = -a x + w, E w w = q delta
    var, err = metrics.ss_var([[-a]], [[1.0]], [[1.0]], [[0.0]], "APE", q=[[q]])
    assert abs(var[0] - q / (2 * a)) < 1e-8 * q / (2 * a) and err[0] < 1e-6 * var[0]
    # the window mean of an OU process: (q / (2a)) 2 (aT - 1 + exp(-aT)) / (aT)^2
    aT = a * dt
    mpe = q / (2 * a) * 2 * (aT - 1 + math.exp(-aT)) / aT**2
    var, _ = metrics.ss_var([[-a]], [[1.0]], [[1.0]], [[0.0]], "MPE", q=[[q]], dt=dt)
    assert abs(var[0] - mpe) < 1e-8 * mpe
    # RPE pooled = APE - MPE for a stationary error (the window's mean and the deviations are
    # orthogonal when averaged over the window)
    rpe, _ = metrics.ss_var([[-a]], [[1.0]], [[1.0]], [[0.0]], "RPE", q=[[q]], dt=dt)
    assert abs(rpe[0] - (q / (2 * a) - mpe)) < 1e-8 * q / (2 * a)
    # the same from the PSD q / (w^2 + a^2) on a fine grid (truncated at 1e4 rad/s)
    w = np.concatenate([[0.0], np.logspace(-4, 4, 4001)])
    v, _ = metrics.psd_var(w, q / (w**2 + a**2), "MPE", dt=dt)
    assert abs(v - mpe) < 1e-4 * mpe


def test_bad_input(record):
    with pytest.raises(titop.Error) as e:
        metrics.series(record[:50], "MPE", TS, dt=DT)
    assert "longer" in str(e.value) or "window" in str(e.value)
    with pytest.raises(ValueError):
        metrics.series(record, "JITTER", TS)
    with pytest.raises(titop.Error):
        metrics.evaluate(record, "APE", TS, p=1.5)
    bad = record.copy()
    bad[3] = np.nan
    with pytest.raises(titop.Error) as e:
        metrics.series(bad, "APE", TS)
    assert "e[3]" in str(e.value) or "NaN" in str(e.value) or "nan" in str(e.value)
