/* test_sim_wheel.c -- reaction-wheel non-idealities (issue 8 Dynamics; docs/simulator.md 10.3).
 *
 * The spacecraft of SPEC_WHEEL (bus J_z = 200 kg m^2 with its centre of mass at its origin, one
 * wheel on z at the origin, I_w = 0.08 kg m^2) with the wheel's simulator fields. With the bus at
 * rest and the spin axis a principal axis through the centre of mass, the relative speed obeys
 * (oracle: Euler's equations of bus and rotor written by hand, as in test_sim_closedform.c)
 *     Omega' = T (1/I_w + 1/J_z) = k T,   T the generalised force on the rotor.
 *  1. Saturation [sim-rw-sat]: Tm = 1 N m above torque_max = 0.2 gives Omega' = 0.2 k; at
 *     |Omega| = speed_max a torque that would speed the wheel up gives 0, one that slows it down
 *     acts; with TITOP_SIM_EFFECT_WHEEL_LIMITS off the full 1 N m acts (round-off, 1e-12).
 *  2. Friction [sim-rw-fric], Coulomb + viscous at speed (tanh = 1 in double): the ODE
 *     Omega' = -k (T_c + c_v Omega) has Omega(t) = (Omega_0 + T_c/c_v) exp(-k c_v t) - T_c/c_v;
 *     RK4 at 0.01 s over 20 s: 1e-10 relative (its error, (k c_v dt)^5, is far below); the total
 *     angular momentum is unchanged (internal torque): 1e-12.
 *     Stribeck: Omega' at speeds 0.3 .. 5 beta equals -k f(Omega) with Basilisk's formula
 *     f = sqrt(2e)(T_st - T_c) exp(-(Omega/beta)^2/2) Omega/(beta sqrt 2) + T_c tanh(10 Omega/beta)
 *     + c_v Omega, written here independently; at Omega = beta the hump is T_st - T_c. 1e-12.
 *  3. Imbalance [sim-rw-imb], bus at rest, the wheel at Omega = 300 and -200 rad/s, angles phi =
 *     0, 1, 2.5 rad: Newton's law for the whole spacecraft (no external force: its centre of mass
 *     does not accelerate) gives the rotating radial force the rotor's mass needs,
 *         M a_P + w' x S + U_s Omega' (u x e) = U_s Omega^2 e(phi),  e(phi) = [cos phi, sin phi, 0]
 *     (M the total mass, a_P, w' the bus's accelerations, S = U_s e the first moment about P):
 *     amplitude U_s Omega^2 at the wheel angle, 1e-9 relative. The rocking torque: the bus takes
 *     J w' = -U_d Omega^2 (u x e(phi)) to O(U_d / J) = 1e-8 (J = diag(300 + I_t, 250 + I_t, 200)).
 *     Energy and angular momentum of the imbalanced wheel spinning at 300 rad/s on the free bus
 *     (RK4, dt 1e-4 s: 200 steps per wheel period, 0.5 s): 1e-10 (Basilisk's tolerance, H.1).
 *  4. Harmonics [sim-rw-harm] (orders 1, 2, 2.5 with force and torque coefficients, phases), bus at
 *     rest, Omega = 300 rad/s, 400 rotor angles over two revolutions (a whole number of periods of
 *     every order): the force is M a (at the centre of mass, no rotation), the torque J w'. Their
 *     discrete Fourier coefficients (the DFT, another algorithm than the sum of cosines) of the
 *     complex signal F_x + i F_y at +h Omega equal C_h Omega^2 e^{i p_h} (forward whirl) and vanish
 *     at -h Omega and at the orders not given: 1e-12 of C Omega^2 (round-off of 400 terms).
 *     In time, force harmonics only (no torque: the bus does not turn), RK4 dt 1e-4 s over 0.2 s:
 *     the linear momentum is the impulse P(t) = C Omega [sin(Omega t), 1 - cos(Omega t), 0]
 *     (closed-form integral), 1e-6 of C Omega (RK4's (Omega dt)^4 = 1e-6).
 *  5. Friction spikes [sim-rw-spike] (2e-3 N m over 10 % of a revolution from 0.3 rad): the mean of
 *     -Omega'/k over 1000 rotor angles at the midpoints of equal cells of a revolution is A w (100
 *     cells inside) at +-50 rad/s, 1e-12 relative; in time (RK4 dt 1e-5 s, 1 s, 8 revolutions), the
 *     energy law of a torque depending on phi only, d(Omega^2/2)/dphi = -k A chi(phi), gives
 *     Omega^2/2 = Omega_0^2/2 - k A |pulse measure in [phi_0, phi]|: the drop to 2e-4 of itself (RK4
 *     is first order across the 16 pulse edges, each off by up to Omega dt / (2 pi w) = 8e-4 of its
 *     pulse, the errors of opposite edges cancelling in part); the angular momentum is unchanged
 *     (an internal torque): 1e-12.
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

#define JZ 200.0
#define IW 0.08
#define IT 0.05
#define MB 500.0
#define MW 6.0
#define PI 3.14159265358979323846

static char *wheel_spec(const char *extra) {
  static char buf[4096];
  snprintf(buf, sizeof buf,
           "{\"titop\": 1, \"bodies\": [\n"
           " {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 500, \"inertia\": [300, 250, 200], \"ports\": {\"rw\": [0, 0, 0]}},\n"
           " {\"name\": \"rw\", \"type\": \"wheel\", \"parent\": \"bus\", \"port\": \"rw\", \"axis\": [0, 0, 1],\n"
           "  \"mass\": 6, \"axial_inertia\": 0.08, \"transverse_inertia\": 0.05, \"speed\": 50%s}]}\n",
           extra);
  return buf;
}

static titop_sim *make(const char *extra) {
  const char *text = wheel_spec(extra);
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "wheel.json", &spec) < 0) fail_msg("%s", titop_errmsg());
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

/* Omega' at speed om (bus at rest), command tm. */
static double omega_dot(titop_sim *sim, double om, double tm) {
  size_t nx, nu;
  titop_sim_dims(sim, &nx, &nu, NULL);
  double *x = calloc(nx, sizeof *x), *dx = calloc(nx, sizeof *dx), *u = calloc(nu, sizeof *u);
  titop_sim_get_state(sim, nx, x);
  x[idx(sim, TITOP_CHAN_STATE, "rw.Omega")] = om;
  u[idx(sim, TITOP_CHAN_INPUT, "rw.Tm")] = tm;
  if (titop_sim_deriv(sim, 0.0, x, u, dx) < 0) fail_msg("%s", titop_errmsg());
  double r = dx[idx(sim, TITOP_CHAN_STATE, "rw.Omega")];
  free(x);
  free(dx);
  free(u);
  return r;
}

