/* test_sim_thruster.c -- thrusters by pulse-width modulation with a minimum impulse bit
 * (issue 8, "What must be shown" 2; docs/simulator.md 10.2, eq. [sim-thr-pwm]).
 *
 * A rigid bus (100 kg, its centre of mass at the origin) and one thruster at the origin along x
 * (thrust_max F = 0.9 N, min_on_time 0.02 s, min_impulse_bit 0.018 N s, the SPCM's RCS). A 10 Hz
 * controller asks for the mean thrusts u_k of the train below; the PWM period is the controller's
 * (0.1 s), T_on = clip(u/F, 0, 1) 0.1 s:
 *   u = 0.45 (T_on 0.05), 0.09 (0.01 < t_min: suppressed), 0.9 (0.1, fully on), 0.2 (0.0222..,
 *   an edge inside an RK4 step), 0.18 (0.02 = t_min, F T_on = MIB: kept), 0.1 (0.0111: suppressed),
 *   -0.5 (0), 0.6 (0.0666..), then 0.
 * The force passes through the centre of mass, so the bus translates without turning and its
 * inertial linear momentum is the delivered impulse. Oracles (closed forms written here):
 *  1. ideal edges: P(t) = F sum_k clip(t - t_k, 0, T_on,k) at every sample (1 ms); RK4 at 1 ms with
 *     the step ended at every valve closing (event) integrates the piecewise-constant force
 *     exactly: 1e-12 relative (round-off). Sub-MIB pulses deliver nothing.
 *  2. the same with the on-time quantum 4 ms (T_on rounded to whole quanta before the MIB test:
 *     0.0222 -> 0.024, 0.0111 -> 0.012 suppressed): 1e-12.
 *  3. first-order rise and fall, tau = 5 ms: for the linear lag kappa' = (valve - kappa)/tau the
 *     total integral of kappa equals that of the valve, so once the tail has decayed the
 *     impulse is F sum T_on whatever the overlap (0.5 s of tail, e^-100 left); at every sample,
 *     P(t) = F int kappa from the exponentials kappa = 1 - (1 - k_a) e^(-s/tau), k_b e^(-s/tau)
 *     integrated by hand: RK4 at 0.5 ms (h/tau = 0.1): 1e-9 relative (its local error (h/tau)^5/720).
 *     CVODE (rtol 1e-12), stopped and restarted at every edge: 1e-10.
 *  4. with TITOP_SIM_EFFECT_THRUSTER_PWM off the command is the force (the LFT's input): P = sum u_k 0.1;
 *     the linearisation takes a modulated thruster's mean thrust u (its B column is the force's).
 *  5. Command-to-valve delay d [sim-thr-err] (a pure delay): every pulse of the train starts at
 *     t_k + d, so P(t) is the undelayed closed form at t - d (0 before d): the modulated train with
 *     ideal edges (d = 30 steps of 1 ms; RK4 and CVODE), with the lag (d = 60 steps of 0.5 ms), and
 *     the unmodulated thruster (the force command itself, delayed): the tolerances of 1-4. A delay
 *     that is not a whole number of steps is refused at the run, a negative one by the spec.
 *  6. Misalignment: a thruster at r = (0.5, 0.2, -0.1) along x turned by the rotation vector
 *     a = (0.01, -0.02, 0.03) rad, bus at rest: m v' = F d', J w' = r x F d' with d' = exp([a]x) d, the
 *     matrix exponential summed as its Taylor series here (not Rodrigues' formula of the library):
 *     1e-14; with TITOP_SIM_EFFECT_THRUSTER_ERRORS off, d itself.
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

#define F 0.9
#define NTRAIN 8
static const double TRAIN[NTRAIN] = {0.45, 0.09, 0.9, 0.2, 0.18, 0.1, -0.5, 0.6};
static const char *const SPEC =
    "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 100, \"inertia\": [10, 12, 14]}],\n"
    " \"thrusters\": [{\"name\": \"THR\", \"body\": \"bus\", \"position\": [0, 0, 0], \"direction\": [1, 0, 0],\n"
    "   \"thrust_max\": 0.9, \"min_on_time\": 0.02, \"min_impulse_bit\": 0.018}]}\n";

static size_t ithr; /* the thruster's command (after the root wrench) */

static titop_status train(void *user, double t, size_t ny, const double *y, size_t nu, double *u) {
  (void)user;
  (void)ny;
  (void)y;
  assert_true(ithr < nu);
  long k = lround(t / 0.1);
  u[ithr] = k < NTRAIN ? TRAIN[k] : 0.0;
  return TITOP_OK;
}

