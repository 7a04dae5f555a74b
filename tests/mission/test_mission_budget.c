/* test_mission_budget.c -- the frequency-domain pointing budget (titop_mission_budget, docs/mission.md
 * section 5.6) against independent oracles.
 *
 * The spacecraft: a rigid bus (J = diag(300, 250, 200) kg m^2) with four wheels in a pyramid (tilt
 * atan(sqrt 2), rotors 0.05 kg m^2 at rest), twelve thrusters, a star tracker mounted 0.5 rad about
 * y with one noise source, NEA sigma = 1e-5 rad on every sensor axis sampled at 10 Hz (so the body
 * axes see independent noise of the same intensity q = sigma^2 T, T = 0.1 s), and an ideal gyro.
 * The wheel phase runs the PID w_c = 0.3 rad/s, zeta = 0.8, T_i = 40 s at ts = 0.1 s. Per body axis
 * a the loop is, with jr = J_aa / J_eff,a (J_eff = J_aa - the free rotors' share, as test_mission_run.c),
 * x = [theta, omega, xi, p] and v = k_p (theta + n) + k_d omega + k_i xi:
 *     theta' = omega, omega' = -jr (2 p - v), xi' = theta + n, p' = (2 / tau) (v - p), tau = ts / 2
 * (the law's torque through the first-order Pade approximant (1 - s tau/2)/(1 + s tau/2) of the
 * hold's delay, realised as 2 p - v). Oracles:
 *  1. Lyapunov: the APE variance of axis a is X_00 of A X + X A^T + q B B^T = 0, solved here by the
 *     Kronecker form (I (x) A + A (x) I) vec X = -q vec(B B^T) with LAPACK dgesv (no titop);
 *     the value is n_P(0.95) sigma of the worst axis, n_P from erf by bisection.
 *  2. Time domain: the same linear loop driven by the held noise n_k (what the simulator feeds the
 *     law), discretised exactly (x_{k+1} = Phi x_k + Gamma n_k, [Phi Gamma] from the exponential of
 *     [A B; 0 0] T by scaling and squaring), 4e5 samples of axis x; the mean squares of its APE,
 *     RPE[pooled] (windowed RMS, dt = 2 s) and PDE (dt = 2 s, dts = 5 s) series (titop_metrics_series)
 *     against the budget's variances within 5 batch-means standard errors (20 batches).
 *  3. A LOS requirement on a spacecraft without a telescope is not evaluated; bad arguments. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <lapacke.h>

#include "../metrics/mt_util.h"
#include "testutil.h"
#include "titop/mission.h"
#include "titop/titop.h"

#define IA 0.05    /* rotor axial inertia */
#define PI 3.14159265358979323846
#define TS 0.1     /* controller and star tracker period */
#define NEA 1e-5   /* rad */
#define WC 0.3
#define ZETA 0.8
#define TI 40.0

static const double THR[12][6] = {
    {-1.0, 1.1, 0, 1, 0, 0},   {-1.0, -1.1, 0, 1, 0, 0},  {1.0, 1.1, 0, -1, 0, 0},  {1.0, -1.1, 0, -1, 0, 0},
    {0, -1.1, 1.4, 0, 1, 0},   {0, -1.1, -1.4, 0, 1, 0},  {0, 1.1, 1.4, 0, -1, 0},  {0, 1.1, -1.4, 0, -1, 0},
    {1.0, 0, -1.4, 0, 0, 1},   {-1.0, 0, -1.4, 0, 0, 1},  {1.0, 0, 1.4, 0, 0, -1},  {-1.0, 0, 1.4, 0, 0, -1}};