static void test_saturation(void **state) {
  (void)state;
  const double k = 1.0 / IW + 1.0 / JZ;
  titop_sim *sim = make(", \"torque_max\": 0.2, \"speed_max\": 600");
  assert_int_equal(titop_sim_set_effects(sim, TITOP_SIM_EFFECT_WHEEL_LIMITS), TITOP_OK);
  double e1 = tu_rel(omega_dot(sim, 50.0, 1.0), 0.2 * k, 0.0);
  double e2 = tu_rel(omega_dot(sim, 50.0, -1.0), -0.2 * k, 0.0);
  double e3 = fabs(omega_dot(sim, 600.0, 0.1));                  /* at the limit, speeding up: nothing */
  double e4 = tu_rel(omega_dot(sim, 600.0, -0.1), -0.1 * k, 0.0); /* slowing down acts */
  double e5 = fabs(omega_dot(sim, -650.0, -0.1));
  assert_int_equal(titop_sim_set_effects(sim, 0), TITOP_OK);
  double e6 = tu_rel(omega_dot(sim, 50.0, 1.0), 1.0 * k, 0.0);
  print_message("saturation: %.2e %.2e %.2e %.2e %.2e, off %.2e\n", e1, e2, e3, e4, e5, e6);
  assert_true(e1 < 1e-12 && e2 < 1e-12 && e3 < 1e-15 && e4 < 1e-12 && e5 < 1e-15 && e6 < 1e-12);
  titop_sim_free(sim);
}

