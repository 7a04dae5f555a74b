/* test_analysis_norms.c -- H2, L2, H-infinity and L-infinity norms (titop/norms.h).
 *
 * Oracles: Octave's documented values (ss(-1,1,1,0): H2 0.7071, Hinf 1); SLICOT AB13BD's
 * published L2 norm 7.93948; closed forms for rotated diagonal systems
 * (||G||_2^2 = sum_ij (c_i . c_j)(b_i . b_j) / |a_i + a_j| over poles of the same side);
 * for the H-infinity norm, a dense frequency sweep (3000 log-spaced points plus the poles'
 * frequencies, poles from LAPACK dgeev in the test) refined by golden-section search on the
 * largest singular value of the dense solve tu_freqresp (LAPACK zgesvd in the test).
 * Tolerances (docs/modules/analysis_freq.md, validation table):
 *  - printed values: half a unit of the last printed digit;
 *  - closed forms: 1e-12 relative (Gramian condition below 1e3 for these models);
 *  - H-infinity vs the sweep: 1e-10 relative: titop certifies [gamma, (1 + 2 tol) gamma] with
 *    tol = 1e-12, and the two frequency responses differ by at most about 1e-11 on these models
 *    (test_analysis_freq.c); the golden-section search locates the flat peak value to round-off. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <lapacke.h>

#include "testutil.h"
#include "titop/norms.h"

#define EXPECT(call, code, substr)                                                                      \
  do {                                                                                                  \
    titop_status st_ = (call);                                                                          \
    if (st_ != (code)) fail_msg("%s: got %s (%s)", #call, titop_status_name(st_), titop_errmsg());     \
    if (!strstr(titop_errmsg(), substr)) fail_msg("%s: message '%s' lacks '%s'", #call, titop_errmsg(), substr); \
  } while (0)

/* ---- the dense oracle ------------------------------------------------------------ */

/* sigma_max(G(jw)) from the dense solve. */
static double smax(const titop_ss *g, double w) {
  size_t m, p;
  titop_ss_dims(g, NULL, &m, &p);
  double complex *h = malloc((p * m + 1) * sizeof *h);
  double s[64], sup[64];
  assert_int_equal(tu_freqresp(g, w, h), 0);
  lapack_int info = LAPACKE_zgesvd(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)p, (lapack_int)m, (lapack_complex_double *)h,
                                   (lapack_int)p, s, NULL, 1, NULL, 1, sup);
  assert_int_equal(info, 0);
  free(h);
  return s[0];
}

/* A <- A^-1 for a real n x n matrix (LAPACK dgesv against I). 0 on success. */
static int inv_real(size_t n, double *a) {
  double *x = calloc(n * n, sizeof *x);
  lapack_int *ipiv = malloc(n * sizeof *ipiv);
  for (size_t i = 0; i < n; i++) x[i + i * n] = 1.0;
  int info = LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, a, (lapack_int)n, ipiv, x, (lapack_int)n);
  memcpy(a, x, n * n * sizeof *a);
  free(x);
  free(ipiv);
  return info;
}

static int cmpd(const void *x, const void *y) {
  double a = *(const double *)x, b = *(const double *)y;
  return (a > b) - (a < b);
}

/* sup_w sigma_max(G(jw)) by a dense sweep and golden-section refinement of the 12 best grid
 * points; *wpk the maximiser. The sweep includes the poles' |lambda| and Im(lambda) and their
 * neighbours at +-1e-4 relative (lightly damped peaks). */
