/* test_analysis_modred.c -- Hankel singular values, balanced and modal truncation (titop/modred.h).
 *
 * Oracles: SLICOT AB09AD's published Hankel singular values and order-5 reduced model; the
 * balanced-truncation theorem sigma_{r+1} <= ||G - Gr||_inf <= 2 sum_{i>r} sigma_i, with the true
 * error from a dense frequency sweep refined by golden-section search on the dense solve
 * tu_freqresp (independent of titop's frequency response and norms); closed-form modal
 * eigenvalues -zeta w +- j w sqrt(1 - zeta^2); the DC gain D - C A^-1 B by a dense solve (tu_dc_gain).
 * Tolerances (docs/modules/analysis_freq.md, validation table):
 *  - printed values: 5.1e-5 (half a unit of the 4th decimal);
 *  - printed reduced model: its entries carry 5e-5 rounding, which moves its response by up to
 *    2e-3 relative (as for TB01PD in tests/lft/test_lft_slicot.c);
 *  - theorem bounds: the bound side with 1e-8 relative slack (the sweep's and the Gramians'
 *    round-off; the bound itself is sharp only for a single tail value);
 *  - square-root vs balancing-free: same projection subspaces, 1e-9 relative on the response;
 *  - closed-form eigenvalues and DC gain: 1e-10 relative (eigenvalue condition ~1 for these
 *    well-separated modes). */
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
#include "titop/modred.h"

#define EXPECT(call, code, substr)                                                                      \
  do {                                                                                                  \
    titop_status st_ = (call);                                                                          \
    if (st_ != (code)) fail_msg("%s: got %s (%s)", #call, titop_status_name(st_), titop_errmsg());     \
    if (!strstr(titop_errmsg(), substr)) fail_msg("%s: message '%s' lacks '%s'", #call, titop_errmsg(), substr); \
  } while (0)

/* ---- the dense oracle of ||G1 - G2||_inf ------------------------------------------------ */

static double smax_diff(const titop_ss *g1, const titop_ss *g2, double w) {
  size_t m, p;
  titop_ss_dims(g1, NULL, &m, &p);
  double complex *h1 = malloc((p * m + 1) * sizeof *h1), *h2 = malloc((p * m + 1) * sizeof *h2);
  double s[64], sup[64];
  assert_int_equal(tu_freqresp(g1, w, h1), 0);
  if (g2) {
    assert_int_equal(tu_freqresp(g2, w, h2), 0);
    for (size_t i = 0; i < p * m; i++) h1[i] -= h2[i];
  }
  assert_int_equal(LAPACKE_zgesvd(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)p, (lapack_int)m, (lapack_complex_double *)h1,
                                  (lapack_int)p, s, NULL, 1, NULL, 1, sup), 0);
  free(h1);
  free(h2);
  return s[0];
}

static int cmpd(const void *x, const void *y) {
  double a = *(const double *)x, b = *(const double *)y;
  return (a > b) - (a < b);
}

/* Poles' frequencies of a system (LAPACK dgeev), appended to w; returns the new count. */
static size_t add_poles(const titop_ss *g, double *w, size_t k) {
  size_t n;
  titop_ss_dims(g, &n, NULL, NULL);
  if (n == 0) return k;
  titop_mat am;
  titop_ss_get_abcd(g, &am, NULL, NULL, NULL);
  double *a = malloc(n * n * sizeof *a), *wr = malloc(n * sizeof *wr), *wi = malloc(n * sizeof *wi);
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) a[i + j * n] = TITOP_MAT(&am, i, j);
  assert_int_equal(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, a, (lapack_int)n, wr, wi, NULL, 1, NULL, 1), 0);
  for (size_t i = 0; i < n; i++) {
    w[k++] = hypot(wr[i], wi[i]);
    w[k++] = fabs(wi[i]);
  }
  free(a);
  free(wr);
  free(wi);
  return k;
}

