/* test_sim_sadm.c -- the solar-array drive as a stepper (issue 8 Dynamics; docs/simulator.md 10.5,
 * eq. [sim-sadm]).
 *
 * A rigid bus (J_z = 200 kg m^2, centre of mass at its origin) and a rigid array on a torque joint
 * about z at the origin, its centre of mass on the axis (J_a = 10 kg m^2 about it), gear stiffness
 * k = 2000 N m/rad and damping c = 200 N m s/rad; the stepper: step_angle 1e-3 rad (N = 2 pi / 1e-3
 * steps per revolution), M = 8 microsteps, ripple amplitude A = 0.05 N m at the harmonics 1, 2, 3
 * of the microstep frequency. Coaxial bodies: the relative acceleration of a joint torque tau is
 * (oracle, Euler's equations of the two bodies by hand, as test_sim_wheel.c)
 *     theta'' = tau (1/J_a + 1/J_z) = kappa tau.
 *  1. Ripple: at rate 1e-3 rad/s, on the commanded trajectory (theta = theta_c(t), theta' = r: the
 *     spring and damper are slack), 1000 instants over 1 s (8 periods of the microstep frequency
 *     f_1 = r N M / (2 pi) = 8 Hz): the discrete Fourier coefficients of theta'' / kappa at
 *     k f_1 are A sin's (-i A / 2) for k = 1, 2, 3, and 0 at 4 f_1, 5 f_1 and at half orders:
 *     1e-12 of A (round-off of 1000 terms). Effect off: theta'' = -kappa (k theta + c theta') exactly.
 *  2. Profile: rate 1e-3 rad/s, then 3e-3 from t = 4 s; RK4 at 1 ms over 8 s from the
 *     configuration angle at rest. The tracking error e = theta - theta_c obeys
 *     e'' + kappa c e' + kappa k e = kappa ripple: the ramp is followed without a steady error
 *     (the damper acts on the rate error), the transients decay as exp(-zeta w_n t) (w_n = 14.5
 *     rad/s, zeta = 0.72), so the mean rates over [2, 4] s and [6, 8] s (whole ripple periods)
 *     equal the commanded ones: 1e-9 relative (the ripple's forced response, kappa A / (2 pi f)^2 =
 *     2e-6 rad, is periodic over the window); |e| after 2 s stays below the sum of the forced
 *     amplitudes kappa A / |w_n^2 - (2 pi k f_1)^2 + i kappa c 2 pi k f_1| (1 % for RK4 and the
 *     transients); the angular momentum is unchanged (the drive's torque is internal): 1e-12
 *     relative to J_a r.
 *  3. Spec errors name the culprit: profile times not increasing, microsteps 0.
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

#define PI 3.14159265358979323846
#define JA 10.0
#define JZ 200.0
#define KG 2000.0
#define CG 200.0
#define AMP 0.05
#define DELTA (1e-3 / 8.0)

static char *sadm_spec(const char *extra) {
  static char buf[4096];
  snprintf(buf, sizeof buf,
           "{\"titop\": 1, \"bodies\": [\n"
           " {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 500, \"inertia\": [300, 250, 200], \"ports\": {\"sa\": [0, 0, 0]}},\n"
           " {\"name\": \"sa\", \"type\": \"rigid\", \"parent\": \"bus\", \"port\": \"sa\", \"mass\": 50, \"inertia\": [20, 20, 10],\n"
           "  \"joint\": {\"axis\": [0, 0, 1], \"mode\": \"torque\", \"stiffness\": 2000, \"damping\": 200, \"rate\": 1e-3,\n"
           "   \"step_angle\": 1e-3, \"microsteps\": 8, \"disturbance_amplitude\": 0.05, \"harmonics\": [1, 2, 3]%s}}]}\n",
           extra);
  return buf;
}

static titop_sim *make(const char *extra) {
  const char *text = sadm_spec(extra);
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "sadm.json", &spec) < 0) fail_msg("%s", titop_errmsg());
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

static void test_ripple(void **state) {
  (void)state;
  const double kap = 1.0 / JA + 1.0 / JZ, r = 1e-3;
  enum { N = 1000 };
  titop_sim *sim = make("");
  size_t nx, nu;
  titop_sim_dims(sim, &nx, &nu, NULL);
  double *x = calloc(nx, sizeof *x), *dx = calloc(nx, sizeof *dx), *u = calloc(nu ? nu : 1, sizeof *u), *tq = calloc(N, sizeof *tq);
  size_t iq = idx(sim, TITOP_CHAN_STATE, "sa.joint.q"), idq = idx(sim, TITOP_CHAN_STATE, "sa.joint.dq");
  for (int j = 0; j < N; j++) {
    double t = (double)j / N;
    titop_sim_get_state(sim, nx, x);
    x[iq] = r * t;
    x[idq] = r;
    if (titop_sim_deriv(sim, t, x, u, dx) < 0) fail_msg("%s", titop_errmsg());
    tq[j] = dx[idq] / kap;
  }
  const double f1 = r * (2.0 * PI / 1e-3) * 8.0 / (2.0 * PI); /* r N M / (2 pi) */
  static const double probe[7] = {1, 2, 3, 4, 5, 0.5, 2.5};
  double worst = 0.0;
  for (int q = 0; q < 7; q++) {
    double cr = 0.0, ci = 0.0, w = 2.0 * PI * probe[q] * f1;
    for (int j = 0; j < N; j++) {
      cr += tq[j] * cos(w * j / N) / N;
      ci -= tq[j] * sin(w * j / N) / N;
    }
    double want_i = probe[q] <= 3.0 && probe[q] == floor(probe[q]) ? -0.5 * AMP : 0.0;
    worst = fmax(worst, hypot(cr, ci - want_i) / AMP);
  }
  /* off: the joint's spring and damper about the configuration angle only */
  assert_int_equal(titop_sim_set_effects(sim, 0), TITOP_OK);
  x[iq] = 2e-3;
  x[idq] = r;
  if (titop_sim_deriv(sim, 0.3, x, u, dx) < 0) fail_msg("%s", titop_errmsg());
  double off = tu_rel(dx[idq], -kap * (KG * 2e-3 + CG * r), 0.0);
  print_message("SADM ripple at f1 = %.6g Hz (r N M / 2 pi): DFT at k f1 = A sin for k = 1..3, 0 elsewhere: %.2e of A; "
                "off: %.2e\n", f1, worst, off);
  assert_true(worst < 1e-12 && off < 1e-14);
  free(x);
  free(dx);
  free(u);
  free(tq);
  titop_sim_free(sim);
}

