/* test_sim_lft.c -- the linearised simulator equals the LFT built from the same spec (issue 8,
 * "What must be shown" 3).
 *
 * Oracle: titop_spec_build (the TITOP elements assembled by star products, the root inverted:
 * an independent derivation, in the frequency domain, of the same physics) evaluated at the
 * same parameter values (titop_lft_eval). The simulator (Newton-Euler on a link tree, quaternion
 * attitude, real SADM angle) is linearised about rest by central differences
 * (titop_sim_linearize). Checked at 5 parameter sets (array angles theta = 4 atan(sigma) from
 * -110 to 180 degrees, wheel speeds from -400 to 400 rad/s):
 *  1. the natural frequencies and damping (eigenvalues with |lambda| > 1e-3 rad/s: the flexible
 *     modes, the joint, the isolator, the gyroscopic nutation) agree to 1e-6 relative;
 *  2. the frequency responses from the wheel motor torques, the SADM torque, the external
 *     wrench on the bus (and, on the SPCM, two thrusters) to the bus linear and angular
 *     acceleration agree over 200 frequencies
 *     (1e-2 .. 1e2 rad/s) to 1e-5 of the peak: max_w ||G_sim - G_lft||_F / max_w max|G_lft|_ij
 *     (Frobenius above, largest entry below: both bound the singular-value ratio from above).
 * Tolerances: issue 8; the differences are O(h^2) = 1e-12 truncation plus round-off.
 */
#define _POSIX_C_SOURCE 200809L

#include <complex.h>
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
#include <unistd.h>

#include "sim_specs.h"
#include "testutil.h"
#include "titop/titop.h"

static const char *const PNAMES[3] = {"sigma_SA", "RW1_speed", "RW2_speed"};
static const double PSETS[5][3] = {{0.0, 0.0, 0.0}, {0.3, 100.0, -50.0}, {-0.7, 300.0, 200.0},
                                   {1.0, -400.0, 10.0}, {-0.2, 50.0, -300.0}};
static const char *const INS[9] = {"rw1.Tm", "rw2.Tm", "sa.joint.T", "bus.P.Fx", "bus.P.Fy", "bus.P.Fz",
                                   "bus.P.Mx", "bus.P.My", "bus.P.Mz"};
static const char *const OUTS[6] = {"bus.P.ax", "bus.P.ay", "bus.P.az", "bus.P.alx", "bus.P.aly", "bus.P.alz"};

/* eigenvalues of A (n x n) with |lambda| > floor, imaginary part >= 0, sorted by modulus */
static size_t poles(const titop_ss *g, double floor, double complex *out) {
  titop_mat a;
  size_t n;
  titop_ss_dims(g, &n, NULL, NULL);
  titop_ss_get_abcd(g, &a, NULL, NULL, NULL);
  double *m = malloc((n * n + 1) * sizeof *m), *wr = malloc((n + 1) * sizeof *wr), *wi = malloc((n + 1) * sizeof *wi);
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) m[i + n * j] = TITOP_MAT(&a, i, j);
  lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, m, (lapack_int)n, wr, wi, NULL, 1, NULL, 1);
  assert_int_equal(info, 0);
  size_t k = 0;
  for (size_t i = 0; i < n; i++)
    if (wi[i] >= 0.0 && hypot(wr[i], wi[i]) > floor) out[k++] = wr[i] + I * wi[i];
  for (size_t i = 1; i < k; i++) /* insertion sort by modulus */
    for (size_t j = i; j > 0 && cabs(out[j]) < cabs(out[j - 1]); j--) {
      double complex t = out[j];
      out[j] = out[j - 1];
      out[j - 1] = t;
    }
  free(m);
  free(wr);
  free(wi);
  return k;
}

static size_t index_of(const titop_ss *g, titop_chan kind, const char *name) {
  size_t nx, nu, ny;
  titop_ss_dims(g, &nx, &nu, &ny);
  size_t n = kind == TITOP_CHAN_INPUT ? nu : kind == TITOP_CHAN_OUTPUT ? ny : nx;
  for (size_t i = 0; i < n; i++) {
    const char *s = titop_ss_get_name(g, kind, i);
    if (s && strcmp(s, name) == 0) return i;
  }
  fail_msg("no channel '%s'", name);
  return 0;
}