/* sup_w sigma_max(G1(jw) - G2(jw)): 3000 log-spaced points in [1e-4, 1e4] plus both systems'
 * pole frequencies, golden-section refinement of the 12 best points. */
static double oracle_err(const titop_ss *g1, const titop_ss *g2) {
  size_t n1, n2;
  titop_ss_dims(g1, &n1, NULL, NULL);
  titop_ss_dims(g2, &n2, NULL, NULL);
  size_t nt = 3001 + 2 * (n1 + n2), k = 0;
  double *w = malloc(nt * sizeof *w), *s = malloc(nt * sizeof *s);
  for (size_t i = 0; i < 3000; i++) w[k++] = 1e-4 * pow(1e8, (double)i / 2999.0);
  w[k++] = 0.0;
  k = add_poles(g1, w, k);
  k = add_poles(g2, w, k);
  qsort(w, k, sizeof *w, cmpd);
  for (size_t i = 0; i < k; i++) s[i] = smax_diff(g1, g2, w[i]);
  double best = 0.0;
  for (int rep = 0; rep < 12; rep++) {
    size_t im = 0;
    for (size_t i = 0; i < k; i++)
      if (s[i] > s[im]) im = i;
    if (s[im] < 0.0) break;
    double lo = w[im > 0 ? im - 1 : 0], hi = w[im + 1 < k ? im + 1 : k - 1];
    const double phi = 0.5 * (sqrt(5.0) - 1.0);
    double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo), f1 = smax_diff(g1, g2, x1), f2 = smax_diff(g1, g2, x2);
    for (int it = 0; it < 120 && hi - lo > 1e-15 * hi; it++) {
      if (f1 < f2) {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + phi * (hi - lo);
        f2 = smax_diff(g1, g2, x2);
      } else {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - phi * (hi - lo);
        f1 = smax_diff(g1, g2, x1);
      }
    }
    best = fmax(best, fmax(s[im], fmax(f1, f2)));
    s[im] = -1.0;
  }
  free(w);
  free(s);
  return best;
}

static titop_ss *read_ab09ad(void) {
  char **tok;
  size_t nt = tu_slicot_tokens(tu_data_path("slicot/AB09AD.dat"), &tok), pos = 9;
  assert_true(nt > 9);
  size_t n = (size_t)atoi(tok[0]), m = (size_t)atoi(tok[1]), p = (size_t)atoi(tok[2]);
  assert_string_equal(tok[5], "C");
  assert_string_equal(tok[6], "N");
  double a[49], b[14], c[21];
  tu_tokens_matrix(tok, &pos, n, n, 1, a);
  tu_tokens_matrix(tok, &pos, n, m, 1, b);
  tu_tokens_matrix(tok, &pos, p, n, 1, c);
  assert_int_equal(pos, nt);
  titop_ss *g = NULL;
  assert_int_equal(titop_ss_new(n, m, p, a, b, c, NULL, &g), TITOP_OK);
  return g;
}

/* ---- SLICOT AB09AD ------------------------------------------------------------------ */

/* HSV 2.5139 2.0846 1.9178 0.7666 0.5473 0.0253 0.0246 (4 decimals). */
static void test_ab09ad_hsv(void **state) {
  (void)state;
  titop_ss *g = read_ab09ad();
  double hsv[7], ref[7];
  assert_int_equal(titop_modred_hankel_sv(g, hsv), TITOP_OK);
  assert_int_equal(tu_slicot_res_matrix(tu_data_path("slicot/AB09AD.res"), "Hankel singular values", 1, 7, ref), 0);
  for (int i = 0; i < 7; i++) {
    print_message("hsv[%d] = %.8f (printed %.4f)\n", i, hsv[i], ref[i]);
    if (fabs(hsv[i] - ref[i]) > 5.1e-5) fail_msg("hsv[%d] = %.6f vs printed %.4f", i, hsv[i], ref[i]);
  }
  titop_ss_free(g);
}