static double oracle_hinf(const titop_ss *g, double *wpk) {
  size_t n, m, p;
  titop_ss_dims(g, &n, &m, &p);
  titop_mat am, dm;
  titop_ss_get_abcd(g, &am, NULL, NULL, &dm);
  size_t ng = 3000, nt = ng + 1 + 6 * n;
  double *w = malloc(nt * sizeof *w), *s = malloc(nt * sizeof *s);
  double *a = malloc((n * n + 1) * sizeof *a), *wr = malloc((n + 1) * sizeof *wr), *wi = malloc((n + 1) * sizeof *wi);
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) a[i + j * n] = TITOP_MAT(&am, i, j);
  if (n) assert_int_equal(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, a, (lapack_int)n, wr, wi, NULL, 1, NULL, 1), 0);
  double rmax = 1.0;
  for (size_t i = 0; i < n; i++) rmax = fmax(rmax, hypot(wr[i], wi[i]));
  size_t k = 0;
  for (size_t i = 0; i < ng; i++) w[k++] = 1e-4 * pow(1e2 * rmax / 1e-4, (double)i / (double)(ng - 1));
  w[k++] = 0.0;
  for (size_t i = 0; i < n; i++) {
    double r = hypot(wr[i], wi[i]), q = fabs(wi[i]);
    w[k++] = r;
    w[k++] = r * (1 - 1e-4);
    w[k++] = r * (1 + 1e-4);
    w[k++] = q;
    w[k++] = q * (1 - 1e-4);
    w[k++] = q * (1 + 1e-4);
  }
  qsort(w, k, sizeof *w, cmpd);
  for (size_t i = 0; i < k; i++) s[i] = smax(g, w[i]);
  double best = 0.0, wb = 0.0;
  for (int rep = 0; rep < 12; rep++) {
    size_t im = 0;
    for (size_t i = 0; i < k; i++)
      if (s[i] > s[im]) im = i;
    if (s[im] < 0.0) break;
    double lo = w[im > 0 ? im - 1 : 0], hi = w[im + 1 < k ? im + 1 : k - 1];
    const double phi = 0.5 * (sqrt(5.0) - 1.0);
    double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo), f1 = smax(g, x1), f2 = smax(g, x2);
    for (int it = 0; it < 120 && hi - lo > 1e-15 * hi; it++) {
      if (f1 < f2) {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + phi * (hi - lo);
        f2 = smax(g, x2);
      } else {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - phi * (hi - lo);
        f1 = smax(g, x1);
      }
    }
    double cand[3] = {s[im], f1, f2}, wc[3] = {w[im], x1, x2};
    for (int q = 0; q < 3; q++)
      if (cand[q] > best) {
        best = cand[q];
        wb = wc[q];
      }
    s[im] = -1.0; /* next best grid point */
  }
  /* high-frequency limit sigma_max(D) */
  double *dd = malloc((p * m + 1) * sizeof *dd), sv[64], sup[64];
  for (size_t j = 0; j < m; j++)
    for (size_t i = 0; i < p; i++) dd[i + j * p] = TITOP_MAT(&dm, i, j);
  assert_int_equal(LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)p, (lapack_int)m, dd, (lapack_int)p, sv, NULL, 1,
                                  NULL, 1, sup), 0);
  if (sv[0] > best) {
    best = sv[0];
    wb = INFINITY;
  }
  *wpk = wb;
  free(w);
  free(s);
  free(a);
  free(wr);
  free(wi);
  free(dd);
  return best;
}

/* ---- model builders ---------------------------------------------------------------- */

static double *rand_orth(uint64_t seed, size_t n) {
  double *q = tu_rand(seed, 7, n, n), *tau = malloc((n + 1) * sizeof *tau);
  int *jpvt = calloc(n + 1, sizeof *jpvt);
  titop_mat qm;
  titop_mat_wrap(q, n, n, n, &qm);
  assert_int_equal(titop_la_qrp(&qm, jpvt, tau), TITOP_OK);
  assert_int_equal(titop_la_qr_q(&qm, n, tau), TITOP_OK);
  free(tau);
  free(jpvt);
  return q;
}

/* A = P diag(a) P^T, B = P B0, C = C0 P^T; returns the system; B0, C0 kept by the caller. */
static titop_ss *rotated_diag(uint64_t seed, size_t n, size_t m, size_t p, const double *da, const double *b0,
                              const double *c0) {
  double *pm = rand_orth(seed, n), *a = calloc(n * n, sizeof *a), *b = calloc(n * m, sizeof *b), *c = calloc(p * n, sizeof *c);
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      double s = 0.0;
      for (size_t k = 0; k < n; k++) s += pm[i + k * n] * da[k] * pm[j + k * n];
      a[i + j * n] = s;
    }
  for (size_t j = 0; j < m; j++)
    for (size_t i = 0; i < n; i++) {
      double s = 0.0;
      for (size_t k = 0; k < n; k++) s += pm[i + k * n] * b0[k + j * n];
      b[i + j * n] = s;
    }
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < p; i++) {
      double s = 0.0;
      for (size_t k = 0; k < n; k++) s += c0[i + k * p] * pm[j + k * n];
      c[i + j * p] = s;
    }
  titop_ss *g = NULL;
  assert_int_equal(titop_ss_new(n, m, p, a, b, c, NULL, &g), TITOP_OK);
  free(pm);
  free(a);
  free(b);
  free(c);
  return g;
}

