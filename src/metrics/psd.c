/* psd.c -- variances of pointing indices in the frequency domain (simulation.md C.3):
 * var = (1/2 pi) int W(w) S(w) dw = (1/pi) int_0^inf W(w) S(w) dw for an even two-sided PSD S,
 * S given on a grid (titop_metrics_psd_var) or as the output PSD of an LTI system driven by
 * white or shaped noise (titop_metrics_ss_var).
 *
 * Accuracy: globally adaptive Gauss-Kronrod (quad.c) over breakpoints that resolve the weight
 * (its zeros 2 pi k / dt, 2 pi k / dts) and every lightly damped mode (points wn (1 + c zeta),
 * |c| <= 64, from titop_ss_damp), plus a tail bounded by max W int S beyond the last point.
 * References: ESSB-HB-E-003 (PEEH) and Ott et al., "ESA Pointing Error Engineering", ESA GNC
 * 2011 (the windowed-metric weighting concept); QUADPACK (Piessens et al. 1983).
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "titop/freq.h"
#include "titop/metrics.h"
#include "titop/ss.h"
#include "err.h"
#include "metrics_internal.h"

/* ---- Algorithmic constants --------------------------------------------------
 * RELTOL_GRID, RELTOL_SS  default relative tolerances (reltol <= 0).
 * MAXINT                  bisections allowed per integral before TITOP_E_NOCONV.
 * PER_DECADE              log-spaced breakpoints per decade (ss path).
 * LO_FACTOR, HI_FACTOR    breakpoint range [LO_FACTOR, HI_FACTOR] times the smallest/largest scale
 *                         (natural frequencies, 2 pi/dt, 2 pi/dts, pi/ts).
 * MAX_ZEROS               weight zeros 2 pi k/dt (and /dts) used as breakpoints, k <= MAX_ZEROS.
 * MODE_C                  offsets c of the points wn (1 + c zeta) around a mode of damping zeta < ZETA_MODE.
 * TAIL_GROW, TAIL_STEPS   the upper limit grows by TAIL_GROW (sampled weights: doubles, whole periods) up to
 *                         TAIL_STEPS times until the tail bound is below reltol |var| / 4: max(W) T with
 *                         T = int_{wmax}^inf S dw / pi (exact and PEET weights), or the second-order
 *                         period-averaging remainder max(W) Omega^2 |S'(wmax)| / (6 pi), Omega = pi / ts
 *                         (sampled weights, whose mean Wbar T is added).
 * DIVERGE_ALPHA           at the lowest frequencies an integrand growing like w^-alpha with alpha >= DIVERGE_ALPHA
 *                         (probed at 1e-8 and 1e-4 times the lowest breakpoint) is declared divergent. */
#define RELTOL_GRID 1e-10
#define RELTOL_SS 1e-9
#define MAXINT 100000
#define PER_DECADE 10
#define LO_FACTOR 1e-4
#define HI_FACTOR 10.0
#define MAX_ZEROS 256
#define ZETA_MODE 0.5
#define TAIL_GROW 4.0
#define TAIL_STEPS 24
#define DIVERGE_ALPHA 0.9
static const double MODE_C[] = {0.0,  0.25, -0.25, 0.5,  -0.5,  1.0,  -1.0,  2.0,  -2.0,  4.0, -4.0,
                                8.0,  -8.0, 16.0,  -16.0, 32.0, -32.0, 64.0, -64.0};

/* ---- static helpers ------------------------------------------------------- */
typedef struct {
  double *v;
  size_t n, cap;
} dvec;
static titop_status dvec_push(dvec *d, double x);
static int cmp_double(const void *a, const void *b);
static size_t sort_unique(double *x, size_t n);
static titop_status check_weight_spec(const char *fn, const titop_metrics_spec *s, size_t *nw, size_t *ns);
static titop_status add_weight_zeros(dvec *b, const titop_metrics_spec *s, size_t nw, double lo, double hi);

typedef struct {
  const titop_metrics_spec *s;
  size_t nwin, nsep;
  /* grid */
  size_t nf;
  const double *w, *S;
  /* system */
  titop_freqresp *fr;
  double *re, *im;
  size_t nu, nsel, out;
  const double *q;
  titop_metrics_shape_fn shape;
  void *sctx;
  int tail;      /* 1: integrand S(whi/t) whi/t^2 / pi of the tail, no weight */
  double whi;
} ictx;

static int f_grid(double x, void *c, double *fx);
static int f_ss(double x, void *c, double *fx);
static int s_of(ictx *c, double w, double *sw);

