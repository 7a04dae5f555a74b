/* test_campaign_plan.c -- the plan of a campaign (titop/campaign.h, issue 10).
 * Oracles: run k's spacecraft is the LFT's titop_lft_sample(L, seed, k) (a different code path:
 * the spec's parameter records vs the built LFT's blocks); the linear run's margins equal
 * titop_mission_margins' and titop_mission_budget's sample k + 1 of the nominal mission (plant
 * from the LFT sampled, law designed on the nominal: two constructions); the order statistic against an independent
 * binomial computation (the lower tail by the pmf recurrence) and the published run counts
 * 59 / 299 / 1109 (simulation.md H.3); bad arguments. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "testutil.h"

#define SEED 11

typedef struct fixture {
  titop_spec *spec;
  titop_scenario *sc;
} fixture;

static void open_rigid(fixture *f) {
  assert_int_equal(titop_spec_read_file(TITOP_SOURCE_DIR "/tests/mission/rigid.json", &f->spec), TITOP_OK);
  assert_int_equal(titop_scenario_read_file(TITOP_SOURCE_DIR "/tests/mission/scenario_rigid.json", &f->sc), TITOP_OK);
}

static void close_rigid(fixture *f) {
  titop_scenario_free(f->sc);
  titop_spec_free(f->spec);
}

static void test_draw_is_lft_sample(void **state) {
  (void)state;
  fixture f;
  open_rigid(&f);
  titop_campaign *c = NULL;
  assert_int_equal(titop_campaign_new(f.spec, f.sc, TITOP_CAMPAIGN_MISSION, SEED, &c), TITOP_OK);
  titop_spec_build_opts o;
  titop_spec_build_opts_default(&o);
  titop_lft *L = NULL;
  assert_true(titop_spec_build(f.spec, &o, &L, NULL) >= 0);
  size_t np = titop_campaign_nparams(c), nb = titop_lft_nblocks(L);
  assert_int_equal(np, 4);
  double v[8], w[32];
  uint64_t s0 = 0, s1 = 0, s2 = 0;
  for (uint64_t k = 0; k < 20; k++) {
    assert_int_equal(titop_campaign_draw(c, k, v, &s0), TITOP_OK);
    assert_int_equal(titop_lft_sample(L, SEED, k, w), TITOP_OK);
    for (size_t i = 0; i < np; i++) {
      titop_param p;
      size_t b;
      titop_campaign_get_param(c, i, &p);
      assert_int_equal(titop_lft_find_block(L, p.name, &b), TITOP_OK);
      assert_true(b < nb);
      assert_memory_equal(&v[i], &w[b], sizeof(double)); /* the same bits */
      assert_true(v[i] >= p.lo && v[i] <= p.hi);
    }
    assert_true(s0 < (UINT64_C(1) << 53) && (double)s0 == (double)(uint64_t)(double)s0);
    if (k == 3) s1 = s0;
    if (k == 4) s2 = s0;
  }
  assert_int_equal(titop_campaign_draw(c, 3, v, &s0), TITOP_OK); /* pure in k, any order */
  assert_true(s0 == s1 && s1 != s2);
  titop_lft_free(L);
  titop_campaign_free(c);
  close_rigid(&f);
}