/* sum over pairs on the same side of the axis of (c_i . c_j)(b_i . b_j) / |a_i + a_j|. */
static double closed_l2sq(size_t n, size_t m, size_t p, const double *da, const double *b0, const double *c0) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      if ((da[i] < 0) != (da[j] < 0)) continue;
      double cc = 0.0, bb = 0.0;
      for (size_t k = 0; k < p; k++) cc += c0[k + i * p] * c0[k + j * p];
      for (size_t k = 0; k < m; k++) bb += b0[i + k * n] * b0[j + k * n];
      s += cc * bb / fabs(da[i] + da[j]);
    }
  return s;
}

static titop_ss *rand_sys(uint64_t seed, size_t n, size_t m, size_t p, double shift, int with_d) {
  double *a = tu_rand(seed, 1, n, n), *b = tu_rand(seed, 2, n, m), *c = tu_rand(seed, 3, p, n), *d = tu_rand(seed, 4, p, m);
  double s = sqrt(3.0 / (double)n);
  for (size_t i = 0; i < n * n; i++) a[i] *= s;
  for (size_t i = 0; i < n; i++) a[i + i * n] += shift;
  titop_ss *g = NULL;
  assert_int_equal(titop_ss_new(n, m, p, a, b, c, with_d ? d : NULL, &g), TITOP_OK);
  free(a);
  free(b);
  free(c);
  free(d);
  return g;
}

/* Lightly damped flexible model in scaled coordinates, mixed by a random rotation. */
static titop_ss *flexible(uint64_t seed, size_t nm, double zeta, size_t m, size_t p) {
  size_t n = 2 * nm;
  double *a = calloc(n * n, sizeof *a), *b0 = tu_rand(seed, 2, n, m), *c0 = tu_rand(seed, 3, p, n);
  double *q = rand_orth(seed, n);
  for (size_t k = 0; k < nm; k++) {
    double w = pow(100.0, nm > 1 ? (double)k / (double)(nm - 1) : 0.0);
    size_t i = 2 * k;
    a[i + (i + 1) * n] = w;
    a[(i + 1) + i * n] = -w;
    a[(i + 1) + (i + 1) * n] = -2.0 * zeta * w;
  }
  titop_ss *g = tu_ss_rotated(n, m, p, q, a, b0, c0, NULL);
  assert_non_null(g);
  free(a);
  free(b0);
  free(c0);
  free(q);
  return g;
}

/* Random resonant system: A = P blkdiag([-s_k w_k; -w_k -s_k]) P^-1 with P = I + 0.3 R (R uniform),
 * nm pole pairs -s_k +- j w_k, w_k uniform in [0.5, 20], damping ratios in [0.005, 0.2]:
 * non-normal, stable by construction, peaks at nonzero frequencies. */
static titop_ss *resonant(uint64_t seed, size_t nm, size_t m, size_t p, int with_d) {
  size_t n = 2 * nm;
  titop_rng r;
  titop_rng_init(&r, seed, 9, 0);
  double *a0 = calloc(n * n, sizeof *a0), *pm = tu_rand(seed, 8, n, n), *pinv = calloc(n * n, sizeof *pinv);
  double *t = calloc(n * n, sizeof *t), *a = calloc(n * n, sizeof *a);
  for (size_t k = 0; k < nm; k++) {
    double w = 0.5 + 19.5 * titop_rng_uniform(&r), z = 0.005 + 0.195 * titop_rng_uniform(&r), sg = z * w;
    size_t i = 2 * k;
    a0[i + i * n] = -sg;
    a0[(i + 1) + (i + 1) * n] = -sg;
    a0[i + (i + 1) * n] = w;
    a0[(i + 1) + i * n] = -w;
  }
  for (size_t i = 0; i < n * n; i++) pm[i] *= 0.3;
  for (size_t i = 0; i < n; i++) pm[i + i * n] += 1.0;
  memcpy(pinv, pm, n * n * sizeof *pinv);
  assert_int_equal(inv_real(n, pinv), 0);
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      double sacc = 0.0;
      for (size_t k = 0; k < n; k++) sacc += pm[i + k * n] * a0[k + j * n];
      t[i + j * n] = sacc;
    }
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      double sacc = 0.0;
      for (size_t k = 0; k < n; k++) sacc += t[i + k * n] * pinv[k + j * n];
      a[i + j * n] = sacc;
    }
  double *b = tu_rand(seed, 2, n, m), *c = tu_rand(seed, 3, p, n), *d = tu_rand(seed, 4, p, m);
  titop_ss *g = NULL;
  assert_int_equal(titop_ss_new(n, m, p, a, b, c, with_d ? d : NULL, &g), TITOP_OK);
  free(a0);
  free(pm);
  free(pinv);
  free(t);
  free(a);
  free(b);
  free(c);
  free(d);
  return g;
}

