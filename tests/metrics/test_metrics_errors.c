/* test_metrics_errors.c -- every precondition of titop/metrics.h (STYLE C4, C7): the status and
 * the culprit's name in titop_errmsg(); outputs untouched on failure; the message reset by a
 * successful call. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "mt_util.h"
#include "titop/ss.h"

static void test_spec_and_series(void **state) {
  (void)state;
  double e[20], out[20], m[20];
  for (int i = 0; i < 20; i++) {
    e[i] = 0.1 * i;
    out[i] = -7.0;
  }
  size_t len = 99;
  EXPECT(titop_metrics_spec_defaults(NULL), TITOP_E_NULL, "s is NULL");
  titop_metrics_spec s = mt_spec(TITOP_METRICS_MPE, 0, 5.0, 8.0, 1.0), b;
  /* window_mean */
  EXPECT(titop_metrics_window_mean(20, NULL, 3, m), TITOP_E_NULL, "e is NULL");
  EXPECT(titop_metrics_window_mean(20, e, 3, NULL), TITOP_E_NULL, "m is NULL");
  EXPECT(titop_metrics_window_mean(0, e, 3, m), TITOP_E_ARG, "empty series");
  EXPECT(titop_metrics_window_mean(20, e, 0, m), TITOP_E_ARG, "empty window");
  EXPECT(titop_metrics_window_mean(20, e, 21, m), TITOP_E_DIM, "longer than the series");
  e[3] = NAN;
  EXPECT(titop_metrics_window_mean(20, e, 3, m), TITOP_E_NONFINITE, "e[3]");
  e[3] = 0.3;
  OK(titop_metrics_window_mean(20, e, 3, m));
  assert_string_equal(titop_errmsg(), "");
  /* definition fields */
  b = s;
  b.index = (titop_metrics_index)9;
  EXPECT(titop_metrics_series_len(&b, 20, &len), TITOP_E_ARG, "s->index");
  b = s;
  b.rpe = (titop_metrics_rpe)5;
  EXPECT(titop_metrics_series_len(&b, 20, &len), TITOP_E_ARG, "s->rpe");
  b = s;
  b.weight = (titop_metrics_weight)5;
  EXPECT(titop_metrics_series_len(&b, 20, &len), TITOP_E_ARG, "s->weight");
  b = s;
  b.ts = 0.0;
  EXPECT(titop_metrics_series_len(&b, 20, &len), TITOP_E_ARG, "s->ts");
  b = s;
  b.dt = NAN;
  EXPECT(titop_metrics_series_len(&b, 20, &len), TITOP_E_ARG, "s->dt");
  b = s;
  b.dt = 0.4;
  EXPECT(titop_metrics_series_len(&b, 20, &len), TITOP_E_ARG, "shorter than half a sample");
  b = s;
  b.index = TITOP_METRICS_PDE;
  b.dts = -1.0;
  EXPECT(titop_metrics_series_len(&b, 20, &len), TITOP_E_ARG, "s->dts");
  b.dts = 16.0;
  EXPECT(titop_metrics_series_len(&b, 20, &len), TITOP_E_DIM, "two windows of 5 samples 16 apart need 21");
  assert_int_equal(len, 99);
  EXPECT(titop_metrics_series_len(NULL, 20, &len), TITOP_E_NULL, "s is NULL");
  EXPECT(titop_metrics_series_len(&s, 20, NULL), TITOP_E_NULL, "len is NULL");
  EXPECT(titop_metrics_series_len(&s, 0, &len), TITOP_E_ARG, "empty series");
  EXPECT(titop_metrics_series_len(&s, 4, &len), TITOP_E_DIM, "window of 5 samples (dt = 5 s) is longer than the series");
  OK(titop_metrics_series_len(&s, 20, &len));
  assert_int_equal(len, 16);
  /* series */
  EXPECT(titop_metrics_series(&s, 20, 1, NULL, out), TITOP_E_NULL, "e is NULL");
  EXPECT(titop_metrics_series(&s, 20, 1, e, NULL), TITOP_E_NULL, "out is NULL");
  EXPECT(titop_metrics_series(&s, 20, 3, e, out), TITOP_E_ARG, "naxes = 3");
  EXPECT(titop_metrics_series(&s, 0, 1, e, out), TITOP_E_ARG, "empty series");
  EXPECT(titop_metrics_series(&s, 4, 1, e, out), TITOP_E_DIM, "longer than e (4 samples)");
  e[13] = INFINITY;
  EXPECT(titop_metrics_series(&s, 10, 2, e, out), TITOP_E_NONFINITE, "axis 1, sample 3");
  e[13] = 1.3;
  b = s;
  b.index = TITOP_METRICS_PRE;
  EXPECT(titop_metrics_series(&b, 20, 1, e, out), TITOP_E_ARG, "titop_metrics_pre_series");
  for (int i = 0; i < 20; i++) assert_true(out[i] == -7.0); /* untouched */
  /* pre_series */
  EXPECT(titop_metrics_pre_series(NULL, 20, e, 20, e, 1, out), TITOP_E_NULL, "s is NULL");
  EXPECT(titop_metrics_pre_series(&s, 20, e, 4, e, 1, out), TITOP_E_DIM, "longer than eb");
  EXPECT(titop_metrics_pre_series(&s, 20, NULL, 20, e, 1, out), TITOP_E_NULL, "ea is NULL");
  e[2] = NAN;
  EXPECT(titop_metrics_pre_series(&s, 20, e, 20, e + 5, 1, out), TITOP_E_NONFINITE, "ea[2]");
  e[2] = 0.2;
  OK(titop_metrics_pre_series(&s, 20, e, 15, e + 5, 1, out));
  assert_true(fabs(out[0] - 0.5) <= 1e-15); /* offset of 5 samples of a 0.1 ramp */
}