static titop_status dvec_push(dvec *d, double x) {
  if (d->n == d->cap) {
    size_t nc = d->cap ? 2 * d->cap : 256;
    double *nv = realloc(d->v, nc * sizeof *nv);
    if (!nv) return TITOP_E_NOMEM;
    d->v = nv;
    d->cap = nc;
  }
  d->v[d->n++] = x;
  return TITOP_OK;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static size_t sort_unique(double *x, size_t n) {
  if (n == 0) return 0;
  qsort(x, n, sizeof *x, cmp_double);
  size_t m = 1;
  for (size_t i = 1; i < n; i++)
    if (x[i] > x[m - 1] * (1.0 + 4.0 * DBL_EPSILON) && x[i] > x[m - 1]) x[m++] = x[i];
  return m;
}

static titop_status check_weight_spec(const char *fn, const titop_metrics_spec *s, size_t *nw, size_t *ns) {
  titop_status st = titop__metrics_check_spec(fn, s, nw, ns);
  if (st) return st;
  if (s->weight == TITOP_METRICS_WEIGHT_PEET && s->index == TITOP_METRICS_RPE && s->rpe != TITOP_METRICS_RPE_POOLED)
    return titop__err_set(TITOP_E_ARG, fn, "s->weight: PEET has no rational filter for %s (only RPE[pooled])",
                          titop_metrics_label(s));
  return TITOP_OK;
}

/* zeros of the weight, 2 pi k / T for the window duration and the separation, in (lo, hi) */
static titop_status add_weight_zeros(dvec *b, const titop_metrics_spec *s, size_t nw, double lo, double hi) {
  double per[2] = {0.0, 0.0};
  if (s->index != TITOP_METRICS_APE)
    per[0] = s->weight == TITOP_METRICS_WEIGHT_SAMPLED ? (double)nw * s->ts : s->dt;
  if (s->index == TITOP_METRICS_PDE || s->index == TITOP_METRICS_PRE) per[1] = s->dts;
  for (int i = 0; i < 2; i++) {
    if (per[i] <= 0.0) continue;
    for (int k = 1; k <= MAX_ZEROS; k++) {
      double z = 2.0 * TITOP__PI * k / per[i];
      if (z >= hi) break;
      if (z > lo && dvec_push(b, z)) return TITOP_E_NOMEM;
    }
  }
  return TITOP_OK;
}

/* linear interpolation of the grid PSD, zero outside */
static int f_grid(double x, void *cv, double *fx) {
  ictx *c = cv;
  if (x < c->w[0] || x > c->w[c->nf - 1]) {
    *fx = 0.0;
    return 0;
  }
  size_t lo = 0, hi = c->nf - 1;
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (c->w[mid] <= x)
      lo = mid;
    else
      hi = mid;
  }
  double t = (x - c->w[lo]) / (c->w[hi] - c->w[lo]);
  double sv = c->S[lo] + t * (c->S[hi] - c->S[lo]);
  *fx = titop__metrics_weight(c->s, c->nwin, c->nsep, x) * sv / TITOP__PI;
  return 0;
}

/* S_i(w) = g(w) (G Q G^H)_ii of the selected output c->out */
static int s_of(ictx *c, double w, double *sw) {
  titop_status st = titop_freqresp_eval(c->fr, w, c->re, c->im);
  if (st < 0) return titop__err_set(st, "titop_metrics_ss_var", "g: frequency response at w = %.17g rad/s: %s", w,
                                    titop_errmsg());
  size_t i = c->out, p = c->nsel;
  double acc = 0.0;
  if (!c->q) {
    for (size_t k = 0; k < c->nu; k++) {
      double a = c->re[i + k * p], b = c->im[i + k * p];
      acc += a * a + b * b;
    }
  } else {
    for (size_t l = 0; l < c->nu; l++) {
      double rl = c->re[i + l * p], il = c->im[i + l * p], t = 0.0;
      for (size_t k = 0; k < c->nu; k++) t += c->q[k + l * c->nu] * (c->re[i + k * p] * rl + c->im[i + k * p] * il);
      acc += t;
    }
  }
  if (acc < 0.0) acc = 0.0; /* round-off of a semidefinite Q */
  if (c->shape) {
    double gv = c->shape(w, c->sctx);
    if (!isfinite(gv))
      return titop__err_set(TITOP_E_NONFINITE, "titop_metrics_ss_var", "shape(%.17g) = %g is not finite", w, gv);
    if (gv < 0.0)
      return titop__err_set(TITOP_E_OUTOFRANGE, "titop_metrics_ss_var", "shape(%.17g) = %g is negative (a PSD)", w,
                            gv);
    acc *= gv;
  }
  *sw = acc;
  return 0;
}

