/* series.c -- time series of the pointing error indices APE, MPE, RPE, PDE and PRE, per axis
 * and for the 2-axis LOS angle (simulation.md C.2 items 1-5; ECSS-E-ST-60-10C section 3.2).
 *
 * Window j covers the samples j..j+N-1 (N = round(dt/ts)); a PDE pairs windows j and j+Ns
 * (Ns = round(dts/ts), start-to-start). Two axes are combined after the per-axis index
 * (|(i_y, i_z)|), which is the index of the LOS direction for small angles.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "titop/metrics.h"
#include "err.h"
#include "metrics_internal.h"

/* ---- static helpers ------------------------------------------------------- */
static double axis_value(titop__slider *a, titop__slider *b, const titop_metrics_spec *s, const double *e, size_t j,
                         size_t off);
static void axis_init(titop__slider *a, titop__slider *b, const titop_metrics_spec *s, const double *e, size_t nw,
                      size_t ns);
static titop_status check_common(const char *fn, const titop_metrics_spec *s, size_t n, size_t naxes, const double *e,
                                 const char *ename, const double *out, size_t *nw, size_t *ns, size_t *len);

static void axis_init(titop__slider *a, titop__slider *b, const titop_metrics_spec *s, const double *e, size_t nw,
                      size_t ns) {
  titop__slider_init(a, e, nw);
  titop__slider_init(b, s->index == TITOP_METRICS_PDE ? e + ns : e, nw);
}

/* Value j of one axis, streaming (j = 0, 1, ... in order). RPE_POOLED gives the windowed variance
 * (the square root is taken after the axes are combined); off: the sample of RPE_END / RPE_CENTRE. */
static double axis_value(titop__slider *a, titop__slider *b, const titop_metrics_spec *s, const double *e, size_t j,
                         size_t off) {
  switch (s->index) {
    case TITOP_METRICS_APE: return e[j];
    case TITOP_METRICS_MPE: return titop__slider_mean(a);
    case TITOP_METRICS_RPE:
      if (s->rpe == TITOP_METRICS_RPE_POOLED) return titop__slider_var(a);
      return e[j + off] - titop__slider_mean(a);
    default: { /* PDE: window j + Ns minus window j */
      double m0 = titop__slider_mean(a);
      return titop__slider_mean(b) - m0;
    }
  }
}

/* Series of one run (checked inputs): out has len values. Streaming: no allocation. */
titop_status titop__metrics_series_run(const char *fn, const titop_metrics_spec *s, size_t nw, size_t ns, size_t n,
                                       size_t naxes, const double *e, size_t len, double *out) {
  (void)fn;
  int pooled = s->index == TITOP_METRICS_RPE && s->rpe == TITOP_METRICS_RPE_POOLED;
  size_t off = s->rpe == TITOP_METRICS_RPE_END ? nw - 1 : nw / 2;
  titop__slider a, b;
  if (s->index == TITOP_METRICS_APE && naxes == 1) {
    memcpy(out, e, n * sizeof *e);
    return TITOP_OK;
  }
  axis_init(&a, &b, s, e, nw, ns);
  for (size_t j = 0; j < len; j++) out[j] = axis_value(&a, &b, s, e, j, off);
  if (naxes == 2) {
    const double *e1 = e + n;
    axis_init(&a, &b, s, e1, nw, ns);
    for (size_t j = 0; j < len; j++) {
      double y = axis_value(&a, &b, s, e1, j, off);
      out[j] = pooled ? sqrt(out[j] + y) : titop__norm2(out[j], y);
    }
  } else if (pooled) {
    for (size_t j = 0; j < len; j++) out[j] = sqrt(out[j]);
  }
  return TITOP_OK;
}

static titop_status check_common(const char *fn, const titop_metrics_spec *s, size_t n, size_t naxes, const double *e,
                                 const char *ename, const double *out, size_t *nw, size_t *ns, size_t *len);