/* Balancing-free square-root truncation with TOL = 0.1 (AB09AD: JOB = N, ORDSEL = A) keeps
 * order 5; the reduced model's response equals the printed Ar, Br, Cr's (4 decimals); the error
 * bound 2 (0.0253 + 0.0246) and the true error between sigma_6 and the bound; the square-root
 * variant gives the same transfer function. */
static void test_ab09ad_bt(void **state) {
  (void)state;
  titop_ss *g = read_ab09ad(), *r1 = NULL, *r2 = NULL, *ref = NULL;
  titop_modred_info info;
  assert_int_equal(titop_modred_bt(g, TITOP_BT_BALFREE, 0, 0.1, &r1, &info), TITOP_OK);
  assert_int_equal(info.nr, 5);
  assert_int_equal(info.nx_before, 7);
  assert_int_equal(info.nmin, 7);
  size_t nr;
  titop_ss_dims(r1, &nr, NULL, NULL);
  assert_int_equal(nr, 5);
  assert_true(fabs(info.err_bound - 2.0 * (0.0253 + 0.0246)) <= 2.0 * 2.0 * 5.1e-5);
  assert_true(fabs(info.err_lower - 0.0253) <= 5.1e-5);
  double ar[25], br[10], cr[15];
  const char *res = tu_data_path("slicot/AB09AD.res");
  char path[4096];
  snprintf(path, sizeof path, "%s", res);
  assert_int_equal(tu_slicot_res_matrix(path, "reduced state dynamics matrix Ar", 5, 5, ar), 0);
  assert_int_equal(tu_slicot_res_matrix(path, "reduced input/state matrix Br", 5, 2, br), 0);
  assert_int_equal(tu_slicot_res_matrix(path, "reduced state/output matrix Cr", 3, 5, cr), 0);
  assert_int_equal(titop_ss_new(5, 2, 3, ar, br, cr, NULL, &ref), TITOP_OK);
  double w[40];
  for (int k = 0; k < 40; k++) w[k] = 0.01 * pow(1e4, k / 39.0);
  double e = tu_freq_relerr(r1, ref, 40, w, 1e-12);
  print_message("AB09AD order 5: response vs printed model %.2e\n", e);
  assert_true(e <= 2e-3);
  double terr = oracle_err(g, r1);
  print_message("AB09AD: ||G - Gr||_inf = %.6f in [sigma_6 = %.6f, bound = %.6f]\n", terr, info.err_lower, info.err_bound);
  assert_true(terr >= info.err_lower * (1.0 - 1e-8));
  assert_true(terr <= info.err_bound * (1.0 + 1e-8));
  assert_int_equal(titop_modred_bt(g, TITOP_BT_SQRT, 5, 0.0, &r2, NULL), TITOP_OK);
  double e12 = tu_freq_relerr(r1, r2, 40, w, 1e-12);
  print_message("square root vs balancing-free: %.2e\n", e12);
  assert_true(e12 <= 1e-9);
  /* names are kept */
  assert_string_equal(titop_ss_get_name(r1, TITOP_CHAN_INPUT, 1), titop_ss_get_name(g, TITOP_CHAN_INPUT, 1));
  assert_string_equal(titop_ss_get_name(r1, TITOP_CHAN_OUTPUT, 2), titop_ss_get_name(g, TITOP_CHAN_OUTPUT, 2));
  titop_ss_free(g);
  titop_ss_free(r1);
  titop_ss_free(r2);
  titop_ss_free(ref);
}

/* The square-root model is balanced: its Gramians are both diag(sigma_1..sigma_r) (checked
 * through the Hankel singular values of Gr, which must be the leading sigma_i of G: truncating
 * a balanced realisation keeps its Gramians). */