/* Compare the linearised simulator with the LFT of the spec at nset parameter sets; returns the
 * worst frequency and response errors. */
static void compare(const char *label, titop_spec *spec, size_t np, const char *const *pnames, size_t nset,
                    const double *psets, size_t nin, const char *const *ins, double floor, double *wf, double *wg) {
  titop_spec_build_opts o;
  titop_spec_build_opts_default(&o);
  o.reduce = 0; /* every mode kept, none lost to unobservability */
  titop_lft *lft = NULL;
  if (titop_spec_build(spec, &o, &lft, NULL) < 0) fail_msg("%s", titop_errmsg());
  double worst_f = 0.0, worst_g = 0.0;
  for (size_t ps = 0; ps < nset; ps++) {
    const double *pv = psets ? psets + np * ps : NULL;
    titop_sim *sim = NULL;
    titop_status st = titop_sim_new(spec, np, pnames, pv, &sim);
    if (st < 0) fail_msg("%s", titop_errmsg());
    /* the LFT has no environment, friction, saturation, imbalance, modulation or noise (issue 8:
       "environment off"); the SPCM's spec gives all of them */
    assert_int_equal(titop_sim_set_effects(sim, 0), TITOP_OK);
    titop_ss *gs = NULL, *gl = NULL;
    if (titop_sim_linearize(sim, &gs) < 0) fail_msg("%s", titop_errmsg());
    if (titop_lft_eval(lft, np, pnames, pv, &gl) < 0) fail_msg("%s", titop_errmsg());
    /* 1. frequencies */
    size_t nxs, nxl;
    titop_ss_dims(gs, &nxs, NULL, NULL);
    titop_ss_dims(gl, &nxl, NULL, NULL);
    double complex *ps_s = malloc((nxs + 1) * sizeof *ps_s), *ps_l = malloc((nxl + 1) * sizeof *ps_l);
    size_t ks = poles(gs, floor, ps_s), kl = poles(gl, floor, ps_l);
    if (np >= 2)
      print_message("%s set %zu (sigma %.2f = %.1f deg, RW1 %.0f rad/s): %zu sim states, %zu LFT states; %zu / %zu poles\n",
                    label, ps, pv[0], 4 * atan(pv[0]) * 180 / 3.14159265358979323846, pv[1], nxs, nxl, ks, kl);
    else
      print_message("%s: %zu sim states, %zu LFT states; %zu / %zu poles\n", label, nxs, nxl, ks, kl);
    assert_int_equal(ks, kl);
    double ef = 0.0;
    for (size_t i = 0; i < ks; i++) {
      double e = cabs(ps_s[i] - ps_l[i]) / cabs(ps_l[i]);
      if (ps == 1 && ks <= 12)
        print_message("  pole %zu: sim %.12e %+.12ei   lft %.12e %+.12ei   rel %.1e\n", i, creal(ps_s[i]), cimag(ps_s[i]),
                      creal(ps_l[i]), cimag(ps_l[i]), e);
      ef = fmax(ef, e);
    }
    /* 2. frequency responses torques -> bus angular acceleration */
    size_t nus, nys, nul, nyl;
    titop_ss_dims(gs, NULL, &nus, &nys);
    titop_ss_dims(gl, NULL, &nul, &nyl);
    double complex *hs = malloc(nus * nys * sizeof *hs), *hl = malloc(nul * nyl * sizeof *hl);
    size_t *is = malloc(nin * sizeof *is), *il = malloc(nin * sizeof *il), os[6], ol[6];
    for (size_t j = 0; j < nin; j++) {
      is[j] = index_of(gs, TITOP_CHAN_INPUT, ins[j]);
      il[j] = index_of(gl, TITOP_CHAN_INPUT, ins[j]);
    }
    for (int i = 0; i < 6; i++) {
      os[i] = index_of(gs, TITOP_CHAN_OUTPUT, OUTS[i]);
      ol[i] = index_of(gl, TITOP_CHAN_OUTPUT, OUTS[i]);
    }
    double num = 0.0, peak = 0.0;
    for (int k = 0; k < 200; k++) {
      double w = pow(10.0, -2.0 + 4.0 * k / 199.0);
      assert_int_equal(tu_freqresp(gs, w, hs), 0);
      assert_int_equal(tu_freqresp(gl, w, hl), 0);
      double e2 = 0.0;
      for (size_t j = 0; j < nin; j++)
        for (int i = 0; i < 6; i++) {
          double complex a = hs[os[i] + nys * is[j]], b = hl[ol[i] + nyl * il[j]];
          e2 += creal((a - b) * conj(a - b));
          peak = fmax(peak, cabs(b));
        }
      num = fmax(num, sqrt(e2));
    }
    double eg = num / peak;
    print_message("  frequencies: max relative error %.2e; responses: error / peak %.2e (peak %.3e)\n", ef, eg, peak);
    worst_f = fmax(worst_f, ef);
    worst_g = fmax(worst_g, eg);
    free(ps_s);
    free(ps_l);
    free(hs);
    free(hl);
    free(is);
    free(il);
    titop_ss_free(gs);
    titop_ss_free(gl);
    titop_sim_free(sim);
  }
  print_message("%s over %zu parameter sets: frequencies %.2e relative, responses %.2e of the peak\n", label, nset,
                worst_f, worst_g);
  *wf = worst_f;
  *wg = worst_g;
  titop_lft_free(lft);
}

