/* test_io_spec_fem.c -- a spec body from FE matrix files reduced by Craig-Bampton ("fem").
 * Oracles: (1) the same cantilever as the spec's "beam" body, whose modes come from a direct
 * clamped eigensolution of the assembled beam (src/elements/beam.c), not from a Craig-Bampton
 * basis with RBE2 ties and a release of the tip: with every fixed-interface mode kept the two
 * reductions are exact, so frequencies agree to 1e-9 and frequency responses to 1e-8;
 * (2) Euler-Bernoulli's first cantilever frequency 1.8751^2 sqrt(EI / (rho A L^4));
 * (3) the rigid-mass DC gain: the wrench at P for a unit acceleration of P is -D_P of a
 * uniform rod of mass rho A L (closed form by the parallel-axis theorem, tu_parallel_axis);
 * (4) a truncated sparse (CHOLMOD + ARPACK) reduction converges to the exact frequencies;
 * and every inconsistent "fem" field is named with its JSON path. */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "testutil.h"
#include "titop/titop.h"

/* The cantilever (SI units): a 2 m aluminium tube along x, 10 elements. */
#define LEN 2.0
#define NELEM 10
#define YOUNG 7.0e10
#define SHEAR 2.6e10
#define RHO 2700.0
#define AREA 1.0e-3
#define IY 2.0e-7
#define IZ 3.0e-7
#define TORSION 4.0e-7
#define KEEP 10
#define DAMPING 0.005

static char dir[64]; /* the temporary directory of the spec and its matrix files */

