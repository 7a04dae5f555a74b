/* test_sim_optics.c -- the line of sight, the fast steering mirror and the fine guidance sensor
 * of the simulator (issue 8; docs/simulator.md section 11, [sim-los], [sim-fsm], [sim-fgs]).
 *
 * A rigid bus with a spherical inertia (every constant rate is torque-free: the attitude is a
 * closed-form rotation) carrying the SPCM telescope (docs/optics.md: r1 5.52, r2 0.679, d
 * 2.4530355, bfd 0.75 m, FSM at bfd / 2, fold +x), its frame T turned by 0.5 rad about the bus z.
 *  1. Large angles (oracle: the rotation's closed form): the bus turned by a about T's x gives
 *     LOS.thx = a, thy = 0 for |a| up to 2.9 rad, about T's y thy = a up to 1.2 rad; by
 *     Rx(a) Ry(b) (T axes, |b| < 90 deg) thx = a, thy = b (the angles of (11.1)); a translation or
 *     a roll about T's z gives 0. Tolerance 1e-13 (round-off of the quaternion and atan2).
 *  2. Static FSM: LOS = G a with the paraxial closed form G = [0 -sqrt(2) L/F; 2 L/F 0],
 *     L = bfd - fsm_distance, F = f1 f2 / (f2 - f1 + d) (docs/optics.md [optics-fold]), to
 *     1e-4 relative: the spec's bfd may miss the paraxial focus by TITOP_OPTICS_FOCUS_TOL = 1e-4
 *     of B, and the ray trace's G is exact for the given bfd (measured 1.8e-5).
 *  3. FSM dynamics, step response: the mirror angle against the closed-form response of
 *     a'' = wn^2 (u - a) - 2 zeta wn a' (200 Hz, zeta 0.3) at every step of 1e-5 s, 1e-7 of the
 *     step (RK4 error (wn h)^4 = 2.5e-8); the LOS follows G a (1e-4 as in 2).
 *  4. Saturation: commanded past the range, the angle never exceeds it, reaches it in the step
 *     after the closed form's crossing time, stays on it with zero rate, and leaves it when the
 *     command returns inside; with RK4 and with CVODE (restarted at each stop).
 *  5. FGS exposure: the bus turning at a constant rate w about T's x, the sample at t_k is
 *     w (t_k - T_exp / 2), the LOS at the middle of the exposure (the trapezoid is exact for a
 *     linear LOS), for T_exp = 1/rate and 0.04 s; 1e-13 rad.
 *  6. FGS noise: at rest, 2000 samples of NEA [1e-6, 2e-6] rad: sample std within 5 standard
 *     errors (5 / sqrt(2 N) = 7.9 %), mean within 5 sigma / sqrt(N) (the sampling distribution of
 *     a normal sample); a new simulation with the same seed gives the same samples bit for bit,
 *     another seed changes every one (the sensor's own Philox stream, docs/simulator.md 10.4).
 *  7. FGS field of view: the LOS leaving the square field |th| <= fov at t_c = fov / w: the samples
 *     whose exposure ends before t_c are valid, the ones starting after it are not and hold the
 *     last valid angles; the ideal sensor's flag switches at fov (1 -+ 1e-9).
 *  8. Errors: each new spec field out of range, named with its path.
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
#define ROLL 0.5 /* T's turn about the bus z */

/* The spec with `fsm` (the fsm_dynamics member, or "") and the FGS fields `fgs`. */
static titop_sim *make(const char *fsm, const char *fgs) {
  char text[2048];
  snprintf(text, sizeof text,
           "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 500, \"inertia\": [300, 300, 300]}],\n"
           " \"sensors\": [{\"name\": \"FGS\", \"type\": \"fgs\", \"telescope\": \"LOS\", \"rate\": 10%s}],\n"
           " \"optics\": [{\"name\": \"LOS\", \"telescope\": {\"r1\": 5.52, \"r2\": 0.679, \"separation\": 2.4530355,\n"
           "   \"back_focal_distance\": 0.75}, \"frame\": {\"body\": \"bus\", \"origin\": [0, 0, 1],\n"
           "   \"orientation\": {\"axis\": [0, 0, 1], \"angle\": %.17g}}%s}],\n"
           " \"simulation\": {\"seed\": 5}}\n",
           fgs, ROLL, fsm);
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "optics.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  titop_sim *s = NULL;
  if (titop_sim_new(spec, 0, NULL, NULL, &s) < 0) fail_msg("%s", titop_errmsg());
  titop_spec_free(spec);
  return s;
}