/* The on-times the oracle expects: clip, round to quanta, suppress below t_min or the MIB. */
static double on_time(double u, double q) {
  double ton = fmax(0.0, fmin(1.0, u / F)) * 0.1;
  if (q > 0.0) ton = fmin(0.1, q * floor(ton / q + 0.5));
  if (ton < 0.02 * (1 - 1e-9) || F * ton < 0.018 * (1 - 1e-9)) ton = 0.0;
  return ton;
}

/* int_0^t kappa for the train (valve open [t_k, t_k + T_on,k)), first-order lag tau (0: ideal). */
static double kappa_integral(double t, double q, double tau) {
  double acc = 0.0, kap = 0.0, s = 0.0; /* integral so far, kappa at s */
  for (int k = 0; k <= NTRAIN && s < t; k++) {
    double ton = k < NTRAIN ? on_time(TRAIN[k], q) : 0.0, per = k < NTRAIN ? 0.1 : INFINITY;
    double d1 = fmin(ton, t - s); /* open phase */
    if (d1 > 0.0) {
      if (tau > 0.0) {
        acc += d1 - (1.0 - kap) * tau * (1.0 - exp(-d1 / tau));
        kap = 1.0 - (1.0 - kap) * exp(-d1 / tau);
      } else {
        acc += d1;
        kap = 0.0;
      }
    }
    double d2 = fmin(per - ton, t - s - d1); /* closed phase */
    if (d2 > 0.0 && tau > 0.0) {
      acc += kap * tau * (1.0 - exp(-d2 / tau));
      kap *= exp(-d2 / tau);
    }
    s += ton + (per - ton);
  }
  return acc;
}

/* The train on the thruster of text (pwm: it has thrust_max), delayed by delay when the errors are on. */
static void run_train_x(titop_sim_method method, double step, double q, double tau, double extra, double tol,
                        const char *label, unsigned mask, const char *text, int pwm, double delay) {
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "thr.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 0, NULL, NULL, &sim) < 0) fail_msg("%s", titop_errmsg());
  assert_int_equal(titop_sim_set_effects(sim, mask), TITOP_OK);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_INPUT, "THR", &ithr), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, method, step, 1e-12, 1e-14), TITOP_OK);
  assert_int_equal(titop_sim_set_controller(sim, train, NULL, 10.0), TITOP_OK);
  assert_int_equal(titop_sim_set_pwm(sim, 0.0, q, tau), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 1e-3), TITOP_OK);
  double T = 0.1 * NTRAIN + extra;
  assert_int_equal(titop_sim_run(sim, T), TITOP_OK);
  const double *hx, *ht;
  size_t nx, ns, n1;
  titop_sim_history(sim, TITOP_SIM_STATES, &hx, &nx, &ns);
  titop_sim_history(sim, TITOP_SIM_TIME, &ht, &n1, &ns);
  size_t iv;
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_STATE, "bus.vx", &iv), TITOP_OK);
  double worst = 0.0, total = 0.0, ptot = 0.0, d = (mask & TITOP_SIM_EFFECT_THRUSTER_ERRORS) ? delay : 0.0;
  int mod = pwm && (mask & TITOP_SIM_EFFECT_THRUSTER_PWM);
  for (int k = 0; k < NTRAIN; k++) total += mod ? F * on_time(TRAIN[k], q) : TRAIN[k] * 0.1;
  for (size_t j = 0; j < ns; j++) {
    double ts = ht[j] - d, want = mod ? F * kappa_integral(ts, q, tau) : 0.0;
    if (!mod)
      for (int k = 0; k < NTRAIN; k++) want += TRAIN[k] * fmax(0.0, fmin(0.1, ts - 0.1 * k));
    worst = fmax(worst, fabs(100.0 * hx[iv + nx * j] - want) / total);
  }
  ptot = 100.0 * hx[iv + nx * (ns - 1)];
  print_message("%s: P(t) %.2e of the impulse; total %.12f N s (closed form %.12f, %.2e)\n", label, worst, ptot, total,
                fabs(ptot - total) / total);
  assert_true(worst < tol);
  assert_true(fabs(ptot - total) / total < tol); /* after the tail (the lag: RK4 error on the exponentials) */
  titop_sim_free(sim);
  titop_spec_free(spec);
}

static void run_train_m(titop_sim_method method, double step, double q, double tau, double extra, double tol,
                        const char *label, unsigned mask) {
  run_train_x(method, step, q, tau, extra, tol, label, mask, SPEC, 1, 0.0);
}

static void run_train(double step, double q, double tau, double extra, double tol, const char *label, unsigned mask) {
  run_train_m(TITOP_SIM_RK4, step, q, tau, extra, tol, label, mask);
}

