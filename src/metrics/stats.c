/* stats.c -- order-statistic quantiles, the statistical interpretations (temporal, ensemble,
 * mixed) and the Gaussian, Rayleigh and Wilks factors of pointing requirements.
 *
 * References: ECSS-E-ST-60-10C "Control performance" (statistical interpretation of a
 * requirement, sections 3.2 and 4); ESSB-HB-E-003 (ESA pointing error engineering handbook,
 * PEEH); simulation.md C.1 (Rayleigh 2-axis factor), H.3 (Wilks sample size);
 * R. J. Hyndman, Y. Fan, "Sample quantiles in statistical packages", Am. Stat. 50 (1996) 361-365
 * (type 1); D. R. Musser, "Introspective sorting and selection algorithms", SPE 27 (1997) 983-993.
 */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "titop/metrics.h"
#include "err.h"
#include "metrics_internal.h"

/* ---- Algorithmic constants --------------------------------------------------
 * QGUARD      relative guard in k = ceil(p n (1 - QGUARD)): p n computed in floating point can
 *             land just above an integer (0.7 * 10 = 7.000000000000001); the guard keeps the
 *             order statistic of the exact product.
 * SELECT_EXTRA  quickselect rounds allowed beyond 2 log2(n) before the heapsort fallback.
 * GAUSS_MAXIT   safeguarded Newton iterations of the Gaussian factor (converges in < 8). */
#define QGUARD (8.0 * DBL_EPSILON)
#define SELECT_EXTRA 16
#define GAUSS_MAXIT 100

/* ---- static helpers ------------------------------------------------------- */
static void heap_sort(double *a, size_t n);
static void sift_down(double *a, size_t root, size_t n);

static void sift_down(double *a, size_t root, size_t n) {
  for (;;) {
    size_t c = 2 * root + 1;
    if (c >= n) return;
    if (c + 1 < n && a[c + 1] > a[c]) c++;
    if (!(a[c] > a[root])) return;
    double t = a[c];
    a[c] = a[root];
    a[root] = t;
    root = c;
  }
}

static void heap_sort(double *a, size_t n) {
  if (n < 2) return;
  for (size_t i = n / 2; i-- > 0;) sift_down(a, i, n);
  for (size_t end = n - 1; end > 0; end--) {
    double t = a[0];
    a[0] = a[end];
    a[end] = t;
    sift_down(a, 0, end);
  }
}

double titop__metrics_select(double *x, size_t n, size_t k) {
  ptrdiff_t l = 0, r = (ptrdiff_t)n - 1, kk = (ptrdiff_t)k;
  int budget = SELECT_EXTRA;
  for (size_t m = n; m > 1; m >>= 1) budget += 2;
  while (l < r) {
    if (budget-- <= 0) {
      heap_sort(x + l, (size_t)(r - l + 1));
      return x[kk];
    }
    /* median of three as the pivot value (Hoare partition with the pivot in the range) */
    ptrdiff_t mid = l + (r - l) / 2;
    double a = x[l], b = x[mid], c = x[r];
    double piv = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b));
    ptrdiff_t i = l, j = r;
    do {
      while (x[i] < piv) i++;
      while (piv < x[j]) j--;
      if (i <= j) {
        double t = x[i];
        x[i] = x[j];
        x[j] = t;
        i++;
        j--;
      }
    } while (i <= j);
    if (j < kk) l = i;
    if (kk < i) r = j;
  }
  return x[kk];
}

size_t titop__metrics_qindex(size_t n, double p) {
  double t = p * (double)n;
  double k = ceil(t - QGUARD * t);
  if (k < 1.0) k = 1.0;
  if (k > (double)n) k = (double)n;
  return (size_t)k - 1;
}

static titop_status check_p(const char *fn, double p) {
  if (!(p > 0.0 && p <= 1.0))
    return titop__err_set(TITOP_E_OUTOFRANGE, fn, "p = %g: bad probability, must be in (0, 1]", p);
  return TITOP_OK;
}

titop_status titop_metrics_quantile(size_t n, const double *x, double p, double *q) {
  TITOP_ENTER();
  if (!x) TITOP_FAIL(TITOP_E_NULL, "x is NULL");
  if (!q) TITOP_FAIL(TITOP_E_NULL, "q is NULL");
  if (n == 0) TITOP_FAIL(TITOP_E_ARG, "n = 0: empty input");
  titop_status st = check_p(__func__, p);
  if (st) return st;
  st = titop__metrics_check_finite(__func__, "x", n, x);
  if (st) return st;
  double *w = NULL;
  st = titop__calloc(n, sizeof *w, &w);
  if (st < 0) return titop__err_wrap(st, __func__);
  memcpy(w, x, n * sizeof *x);
  *q = titop__metrics_select(w, n, titop__metrics_qindex(n, p));
  free(w);
  return TITOP_OK;
}