static void test_sqrt_balanced(void **state) {
  (void)state;
  titop_ss *g = read_ab09ad(), *r = NULL;
  double hsv[7], hr[4];
  assert_int_equal(titop_modred_hankel_sv(g, hsv), TITOP_OK);
  assert_int_equal(titop_modred_bt(g, TITOP_BT_SQRT, 4, 0.0, &r, NULL), TITOP_OK);
  assert_int_equal(titop_modred_hankel_sv(r, hr), TITOP_OK);
  for (int i = 0; i < 4; i++) assert_true(tu_rel(hr[i], hsv[i], 0.0) <= 1e-10);
  titop_ss_free(g);
  titop_ss_free(r);
}

/* Random stable systems: the true H-infinity error of balanced truncation lies between
 * sigma_{r+1} and twice the tail, for both variants, several orders. */
static void test_bt_bound_random(void **state) {
  (void)state;
  const size_t ns[] = {6, 12, 25, 40};
  for (size_t s = 0; s < 4; s++) {
    size_t n = ns[s], m = 1 + s % 2, p = 2;
    double *a = tu_rand(600 + s, 1, n, n), *b = tu_rand(600 + s, 2, n, m), *c = tu_rand(600 + s, 3, p, n),
           *d = tu_rand(600 + s, 4, p, m);
    double sc = sqrt(3.0 / (double)n);
    for (size_t i = 0; i < n * n; i++) a[i] *= sc;
    for (size_t i = 0; i < n; i++) a[i + i * n] -= 2.0; /* spectrum in a disc of radius ~1 about -2: stable */
    titop_ss *g = NULL;
    assert_int_equal(titop_ss_new(n, m, p, a, b, c, d, &g), TITOP_OK);
    for (int meth = 0; meth < 2; meth++) {
      size_t nr = n / 3 + (size_t)meth;
      titop_ss *r = NULL;
      titop_modred_info info;
      titop_status sb = titop_modred_bt(g, meth ? TITOP_BT_BALFREE : TITOP_BT_SQRT, nr, 0.0, &r, &info);
      if (sb != TITOP_OK) fail_msg("n = %zu: %s", n, titop_errmsg());
      assert_int_equal(info.nr, nr);
      double terr = oracle_err(g, r);
      print_message("n=%2zu r=%2zu %s: sigma_r+1 %.4e <= err %.4e <= bound %.4e\n", n, nr, meth ? "balfree" : "sqrt   ",
                    info.err_lower, terr, info.err_bound);
      assert_true(terr >= info.err_lower * (1.0 - 1e-8));
      assert_true(terr <= info.err_bound * (1.0 + 1e-8));
      /* D is kept: the error vanishes at infinity */
      assert_true(smax_diff(g, r, 1e9) <= 1e-6 * info.err_bound + 1e-12);
      titop_ss_free(r);
    }
    titop_ss_free(g);
    free(a);
    free(b);
    free(c);
    free(d);
  }
}

/* ---- modal truncation ------------------------------------------------------------------ */

/* Flexible model (scaled coordinates, mixed by a random rotation, plus one first-order pole at
 * -0.5): modes 1..100 rad/s, zeta 1e-3; keep |lambda| <= 10: the kept poles are the closed-form
 * eigenvalues of the chosen modes; with dc_match, Gr(0) = G(0). */
