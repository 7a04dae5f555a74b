/* test_sim_env.c -- the environment: circular orbit, gravity-gradient and SRP torques (issue 8,
 * "What must be shown" 2; docs/simulator.md 10.1, [sim-env-gg], [sim-env-srp]).
 *
 * A bus (full inertia tensor, offset centre of mass), an appendage on a locked joint (turned by
 * its orientation and the joint angle) and a reaction wheel off the centre, on a 700 km orbit
 * inclined 98 deg with RAAN 0.3 rad; SRP 20 m^2, C_r 1.3, centre of pressure offset d.
 * Oracles written here, independently of the simulator's link tree:
 *  1. the composite inertia J_c about the centre of mass c (bus frame) from the spec's numbers by
 *     the parallel-axis theorem (bus; appendage R J R^T at p + R c_a; wheel housing and rotor
 *     I_t (1 - u u^T) + I_w u u^T with its mass at its centre), the zenith on the orbit
 *     r = R3(raan) R1(inc) [cos n t, sin n t, 0], n = sqrt(mu / (R_E + h)^3), and
 *     L_GG = 3 n^2 r_b x (J_c r_b), r_b = A^T r (simulation.md G.1), at 6 attitudes and times:
 *     1e-12 relative (round-off of the sums);
 *  2. F = -P C_r A s_hat (P = 1361 / c), M = (c + d) x F about the root's origin: 1e-12;
 *  3. applied to the dynamics: the bus and its locked appendage alone are one rigid body, so at
 *     rest J_c w' = L_GG (Euler's equations; the centre of mass does not accelerate): 1e-12;
 *  4. conservation with the gravity gradient: the rigid spacecraft tumbling for one orbit keeps the
 *     Jacobi integral of a body in a uniformly rotating potential,
 *         C = T + (3/2) n^2 r_b^T J_c r_b - n h_hat . H      (h_hat the orbit normal, H the angular momentum)
 *     (the Lagrangian is invariant under a time shift combined with a rotation n dt about h_hat):
 *     RK4 at 0.25 s to 1e-9 relative while T alone changes by 2.6e-3, and halving the step from 0.5 s
 *     divides the departure by 12..20 (RK4's order 4: the exact motion conserves C);
 *  5. with the families off the wrench is zero; the gravity gradient without an orbit is refused.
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

#define ENV                                                                                                   \
  " \"simulation\": {\"orbit\": {\"altitude\": 700e3, \"inclination\": \"98*deg\", \"raan\": 0.3},\n"         \
  "   \"environment\": {\"gravity_gradient\": true, \"srp\": {\"area\": 20, \"reflectivity\": 1.3, \"cp_offset\": [0.1, 0.2, 0.3]}}}}\n"
#define BODIES                                                                                                \
  "{\"titop\": 1, \"bodies\": [\n"                                                                           \
  " {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 400, \"cog\": [0.05, -0.02, 0.1], \"inertia\": [300, 250, 200, 5, -3, 2],\n" \
  "  \"ports\": {\"a\": [0.5, 1.0, 0.2], \"rw\": [0.3, 0.2, -0.4]}},\n"                                        \
  " {\"name\": \"arm\", \"type\": \"rigid\", \"parent\": \"bus\", \"port\": \"a\", \"mass\": 30, \"cog\": [0.1, 1.5, 0],\n" \
  "  \"inertia\": [12, 2, 11, 0.5, 0, 0.3], \"orientation\": {\"axis\": [1, 0, 0], \"angle\": 0.4},\n"          \
  "  \"joint\": {\"axis\": [0, 0, 1], \"mode\": \"locked\", \"angle\": 0.7}}"
#define WHEEL                                                                                                 \
  ",\n {\"name\": \"rw\", \"type\": \"wheel\", \"parent\": \"bus\", \"port\": \"rw\", \"axis\": [0.6, 0, 0.8],\n" \
  "  \"mass\": 5, \"axial_inertia\": 0.05, \"transverse_inertia\": 0.03, \"speed\": 0}"

static const char *const SPEC_FULL = BODIES WHEEL "],\n" ENV;
static const char *const SPEC_RIGID = BODIES "],\n" ENV;

static void rot(const double e[3], double a, double r[9]) { /* Rodrigues, column-major */
  double c = cos(a), s = sin(a), v = 1 - c;
  double m[9] = {c + e[0] * e[0] * v,        e[1] * e[0] * v + e[2] * s, e[2] * e[0] * v - e[1] * s,
                 e[0] * e[1] * v - e[2] * s, c + e[1] * e[1] * v,        e[2] * e[1] * v + e[0] * s,
                 e[0] * e[2] * v + e[1] * s, e[1] * e[2] * v - e[0] * s, c + e[2] * e[2] * v};
  memcpy(r, m, sizeof m);
}

