/* quad.c -- globally adaptive Gauss-Kronrod 7-15 quadrature over breakpoints (internal).
 *
 * The strategy of QUADPACK's QAG/QAGP: every breakpoint interval is integrated by the 15-point
 * Kronrod rule with the embedded 7-point Gauss rule; the interval with the largest error
 * estimate is bisected until the sum of the estimates meets max(abstol, reltol |I|).
 * Error estimate of one interval (QUADPACK qk15): e = resasc min(1, (200 |K - G| / resasc)^1.5),
 * at least 50 eps resabs. Nodes and weights: QUADPACK qk15.f (R. Piessens, E. de Doncker-Kapenga,
 * C. W. Ueberhuber, D. K. Kahaner, "QUADPACK", Springer 1983), also GSL integration/qk15.c.
 * The nodes are interior: the integrand is never evaluated at an interval end (w = 0 is safe).
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "err.h"
#include "metrics_internal.h"

/* ---- Algorithmic constants --------------------------------------------------
 * XGK, WGK, WG  Kronrod nodes (descending, last = 0), Kronrod weights, Gauss weights.
 * SPLIT_MIN     an interval narrower than SPLIT_MIN eps max(|a|, |b|) is not bisected further:
 *               the adaptive loop stops (round-off limit), reported as not converged. */
static const double XGK[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                              0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                              0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                              0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
static const double WGK[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                              0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                              0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                              0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double WG[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                             0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
#define SPLIT_MIN 64.0

typedef struct {
  double a, b, r, e;
} ivl;

/* ---- static helpers ------------------------------------------------------- */
static int gk15(titop__quad_fn f, void *ctx, double a, double b, double *r, double *e);
static void heap_push(ivl *h, size_t *n, ivl x);
static ivl heap_pop(ivl *h, size_t *n);

static int gk15(titop__quad_fn f, void *ctx, double a, double b, double *r, double *e) {
  double c = 0.5 * (a + b), h = 0.5 * (b - a), fc, fv1[7], fv2[7];
  int rc = f(c, ctx, &fc);
  if (rc) return rc;
  double resk = fc * WGK[7], resg = fc * WG[3], resabs = fabs(resk);
  for (int j = 0; j < 7; j++) {
    double dx = h * XGK[j];
    rc = f(c - dx, ctx, &fv1[j]);
    if (rc) return rc;
    rc = f(c + dx, ctx, &fv2[j]);
    if (rc) return rc;
    double s = fv1[j] + fv2[j];
    resk += WGK[j] * s;
    resabs += WGK[j] * (fabs(fv1[j]) + fabs(fv2[j]));
    if (j % 2 == 1) resg += WG[j / 2] * s;
  }
  double mean = 0.5 * resk, resasc = WGK[7] * fabs(fc - mean);
  for (int j = 0; j < 7; j++) resasc += WGK[j] * (fabs(fv1[j] - mean) + fabs(fv2[j] - mean));
  double err = fabs((resk - resg) * h);
  resasc *= fabs(h);
  resabs *= fabs(h);
  if (resasc != 0.0 && err != 0.0) {
    double t = pow(200.0 * err / resasc, 1.5);
    err = resasc * (t < 1.0 ? t : 1.0);
  }
  if (resabs > DBL_MIN / (50.0 * DBL_EPSILON) && err < 50.0 * DBL_EPSILON * resabs) err = 50.0 * DBL_EPSILON * resabs;
  *r = resk * h;
  *e = err;
  return 0;
}

static void heap_push(ivl *h, size_t *n, ivl x) {
  size_t i = (*n)++;
  while (i > 0) {
    size_t p = (i - 1) / 2;
    if (!(h[p].e < x.e)) break;
    h[i] = h[p];
    i = p;
  }
  h[i] = x;
}

static ivl heap_pop(ivl *h, size_t *n) {
  ivl top = h[0], last = h[--(*n)];
  size_t i = 0;
  for (;;) {
    size_t c = 2 * i + 1;
    if (c >= *n) break;
    if (c + 1 < *n && h[c + 1].e > h[c].e) c++;
    if (!(h[c].e > last.e)) break;
    h[i] = h[c];
    i = c;
  }
  if (*n > 0) h[i] = last;
  return top;
}

titop_status titop__quad_adapt(const char *fn, titop__quad_fn f, void *ctx, size_t nb, const double *b,
                               double reltol, double abstol, size_t maxint, titop__quad_result *res) {
  ivl *h = NULL;
  size_t n = 0, cap = (nb - 1) + maxint + 2, neval = 0;
  titop_status st = titop__calloc(cap, sizeof *h, &h);
  if (st < 0) return titop__err_wrap(st, fn);
  for (size_t i = 0; i + 1 < nb; i++) {
    if (!(b[i + 1] > b[i])) continue;
    ivl x = {b[i], b[i + 1], 0.0, 0.0};
    int rc = gk15(f, ctx, x.a, x.b, &x.r, &x.e);
    if (rc) {
      free(h);
      return (titop_status)rc;
    }
    neval += 15;
    heap_push(h, &n, x);
  }
  size_t nint = n;
  int converged = 0;
  /* running sums of the values and the estimates, updated per bisection (compensated) and
   * recomputed exactly at the end */
  titop__ksum R = {0.0, 0.0}, E = {0.0, 0.0};
  for (size_t i = 0; i < n; i++) {
    titop__ksum_add(&R, h[i].r);
    titop__ksum_add(&E, h[i].e);
  }
  for (;;) {
    double rv = titop__ksum_val(&R), ev = titop__ksum_val(&E);
    if (ev <= fmax(abstol, reltol * fabs(rv))) break;
    if (n == 0 || nint >= maxint) break;
    ivl x = heap_pop(h, &n);
    double m = 0.5 * (x.a + x.b);
    if (x.b - x.a <= SPLIT_MIN * DBL_EPSILON * fmax(fabs(x.a), fabs(x.b)) || !(m > x.a && m < x.b)) {
      heap_push(h, &n, x); /* round-off limit: stop refining */
      break;
    }
    ivl l = {x.a, m, 0.0, 0.0}, r = {m, x.b, 0.0, 0.0};
    int rc = gk15(f, ctx, l.a, l.b, &l.r, &l.e);
    if (!rc) rc = gk15(f, ctx, r.a, r.b, &r.r, &r.e);
    if (rc) {
      free(h);
      return (titop_status)rc;
    }
    neval += 30;
    heap_push(h, &n, l);
    heap_push(h, &n, r);
    nint++;
    titop__ksum_add(&R, -x.r);
    titop__ksum_add(&R, l.r);
    titop__ksum_add(&R, r.r);
    titop__ksum_add(&E, -x.e);
    titop__ksum_add(&E, l.e);
    titop__ksum_add(&E, r.e);
  }
  {
    titop__ksum R2 = {0.0, 0.0}, E2 = {0.0, 0.0};
    for (size_t i = 0; i < n; i++) {
      titop__ksum_add(&R2, h[i].r);
      titop__ksum_add(&E2, h[i].e);
    }
    res->val = titop__ksum_val(&R2);
    res->err = titop__ksum_val(&E2);
    converged = res->err <= fmax(abstol, reltol * fabs(res->val));
  }
  res->nint = nint;
  res->neval = neval;
  res->converged = converged;
  free(h);
  return TITOP_OK;
}