titop_status titop_metrics_eval(const titop_metrics_spec *s, titop_metrics_interp interp, double p, size_t nrun,
                                size_t n, size_t naxes, const double *e, titop_metrics_result *res) {
  TITOP_ENTER();
  size_t nw = 1, ns = 0;
  titop_status st = titop__metrics_check_spec(__func__, s, &nw, &ns);
  if (st) return st;
  if (!e) TITOP_FAIL(TITOP_E_NULL, "e is NULL");
  if (!res) TITOP_FAIL(TITOP_E_NULL, "res is NULL");
  if ((unsigned)interp > (unsigned)TITOP_METRICS_MIXED)
    TITOP_FAIL(TITOP_E_ARG, "interp: %d is not a titop_metrics_interp", (int)interp);
  if (naxes != 1 && naxes != 2) TITOP_FAIL(TITOP_E_ARG, "naxes = %zu: must be 1 or 2", naxes);
  int pre = s->index == TITOP_METRICS_PRE;
  if (nrun < (pre ? 2u : 1u))
    TITOP_FAIL(TITOP_E_ARG, "nrun = %zu: %s needs at least %d run%s", nrun, titop_metrics_label(s), pre ? 2 : 1,
               pre ? "s (observation periods)" : "");
  if (n == 0) TITOP_FAIL(TITOP_E_ARG, "n = 0: empty series");
  st = check_p(__func__, p);
  if (st) return st;
  size_t need = nw + (s->index == TITOP_METRICS_PDE ? ns : 0);
  if (s->index != TITOP_METRICS_APE && need > n) {
    if (s->index == TITOP_METRICS_PDE)
      TITOP_FAIL(TITOP_E_DIM, "s->dt, s->dts: two windows of %zu samples %zu apart need %zu samples, a run has %zu", nw,
                 ns, need, n);
    TITOP_FAIL(TITOP_E_DIM, "s->dt: window of %zu samples (dt = %g s) is longer than a run (%zu samples)", nw, s->dt,
               n);
  }
  size_t len = s->index == TITOP_METRICS_APE ? n : n - need + 1;
  size_t nr = pre ? nrun - 1 : nrun, tot, per_run, all;
  if (!titop__mul_ok(len, nr, &tot) || !titop__mul_ok(n, naxes, &per_run) || !titop__mul_ok(per_run, nrun, &all))
    TITOP_FAIL(TITOP_E_OVERFLOW, "n = %zu, naxes = %zu, nrun = %zu: sizes overflow", n, naxes, nrun);
  for (size_t i = 0; i < all; i++)
    if (!isfinite(e[i]))
      TITOP_FAIL(TITOP_E_NONFINITE, "e[%zu] (run %zu, axis %zu, sample %zu) = %g is not finite", i, i / per_run,
                 (i % per_run) / n, i % n, e[i]);

  double *x = NULL, *w = NULL, value = 0.0;
  size_t worst = 0;
  size_t wlen = pre ? 2 * len : (len > nr ? len : nr); /* PRE: two series; TEMPORAL: len; ENSEMBLE: nr */
  st = titop__calloc(tot, sizeof *x, &x);
  if (st == TITOP_OK) st = titop__calloc(wlen, sizeof *w, &w);
  if (st < 0) {
    st = titop__err_wrap(st, __func__);
    goto done;
  }
  for (size_t r = 0; r < nr; r++) {
    double *xr = x + r * len;
    if (pre) {
      /* PRE: window means of run r+1 minus those of run 0, per axis, then the norm */
      titop_metrics_spec sm = *s;
      sm.index = TITOP_METRICS_MPE;
      const double *e0 = e, *e1 = e + (r + 1) * per_run;
      for (size_t a = 0; a < naxes; a++) {
        st = titop__metrics_series_run(__func__, &sm, nw, ns, n, 1, e0 + a * n, len, w);
        if (st < 0) goto done;
        st = titop__metrics_series_run(__func__, &sm, nw, ns, n, 1, e1 + a * n, len, w + len);
        if (st < 0) goto done;
        for (size_t j = 0; j < len; j++) {
          double d = w[len + j] - w[j];
          xr[j] = a == 0 ? d : titop__norm2(xr[j], d);
        }
      }
    } else {
      st = titop__metrics_series_run(__func__, s, nw, ns, n, naxes, e + r * per_run, len, xr);
      if (st < 0) goto done;
    }
  }
  /* pooled moments (compensated sums; two-pass standard deviation) */
  {
    titop__ksum sm = {0.0, 0.0}, sq = {0.0, 0.0}, dv = {0.0, 0.0};
    double mx = 0.0;
    for (size_t i = 0; i < tot; i++) {
      titop__ksum_add(&sm, x[i]);
      titop__ksum_add(&sq, x[i] * x[i]);
      if (fabs(x[i]) > mx) mx = fabs(x[i]);
    }
    double mean = titop__ksum_val(&sm) / (double)tot;
    for (size_t i = 0; i < tot; i++) titop__ksum_add(&dv, (x[i] - mean) * (x[i] - mean));
    res->mean = mean;
    res->std = sqrt(titop__ksum_val(&dv) / (double)tot);
    res->rms = sqrt(titop__ksum_val(&sq) / (double)tot);
    res->maxabs = mx;
  }
  for (size_t i = 0; i < tot; i++) x[i] = fabs(x[i]);
  if (interp == TITOP_METRICS_TEMPORAL) {
    size_t k = titop__metrics_qindex(len, p);
    for (size_t r = 0; r < nr; r++) {
      memcpy(w, x + r * len, len * sizeof *w);
      double q = titop__metrics_select(w, len, k);
      if (r == 0 || q > value) {
        value = q;
        worst = r;
      }
    }
  } else if (interp == TITOP_METRICS_ENSEMBLE) {
    size_t k = titop__metrics_qindex(nr, p);
    for (size_t j = 0; j < len; j++) {
      for (size_t r = 0; r < nr; r++) w[r] = x[j + r * len];
      double q = titop__metrics_select(w, nr, k);
      if (j == 0 || q > value) {
        value = q;
        worst = j;
      }
    }
  } else {
    value = titop__metrics_select(x, tot, titop__metrics_qindex(tot, p));
  }
  res->label = titop_metrics_label(s);
  res->interp = interp;
  res->naxes = naxes;
  res->nrun = nr;
  res->len = len;
  res->p = p;
  res->value = value;
  res->worst = worst;
  st = TITOP_OK;
done:
  free(x);
  free(w);
  return st;
}