static void test_columns_and_run(void **state) {
  (void)state;
  fixture f;
  open_rigid(&f);
  titop_campaign *c = NULL;
  assert_int_equal(titop_campaign_new(f.spec, f.sc, TITOP_CAMPAIGN_MISSION, SEED, &c), TITOP_OK);
  size_t nq = titop_scenario_nreqs(f.sc), nph = titop_scenario_nphases(f.sc), nc = titop_campaign_ncols(c);
  assert_int_equal(nc, 2 * nq + nph + 2);
  assert_string_equal(titop_campaign_column(c, 0), "APE1");
  assert_string_equal(titop_campaign_column(c, 1), "APE1.pass");
  assert_string_equal(titop_campaign_column(c, nc - 1), "all_pass");
  assert_int_equal(titop_campaign_column_sense(c, 0), 1);
  assert_int_equal(titop_campaign_column_sense(c, nc - 1), -1);
  assert_null(titop_campaign_column(c, nc));
  /* run 2 = the mission flown by hand on the drawn spacecraft with the drawn seed */
  double x[64], v[8];
  uint64_t seed;
  titop_status rs;
  char msg[256];
  assert_int_equal(titop_campaign_run(c, 2, x, &rs, msg, sizeof msg), TITOP_OK);
  assert_int_equal(rs, TITOP_OK);
  assert_string_equal(msg, "");
  titop_campaign_draw(c, 2, v, &seed);
  const char *names[4];
  for (size_t i = 0; i < 4; i++) {
    titop_param p;
    titop_campaign_get_param(c, i, &p);
    names[i] = p.name;
  }
  titop_mission *m = NULL;
  assert_true(titop_mission_new(f.spec, f.sc, 4, names, v, &m) >= 0);
  assert_int_equal(titop_mission_set_seed(m, seed), TITOP_OK);
  assert_int_equal(titop_mission_run(m), TITOP_OK);
  for (size_t i = 0; i < nq; i++) {
    titop_mission_result r;
    titop_mission_get_result(m, i, &r);
    assert_memory_equal(&x[2 * i], &r.value, sizeof(double));
    assert_true(x[2 * i + 1] == (double)(r.evaluated && r.pass));
  }
  double sci = titop_mission_science_time(m);
  assert_memory_equal(&x[nc - 2], &sci, sizeof(double));
  titop_mission_free(m);
  titop_campaign_free(c);
  close_rigid(&f);
}

static void test_linear_is_margins_sample(void **state) {
  (void)state;
  fixture f;
  open_rigid(&f);
  titop_campaign *c = NULL;
  assert_int_equal(titop_campaign_new(f.spec, f.sc, TITOP_CAMPAIGN_LINEAR, SEED, &c), TITOP_OK);
  /* coarse and fine: 7 margin columns each; the budget of APE2, RPE2, APE3, PDE3; all_pass */
  assert_int_equal(titop_campaign_ncols(c), 19);
  assert_string_equal(titop_campaign_column(c, 14), "APE2.fd");
  assert_int_equal(titop_campaign_column_sense(c, 14), 1);
  titop_mission *m = NULL;
  assert_true(titop_mission_new(f.spec, f.sc, 0, NULL, NULL, &m) >= 0);
  titop_mission_margin mm[16];
  titop_mission_budget_entry be[32];
  size_t n = 0, nb = 0;
  assert_int_equal(titop_mission_margins(m, f.spec, 3, SEED, 16, mm, &n), TITOP_OK);
  assert_true(titop_mission_budget(m, f.spec, 3, SEED, 32, be, &nb) >= 0);
  assert_int_equal(n, 8);
  assert_int_equal(nb, 16); /* 2 requirements per phase, 2 phases, 4 samples */
  double worst = 0.0, worst_fd = 0.0;
  for (uint64_t k = 0; k < 3; k++) {
    double x[32];
    titop_status rs;
    assert_int_equal(titop_campaign_run(c, k, x, &rs, NULL, 0), TITOP_OK);
    assert_true(rs >= 0);
    for (size_t ph = 0; ph < 2; ph++) {
      const titop_mission_margin *r = &mm[4 * ph + k + 1]; /* phase-major, sample k + 1 */
      double al = fmin(r->alpha[0], fmin(r->alpha[1], r->alpha[2]));
      assert_true(r->stable && x[7 * ph] == 1.0);
      worst = fmax(worst, fabs(x[7 * ph + 3] - al) / al);
      worst = fmax(worst, fabs(x[7 * ph + 4] - r->multi_alpha) / r->multi_alpha);
      for (size_t q = 0; q < 2; q++) { /* phase-major, then sample, then requirement */
        const titop_mission_budget_entry *e = &be[8 * ph + 2 * (k + 1) + q];
        assert_true(e->evaluated && e->sample == k + 1);
        worst_fd = fmax(worst_fd, fabs(x[14 + 2 * ph + q] - e->value) / e->value);
      }
    }
  }
  printf("linear runs vs titop_mission_margins / titop_mission_budget samples: %.2e / %.2e\n", worst, worst_fd);
  assert_true(worst < 1e-8 && worst_fd < 1e-8);
  titop_mission_free(m);
  titop_campaign_free(c);
  close_rigid(&f);
}

/* P(Bin(n, q) >= r) by the lower tail 1 - sum_{j < r} pmf(j), pmf by the recurrence
 * pmf(j + 1) = pmf(j) (n - j) q / ((j + 1) (1 - q)) -- not the library's top-down log sum. */