static char *spec_text(void) {
  static char buf[16384];
  char *p = buf;
  double b = atan(sqrt(2.0));
  p += sprintf(p, "{\"titop\": 1, \"bodies\": [\n {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 500, "
                  "\"inertia\": [300, 250, 200], \"ports\": {");
  for (int k = 0; k < 4; k++) {
    double az = (45.0 + 90.0 * k) * PI / 180.0;
    p += sprintf(p, "%s\"w%d\": [%.17g, %.17g, 0.1]", k ? ", " : "", k + 1, 0.4 * cos(az), 0.4 * sin(az));
  }
  p += sprintf(p, "}}");
  for (int k = 0; k < 4; k++) {
    double az = (45.0 + 90.0 * k) * PI / 180.0;
    p += sprintf(p, ",\n {\"name\": \"rw%d\", \"type\": \"wheel\", \"parent\": \"bus\", \"port\": \"w%d\", "
                    "\"axis\": [%.17g, %.17g, %.17g], \"mass\": 5, \"axial_inertia\": 0.05, \"transverse_inertia\": 0.03, "
                    "\"speed\": 0}", k + 1, k + 1, sin(b) * cos(az), sin(b) * sin(az), cos(b));
  }
  p += sprintf(p, "],\n \"sensors\": [{\"name\": \"STR\", \"type\": \"star_tracker\", \"body\": \"bus\", \"position\": "
                  "[0, 0, 0.5], \"orientation\": {\"axis\": [0, 1, 0], \"angle\": 0.5}, \"rate\": 10, "
                  "\"noise\": {\"nea\": %.17g}},\n"
                  "  {\"name\": \"GYR\", \"type\": \"gyro\", \"body\": \"bus\", \"position\": [0, 0, 0]}],\n"
                  " \"thrusters\": [", NEA);
  for (int j = 0; j < 12; j++)
    p += sprintf(p, "%s{\"name\": \"THR%d\", \"body\": \"bus\", \"position\": [%g, %g, %g], \"direction\": [%g, %g, %g]}",
                 j ? ", " : "", j + 1, THR[j][0], THR[j][1], THR[j][2], THR[j][3], THR[j][4], THR[j][5]);
  p += sprintf(p, "],\n \"simulation\": {\"step\": 0.01, \"controllers\": {"
                  "\"thr\": {\"type\": \"pid\", \"rate\": 10, \"bandwidth\": 0.2, \"damping\": 0.7},"
                  "\"rw\": {\"type\": \"pid\", \"rate\": 10, \"bandwidth\": %g, \"damping\": %g, \"integrator_time\": %g}}}}\n",
               WC, ZETA, TI);
  return buf;
}

static const char *SCENARIO =
    "{\"titop_scenario\": 1, \"duration\": 100, \"slew\": {\"axis\": [1, 0, 0], \"angle\": 0, \"omega\": 0},\n"
    " \"phases\": [{\"name\": \"a\", \"controller\": \"thr\", \"sensors\": [\"STR\", \"GYR\"], \"actuators\": [\"THR*\"],"
    " \"min_duration\": 1, \"max_duration\": 1},\n"
    "  {\"name\": \"b\", \"controller\": \"rw\", \"sensors\": [\"STR\", \"GYR\"], \"actuators\": [\"rw?.Tm\"]}],\n"
    " \"requirements\": [\n"
    "  {\"name\": \"APE\", \"phase\": \"b\", \"index\": \"APE\", \"signal\": \"attitude\", \"axes\": [\"x\", \"y\", \"z\"],"
    " \"bound\": 1e-4, \"probability\": 0.95, \"start\": 1},\n"
    "  {\"name\": \"RPE\", \"phase\": \"b\", \"index\": \"RPE\", \"rpe\": \"pooled\", \"dt\": 2, \"signal\": \"attitude\","
    " \"axes\": [\"x\"], \"bound\": 1e-4, \"probability\": 0.95, \"start\": 1},\n"
    "  {\"name\": \"PDE\", \"phase\": \"b\", \"index\": \"PDE\", \"dt\": 2, \"dts\": 5, \"signal\": \"attitude\","
    " \"axes\": [\"x\"], \"bound\": 1e-4, \"probability\": 0.95, \"start\": 1},\n"
    "  {\"name\": \"LOS\", \"phase\": \"b\", \"index\": \"APE\", \"signal\": \"los\", \"axes\": [\"los\"],"
    " \"bound\": 1e-4, \"probability\": 0.95, \"start\": 1}]}\n";

typedef struct fixture {
  titop_spec *spec;
  titop_scenario *sc;
  titop_mission *m;
  titop_mission_budget_entry e[8];
  size_t n;
  double jr[3];
} fixture;

static fixture F;

static int setup(void **state) {
  (void)state;
  const char *s = spec_text();
  if (titop_spec_read_string(s, strlen(s), "budget.json", &F.spec) < 0 ||
      titop_scenario_read_string(SCENARIO, strlen(SCENARIO), "scenario.json", &F.sc) < 0 ||
      titop_mission_new(F.spec, F.sc, 0, NULL, NULL, &F.m) < 0) {
    fprintf(stderr, "%s\n", titop_errmsg());
    return -1;
  }
  titop_status st = titop_mission_budget(F.m, F.spec, 0, 1, 8, F.e, &F.n);
  if (st < 0) {
    fprintf(stderr, "%s\n", titop_errmsg());
    return -1;
  }
  titop_mission_design d;
  titop_mission_get_design(F.m, &d);
  double b = atan(sqrt(2.0)), sb2 = sin(b) * sin(b), ieff[3] = {2.0 * IA * sb2, 2.0 * IA * sb2, 4.0 * IA * (1.0 - sb2)};
  for (int a = 0; a < 3; a++) F.jr[a] = d.J[a + 3 * a] / (d.J[a + 3 * a] - ieff[a]);
  return 0;
}

static int teardown(void **state) {
  (void)state;
  titop_mission_free(F.m);
  titop_scenario_free(F.sc);
  titop_spec_free(F.spec);
  return 0;
}

