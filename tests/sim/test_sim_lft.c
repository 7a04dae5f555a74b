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
 *     (Frobenius above, largest entry below: both bound the singular-value ratio from above);
 *  3. where the spec has a telescope (the SPCM), the line of sight LOS.thx, LOS.thy
 *     (docs/simulator.md section 11: the nonlinear boresight, the optical sensitivities on the
 *     element motions relative to T, the FSM) from the same inputs and the FSM commands over 200
 *     frequencies 1e-2 .. 1e4 rad/s (the telescope's modes, the FSM), to the same 1e-5 of the LOS
 *     peak and 1e-8 at each frequency; with the FSM's second-order dynamics the oracle is the LFT's
 *     static FSM column times H(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2) (exact), and its poles
 *     join the LFT's.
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

static void sort_modulus(double complex *out, size_t k) {
  for (size_t i = 1; i < k; i++) /* insertion sort by modulus */
    for (size_t j = i; j > 0 && cabs(out[j]) < cabs(out[j - 1]); j--) {
      double complex t = out[j];
      out[j] = out[j - 1];
      out[j - 1] = t;
    }
}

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
  sort_modulus(out, k);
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

static int has_channel(const titop_ss *g, titop_chan kind, const char *name) {
  size_t nx, nu, ny;
  titop_ss_dims(g, &nx, &nu, &ny);
  size_t n = kind == TITOP_CHAN_INPUT ? nu : kind == TITOP_CHAN_OUTPUT ? ny : nx;
  for (size_t i = 0; i < n; i++) {
    const char *s = titop_ss_get_name(g, kind, i);
    if (s && strcmp(s, name) == 0) return 1;
  }
  return 0;
}

/* The FSM of the compared spec: wn = 0 for a static one (the LFT's). */
typedef struct fsm_model {
  double wn, zeta;
} fsm_model;

/* Check 3: the LOS responses from ins and the FSM commands, the LFT's FSM columns times H(jw);
 * returns the error over the LOS peak, -1 when the models have no LOS. */
static double los_error(const titop_ss *gs, const titop_ss *gl, size_t nin, const char *const *ins, fsm_model fsm) {
  static const char *const lo[2] = {"LOS.thx", "LOS.thy"}, *const fi[2] = {"LOS.fsm_tip", "LOS.fsm_tilt"};
  if (!has_channel(gl, TITOP_CHAN_OUTPUT, lo[0])) return -1.0;
  size_t nus, nys, nul, nyl, n = nin + 2;
  titop_ss_dims(gs, NULL, &nus, &nys);
  titop_ss_dims(gl, NULL, &nul, &nyl);
  double complex *hs = malloc(nus * nys * sizeof *hs), *hl = malloc(nul * nyl * sizeof *hl);
  size_t *is = malloc(n * sizeof *is), *il = malloc(n * sizeof *il), os[2], ol[2];
  for (size_t j = 0; j < n; j++) {
    const char *nm = j < nin ? ins[j] : fi[j - nin];
    is[j] = index_of(gs, TITOP_CHAN_INPUT, nm);
    il[j] = index_of(gl, TITOP_CHAN_INPUT, nm);
  }
  for (int i = 0; i < 2; i++) {
    os[i] = index_of(gs, TITOP_CHAN_OUTPUT, lo[i]);
    ol[i] = index_of(gl, TITOP_CHAN_OUTPUT, lo[i]);
  }
  double num = 0.0, peak = 0.0, fsm_peak = 0.0, rel = 0.0;
  for (int k = 0; k < 200; k++) {
    double w = pow(10.0, -2.0 + 6.0 * k / 199.0), n2 = 0.0; /* to 1e4 rad/s: the telescope's modes and the FSM */
    double complex hf = fsm.wn > 0.0 ? fsm.wn * fsm.wn / (fsm.wn * fsm.wn - w * w + 2.0 * I * fsm.zeta * fsm.wn * w) : 1.0;
    assert_int_equal(tu_freqresp(gs, w, hs), 0);
    assert_int_equal(tu_freqresp(gl, w, hl), 0);
    double e2 = 0.0;
    for (size_t j = 0; j < n; j++)
      for (int i = 0; i < 2; i++) {
        double complex a = hs[os[i] + nys * is[j]], b = hl[ol[i] + nyl * il[j]] * (j < nin ? 1.0 : hf);
        e2 += creal((a - b) * conj(a - b));
        n2 += creal(b * conj(b));
        peak = fmax(peak, cabs(b));
        if (j >= nin) fsm_peak = fmax(fsm_peak, cabs(b));
      }
    num = fmax(num, sqrt(e2));
    rel = fmax(rel, sqrt(e2 / n2));
  }
  assert_true(fsm_peak > 0.0); /* the FSM drives the LOS */
  /* the rigid 1/s^2 response dominates the peak: the relative error at each frequency also
     checks the elastic part (M1, M2 on the telescope's modes), which is small on the SPCM: 10 %
     off in the M1 and M2 columns of K gives 1.5e-6 at each frequency, hence the 1e-8 (measured
     2.7e-10: the O(h^2) central differences and round-off) */
  print_message("  LOS: error / peak %.2e (peak %.3e rad per unit input, FSM %.3e); at each frequency %.2e\n",
                num / peak, peak, fsm_peak, rel);
  assert_true(rel < 1e-8);
  free(hs);
  free(hl);
  free(is);
  free(il);
  return num / peak;
}

/* Compare the linearised simulator with the LFT of the spec at nset parameter sets; returns the
 * worst frequency and response errors. */
static void compare_los(const char *label, titop_spec *spec, size_t np, const char *const *pnames, size_t nset,
                        const double *psets, size_t nin, const char *const *ins, double floor, fsm_model fsm, double *wf,
                        double *wg, double *wl) {
  titop_spec_build_opts o;
  titop_spec_build_opts_default(&o);
  o.reduce = 0; /* every mode kept, none lost to unobservability */
  titop_lft *lft = NULL;
  if (titop_spec_build(spec, &o, &lft, NULL) < 0) fail_msg("%s", titop_errmsg());
  double worst_f = 0.0, worst_g = 0.0, worst_l = -1.0;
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
    double complex *ps_s = malloc((nxs + 1) * sizeof *ps_s), *ps_l = malloc((nxl + 3) * sizeof *ps_l);
    size_t ks = poles(gs, floor, ps_s), kl = poles(gl, floor, ps_l);
    if (fsm.wn > 0.0) { /* H(s)'s poles, one pair per axis */
      for (int a = 0; a < 2; a++) ps_l[kl++] = fsm.wn * (-fsm.zeta + I * sqrt(1.0 - fsm.zeta * fsm.zeta));
      sort_modulus(ps_l, kl);
    }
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
    worst_l = fmax(worst_l, los_error(gs, gl, nin, ins, fsm));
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
  *wl = worst_l;
  titop_lft_free(lft);
}

static void compare(const char *label, titop_spec *spec, size_t np, const char *const *pnames, size_t nset,
                    const double *psets, size_t nin, const char *const *ins, double floor, double *wf, double *wg) {
  double wl;
  fsm_model none = {0.0, 0.0};
  compare_los(label, spec, np, pnames, nset, psets, nin, ins, floor, none, wf, wg, &wl);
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

/* The text of data/spcm.json without its FSM dynamics (the LFT's static FSM), and with
 * `fsm` inserted in their place when not NULL. */
static char *spcm_text(const char *fsm) {
  FILE *f = fopen(TITOP_SOURCE_DIR "/data/spcm.json", "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *text = calloc((size_t)n + 1, 1);
  assert_int_equal(fread(text, 1, (size_t)n, f), (size_t)n);
  fclose(f);
  char *at = strstr(text, "\"fsm_dynamics\"");
  if (at) { /* remove the object and its comma */
    char *e = strchr(at, '}');
    assert_non_null(e);
    e++;
    while (*e == ' ' || *e == ',' || *e == '\n') e++;
    memmove(at, e, strlen(e) + 1);
  }
  if (!fsm) return text;
  char *out = replaced(text, "\"name\": \"LOS\",", fsm);
  free(text);
  return out;
}

static const char *const SPCM_NAMES[5] = {"sigma_SA", "RW1_speed", "RW2_speed", "RW3_speed", "RW4_speed"};
#define RPM (2.0 * 3.14159265358979323846 / 60.0)
static const double SPCM_SETS[5][5] = {{0.0, 0, 0, 0, 0},
                                       {0.25, -1000 * RPM, 1000 * RPM, -1000 * RPM, 1000 * RPM},
                                       {-0.6, 3000 * RPM, 500 * RPM, -2000 * RPM, 100 * RPM},
                                       {1.0, -4000 * RPM, -4000 * RPM, 4000 * RPM, 2500 * RPM},
                                       {0.8, 200 * RPM, -3500 * RPM, 1500 * RPM, -800 * RPM}};
static const char *const SPCM_INS[14] = {"rw1.Tm", "rw2.Tm", "rw3.Tm", "rw4.Tm", "sa1.joint.T", "sa2.joint.Td",
                                         "bus.P.Fx", "bus.P.Fy", "bus.P.Fz", "bus.P.Mx", "bus.P.My", "bus.P.Mz", "THR1", "THR7"};

/* The SPCM of data/spcm.json: 2 wings on SADMs, the HGA boom, the telescope on its isolator, 4
 * wheels on their isolators, the tank with 6 sloshing masses; its line of sight (M1, M2 on the
 * telescope beam's ports, the frame on the isolated bench) with the static FSM of the LFT. */
static void test_spcm_linearised_equals_lft(void **state) {
  (void)state;
  char *text = spcm_text(NULL);
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), TITOP_SOURCE_DIR "/data/spcm.json", &spec) < 0)
    fail_msg("%s", titop_errmsg());
  double wf, wg, wl;
  fsm_model none = {0.0, 0.0};
  compare_los("spcm", spec, 5, SPCM_NAMES, 5, &SPCM_SETS[0][0], 14, SPCM_INS, 1e-5, none, &wf, &wg, &wl);
  assert_true(wf < 1e-6);
  assert_true(wg < 1e-5);
  assert_true(wl >= 0.0); /* the LOS was compared */
  assert_true(wl < 1e-5);
  titop_spec_free(spec);
  free(text);
}