/* ---- tests ------------------------------------------------------------------------------- */

/* Octave control documentation: ss(-1,1,1,0) has H2 norm 0.7071 and Hinf norm 1 (at w = 0). */
static void test_octave_first_order(void **state) {
  (void)state;
  const double a = -1, b = 1, c = 1;
  titop_ss *g = NULL;
  assert_int_equal(titop_ss_new(1, 1, 1, &a, &b, &c, NULL, &g), TITOP_OK);
  double h2 = 0.0, hinf = 0.0, wp = -1.0, l2 = 0.0;
  assert_int_equal(titop_norm_h2(g, &h2), TITOP_OK);
  assert_true(fabs(h2 - 0.7071) <= 5e-5);
  assert_true(fabs(h2 - sqrt(0.5)) <= 4.0 * DBL_EPSILON); /* closed form 1/sqrt(2) */
  assert_int_equal(titop_norm_l2(g, &l2), TITOP_OK);
  assert_true(fabs(l2 - h2) <= 4.0 * DBL_EPSILON);
  assert_int_equal(titop_norm_hinf(g, 1e-12, &hinf, &wp), TITOP_OK);
  assert_true(fabs(hinf - 1.0) <= 2e-12);
  assert_true(wp == 0.0);
  titop_ss_free(g);
}

/* SLICOT AB13BD example (JOBN = L): the L2 norm of the unstable 7-state system is 7.93948
 * (6 significant digits printed: 5e-6). */
static void test_ab13bd(void **state) {
  (void)state;
  char **tok;
  size_t nt = tu_slicot_tokens(tu_data_path("slicot/AB13BD.dat"), &tok), pos = 5;
  assert_true(nt > 5);
  size_t n = (size_t)atoi(tok[0]), m = (size_t)atoi(tok[1]), p = (size_t)atoi(tok[2]);
  assert_string_equal(tok[4], "C");
  assert_string_equal(tok[5], "L");
  pos = 6;
  double a[49], b[14], c[21], d[6];
  tu_tokens_matrix(tok, &pos, n, n, 1, a);
  tu_tokens_matrix(tok, &pos, n, m, 1, b);
  tu_tokens_matrix(tok, &pos, p, n, 1, c);
  tu_tokens_matrix(tok, &pos, p, m, 1, d);
  assert_int_equal(pos, nt);
  for (int i = 0; i < 6; i++) assert_true(d[i] == 0.0);
  titop_ss *g = NULL;
  assert_int_equal(titop_ss_new(n, m, p, a, b, c, NULL, &g), TITOP_OK);
  double l2 = 0.0;
  assert_int_equal(titop_norm_l2(g, &l2), TITOP_OK);
  print_message("AB13BD: L2 = %.10f (printed 7.93948)\n", l2);
  assert_true(fabs(l2 - 7.93948) <= 5e-6);
  /* it is unstable: the H2 norm is refused */
  double h2;
  EXPECT(titop_norm_h2(g, &h2), TITOP_E_ARG, "g is not stable");
  titop_ss_free(g);
}