static void mm(const double a[9], const double b[9], double c[9]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      c[i + 3 * j] = 0;
      for (int k = 0; k < 3; k++) c[i + 3 * j] += a[i + 3 * k] * b[k + 3 * j];
    }
}

static void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* add a body of mass m, centre g, inertia jg about g (bus frame) to the sums */
static void add(double m, const double g[3], const double jg[9], double *M, double S[3], double JO[9]) {
  double gg = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  for (int i = 0; i < 3; i++) {
    S[i] += m * g[i];
    for (int j = 0; j < 3; j++) JO[i + 3 * j] += jg[i + 3 * j] + m * (gg * (i == j) - g[i] * g[j]);
  }
  *M += m;
}

/* the composite inertia about the centre of mass c, bus frame (the oracle of item 1) */
static void composite(int wheel, double J[9], double c[3]) {
  double M = 0, S[3] = {0}, JO[9] = {0};
  double jb[9] = {300, 5, -3, 5, 250, 2, -3, 2, 200}, gb[3] = {0.05, -0.02, 0.1};
  add(400, gb, jb, &M, S, JO);
  double ex[3] = {1, 0, 0}, ez[3] = {0, 0, 1}, r1[9], r2[9], R[9], ja[9] = {12, 0.5, 0, 0.5, 2, 0.3, 0, 0.3, 11}, t[9], RT[9];
  rot(ex, 0.4, r1);
  rot(ez, 0.7, r2);
  mm(r1, r2, R);
  double ca[3] = {0.1, 1.5, 0}, ga[3];
  for (int i = 0; i < 3; i++) ga[i] = (double[]){0.5, 1.0, 0.2}[i] + R[i] * ca[0] + R[i + 3] * ca[1] + R[i + 6] * ca[2];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) RT[i + 3 * j] = R[j + 3 * i];
  mm(R, ja, t);
  double jar[9];
  mm(t, RT, jar);
  add(30, ga, jar, &M, S, JO);
  if (wheel) {
    double u[3] = {0.6, 0, 0.8}, gw[3] = {0.3, 0.2, -0.4}, jw[9];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) jw[i + 3 * j] = 0.03 * ((i == j) - u[i] * u[j]) + 0.05 * u[i] * u[j];
    add(5, gw, jw, &M, S, JO);
  }
  for (int i = 0; i < 3; i++) c[i] = S[i] / M;
  double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) J[i + 3 * j] = JO[i + 3 * j] - M * (cc * (i == j) - c[i] * c[j]);
}

static void dcm(const double q[4], double a[9]) { /* body -> inertial, scalar first */
  double q0 = q[0], q1 = q[1], q2 = q[2], q3 = q[3];
  double m[9] = {1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 + q0 * q3), 2 * (q1 * q3 - q0 * q2),
                 2 * (q1 * q2 - q0 * q3),     1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 + q0 * q1),
                 2 * (q1 * q3 + q0 * q2),     2 * (q2 * q3 - q0 * q1),     1 - 2 * (q1 * q1 + q2 * q2)};
  memcpy(a, m, sizeof m);
}