static void test_stats_errors(void **state) {
  (void)state;
  double x[6] = {1, 2, 3, 4, 5, 6}, q = -1;
  EXPECT(titop_metrics_quantile(6, NULL, 0.5, &q), TITOP_E_NULL, "x is NULL");
  EXPECT(titop_metrics_quantile(6, x, 0.5, NULL), TITOP_E_NULL, "q is NULL");
  EXPECT(titop_metrics_quantile(0, x, 0.5, &q), TITOP_E_ARG, "empty input");
  EXPECT(titop_metrics_quantile(6, x, 0.0, &q), TITOP_E_OUTOFRANGE, "bad probability");
  EXPECT(titop_metrics_quantile(6, x, 1.5, &q), TITOP_E_OUTOFRANGE, "p = 1.5");
  EXPECT(titop_metrics_quantile(6, x, NAN, &q), TITOP_E_OUTOFRANGE, "bad probability");
  x[2] = NAN;
  EXPECT(titop_metrics_quantile(6, x, 0.5, &q), TITOP_E_NONFINITE, "x[2]");
  assert_true(q == -1);
  x[2] = 3;
  titop_metrics_spec s = mt_spec(TITOP_METRICS_MPE, 0, 2.0, 1.0, 1.0);
  titop_metrics_result r;
  memset(&r, 0, sizeof r);
  EXPECT(titop_metrics_eval(&s, (titop_metrics_interp)7, 0.5, 1, 6, 1, x, &r), TITOP_E_ARG, "interp");
  EXPECT(titop_metrics_eval(&s, TITOP_METRICS_MIXED, 0.5, 0, 6, 1, x, &r), TITOP_E_ARG, "nrun = 0");
  EXPECT(titop_metrics_eval(&s, TITOP_METRICS_MIXED, 0.5, 1, 6, 0, x, &r), TITOP_E_ARG, "naxes = 0");
  EXPECT(titop_metrics_eval(&s, TITOP_METRICS_MIXED, 0.5, 1, 0, 1, x, &r), TITOP_E_ARG, "empty series");
  EXPECT(titop_metrics_eval(&s, TITOP_METRICS_MIXED, -0.5, 1, 6, 1, x, &r), TITOP_E_OUTOFRANGE, "bad probability");
  EXPECT(titop_metrics_eval(&s, TITOP_METRICS_MIXED, 0.5, 1, 6, 1, NULL, &r), TITOP_E_NULL, "e is NULL");
  EXPECT(titop_metrics_eval(&s, TITOP_METRICS_MIXED, 0.5, 1, 6, 1, x, NULL), TITOP_E_NULL, "res is NULL");
  EXPECT(titop_metrics_eval(&s, TITOP_METRICS_MIXED, 0.5, 1, 1, 1, x, &r), TITOP_E_DIM, "longer than a run");
  titop_metrics_spec p = s;
  p.index = TITOP_METRICS_PRE;
  EXPECT(titop_metrics_eval(&p, TITOP_METRICS_MIXED, 0.5, 1, 6, 1, x, &r), TITOP_E_ARG, "at least 2 runs");
  x[4] = INFINITY;
  EXPECT(titop_metrics_eval(&s, TITOP_METRICS_MIXED, 0.5, 2, 3, 1, x, &r), TITOP_E_NONFINITE, "run 1, axis 0, sample 1");
  assert_true(r.label == NULL); /* untouched */
  double k = -1;
  EXPECT(titop_metrics_gauss_factor(1.0, &k), TITOP_E_OUTOFRANGE, "bad probability");
  EXPECT(titop_metrics_gauss_factor(0.5, NULL), TITOP_E_NULL, "k is NULL");
  EXPECT(titop_metrics_rayleigh_factor(1.0, &k), TITOP_E_OUTOFRANGE, "p = 1");
  EXPECT(titop_metrics_rayleigh_factor(-0.1, &k), TITOP_E_OUTOFRANGE, "bad probability");
  EXPECT(titop_metrics_rayleigh_factor(0.5, NULL), TITOP_E_NULL, "k is NULL");
  size_t n = 0;
  EXPECT(titop_metrics_wilks_runs(0.95, 1.0, &n), TITOP_E_OUTOFRANGE, "bad confidence");
  EXPECT(titop_metrics_wilks_runs(1.0, 0.95, &n), TITOP_E_OUTOFRANGE, "bad probability");
  EXPECT(titop_metrics_wilks_runs(0.9, 0.9, NULL), TITOP_E_NULL, "n is NULL");
  assert_true(k == -1 && n == 0);
}

