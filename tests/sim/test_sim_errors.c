/* test_sim_errors.c -- every precondition of titop/sim.h (STYLE C7: status and culprit in the
 * message), bad runs that keep their histories (issue 8, "What must be shown" 6), and
 * determinism (bit-identical reruns, "What must be shown" 5).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sim_specs.h"
#include "testutil.h"
#include "titop/titop.h"

static titop_spec *spec_of(const char *text) {
  titop_spec *s = NULL;
  if (titop_spec_read_string(text, strlen(text), "t.json", &s) < 0) fail_msg("%s", titop_errmsg());
  return s;
}

static void expect(titop_status st, titop_status want, const char *sub) {
  if (st != want) fail_msg("status %s, expected %s (%s)", titop_status_name(st), titop_status_name(want), titop_errmsg());
  if (sub && !strstr(titop_errmsg(), sub)) fail_msg("message '%s' lacks '%s'", titop_errmsg(), sub);
}

static void test_new_errors(void **state) {
  (void)state;
  titop_spec *spec = spec_of(SPEC_FLEX(0.01));
  titop_sim *sim = (titop_sim *)&sim;
  expect(titop_sim_new(spec, 0, NULL, NULL, NULL), TITOP_E_NULL, "out");
  expect(titop_sim_new(NULL, 0, NULL, NULL, &sim), TITOP_E_NULL, "spec");
  assert_null(sim);
  const char *bad[1] = {"nope"};
  double v[1] = {1.0};
  expect(titop_sim_new(spec, 1, bad, v, &sim), TITOP_E_UNKNOWN_NAME, "'nope'");
  expect(titop_sim_new(spec, 1, bad, NULL, &sim), TITOP_E_NULL, "values");
  const char *sp[1] = {"RW1_speed"};
  v[0] = NAN;
  expect(titop_sim_new(spec, 1, sp, v, &sim), TITOP_E_NONFINITE, "RW1_speed");
  v[0] = 1000.0; /* outside [-400, 400]: simulated, with a warning */
  expect(titop_sim_new(spec, 1, sp, v, &sim), TITOP_W_OUTOFRANGE, NULL);
  assert_non_null(sim);
  titop_sim_free(sim);
  titop_sim_free(NULL);
  titop_spec_free(spec);
  /* a proof-mass actuator, once refused (TITOP_E_MISUSE), is modelled now (tests/sim/test_sim_pma.c): it builds */
  const char *pma = "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 10, \"inertia\": [1, 1, 1],"
                    " \"ports\": {\"p\": [0, 0, 0]}}, {\"name\": \"pm\", \"type\": \"pma\", \"parent\": \"bus\", \"port\": \"p\","
                    " \"point\": [0, 0, 0.1], \"axis\": [0, 0, 1], \"mass\": 1, \"stiffness\": 100}]}";
  spec = spec_of(pma);
  expect(titop_sim_new(spec, 0, NULL, NULL, &sim), TITOP_OK, NULL);
  size_t ipm;
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_INPUT, "pm.f", &ipm), TITOP_OK);
  titop_sim_free(sim);
  titop_spec_free(spec);
}

static size_t IRW1; /* index of the input rw1.Tm */

static titop_status nan_ctl(void *user, double t, size_t ny, const double *y, size_t nu, double *u) {
  (void)user;
  (void)ny;
  (void)y;
  (void)nu;
  u[IRW1] = t > 0.25 ? NAN : 0.01; /* the first wheel's torque */
  return TITOP_OK;
}

static titop_status failing_ctl(void *user, double t, size_t ny, const double *y, size_t nu, double *u) {
  (void)user;
  (void)ny;
  (void)y;
  (void)nu;
  (void)u;
  return t > 0.15 ? TITOP_E_ARG : TITOP_OK;
}

static titop_status huge_ctl(void *user, double t, size_t ny, const double *y, size_t nu, double *u) {
  (void)user;
  (void)t;
  (void)ny;
  (void)y;
  (void)nu;
  u[IRW1] = 1e307;
  return TITOP_OK;
}