static void test_linearised_equals_lft(void **state) {
  (void)state;
  const char *text = SPEC_FLEX(0.004);
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "simtest.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  double wf, wg;
  compare("simtest", spec, 3, PNAMES, 5, &PSETS[0][0], 9, INS, 1e-3, &wf, &wg);
  assert_true(wf < 1e-6);
  assert_true(wg < 1e-5);
  titop_spec_free(spec);
}

/* Replace the first occurrence of `from` in text by `to` (a malloc'd copy). */
static char *replaced(const char *text, const char *from, const char *to) {
  const char *at = strstr(text, from);
  assert_non_null(at);
  size_t n = strlen(text) + strlen(to) + 1, k = (size_t)(at - text);
  char *out = malloc(n);
  memcpy(out, text, k);
  snprintf(out + k, n - k, "%s%s", to, at + strlen(from));
  return out;
}

/* The same spacecraft with the SADM locked at its configuration angle (a fixed rotation), and
 * driven (the angle prescribed: at rate 0, the same): the joint channel is not an input. */
static void test_locked_and_driven_joint(void **state) {
  (void)state;
  static const char *const modes[2] = {"\"mode\": \"locked\"", "\"mode\": \"driven\", \"rate\": 0"};
  static const char *const ins[8] = {"rw1.Tm", "rw2.Tm", "bus.P.Fx", "bus.P.Fy", "bus.P.Fz", "bus.P.Mx", "bus.P.My", "bus.P.Mz"};
  for (int m = 0; m < 2; m++) {
    char *text = replaced(SPEC_FLEX(0.004), "\"mode\": \"torque\"", modes[m]);
    titop_spec *spec = NULL;
    if (titop_spec_read_string(text, strlen(text), "simtest.json", &spec) < 0) fail_msg("%s", titop_errmsg());
    double wf, wg;
    compare(m ? "driven" : "locked", spec, 3, PNAMES, 5, &PSETS[0][0], 8, ins, 1e-3, &wf, &wg);
    assert_true(wf < 1e-6);
    assert_true(wg < 1e-5);
    titop_spec_free(spec);
    free(text);
  }
}

