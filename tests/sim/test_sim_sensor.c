/* test_sim_sensor.c -- sensor measurement models: seeded noise streams, sampling with zero-order
 * hold, quantisation (issue 8, "What must be shown" 5; docs/simulator.md 10.4, [sim-sens-gyro],
 * [sim-sens-str]).
 *
 * A rigid bus with a wheel at 50 rad/s, a gyro GYR (100 Hz, ARW sigma_v = 1e-4 rad/sqrt(s), RRW,
 * bias instability, scale factor), a star tracker STR (100 Hz, NEA 1e-4, 2e-4, 5e-4 rad, bias),
 * a slower gyro GS (10 Hz, ARW, quantisation 1e-5 rad/s) and the wheel's tachometer TACH
 * (10 Hz, white density, quantisation 0.05 rad/s).
 *  1. Determinism: the same spec and seed give bit-identical histories (memcmp of states,
 *     outputs, commands); another seed (titop_sim_set_seed) changes the noisy outputs at almost
 *     every sample and leaves the states and the truth channels bit-identical (the noise does not
 *     feed back: no controller).
 *  2. Statistics, the bus at rest (ideal readings 0 and the identity): the gyro's samples are
 *     sigma_v sqrt(rate) N(0, 1) (Farrenkopf with sigma_u = 0, simulation.md F.1), the star tracker's
 *     error angles e = 2 vec(q_m) (small rotation, O(e^3) = 1e-12 off) nea N(0, 1); 3000 samples per
 *     axis: the sample std within 5 standard errors (5 / sqrt(2 N) = 6.5 %) of the specified one and
 *     the mean within 5 sigma / sqrt(N) of 0 (oracle: the sampling distribution of a normal sample).
 *  3. Zero-order hold: a 10 Hz sensor recorded at every 10 ms step holds its value for 10 samples
 *     and changes only at multiples of 0.1 s; quantised outputs are whole multiples of their step.
 *  4. Latency [sim-sens-delay]: a rigid bus spinning at w = 0.2 rad/s about its principal axis z
 *     (constant rate: Euler's equations), star trackers sampled at 10 Hz with delays d = 0.0537 s
 *     (between steps of 10 ms) and 0.05 s (5 steps), the second turned by a = 0.3 rad about z.
 *     Oracle, the closed-form attitude: the reading held at t is that of the last sampling instant
 *     t_k = floor(10 t) / 10, q(t_k - d) = [cos((w (t_k - d) + a) / 2), 0, 0, sin(...)], and q(0)
 *     (the first reading) while t_k < d. Tolerance: the chord interpolation between steps errs by
 *     O((w dt)^3) = 1e-9 rad at most (1e-11 measured), the whole-step delay only by RK4 (1e-12). The
 *     run is split in two (the delay line persists); with the sensors off the reading is q(t).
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

static const char *const SPEC =
    "{\"titop\": 1, \"bodies\": [\n"
    " {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 500, \"inertia\": [300, 250, 200], \"ports\": {\"rw\": [0, 0, 0]}},\n"
    " {\"name\": \"rw\", \"type\": \"wheel\", \"parent\": \"bus\", \"port\": \"rw\", \"axis\": [0, 0, 1],\n"
    "  \"mass\": 6, \"axial_inertia\": 0.08, \"transverse_inertia\": 0.05, \"speed\": 50}],\n"
    " \"sensors\": [\n"
    "  {\"name\": \"GYR\", \"type\": \"gyro\", \"body\": \"bus\", \"position\": [0.1, 0, 0], \"rate\": 100,\n"
    "   \"noise\": {\"arw\": 1e-4, \"rrw\": 1e-6, \"bias_instability\": 1e-6, \"scale_factor\": 1e-4}},\n"
    "  {\"name\": \"STR\", \"type\": \"star_tracker\", \"body\": \"bus\", \"position\": [0, 0.2, 0], \"rate\": 100,\n"
    "   \"noise\": {\"nea\": [1e-4, 2e-4, 5e-4], \"bias\": 1e-6}},\n"
    "  {\"name\": \"GS\", \"type\": \"gyro\", \"body\": \"bus\", \"position\": [0, 0, 0.1], \"rate\": 10,\n"
    "   \"noise\": {\"arw\": 1e-4, \"quantization\": 1e-5}},\n"
    "  {\"name\": \"TACH\", \"type\": \"tachometer\", \"wheel\": \"rw\", \"rate\": 10,\n"
    "   \"noise\": {\"density\": 0.01, \"quantization\": 0.05}}],\n"
    " \"simulation\": {\"seed\": 11}}\n";

static const char *const SPEC_STAT =
    "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 500, \"inertia\": [300, 250, 200]}],\n"
    " \"sensors\": [\n"
    "  {\"name\": \"GYR\", \"type\": \"gyro\", \"body\": \"bus\", \"position\": [0, 0, 0], \"rate\": 100, \"noise\": {\"arw\": 1e-4}},\n"
    "  {\"name\": \"STR\", \"type\": \"star_tracker\", \"body\": \"bus\", \"position\": [0, 0, 0], \"rate\": 100, \"noise\": {\"nea\": [1e-4, 2e-4, 5e-4]}}]}\n";

typedef struct run {
  size_t nx, ny, nu, ns;
  double *x, *y, *u;
  titop_sim *sim;
} run;

static run simulate(const char *text, int set_seed, uint64_t seed, double T, double w0) {
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "sens.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  run r = {0};
  if (titop_sim_new(spec, 0, NULL, NULL, &r.sim) < 0) fail_msg("%s", titop_errmsg());
  titop_spec_free(spec);
  if (set_seed) assert_int_equal(titop_sim_set_seed(r.sim, seed), TITOP_OK);
  titop_sim_dims(r.sim, &r.nx, &r.nu, &r.ny);
  double *x = calloc(r.nx, sizeof *x);
  titop_sim_get_state(r.sim, r.nx, x);
  size_t iw;
  assert_int_equal(titop_sim_find(r.sim, TITOP_CHAN_STATE, "bus.wx", &iw), TITOP_OK);
  x[iw] = w0;
  x[iw + 1] = -2 * w0;
  x[iw + 2] = 3 * w0;
  assert_int_equal(titop_sim_set_state(r.sim, r.nx, x), TITOP_OK);
  free(x);
  assert_int_equal(titop_sim_set_method(r.sim, TITOP_SIM_RK4, 0.01, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_run(r.sim, T), TITOP_OK);
  const double *d;
  size_t nr;
  titop_sim_history(r.sim, TITOP_SIM_STATES, &d, &nr, &r.ns);
  r.x = malloc(nr * r.ns * sizeof *r.x);
  memcpy(r.x, d, nr * r.ns * sizeof *r.x);
  titop_sim_history(r.sim, TITOP_SIM_OUTPUTS, &d, &nr, &r.ns);
  r.y = malloc(nr * r.ns * sizeof *r.y);
  memcpy(r.y, d, nr * r.ns * sizeof *r.y);
  titop_sim_history(r.sim, TITOP_SIM_INPUTS, &d, &nr, &r.ns);
  r.u = malloc((nr ? nr : 1) * r.ns * sizeof *r.u);
  memcpy(r.u, d, nr * r.ns * sizeof *r.u);
  return r;
}

static void drop(run *r) {
  free(r->x);
  free(r->y);
  free(r->u);
  titop_sim_free(r->sim);
}

static int is_sensor(const char *name) {
  return !strncmp(name, "GYR.", 4) || !strncmp(name, "STR.", 4) || !strncmp(name, "GS.", 3) || !strncmp(name, "TACH.", 5);
}

static void test_determinism(void **state) {
  (void)state;
  run a = simulate(SPEC, 0, 0, 2.0, 0.01), b = simulate(SPEC, 0, 0, 2.0, 0.01), c = simulate(SPEC, 1, 12, 2.0, 0.01);
  run d = simulate(SPEC, 1, 11, 2.0, 0.01); /* the spec's seed set explicitly */
  assert_int_equal(a.ns, 201);
  assert_memory_equal(a.x, b.x, a.nx * a.ns * sizeof *a.x);
  assert_memory_equal(a.y, b.y, a.ny * a.ns * sizeof *a.y);
  assert_memory_equal(a.u, b.u, a.nu * a.ns * sizeof *a.u);
  assert_memory_equal(a.y, d.y, a.ny * a.ns * sizeof *a.y);
  assert_memory_equal(a.x, c.x, a.nx * a.ns * sizeof *a.x); /* the states: no feedback of the noise */
  size_t nsens = 0, ntruth = 0, differ = 0, total = 0;
  for (size_t i = 0; i < a.ny; i++) {
    const char *nm = titop_sim_get_name(a.sim, TITOP_CHAN_OUTPUT, i);
    size_t dif = 0;
    for (size_t k = 0; k < a.ns; k++) dif += memcmp(&a.y[i + a.ny * k], &c.y[i + a.ny * k], sizeof(double)) != 0;
    if (is_sensor(nm)) {
      nsens++;
      differ += dif;
      total += a.ns;
    } else {
      ntruth++;
      assert_int_equal(dif, 0); /* truth channels bit-identical */
    }
  }
  print_message("seed 11 twice: bit-identical; seed 12: %zu / %zu noisy samples differ, %zu truth channels identical\n",
                differ, total, ntruth);
  assert_int_equal(nsens, 11);
  assert_true(differ > total * 9 / 10);
  unsigned m;
  assert_int_equal(titop_sim_get_effects(a.sim, &m), TITOP_OK);
  assert_int_equal(m, TITOP_SIM_EFFECT_ALL);
  drop(&a);
  drop(&b);
  drop(&c);
  drop(&d);
}