static void test_setting_and_run_errors(void **state) {
  (void)state;
  titop_spec *spec = spec_of(SPEC_FLEX(0.01));
  titop_sim *sim = NULL;
  assert_int_equal(titop_sim_new(spec, 0, NULL, NULL, &sim), TITOP_OK);
  size_t nx, nu, ny, i;
  assert_int_equal(titop_sim_dims(sim, &nx, &nu, &ny), TITOP_OK);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_INPUT, "rw1.Tm", &IRW1), TITOP_OK);
  assert_string_equal(titop_sim_get_name(sim, TITOP_CHAN_INPUT, IRW1), "rw1.Tm");
  assert_null(titop_sim_get_name(sim, TITOP_CHAN_INPUT, nu));
  expect(titop_sim_set_method(NULL, TITOP_SIM_RK4, 1e-3, 0, 0), TITOP_E_NULL, "sim");
  expect(titop_sim_set_method(sim, (titop_sim_method)7, 1e-3, 0, 0), TITOP_E_ARG, "method");
  expect(titop_sim_set_method(sim, TITOP_SIM_RK4, 0.0, 0, 0), TITOP_E_ARG, "step");
  expect(titop_sim_set_method(sim, TITOP_SIM_RK4, NAN, 0, 0), TITOP_E_NONFINITE, "step");
  expect(titop_sim_set_method(sim, TITOP_SIM_CVODE, 1e-3, 0.0, 1e-9), TITOP_E_ARG, "rtol");
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1e-3, 0, 0), TITOP_OK);
  expect(titop_sim_set_controller(sim, nan_ctl, NULL, 0.0), TITOP_E_ARG, "rate");
  expect(titop_sim_set_controller(sim, nan_ctl, NULL, 3.0), TITOP_E_ARG, "whole number");
  expect(titop_sim_set_record_interval(sim, 1.5e-3), TITOP_E_ARG, "dt");
  expect(titop_sim_set_input(sim, "rw9.Tm", 1.0), TITOP_E_UNKNOWN_NAME, "rw9.Tm");
  expect(titop_sim_set_input(sim, "rw1.Tm", INFINITY), TITOP_E_NONFINITE, "rw1.Tm");
  expect(titop_sim_find(sim, TITOP_CHAN_STATE, "bus.q9", &i), TITOP_E_UNKNOWN_NAME, "bus.q9");
  double x[64];
  expect(titop_sim_set_state(sim, nx + 1, x), TITOP_E_DIM, "n = ");
  titop_sim_get_state(sim, nx, x);
  x[3] = x[4] = x[5] = x[6] = 0.0;
  expect(titop_sim_set_state(sim, nx, x), TITOP_E_ARG, "quaternion");
  titop_sim_get_state(sim, nx, x);
  x[8] = NAN;
  expect(titop_sim_set_state(sim, nx, x), TITOP_E_NONFINITE, titop_sim_get_name(sim, TITOP_CHAN_STATE, 8));
  expect(titop_sim_run(sim, -1.0), TITOP_E_ARG, "duration");
  expect(titop_sim_run(sim, 1.5e-3 * 1.0001), TITOP_E_ARG, "whole number");
  const double *d;
  size_t nr, ns;
  expect(titop_sim_history(sim, (titop_sim_series)9, &d, &nr, &ns), TITOP_E_ARG, "series");
  /* a step changed after the controller and the record interval were set */
  assert_int_equal(titop_sim_set_controller(sim, nan_ctl, NULL, 10.0), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 3e-2, 0, 0), TITOP_OK);
  expect(titop_sim_run(sim, 0.06), TITOP_E_ARG, "controller period");
  assert_int_equal(titop_sim_set_controller(sim, NULL, NULL, 0.0), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1e-3, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 2e-3), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1.5e-3, 0, 0), TITOP_OK);
  expect(titop_sim_run(sim, 3e-3), TITOP_E_ARG, "record interval");
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1e-3, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 1e-3), TITOP_OK);
  /* a controller returning NaN: the run stops, naming the input and the time, histories kept */
  assert_int_equal(titop_sim_set_controller(sim, nan_ctl, NULL, 10.0), TITOP_OK);
  expect(titop_sim_run(sim, 1.0), TITOP_E_NONFINITE, "'rw1.Tm' at t = 0.3");
  assert_int_equal(titop_sim_history(sim, TITOP_SIM_TIME, &d, &nr, &ns), TITOP_OK);
  assert_int_equal(ns, 300); /* t = 0 .. 0.299, recorded before each step */
  assert_true(fabs(titop_sim_time(sim) - 0.3) < 1e-12);
  /* a controller reporting a failure: its status */
  titop_sim_get_state(sim, nx, x);
  assert_int_equal(titop_sim_set_state(sim, nx, x), TITOP_OK);
  assert_int_equal(titop_sim_set_controller(sim, failing_ctl, NULL, 10.0), TITOP_OK);
  expect(titop_sim_run(sim, 1.0), TITOP_E_ARG, "controller");
  /* a step that fails: the state overflows */
  titop_sim_free(sim);
  assert_int_equal(titop_sim_new(spec, 0, NULL, NULL, &sim), TITOP_OK);
  assert_int_equal(titop_sim_set_controller(sim, huge_ctl, NULL, 10.0), TITOP_OK);
  expect(titop_sim_run(sim, 1.0), TITOP_E_NONFINITE, "state '");
  assert_int_equal(titop_sim_history(sim, TITOP_SIM_STATES, &d, &nr, &ns), TITOP_OK);
  assert_true(ns >= 1);
  titop_sim_free(sim);
  /* the SPCM at a 0.01 s step: RK4 would be unstable for its 3.2e3 rad/s mode */
  titop_spec *spcm = NULL;
  if (titop_spec_read_file(TITOP_SOURCE_DIR "/data/spcm.json", &spcm) < 0) fail_msg("%s", titop_errmsg());
  assert_int_equal(titop_sim_new(spcm, 0, NULL, NULL, &sim), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 0.01, 0, 0), TITOP_OK); /* the spec's is 5e-4 s */
  expect(titop_sim_run(sim, 0.01), TITOP_E_ARG, "unstable");
  print_message("%s\n", titop_errmsg());
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 5e-4, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, 0.01), TITOP_OK);
  titop_sim_free(sim);
  titop_spec_free(spcm);
  /* a massless free root: no mass matrix */
  titop_spec_free(spec);
  spec = spec_of("{\"titop\": 1, \"bodies\": [{\"name\": \"hub\", \"type\": \"massless\"}]}");
  expect(titop_sim_new(spec, 0, NULL, NULL, &sim), TITOP_E_NOTSPD, "mass matrix");
  titop_spec_free(spec);
}

