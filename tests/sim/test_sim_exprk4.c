/* test_sim_exprk4.c -- the exponential integrator TITOP_SIM_EXPRK4 (ETDRK4, docs/simulator.md (S7b)).
 *
 * 1. A stiff linear case, closed form: a 100 kg rigid bus (99 kg and the tank's 1 kg fixed liquid,
 *    both at the origin) and one 1 kg slosh mass on a spring along x at the origin, its fixed-base
 *    frequency 2000 rad/s. The spring force passes through the centre of mass, so the motion is a
 *    translation and exactly linear: the relative coordinate obeys x'' = -w^2 (1 + m/M) x, so from
 *    x(0) = a at rest, x(t) = a cos(W t), W = w sqrt(1 + m/M), and the centre of mass stays put:
 *    bus.x = m (a - x) / (M + m) (oracle: the two-body problem by hand). With a step of 0.01 s,
 *    W h = 20.1, seven times RK4's stability limit (RK4 refuses the step), ETDRK4 integrates the
 *    linear part exactly; what is left is the round-off of the phi-functions (a few squarings of the
 *    balanced matrix) and of L's central differences, over 320 periods: 1e-10 of a (measured 3.1e-12).
 * 2. The nonlinear SPEC_FLEX spacecraft (spinning wheels, an isolator, a flexible array on a sprung
 *    joint, every dof moving, constant commands) over 2 s: the states against classical RK4 at a
 *    40 times smaller step (a different algorithm, its own error 1e-11 of the peaks), relative to each
 *    state's peak. ETDRK4 at 5e-3 s, 20 times RK4's step, agrees to 1e-6 (measured 3.8e-8, largest on
 *    the isolator: the remainder's stage error).
 * 3. Determinism: two runs from the same state are bit-identical.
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

#define SPEC_STIFF                                                                                              \
  "{\"titop\": 1, \"name\": \"stiff\", \"bodies\": [\n"                                                        \
  "  {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 99, \"inertia\": [10, 10, 10], \"ports\": {\"tank\": [0, 0, 0]}},\n" \
  "  {\"name\": \"tank\", \"type\": \"tank\", \"parent\": \"bus\", \"port\": \"tank\", \"fixed_mass\": 1,\n"       \
  "   \"fixed_point\": [0, 0, 0], \"modes\": [{\"point\": [0, 0, 0], \"direction\": [1, 0, 0], \"mass\": 1,\n"     \
  "   \"omega\": 2000, \"xi\": 0}]}]}\n"

static titop_spec *spec_of(const char *text) {
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "exprk4.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  return spec;
}

static size_t idx(const titop_sim *s, const char *name) {
  size_t i;
  if (titop_sim_find(s, TITOP_CHAN_STATE, name, &i) < 0) fail_msg("%s", titop_errmsg());
  return i;
}

static void test_stiff_linear_exact(void **state) {
  (void)state;
  const double M = 100.0, m = 1.0, w = 2000.0, a = 1e-3, W = w * sqrt(1.0 + m / M), h = 0.01;
  titop_spec *spec = spec_of(SPEC_STIFF);
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 0, NULL, NULL, &sim) < 0) fail_msg("%s", titop_errmsg());
  size_t nx, ns, one, ix = idx(sim, "tank.x1"), ib = idx(sim, "bus.x");
  titop_sim_dims(sim, &nx, NULL, NULL);
  double *x0 = calloc(nx, sizeof *x0);
  titop_sim_get_state(sim, nx, x0);
  x0[ix] = a;
  /* RK4 at this step is unstable and refused */
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, h, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_state(sim, nx, x0), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, 1.0), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "unstable"));
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_EXPRK4, h, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_state(sim, nx, x0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, h), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, 1.0), TITOP_OK);
  const double *ht, *hx;
  titop_sim_history(sim, TITOP_SIM_TIME, &ht, &one, &ns);
  titop_sim_history(sim, TITOP_SIM_STATES, &hx, &nx, &ns);
  assert_int_equal(ns, 101);
  double e = 0.0;
  for (size_t k = 0; k < ns; k++) {
    double xr = a * cos(W * ht[k]);
    e = fmax(e, fabs(hx[ix + nx * k] - xr) / a);
    e = fmax(e, fabs(hx[ib + nx * k] - m * (a - xr) / (M + m)) / a);
  }
  print_message("EXPRK4, W h = %.1f: slosh and bus displacement %.2e of the amplitude\n", W * h, e);
  assert_true(e < 1e-10);
  free(x0);
  titop_sim_free(sim);
  titop_spec_free(spec);
}