static titop_sim *make(const char *text) {
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "env.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 0, NULL, NULL, &sim) < 0) fail_msg("%s", titop_errmsg());
  titop_spec_free(spec);
  return sim;
}

static const double QS[6][4] = {{1, 0, 0, 0}, {0.9, 0.1, -0.3, 0.2}, {0.2, 0.7, 0.1, -0.6},
                                {-0.4, 0.3, 0.8, 0.1}, {0.5, -0.5, 0.5, 0.5}, {0.1, 0.2, 0.3, 0.9}};
static const double TS[6] = {0.0, 100.0, 1234.5, 3000.0, 4500.0, 6100.0};

static void test_gg_and_srp_formula(void **state) {
  (void)state;
  titop_sim *sim = make(SPEC_FULL);
  const double sun[3] = {0.3, -0.5, 0.8};
  assert_int_equal(titop_sim_set_sun(sim, sun), TITOP_OK);
  double J[9], c[3];
  composite(1, J, c);
  const double n = sqrt(3.986004418e14 / pow(6378137.0 + 700e3, 3)), inc = 98.0 * acos(-1.0) / 180.0, raan = 0.3;
  const double P = 1361.0 / 299792458.0, d[3] = {0.1, 0.2, 0.3}, sn = sqrt(0.09 + 0.25 + 0.64);
  size_t nx;
  titop_sim_dims(sim, &nx, NULL, NULL);
  double *x = calloc(nx, sizeof *x), f[6], eg = 0.0, es = 0.0;
  for (int k = 0; k < 6; k++) {
    titop_sim_get_state(sim, nx, x);
    double qn = sqrt(QS[k][0] * QS[k][0] + QS[k][1] * QS[k][1] + QS[k][2] * QS[k][2] + QS[k][3] * QS[k][3]), q[4], A[9];
    for (int i = 0; i < 4; i++) q[i] = x[3 + i] = QS[k][i] / qn;
    dcm(q, A);
    double t = TS[k], u = n * t;
    double rN[3] = {cos(raan) * cos(u) - sin(raan) * cos(inc) * sin(u), sin(raan) * cos(u) + cos(raan) * cos(inc) * sin(u),
                    sin(inc) * sin(u)};
    double rb[3], Jr[3], L[3], FN[3], Fb[3], cd[3], M[3];
    for (int i = 0; i < 3; i++) rb[i] = A[3 * i] * rN[0] + A[3 * i + 1] * rN[1] + A[3 * i + 2] * rN[2];
    for (int i = 0; i < 3; i++) Jr[i] = J[i] * rb[0] + J[i + 3] * rb[1] + J[i + 6] * rb[2];
    cross(rb, Jr, L);
    for (int i = 0; i < 3; i++) L[i] *= 3 * n * n;
    for (int i = 0; i < 3; i++) FN[i] = -P * 1.3 * 20 * sun[i] / sn;
    for (int i = 0; i < 3; i++) Fb[i] = A[3 * i] * FN[0] + A[3 * i + 1] * FN[1] + A[3 * i + 2] * FN[2];
    for (int i = 0; i < 3; i++) cd[i] = c[i] + d[i];
    cross(cd, Fb, M);
    /* gravity gradient alone, then SRP alone */
    assert_int_equal(titop_sim_set_effects(sim, TITOP_SIM_EFFECT_GRAVITY_GRADIENT), TITOP_OK);
    assert_int_equal(titop_sim_env_wrench(sim, t, x, f), TITOP_OK);
    double ln = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
    for (int i = 0; i < 3; i++) eg = fmax(eg, fmax(fabs(f[3 + i] - L[i]), fabs(f[i])) / ln);
    assert_int_equal(titop_sim_set_effects(sim, TITOP_SIM_EFFECT_SRP), TITOP_OK);
    assert_int_equal(titop_sim_env_wrench(sim, t, x, f), TITOP_OK);
    double mn = sqrt(M[0] * M[0] + M[1] * M[1] + M[2] * M[2]), fn = sqrt(Fb[0] * Fb[0] + Fb[1] * Fb[1] + Fb[2] * Fb[2]);
    for (int i = 0; i < 3; i++) es = fmax(es, fmax(fabs(f[i] - Fb[i]) / fn, fabs(f[3 + i] - M[i]) / mn));
    if (k == 1) print_message("attitude 1, t = %g s: L_GG = [%.6e %.6e %.6e] N m, SRP M = [%.6e %.6e %.6e] N m\n", t, L[0], L[1], L[2], M[0], M[1], M[2]);
  }
  assert_int_equal(titop_sim_set_effects(sim, 0), TITOP_OK);
  assert_int_equal(titop_sim_env_wrench(sim, 100.0, x, f), TITOP_OK);
  for (int i = 0; i < 6; i++) assert_true(f[i] == 0.0);
  print_message("gravity gradient vs 3 n^2 r x (J_c r): %.2e; SRP vs (c + d) x F: %.2e (relative, 6 attitudes)\n", eg, es);
  assert_true(eg < 1e-12);
  assert_true(es < 1e-12);
  free(x);
  titop_sim_free(sim);
}

