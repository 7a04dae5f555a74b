/* test_sim_closedform.c -- closed-form motions (issue 8, "What must be shown" 2; simulation.md
 * H.1 "BOE", Basilisk's single-wheel case).
 *
 * SPEC_WHEEL: a rigid bus (J_z = 200 kg m^2, centre of mass at its origin) and one wheel on its
 * z axis at the origin (rotor I_w = 0.08 kg m^2, initial speed 50 rad/s). A controller at 10 Hz
 * commands a constant motor torque Tm = 0.1 N m. Rotation stays about z; with the bus at rest at
 * t = 0 (oracle: Euler's equations of the bus and of the rotor, written by hand):
 *     J_z w' = -Tm,  I_w (w' + Omega') = Tm
 *  => w(t) = -Tm t / J_z,  Omega(t) = Omega_0 + Tm t (1/I_w + 1/J_z),  theta(t) = -Tm t^2 / (2 J_z),
 *     q(t) = [cos(theta/2), 0, 0, sin(theta/2)].
 * RK4 integrates polynomials of degree 4 exactly, so w and Omega agree to round-off (1e-12
 * relative); the quaternion's equation is not polynomial: 1e-10 at dt = 0.01 s (its local error is
 * O((w dt)^5)). The commands recorded are the controller's; the transverse rates and the position
 * stay 0 (1e-15). Total angular momentum stays I_w Omega_0 along z. The ideal sensors, frames
 * R = Rot(x, 90 deg) (sensor -> bus): the gyro reads R^T w = [0, w, 0]; the star tracker the
 * quaternion q (x) [cos 45, sin 45, 0, 0] = [c a, c a, s a, s a], a = sqrt(1/2), c, s = cos, sin(theta/2);
 * the tachometer Omega (1e-12). CVODE (Adams, rtol 1e-12, restarted at each controller call, the
 * commands may jump there): 1e-9.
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

#define TM 0.1
#define JZ 200.0
#define IW 0.08
#define OMEGA0 50.0

static size_t itm;
static int calls;

static titop_status constant_torque(void *user, double t, size_t ny, const double *y, size_t nu, double *u) {
  (void)user;
  (void)t;
  (void)ny;
  (void)y;
  assert_true(itm < nu);
  u[itm] = TM;
  calls++;
  return TITOP_OK;
}

static size_t idx(const titop_sim *s, titop_chan k, const char *name) {
  size_t i;
  if (titop_sim_find(s, k, name, &i) < 0) fail_msg("%s", titop_errmsg());
  return i;
}

static void run_case(titop_sim_method method, double tol_rate, double tol_q) {
  titop_spec *spec = NULL;
  if (titop_spec_read_string(SPEC_WHEEL, strlen(SPEC_WHEEL), "wheel.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 0, NULL, NULL, &sim) < 0) fail_msg("%s", titop_errmsg());
  itm = idx(sim, TITOP_CHAN_INPUT, "rw.Tm");
  assert_int_equal(titop_sim_set_method(sim, method, 0.01, 1e-12, 1e-14), TITOP_OK);
  assert_int_equal(titop_sim_set_controller(sim, constant_torque, NULL, 10.0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 0.1), TITOP_OK);
  calls = 0;
  assert_int_equal(titop_sim_run(sim, 10.0), TITOP_OK);
  assert_int_equal(calls, 101); /* t = 0, 0.1, ..., 10 */
  const double *ht, *hx, *hu, *hy;
  size_t nx, nu, ny, ns, one;
  titop_sim_history(sim, TITOP_SIM_TIME, &ht, &one, &ns);
  titop_sim_history(sim, TITOP_SIM_STATES, &hx, &nx, &ns);
  titop_sim_history(sim, TITOP_SIM_INPUTS, &hu, &nu, &ns);
  titop_sim_history(sim, TITOP_SIM_OUTPUTS, &hy, &ny, &ns);
  assert_int_equal(ns, 101);
  size_t iwz = idx(sim, TITOP_CHAN_STATE, "bus.wz"), iom = idx(sim, TITOP_CHAN_STATE, "rw.Omega");
  size_t iwx = idx(sim, TITOP_CHAN_STATE, "bus.wx"), iwy = idx(sim, TITOP_CHAN_STATE, "bus.wy");
  size_t iq0 = idx(sim, TITOP_CHAN_OUTPUT, "bus.q0"), iq3 = idx(sim, TITOP_CHAN_OUTPUT, "bus.q3");
  size_t iyom = idx(sim, TITOP_CHAN_OUTPUT, "rw.Omega"), ix = idx(sim, TITOP_CHAN_STATE, "bus.x");
  size_t ig = idx(sim, TITOP_CHAN_OUTPUT, "GYR.wx"), is = idx(sim, TITOP_CHAN_OUTPUT, "STR.q0");
  size_t itach = idx(sim, TITOP_CHAN_OUTPUT, "TACH.Omega");
  double ew = 0.0, eo = 0.0, eq = 0.0, etr = 0.0, eh = 0.0, es = 0.0;
  for (size_t k = 0; k < ns; k++) {
    double t = ht[k], w = -TM * t / JZ, om = OMEGA0 + TM * t * (1.0 / IW + 1.0 / JZ), th = -TM * t * t / (2.0 * JZ);
    const double *x = hx + nx * k, *y = hy + ny * k;
    assert_true(fabs(t - 0.1 * (double)k) < 1e-12);
    assert_true(hu[itm + nu * k] == TM);
    if (k) ew = fmax(ew, fabs(x[iwz] - w) / fabs(w));
    eo = fmax(eo, fabs(x[iom] - om) / om);
    eo = fmax(eo, fabs(y[iyom] - om) / om);
    eq = fmax(eq, fmax(fabs(y[iq0] - cos(th / 2)), fabs(y[iq3] - sin(th / 2))));
    double ca = cos(th / 2) * sqrt(0.5), sa = sin(th / 2) * sqrt(0.5), qs[4] = {ca, ca, sa, sa};
    for (int j = 0; j < 4; j++) es = fmax(es, fabs(y[is + (size_t)j] - qs[j]));
    es = fmax(es, fmax(fabs(y[ig]), fabs(y[ig + 2])));
    if (k) es = fmax(es, fabs(y[ig + 1] - w) / fabs(w));
    es = fmax(es, fabs(y[itach] - om) / om);
    etr = fmax(etr, fmax(fabs(x[iwx]), fmax(fabs(x[iwy]), fabs(x[ix]))));
    double inv[8];
    titop_sim_invariants(sim, t, x, inv);
    eh = fmax(eh, fmax(fabs(inv[4] - IW * OMEGA0) / (IW * OMEGA0), hypot(inv[2], inv[3])));
  }
  print_message("%s: bus rate %.2e, wheel speed %.2e (relative), quaternion %.2e, transverse %.1e, momentum %.2e, "
                "sensors %.2e\n", method == TITOP_SIM_RK4 ? "RK4" : "CVODE", ew, eo, eq, etr, eh, es);
  assert_true(es < tol_q);
  assert_true(ew < tol_rate);
  assert_true(eo < tol_rate);
  assert_true(eq < tol_q);
  assert_true(etr < 1e-15);
  assert_true(eh < tol_rate);
  titop_sim_free(sim);
  titop_spec_free(spec);
}

static void test_constant_wheel_torque(void **state) {
  (void)state;
  run_case(TITOP_SIM_RK4, 1e-12, 1e-10);
}

/* The same with CVODE (rtol 1e-12), restarted at each controller call: 1e-9. */
static void test_constant_wheel_torque_cvode(void **state) {
  (void)state;
  run_case(TITOP_SIM_CVODE, 1e-9, 1e-9);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_constant_wheel_torque),
      cmocka_unit_test(test_constant_wheel_torque_cvode),
  };
  return cmocka_run_group_tests_name("sim.closedform", tests, NULL, NULL);
}