/* The closed-form loop of one axis: A (4 x 4) and B (4), column-major. */
static void loop(double jr, double *A, double *B) {
  double kp = WC * WC, kd = 2.0 * ZETA * WC, ki = kp / TI, tau = TS / 2.0, g = 2.0 / tau;
  memset(A, 0, 16 * sizeof *A);
  A[0 + 4 * 1] = 1.0;                                                                   /* theta' */
  A[1 + 4 * 0] = jr * kp, A[1 + 4 * 1] = jr * kd, A[1 + 4 * 2] = jr * ki, A[1 + 4 * 3] = -2.0 * jr; /* omega' */
  A[2 + 4 * 0] = 1.0;                                                                   /* xi' */
  A[3 + 4 * 0] = g * kp, A[3 + 4 * 1] = g * kd, A[3 + 4 * 2] = g * ki, A[3 + 4 * 3] = -g; /* p' */
  B[0] = 0.0, B[1] = jr * kp, B[2] = 1.0, B[3] = g * kp;
}

/* X_00 of A X + X A^T + q B B^T = 0 by the Kronecker form. */
static double lyap00(const double *A, const double *B, double q) {
  double K[256] = {0}, r[16];
  lapack_int piv[16];
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      r[i + 4 * j] = -q * B[i] * B[j];
      for (int k = 0; k < 4; k++) { /* vec(A X) = (I (x) A) vec X, vec(X A^T) = (A (x) I) vec X */
        K[(i + 4 * j) + 16 * (k + 4 * j)] += A[i + 4 * k];
        K[(i + 4 * j) + 16 * (i + 4 * k)] += A[j + 4 * k];
      }
    }
  assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, 16, 1, K, 16, piv, r, 16), 0);
  return r[0];
}

static double gauss_factor_oracle(double p) { /* erf(x / sqrt 2) = p by bisection */
  double a = 0.0, b = 10.0;
  for (int i = 0; i < 200; i++) {
    double c = 0.5 * (a + b);
    if (erf(c / sqrt(2.0)) < p) a = c;
    else b = c;
  }
  return 0.5 * (a + b);
}

static void test_lyapunov(void **state) {
  (void)state;
  assert_int_equal(F.n, 4); /* the wheel phase's four requirements, nominal only */
  const titop_mission_budget_entry *e = &F.e[0];
  assert_true(e->req == 0 && e->phase == 1 && e->sample == 0 && e->stable && e->evaluated);
  double worst = 0.0, smax = 0.0;
  size_t amax = 0;
  for (int a = 0; a < 3; a++) {
    double A[16], B[4];
    loop(F.jr[a], A, B);
    double s = sqrt(lyap00(A, B, NEA * NEA * TS));
    double rel = fabs(e->sigma[a] - s) / s;
    printf("axis %d: APE sigma %.12e rad (Lyapunov %.12e), relative %.2e\n", a, e->sigma[a], s, rel);
    worst = fmax(worst, rel);
    if (s > smax) smax = s, amax = (size_t)a;
  }
  double np = gauss_factor_oracle(0.95);
  printf("APE(95 %%) %.12e rad = %.6f sigma (n_P oracle %.12f), worst axis %zu, relative error estimate %.1e\n",
         e->value, e->factor, np, e->worst_axis, e->relerr);
  assert_true(worst < 1e-6);
  assert_true(fabs(e->factor - np) < 1e-12);
  assert_int_equal(e->worst_axis, amax);
  assert_true(fabs(e->value - np * smax) < 1e-6 * np * smax);
  assert_true(e->bound == 1e-4 && e->relerr < 1e-5);
}

/* exp(M) of a 5 x 5 matrix by scaling and squaring with a 24-term Taylor series. */
static void expm5(const double *M, double *E) {
  double nrm = 0.0, S[25], T[25], P[25];
  for (int i = 0; i < 25; i++) nrm = fmax(nrm, fabs(M[i]));
  int sq = 0;
  while (nrm * 5.0 > 0.25) nrm *= 0.5, sq++;
  for (int i = 0; i < 25; i++) S[i] = M[i] * ldexp(1.0, -sq), T[i] = (i % 6 == 0), E[i] = T[i];
  for (int k = 1; k <= 24; k++) {
    for (int i = 0; i < 5; i++)
      for (int j = 0; j < 5; j++) {
        double v = 0.0;
        for (int l = 0; l < 5; l++) v += T[i + 5 * l] * S[l + 5 * j];
        P[i + 5 * j] = v / k;
      }
    for (int i = 0; i < 25; i++) T[i] = P[i], E[i] += P[i];
  }
  for (int s = 0; s < sq; s++) {
    for (int i = 0; i < 5; i++)
      for (int j = 0; j < 5; j++) {
        double v = 0.0;
        for (int l = 0; l < 5; l++) v += E[i + 5 * l] * E[l + 5 * j];
        P[i + 5 * j] = v;
      }
    memcpy(E, P, sizeof P);
  }
}