static double upper_tail(size_t n, double q, size_t r) {
  double pmf = pow(1.0 - q, (double)n), low = 0.0;
  for (size_t j = 0; j < r; j++) {
    low += pmf;
    pmf *= (double)(n - j) * q / ((double)(j + 1) * (1.0 - q));
  }
  return 1.0 - low;
}

static void test_order_stat(void **state) {
  (void)state;
  static const double P[3] = {0.95, 0.99, 0.9973};
  static const size_t N[3] = {59, 299, 1109}; /* simulation.md H.3 */
  for (int i = 0; i < 3; i++) {
    size_t r = 9, need = 0;
    assert_int_equal(titop_campaign_order_stat(N[i] - 1, P[i], 0.95, &r), TITOP_OK);
    assert_int_equal(r, 0);
    assert_int_equal(titop_campaign_order_stat(N[i], P[i], 0.95, &r), TITOP_OK);
    assert_int_equal(r, 1);
    titop_metrics_wilks_runs(P[i], 0.95, &need);
    assert_int_equal(need, N[i]);
  }
  for (size_t n = 1; n <= 3000; n += 37)
    for (int i = 0; i < 3; i++) {
      size_t r;
      assert_int_equal(titop_campaign_order_stat(n, P[i], 0.95, &r), TITOP_OK);
      if (r) assert_true(upper_tail(n, 1.0 - P[i], r) >= 0.95 - 1e-12);
      assert_true(upper_tail(n, 1.0 - P[i], r + 1) < 0.95 + 1e-12);
    }
  size_t r;
  assert_int_equal(titop_campaign_order_stat(1000, 0.95, 0.95, &r), TITOP_OK);
  printf("n = 1000, p = 0.95, c = 0.95: the %zu-th largest run\n", r);
  assert_int_equal(titop_campaign_order_stat(10, 1.0, 0.95, &r), TITOP_E_OUTOFRANGE);
  assert_int_equal(titop_campaign_order_stat(10, 0.9, 0.0, &r), TITOP_E_OUTOFRANGE);
  assert_int_equal(titop_campaign_order_stat(10, 0.9, 0.9, NULL), TITOP_E_NULL);
}

static void test_errors(void **state) {
  (void)state;
  fixture f;
  open_rigid(&f);
  titop_campaign *c = NULL;
  assert_int_equal(titop_campaign_new(NULL, f.sc, TITOP_CAMPAIGN_MISSION, 1, &c), TITOP_E_NULL);
  assert_int_equal(titop_campaign_new(f.spec, f.sc, (titop_campaign_kind)7, 1, &c), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "kind 7"));
  assert_int_equal(titop_campaign_new(f.spec, f.sc, TITOP_CAMPAIGN_LINEAR, 1, &c), TITOP_OK);
  assert_int_equal(titop_campaign_set_controller(c, "x.so", NULL), TITOP_E_MISUSE);
  assert_int_equal(titop_campaign_set_method(c, TITOP_SIM_RK4, -1.0), TITOP_E_ARG);
  titop_status rs;
  assert_int_equal(titop_campaign_run(c, 0, NULL, &rs, NULL, 0), TITOP_E_NULL);
  titop_param p;
  assert_int_equal(titop_campaign_get_param(c, 4, &p), TITOP_E_ARG);
  titop_campaign_free(c);
  titop_campaign_free(NULL);
  /* a controller library that does not load: the run fails, the call does not */
  assert_int_equal(titop_campaign_new(f.spec, f.sc, TITOP_CAMPAIGN_MISSION, 1, &c), TITOP_OK);
  assert_int_equal(titop_campaign_set_controller(c, "/nonexistent/ctl.so", NULL), TITOP_OK);
  double x[64];
  char msg[512];
  assert_int_equal(titop_campaign_run(c, 0, x, &rs, msg, sizeof msg), TITOP_OK);
  assert_true(rs < 0 && isnan(x[0]));
  assert_non_null(strstr(msg, "/nonexistent/ctl.so"));
  printf("failed run: %s: %s\n", titop_status_name(rs), msg);
  titop_campaign_free(c);
  close_rigid(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_draw_is_lft_sample), cmocka_unit_test(test_columns_and_run),
      cmocka_unit_test(test_linear_is_margins_sample), cmocka_unit_test(test_order_stat),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