static int f_ss(double x, void *cv, double *fx) {
  ictx *c = cv;
  double sv;
  if (c->tail) {
    double w = c->whi / x;
    int rc = s_of(c, w, &sv);
    if (rc) return rc;
    *fx = sv * c->whi / (x * x) / TITOP__PI;
    return 0;
  }
  int rc = s_of(c, x, &sv);
  if (rc) return rc;
  *fx = titop__metrics_weight(c->s, c->nwin, c->nsep, x) * sv / TITOP__PI;
  return 0;
}

titop_status titop_metrics_psd_var(const titop_metrics_spec *s, size_t nf, const double *w, const double *S,
                                   double reltol, double *var, double *err) {
  TITOP_ENTER();
  size_t nw = 1, ns = 0;
  titop_status st = check_weight_spec(__func__, s, &nw, &ns);
  if (st) return st;
  if (!w) TITOP_FAIL(TITOP_E_NULL, "w is NULL");
  if (!S) TITOP_FAIL(TITOP_E_NULL, "S is NULL");
  if (!var) TITOP_FAIL(TITOP_E_NULL, "var is NULL");
  if (nf < 2) TITOP_FAIL(TITOP_E_ARG, "nf = %zu: a PSD grid needs at least 2 frequencies", nf);
  if (isnan(reltol)) TITOP_FAIL(TITOP_E_ARG, "reltol is NaN");
  st = titop__metrics_check_finite(__func__, "w", nf, w);
  if (st) return st;
  st = titop__metrics_check_finite(__func__, "S", nf, S);
  if (st) return st;
  if (w[0] < 0.0) TITOP_FAIL(TITOP_E_OUTOFRANGE, "w[0] = %g: frequencies must be >= 0 (S is even)", w[0]);
  for (size_t k = 0; k < nf; k++) {
    if (k > 0 && !(w[k] > w[k - 1]))
      TITOP_FAIL(TITOP_E_OUTOFRANGE, "w[%zu] = %g: frequencies must increase strictly (w[%zu] = %g)", k, w[k], k - 1,
                 w[k - 1]);
    if (S[k] < 0.0) TITOP_FAIL(TITOP_E_OUTOFRANGE, "S[%zu] = %g: a PSD is >= 0", k, S[k]);
  }
  if (reltol <= 0.0) reltol = RELTOL_GRID;
  dvec b = {NULL, 0, 0};
  for (size_t k = 0; k < nf && st == TITOP_OK; k++) st = dvec_push(&b, w[k]);
  if (st == TITOP_OK) st = add_weight_zeros(&b, s, nw, w[0], w[nf - 1]);
  if (st < 0) {
    free(b.v);
    TITOP_FAIL(TITOP_E_NOMEM, "cannot allocate the breakpoints");
  }
  b.n = sort_unique(b.v, b.n);
  ictx c;
  memset(&c, 0, sizeof c);
  c.s = s;
  c.nwin = nw;
  c.nsep = ns;
  c.nf = nf;
  c.w = w;
  c.S = S;
  titop__quad_result r;
  st = titop__quad_adapt(__func__, f_grid, &c, b.n, b.v, reltol, 0.0, MAXINT, &r);
  free(b.v);
  if (st < 0) return st;
  if (!r.converged)
    TITOP_FAIL(TITOP_E_NOCONV, "quadrature: error estimate %g of %g exceeds reltol %g after %zu intervals", r.err, r.val,
               reltol, r.nint);
  *var = r.val;
  if (err) *err = r.err;
  return TITOP_OK;
}