static void test_freq_errors(void **state) {
  (void)state;
  titop_metrics_spec s = mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_POOLED, 1.0, 2.0, 0.1);
  double w[3] = {0.0, 1.0, 2.0}, S[3] = {1.0, 1.0, 1.0}, wt[3], v = -1, e;
  EXPECT(titop_metrics_weight_eval(&s, 0, w, wt), TITOP_E_ARG, "empty frequency grid");
  EXPECT(titop_metrics_weight_eval(&s, 3, NULL, wt), TITOP_E_NULL, "w is NULL");
  EXPECT(titop_metrics_weight_eval(&s, 3, w, NULL), TITOP_E_NULL, "wt is NULL");
  w[1] = NAN;
  EXPECT(titop_metrics_weight_eval(&s, 3, w, wt), TITOP_E_NONFINITE, "w[1]");
  EXPECT(titop_metrics_psd_var(&s, 3, w, S, 0, &v, &e), TITOP_E_NONFINITE, "w[1]");
  w[1] = 1.0;
  EXPECT(titop_metrics_psd_var(&s, 1, w, S, 0, &v, &e), TITOP_E_ARG, "nf = 1");
  EXPECT(titop_metrics_psd_var(&s, 3, w, S, NAN, &v, &e), TITOP_E_ARG, "reltol");
  EXPECT(titop_metrics_psd_var(&s, 3, w, NULL, 0, &v, &e), TITOP_E_NULL, "S is NULL");
  EXPECT(titop_metrics_psd_var(&s, 3, w, S, 0, NULL, &e), TITOP_E_NULL, "var is NULL");
  w[2] = 1.0;
  EXPECT(titop_metrics_psd_var(&s, 3, w, S, 0, &v, &e), TITOP_E_OUTOFRANGE, "w[2] = 1: frequencies must increase");
  w[2] = 2.0;
  w[0] = -1.0;
  EXPECT(titop_metrics_psd_var(&s, 3, w, S, 0, &v, &e), TITOP_E_OUTOFRANGE, "w[0] = -1");
  w[0] = 0.0;
  S[1] = -1.0;
  EXPECT(titop_metrics_psd_var(&s, 3, w, S, 0, &v, &e), TITOP_E_OUTOFRANGE, "S[1] = -1");
  S[1] = NAN;
  EXPECT(titop_metrics_psd_var(&s, 3, w, S, 0, &v, &e), TITOP_E_NONFINITE, "S[1]");
  S[1] = 1.0;
  titop_metrics_spec pe = s;
  pe.weight = TITOP_METRICS_WEIGHT_PEET;
  pe.rpe = TITOP_METRICS_RPE_CENTRE;
  EXPECT(titop_metrics_psd_var(&pe, 3, w, S, 0, &v, &e), TITOP_E_ARG, "PEET has no rational filter for RPE[centre]");
  assert_true(v == -1);
  OK(titop_metrics_psd_var(&s, 3, w, S, 0, &v, &e));
  assert_string_equal(titop_errmsg(), "");
  /* ss_var */
  double a[4] = {0.0, -4.0, 1.0, -0.4}, b[2] = {0.0, 4.0}, c[2] = {1.0, 0.0}, d1 = 0.5;
  titop_ss *g = NULL, *gd = NULL;
  OK(titop_ss_new(2, 1, 1, a, b, c, NULL, &g));
  OK(titop_ss_new(2, 1, 1, a, b, c, &d1, &gd));
  size_t sel = 0, bad = 5;
  double q = 1.0, q2[4] = {1.0, 0.5, 0.4, 1.0}, qn[4] = {1.0, 0.0, 0.0, -1.0}, qnan[4] = {1.0, 0.0, 0.0, NAN};
  v = -1;
  EXPECT(titop_metrics_ss_var(&s, NULL, 1, &sel, &q, NULL, NULL, 0, &v, NULL), TITOP_E_NULL, "g is NULL");
  EXPECT(titop_metrics_ss_var(&s, g, 1, NULL, &q, NULL, NULL, 0, &v, NULL), TITOP_E_NULL, "sel is NULL");
  EXPECT(titop_metrics_ss_var(&s, g, 1, &sel, &q, NULL, NULL, 0, NULL, NULL), TITOP_E_NULL, "var is NULL");
  EXPECT(titop_metrics_ss_var(&s, g, 0, &sel, &q, NULL, NULL, 0, &v, NULL), TITOP_E_ARG, "nsel = 0");
  EXPECT(titop_metrics_ss_var(&s, g, 1, &bad, &q, NULL, NULL, 0, &v, NULL), TITOP_E_DIM, "sel[0] = 5: g has 1 outputs");
  EXPECT(titop_metrics_ss_var(&s, g, 1, &sel, &q, NULL, NULL, NAN, &v, NULL), TITOP_E_ARG, "reltol");
  EXPECT(titop_metrics_ss_var(&s, gd, 1, &sel, &q, NULL, NULL, 0, &v, NULL), TITOP_E_ARG, "feedthrough");
  /* a 2-input system for the Q checks */
  double b2[4] = {0.0, 4.0, 0.0, 1.0};
  titop_ss *g2 = NULL;
  OK(titop_ss_new(2, 2, 1, a, b2, c, NULL, &g2));
  EXPECT(titop_metrics_ss_var(&s, g2, 1, &sel, q2, NULL, NULL, 0, &v, NULL), TITOP_E_OUTOFRANGE, "must be symmetric");
  EXPECT(titop_metrics_ss_var(&s, g2, 1, &sel, qn, NULL, NULL, 0, &v, NULL), TITOP_E_OUTOFRANGE, "q(1,1) = -1");
  EXPECT(titop_metrics_ss_var(&s, g2, 1, &sel, qnan, NULL, NULL, 0, &v, NULL), TITOP_E_NONFINITE, "q[3]");
  assert_true(v == -1);
  OK(titop_metrics_ss_var(&s, g, 1, &sel, &q, NULL, NULL, 0, &v, NULL));
  assert_string_equal(titop_errmsg(), "");
  titop_ss_free(g);
  titop_ss_free(gd);
  titop_ss_free(g2);
}

static double neg_shape(double w, void *ctx) {
  (void)ctx;
  return w > 1.0 ? -1.0 : 1.0;
}

static void test_shape_errors(void **state) {
  (void)state;
  double a[4] = {0.0, -4.0, 1.0, -0.4}, b[2] = {0.0, 4.0}, c[2] = {1.0, 0.0}, v = -1;
  titop_ss *g = NULL;
  OK(titop_ss_new(2, 1, 1, a, b, c, NULL, &g));
  titop_metrics_spec s = mt_spec(TITOP_METRICS_APE, 0, 1.0, 2.0, 0.1);
  size_t sel = 0;
  EXPECT(titop_metrics_ss_var(&s, g, 1, &sel, NULL, neg_shape, NULL, 0, &v, NULL), TITOP_E_OUTOFRANGE, "shape(");
  assert_true(v == -1);
  titop_ss_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_spec_and_series),
      cmocka_unit_test(test_stats_errors),
      cmocka_unit_test(test_freq_errors),
      cmocka_unit_test(test_shape_errors),
  };
  return cmocka_run_group_tests_name("metrics.errors", tests, NULL, NULL);
}