static size_t idx(const titop_sim *s, titop_chan kind, const char *name) {
  size_t i = 0;
  if (titop_sim_find(s, kind, name, &i) < 0) fail_msg("no channel '%s'", name);
  return i;
}

/* Hamilton product c = a (x) b. */
static void qmul(const double a[4], const double b[4], double c[4]) {
  c[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  c[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  c[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  c[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

/* The quaternion of the rotation by ang about T's axis i (0 x, 1 y, 2 z) in bus coordinates. */
static void qaxis(int i, double ang, double q[4]) {
  double e[3] = {0, 0, 0};
  if (i == 0) e[0] = cos(ROLL), e[1] = sin(ROLL);
  if (i == 1) e[0] = -sin(ROLL), e[1] = cos(ROLL);
  if (i == 2) e[2] = 1.0;
  q[0] = cos(0.5 * ang);
  for (int k = 0; k < 3; k++) q[k + 1] = sin(0.5 * ang) * e[k];
}

/* The outputs at the attitude q and position r. */
static void outputs_at(titop_sim *s, const double q[4], const double r[3], double *y) {
  size_t nx, ny;
  titop_sim_dims(s, &nx, NULL, &ny);
  double *x = calloc(nx, sizeof *x);
  titop_sim_get_state(s, nx, x);
  memcpy(x, r, 3 * sizeof *x);
  memcpy(x + 3, q, 4 * sizeof *x);
  assert_int_equal(titop_sim_outputs(s, 0.0, x, y), TITOP_OK);
  free(x);
}

static void test_large_angles(void **state) {
  (void)state;
  titop_sim *s = make("", "");
  size_t ny, ix = idx(s, TITOP_CHAN_OUTPUT, "LOS.thx"), iy = idx(s, TITOP_CHAN_OUTPUT, "LOS.thy");
  size_t fx = idx(s, TITOP_CHAN_OUTPUT, "FGS.thx");
  titop_sim_dims(s, NULL, NULL, &ny);
  double *y = calloc(ny, sizeof *y), q[4], qa[4], qb[4], r0[3] = {0, 0, 0}, err = 0.0;
  static const double angles[5] = {1e-3, 0.3, 1.2, 2.9, -2.0};
  for (int k = 0; k < 5; k++) {
    double a = angles[k];
    qaxis(0, a, q);
    outputs_at(s, q, r0, y);
    err = fmax(err, fmax(fabs(y[ix] - a), fabs(y[iy])));
    err = fmax(err, fabs(y[fx] - a)); /* the ideal FGS reads the LOS */
    if (fabs(a) < 1.5) { /* about y: within 90 deg */
      qaxis(1, a, q);
      outputs_at(s, q, r0, y);
      err = fmax(err, fmax(fabs(y[iy] - a), fabs(y[ix])));
    }
    for (int j = 0; j < 5; j++) { /* Rx(a) Ry(b) */
      double b = 0.5 * angles[j];
      qaxis(0, a, qa);
      qaxis(1, b, qb);
      qmul(qa, qb, q);
      outputs_at(s, q, r0, y);
      err = fmax(err, fmax(fabs(y[ix] - a), fabs(y[iy] - b)));
    }
    qaxis(2, a, q); /* a roll about the line of sight, and a translation */
    double r[3] = {100.0 * a, -50.0, 7.0};
    outputs_at(s, q, r, y);
    err = fmax(err, fmax(fabs(y[ix]), fabs(y[iy])));
  }
  print_message("large angles: max |LOS - closed form| = %.2e rad\n", err);
  assert_true(err < 1e-13);
  free(y);
  titop_sim_free(s);
}

/* titop_sim_set_pointing: with the pointing attitude p = Rx(a) Ry(b), the root at p (x) Rx(c) Ry(d)
 * reads LOS (c, d) (the closed form above, relative to the new reference); at p itself, 0. */
static void test_pointing(void **state) {
  (void)state;
  titop_sim *s = make("", "");
  size_t ny, ix = idx(s, TITOP_CHAN_OUTPUT, "LOS.thx"), iy = idx(s, TITOP_CHAN_OUTPUT, "LOS.thy");
  titop_sim_dims(s, NULL, NULL, &ny);
  double *y = calloc(ny, sizeof *y), p[4], qa[4], qb[4], q[4], r0[3] = {0, 0, 0}, err = 0.0;
  qaxis(0, 0.2618, qa);
  qaxis(1, -0.1, qb);
  qmul(qa, qb, p);
  assert_int_equal(titop_sim_set_pointing(s, p), TITOP_OK);
  static const double c[4] = {0.0, 1e-6, -3e-4, 0.2}, dd[4] = {0.0, -2e-6, 5e-4, -0.1};
  for (int k = 0; k < 4; k++) {
    double e[4];
    qaxis(0, c[k], qa);
    qaxis(1, dd[k], qb);
    qmul(qa, qb, e);
    qmul(p, e, q);
    outputs_at(s, q, r0, y);
    err = fmax(err, fmax(fabs(y[ix] - c[k]), fabs(y[iy] - dd[k])));
  }
  print_message("pointing reference Rx(15 deg) Ry(-5.7 deg): max |LOS - closed form| = %.2e rad\n", err);
  assert_true(err < 1e-13);
  double z[4] = {0, 0, 0, 0};
  assert_int_equal(titop_sim_set_pointing(s, z), TITOP_E_ARG);
  assert_int_equal(titop_sim_set_pointing(NULL, p), TITOP_E_NULL);
  free(y);
  titop_sim_free(s);
}

/* The paraxial FSM gain of the telescope: 2 L / F and sqrt(2) L / F. */
static void fsm_gain(double *tip, double *tilt) {
  double f1 = 5.52 / 2, f2 = 0.679 / 2, d = 2.4530355, F = f1 * f2 / (f2 - f1 + d), L = 0.75 - 0.375;
  *tip = 2.0 * L / F;
  *tilt = sqrt(2.0) * L / F;
}

static void test_static_fsm(void **state) {
  (void)state;
  titop_sim *s = make("", "");
  size_t nx, ny;
  titop_sim_dims(s, &nx, NULL, &ny);
  size_t ix = idx(s, TITOP_CHAN_OUTPUT, "LOS.thx"), iy = idx(s, TITOP_CHAN_OUTPUT, "LOS.thy");
  double *x = calloc(nx, sizeof *x), *y = calloc(ny, sizeof *y), gt, gl;
  fsm_gain(&gt, &gl);
  titop_sim_get_state(s, nx, x);
  assert_int_equal(titop_sim_set_input(s, "LOS.fsm_tip", 1e-3), TITOP_OK);
  assert_int_equal(titop_sim_set_input(s, "LOS.fsm_tilt", 2e-3), TITOP_OK);
  assert_int_equal(titop_sim_outputs(s, 0.0, x, y), TITOP_OK);
  print_message("static FSM: thx %.12e (closed form %.12e), thy %.12e (%.12e)\n", y[ix], -gl * 2e-3, y[iy], gt * 1e-3);
  assert_true(fabs(y[ix] + gl * 2e-3) < 1e-4 * gl * 2e-3);
  assert_true(fabs(y[iy] - gt * 1e-3) < 1e-4 * gt * 1e-3);
  free(x);
  free(y);
  titop_sim_free(s);
}

/* The closed-form step response of a'' = wn^2 (u - a) - 2 zeta wn a', from rest. */
static double step_response(double u, double wn, double z, double t) {
  double wd = wn * sqrt(1.0 - z * z);
  return u * (1.0 - exp(-z * wn * t) * (cos(wd * t) + z / sqrt(1.0 - z * z) * sin(wd * t)));
}

static const char *const FSM = ", \"fsm_dynamics\": {\"frequency\": 200, \"damping\": 0.3, \"range\": [1e-3, 2e-3]}";

static void test_fsm_step(void **state) {
  (void)state;
  titop_sim *s = make(FSM, "");
  const double wn = 2 * PI * 200, z = 0.3, u = 6e-4, h = 1e-5;
  double gt, gl;
  fsm_gain(&gt, &gl);
  assert_int_equal(titop_sim_set_method(s, TITOP_SIM_RK4, h, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_input(s, "LOS.fsm_tip", u), TITOP_OK);
  assert_int_equal(titop_sim_run(s, 0.03), TITOP_OK);
  size_t ia = idx(s, TITOP_CHAN_STATE, "LOS.fsm_tip"), ib = idx(s, TITOP_CHAN_STATE, "LOS.fsm_tilt");
  size_t iv = idx(s, TITOP_CHAN_STATE, "LOS.dfsm_tip"), iy = idx(s, TITOP_CHAN_OUTPUT, "LOS.thy");
  const double *xs, *ys;
  size_t nx, ny, ns;
  titop_sim_history(s, TITOP_SIM_STATES, &xs, &nx, &ns);
  titop_sim_history(s, TITOP_SIM_OUTPUTS, &ys, &ny, &ns);
  assert_int_equal(ns, 3001);
  double ea = 0.0, el = 0.0, peak = 0.0;
  for (size_t k = 0; k < ns; k++) {
    double t = (double)k * h, a = xs[ia + nx * k];
    ea = fmax(ea, fabs(a - step_response(u, wn, z, t)));
    el = fmax(el, fabs(ys[iy + ny * k] - gt * a) / (gt * u));
    peak = fmax(peak, a);
    assert_true(xs[ib + nx * k] == 0.0); /* the tilt axis is not driven */
  }
  print_message("FSM step: max |a - closed form| = %.2e of the step, overshoot %.4f (closed form %.4f), |LOS - G a| %.1e of G u\n",
                ea / u, peak / u - 1, exp(-z * PI / sqrt(1 - z * z)), el);
  assert_true(ea < 1e-7 * u);
  assert_true(el < 1e-4);
  assert_true(fabs(xs[iv + nx * (ns - 1)]) < 1e-2 * u * wn); /* settling */
  titop_sim_free(s);
}

static void saturation(titop_sim_method method) {
  titop_sim *s = make(FSM, "");
  const double wn = 2 * PI * 200, z = 0.3, r = 1e-3, u = 1.5e-3, h = 1e-5;
  /* the closed form's crossing of the range (bisection on its first rise) */
  double lo = 0.0, hi = PI / (wn * sqrt(1 - z * z));
  for (int i = 0; i < 200; i++) {
    double m = 0.5 * (lo + hi);
    if (step_response(u, wn, z, m) < r)
      lo = m;
    else
      hi = m;
  }
  assert_int_equal(titop_sim_set_method(s, method, h, 1e-10, 1e-14), TITOP_OK);
  assert_int_equal(titop_sim_set_input(s, "LOS.fsm_tip", u), TITOP_OK);
  assert_int_equal(titop_sim_run(s, 0.01), TITOP_OK);
  size_t ia = idx(s, TITOP_CHAN_STATE, "LOS.fsm_tip"), iv = idx(s, TITOP_CHAN_STATE, "LOS.dfsm_tip");
  const double *xs;
  size_t nx, ns, first = 0;
  titop_sim_history(s, TITOP_SIM_STATES, &xs, &nx, &ns);
  for (size_t k = 0; k < ns; k++) {
    double a = xs[ia + nx * k];
    assert_true(a <= r); /* never past the stop */
    if (!first && a == r) first = k;
    if (first) {
      assert_true(a == r); /* held on it */
      assert_true(xs[iv + nx * k] == 0.0);
    }
  }
  print_message("FSM stop (%s): reached at t = %.6f s, closed-form crossing %.6f s\n", method == TITOP_SIM_RK4 ? "RK4" : "CVODE",
                (double)first * h, lo);
  assert_true(first > 0);
  assert_true((double)first * h >= lo && (double)first * h <= lo + h * (1 + 1e-9));
  /* released: the command back inside the range */
  assert_int_equal(titop_sim_set_input(s, "LOS.fsm_tip", -0.5e-3), TITOP_OK);
  assert_int_equal(titop_sim_run(s, 0.05), TITOP_OK);
  titop_sim_history(s, TITOP_SIM_STATES, &xs, &nx, &ns);
  double amin = 0.0;
  for (size_t k = 0; k < ns; k++) amin = fmin(amin, xs[ia + nx * k]);
  double af = xs[ia + nx * (ns - 1)];
  print_message("FSM released: final %.9e (command -5e-4), minimum %.6e (range -1e-3)\n", af, amin);
  assert_true(amin >= -r);
  assert_true(xs[ia + nx * 1] < r);
  assert_true(fabs(af + 0.5e-3) < 1e-9);
  titop_sim_free(s);
}

/* RK4, and CVODE (restarted at every stop) */
static void test_fsm_saturation(void **state) {
  (void)state;
  saturation(TITOP_SIM_RK4);
  saturation(TITOP_SIM_CVODE);
}

/* Run the bus turning at w about T's axis `axis` for T seconds, recording every 0.1 s. */
static void spin(titop_sim *s, int axis, double w, double T) {
  size_t nx;
  titop_sim_dims(s, &nx, NULL, NULL);
  double *x = calloc(nx, sizeof *x), q[4];
  titop_sim_get_state(s, nx, x);
  qaxis(axis, 1.0, q); /* the axis, from the rotation's vector part */
  size_t iw = idx(s, TITOP_CHAN_STATE, "bus.wx");
  for (int k = 0; k < 3; k++) x[iw + (size_t)k] = w * q[k + 1] / sin(0.5);
  assert_int_equal(titop_sim_set_state(s, nx, x), TITOP_OK);
  free(x);
  assert_int_equal(titop_sim_set_method(s, TITOP_SIM_RK4, 1e-3, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(s, 0.1), TITOP_OK);
  assert_int_equal(titop_sim_run(s, T), TITOP_OK);
}

static void test_fgs_exposure(void **state) {
  (void)state;
  static const char *const fgs[2] = {", \"noise\": {\"nea\": 0}", ", \"noise\": {\"nea\": 0}, \"exposure\": 0.04"};
  static const double texp[2] = {0.1, 0.04};
  const double w = 1e-3;
  for (int v = 0; v < 2; v++) {
    titop_sim *s = make("", fgs[v]);
    spin(s, 0, w, 1.0);
    size_t fx = idx(s, TITOP_CHAN_OUTPUT, "FGS.thx"), fy = idx(s, TITOP_CHAN_OUTPUT, "FGS.thy");
    size_t fv = idx(s, TITOP_CHAN_OUTPUT, "FGS.valid"), lx = idx(s, TITOP_CHAN_OUTPUT, "LOS.thx");
    const double *ys;
    size_t ny, ns;
    titop_sim_history(s, TITOP_SIM_OUTPUTS, &ys, &ny, &ns);
    assert_int_equal(ns, 11);
    double e = 0.0, el = 0.0;
    for (size_t k = 1; k < ns; k++) {
      double t = 0.1 * (double)k;
      e = fmax(e, fmax(fabs(ys[fx + ny * k] - w * (t - 0.5 * texp[v])), fabs(ys[fy + ny * k])));
      el = fmax(el, fabs(ys[lx + ny * k] - w * t)); /* the truth: the LOS now */
      assert_true(ys[fv + ny * k] == 1.0);
    }
    print_message("FGS exposure %.2f s: max |sample - w (t_k - T_exp/2)| = %.2e rad, LOS %.2e\n", texp[v], e, el);
    assert_true(e < 1e-13);
    assert_true(el < 1e-13);
    titop_sim_free(s);
  }
}

static void test_fgs_noise(void **state) {
  (void)state;
  titop_sim *s = make("", ", \"noise\": {\"nea\": [1e-6, 2e-6, 0]}");
  assert_int_equal(titop_sim_set_method(s, TITOP_SIM_RK4, 0.05, 0, 0), TITOP_OK);
  assert_int_equal(titop_sim_set_record_interval(s, 0.1), TITOP_OK);
  assert_int_equal(titop_sim_run(s, 200.0), TITOP_OK);
  size_t f[2] = {idx(s, TITOP_CHAN_OUTPUT, "FGS.thx"), idx(s, TITOP_CHAN_OUTPUT, "FGS.thy")};
  const double *ys;
  size_t ny, ns;
  titop_sim_history(s, TITOP_SIM_OUTPUTS, &ys, &ny, &ns);
  static const double nea[2] = {1e-6, 2e-6};
  double n = (double)(ns - 1);
  for (int c = 0; c < 2; c++) {
    double m = 0.0, v = 0.0;
    for (size_t k = 1; k < ns; k++) m += ys[f[c] + ny * k] / n;
    for (size_t k = 1; k < ns; k++) v += (ys[f[c] + ny * k] - m) * (ys[f[c] + ny * k] - m) / (n - 1);
    print_message("FGS NEA axis %d: %zu samples, std %.4e (specified %.1e, bound %.1f %%), mean %.2e\n", c, ns - 1, sqrt(v),
                  nea[c], 500 / sqrt(2 * n), m);
    assert_true(fabs(sqrt(v) / nea[c] - 1.0) < 5.0 / sqrt(2.0 * n));
    assert_true(fabs(m) < 5.0 * nea[c] / sqrt(n));
  }
  /* the stream: a new simulation with the spec's seed replays the samples bit for bit, another
     seed changes every one */
  double *y0 = malloc(ny * ns * sizeof *y0);
  memcpy(y0, ys, ny * ns * sizeof *y0);
  for (int seed = 5; seed <= 6; seed++) {
    titop_sim *s2 = make("", ", \"noise\": {\"nea\": [1e-6, 2e-6, 0]}");
    if (seed != 5) assert_int_equal(titop_sim_set_seed(s2, (uint64_t)seed), TITOP_OK);
    assert_int_equal(titop_sim_set_method(s2, TITOP_SIM_RK4, 0.05, 0, 0), TITOP_OK);
    assert_int_equal(titop_sim_set_record_interval(s2, 0.1), TITOP_OK);
    assert_int_equal(titop_sim_run(s2, 200.0), TITOP_OK);
    titop_sim_history(s2, TITOP_SIM_OUTPUTS, &ys, &ny, &ns);
    size_t differ = 0;
    for (size_t k = 1; k < ns; k++) differ += ys[f[0] + ny * k] != y0[f[0] + ny * k];
    print_message("FGS seed %d: %zu of %zu samples differ from the spec's seed 5\n", seed, differ, ns - 1);
    assert_true(seed == 5 ? differ == 0 : differ == ns - 1);
    titop_sim_free(s2);
  }
  free(y0);
  titop_sim_free(s);
}

static void test_fgs_field(void **state) {
  (void)state;
  const double w = 0.01, fov = 0.005; /* leaves the field at t_c = 0.5 s */
  titop_sim *s = make("", ", \"noise\": {\"nea\": 0}, \"fov\": 0.005");
  spin(s, 0, w, 1.0);
  size_t fx = idx(s, TITOP_CHAN_OUTPUT, "FGS.thx"), fv = idx(s, TITOP_CHAN_OUTPUT, "FGS.valid");
  const double *ys;
  size_t ny, ns, nvalid = 0;
  titop_sim_history(s, TITOP_SIM_OUTPUTS, &ys, &ny, &ns);
  double last = NAN;
  for (size_t k = 1; k < ns; k++) {
    double t = 0.1 * (double)k, th = ys[fx + ny * k], valid = ys[fv + ny * k];
    print_message("  t = %.1f: FGS.thx %.6e valid %g\n", t, th, valid);
    if (k <= 4) { /* exposure inside the field */
      assert_true(valid == 1.0);
      assert_true(fabs(th - w * (t - 0.05)) < 1e-13);
    } else if (k >= 6) { /* outside: the last valid angles held */
      assert_true(valid == 0.0);
      assert_true(th == last);
    }
    if (valid == 1.0) last = th, nvalid++;
  }
  assert_true(nvalid == 4 || nvalid == 5); /* t = 0.5 s ends on the edge */
  /* the ideal sensor: the flag of the LOS now, about x and about y */
  assert_int_equal(titop_sim_set_effects(s, 0), TITOP_OK);
  size_t ny2;
  titop_sim_dims(s, NULL, NULL, &ny2);
  double *y = calloc(ny2, sizeof *y), q[4], r0[3] = {0, 0, 0};
  for (int axis = 0; axis < 2; axis++)
    for (int side = 0; side < 2; side++) {
      qaxis(axis, fov * (side ? 1 + 1e-9 : 1 - 1e-9), q);
      outputs_at(s, q, r0, y);
      assert_true(y[fv] == (side ? 0.0 : 1.0));
    }
  free(y);
  titop_sim_free(s);
}

static void expect_error(const char *fsm, const char *fgs, const char *culprit) {
  char text[2048];
  snprintf(text, sizeof text,
           "{\"titop\": 1, \"bodies\": [{\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 500, \"inertia\": [300, 300, 300]}],\n"
           " \"sensors\": [{\"name\": \"FGS\", \"type\": \"fgs\", \"telescope\": \"LOS\", \"rate\": 10%s}],\n"
           " \"optics\": [{\"name\": \"LOS\", \"telescope\": {\"r1\": 5.52, \"r2\": 0.679, \"separation\": 2.4530355,\n"
           "   \"back_focal_distance\": 0.75}, \"frame\": {\"body\": \"bus\", \"origin\": [0, 0, 1]}%s}]}\n",
           fgs, fsm);
  titop_spec *spec = NULL;
  titop_sim *s = NULL;
  titop_status st = titop_spec_read_string(text, strlen(text), "optics.json", &spec);
  if (st >= 0) st = titop_sim_new(spec, 0, NULL, NULL, &s);
  print_message("%-24s -> %s: %s\n", culprit, titop_status_name(st), titop_errmsg());
  assert_int_equal(st, TITOP_E_SPEC);
  assert_null(s);
  assert_non_null(strstr(titop_errmsg(), culprit));
  titop_spec_free(spec);
}

static void test_errors(void **state) {
  (void)state;
  expect_error(", \"fsm_dynamics\": {\"frequency\": 0, \"damping\": 0.5}", "", "optics[0].fsm_dynamics.frequency");
  expect_error(", \"fsm_dynamics\": {\"frequency\": 100, \"damping\": -0.1}", "", "optics[0].fsm_dynamics.damping");
  expect_error(", \"fsm_dynamics\": {\"frequency\": 100, \"damping\": 0.5, \"range\": [1e-3, -1]}", "",
               "optics[0].fsm_dynamics.range");
  expect_error(", \"fsm_dynamics\": {\"frequency\": 100, \"damping\": 0.5, \"range\": [1, 2, 3]}", "",
               "optics[0].fsm_dynamics.range");
  expect_error(", \"fsm_dynamics\": {\"damping\": 0.5}", "", "frequency");
  expect_error("", ", \"fov\": -1", "sensors[0].fov");
  expect_error("", ", \"exposure\": 0.5", "sensors[0].exposure");
  expect_error("", ", \"exposure\": 0", "sensors[0].exposure");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_large_angles),  cmocka_unit_test(test_pointing),    cmocka_unit_test(test_static_fsm), cmocka_unit_test(test_fsm_step),
      cmocka_unit_test(test_fsm_saturation), cmocka_unit_test(test_fgs_exposure), cmocka_unit_test(test_fgs_noise),
      cmocka_unit_test(test_fgs_field),     cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests_name("sim.optics", tests, NULL, NULL);
}
