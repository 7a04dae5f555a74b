"""ESA pointing error metrics (titop/metrics.h, docs/metrics.md): index series and their
statistics from time histories, and index variances in the frequency domain from a PSD or
a state-space model driven by noise.

Indices: "APE", "MPE", "RPE" (convention rpe = "pooled", "end" or "centre"), "PDE", "PRE";
windows dt (s) and, for PDE and PRE, dts (start-to-start separation, s); ts the sample period.
Angles in rad. A 2-axis error (the LOS) is given as an (n, 2) array: the index of the norm.
"""
import ctypes

import numpy as np

from ._lib import c_double_p, check, lib, size_t, voidp

INDICES = ("APE", "MPE", "RPE", "PDE", "PRE")
RPE_CONVENTIONS = ("pooled", "end", "centre")
WEIGHTS = ("exact", "sampled", "peet")
INTERPRETATIONS = ("temporal", "ensemble", "mixed")


class CMetricsSpec(ctypes.Structure):
    _fields_ = [("index", ctypes.c_int), ("rpe", ctypes.c_int), ("dt", ctypes.c_double), ("dts", ctypes.c_double),
                ("ts", ctypes.c_double), ("weight", ctypes.c_int)]


class CMetricsResult(ctypes.Structure):
    _fields_ = [("label", ctypes.c_char_p), ("interp", ctypes.c_int), ("naxes", size_t), ("nrun", size_t),
                ("len", size_t), ("p", ctypes.c_double), ("mean", ctypes.c_double), ("std", ctypes.c_double),
                ("rms", ctypes.c_double), ("maxabs", ctypes.c_double), ("value", ctypes.c_double),
                ("worst", size_t)]


lib.titop_metrics_label.restype = ctypes.c_char_p
lib.titop_metrics_label.argtypes = [ctypes.POINTER(CMetricsSpec)]


def _choice(name, value, options):
    if value not in options:
        raise ValueError(f"{name} = {value!r}: one of {', '.join(options)}")
    return options.index(value)


def _spec(index, dt=None, dts=None, ts=1.0, rpe="pooled", weight="exact"):
    s = CMetricsSpec()
    check(lib.titop_metrics_spec_defaults(ctypes.byref(s)))
    s.index = _choice("index", index, INDICES)
    s.rpe = _choice("rpe", rpe, RPE_CONVENTIONS)
    s.weight = _choice("weight", weight, WEIGHTS)
    if dt is not None:
        s.dt = float(dt)
    if dts is not None:
        s.dts = float(dts)
    s.ts = float(ts)
    return s


def _axes(e):
    """(n,) or (n, 2) -> column-major n x naxes doubles."""
    e = np.asarray(e, dtype=float)
    if e.ndim == 1:
        e = e[:, None]
    if e.ndim != 2 or e.shape[1] not in (1, 2):
        raise ValueError(f"e has shape {e.shape}: (n,) for one axis or (n, 2) for the 2-axis angle")
    return np.asfortranarray(e)


def label(index, rpe="pooled"):
    """The label an index is reported with, e.g. "RPE[end]" (the convention is always stated)."""
    s = _spec(index, rpe=rpe)
    return lib.titop_metrics_label(ctypes.byref(s)).decode()


def series(e, index, ts, dt=None, dts=None, rpe="pooled"):
    """The index series of one record: e (n,) or (n, 2) in rad sampled every ts seconds.
    APE: e (or |e|); MPE: window means; RPE: e at the window end or centre minus the window
    mean, or (pooled) the RMS of the window's deviations from its mean; PDE: the difference of
    two window means dts apart (titop_metrics_series)."""
    s = _spec(index, dt, dts, ts, rpe)
    x = _axes(e)
    n = size_t()
    check(lib.titop_metrics_series_len(ctypes.byref(s), size_t(x.shape[0]), ctypes.byref(n)))
    out = np.zeros(n.value)
    check(lib.titop_metrics_series(ctypes.byref(s), size_t(x.shape[0]), size_t(x.shape[1]),
                                   x.ctypes.data_as(c_double_p), out.ctypes.data_as(c_double_p)))
    return out


def evaluate(runs, index, ts, p=0.95, interpretation="temporal", dt=None, dts=None, rpe="pooled"):
    """Statistics of |index| over runs: runs is (nrun, n) or (nrun, n, 2) (a single 1-axis record
    may be given as (n,)). Returns a dict with label, value (the p-quantile of the interpretation:
    temporal: per run over time, the worst run; ensemble: per time over runs, the worst time;
    mixed: pooled), mean, std, rms, maxabs, worst, len, nrun (titop_metrics_eval)."""
    r = np.asarray(runs, dtype=float)
    if r.ndim == 1:
        r = r[None, :]
    if r.ndim == 2:
        r = r[:, :, None]
    if r.ndim != 3 or r.shape[2] not in (1, 2):
        raise ValueError(f"runs has shape {np.shape(runs)}: (nrun, n) or (nrun, n, 2)")
    nrun, n, naxes = r.shape
    e = np.asfortranarray(np.transpose(r, (1, 2, 0)))  # n x naxes x nrun, column-major
    s = _spec(index, dt, dts, ts, rpe)
    res = CMetricsResult()
    check(lib.titop_metrics_eval(ctypes.byref(s), ctypes.c_int(_choice("interpretation", interpretation,
                                                                       INTERPRETATIONS)),
                                 ctypes.c_double(p), size_t(nrun), size_t(n), size_t(naxes),
                                 e.ctypes.data_as(c_double_p), ctypes.byref(res)))
    return {"label": res.label.decode(), "interpretation": interpretation, "p": res.p, "value": res.value,
            "mean": res.mean, "std": res.std, "rms": res.rms, "maxabs": res.maxabs, "worst": res.worst,
            "len": res.len, "nrun": res.nrun, "naxes": res.naxes}