static void write_mtx(const char *name, const titop_spmat *a) {
  char path[128];
  snprintf(path, sizeof path, "%s/%s", dir, name);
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

/* K.mtx, M.mtx of the frame model of the cantilever (titop_fem_frame_new, consistent mass). */
static int setup(void **state) {
  (void)state;
  snprintf(dir, sizeof dir, "/tmp/titop_spec_fem_XXXXXX");
  assert_non_null(mkdtemp(dir));
  double nodes[3 * (NELEM + 1)];
  size_t conn[2 * NELEM];
  for (size_t i = 0; i <= NELEM; i++) {
    nodes[3 * i] = LEN * (double)i / NELEM;
    nodes[3 * i + 1] = nodes[3 * i + 2] = 0.0;
  }
  for (size_t e = 0; e < NELEM; e++) {
    conn[2 * e] = e;
    conn[2 * e + 1] = e + 1;
  }
  titop_fem_section sec = {YOUNG, SHEAR, RHO, AREA, IY, IZ, TORSION, 0.0};
  titop_fem_frame_spec fs = {NELEM + 1, nodes, NELEM, conn, NULL, NULL, 1, &sec, 0};
  titop_spmat *k = NULL, *m = NULL;
  assert_int_equal(titop_fem_frame_new(&fs, &k, &m), TITOP_OK);
  write_mtx("K.mtx", k);
  write_mtx("M.mtx", m);
  titop_spmat_free(k);
  titop_spmat_free(m);
  return 0;
}

static int teardown(void **state) {
  (void)state;
  char path[128];
  const char *files[] = {"K.mtx", "M.mtx", "K_small.mtx"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    snprintf(path, sizeof path, "%s/%s", dir, files[i]);
    unlink(path);
  }
  rmdir(dir);
  return 0;
}

/* The "fem" body of the cantilever: root grid tied to P, tip grid (DOFs 61..66) to "tip".
 * extra: more fields (", \"fem_modes\": 12, ..."). */
static void fem_spec(char *text, size_t cap, const char *extra) {
  snprintf(text, cap,
           "{\"titop\": 1, \"bodies\": [{\"name\": \"arm\", \"type\": \"fem\", \"ports\": {\"tip\": [%g, 0, 0]}, "
           "\"stiffness\": {\"file\": \"K.mtx\"}, \"mass\": {\"file\": \"M.mtx\", \"format\": \"mtx\"}, "
           "\"ties\": {\"P\": [{\"dof\": 1, \"position\": [0, 0, 0]}], \"tip\": [{\"dof\": %d, \"position\": [%g, 0, 0]}]}, "
           "\"damping\": %g, \"keep\": %d%s}]}",
           LEN, 6 * NELEM + 1, LEN, DAMPING, KEEP, extra);
}

static titop_spec *read_spec(const char *text) {
  char origin[128];
  snprintf(origin, sizeof origin, "%s/spec.json", dir);
  titop_spec *s = NULL;
  if (titop_spec_read_string(text, strlen(text), origin, &s) < 0) fail_msg("%s", titop_errmsg());
  return s;
}

/* The clamped model of the spec's only body at nominal values. */
static titop_ss *nominal(const char *text) {
  titop_spec *s = read_spec(text);
  titop_spec_build_opts o;
  titop_spec_build_opts_default(&o);
  o.root = TITOP_ROOT_CLAMPED;
  titop_lft *l = NULL;
  titop_ss *g = NULL;
  if (titop_spec_build(s, &o, &l, NULL) < 0 || titop_lft_nominal(l, &g) < 0) fail_msg("%s", titop_errmsg());
  titop_lft_free(l);
  titop_spec_free(s);
  return g;
}

static titop_ss *beam_nominal(void) {
  char text[1024];
  snprintf(text, sizeof text,
           "{\"titop\": 1, \"bodies\": [{\"name\": \"arm\", \"type\": \"beam\", \"ports\": {\"tip\": [%g, 0, 0]}, "
           "\"length\": %g, \"elements\": %d, \"young\": %g, \"shear\": %g, \"density\": %g, \"area\": %g, "
           "\"iy\": %g, \"iz\": %g, \"torsion\": %g, \"damping\": %g, \"keep\": %d}]}",
           LEN, LEN, NELEM, YOUNG, SHEAR, RHO, AREA, IY, IZ, TORSION, DAMPING, KEEP);
  return nominal(text);
}

/* Natural frequencies of the flexible poles (wn > 0), ascending; returns their count. */
static size_t flex_freqs(const titop_ss *g, double *w) {
  size_t nx, n = 0;
  titop_ss_dims(g, &nx, NULL, NULL);
  double *wn = calloc(nx, sizeof *wn), *z = calloc(nx, sizeof *z);
  size_t np = 0;
  assert_int_equal(titop_ss_damp(g, &np, wn, z), TITOP_OK);
  for (size_t k = 0; k < np; k++)
    if (wn[k] > 1e-6) w[n++] = wn[k];
  free(wn);
  free(z);
  return n;
}

/* Index of the channel `name` of g (fails when absent). */
static size_t chan(const titop_ss *g, titop_chan kind, size_t n, const char *name) {
  for (size_t i = 0; i < n; i++)
    if (strcmp(titop_ss_get_name(g, kind, i), name) == 0) return i;
  fail_msg("no channel %s", name);
  return 0;
}

static void test_fem_equals_beam(void **state) {
  (void)state;
  char text[2048];
  fem_spec(text, sizeof text, ", \"fem_modes\": 54, \"method\": \"dense\""); /* all 54 interior DOFs */
  titop_ss *f = nominal(text), *b = beam_nominal();
  double wf[64], wb[64];
  size_t nf = flex_freqs(f, wf), nb = flex_freqs(b, wb);
  assert_int_equal(nf, KEEP);
  assert_int_equal(nb, KEEP);
  double worst = 0.0;
  for (size_t k = 0; k < KEEP; k++) worst = fmax(worst, fabs(wf[k] - wb[k]) / wb[k]);
  print_message("fem vs beam: %d cantilever frequencies, max relative difference %.2e (%.3f .. %.1f rad/s)\n", KEEP,
                worst, wb[0], wb[KEEP - 1]);
  assert_true(worst < 1e-9);
  /* Euler-Bernoulli: the first bending mode is in the softer plane (I_y < I_z) */
  double w1 = 1.8751040687 * 1.8751040687 * sqrt(YOUNG * IY / (RHO * AREA * pow(LEN, 4)));
  print_message("first frequency %.6f rad/s, Euler-Bernoulli %.6f (relative %.1e)\n", wf[0], w1, fabs(wf[0] - w1) / w1);
  assert_true(fabs(wf[0] - w1) / w1 < 1e-4);
  /* frequency responses over 0.1 .. 10 x the highest kept mode */
  double w[40];
  for (size_t k = 0; k < 40; k++) w[k] = 0.1 * wb[0] * pow(100.0 * wb[KEEP - 1] / wb[0], (double)k / 39.0);
  double err = tu_freq_relerr(f, b, 40, w, 1e-12);
  print_message("frequency responses: max relative difference %.2e over 40 frequencies\n", err);
  assert_true(err < 1e-8);
  /* DC: the wrench at P for an acceleration of P is -D_P of the rod (mass rho A L, centre L/2;
   * inertia about the centre: rod m L^2 / 12 in bending, rho (I_y + I_z) L in torsion) */
  double m = RHO * AREA * LEN, c[3] = {LEN / 2, 0, 0}, p[3] = {0, 0, 0};
  double j[9] = {RHO * (IY + IZ) * LEN, 0, 0, 0, m * LEN * LEN / 12.0, 0, 0, 0, m * LEN * LEN / 12.0};
  double dp[36], g0[12 * 12];
  tu_parallel_axis(m, c, j, p, dp);
  size_t nu, ny;
  titop_ss_dims(f, NULL, &nu, &ny);
  assert_int_equal(tu_dc_gain(f, g0), 0);
  size_t ip = chan(f, TITOP_CHAN_INPUT, nu, "arm.P.ax"), op = chan(f, TITOP_CHAN_OUTPUT, ny, "arm.P.Fx");
  double dcerr = 0.0, dpmax = 0.0;
  for (size_t r = 0; r < 6; r++)
    for (size_t q = 0; q < 6; q++) {
      dcerr = fmax(dcerr, fabs(g0[op + r + ny * (ip + q)] + dp[r + 6 * q]));
      dpmax = fmax(dpmax, fabs(dp[r + 6 * q]));
    }
  print_message("DC gain at P: |G(0) + D_P| / |D_P| = %.2e (rod of %.2f kg)\n", dcerr / dpmax, m);
  assert_true(dcerr / dpmax < 1e-9);
  titop_ss_free(f);
  titop_ss_free(b);
}

static void test_fem_sparse_converges(void **state) {
  (void)state;
  /* Craig-Bampton is a Rayleigh-Ritz method: the cantilever frequencies come from above and
   * converge as fixed-interface modes are added, down to the exact values with all 54 */
  titop_ss *b = beam_nominal();
  double wb[64], prev = INFINITY;
  flex_freqs(b, wb);
  static const int nq[] = {12, 24, 40, 54};
  for (size_t c = 0; c < sizeof nq / sizeof nq[0]; c++) {
    char text[2048], extra[96];
    snprintf(extra, sizeof extra, ", \"fem_modes\": %d, \"method\": \"sparse\"", nq[c]);
    fem_spec(text, sizeof text, extra);
    titop_ss *f = nominal(text);
    double wf[64], worst = 0.0;
    assert_int_equal(flex_freqs(f, wf), KEEP);
    for (size_t k = 0; k < 6; k++) {
      assert_true(wf[k] >= wb[k] * (1.0 - 1e-10));
      worst = fmax(worst, (wf[k] - wb[k]) / wb[k]);
    }
    print_message("%2d fixed-interface modes (CHOLMOD + ARPACK): first 6 cantilever frequencies within %.2e\n", nq[c],
                  worst);
    assert_true(worst < prev);
    prev = worst;
    titop_ss_free(f);
  }
  assert_true(prev < 1e-9);
  titop_ss_free(b);
}

/* "select" keeps modes by number; uncertain frequencies become parameters. */
static void test_fem_select_uncertain(void **state) {
  (void)state;
  char text[2048];
  fem_spec(text, sizeof text, ", \"fem_modes\": 54, \"frequency_uncertainty\": {\"name\": \"w_arm\", \"percent\": 10, \"modes\": 2}");
  titop_ss *all = nominal(text);
  double wa[64], ws[64];
  flex_freqs(all, wa);
  char *k = strstr(text, "\"keep\": 10");
  assert_non_null(k);
  const char *sel = "\"select\": [1, 3, 4]", *keep = "\"keep\": 10";
  memmove(k + strlen(sel), k + strlen(keep), strlen(k + strlen(keep)) + 1);
  memcpy(k, sel, strlen(sel));
  titop_spec *s = read_spec(text);
  assert_int_equal(titop_spec_nparams(s), 2);
  titop_spec_build_opts o;
  titop_spec_build_opts_default(&o);
  o.root = TITOP_ROOT_CLAMPED;
  titop_lft *l = NULL;
  titop_ss *g = NULL;
  assert_int_equal(titop_spec_build(s, &o, &l, NULL), TITOP_OK);
  assert_int_equal(titop_lft_nominal(l, &g), TITOP_OK);
  assert_int_equal(flex_freqs(g, ws), 3);
  assert_true(fabs(ws[0] - wa[0]) < 1e-9 * wa[0]);
  assert_true(fabs(ws[1] - wa[2]) < 1e-9 * wa[2]);
  assert_true(fabs(ws[2] - wa[3]) < 1e-9 * wa[3]);
  titop_ss_free(g);
  titop_lft_free(l);
  titop_spec_free(s);
  titop_ss_free(all);
}

/* Each bad "fem" body: the status, the JSON path and a piece of the message. */
static void test_fem_errors(void **state) {
  (void)state;
  /* K_small.mtx: a 6 x 6 identity, the wrong size for M */
  char path[128];
  snprintf(path, sizeof path, "%s/K_small.mtx", dir);
  FILE *fk = fopen(path, "w");
  assert_non_null(fk);
  fprintf(fk, "%%%%MatrixMarket matrix coordinate real symmetric\n6 6 6\n");
  for (int i = 1; i <= 6; i++) fprintf(fk, "%d %d 1\n", i, i);
  fclose(fk);
  static const struct {
    const char *from, *to, *path, *text;
    titop_status st;
  } cases[] = {
      {"\"tip\": [{\"dof\": 61", "\"tap\": [{\"dof\": 61", "bodies[0].ties.tap", "neither P nor a port", TITOP_E_UNKNOWN_NAME},
      {"\"tip\": [{\"dof\": 61", "\"tip\": [{\"dof\": 62", "bodies[0].ties.tip[0].dof", "1..66", TITOP_E_DIM},
      {"\"tip\": [{\"dof\": 61", "\"tip\": [{\"component\": 7, \"dof\": 61", "bodies[0].ties.tip[0].component", "1..6",
       TITOP_E_RANGE},
      {"\"tip\": [{\"dof\": 61, \"position\": [2, 0, 0]}]", "\"tip\": []", "bodies[0].ties", "tied to no DOF", TITOP_E_SPEC},
      {"\"K.mtx\"", "\"K_small.mtx\"", "bodies[0]", "stiffness is 6 x 6 but mass is 66 x 66", TITOP_E_DIM},
      {"\"K.mtx\"}", "\"K.mtx\", \"format\": \"hb\"}", "bodies[0].stiffness.file", "K.mtx", TITOP_E_SPEC},
      {"\"K.mtx\"", "\"nothere.mtx\"", "bodies[0].stiffness.file", "nothere.mtx", TITOP_E_IO},
      {"\"keep\": 10", "\"keep\": 100", "bodies[0].keep", "26 modes available", TITOP_E_DIM},
      {"\"keep\": 10", "\"select\": [2, 1]", "bodies[0].select[1]", "ascending", TITOP_E_SPEC},
      {"\"keep\": 10", "\"fem_modes\": 0", "bodies[0].fem_modes", "at least 1", TITOP_E_RANGE},
      {"\"format\": \"mtx\"", "\"format\": \"mtx\", \"matrix\": \"MAA\"", "bodies[0].mass.file", "holds one matrix",
       TITOP_E_ARG},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char text[2048], bad[2048];
    fem_spec(text, sizeof text, "");
    char *at = strstr(text, cases[i].from);
    assert_non_null(at);
    snprintf(bad, sizeof bad, "%.*s%s%s", (int)(at - text), text, cases[i].to, at + strlen(cases[i].from));
    char origin[128];
    snprintf(origin, sizeof origin, "%s/spec.json", dir);
    titop_spec *s = NULL;
    titop_status st = titop_spec_read_string(bad, strlen(bad), origin, &s);
    const char *msg = titop_errmsg();
    if (st != cases[i].st || !strstr(msg, cases[i].path) || !strstr(msg, cases[i].text))
      fail_msg("case %zu: status %d (want %d), message: %s", i, st, cases[i].st, msg);
    assert_null(s);
  }
  /* a sensor cannot be created at a position of an FE body: its ports need tied DOFs */
  char text[2048], bad[2400];
  fem_spec(text, sizeof text, "");
  text[strlen(text) - 1] = '\0';
  snprintf(bad, sizeof bad, "%s, \"sensors\": [{\"name\": \"g\", \"type\": \"gyro\", \"body\": \"arm\", \"position\": [1, 0, 0]}]}",
           text);
  titop_spec *s = NULL;
  char origin[128];
  snprintf(origin, sizeof origin, "%s/spec.json", dir);
  assert_true(titop_spec_read_string(bad, strlen(bad), origin, &s) < 0);
  assert_non_null(strstr(titop_errmsg(), "not at a position"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fem_equals_beam),
      cmocka_unit_test(test_fem_sparse_converges),
      cmocka_unit_test(test_fem_select_uncertain),
      cmocka_unit_test(test_fem_errors),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