/* The same with the FSM's second-order dynamics (fsm_dynamics: 250 Hz, zeta 0.6, 4 states):
 * the LFT's FSM columns times H(s), its poles added (two configurations). */
static void test_spcm_fsm_dynamics(void **state) {
  (void)state;
  fsm_model fsm = {2.0 * 3.14159265358979323846 * 250.0, 0.6};
  char *text = spcm_text("\"name\": \"LOS\", \"fsm_dynamics\": {\"frequency\": 250, \"damping\": 0.6, \"range\": 0.01},");
  titop_spec *spec = NULL;
  if (titop_spec_read_string(text, strlen(text), TITOP_SOURCE_DIR "/data/spcm.json", &spec) < 0)
    fail_msg("%s", titop_errmsg());
  double wf, wg, wl;
  compare_los("spcm+fsm", spec, 5, SPCM_NAMES, 2, &SPCM_SETS[0][0], 14, SPCM_INS, 1e-5, fsm, &wf, &wg, &wl);
  assert_true(wf < 1e-6);
  assert_true(wg < 1e-5);
  assert_true(wl >= 0.0);
  assert_true(wl < 1e-5);
  titop_spec_free(spec);
  free(text);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_linearised_equals_lft),
      cmocka_unit_test(test_locked_and_driven_joint),
      cmocka_unit_test(test_body_on_flexible_port),
      cmocka_unit_test(test_pma_body),
      cmocka_unit_test(test_fem_body),
      cmocka_unit_test(test_spcm_linearised_equals_lft),
      cmocka_unit_test(test_spcm_fsm_dynamics),
  };
  return cmocka_run_group_tests_name("sim.lft", tests, NULL, NULL);
}