static void test_friction_coastdown(void **state) {
  (void)state;
  const double k = 1.0 / IW + 1.0 / JZ, tc = 0.01, cv = 2e-3, om0 = 50.0, T = 20.0;
  titop_sim *sim = make(", \"friction\": {\"coulomb\": 0.01, \"viscous\": 2e-3}");
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 0.01, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 1.0), TITOP_OK);
  size_t nx;
  titop_sim_dims(sim, &nx, NULL, NULL);
  double *x = calloc(nx, sizeof *x), inv0[8], inv1[8];
  titop_sim_get_state(sim, nx, x);
  titop_sim_invariants(sim, 0.0, x, inv0);
  assert_int_equal(titop_sim_run(sim, T), TITOP_OK);
  const double *hx, *ht;
  size_t nr, ns, n1;
  titop_sim_history(sim, TITOP_SIM_STATES, &hx, &nr, &ns);
  titop_sim_history(sim, TITOP_SIM_TIME, &ht, &n1, &ns);
  size_t iom = idx(sim, TITOP_CHAN_STATE, "rw.Omega");
  double worst = 0.0;
  for (size_t j = 0; j < ns; j++) {
    double t = ht[j], want = (om0 + tc / cv) * exp(-k * cv * t) - tc / cv;
    worst = fmax(worst, tu_rel(hx[iom + nr * j], want, om0));
  }
  titop_sim_get_state(sim, nx, x);
  titop_sim_invariants(sim, T, x, inv1);
  double dh = sqrt(pow(inv1[2] - inv0[2], 2) + pow(inv1[3] - inv0[3], 2) + pow(inv1[4] - inv0[4], 2)) / fabs(inv0[4]);
  print_message("friction coast-down over %g s: Omega %.2e relative (Omega %.6g -> %.6g); H %.2e\n", T, worst, om0,
                hx[iom + nr * (ns - 1)], dh);
  assert_true(worst < 1e-10);
  assert_true(dh < 1e-12);
  free(x);
  titop_sim_free(sim);
}

static double stribeck(double om, double tc, double tst, double beta, double cv) {
  return sqrt(2.0 * exp(1.0)) * (tst - tc) * exp(-pow(om / beta, 2) / 2.0) * om / (beta * sqrt(2.0)) +
         tc * tanh(10.0 * om / beta) + cv * om;
}

static void test_friction_stribeck(void **state) {
  (void)state;
  const double k = 1.0 / IW + 1.0 / JZ, tc = 5e-4, tst = 7.5e-4, beta = 0.5, cv = 5e-6;
  titop_sim *sim = make(", \"friction\": {\"coulomb\": 5e-4, \"viscous\": 5e-6, \"stribeck_speed\": 0.5, \"breakaway\": 7.5e-4}");
  assert_int_equal(titop_sim_set_effects(sim, TITOP_SIM_EFFECT_WHEEL_FRICTION), TITOP_OK);
  static const double f[] = {0.3, 1.0, 2.0, 5.0, -1.0, -3.0};
  double worst = 0.0;
  for (size_t i = 0; i < sizeof f / sizeof *f; i++) {
    double om = f[i] * beta;
    worst = fmax(worst, tu_rel(omega_dot(sim, om, 0.0), -k * stribeck(om, tc, tst, beta, cv), 0.0));
  }
  /* the hump: T_st - T_c at Omega = beta */
  double hump = -omega_dot(sim, beta, 0.0) / k - tc * tanh(10.0) - cv * beta;
  print_message("Stribeck friction: %.2e relative; hump at beta %.6e (T_st - T_c = %.6e)\n", worst, hump, tst - tc);
  assert_true(worst < 1e-12);
  assert_true(tu_rel(hump, tst - tc, 0.0) < 1e-9);
  titop_sim_free(sim);
}