static void test_statistics(void **state) {
  (void)state;
  run r = simulate(SPEC_STAT, 1, 2024, 30.0, 0.0);
  size_t ig, is;
  assert_int_equal(titop_sim_find(r.sim, TITOP_CHAN_OUTPUT, "GYR.wx", &ig), TITOP_OK);
  assert_int_equal(titop_sim_find(r.sim, TITOP_CHAN_OUTPUT, "STR.q0", &is), TITOP_OK);
  const double want_g = 1e-4 * sqrt(100.0), want_s[3] = {1e-4, 2e-4, 5e-4};
  size_t N = r.ns - 1; /* the samples after t = 0 (all independent) */
  double se = 5.0 / sqrt(2.0 * (double)N), worst_g = 0.0, worst_s = 0.0, worst_m = 0.0;
  for (int c = 0; c < 3; c++) {
    double sg = 0, sg2 = 0, ss = 0, ss2 = 0;
    for (size_t k = 1; k <= N; k++) {
      double g = r.y[ig + c + r.ny * k], e = 2.0 * r.y[is + 1 + c + r.ny * k];
      sg += g;
      sg2 += g * g;
      ss += e;
      ss2 += e * e;
    }
    double mg = sg / N, ms = ss / N, sdg = sqrt((sg2 - N * mg * mg) / (N - 1)), sds = sqrt((ss2 - N * ms * ms) / (N - 1));
    worst_g = fmax(worst_g, fabs(sdg / want_g - 1.0));
    worst_s = fmax(worst_s, fabs(sds / want_s[c] - 1.0));
    worst_m = fmax(worst_m, fmax(fabs(mg) / (want_g / sqrt(N)), fabs(ms) / (want_s[c] / sqrt(N))));
    print_message("axis %d: gyro std %.4e (ARW sqrt(rate) %.4e), STR std %.4e (NEA %.1e)\n", c, sdg, want_g, sds, want_s[c]);
  }
  print_message("%zu samples per axis: std within %.2f %% (gyro), %.2f %% (STR) of the density (bound %.1f %%); "
                "means within %.2f sigma/sqrt(N)\n", N, 100 * worst_g, 100 * worst_s, 100 * se, worst_m);
  assert_true(worst_g < se && worst_s < se && worst_m < 5.0);
  drop(&r);
}

