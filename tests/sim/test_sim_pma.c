/* test_sim_pma.c -- the proof-mass actuator (docs/simulator.md sections 1 and 10.6).
 *
 * A rigid bus (M = 500 kg, centre of mass at its origin) and a PMA: proof mass m = 2 kg on a spring
 * k = 800 N/m and damper c = 4 N s/m along its axis, the actuator force f between mass and base.
 *  1. Along x through the bus's centre of mass, the two-body equations written by hand (oracle):
 *     m (X'' + x'') = f - k x - c x',  M X'' = -(f - k x - c x')  =>  x'' = kappa (f - k x - c x'),
 *     kappa = 1/m + 1/M, so the transfer function x/f = kappa / (s^2 + kappa c s + kappa k). The
 *     linearisation's rows of x and dx are its coefficients (A: 1, -kappa k, -kappa c; B: kappa),
 *     exact for a linear system up to the central differences' round-off: 1e-9 relative. The step
 *     response of f = 0.5 N, x(t) = (f/k) [1 - e^{-zeta w t} (cos w_d t + zeta w / w_d sin w_d t)]
 *     (w^2 = kappa k, 2 zeta w = kappa c), RK4 at 1 ms over 2 s (w dt = 0.02): 5e-8 of f/k, RK4's
 *     phase error over N = 2000 steps, N (w dt)^5 / 120 = 5e-8.
 *  2. Off the centre of mass on a skewed axis, the bus tumbling, f = 0.5 N held: the actuator force
 *     is internal, so the linear and angular momenta of the whole spacecraft are unchanged
 *     (RK4 1 ms, 2 s): 1e-12 relative (Basilisk's conservation tolerance is 1e-10).
 *  3. The state and command names are the LFT's (pma.x, pma.dx, pma.f).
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

#include "testutil.h"
#include "titop/titop.h"

static titop_sim *make(const char *point, const char *axis) {
  char text[2048];
  snprintf(text, sizeof text,
           "{\"titop\": 1, \"bodies\": [\n"
           " {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 500, \"inertia\": [300, 250, 200], \"ports\": {\"p\": [0, 0, 0]}},\n"
           " {\"name\": \"pma\", \"type\": \"pma\", \"parent\": \"bus\", \"port\": \"p\", \"point\": %s, \"axis\": %s,\n"
           "  \"mass\": 2, \"stiffness\": 800, \"damping\": 4}]}\n",
           point, axis);
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "pma.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 0, NULL, NULL, &sim) < 0) fail_msg("%s", titop_errmsg());
  titop_spec_free(spec);
  return sim;
}

static size_t idx(const titop_sim *s, titop_chan k, const char *name) {
  size_t i;
  if (titop_sim_find(s, k, name, &i) < 0) fail_msg("%s", titop_errmsg());
  return i;
}

static void test_transfer(void **state) {
  (void)state;
  const double m = 2.0, M = 500.0, k = 800.0, c = 4.0, kap = 1.0 / m + 1.0 / M, f = 0.5;
  titop_sim *sim = make("[0, 0, 0]", "[1, 0, 0]");
  size_t ix = idx(sim, TITOP_CHAN_STATE, "pma.x"), idx_ = idx(sim, TITOP_CHAN_STATE, "pma.dx");
  size_t iu = idx(sim, TITOP_CHAN_INPUT, "pma.f");
  titop_ss *g = NULL;
  assert_int_equal(titop_sim_linearize(sim, &g), TITOP_OK);
  titop_mat a, b;
  assert_int_equal(titop_ss_get_abcd(g, &a, &b, NULL, NULL), TITOP_OK);
  size_t zx = ix - 1, zdx = idx_ - 1; /* minimal coordinates: the quaternion's 4 become 3 angles */
  double e = fmax(fmax(fabs(TITOP_MAT(&a, zx, zdx) - 1.0), tu_rel(TITOP_MAT(&a, zdx, zx), -kap * k, 0.0)),
                  fmax(tu_rel(TITOP_MAT(&a, zdx, zdx), -kap * c, 0.0), tu_rel(TITOP_MAT(&b, zdx, iu), kap, 0.0)));
  titop_ss_free(g);
  /* the step response */
  assert_int_equal(titop_sim_set_input(sim, "pma.f", f), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1e-3, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 0.01), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, 2.0), TITOP_OK);
  const double *hx, *ht;
  size_t nr, ns, n1;
  titop_sim_history(sim, TITOP_SIM_STATES, &hx, &nr, &ns);
  titop_sim_history(sim, TITOP_SIM_TIME, &ht, &n1, &ns);
  double w = sqrt(kap * k), z = kap * c / (2.0 * w), wd = w * sqrt(1.0 - z * z), worst = 0.0;
  for (size_t j = 0; j < ns; j++) {
    double t = ht[j], want = f / k * (1.0 - exp(-z * w * t) * (cos(wd * t) + z * w / wd * sin(wd * t)));
    worst = fmax(worst, fabs(hx[ix + nr * j] - want) / (f / k));
  }
  print_message("PMA: linearisation = x/f = kappa/(s^2 + kappa c s + kappa k) to %.2e; step response %.2e of f/k "
                "(w = %.4f rad/s, zeta = %.4f)\n", e, worst, w, z);
  assert_true(e < 1e-9 && worst < 5e-8);
  titop_sim_free(sim);
}

static void test_momentum(void **state) {
  (void)state;
  titop_sim *sim = make("[0.3, -0.2, 0.5]", "[0.6, 0, 0.8]");
  size_t nx;
  titop_sim_dims(sim, &nx, NULL, NULL);
  double *x = calloc(nx, sizeof *x), i0[8], i1[8];
  titop_sim_get_state(sim, nx, x);
  size_t iw = idx(sim, TITOP_CHAN_STATE, "bus.wx"), iv = idx(sim, TITOP_CHAN_STATE, "bus.vx");
  x[iw] = 0.02;
  x[iw + 1] = -0.01;
  x[iw + 2] = 0.03;
  x[iv] = 0.1;
  assert_int_equal(titop_sim_set_state(sim, nx, x), TITOP_OK);
  assert_int_equal(titop_sim_set_input(sim, "pma.f", 0.5), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1e-3, 0, 0), TITOP_OK);
  titop_sim_invariants(sim, 0.0, x, i0);
  assert_int_equal(titop_sim_run(sim, 2.0), TITOP_OK);
  titop_sim_get_state(sim, nx, x);
  titop_sim_invariants(sim, 2.0, x, i1);
  double h0 = sqrt(i0[2] * i0[2] + i0[3] * i0[3] + i0[4] * i0[4]), p0 = sqrt(i0[5] * i0[5] + i0[6] * i0[6] + i0[7] * i0[7]);
  double dh = sqrt(pow(i1[2] - i0[2], 2) + pow(i1[3] - i0[3], 2) + pow(i1[4] - i0[4], 2)) / h0;
  double dp = sqrt(pow(i1[5] - i0[5], 2) + pow(i1[6] - i0[6], 2) + pow(i1[7] - i0[7], 2)) / p0;
  size_t ix = idx(sim, TITOP_CHAN_STATE, "pma.x");
  print_message("PMA off-centre on a tumbling bus, f = 0.5 N held: H %.2e, P %.2e relative (stroke %.3e m)\n", dh, dp,
                x[ix]);
  assert_true(dh < 1e-12 && dp < 1e-12 && fabs(x[ix]) > 1e-4); /* it did move */
  free(x);
  titop_sim_free(sim);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_transfer),
      cmocka_unit_test(test_momentum),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
