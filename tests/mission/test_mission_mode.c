/* test_mission_mode.c -- the mode manager (titop/mission.h) on data/scenario.json.
 * Oracles: hand-over times in closed form for piecewise-constant errors (the rule of
 * docs/mission.md section 4: a phase ends at max(start + min_duration, the first time every switch
 * requirement has held for `hold` s), or at start + max_duration), sampled at 10 Hz. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "testutil.h"
#include "titop/titop.h"
#include "titop/scenario.h"
#include "titop/mission.h"

#define TS 0.1
#define BIG 1e-3  /* rad: above every bound (APE1 is 8.7e-4) */
#define SMALL 1e-7 /* rad: below every bound (RPE3 is 4.8e-8 but fine has no switch) */

typedef double (*err_fn)(double t);

/* Run the manager over the whole timeline; the start times of the three phases. */
static void run(err_fn f, double start[3]) {
  titop_scenario *sc = NULL;
  if (titop_scenario_read_file(TITOP_SOURCE_DIR "/data/scenario.json", &sc) < 0) fail_msg("%s", titop_errmsg());
  titop_mode_manager *mm = NULL;
  assert_int_equal(titop_mode_manager_new(sc, TS, &mm), TITOP_OK);
  size_t phase = 0, nswitch = 0;
  for (long k = 0; k <= 27000; k++) {
    double t = (double)k * TS, e = f(t), att[3] = {e, -e, 0.5 * e}, los[2] = {e, e};
    int sw = 0;
    assert_int_equal(titop_mode_manager_step(mm, t, att, los, &phase, &sw), TITOP_OK);
    nswitch += (size_t)sw;
  }
  assert_int_equal(phase, 2);
  assert_int_equal(nswitch, 2);
  for (size_t i = 0; i < 3; i++) assert_int_equal(titop_mode_manager_phase_start(mm, i, &start[i]), TITOP_OK);
  titop_mode_manager_free(mm);
  titop_scenario_free(sc);
}

static double settles_at_700(double t) { return t < 700.0 - 1e-9 ? BIG : SMALL; }
static double never_settles(double t) { (void)t; return BIG; }
static double dips_then_settles(double t) {
  return (t >= 680.0 - 1e-9 && t < 700.0 - 1e-9) || t >= 800.0 - 1e-9 ? SMALL : BIG;
}

static void test_hold_and_minimum(void **state) {
  (void)state;
  double s[3];
  run(settles_at_700, s);
  print_message("phase starts: %.1f, %.1f, %.1f s\n", s[0], s[1], s[2]);
  /* slew: APE1 holds from 700 s, for its 30 s hold: 730 s (after the 653 s minimum) */
  assert_true(fabs(s[0]) < 1e-12 && fabs(s[1] - 730.0) < 1e-9);
  /* coarse: APE2 holds at once, RPE2 once its 10 s window is full (739.9 s), +60 s hold =
   * 799.9 s, before the 600 s minimum: 730 + 600 */
  assert_true(fabs(s[2] - 1330.0) < 1e-9);
}

static void test_time_outs(void **state) {
  (void)state;
  double s[3];
  run(never_settles, s);
  assert_true(fabs(s[1] - 1013.0) < 1e-9);        /* slew max_duration */
  assert_true(fabs(s[2] - (1013.0 + 960.0)) < 1e-9); /* coarse max_duration */
}

static void test_hold_restarts(void **state) {
  (void)state;
  double s[3];
  run(dips_then_settles, s);
  /* the 20 s dip (680-700 s) is shorter than the 30 s hold: the streak restarts at 800 s */
  assert_true(fabs(s[1] - 830.0) < 1e-9);
  assert_true(fabs(s[2] - (830.0 + 600.0)) < 1e-9);
}

static void test_errors(void **state) {
  (void)state;
  titop_scenario *sc = NULL;
  assert_int_equal(titop_scenario_read_file(TITOP_SOURCE_DIR "/data/scenario.json", &sc), TITOP_OK);
  titop_mode_manager *mm = NULL;
  assert_int_equal(titop_mode_manager_new(sc, 0.0, &mm), TITOP_E_RANGE);
  assert_int_equal(titop_mode_manager_new(sc, 25.0, &mm), TITOP_E_RANGE); /* RPE2: round(10 / 25) = 0 samples */
  assert_non_null(strstr(titop_errmsg(), "RPE2"));
  assert_int_equal(titop_mode_manager_new(sc, TS, &mm), TITOP_OK);
  size_t ph;
  double att[3] = {0, 0, 0}, los[2] = {0, 0};
  assert_int_equal(titop_mode_manager_step(mm, 0.0, NULL, los, &ph, NULL), TITOP_E_NULL); /* APE1 reads att */
  assert_int_equal(titop_mode_manager_step(mm, 0.0, att, los, &ph, NULL), TITOP_OK);
  assert_int_equal(titop_mode_manager_step(mm, 0.25, att, los, &ph, NULL), TITOP_E_ARG); /* not the next sample */
  att[1] = NAN;
  assert_int_equal(titop_mode_manager_step(mm, 0.1, att, los, &ph, NULL), TITOP_E_NONFINITE);
  assert_non_null(strstr(titop_errmsg(), "att[1]"));
  double t0;
  assert_int_equal(titop_mode_manager_phase_start(mm, 1, &t0), TITOP_OK);
  assert_true(isnan(t0));
  assert_int_equal(titop_mode_manager_phase_start(mm, 3, &t0), TITOP_E_ARG);
  titop_mode_manager_free(mm);
  titop_mode_manager_free(NULL);
  titop_scenario_free(sc);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hold_and_minimum),
      cmocka_unit_test(test_time_outs),
      cmocka_unit_test(test_hold_restarts),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