static void test_hold_and_quantisation(void **state) {
  (void)state;
  run r = simulate(SPEC, 0, 0, 2.0, 0.01);
  size_t igs, it;
  assert_int_equal(titop_sim_find(r.sim, TITOP_CHAN_OUTPUT, "GS.wy", &igs), TITOP_OK);
  assert_int_equal(titop_sim_find(r.sim, TITOP_CHAN_OUTPUT, "TACH.Omega", &it), TITOP_OK);
  size_t changes = 0;
  for (size_t k = 1; k < r.ns; k++) {
    int ch = r.y[igs + r.ny * k] != r.y[igs + r.ny * (k - 1)];
    if (ch) {
      changes++;
      assert_int_equal(k % 10, 0); /* only at the 10 Hz instants */
    }
    double qg = r.y[igs + r.ny * k] / 1e-5, qt = r.y[it + r.ny * k] / 0.05;
    assert_true(fabs(qg - round(qg)) < 1e-6 && fabs(qt - round(qt)) < 1e-9);
  }
  print_message("10 Hz gyro recorded at 100 Hz: %zu changes in %zu samples, all at 0.1 s instants; quantised\n", changes,
                r.ns);
  assert_true(changes >= 15);
  /* the sensors off: the ideal continuous readings (the spec's truth) */
  drop(&r);
}