/* A body on a flexible body's port (SPEC_ARM): the tip body hangs from the port's mode shapes. */
static void test_body_on_flexible_port(void **state) {
  (void)state;
  const char *text = SPEC_ARM(0.01);
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "arm.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  static const char *const ins[6] = {"bus.P.Fx", "bus.P.Fy", "bus.P.Fz", "bus.P.Mx", "bus.P.My", "bus.P.Mz"};
  double wf, wg;
  compare("arm", spec, 0, NULL, 1, NULL, 6, ins, 1e-3, &wf, &wg);
  assert_true(wf < 1e-6);
  assert_true(wg < 1e-5);
  titop_spec_free(spec);
}

/* A proof-mass actuator off the bus's centre of mass on a skewed axis (docs/simulator.md 10.6): from its
 * force command and the bus wrench. */
static void test_pma_body(void **state) {
  (void)state;
  static const char *const text =
      "{\"titop\": 1, \"bodies\": [\n"
      " {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 300, \"cog\": [0.01, 0.02, -0.01], \"inertia\": [120, 100, 90, 2, -1, 1],\n"
      "  \"ports\": {\"p\": [0.4, -0.2, 0.3]}},\n"
      " {\"name\": \"pma\", \"type\": \"pma\", \"parent\": \"bus\", \"port\": \"p\", \"point\": [0.05, 0, 0.1],\n"
      "  \"axis\": [0.6, 0, 0.8], \"mass\": 2, \"stiffness\": 800, \"damping\": 4}]}\n";
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), "pma.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  static const char *const ins[7] = {"pma.f", "bus.P.Fx", "bus.P.Fy", "bus.P.Fz", "bus.P.Mx", "bus.P.My", "bus.P.Mz"};
  double wf, wg;
  compare("pma", spec, 0, NULL, 1, NULL, 7, ins, 1e-3, &wf, &wg);
  assert_true(wf < 1e-6);
  assert_true(wg < 1e-5);
  titop_spec_free(spec);
}

/* Write a sparse matrix as a Matrix Market coordinate file. */
static void write_mtx(const char *path, const titop_spmat *a) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  const size_t *cp, *ri;
  const double *x;
  size_t n, nnz;
  titop_spmat_dims(a, &n, NULL, &nnz);
  titop_spmat_get_csc(a, &cp, &ri, &x, NULL);
  fprintf(f, "%%%%MatrixMarket matrix coordinate real general\n%zu %zu %zu\n", n, n, nnz);
  for (size_t j = 0; j < n; j++)
    for (size_t k = cp[j]; k < cp[j + 1]; k++) fprintf(f, "%zu %zu %.17g\n", ri[k] + 1, j + 1, x[k]);
  fclose(f);
}

/* An FE body ("fem": K and M files reduced by Craig-Bampton, a rigid body on its tip port)
 * on the bus: the simulator takes the same modal record as the LFT. */