titop_status titop_metrics_gauss_factor(double p, double *k) {
  TITOP_ENTER();
  if (!k) TITOP_FAIL(TITOP_E_NULL, "k is NULL");
  if (!(p > 0.0 && p < 1.0)) TITOP_FAIL(TITOP_E_OUTOFRANGE, "p = %g: bad probability, must be in (0, 1)", p);
  /* y = k / sqrt 2 solves g(y) = ln erfc(y) - ln(1 - p) = 0; g is decreasing on [0, 10]
   * (erfc(10) = 2e-45 < 1 - p for every double p < 1). Newton on g, safeguarded by bisection. */
  double c = log1p(-p), lo = 0.0, hi = 10.0;
  double y = sqrt(-c) * 0.9; /* from erfc(y) ~ exp(-y^2) */
  if (y <= lo || y >= hi) y = 1.0;
  for (int it = 0; it < GAUSS_MAXIT; it++) {
    double ec = erfc(y);
    double g = log(ec) - c;
    if (g > 0.0)
      lo = y;
    else
      hi = y;
    double dg = -2.0 / sqrt(TITOP__PI) * exp(-y * y) / ec;
    double yn = y - g / dg;
    if (!(yn > lo && yn < hi)) yn = 0.5 * (lo + hi);
    double step = fabs(yn - y);
    y = yn;
    if (step <= 2.0 * DBL_EPSILON * y || hi - lo <= 2.0 * DBL_EPSILON * y) break;
  }
  *k = TITOP__SQRT2 * y;
  return TITOP_OK;
}

titop_status titop_metrics_rayleigh_factor(double p, double *k) {
  TITOP_ENTER();
  if (!k) TITOP_FAIL(TITOP_E_NULL, "k is NULL");
  if (!(p >= 0.0 && p < 1.0)) TITOP_FAIL(TITOP_E_OUTOFRANGE, "p = %g: bad probability, must be in [0, 1)", p);
  *k = sqrt(-2.0 * log1p(-p));
  return TITOP_OK;
}

titop_status titop_metrics_wilks_runs(double p, double c, size_t *n) {
  TITOP_ENTER();
  if (!n) TITOP_FAIL(TITOP_E_NULL, "n is NULL");
  if (!(p > 0.0 && p < 1.0)) TITOP_FAIL(TITOP_E_OUTOFRANGE, "p = %g: bad probability, must be in (0, 1)", p);
  if (!(c > 0.0 && c < 1.0)) TITOP_FAIL(TITOP_E_OUTOFRANGE, "c = %g: bad confidence, must be in (0, 1)", c);
  double r = log1p(-c) / log(p);
  double k = ceil(r - QGUARD * r);
  if (k < 1.0) k = 1.0;
  if (k > 1e15) TITOP_FAIL(TITOP_E_OUTOFRANGE, "p = %g, c = %g: %g runs needed", p, c, k);
  *n = (size_t)k;
  return TITOP_OK;
}