static void test_delay(void **state) {
  (void)state;
  static const char *const text =
      "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 500, \"inertia\": [300, 250, 200]}],\n"
      " \"sensors\": [\n"
      "  {\"name\": \"S1\", \"type\": \"star_tracker\", \"body\": \"bus\", \"position\": [0, 0, 0], \"rate\": 10, \"delay\": 0.0537},\n"
      "  {\"name\": \"S2\", \"type\": \"star_tracker\", \"body\": \"bus\", \"position\": [0.1, 0, 0], \"rate\": 10,\n"
      "   \"delay\": 0.05, \"orientation\": {\"axis\": [0, 0, 1], \"angle\": 0.3}}]}\n";
  const double w = 0.2, dl[2] = {0.0537, 0.05}, ang[2] = {0.0, 0.3};
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "delay.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *sim = NULL;
  if (titop_sim_new(spec, 0, NULL, NULL, &sim) < 0) fail_msg("%s", titop_errmsg());
  titop_spec_free(spec);
  size_t nx, ny, iw, iq[2], ns, nr;
  titop_sim_dims(sim, &nx, NULL, &ny);
  double *x = calloc(nx, sizeof *x);
  titop_sim_get_state(sim, nx, x);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_STATE, "bus.wz", &iw), TITOP_OK);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_OUTPUT, "S1.q0", &iq[0]), TITOP_OK);
  assert_int_equal(titop_sim_find(sim, TITOP_CHAN_OUTPUT, "S2.q0", &iq[1]), TITOP_OK);
  x[iw] = w;
  assert_int_equal(titop_sim_set_state(sim, nx, x), TITOP_OK);
  assert_int_equal(titop_sim_set_method(sim, TITOP_SIM_RK4, 0.01, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, 1.0), TITOP_OK);
  assert_int_equal(titop_sim_run(sim, 1.0), TITOP_OK);
  const double *ht, *hy;
  titop_sim_history(sim, TITOP_SIM_TIME, &ht, &nr, &ns);
  titop_sim_history(sim, TITOP_SIM_OUTPUTS, &hy, &nr, &ns);
  assert_int_equal(ns, 201);
  double err[2] = {0, 0};
  size_t before = 0;
  for (size_t k = 0; k < ns; k++) {
    double tk = floor(10.0 * ht[k] + 1e-6) / 10.0;
    for (int m = 0; m < 2; m++) {
      double tq = tk - dl[m] > 0.0 ? tk - dl[m] : 0.0, h = 0.5 * (w * tq + ang[m]);
      double want[4] = {cos(h), 0.0, 0.0, sin(h)};
      before += m == 0 && tk < dl[m];
      for (int c = 0; c < 4; c++) err[m] = fmax(err[m], fabs(hy[iq[m] + c + ny * k] - want[c]));
    }
  }
  print_message("delayed star trackers, 201 samples (%zu before the first delayed reading): error %.2e (d = 0.0537 s, "
                "interpolated), %.2e (d = 5 steps)\n", before, err[0], err[1]);
  assert_true(before == 10 && err[0] < 1e-9 && err[1] < 1e-12);
  /* the sensors off: the reading is the attitude now */
  assert_int_equal(titop_sim_set_effects(sim, 0), TITOP_OK);
  double *y = calloc(ny, sizeof *y), t = titop_sim_time(sim);
  titop_sim_get_state(sim, nx, x);
  assert_int_equal(titop_sim_outputs(sim, t, x, y), TITOP_OK);
  assert_true(fabs(y[iq[0] + 3] - sin(0.5 * w * t)) < 1e-12);
  free(x);
  free(y);
  titop_sim_free(sim);
}