/* The mean square of x[0..n-1] and its batch-means standard error. */
static void msq(size_t n, const double *x, double *m, double *se) {
  double *y = malloc(n * sizeof *y), s = 0.0;
  for (size_t i = 0; i < n; i++) y[i] = x[i] * x[i], s += y[i];
  *m = s / (double)n;
  *se = mt_batch_se(n, y, 20);
  free(y);
}

static void test_time_domain(void **state) {
  (void)state;
  enum { NS = 400000 };
  double A[16], B[4], M[25] = {0}, E[25];
  loop(F.jr[0], A, B);
  for (int i = 0; i < 4; i++) {
    for (int j = 0; j < 4; j++) M[i + 5 * j] = A[i + 4 * j] * TS;
    M[i + 5 * 4] = B[i] * TS;
  }
  expm5(M, E); /* [Phi Gamma; 0 1] */
  double *n = malloc(NS * sizeof *n), *th = malloc(NS * sizeof *th), *ser = malloc(NS * sizeof *ser), x[4] = {0};
  mt_white(2026, 9, NS, NEA, n);
  for (size_t k = 0; k < 2000; k++) { /* reach the stationary state (200 s: 40 times the slowest time constant) */
    double y[4];
    for (int i = 0; i < 4; i++) y[i] = E[i + 5 * 0] * x[0] + E[i + 5 * 1] * x[1] + E[i + 5 * 2] * x[2] + E[i + 5 * 3] * x[3] + E[i + 5 * 4] * n[k];
    memcpy(x, y, sizeof x);
  }
  mt_white(2026, 10, NS, NEA, n);
  for (size_t k = 0; k < NS; k++) {
    double y[4];
    th[k] = x[0];
    for (int i = 0; i < 4; i++) y[i] = E[i + 5 * 0] * x[0] + E[i + 5 * 1] * x[1] + E[i + 5 * 2] * x[2] + E[i + 5 * 3] * x[3] + E[i + 5 * 4] * n[k];
    memcpy(x, y, sizeof x);
  }
  static const char *const lab[3] = {"APE", "RPE[pooled] dt 2 s", "PDE dt 2 s, dts 5 s"};
  for (int r = 0; r < 3; r++) {
    titop_metrics_spec s = r == 0   ? mt_spec(TITOP_METRICS_APE, TITOP_METRICS_RPE_POOLED, 1, 1, TS)
                           : r == 1 ? mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_POOLED, 2, 2, TS)
                                    : mt_spec(TITOP_METRICS_PDE, TITOP_METRICS_RPE_POOLED, 2, 5, TS);
    size_t len;
    OK(titop_metrics_series_len(&s, NS, &len));
    OK(titop_metrics_series(&s, NS, 1, th, ser));
    double m, se, v = F.e[r].sigma[0] * F.e[r].sigma[0];
    msq(len, ser, &m, &se);
    printf("%-20s time domain %.6e +- %.1e rad^2 (%zu values), budget %.6e: %.2f standard errors\n", lab[r], m, se, len, v,
           fabs(m - v) / se);
    assert_true(F.e[r].evaluated && F.e[r].worst_axis == 0);
    assert_true(fabs(m - v) < 5.0 * se);
  }
  /* RPE[pooled] is a windowed RMS: the value is sigma itself; PDE n_P sigma */
  assert_true(F.e[1].factor == 1.0 && F.e[1].value == F.e[1].sigma[0]);
  assert_true(fabs(F.e[2].factor - gauss_factor_oracle(0.95)) < 1e-12);
  free(n), free(th), free(ser);
}

static void test_not_evaluated_and_errors(void **state) {
  (void)state;
  const titop_mission_budget_entry *e = &F.e[3]; /* LOS without a telescope */
  assert_true(e->req == 3 && !e->evaluated && isnan(e->value));
  titop_mission_budget_entry one;
  size_t n = 0;
  assert_int_equal(titop_mission_budget(F.m, F.spec, 0, 1, 1, &one, &n), TITOP_OK); /* counted beyond cap */
  assert_int_equal(n, 4);
  assert_true(one.req == 0);
  EXPECT(titop_mission_budget(NULL, F.spec, 0, 1, 1, &one, &n), TITOP_E_NULL, "NULL");
  EXPECT(titop_mission_budget(F.m, F.spec, 0, 1, 1, NULL, &n), TITOP_E_NULL, "NULL");
  EXPECT(titop_mission_budget(F.m, NULL, 0, 1, 1, &one, &n), TITOP_E_NULL, "NULL");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lyapunov),
      cmocka_unit_test(test_time_domain),
      cmocka_unit_test(test_not_evaluated_and_errors),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