static void test_modal(void **state) {
  (void)state;
  const size_t nm = 8, n = 2 * nm + 1, m = 2, p = 3;
  const double zeta = 1e-3;
  double wk[8], *a = calloc(n * n, sizeof *a), *b0 = tu_rand(70, 2, n, m), *c0 = tu_rand(70, 3, p, n), *d = tu_rand(70, 4, p, m);
  for (size_t k = 0; k < nm; k++) {
    wk[k] = pow(100.0, (double)k / (double)(nm - 1));
    size_t i = 2 * k;
    a[i + (i + 1) * n] = wk[k];
    a[(i + 1) + i * n] = -wk[k];
    a[(i + 1) + (i + 1) * n] = -2.0 * zeta * wk[k];
  }
  a[(n - 1) + (n - 1) * n] = -0.5;
  /* rotate: A = Q^T A0 Q, B = Q^T B0, C = C0 Q */
  double *q = tu_rand(71, 7, n, n), tau[17];
  int jpvt[17] = {0};
  titop_mat qm;
  titop_mat_wrap(q, n, n, n, &qm);
  titop_la_qrp(&qm, jpvt, tau);
  titop_la_qr_q(&qm, n, tau);
  titop_ss *g = tu_ss_rotated(n, m, p, q, a, b0, c0, d), *r = NULL, *r0 = NULL;
  assert_non_null(g);
  assert_int_equal(titop_modred_modal(g, 0.0, 10.0, 1, &r), TITOP_OK);
  size_t nk = 0, nr;
  for (size_t k = 0; k < nm; k++) nk += wk[k] <= 10.0 ? 2 : 0;
  nk += 1; /* the real pole at -0.5 */
  titop_ss_dims(r, &nr, NULL, NULL);
  assert_int_equal(nr, nk);
  /* kept poles against the closed form */
  titop_mat ar;
  titop_ss_get_abcd(r, &ar, NULL, NULL, NULL);
  double *t = malloc(nr * nr * sizeof *t), wr[17], wi[17];
  for (size_t j = 0; j < nr; j++)
    for (size_t i = 0; i < nr; i++) t[i + j * nr] = TITOP_MAT(&ar, i, j);
  assert_int_equal(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)nr, t, (lapack_int)nr, wr, wi, NULL, 1, NULL, 1), 0);
  for (size_t i = 0; i < nr; i++) {
    double best = INFINITY;
    double complex lam = wr[i] + I * wi[i];
    best = fmin(best, cabs(lam + 0.5) / 0.5);
    for (size_t k = 0; k < nm; k++) {
      if (wk[k] > 10.0) continue;
      double complex ex = -zeta * wk[k] + I * wk[k] * sqrt(1.0 - zeta * zeta);
      best = fmin(best, fmin(cabs(lam - ex), cabs(lam - conj(ex))) / wk[k]);
    }
    if (!(best <= 1e-10)) fail_msg("kept pole %zu = %.15g%+.15gi has no closed-form match (%.2e)", i, wr[i], wi[i], best);
  }
  /* DC match */
  double g0[6], r0dc[6];
  assert_int_equal(tu_dc_gain(g, g0), 0);
  assert_int_equal(tu_dc_gain(r, r0dc), 0);
  double num = 0, den = 0;
  for (int i = 0; i < 6; i++) {
    num += (g0[i] - r0dc[i]) * (g0[i] - r0dc[i]);
    den += g0[i] * g0[i];
  }
  print_message("modal: kept %zu of %zu states, DC gain relative error %.2e\n", nr, n, sqrt(num / den));
  assert_true(sqrt(num / den) <= 1e-10);
  /* without the residualisation the DC gain differs by the discarded modes' static gain */
  assert_int_equal(titop_modred_modal(g, 0.0, 10.0, 0, &r0), TITOP_OK);
  assert_int_equal(tu_dc_gain(r0, r0dc), 0);
  num = 0;
  for (int i = 0; i < 6; i++) num += (g0[i] - r0dc[i]) * (g0[i] - r0dc[i]);
  assert_true(sqrt(num / den) > 1e-6);
  /* keep everything: the same system */
  titop_ss *all = NULL;
  assert_int_equal(titop_modred_modal(g, 0.0, INFINITY, 1, &all), TITOP_OK);
  double w[30];
  for (int k = 0; k < 30; k++) w[k] = 0.05 * pow(1e4, k / 29.0);
  assert_true(tu_freq_relerr(all, g, 30, w, 1e-12) <= 1e-10);
  titop_ss_free(all);
  titop_ss_free(g);
  titop_ss_free(r);
  titop_ss_free(r0);
  free(a);
  free(b0);
  free(c0);
  free(d);
  free(q);
  free(t);
}