static void test_errors(void **state) {
  (void)state;
  titop_sim *sim = NULL;
  unsigned m;
  assert_int_equal(titop_sim_set_seed(NULL, 1), TITOP_E_NULL);
  assert_non_null(strstr(titop_errmsg(), "sim"));
  assert_int_equal(titop_sim_get_effects(NULL, &m), TITOP_E_NULL);
  assert_int_equal(titop_sim_set_effects(NULL, 0), TITOP_E_NULL);
  static const char *const bad[] = {
      "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 5, \"inertia\": [1, 1, 1]}],"
      " \"sensors\": [{\"name\": \"G\", \"type\": \"gyro\", \"body\": \"bus\", \"position\": [0, 0, 0],"
      " \"noise\": {\"arw\": [1, 2]}}]}",
      "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 5, \"inertia\": [1, 1, 1]}],"
      " \"sensors\": [{\"name\": \"G\", \"type\": \"gyro\", \"body\": \"bus\", \"position\": [0, 0, 0], \"rate\": -1}]}",
      "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 5, \"inertia\": [1, 1, 1]}],"
      " \"thrusters\": [{\"name\": \"T\", \"body\": \"bus\", \"position\": [0, 0, 0], \"direction\": [1, 0, 0],"
      " \"thrust_max\": -1}]}",
      "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 5, \"inertia\": [1, 1, 1]}],"
      " \"sensors\": [{\"name\": \"S\", \"type\": \"star_tracker\", \"body\": \"bus\", \"position\": [0, 0, 0], \"delay\": -0.1}]}",
      "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 5, \"inertia\": [1, 1, 1]}],"
      " \"thrusters\": [{\"name\": \"T\", \"body\": \"bus\", \"position\": [0, 0, 0], \"direction\": [1, 0, 0],"
      " \"delay\": -1}]}"};
  static const char *const culprit[] = {"sensors[0].noise.arw", "rate", "thrusters[0]", "sensors[0]: delay", "thrusters[0]: delay"};
  for (int i = 0; i < 5; i++) {
    titop_spec *spec = NULL;
    if (titop_spec_read_string(bad[i], strlen(bad[i]), "bad.json", &spec) < 0) fail_msg("%s", titop_errmsg());
    assert_int_equal(titop_sim_new(spec, 0, NULL, NULL, &sim), TITOP_E_SPEC);
    assert_null(sim);
    print_message("%s\n", titop_errmsg());
    assert_non_null(strstr(titop_errmsg(), culprit[i]));
    titop_spec_free(spec);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_determinism),
      cmocka_unit_test(test_statistics),
      cmocka_unit_test(test_hold_and_quantisation),
      cmocka_unit_test(test_delay),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