titop_status titop__metrics_series_run(const char *fn, const titop_metrics_spec *s, size_t nw, size_t ns, size_t n,
                                       size_t naxes, const double *e, size_t len, double *out);

static titop_status check_common(const char *fn, const titop_metrics_spec *s, size_t n, size_t naxes, const double *e,
                                 const char *ename, const double *out, size_t *nw, size_t *ns, size_t *len) {
  titop_status st = titop__metrics_check_spec(fn, s, nw, ns);
  if (st) return st;
  if (!e) return titop__err_set(TITOP_E_NULL, fn, "%s is NULL", ename);
  if (!out) return titop__err_set(TITOP_E_NULL, fn, "out is NULL");
  if (naxes != 1 && naxes != 2) return titop__err_set(TITOP_E_ARG, fn, "naxes = %zu: must be 1 or 2", naxes);
  if (n == 0) return titop__err_set(TITOP_E_ARG, fn, "n = 0: empty series %s", ename);
  size_t need = *nw + (s->index == TITOP_METRICS_PDE ? *ns : 0);
  if (need > n) {
    if (s->index == TITOP_METRICS_PDE)
      return titop__err_set(TITOP_E_DIM, fn,
                            "s->dt, s->dts: two windows of %zu samples %zu apart need %zu samples, %s has %zu", *nw,
                            *ns, need, ename, n);
    return titop__err_set(TITOP_E_DIM, fn, "s->dt: window of %zu samples (dt = %g s) is longer than %s (%zu samples)",
                          *nw, s->dt, ename, n);
  }
  *len = s->index == TITOP_METRICS_APE ? n : n - need + 1;
  for (size_t a = 0; a < naxes; a++)
    for (size_t i = 0; i < n; i++)
      if (!isfinite(e[i + a * n]))
        return titop__err_set(TITOP_E_NONFINITE, fn, "%s[%zu] (axis %zu, sample %zu) = %g is not finite", ename,
                              i + a * n, a, i, e[i + a * n]);
  return TITOP_OK;
}

titop_status titop_metrics_series(const titop_metrics_spec *s, size_t n, size_t naxes, const double *e, double *out) {
  TITOP_ENTER();
  size_t nw = 1, ns = 0, len = 0;
  titop_status st = check_common(__func__, s, n, naxes, e, "e", out, &nw, &ns, &len);
  if (st) return st;
  if (s->index == TITOP_METRICS_PRE)
    TITOP_FAIL(TITOP_E_ARG, "s->index: PRE pairs two observation periods: use titop_metrics_pre_series");
  return titop__metrics_series_run(__func__, s, nw, ns, n, naxes, e, len, out);
}

titop_status titop_metrics_pre_series(const titop_metrics_spec *s, size_t na, const double *ea, size_t nb,
                                      const double *eb, size_t naxes, double *out) {
  TITOP_ENTER();
  size_t nw = 1, ns = 0, la = 0, lb = 0;
  titop_metrics_spec sm;
  if (!s) TITOP_FAIL(TITOP_E_NULL, "s is NULL");
  sm = *s;
  sm.index = TITOP_METRICS_MPE;
  titop_status st = check_common(__func__, &sm, na, naxes, ea, "ea", out, &nw, &ns, &la);
  if (st) return st;
  st = check_common(__func__, &sm, nb, naxes, eb, "eb", out, &nw, &ns, &lb);
  if (st) return st;
  size_t len = la < lb ? la : lb;
  for (size_t a = 0; a < naxes; a++) {
    titop__slider sa, sb;
    titop__slider_init(&sa, ea + a * na, nw);
    titop__slider_init(&sb, eb + a * nb, nw);
    for (size_t j = 0; j < len; j++) {
      double m0 = titop__slider_mean(&sa);
      double d = titop__slider_mean(&sb) - m0;
      out[j] = a == 0 ? d : titop__norm2(out[j], d);
    }
  }
  return TITOP_OK;
}