static size_t IWX; /* index of the output bus.wx */

static titop_status step_ctl(void *user, double t, size_t ny, const double *y, size_t nu, double *u) {
  (void)user;
  (void)nu;
  (void)ny;
  /* a rate-damping law with a step: uses the outputs, so histories depend on them */
  for (int k = 0; k < 3; k++) u[3 + k] = -50.0 * y[IWX + k] + (t > 0.5 ? 0.2 : 0.0);
  return TITOP_OK;
}

static void run_once(const titop_spec *spec, double **hist, size_t *len) {
  titop_sim *sim = NULL;
  const char *n[2] = {"RW1_speed", "sigma_SA"};
  double v[2] = {120.0, 0.4};
  assert_int_equal(titop_sim_new(spec, 2, n, v, &sim), TITOP_OK);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_OUTPUT, "bus.wx", &IWX), TITOP_OK);
  assert_int_equal(titop_sim_set_controller(sim, step_ctl, NULL, 20.0), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, 1.0), TITOP_OK);
  const double *hx, *hy, *hu;
  size_t nx, ny, nu, ns;
  titop_sim_history(sim, TITOP_SIM_STATES, &hx, &nx, &ns);
  titop_sim_history(sim, TITOP_SIM_OUTPUTS, &hy, &ny, &ns);
  titop_sim_history(sim, TITOP_SIM_INPUTS, &hu, &nu, &ns);
  *len = (nx + ny + nu) * ns;
  *hist = malloc(*len * sizeof **hist);
  memcpy(*hist, hx, nx * ns * sizeof *hx);
  memcpy(*hist + nx * ns, hy, ny * ns * sizeof *hy);
  memcpy(*hist + (nx + ny) * ns, hu, nu * ns * sizeof *hu);
  titop_sim_free(sim);
}

static void test_deterministic(void **state) {
  (void)state;
  titop_spec *spec = spec_of(SPEC_FLEX(0.01));
  double *a, *b;
  size_t la, lb;
  run_once(spec, &a, &la);
  run_once(spec, &b, &lb);
  assert_int_equal(la, lb);
  assert_int_equal(memcmp(a, b, la * sizeof *a), 0);
  print_message("two runs of 1 s with a 20 Hz controller: %zu recorded values, bit-identical\n", la);
  free(a);
  free(b);
  titop_spec_free(spec);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_new_errors),
      cmocka_unit_test(test_setting_and_run_errors),
      cmocka_unit_test(test_deterministic),
  };
  return cmocka_run_group_tests_name("sim.errors", tests, NULL, NULL);
}