static void test_ideal_edges(void **state) {
  (void)state;
  assert_true(on_time(0.09, 0) == 0.0 && on_time(0.1, 0) == 0.0 && on_time(0.18, 0) > 0.0); /* the train's premise */
  run_train(1e-3, 0.0, 0.0, 0.2, 1e-12, "ideal edges, dt 1 ms", TITOP_SIM_EFFECT_ALL);
  /* CVODE stopped and restarted at every edge (the thrust is constant between them) */
  run_train_m(TITOP_SIM_CVODE, 1e-3, 0.0, 0.0, 0.2, 1e-10, "ideal edges, CVODE rtol 1e-12", TITOP_SIM_EFFECT_ALL);
}

static void test_quantised(void **state) {
  (void)state;
  assert_true(fabs(on_time(0.2, 4e-3) - 0.024) < 1e-15 && on_time(0.1, 4e-3) == 0.0);
  run_train(1e-3, 4e-3, 0.0, 0.2, 1e-12, "on-time quantum 4 ms", TITOP_SIM_EFFECT_ALL);
}

static void test_lag(void **state) {
  (void)state;
  run_train(5e-4, 0.0, 5e-3, 0.5, 1e-9, "first-order lag tau 5 ms, dt 0.5 ms", TITOP_SIM_EFFECT_ALL);
}

static void test_pwm_off(void **state) {
  (void)state;
  run_train(1e-3, 0.0, 0.0, 0.2, 1e-12, "PWM off (force command)", 0);
}

static const char *const SPEC_DELAY =
    "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 100, \"inertia\": [10, 12, 14]}],\n"
    " \"thrusters\": [{\"name\": \"THR\", \"body\": \"bus\", \"position\": [0, 0, 0], \"direction\": [1, 0, 0],\n"
    "   \"thrust_max\": 0.9, \"min_on_time\": 0.02, \"min_impulse_bit\": 0.018, \"delay\": 0.03}]}\n";
static const char *const SPEC_DELAY_FORCE =
    "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 100, \"inertia\": [10, 12, 14]}],\n"
    " \"thrusters\": [{\"name\": \"THR\", \"body\": \"bus\", \"position\": [0, 0, 0], \"direction\": [1, 0, 0],\n"
    "   \"delay\": 0.03}]}\n";

static void test_delay(void **state) {
  (void)state;
  const unsigned all = TITOP_SIM_EFFECT_ALL;
  run_train_x(TITOP_SIM_RK4, 1e-3, 0.0, 0.0, 0.25, 1e-12, "delay 30 ms, ideal edges", all, SPEC_DELAY, 1, 0.03);
  run_train_x(TITOP_SIM_CVODE, 1e-3, 0.0, 0.0, 0.25, 1e-10, "delay 30 ms, CVODE", all, SPEC_DELAY, 1, 0.03);
  run_train_x(TITOP_SIM_RK4, 5e-4, 0.0, 5e-3, 0.55, 1e-9, "delay 30 ms, lag 5 ms, dt 0.5 ms", all, SPEC_DELAY, 1, 0.03);
  run_train_x(TITOP_SIM_RK4, 1e-3, 0.0, 0.0, 0.25, 1e-12, "delay 30 ms, force command", all, SPEC_DELAY_FORCE, 0, 0.03);
  run_train_x(TITOP_SIM_RK4, 1e-3, 0.0, 0.0, 0.25, 1e-12, "delay off (errors bit clear)",
              all & ~TITOP_SIM_EFFECT_THRUSTER_ERRORS, SPEC_DELAY, 1, 0.03);
  /* not a whole number of steps */
  titop_spec *spec = NULL;
  if (titop_spec_read_string(SPEC_DELAY, strlen(SPEC_DELAY), "thr.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 0, NULL, NULL, &sim) < 0) fail_msg("%s", titop_errmsg());
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 7e-3, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, 0.07), TITOP_E_ARG);
  print_message("%s\n", titop_errmsg());
  assert_non_null(strstr(titop_errmsg(), "thruster 'THR': delay"));
  titop_sim_free(sim);
  titop_spec_free(spec);
}

/* exp([a]x) by its Taylor series (30 terms: |a| = 0.04, the remainder below 1e-60). */
static void expm_skew(const double a[3], double r[9]) {
  double k[9] = {0, a[2], -a[1], -a[2], 0, a[0], a[1], -a[0], 0}, term[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, nt[9];
  memcpy(r, term, sizeof term);
  for (int n = 1; n < 30; n++) {
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) nt[i + 3 * j] = (term[i] * k[3 * j] + term[i + 3] * k[1 + 3 * j] + term[i + 6] * k[2 + 3 * j]) / n;
    memcpy(term, nt, sizeof nt);
    for (int i = 0; i < 9; i++) r[i] += term[i];
  }
}