static void test_profile(void **state) {
  (void)state;
  titop_sim *sim = make(", \"profile\": [[4, 3e-3]]");
  size_t nx;
  titop_sim_dims(sim, &nx, NULL, NULL);
  double *x = calloc(nx, sizeof *x), i0[8], i1[8];
  titop_sim_get_state(sim, nx, x);
  titop_sim_invariants(sim, 0.0, x, i0);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1e-3, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 0.01), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, 8.0), TITOP_OK);
  const double *hx, *ht;
  size_t nr, ns, n1, iq = idx(sim, TITOP_CHAN_STATE, "sa.joint.q");
  titop_sim_history(sim, TITOP_SIM_STATES, &hx, &nr, &ns);
  titop_sim_history(sim, TITOP_SIM_TIME, &ht, &n1, &ns);
  assert_int_equal(ns, 801);
  double r1 = (hx[iq + nr * 400] - hx[iq + nr * 200]) / 2.0, r2 = (hx[iq + nr * 800] - hx[iq + nr * 600]) / 2.0, emax = 0.0;
  for (size_t k = 200; k < ns; k++) {
    double t = ht[k], thc = t < 4.0 ? 1e-3 * t : 4e-3 + 3e-3 * (t - 4.0);
    if (t >= 4.0 && t < 6.0) continue; /* the transient after the rate step */
    emax = fmax(emax, fabs(hx[iq + nr * k] - thc));
  }
  titop_sim_get_state(sim, nx, x);
  titop_sim_invariants(sim, 8.0, x, i1);
  double dh = sqrt(pow(i1[2] - i0[2], 2) + pow(i1[3] - i0[3], 2) + pow(i1[4] - i0[4], 2)) / (JA * 3e-3);
  /* the bound of |e|: the sum of the ripple's forced amplitudes kappa A / |w_n^2 - w^2 + i kappa c w| at the
   * slower microstep frequency (8 Hz, k = 1..3; at 24 Hz they are smaller), the transients gone (e^-21) */
  double kap = 1.0 / JA + 1.0 / JZ, bound = 0.0;
  for (int k = 1; k <= 3; k++) {
    double w = 2.0 * PI * 8.0 * k;
    bound += kap * AMP / hypot(kap * KG - w * w, kap * CG * w);
  }
  double e1 = tu_rel(r1, 1e-3, 0.0), e2 = tu_rel(r2, 3e-3, 0.0);
  print_message("SADM profile 1e-3 then 3e-3 rad/s: mean rates %.9e, %.9e (%.2e, %.2e relative); tracking error %.3e rad "
                "after the transients (forced-response bound %.3e); H %.2e\n", r1, r2, e1, e2, emax, bound, dh);
  assert_true(e1 < 1e-9 && e2 < 1e-9 && emax < 1.01 * bound && dh < 1e-12);
  free(x);
  titop_sim_free(sim);
}

static void test_spec_errors(void **state) {
  (void)state;
  static const char *const extra[] = {", \"profile\": [[4, 3e-3], [2, 1e-3]]"};
  static const char *const culprit[] = {"bodies[1].joint.profile[1]"};
  for (int i = 0; i < 1; i++) {
    const char *text = sadm_spec(extra[i]);
    titop_spec *spec = NULL;
    if (titop_spec_read_string(text, strlen(text), "sadm.json", &spec) < 0) fail_msg("%s", titop_errmsg());
    titop_sim *sim = NULL;
    assert_int_equal(titop_sim_new(spec, 0, NULL, NULL, &sim), TITOP_E_SPEC);
    assert_null(sim);
    print_message("%s\n", titop_errmsg());
    assert_non_null(strstr(titop_errmsg(), culprit[i]));
    titop_spec_free(spec);
  }
  /* microsteps 0 */
  char text[4096];
  snprintf(text, sizeof text, "%s", sadm_spec(""));
  char *m = strstr(text, "\"microsteps\": 8");
  m[14] = '0';
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "sadm.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *sim = NULL;
  assert_int_equal(titop_sim_new(spec, 0, NULL, NULL, &sim), TITOP_E_SPEC);
  print_message("%s\n", titop_errmsg());
  assert_non_null(strstr(titop_errmsg(), "bodies[1].joint: microsteps"));
  titop_spec_free(spec);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ripple),
      cmocka_unit_test(test_profile),
      cmocka_unit_test(test_spec_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
