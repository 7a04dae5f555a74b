/* test_metrics_stats.c -- quantiles, statistical interpretations and factors (titop/metrics.h).
 *
 * Oracles: hand-computed order statistics (type 1: x_(ceil(p n))) and interpretations of a 3-run
 * ensemble written out below; qsort of a copy for random and adversarial inputs; erf (libm) for the
 * Gaussian factor (k = 1, 2, 3 at p = erf(k / sqrt 2); 1.959963984540054 at 95 %, the value of
 * scipy.stats.norm.ppf(0.975)); the Wilks run counts 59 / 299 / 1109 of simulation.md H.3.
 * Tolerances: exact equality for order statistics (a selection returns a sample value); 8e-15
 * relative for the factors (a few ulps of the Newton fixed point) plus the conditioning of the rounded
 * input p, eps / (4 phi(k)).
 */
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

#include "mt_util.h"

static int cmpd(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void test_quantile_small(void **state) {
  (void)state;
  const double x[5] = {5, 1, 4, 2, 3};
  const double p[7] = {1e-9, 0.2, 0.5, 0.6, 0.61, 0.999, 1.0}, ref[7] = {1, 1, 3, 3, 4, 5, 5};
  for (int i = 0; i < 7; i++) {
    double q;
    OK(titop_metrics_quantile(5, x, p[i], &q));
    assert_true(q == ref[i]);
  }
  assert_string_equal(titop_errmsg(), "");
  /* p n computed in floating point: 0.7 * 10 = 7.000000000000001 must still give the 7th value */
  double y[10], q;
  for (int i = 0; i < 10; i++) y[i] = 10 - i;
  OK(titop_metrics_quantile(10, y, 0.7, &q));
  assert_true(q == 7.0);
  OK(titop_metrics_quantile(1, y, 0.3, &q));
  assert_true(q == 10.0);
}

static void test_quantile_large(void **state) {
  (void)state;
  const size_t n = 100001;
  double *x = malloc(n * sizeof *x), *s = malloc(n * sizeof *s);
  for (int pattern = 0; pattern < 5; pattern++) {
    titop_rng r;
    titop_rng_init(&r, 5, (uint64_t)pattern, 0);
    for (size_t i = 0; i < n; i++) {
      switch (pattern) {
        case 0: x[i] = titop_rng_normal(&r); break;
        case 1: x[i] = (double)i; break;                              /* sorted */
        case 2: x[i] = (double)(n - i); break;                        /* reversed */
        case 3: x[i] = 1.0; break;                                    /* all equal */
        default: x[i] = (double)(i < n / 2 ? i : n - i); break;       /* organ pipe */
      }
    }
    memcpy(s, x, n * sizeof *x);
    qsort(s, n, sizeof *s, cmpd);
    const double ps[4] = {0.5, 0.95, 0.9973, 1.0};
    for (int k = 0; k < 4; k++) {
      double q;
      OK(titop_metrics_quantile(n, x, ps[k], &q));
      size_t idx = (size_t)ceil(ps[k] * (double)n) - 1;
      assert_true(q == s[idx]);
    }
  }
  free(x);
  free(s);
}

static void test_interpretations(void **state) {
  (void)state;
  /* 3 runs of 4 samples: run-major, 1 axis */
  const double e[12] = {1, 2, 3, 4, /* run 0 */ 0, 0, 10, 0, /* run 1 */ -5, 1, 1, 1 /* run 2 */};
  titop_metrics_spec s = mt_spec(TITOP_METRICS_APE, 0, 1, 1, 1);
  titop_metrics_result r;
  OK(titop_metrics_eval(&s, TITOP_METRICS_TEMPORAL, 0.75, 3, 4, 1, e, &r));
  /* per run the 3rd smallest |x|: 3, 0, 1 -> worst run 0 */
  assert_true(r.value == 3.0);
  assert_int_equal(r.worst, 0);
  assert_true(r.interp == TITOP_METRICS_TEMPORAL);
  assert_true(fabs(r.mean - 1.5) <= 1e-15);
  assert_true(r.maxabs == 10.0);
  assert_true(fabs(r.rms - sqrt(158.0 / 12)) <= 1e-15);
  double sd = 0.0;
  for (int i = 0; i < 12; i++) sd += (e[i] - 1.5) * (e[i] - 1.5);
  assert_true(fabs(r.std - sqrt(sd / 12)) <= 1e-15);
  assert_int_equal(r.nrun, 3);
  assert_int_equal(r.len, 4);
  assert_true(r.p == 0.75);
  OK(titop_metrics_eval(&s, TITOP_METRICS_ENSEMBLE, 0.75, 3, 4, 1, e, &r));
  /* per time the 3rd of 3 |x|: 5, 2, 10, 4 -> worst time 2 */
  assert_true(r.value == 10.0);
  assert_int_equal(r.worst, 2);
  OK(titop_metrics_eval(&s, TITOP_METRICS_MIXED, 0.75, 3, 4, 1, e, &r));
  /* all 12 |x| sorted 0 0 0 1 1 1 1 2 3 4 5 10: the 9th */
  assert_true(r.value == 3.0);
  /* PRE: each run against run 0 with windows of 2 samples: run 1 - run 0 means (-1.5, 2.5, 1.5),
   * run 2 - run 0 (-3.5, -1.5, -2.5) */
  titop_metrics_spec p = mt_spec(TITOP_METRICS_PRE, 0, 2, 1, 1);
  OK(titop_metrics_eval(&p, TITOP_METRICS_MIXED, 1.0, 3, 4, 1, e, &r));
  assert_int_equal(r.nrun, 2);
  assert_int_equal(r.len, 3);
  assert_true(r.value == 3.5);
  assert_string_equal(r.label, "PRE");
  OK(titop_metrics_eval(&p, TITOP_METRICS_TEMPORAL, 1.0, 3, 4, 1, e, &r));
  assert_true(r.value == 3.5);
  assert_int_equal(r.worst, 1);
}

static void test_labels(void **state) {
  (void)state;
  titop_metrics_spec s;
  OK(titop_metrics_spec_defaults(&s));
  assert_true(s.index == TITOP_METRICS_APE && s.rpe == TITOP_METRICS_RPE_POOLED && s.dt == 1.0 && s.dts == 1.0 &&
              s.ts == 1.0 && s.weight == TITOP_METRICS_WEIGHT_EXACT);
  const char *names[7] = {"APE", "MPE", "RPE[pooled]", "RPE[end]", "RPE[centre]", "PDE", "PRE"};
  const titop_metrics_index idx[7] = {0, 1, 2, 2, 2, 3, 4};
  const titop_metrics_rpe rpe[7] = {0, 0, 0, 1, 2, 0, 0};
  for (int i = 0; i < 7; i++) {
    s.index = idx[i];
    s.rpe = rpe[i];
    assert_string_equal(titop_metrics_label(&s), names[i]);
  }
  assert_string_equal(titop_metrics_label(NULL), "?");
}

static void test_factors(void **state) {
  (void)state;
  double k;
  for (int n = 1; n <= 5; n++) {
    OK(titop_metrics_gauss_factor(erf(n / sqrt(2.0)), &k));
    printf("gauss factor at erf(%d/sqrt 2): %.17g\n", n, k);
    /* p = erf(n / sqrt 2) is rounded (|dp| <= eps/2) and dk/dp = 1 / (2 phi(n)): near p = 1 that dominates */
    double tol = 8e-15 * n + DBL_EPSILON / (2.0 * 2.0 * exp(-n * n / 2.0) / sqrt(2 * MT_PI));
    assert_true(fabs(k - n) <= tol);
  }
  OK(titop_metrics_gauss_factor(0.95, &k));
  assert_true(fabs(k - 1.959963984540054) <= 4e-15 * k);
  const double ps[5] = {1e-6, 0.5, 0.99, 0.9973, 1 - 1e-12};
  for (int i = 0; i < 5; i++) {
    OK(titop_metrics_gauss_factor(ps[i], &k));
    assert_true(fabs(erfc(k / sqrt(2.0)) - (1 - ps[i])) <= 1e-14 * (1 - ps[i]) + 1e-16);
  }
  size_t n;
  OK(titop_metrics_wilks_runs(0.95, 0.95, &n));
  assert_int_equal(n, 59);
  OK(titop_metrics_wilks_runs(0.99, 0.95, &n));
  assert_int_equal(n, 299);
  OK(titop_metrics_wilks_runs(0.9973, 0.95, &n));
  assert_int_equal(n, 1109);
  OK(titop_metrics_rayleigh_factor(0.0, &k));
  assert_true(k == 0.0);
  OK(titop_metrics_rayleigh_factor(0.9973, &k));
  assert_true(fabs(k - 3.4393) <= 1e-4);
  /* the conservative RSS shortcut of C.1 is sqrt 2 times the 1-axis factor: 2.77 / 4.24 */
  double k1;
  OK(titop_metrics_gauss_factor(0.9973, &k1));
  assert_true(fabs(sqrt(2.0) * k1 - 4.24) <= 0.01);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_quantile_small),  cmocka_unit_test(test_quantile_large),
      cmocka_unit_test(test_interpretations), cmocka_unit_test(test_labels),
      cmocka_unit_test(test_factors),
  };
  return cmocka_run_group_tests_name("metrics.stats", tests, NULL, NULL);
}