static void test_gg_dynamics(void **state) {
  (void)state;
  titop_sim *sim = make(SPEC_RIGID);
  assert_int_equal(titop_sim_set_effects(sim, TITOP_SIM_EFFECT_GRAVITY_GRADIENT), TITOP_OK);
  double J[9], c[3];
  composite(0, J, c);
  size_t nx, iw;
  titop_sim_dims(sim, &nx, NULL, NULL);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_STATE, "bus.wx", &iw), TITOP_OK);
  double *x = calloc(nx, sizeof *x), *dx = calloc(nx, sizeof *dx), f[6], worst = 0.0;
  for (int k = 1; k < 6; k++) {
    titop_sim_get_state(sim, nx, x);
    for (int i = 0; i < 4; i++) x[3 + i] = QS[k][i];
    double qn = sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
    for (int i = 0; i < 4; i++) x[3 + i] /= qn;
    assert_int_equal(titop_sim_deriv(sim, TS[k], x, NULL, dx), TITOP_OK);
    assert_int_equal(titop_sim_env_wrench(sim, TS[k], x, f), TITOP_OK);
    const double *al = dx + iw;
    double Ja[3], ln = sqrt(f[3] * f[3] + f[4] * f[4] + f[5] * f[5]);
    for (int i = 0; i < 3; i++) Ja[i] = J[i] * al[0] + J[i + 3] * al[1] + J[i + 6] * al[2];
    for (int i = 0; i < 3; i++) worst = fmax(worst, fabs(Ja[i] - f[3 + i]) / ln);
  }
  print_message("rigid spacecraft at rest: J_c w' = L_GG to %.2e\n", worst);
  assert_true(worst < 1e-12);
  free(x);
  free(dx);
  titop_sim_free(sim);
}