/* SPEC_FLEX in a general motion under constant commands, recorded every 0.01 s for 2 s. */
static titop_sim *flex_run(const titop_spec *spec, titop_sim_method method, double h) {
  static const char *const pn[3] = {"sigma_SA", "RW1_speed", "RW2_speed"};
  static const double pv[3] = {0.3, 40.0, -30.0};
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 3, pn, pv, &sim) < 0) fail_msg("%s", titop_errmsg());
  size_t nx;
  titop_sim_dims(sim, &nx, NULL, NULL);
  double *x = calloc(nx, sizeof *x);
  titop_sim_get_state(sim, nx, x);
  x[idx(sim, "bus.wx")] = 0.02;
  x[idx(sim, "bus.wy")] = -0.01;
  x[idx(sim, "bus.wz")] = 0.03;
  for (size_t i = 13; i < nx; i++) x[i] += 0.01 * (double)((int)(i % 5) - 2); /* every dof moving */
  assert_int_equal(titop_sim_set_method(sim, method, h, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_state(sim, nx, x), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 0.01), TITOP_OK);
  assert_int_equal(titop_sim_set_input(sim, "rw1.Tm", 0.02), TITOP_OK);
  assert_int_equal(titop_sim_set_input(sim, "bus.P.Mx", 0.5), TITOP_OK);
  if (titop_sim_run(sim, 2.0) < 0) fail_msg("%s", titop_errmsg());
  free(x);
  return sim;
}

static void test_flex_against_rk4(void **state) {
  (void)state;
  titop_spec *spec = spec_of(SPEC_FLEX(0.01));
  titop_sim *ref = flex_run(spec, TITOP_SIM_RK4, 2.5e-4), *ex = flex_run(spec, TITOP_SIM_EXPRK4, 5e-3);
  const double *hr, *he;
  size_t nx, ns, ns2;
  titop_sim_history(ref, TITOP_SIM_STATES, &hr, &nx, &ns);
  titop_sim_history(ex, TITOP_SIM_STATES, &he, &nx, &ns2);
  assert_int_equal(ns, ns2);
  double e = 0.0;
  for (size_t i = 0; i < nx; i++) {
    double p = 0.0, d = 0.0;
    for (size_t k = 0; k < ns; k++) {
      p = fmax(p, fabs(hr[i + nx * k]));
      d = fmax(d, fabs(he[i + nx * k] - hr[i + nx * k]));
    }
    if (p > 0.0) e = fmax(e, d / p);
  }
  print_message("EXPRK4 at 5e-3 s against RK4 at 2.5e-4 s: %.2e of the states' peaks\n", e);
  assert_true(e < 1e-6);
  /* determinism: the same run again, bit for bit */
  titop_sim *again = flex_run(spec, TITOP_SIM_EXPRK4, 5e-3);
  const double *ha;
  titop_sim_history(again, TITOP_SIM_STATES, &ha, &nx, &ns2);
  assert_int_equal(memcmp(ha, he, nx * ns * sizeof *ha), 0);
  titop_sim_free(again);
  titop_sim_free(ref);
  titop_sim_free(ex);
  titop_spec_free(spec);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_stiff_linear_exact),
      cmocka_unit_test(test_flex_against_rk4),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