static void test_fem_body(void **state) {
  (void)state;
  char dir[] = "/tmp/titop_sim_fem_XXXXXX", kf[64], mf[64], text[2048];
  assert_non_null(mkdtemp(dir));
  double nodes[3 * 7];
  size_t conn[2 * 6];
  for (size_t i = 0; i <= 6; i++) {
    nodes[3 * i] = 2.4 * (double)i / 6.0;
    nodes[3 * i + 1] = nodes[3 * i + 2] = 0.0;
  }
  for (size_t e = 0; e < 6; e++) {
    conn[2 * e] = e;
    conn[2 * e + 1] = e + 1;
  }
  titop_fem_section sec = {7e10, 2.6e10, 2700.0, 1e-3, 2e-7, 3e-7, 4e-7, 0.0};
  titop_fem_frame_spec fs = {7, nodes, 6, conn, NULL, NULL, 1, &sec, 0};
  titop_spmat *k = NULL, *m = NULL;
  assert_int_equal(titop_fem_frame_new(&fs, &k, &m), TITOP_OK);
  snprintf(kf, sizeof kf, "%s/K.mtx", dir);
  snprintf(mf, sizeof mf, "%s/M.mtx", dir);
  write_mtx(kf, k);
  write_mtx(mf, m);
  titop_spmat_free(k);
  titop_spmat_free(m);
  snprintf(text, sizeof text,
           "{\"titop\": 1, \"bodies\": [\n"
           " {\"name\": \"bus\", \"type\": \"rigid\", \"mass\": 300, \"inertia\": [120, 100, 90],\n"
           "  \"ports\": {\"arm\": [0.6, 0, 0.1]}},\n"
           " {\"name\": \"arm\", \"type\": \"fem\", \"parent\": \"bus\", \"port\": \"arm\",\n"
           "  \"orientation\": {\"axis\": [0, 0, 1], \"angle\": 0.3}, \"ports\": {\"tip\": [2.4, 0, 0]},\n"
           "  \"stiffness\": {\"file\": \"K.mtx\"}, \"mass\": {\"file\": \"M.mtx\"}, \"fem_modes\": 12, \"keep\": 8,\n"
           "  \"damping\": 0.01, \"ties\": {\"P\": [{\"dof\": 1, \"position\": [0, 0, 0]}],\n"
           "  \"tip\": [{\"dof\": 37, \"position\": [2.4, 0, 0]}]}},\n"
           " {\"name\": \"tm\", \"type\": \"rigid\", \"parent\": \"arm\", \"port\": \"tip\", \"mass\": 2,\n"
           "  \"inertia\": [0.01, 0.02, 0.02]}]}");
  char origin[64];
  snprintf(origin, sizeof origin, "%s/spec.json", dir);
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), origin, &spec) < 0) fail_msg("%s", titop_errmsg());
  static const char *const ins[6] = {"bus.P.Fx", "bus.P.Fy", "bus.P.Fz", "bus.P.Mx", "bus.P.My", "bus.P.Mz"};
  double wf, wg;
  compare("fem", spec, 0, NULL, 1, NULL, 6, ins, 1e-3, &wf, &wg);
  assert_true(wf < 1e-6);
  assert_true(wg < 1e-5);
  titop_spec_free(spec);
  unlink(kf);
  unlink(mf);
  rmdir(dir);
}

/* The SPCM of data/spcm.json: 2 wings on SADMs, the HGA boom, the telescope on its isolator, 4
 * wheels on their isolators, the tank with 6 sloshing masses. */
static void test_spcm_linearised_equals_lft(void **state) {
  (void)state;
  titop_spec *spec = NULL;
  if (titop_spec_read_file(TITOP_SOURCE_DIR "/data/spcm.json", &spec) < 0) fail_msg("%s", titop_errmsg());
  static const char *const names[5] = {"sigma_SA", "RW1_speed", "RW2_speed", "RW3_speed", "RW4_speed"};
  const double r = 2.0 * 3.14159265358979323846 / 60.0;
  const double sets[5][5] = {{0.0, 0, 0, 0, 0},
                             {0.25, -1000 * r, 1000 * r, -1000 * r, 1000 * r},
                             {-0.6, 3000 * r, 500 * r, -2000 * r, 100 * r},
                             {1.0, -4000 * r, -4000 * r, 4000 * r, 2500 * r},
                             {0.8, 200 * r, -3500 * r, 1500 * r, -800 * r}};
  static const char *const ins[14] = {"rw1.Tm", "rw2.Tm", "rw3.Tm", "rw4.Tm", "sa1.joint.T", "sa2.joint.Td",
                                      "bus.P.Fx", "bus.P.Fy", "bus.P.Fz", "bus.P.Mx", "bus.P.My", "bus.P.Mz", "THR1", "THR7"};
  double wf, wg;
  compare("spcm", spec, 5, names, 5, &sets[0][0], 14, ins, 1e-5, &wf, &wg);
  assert_true(wf < 1e-6);
  assert_true(wg < 1e-5);
  titop_spec_free(spec);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_linearised_equals_lft),
      cmocka_unit_test(test_locked_and_driven_joint),
      cmocka_unit_test(test_body_on_flexible_port),
      cmocka_unit_test(test_pma_body),
      cmocka_unit_test(test_fem_body),
      cmocka_unit_test(test_spcm_linearised_equals_lft),
  };
  return cmocka_run_group_tests_name("sim.lft", tests, NULL, NULL);
}