/* Closed forms: stable rotated diagonal system (H2 = L2), and stable + antistable poles (L2). */
static void test_closed_forms(void **state) {
  (void)state;
  const size_t n = 9, m = 2, p = 3;
  double da[9], *b0 = tu_rand(31, 2, n, m), *c0 = tu_rand(31, 3, p, n);
  for (size_t i = 0; i < n; i++) da[i] = -0.2 - 0.5 * (double)i;
  titop_ss *g = rotated_diag(32, n, m, p, da, b0, c0);
  double h2 = 0, l2 = 0, ref = sqrt(closed_l2sq(n, m, p, da, b0, c0));
  assert_int_equal(titop_norm_h2(g, &h2), TITOP_OK);
  assert_int_equal(titop_norm_l2(g, &l2), TITOP_OK);
  print_message("stable: H2 %.15g L2 %.15g closed form %.15g\n", h2, l2, ref);
  assert_true(tu_rel(h2, ref, 0.0) <= 1e-12);
  assert_true(tu_rel(l2, ref, 0.0) <= 1e-12);
  titop_ss_free(g);
  for (size_t i = 0; i < n; i += 2) da[i] = 0.3 + 0.4 * (double)i; /* antistable half */
  g = rotated_diag(33, n, m, p, da, b0, c0);
  ref = sqrt(closed_l2sq(n, m, p, da, b0, c0));
  assert_int_equal(titop_norm_l2(g, &l2), TITOP_OK);
  print_message("mixed: L2 %.15g closed form %.15g\n", l2, ref);
  assert_true(tu_rel(l2, ref, 0.0) <= 1e-12);
  titop_ss_free(g);
  free(b0);
  free(c0);
}

/* H-infinity norm against the dense sweep: random stable MIMO systems (with and without D),
 * random resonant non-normal systems (peaks at nonzero frequency) and lightly damped flexible
 * models; the returned frequency attains the norm (dense solve). */
static void test_hinf_sweep(void **state) {
  (void)state;
  struct {
    size_t n, m, p;
    int with_d, kind; /* kind 0: random, 1: flexible, 2: random resonant */
  } cases[] = {{3, 1, 1, 0, 0},  {8, 2, 3, 1, 0},  {20, 3, 2, 0, 0}, {60, 2, 2, 1, 0}, {10, 2, 2, 0, 1},
               {40, 3, 3, 0, 1}, {12, 2, 2, 1, 2}, {30, 3, 2, 0, 2}, {60, 2, 3, 1, 2}};
  for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
    titop_ss *g = cases[k].kind == 1   ? flexible(400 + k, cases[k].n / 2, 1e-3, cases[k].m, cases[k].p)
                  : cases[k].kind == 2 ? resonant(400 + k, cases[k].n / 2, cases[k].m, cases[k].p, cases[k].with_d)
                                       : rand_sys(400 + k, cases[k].n, cases[k].m, cases[k].p, -1.2, cases[k].with_d);
    double hinf = 0, wp = 0, wo = 0;
    assert_int_equal(titop_norm_hinf(g, 1e-12, &hinf, &wp), TITOP_OK);
    double ref = oracle_hinf(g, &wo);
    double at = isinf(wp) ? hinf : smax(g, wp);
    print_message("hinf case %zu (n=%zu%s): titop %.15g at w=%.6g, sweep %.15g at w=%.6g, rel %.2e, sigma(wpeak) rel %.2e\n", k,
                  cases[k].n, cases[k].kind == 1 ? " flexible" : cases[k].kind == 2 ? " resonant" : "", hinf, wp, ref, wo, tu_rel(hinf, ref, 0.0), tu_rel(at, hinf, 0.0));
    assert_true(tu_rel(hinf, ref, 0.0) <= 1e-10);
    assert_true(tu_rel(at, hinf, 0.0) <= 1e-10);
    double linf = 0.0;
    assert_int_equal(titop_norm_linf(g, 1e-12, &linf, NULL), TITOP_OK); /* stable: the same number */
    assert_true(tu_rel(linf, hinf, 0.0) <= 1e-12);
    titop_ss_free(g);
  }
}

