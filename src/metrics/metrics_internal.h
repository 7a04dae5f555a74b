/* metrics_internal.h -- private helpers of the pointing-metrics module (not installed).
 *
 * Compensated summation, definition checks, selection and adaptive quadrature shared by
 * window.c, series.c, stats.c, weight.c, quad.c and psd.c.
 */
#ifndef TITOP_SRC_METRICS_INTERNAL_H
#define TITOP_SRC_METRICS_INTERNAL_H

#include <math.h>
#include <stddef.h>

#include "titop/metrics.h"

#if defined(__FAST_MATH__)
#error "src/metrics relies on IEEE arithmetic (compensated summation): do not build with -ffast-math"
#endif

/* pi and sqrt 2 (M_PI is not in strict C11) */
#define TITOP__PI 3.141592653589793238462643383279502884
#define TITOP__SQRT2 1.414213562373095048801688724209698079

/* Neumaier's compensated sum: value = s + c (A. Neumaier, ZAMM 54 (1974) 39-51). */
typedef struct {
  double s, c;
} titop__ksum;

static inline void titop__ksum_add(titop__ksum *k, double x) {
  double t = k->s + x;
  if (fabs(k->s) >= fabs(x))
    k->c += (k->s - t) + x;
  else
    k->c += (x - t) + k->s;
  k->s = t;
}
static inline double titop__ksum_val(const titop__ksum *k) { return k->s + k->c; }

/* |(x, y)| of two axis values. Not hypot(): the libm call costs three times the rest of a 2-axis
 * series, and pointing errors (|x| < 1e100 rad, |x| > 1e-100 rad or exactly 0) neither overflow nor
 * underflow when squared. */
static inline double titop__norm2(double x, double y) { return sqrt(x * x + y * y); }

/* Windows of a definition in samples: N = round(dt/ts) >= 1 and Ns = round(dts/ts) >= 1.
 * need_ns: dts is used (PDE, PRE). Checks every field (fn names the caller). */
titop_status titop__metrics_check_spec(const char *fn, const titop_metrics_spec *s, size_t *nwin, size_t *nsep);

/* Finite check of n values named `what` (message names the first bad index). */
titop_status titop__metrics_check_finite(const char *fn, const char *what, size_t n, const double *x);

/* A sliding window over e (window.c): successive calls of titop__slider_mean return m_0, m_1, ...
 * (m_j = (1/N) sum_{k=j}^{j+N-1} e_k); titop__slider_var returns v_0, v_1, ... (windowed variances,
 * 1/N normalisation) and advances the same way. Use one or the other on a slider, never both.
 * Compensated running sums re-anchored every max(N, 256) windows; no allocation. */
typedef struct {
  const double *e;
  size_t nwin, per, j;
  titop__ksum k, m2;
  double mprev;
} titop__slider;
void titop__slider_init(titop__slider *sl, const double *e, size_t nwin);
double titop__slider_mean(titop__slider *sl);
double titop__slider_var(titop__slider *sl);

/* The index series of one run (series.c): s, N, Ns, n, naxes, e checked by the caller; out has len
 * values. Streaming, no allocation; fn names the public caller. */
titop_status titop__metrics_series_run(const char *fn, const titop_metrics_spec *s, size_t nw, size_t ns, size_t n,
                                       size_t naxes, const double *e, size_t len, double *out);

/* Sliding means m_j, j = 0..n-N, into m (inputs already checked). */
void titop__metrics_wmean(size_t n, const double *e, size_t nwin, double *m);

/* The k-th smallest (0-based) of x[0..n-1]; x is permuted. */
double titop__metrics_select(double *x, size_t n, size_t k);
/* Index k (0-based) of the p-quantile order statistic of n values: max(1, ceil(p n)) - 1. */
size_t titop__metrics_qindex(size_t n, double p);

/* Weight W(w) of a checked definition (see titop_metrics_weight_eval); nwin, nsep as above. */
double titop__metrics_weight(const titop_metrics_spec *s, size_t nwin, size_t nsep, double w);
/* max_w W(w) and the high-frequency mean of W (for tail bounds). */
void titop__metrics_weight_bounds(const titop_metrics_spec *s, double *wmax, double *wbar);

/* ---- adaptive quadrature (quad.c) --------------------------------------------------------
 * Integrand: returns 0 on success, else a negative titop_status (the message already set). */
typedef int (*titop__quad_fn)(double x, void *ctx, double *fx);

typedef struct {
  double val, err;      /* integral and error estimate */
  size_t nint, neval;   /* intervals used, integrand evaluations */
  int converged;        /* 1 when err <= max(abstol, reltol |val|) */
} titop__quad_result;

/* int_{b_0}^{b_{nb-1}} f over the breakpoints b (nb >= 2, increasing), globally adaptive
 * Gauss-Kronrod 7-15. Returns TITOP_OK (check res->converged), TITOP_E_NOMEM or the
 * integrand's status. */
titop_status titop__quad_adapt(const char *fn, titop__quad_fn f, void *ctx, size_t nb, const double *b,
                               double reltol, double abstol, size_t maxint, titop__quad_result *res);

#endif