def quantile(x, p):
    """The order statistic x_(ceil(p n)) of the values (titop_metrics_quantile)."""
    x = np.ascontiguousarray(np.ravel(x), dtype=float)
    q = ctypes.c_double()
    check(lib.titop_metrics_quantile(size_t(x.size), x.ctypes.data_as(c_double_p), ctypes.c_double(p),
                                     ctypes.byref(q)))
    return q.value


def _factor(fn, p):
    k = ctypes.c_double()
    check(fn(ctypes.c_double(p), ctypes.byref(k)))
    return k.value


def gauss_factor(p):
    """k with P(|x| <= k sigma) = p for a Gaussian x (1.96 at 0.95)."""
    return _factor(lib.titop_metrics_gauss_factor, p)


def rayleigh_factor(p):
    """k with P(|x| <= k sigma) = p for a circular Gaussian 2-axis x (2.4477 at 0.95)."""
    return _factor(lib.titop_metrics_rayleigh_factor, p)


def wilks_runs(p, confidence=0.95):
    """Runs n so that the worst of n bounds the p-quantile with the given confidence (59 for 0.95, 0.95)."""
    n = size_t()
    check(lib.titop_metrics_wilks_runs(ctypes.c_double(p), ctypes.c_double(confidence), ctypes.byref(n)))
    return n.value


def weight(w, index, dt=None, dts=None, ts=1.0, rpe="pooled", kind="exact"):
    """The frequency-domain weighting function W(w) of an index (docs/metrics.md, simulation.md C.3)."""
    s = _spec(index, dt, dts, ts, rpe, kind)
    w = np.ascontiguousarray(np.ravel(w), dtype=float)
    out = np.zeros(w.size)
    check(lib.titop_metrics_weight_eval(ctypes.byref(s), size_t(w.size), w.ctypes.data_as(c_double_p),
                                        out.ctypes.data_as(c_double_p)))
    return out


def psd_var(w, psd, index, dt=None, dts=None, ts=1.0, rpe="pooled", kind="exact", reltol=0.0):
    """(variance, error estimate) of an index for a stationary error of two-sided PSD psd(w)
    sampled on the grid w (rad/s): (1/pi) int W(w) S(w) dw (titop_metrics_psd_var)."""
    s = _spec(index, dt, dts, ts, rpe, kind)
    w = np.ascontiguousarray(np.ravel(w), dtype=float)
    S = np.ascontiguousarray(np.ravel(psd), dtype=float)
    if S.size != w.size:
        raise ValueError(f"psd has {S.size} values for {w.size} frequencies")
    var, err = ctypes.c_double(), ctypes.c_double()
    check(lib.titop_metrics_psd_var(ctypes.byref(s), size_t(w.size), w.ctypes.data_as(c_double_p),
                                    S.ctypes.data_as(c_double_p), ctypes.c_double(reltol), ctypes.byref(var),
                                    ctypes.byref(err)))
    return var.value, err.value


def ss_var(a, b, c, d, index, outputs=None, q=None, dt=None, dts=None, ts=1.0, rpe="pooled", kind="exact",
           reltol=0.0):
    """(variances, error estimates) of an index of the outputs (indices, default all) of
    G = C (sI - A)^-1 B + D driven by white noise of intensity q (default I)
    (titop_metrics_ss_var)."""
    arrs = [np.asfortranarray(np.atleast_2d(np.asarray(x, dtype=float))) for x in (a, b, c, d)]
    nx, nu, ny = arrs[0].shape[0], arrs[1].shape[1], arrs[2].shape[0]
    g = voidp()
    check(lib.titop_ss_new(size_t(nx), size_t(nu), size_t(ny), *(x.ctypes.data_as(c_double_p) for x in arrs),
                           ctypes.byref(g)))
    try:
        sel = np.ascontiguousarray(range(ny) if outputs is None else outputs, dtype=np.uintp)
        qm = None if q is None else np.asfortranarray(np.atleast_2d(np.asarray(q, dtype=float)))
        var, err = np.zeros(sel.size), np.zeros(sel.size)
        s = _spec(index, dt, dts, ts, rpe, kind)
        check(lib.titop_metrics_ss_var(ctypes.byref(s), g, size_t(sel.size),
                                       sel.ctypes.data_as(ctypes.POINTER(size_t)),
                                       None if qm is None else qm.ctypes.data_as(c_double_p), None, None,
                                       ctypes.c_double(reltol), var.ctypes.data_as(c_double_p),
                                       err.ctypes.data_as(c_double_p)))
        return var, err
    finally:
        lib.titop_ss_free(g)