titop_status titop_metrics_ss_var(const titop_metrics_spec *s, const titop_ss *g, size_t nsel, const size_t *sel,
                                  const double *q, titop_metrics_shape_fn shape, void *ctx, double reltol, double *var,
                                  double *err) {
  TITOP_ENTER();
  size_t nw = 1, ns = 0, nx = 0, nu = 0, ny = 0;
  titop_status st = check_weight_spec(__func__, s, &nw, &ns);
  if (st) return st;
  if (!g) TITOP_FAIL(TITOP_E_NULL, "g is NULL");
  if (!sel) TITOP_FAIL(TITOP_E_NULL, "sel is NULL");
  if (!var) TITOP_FAIL(TITOP_E_NULL, "var is NULL");
  if (nsel == 0) TITOP_FAIL(TITOP_E_ARG, "nsel = 0: no output selected");
  if (isnan(reltol)) TITOP_FAIL(TITOP_E_ARG, "reltol is NaN");
  titop_ss_dims(g, &nx, &nu, &ny);
  titop_mat A, B, C, D;
  titop_ss_get_abcd(g, &A, &B, &C, &D);
  for (size_t i = 0; i < nsel; i++)
    if (sel[i] >= ny) TITOP_FAIL(TITOP_E_DIM, "sel[%zu] = %zu: g has %zu outputs", i, sel[i], ny);
  if (q) {
    double mx = 0.0;
    for (size_t i = 0; i < nu * nu; i++) {
      if (!isfinite(q[i])) TITOP_FAIL(TITOP_E_NONFINITE, "q[%zu] = %g is not finite", i, q[i]);
      if (fabs(q[i]) > mx) mx = fabs(q[i]);
    }
    for (size_t j = 0; j < nu; j++) {
      if (q[j + j * nu] < 0.0) TITOP_FAIL(TITOP_E_OUTOFRANGE, "q(%zu,%zu) = %g: a noise intensity is >= 0", j, j, q[j + j * nu]);
      for (size_t i = 0; i < j; i++)
        if (fabs(q[i + j * nu] - q[j + i * nu]) > 1e-12 * mx)
          TITOP_FAIL(TITOP_E_OUTOFRANGE, "q(%zu,%zu) = %g but q(%zu,%zu) = %g: q must be symmetric", i, j, q[i + j * nu],
                     j, i, q[j + i * nu]);
    }
  }
  if (!shape)
    for (size_t i = 0; i < nsel; i++)
      for (size_t k = 0; k < nu; k++)
        if (TITOP_MAT(&D, sel[i], k) != 0.0)
          TITOP_FAIL(TITOP_E_ARG,
                     "g: d(%zu,%zu) = %g: white noise through a feedthrough has infinite variance (add a roll-off)",
                     sel[i], k, TITOP_MAT(&D, sel[i], k));
  if (reltol <= 0.0) reltol = RELTOL_SS;
  {
    size_t t1, t2;
    if (!titop__mul_ok(nsel, nx + nu + 1, &t1) || !titop__mul_ok(nx + 1, nx + nu + 1, &t2))
      TITOP_FAIL(TITOP_E_OVERFLOW, "nsel = %zu, nx = %zu, nu = %zu: workspace size overflows", nsel, nx, nu);
  }
  if (nx == 0 || nu == 0) {
    /* no dynamics: S is constant (shaped) or zero */
    if (nu == 0 || !shape) {
      for (size_t i = 0; i < nsel; i++) {
        var[i] = 0.0;
        if (err) err[i] = 0.0;
      }
      return TITOP_OK;
    }
  }

  double *cs = NULL, *ds = NULL, *re = NULL, *im = NULL, *wn = NULL, *zeta = NULL, *vout = NULL, *eout = NULL;
  titop_ss *sub = NULL;
  titop_freqresp *fr = NULL;
  dvec b = {NULL, 0, 0};
  size_t nm = 0;
  double smin = INFINITY, smax = 0.0, wlo, whi, wmax, wbar;
  ictx c;
  memset(&c, 0, sizeof c);
  st = TITOP_OK;
  TITOP_TRY(titop__calloc(nsel * nx + 1, sizeof *cs, &cs));
  TITOP_TRY(titop__calloc(nsel * nu + 1, sizeof *ds, &ds));
  TITOP_TRY(titop__calloc(nsel * nu + 1, sizeof *re, &re));
  TITOP_TRY(titop__calloc(nsel * nu + 1, sizeof *im, &im));
  TITOP_TRY(titop__calloc(nx + 1, sizeof *wn, &wn));
  TITOP_TRY(titop__calloc(nx + 1, sizeof *zeta, &zeta));
  TITOP_TRY(titop__calloc(nsel, sizeof *vout, &vout));
  TITOP_TRY(titop__calloc(nsel, sizeof *eout, &eout));
  for (size_t i = 0; i < nsel; i++) {
    for (size_t j = 0; j < nx; j++) cs[i + j * nsel] = TITOP_MAT(&C, sel[i], j);
    for (size_t k = 0; k < nu; k++) ds[i + k * nsel] = TITOP_MAT(&D, sel[i], k);
  }
  {
    double *ac = NULL, *bc = NULL;
    TITOP_TRY(titop__calloc(nx * nx + 1, sizeof *ac, &ac));
    st = titop__calloc(nx * nu + 1, sizeof *bc, &bc);
    if (st < 0) {
      free(ac);
      st = titop__err_wrap(st, __func__);
      goto done;
    }
    for (size_t j = 0; j < nx; j++)
      for (size_t i = 0; i < nx; i++) ac[i + j * nx] = TITOP_MAT(&A, i, j);
    for (size_t j = 0; j < nu; j++)
      for (size_t i = 0; i < nx; i++) bc[i + j * nx] = TITOP_MAT(&B, i, j);
    st = titop_ss_new(nx, nu, nsel, ac, bc, cs, ds, &sub);
    free(ac);
    free(bc);
    if (st < 0) {
      st = titop__err_wrap(st, __func__);
      goto done;
    }
  }
  TITOP_TRY(titop_freqresp_new(sub, &fr));
  if (nx > 0) TITOP_TRY(titop_ss_damp(sub, &nm, wn, zeta));

  /* scales of the problem */
  for (size_t k = 0; k < nm; k++)
    if (wn[k] > 0.0) {
      smin = fmin(smin, wn[k]);
      smax = fmax(smax, wn[k]);
    }
  if (s->index != TITOP_METRICS_APE) {
    double t = 2.0 * TITOP__PI / s->dt;
    smin = fmin(smin, t);
    smax = fmax(smax, t);
  }
  if (s->index == TITOP_METRICS_PDE || s->index == TITOP_METRICS_PRE) {
    double t = 2.0 * TITOP__PI / s->dts;
    smin = fmin(smin, t);
    smax = fmax(smax, t);
  }
  if (!(smax > 0.0)) { /* no mode with a frequency and APE: a gain 1/s^k or a constant; use 1 rad/s */
    smin = 1.0;
    smax = 1.0;
  }
  wlo = LO_FACTOR * smin;
  whi = HI_FACTOR * smax;
  if (s->weight == TITOP_METRICS_WEIGHT_SAMPLED) {
    /* whole periods 2 pi / ts of the (periodic) sampled weight, at least one */
    double per = 2.0 * TITOP__PI / s->ts;
    wlo = fmin(wlo, LO_FACTOR * 0.5 * per);
    whi = per * fmax(1.0, ceil(whi / per));
  }
  if (dvec_push(&b, 0.0)) TITOP_GOTO(TITOP_E_NOMEM, "cannot allocate breakpoints");
  {
    double l0 = log10(wlo), l1 = log10(whi);
    int np = (int)ceil((l1 - l0) * PER_DECADE);
    if (np < 1) np = 1;
    for (int k = 0; k <= np; k++)
      if (dvec_push(&b, pow(10.0, l0 + (l1 - l0) * k / np))) TITOP_GOTO(TITOP_E_NOMEM, "cannot allocate breakpoints");
  }
  for (size_t k = 0; k < nm; k++) {
    if (!(wn[k] > 0.0) || !(zeta[k] < ZETA_MODE)) continue;
    double z = fmax(zeta[k], 0.0);
    for (size_t ic = 0; ic < sizeof MODE_C / sizeof MODE_C[0]; ic++) {
      double x = wn[k] * (1.0 + MODE_C[ic] * z);
      if (x > 0.0 && x < whi && dvec_push(&b, x)) TITOP_GOTO(TITOP_E_NOMEM, "cannot allocate breakpoints");
    }
  }
  if (add_weight_zeros(&b, s, nw, 0.0, whi)) TITOP_GOTO(TITOP_E_NOMEM, "cannot allocate breakpoints");
  b.n = sort_unique(b.v, b.n);

  c.s = s;
  c.nwin = nw;
  c.nsep = ns;
  c.fr = fr;
  c.re = re;
  c.im = im;
  c.nu = nu;
  c.nsel = nsel;
  c.q = q;
  c.shape = shape;
  c.sctx = ctx;
  titop__metrics_weight_bounds(s, &wmax, &wbar);
  for (size_t i = 0; i < nsel; i++) {
    c.out = i;
    c.tail = 0;
    /* divergence at w -> 0 (e.g. the APE of an integrator): probe the integrand's growth */
    {
      double f1, f2, w1 = 1e-8 * b.v[1], w2 = 1e-4 * b.v[1];
      int rc = f_ss(w1, &c, &f1);
      if (!rc) rc = f_ss(w2, &c, &f2);
      if (rc) {
        st = (titop_status)rc;
        goto done;
      }
      if (f1 > 0.0 && f2 > 0.0) {
        double alpha = log(f1 / f2) / log(w2 / w1);
        if (alpha >= DIVERGE_ALPHA)
          TITOP_GOTO(TITOP_E_NOCONV,
                     "sel[%zu] = %zu: %s variance diverges at low frequency (W S grows like w^-%.2f as w -> 0: "
                     "an integrator in the error path?)",
                     i, sel[i], titop_metrics_label(s), alpha);
      }
    }
    titop__quad_result r;
    st = titop__quad_adapt(__func__, f_ss, &c, b.n, b.v, reltol, 0.0, MAXINT, &r);
    if (st < 0) goto done;
    if (!r.converged)
      TITOP_GOTO(TITOP_E_NOCONV, "sel[%zu] = %zu: quadrature error estimate %g of %g exceeds reltol %g after %zu intervals",
                 i, sel[i], r.err, r.val, reltol, r.nint);
    double val = r.val, e = r.err, top = b.v[b.n - 1], tail = 0.0, bound = 0.0;
    int sampled = s->weight == TITOP_METRICS_WEIGHT_SAMPLED;
    double half = TITOP__PI / s->ts; /* Omega: the sampled weight is even about every odd multiple of Omega */
    for (int step = 0;; step++) {
      /* tail beyond top: T = int_top^inf S / pi, with w = top / t */
      titop__quad_result rt;
      double tb[9] = {0.0, 1.0 / 256, 1.0 / 64, 1.0 / 16, 1.0 / 8, 1.0 / 4, 1.0 / 2, 3.0 / 4, 1.0};
      c.tail = 1;
      c.whi = top;
      st = titop__quad_adapt(__func__, f_ss, &c, 9, tb, 1e-3, 0.0, MAXINT / 10, &rt);
      c.tail = 0;
      if (st < 0) goto done;
      tail = rt.val;
      if (sampled) {
        /* top is a multiple of 2 Omega: over each period W is symmetric about its centre, so
         * int (W - Wbar) S vanishes to first order in S'; the second-order remainder summed over the
         * periods is at most wmax Omega^2 |S'(top)| / 6 (divided by pi as the variance) */
        double sp, sm, h = 1e-3 * top;
        int rc = s_of(&c, top + h, &sp);
        if (!rc) rc = s_of(&c, top - h, &sm);
        if (rc) {
          st = (titop_status)rc;
          goto done;
        }
        bound = wmax * half * half * fabs(sp - sm) / (2.0 * h) / 6.0 / TITOP__PI + wmax * rt.err;
      } else {
        bound = wmax * (rt.val + rt.err);
      }
      if (bound <= 0.25 * reltol * fabs(val) || step >= TAIL_STEPS) break;
      /* extend the weighted integral: to TAIL_GROW top, or (sampled) to 2 top, whole periods kept */
      double nb[65];
      int nbk = 8;
      if (sampled) {
        double m = top / (2.0 * half); /* periods below top */
        nbk = m <= 64.0 ? (int)lround(m) : 64;
        for (int k = 0; k <= nbk; k++) nb[k] = top * (1.0 + (double)k / nbk);
      } else {
        for (int k = 0; k <= nbk; k++) nb[k] = top * pow(TAIL_GROW, k / 8.0);
      }
      titop__quad_result rx;
      st = titop__quad_adapt(__func__, f_ss, &c, (size_t)nbk + 1, nb, reltol, 0.25 * reltol * fabs(val), MAXINT, &rx);
      if (st < 0) goto done;
      val += rx.val;
      e += rx.err;
      top = nb[nbk];
    }
    if (bound > reltol * fabs(val) && bound > 0.0)
      TITOP_GOTO(TITOP_E_NOCONV,
                 "sel[%zu] = %zu: the PSD does not decay: tail bound %g beyond %g rad/s exceeds reltol %g of %g", i,
                 sel[i], bound, top, reltol, val);
    vout[i] = val + wbar * tail;
    eout[i] = e + bound;
  }
  for (size_t i = 0; i < nsel; i++) {
    var[i] = vout[i];
    if (err) err[i] = eout[i];
  }
  st = TITOP_OK;
done:
  free(cs);
  free(ds);
  free(re);
  free(im);
  free(wn);
  free(zeta);
  free(vout);
  free(eout);
  free(b.v);
  titop_freqresp_free(fr);
  titop_ss_free(sub);
  return st;
}