/* the largest relative departure of the Jacobi integral over one orbit, RK4 at step h */
static double jacobi_drift(double h, double *dT) {
  titop_sim *sim = make(SPEC_RIGID);
  assert_int_equal(titop_sim_set_effects(sim, TITOP_SIM_EFFECT_GRAVITY_GRADIENT), TITOP_OK);
  double J[9], c[3];
  composite(0, J, c);
  const double n = sqrt(3.986004418e14 / pow(6378137.0 + 700e3, 3)), inc = 98.0 * acos(-1.0) / 180.0, raan = 0.3;
  const double hN[3] = {sin(raan) * sin(inc), -cos(raan) * sin(inc), cos(inc)}; /* R3(raan) R1(inc) [0 0 1] */
  size_t nx, iw;
  titop_sim_dims(sim, &nx, NULL, NULL);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_STATE, "bus.wx", &iw), TITOP_OK);
  double *x = calloc(nx, sizeof *x), inv[8];
  titop_sim_get_state(sim, nx, x);
  x[iw] = 0.01;
  x[iw + 1] = -0.02;
  x[iw + 2] = 0.015;
  assert_int_equal(titop_sim_set_state(sim, nx, x), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, h, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(sim, 100.0), TITOP_OK);
  const double T = 6000.0;
  assert_int_equal(titop_sim_run(sim, T), TITOP_OK);
  const double *hx, *ht;
  size_t nr, ns, n1;
  titop_sim_history(sim, TITOP_SIM_STATES, &hx, &nr, &ns);
  titop_sim_history(sim, TITOP_SIM_TIME, &ht, &n1, &ns);
  double C0 = 0.0, T0 = 0.0, dC = 0.0;
  *dT = 0.0;
  for (size_t k = 0; k < ns; k++) {
    const double *xk = hx + nr * k;
    titop_sim_invariants(sim, ht[k], xk, inv);
    double A[9], u = n * ht[k], rb[3], Jr[3];
    double rN[3] = {cos(raan) * cos(u) - sin(raan) * cos(inc) * sin(u), sin(raan) * cos(u) + cos(raan) * cos(inc) * sin(u),
                    sin(inc) * sin(u)};
    dcm(xk + 3, A);
    for (int i = 0; i < 3; i++) rb[i] = A[3 * i] * rN[0] + A[3 * i + 1] * rN[1] + A[3 * i + 2] * rN[2];
    for (int i = 0; i < 3; i++) Jr[i] = J[i] * rb[0] + J[i + 3] * rb[1] + J[i + 6] * rb[2];
    double V = 1.5 * n * n * (rb[0] * Jr[0] + rb[1] * Jr[1] + rb[2] * Jr[2]);
    double C = inv[0] + V - n * (hN[0] * inv[2] + hN[1] * inv[3] + hN[2] * inv[4]);
    if (k == 0) {
      C0 = C;
      T0 = inv[0];
    }
    dC = fmax(dC, fabs(C - C0) / fabs(C0));
    *dT = fmax(*dT, fabs(inv[0] - T0) / T0);
  }
  free(x);
  titop_sim_free(sim);
  return dC;
}

static void test_gg_jacobi(void **state) {
  (void)state;
  double dT, d1 = jacobi_drift(0.5, &dT), d2 = jacobi_drift(0.25, &dT);
  print_message("gravity gradient, one orbit (6000 s): Jacobi integral %.2e (RK4 0.5 s), %.2e (0.25 s), ratio %.1f; "
                "kinetic energy varies %.2e\n", d1, d2, d1 / d2, dT);
  assert_true(d2 < 1e-9);
  assert_true(d1 / d2 > 12.0 && d1 / d2 < 20.0); /* RK4's order: the exact motion conserves C */
  assert_true(dT > 1e-4); /* the torque does work: the check is not empty */
}

static void test_env_errors(void **state) {
  (void)state;
  const char *text = BODIES "], \"simulation\": {\"environment\": {\"gravity_gradient\": true}}}";
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "env.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *sim = NULL;
  assert_int_equal(titop_sim_new(spec, 0, NULL, NULL, &sim), TITOP_E_SPEC);
  assert_non_null(strstr(titop_errmsg(), "orbit"));
  titop_spec_free(spec);
  sim = make(SPEC_RIGID);
  const double z[3] = {0, 0, 0}, bad[3] = {NAN, 0, 0};
  assert_int_equal(titop_sim_set_sun(sim, z), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "dir"));
  assert_int_equal(titop_sim_set_sun(sim, bad), TITOP_E_NONFINITE);
  assert_int_equal(titop_sim_set_sun(NULL, z), TITOP_E_NULL);
  double f[6];
  assert_int_equal(titop_sim_env_wrench(sim, 0.0, NULL, f), TITOP_E_NULL);
  assert_non_null(strstr(titop_errmsg(), "x"));
  titop_sim_free(sim);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_gg_and_srp_formula),
      cmocka_unit_test(test_gg_dynamics),
      cmocka_unit_test(test_gg_jacobi),
      cmocka_unit_test(test_env_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