/* ---- bad input ---------------------------------------------------------------------------- */

static void test_errors(void **state) {
  (void)state;
  const double au[4] = {0.5, 0, 0, -1}, b[2] = {1, 1}, c[2] = {1, 1}, ai[4] = {0, 0, 0, -1};
  titop_ss *un = NULL, *integ = NULL, *r = (titop_ss *)b;
  assert_int_equal(titop_ss_new(2, 1, 1, au, b, c, NULL, &un), TITOP_OK);
  assert_int_equal(titop_ss_new(2, 1, 1, ai, b, c, NULL, &integ), TITOP_OK);
  double hsv[2];
  EXPECT(titop_modred_hankel_sv(un, hsv), TITOP_E_ARG, "g is not stable: eigenvalue 0.5");
  EXPECT(titop_modred_hankel_sv(NULL, hsv), TITOP_E_NULL, "g is NULL");
  EXPECT(titop_modred_hankel_sv(un, NULL), TITOP_E_NULL, "hsv is NULL");
  EXPECT(titop_modred_bt(un, TITOP_BT_SQRT, 1, 0.0, &r, NULL), TITOP_E_ARG, "not stable");
  assert_null(r);
  EXPECT(titop_modred_bt(integ, TITOP_BT_SQRT, 3, 0.0, &r, NULL), TITOP_E_ARG, "nr = 3 exceeds the order of g (2 states)");
  EXPECT(titop_modred_bt(integ, TITOP_BT_SQRT, 0, -1.0, &r, NULL), TITOP_E_ARG, "tol = -1");
  EXPECT(titop_modred_bt(integ, (titop_bt_method)9, 1, 0.0, &r, NULL), TITOP_E_ARG, "method = 9");
  EXPECT(titop_modred_bt(NULL, TITOP_BT_SQRT, 1, 0.0, &r, NULL), TITOP_E_NULL, "g is NULL");
  EXPECT(titop_modred_bt(integ, TITOP_BT_SQRT, 1, 0.0, NULL, NULL), TITOP_E_NULL, "out is NULL");
  EXPECT(titop_modred_modal(integ, 2.0, 1.0, 0, &r), TITOP_E_RANGE, "[2, 1] needs wlo <= whi");
  EXPECT(titop_modred_modal(integ, -1.0, 1.0, 0, &r), TITOP_E_ARG, "wlo = -1");
  EXPECT(titop_modred_modal(integ, 0.0, NAN, 0, &r), TITOP_E_ARG, "whi is NaN");
  EXPECT(titop_modred_modal(NULL, 0.0, 1.0, 0, &r), TITOP_E_NULL, "g is NULL");
  EXPECT(titop_modred_modal(integ, 0.0, 1.0, 0, NULL), TITOP_E_NULL, "out is NULL");
  /* discarding the integrator (|lambda| = 0 < wlo) with dc_match: no static gain */
  EXPECT(titop_modred_modal(integ, 0.5, 2.0, 1, &r), TITOP_E_SINGULAR, "no static gain");
  assert_null(r);
  /* without dc_match it is fine: keeps the pole at -1 */
  assert_int_equal(titop_modred_modal(integ, 0.5, 2.0, 0, &r), TITOP_OK);
  size_t nr;
  titop_ss_dims(r, &nr, NULL, NULL);
  assert_int_equal(nr, 1);
  titop_ss_free(r);
  titop_ss_free(un);
  titop_ss_free(integ);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ab09ad_hsv),     cmocka_unit_test(test_ab09ad_bt),
      cmocka_unit_test(test_sqrt_balanced),  cmocka_unit_test(test_bt_bound_random),
      cmocka_unit_test(test_modal),          cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