static void test_imbalance(void **state) {
  (void)state;
  const double us = 2.8e-6, ud = 7.7e-7, M = MB + MW;
  titop_sim *sim = make(", \"imbalance\": {\"static\": 2.8e-6, \"dynamic\": 7.7e-7}");
  size_t nx, nu;
  titop_sim_dims(sim, &nx, &nu, NULL);
  double *x = calloc(nx, sizeof *x), *dx = calloc(nx, sizeof *dx), *u = calloc(nu, sizeof *u);
  size_t iph = idx(sim, TITOP_CHAN_STATE, "rw.phi"), iom = idx(sim, TITOP_CHAN_STATE, "rw.Omega");
  size_t iv = idx(sim, TITOP_CHAN_STATE, "bus.vx"), iw = idx(sim, TITOP_CHAN_STATE, "bus.wx");
  static const double oms[2] = {300.0, -200.0}, phis[3] = {0.0, 1.0, 2.5};
  const double J[3] = {300.0 + IT, 250.0 + IT, JZ};
  double wf = 0.0, wt = 0.0;
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 3; b++) {
      titop_sim_get_state(sim, nx, x);
      x[iph] = phis[b];
      x[iom] = oms[a];
      if (titop_sim_deriv(sim, 0.0, x, u, dx) < 0) fail_msg("%s", titop_errmsg());
      double om = oms[a], e[3] = {cos(phis[b]), sin(phis[b]), 0.0}, uxe[3] = {-e[1], e[0], 0.0};
      const double *ap = dx + iv, *al = dx + iw;
      double S[3] = {us * e[0], us * e[1], 0.0}, wxs[3] = {al[1] * S[2] - al[2] * S[1], al[2] * S[0] - al[0] * S[2],
                                                       al[0] * S[1] - al[1] * S[0]};
      double fe = 0.0, te = 0.0, F = us * om * om, Tq = ud * om * om;
      for (int c = 0; c < 3; c++) {
        double fm = M * ap[c] + wxs[c] + us * dx[iom] * uxe[c];
        fe = fmax(fe, fabs(fm - F * e[c]) / F);
        te = fmax(te, fabs(J[c] * al[c] + Tq * uxe[c]) / Tq);
      }
      wf = fmax(wf, fe);
      wt = fmax(wt, te);
    }
  print_message("imbalance: force U_s Omega^2 e(phi) %.2e relative, torque U_d Omega^2 %.2e relative\n", wf, wt);
  assert_true(wf < 1e-9);
  assert_true(wt < 1e-7);
  /* conservation with the imbalanced wheel spinning on the free bus */
  titop_sim_get_state(sim, nx, x);
  x[iom] = 300.0;
  x[iw + 1] = 0.01;
  double i0[8], i1[8];
  assert_int_equal(titop_sim_set_state(sim, nx, x), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1e-4, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 0.1), TITOP_OK);
  titop_sim_invariants(sim, 0.0, x, i0);
  assert_int_equal(titop_sim_run(sim, 0.5), TITOP_OK);
  titop_sim_get_state(sim, nx, x);
  titop_sim_invariants(sim, 0.5, x, i1);
  double de = fabs(i1[0] + i1[1] - i0[0] - i0[1]) / (i0[0] + i0[1]);
  double h0 = sqrt(i0[2] * i0[2] + i0[3] * i0[3] + i0[4] * i0[4]);
  double dh = sqrt(pow(i1[2] - i0[2], 2) + pow(i1[3] - i0[3], 2) + pow(i1[4] - i0[4], 2)) / h0;
  print_message("imbalanced wheel at 300 rad/s, RK4 dt 1e-4 s, 0.5 s: energy %.2e, angular momentum %.2e\n", de, dh);
  assert_true(de < 1e-10 && dh < 1e-10);
  free(x);
  free(dx);
  free(u);
  titop_sim_free(sim);
}