static void test_misalignment(void **state) {
  (void)state;
  static const char *const text =
      "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 100, \"inertia\": [10, 12, 14]}],\n"
      " \"thrusters\": [{\"name\": \"TM\", \"body\": \"bus\", \"position\": [0.5, 0.2, -0.1], \"direction\": [1, 0, 0],\n"
      "   \"misalignment\": [0.01, -0.02, 0.03]}]}\n";
  const double a[3] = {0.01, -0.02, 0.03}, r[3] = {0.5, 0.2, -0.1}, J[3] = {10, 12, 14}, f = 2.0;
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "thr.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 0, NULL, NULL, &sim) < 0) fail_msg("%s", titop_errmsg());
  titop_spec_free(spec);
  size_t nx, nu, iv, iw;
  titop_sim_dims(sim, &nx, &nu, NULL);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_STATE, "bus.vx", &iv), TITOP_OK);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_STATE, "bus.wx", &iw), TITOP_OK);
  double *x = calloc(nx, sizeof *x), *dx = calloc(nx, sizeof *dx), *u = calloc(nu, sizeof *u), e[9];
  expm_skew(a, e);
  for (int on = 1; on >= 0; on--) {
    assert_int_equal(titop_sim_set_effects(sim, on ? TITOP_SIM_EFFECT_ALL : 0), TITOP_OK);
    titop_sim_get_state(sim, nx, x);
    size_t it;
    assert_int_equal(titop_sim_find(sim, TITOP_CHAN_INPUT, "TM", &it), TITOP_OK);
    u[it] = f;
    if (titop_sim_deriv(sim, 0.0, x, u, dx) < 0) fail_msg("%s", titop_errmsg());
    double d[3] = {on ? e[0] : 1.0, on ? e[1] : 0.0, on ? e[2] : 0.0}, fv[3] = {f * d[0], f * d[1], f * d[2]};
    double mv[3] = {r[1] * fv[2] - r[2] * fv[1], r[2] * fv[0] - r[0] * fv[2], r[0] * fv[1] - r[1] * fv[0]}, err = 0.0;
    for (int c = 0; c < 3; c++) err = fmax(err, fmax(fabs(100.0 * dx[iv + c] - fv[c]), fabs(J[c] * dx[iw + c] - mv[c])) / f);
    print_message("misalignment %s: m v' = F d', J w' = r x F d' to %.2e of F (d' = [%.6f %.6f %.6f])\n", on ? "on" : "off",
                  err, d[0], d[1], d[2]);
    assert_true(err < 1e-14);
  }
  free(x);
  free(dx);
  free(u);
  titop_sim_free(sim);
}

static void test_errors(void **state) {
  (void)state;
  titop_spec *spec = NULL;
  if (titop_spec_read_string(SPEC, strlen(SPEC), "thr.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 0, NULL, NULL, &sim) < 0) fail_msg("%s", titop_errmsg());
  assert_int_equal(titop_sim_set_pwm(NULL, 0, 0, 0), TITOP_E_NULL);
  assert_int_equal(titop_sim_set_pwm(sim, -1, 0, 0), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "period"));
  assert_int_equal(titop_sim_set_pwm(sim, 0, 0, -1), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "tau"));
  assert_int_equal(titop_sim_set_pwm(sim, 0, NAN, 0), TITOP_E_NONFINITE);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1e-3, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_pwm(sim, 1.5e-3, 0, 0), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "whole number"));
  titop_ss *g = NULL; /* the linearisation: the thruster acts by its mean thrust, dv_x/du = 1/m */
  assert_int_equal(titop_sim_linearize(sim, &g), TITOP_OK);
  titop_mat b;
  assert_int_equal(titop_ss_get_abcd(g, NULL, &b, NULL, NULL), TITOP_OK);
  size_t nz, ithr2, ivx = 6; /* minimal coordinates: x y z thx thy thz, then vx */
  titop_ss_dims(g, &nz, NULL, NULL);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_INPUT, "THR", &ithr2), TITOP_OK);
  assert_true(fabs(TITOP_MAT(&b, ivx, ithr2) - 0.01) < 1e-12);
  titop_ss_free(g);
  assert_int_equal(titop_sim_set_effects(sim, TITOP_SIM_EFFECT_ALL + 1u), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "mask"));
  titop_sim_free(sim);
  titop_spec_free(spec);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ideal_edges), cmocka_unit_test(test_quantised), cmocka_unit_test(test_lag),
      cmocka_unit_test(test_pwm_off),     cmocka_unit_test(test_delay),     cmocka_unit_test(test_misalignment),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