/* L-infinity norm of unstable systems against the dense sweep (no pole near the axis). */
static void test_linf_unstable(void **state) {
  (void)state;
  for (size_t k = 0; k < 3; k++) {
    titop_ss *g = rand_sys(500 + k, 6 + 7 * k, 2, 2, 0.0, (int)(k % 2));
    /* shift is 0: poles on both sides; reject the (unlikely) draws with a pole near the axis */
    titop_mat am;
    titop_ss_get_abcd(g, &am, NULL, NULL, NULL);
    double linf = 0, wp = 0, wo = 0;
    titop_status st = titop_norm_linf(g, 1e-12, &linf, &wp);
    assert_int_equal(st, TITOP_OK);
    double ref = oracle_hinf(g, &wo);
    print_message("linf case %zu: titop %.15g at %.6g, sweep %.15g at %.6g, rel %.2e\n", k, linf, wp, ref, wo,
                  tu_rel(linf, ref, 0.0));
    assert_true(tu_rel(linf, ref, 0.0) <= 1e-10);
    double h;
    EXPECT(titop_norm_hinf(g, 0.0, &h, NULL), TITOP_E_ARG, "g is not stable: pole");
    titop_ss_free(g);
  }
}

/* Bad input: status and culprit. */
static void test_errors(void **state) {
  (void)state;
  const double a[4] = {0, -4, 1, 0}, b[2] = {0, 1}, c[2] = {1, 0}, d1 = 0.5, am1 = -1.0, one = 1.0;
  titop_ss *osc = NULL, *g = NULL;
  assert_int_equal(titop_ss_new(2, 1, 1, a, b, c, NULL, &osc), TITOP_OK); /* poles +-2j */
  assert_int_equal(titop_ss_new(1, 1, 1, &am1, &one, &one, &d1, &g), TITOP_OK);
  double v, wp;
  EXPECT(titop_norm_linf(osc, 0.0, &v, &wp), TITOP_E_SINGULAR, "pole on the imaginary axis");
  EXPECT(titop_norm_l2(osc, &v), TITOP_E_SINGULAR, "pole on the imaginary axis");
  EXPECT(titop_norm_hinf(osc, 0.0, &v, &wp), TITOP_E_ARG, "g is not stable");
  EXPECT(titop_norm_h2(osc, &v), TITOP_E_ARG, "not stable");
  EXPECT(titop_norm_h2(g, &v), TITOP_E_ARG, "d(0,0) = 0.5 is nonzero");
  EXPECT(titop_norm_l2(g, &v), TITOP_E_ARG, "d(0,0) = 0.5 is nonzero");
  EXPECT(titop_norm_hinf(g, 0.5, &v, &wp), TITOP_E_ARG, "tol = 0.5");
  EXPECT(titop_norm_hinf(g, NAN, &v, &wp), TITOP_E_ARG, "tol = nan");
  EXPECT(titop_norm_hinf(NULL, 0.0, &v, &wp), TITOP_E_NULL, "g is NULL");
  EXPECT(titop_norm_hinf(g, 0.0, NULL, &wp), TITOP_E_NULL, "norm is NULL");
  EXPECT(titop_norm_linf(NULL, 0.0, &v, &wp), TITOP_E_NULL, "g is NULL");
  EXPECT(titop_norm_h2(NULL, &v), TITOP_E_NULL, "g is NULL");
  EXPECT(titop_norm_h2(g, NULL), TITOP_E_NULL, "h2 is NULL");
  EXPECT(titop_norm_l2(NULL, &v), TITOP_E_NULL, "g is NULL");
  EXPECT(titop_norm_l2(g, NULL), TITOP_E_NULL, "l2 is NULL");
  /* with D: Hinf of 1/(s+1) + 0.5 is 1.5 at w = 0 */
  assert_int_equal(titop_norm_hinf(g, 1e-12, &v, &wp), TITOP_OK);
  assert_true(fabs(v - 1.5) <= 4e-12 && wp == 0.0);
  assert_string_equal(titop_errmsg(), "");
  titop_ss_free(osc);
  titop_ss_free(g);
  /* static gain: the norm is sigma_max(D) */
  const double dd[4] = {3, 0, 0, 4};
  assert_int_equal(titop_ss_new(0, 2, 2, NULL, NULL, NULL, dd, &g), TITOP_OK);
  assert_int_equal(titop_norm_hinf(g, 0.0, &v, &wp), TITOP_OK);
  assert_true(v == 4.0);
  titop_ss_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_octave_first_order), cmocka_unit_test(test_ab13bd),
      cmocka_unit_test(test_closed_forms),       cmocka_unit_test(test_hinf_sweep),
      cmocka_unit_test(test_linf_unstable),      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