static void test_harmonics(void **state) {
  (void)state;
  const double M = MB + MW, J[2] = {300.0 + IT, 250.0 + IT}, om = 300.0;
  static const double cf[3] = {3e-6, 1e-6, 5e-7}, ct[3] = {1e-6, 4e-7, 0.0}, ph[3] = {0, 0.5, 0};
  titop_sim *sim = make(", \"imbalance\": {\"harmonics\": [{\"order\": 1, \"force\": 3e-6, \"torque\": 1e-6},"
                        " {\"order\": 2, \"force\": 1e-6, \"torque\": 4e-7, \"phase\": 0.5}, {\"order\": 2.5, \"force\": 5e-7}]}");
  assert_int_equal(titop_sim_set_effects(sim, TITOP_SIM_EFFECT_WHEEL_HARMONICS), TITOP_OK);
  size_t nx, nu;
  titop_sim_dims(sim, &nx, &nu, NULL);
  enum { N = 400 };
  double *x = calloc(nx, sizeof *x), *dx = calloc(nx, sizeof *dx), *u = calloc(nu, sizeof *u);
  double *fx = calloc(N, sizeof *fx), *fy = calloc(N, sizeof *fy), *mx = calloc(N, sizeof *mx), *my = calloc(N, sizeof *my);
  size_t iph = idx(sim, TITOP_CHAN_STATE, "rw.phi"), iom = idx(sim, TITOP_CHAN_STATE, "rw.Omega");
  size_t iv = idx(sim, TITOP_CHAN_STATE, "bus.vx"), iw = idx(sim, TITOP_CHAN_STATE, "bus.wx");
  for (int j = 0; j < N; j++) {
    titop_sim_get_state(sim, nx, x);
    x[iph] = 4.0 * PI * j / N;
    x[iom] = om;
    if (titop_sim_deriv(sim, 0.0, x, u, dx) < 0) fail_msg("%s", titop_errmsg());
    fx[j] = M * dx[iv];
    fy[j] = M * dx[iv + 1];
    mx[j] = J[0] * dx[iw];
    my[j] = J[1] * dx[iw + 1];
  }
  /* DFT of F_x + i F_y at the frequency h Omega (h / 2 revolutions: h_cycles = 2 h) */
  double werr = 0.0, o2 = om * om;
  static const double probe[5] = {1.0, 2.0, 2.5, 1.5, 3.0};
  for (int q = 0; q < 5; q++)
    for (int sg = -1; sg <= 1; sg += 2) {
      double cr = 0, ci = 0, tr = 0, ti = 0;
      for (int j = 0; j < N; j++) {
        double a = sg * probe[q] * 4.0 * PI * j / N, c = cos(a), sn = sin(a);
        cr += (fx[j] * c + fy[j] * sn) / N; /* (fx + i fy) e^{-i a} */
        ci += (fy[j] * c - fx[j] * sn) / N;
        tr += (mx[j] * c + my[j] * sn) / N;
        ti += (my[j] * c - mx[j] * sn) / N;
      }
      double wf[2] = {0, 0}, wt[2] = {0, 0};
      if (sg > 0 && q < 3) {
        wf[0] = cf[q] * o2 * cos(ph[q]);
        wf[1] = cf[q] * o2 * sin(ph[q]);
        wt[0] = ct[q] * o2 * cos(ph[q]);
        wt[1] = ct[q] * o2 * sin(ph[q]);
      }
      werr = fmax(werr, fmax(hypot(cr - wf[0], ci - wf[1]) / (cf[0] * o2), hypot(tr - wt[0], ti - wt[1]) / (ct[0] * o2)));
    }
  assert_int_equal(titop_sim_set_effects(sim, 0), TITOP_OK);
  if (titop_sim_deriv(sim, 0.0, x, u, dx) < 0) fail_msg("%s", titop_errmsg());
  double off = fabs(dx[iv]) + fabs(dx[iv + 1]) + fabs(dx[iw]) + fabs(dx[iw + 1]);
  print_message("wheel harmonics at 300 rad/s: DFT coefficients at +-h Omega against C_h Omega^2 e^{i p_h}: %.2e of C_1 "
                "Omega^2; off: %g\n", werr, off);
  assert_true(werr < 1e-12 && off == 0.0);
  titop_sim_free(sim);
  /* in time: the linear momentum is the impulse of the rotating force */
  sim = make(", \"imbalance\": {\"harmonics\": [{\"order\": 1, \"force\": 3e-6}]}");
  titop_sim_get_state(sim, nx, x);
  x[iom] = om;
  assert_int_equal(titop_sim_set_state(sim, nx, x), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1e-4, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 1e-3), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, 0.2), TITOP_OK);
  const double *hx, *ht;
  size_t nr, ns, n1;
  titop_sim_history(sim, TITOP_SIM_STATES, &hx, &nr, &ns);
  titop_sim_history(sim, TITOP_SIM_TIME, &ht, &n1, &ns);
  double perr = 0.0, inv[8];
  for (size_t k = 0; k < ns; k++) {
    titop_sim_invariants(sim, ht[k], hx + nr * k, inv);
    double t = ht[k], want[3] = {3e-6 * om * sin(om * t), 3e-6 * om * (1.0 - cos(om * t)), 0.0};
    for (int c = 0; c < 3; c++) perr = fmax(perr, fabs(inv[5 + c] - want[c]) / (3e-6 * om));
  }
  print_message("rotating harmonic force, RK4 dt 1e-4 s, 0.2 s: momentum = impulse to %.2e of C Omega\n", perr);
  assert_true(perr < 1e-6);
  titop_sim_free(sim);
  free(x);
  free(dx);
  free(u);
  free(fx);
  free(fy);
  free(mx);
  free(my);
}

/* The measure of [phi0, phi1] inside the pulses [a + 2 pi n, a + 2 pi (n + w)). */
static double pulse_measure(double a, double w, double phi) {
  double r = phi - a, n = floor(r / (2.0 * PI)), m = r - 2.0 * PI * n;
  return n * 2.0 * PI * w + fmin(m, 2.0 * PI * w);
}

