/* test_sim_step.c -- small-amplitude time response of the nonlinear simulator against the LFT's
 * linear simulation (issue 8, "What must be shown" 4).
 *
 * SPEC_FLEX with damping (modal 0.4 %, joint and isolator dampers), the array at 67 degrees,
 * the wheels at 100 and -50 rad/s, at rest. A step of motor torque T0 on rw1 at t = 0, 10 s.
 * Oracle: the LFT of the spec (titop_spec_build) at the same values, inputs rw1.Tm, outputs the
 * bus angular acceleration; its attitude is the double integral of that acceleration, the linear
 * ODE x' = A x + B u, w' = C x + D u, th' = w integrated here by RK4 at the simulator's step
 * (dt = 1e-3 s, 10 s: the integration error of either is below 1e-9 of the response). The
 * simulator's attitude is th = 2 vec(q) / q0 (the Gibbs vector, = the rotation vector to third
 * order).
 *   Small step (T0 = 1e-5 N m): max_t |th_sim - th_lft| / max_t |th_lft| < 1e-4 (issue 8).
 *   Growing steps (1e-3, 1e-1, 1 N m): the departure is printed (docs/simulator.md section 7):
 *   it grows with the amplitude (the gyroscopic coupling changes with the wheel speed, the
 *   attitude is no longer small).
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

static const char *const PNAMES[3] = {"sigma_SA", "RW1_speed", "RW2_speed"};
static const double PVALS[3] = {0.3, 100.0, -50.0};
#define DT 1e-3
#define NSTEP 10000
#define REC 10 /* record every 10 steps */

/* The LFT's linear response th(t) to a step T0 on rw1.Tm, at the recorded times. */
static void lft_response(const titop_spec *spec, double t0, double *th) {
  titop_lft *l = NULL, *sel = NULL;
  titop_spec_build_opts o;
  titop_spec_build_opts_default(&o);
  if (titop_spec_build(spec, &o, &l, NULL) < 0) fail_msg("%s", titop_errmsg());
  const char *outs[3] = {"bus.P.alx", "bus.P.aly", "bus.P.alz"}, *ins[1] = {"rw1.Tm"};
  assert_int_equal(titop_lft_select_names(l, 3, outs, 1, ins, &sel), TITOP_OK);
  titop_ss *g = NULL;
  if (titop_lft_eval(sel, 3, PNAMES, PVALS, &g) < 0) fail_msg("%s", titop_errmsg());
  titop_mat a, b, c, d;
  size_t n;
  titop_ss_dims(g, &n, NULL, NULL);
  titop_ss_get_abcd(g, &a, &b, &c, &d);
  size_t nz = n + 6; /* [x; w; th] */
  double *z = calloc(nz, sizeof *z), *k[4], *zt = calloc(nz, sizeof *zt);
  for (int i = 0; i < 4; i++) k[i] = calloc(nz, sizeof *k[i]);
  for (size_t step = 0; step <= NSTEP; step++) {
    if (step % REC == 0)
      for (int i = 0; i < 3; i++) th[3 * (step / REC) + (size_t)i] = z[n + 3 + (size_t)i];
    if (step == NSTEP) break;
    static const double cst[4] = {0.0, 0.5, 0.5, 1.0};
    for (int s = 0; s < 4; s++) {
      for (size_t i = 0; i < nz; i++) zt[i] = z[i] + (s ? cst[s] * DT * k[s - 1][i] : 0.0);
      for (size_t i = 0; i < n; i++) {
        double v = TITOP_MAT(&b, i, 0) * t0;
        for (size_t j = 0; j < n; j++) v += TITOP_MAT(&a, i, j) * zt[j];
        k[s][i] = v;
      }
      for (size_t r = 0; r < 3; r++) {
        double v = TITOP_MAT(&d, r, 0) * t0;
        for (size_t j = 0; j < n; j++) v += TITOP_MAT(&c, r, j) * zt[j];
        k[s][n + r] = v;
        k[s][n + 3 + r] = zt[n + r];
      }
    }
    for (size_t i = 0; i < nz; i++) z[i] += DT / 6.0 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
  }
  for (int i = 0; i < 4; i++) free(k[i]);
  free(z);
  free(zt);
  titop_ss_free(g);
  titop_lft_free(sel);
  titop_lft_free(l);
}

/* Relative departure of the nonlinear attitude from the linear one for a step t0. */
static double departure(const titop_spec *spec, double t0) {
  size_t ns = NSTEP / REC + 1;
  double *thl = calloc(3 * ns, sizeof *thl);
  lft_response(spec, t0, thl);
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 3, PNAMES, PVALS, &sim) < 0) fail_msg("%s", titop_errmsg());
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, DT, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, REC * DT), TITOP_OK);
  assert_int_equal(titop_sim_set_input(sim, "rw1.Tm", t0), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, NSTEP * DT), TITOP_OK);
  const double *hy;
  size_t ny, nsamp, iq;
  titop_sim_history(sim, TITOP_SIM_OUTPUTS, &hy, &ny, &nsamp);
  assert_int_equal(nsamp, ns);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_OUTPUT, "bus.q0", &iq), TITOP_OK);
  double err = 0.0, peak = 0.0;
  for (size_t k = 0; k < ns; k++) {
    const double *q = hy + ny * k + iq;
    for (int i = 0; i < 3; i++) {
      double ths = 2.0 * q[1 + i] / q[0], tl = thl[3 * k + (size_t)i];
      err = fmax(err, fabs(ths - tl));
      peak = fmax(peak, fabs(tl));
    }
  }
  titop_sim_free(sim);
  free(thl);
  print_message("step %.0e N m on rw1: peak attitude %.3e rad, departure %.2e of the peak\n", t0, peak, err / peak);
  return err / peak;
}

static void test_small_step_matches_lft(void **state) {
  (void)state;
  const char *text = SPEC_FLEX(0.004);
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "simtest.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  double e = departure(spec, 1e-5);
  assert_true(e < 1e-4);
  double e3 = departure(spec, 1e-3), e1 = departure(spec, 1e-1), e0 = departure(spec, 1.0);
  assert_true(e3 > e && e0 > e1 && e1 > e3); /* the departure grows with the amplitude */
  titop_spec_free(spec);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_small_step_matches_lft),
  };
  return cmocka_run_group_tests_name("sim.step", tests, NULL, NULL);
}