static void test_spikes(void **state) {
  (void)state;
  const double k = 1.0 / IW + 1.0 / JZ, A = 2e-3, w = 0.1, a0 = 0.3;
  titop_sim *sim = make(", \"friction\": {\"spikes\": [{\"amplitude\": 2e-3, \"width\": 0.1, \"angle\": 0.3}]}");
  assert_int_equal(titop_sim_set_effects(sim, TITOP_SIM_EFFECT_WHEEL_FRICTION), TITOP_OK);
  size_t nx, nu;
  titop_sim_dims(sim, &nx, &nu, NULL);
  double *x = calloc(nx, sizeof *x), *dx = calloc(nx, sizeof *dx), *u = calloc(nu, sizeof *u);
  size_t iph = idx(sim, TITOP_CHAN_STATE, "rw.phi"), iom = idx(sim, TITOP_CHAN_STATE, "rw.Omega");
  double worst = 0.0;
  for (int sg = -1; sg <= 1; sg += 2) {
    double sum = 0.0;
    for (int j = 0; j < 1000; j++) {
      titop_sim_get_state(sim, nx, x);
      x[iph] = a0 + 2.0 * PI * (j + 0.5) / 1000.0 - 6.0 * PI; /* a few turns back: the angle is not wrapped */
      x[iom] = 50.0 * sg;
      if (titop_sim_deriv(sim, 0.0, x, u, dx) < 0) fail_msg("%s", titop_errmsg());
      sum += -sg * dx[iom] / k;
    }
    worst = fmax(worst, tu_rel(sum / 1000.0, A * w, 0.0));
  }
  /* in time: the energy law of a torque of the angle */
  titop_sim_get_state(sim, nx, x);
  x[iom] = 50.0;
  assert_int_equal(titop_sim_set_state(sim, nx, x), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 1e-5, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 0.01), TITOP_OK);
  double i0[8], i1[8];
  titop_sim_invariants(sim, 0.0, x, i0);
  assert_int_equal(titop_sim_run(sim, 1.0), TITOP_OK);
  titop_sim_get_state(sim, nx, x);
  titop_sim_invariants(sim, 1.0, x, i1);
  double drop = k * A * (pulse_measure(a0, w, x[iph]) - pulse_measure(a0, w, 0.0));
  double de = tu_rel(0.5 * 50.0 * 50.0 - 0.5 * x[iom] * x[iom], drop, 0.0);
  double dh = sqrt(pow(i1[2] - i0[2], 2) + pow(i1[3] - i0[3], 2) + pow(i1[4] - i0[4], 2)) / fabs(i0[4]);
  print_message("friction spike: mean drag per revolution %.2e relative to A w; in time (%.1f revolutions) the drop of "
                "Omega^2/2 %.2e relative (Omega 50 -> %.6f), H %.2e\n", worst, x[iph] / (2 * PI), de, x[iom], dh);
  assert_true(worst < 1e-12 && de < 2e-4 && dh < 1e-12);
  free(x);
  free(dx);
  free(u);
  titop_sim_free(sim);
}

static void test_spec_errors(void **state) {
  (void)state;
  static const char *const extra[] = {", \"friction\": {\"coulomb\": -1}",
                                      ", \"friction\": {\"spikes\": [{\"amplitude\": 1e-3, \"width\": 1.5}]}",
                                      ", \"imbalance\": {\"harmonics\": [{\"order\": 1}, {\"order\": 0, \"force\": 1e-6}]}"};
  static const char *const culprit[] = {"coulomb", "bodies[1].friction.spikes[0]: width", "bodies[1].imbalance.harmonics[1]: order"};
  for (int i = 0; i < 3; i++) {
    const char *text = wheel_spec(extra[i]);
    titop_spec *spec = NULL;
    if (titop_spec_read_string(text, strlen(text), "wheel.json", &spec) < 0) fail_msg("%s", titop_errmsg());
    titop_sim *sim = NULL;
    assert_int_equal(titop_sim_new(spec, 0, NULL, NULL, &sim), TITOP_E_SPEC);
    assert_null(sim);
    print_message("%s\n", titop_errmsg());
    assert_non_null(strstr(titop_errmsg(), culprit[i]));
    titop_spec_free(spec);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_saturation),
      cmocka_unit_test(test_friction_coastdown),
      cmocka_unit_test(test_friction_stribeck),
      cmocka_unit_test(test_imbalance),
      cmocka_unit_test(test_harmonics),
      cmocka_unit_test(test_spikes),
      cmocka_unit_test(test_spec_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
