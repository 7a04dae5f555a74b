/* bench_sim.c -- the nonlinear simulator on the full SPCM (data/spcm.json: every mode, 4 wheels on
 * isolators, slosh, sensors): real-time factor on one core with RK4 at its stability-limited step
 * and with CVODE at several tolerances, their accuracy against a reference run (RK4 at an eighth of
 * the step), and the cost split: the time of one derivative evaluation (titop_sim_deriv: recursive
 * Newton-Euler, the mass matrix, Cholesky) and the share of each run it explains.
 * Scenario: from rest at the nominal parameter values, a held 0.01 N m step on rw1's motor and
 * 0.05 N m about the bus x axis, for T s (default 2), recorded every 0.01 s.
 * Usage: bench_sim [SPEC [T]] (defaults: data/spcm.json of the source tree, 2).
 * Prints CPU seconds of the process (one thread: OPENBLAS_NUM_THREADS=1), the real-time factor
 * (simulated / CPU time) and the relative error of the bus rates (max over the samples, relative
 * to their peak) against RK4 at an eighth of the step (its own error ~ 8^-4 of the first row's). */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "titop/titop.h"

/* Algorithmic constants */
#define GRID 0.01      /* s: the record interval, a whole number of every step used */
#define RK4_MARGIN 0.95 /* the RK4 step is the largest GRID / k below RK4_MARGIN times the stability limit */
#define RK4_LIMIT 2.8   /* w_max dt of classical RK4's stability on the imaginary axis (docs/simulator.md S7) */
#define NEVAL 2000      /* derivative evaluations timed */

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t); /* CPU time: one core, robust to a loaded machine */
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#define CHECK(call)                                                                          \
  do {                                                                                       \
    titop_status st_ = (call);                                                               \
    if (st_ < 0) {                                                                           \
      fprintf(stderr, "%s: %s\n", #call, titop_errmsg());                                    \
      exit(1);                                                                               \
    }                                                                                        \
  } while (0)

typedef struct result {
  double wall, *w; /* CPU time of the run; bus rates: 3 x ns */
  size_t ns;
} result;

static void run(const titop_spec *spec, titop_sim_method m, double step, double rtol, double T, result *r) {
  titop_sim *s = NULL;
  CHECK(titop_sim_new(spec, 0, NULL, NULL, &s));
  CHECK(titop_sim_set_method(s, m, step, rtol, rtol * 1e-2));
  CHECK(titop_sim_set_record_interval(s, GRID));
  CHECK(titop_sim_set_input(s, "rw1.Tm", 0.01));
  CHECK(titop_sim_set_input(s, "bus.P.Mx", 0.05));
  size_t iw[3];
  CHECK(titop_sim_find(s, TITOP_CHAN_OUTPUT, "bus.wx", &iw[0]));
  CHECK(titop_sim_find(s, TITOP_CHAN_OUTPUT, "bus.wy", &iw[1]));
  CHECK(titop_sim_find(s, TITOP_CHAN_OUTPUT, "bus.wz", &iw[2]));
  double t0 = now();
  CHECK(titop_sim_run(s, T));
  r->wall = now() - t0;
  const double *y;
  size_t ny;
  CHECK(titop_sim_history(s, TITOP_SIM_OUTPUTS, &y, &ny, &r->ns));
  r->w = malloc(3 * r->ns * sizeof *r->w);
  for (size_t k = 0; k < r->ns; k++)
    for (int c = 0; c < 3; c++) r->w[c + 3 * k] = y[iw[c] + ny * k];
  titop_sim_free(s);
}

static double rel_err(const result *a, const result *ref) {
  double e = 0.0, p = 0.0;
  for (size_t k = 0; k < a->ns && k < ref->ns; k++)
    for (int c = 0; c < 3; c++) {
      e = fmax(e, fabs(a->w[c + 3 * k] - ref->w[c + 3 * k]));
      p = fmax(p, fabs(ref->w[c + 3 * k]));
    }
  return a->ns == ref->ns && p > 0.0 ? e / p : NAN;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : TITOP_SOURCE_DIR "/data/spcm.json";
  double T = argc > 2 ? strtod(argv[2], NULL) : 2.0;
  titop_spec *spec = NULL;
  titop_sim *s = NULL;
  CHECK(titop_spec_read_file(path, &spec));
  double t0 = now();
  CHECK(titop_sim_new(spec, 0, NULL, NULL, &s));
  double t_new = now() - t0;
  size_t nx, nu, ny;
  CHECK(titop_sim_dims(s, &nx, &nu, &ny));
  /* the stability limit: the fastest mode of the linearised model at rest */
  titop_ss *g = NULL;
  t0 = now();
  CHECK(titop_sim_linearize(s, &g));
  double t_lin = now() - t0;
  size_t nm = 0;
  double *wn = calloc(nx, sizeof *wn), wmax = 0.0;
  CHECK(titop_ss_damp(g, &nm, wn, NULL));
  for (size_t i = 0; i < nm; i++) wmax = fmax(wmax, wn[i]);
  titop_ss_free(g);
  free(wn);
  double lim = RK4_LIMIT / wmax, h = GRID / ceil(GRID / (RK4_MARGIN * lim));
  /* one derivative evaluation */
  double *x = calloc(nx, sizeof *x), *dx = calloc(nx, sizeof *dx);
  CHECK(titop_sim_get_state(s, nx, x));
  t0 = now();
  for (int i = 0; i < NEVAL; i++) CHECK(titop_sim_deriv(s, 0.0, x, NULL, dx));
  double t_eval = (now() - t0) / NEVAL;
  titop_sim_free(s);
  printf("# titop %s simulator benchmark (OPENBLAS_NUM_THREADS=%s): %s, %zu states, %zu commands, %zu outputs\n",
         titop_version(), getenv("OPENBLAS_NUM_THREADS") ? getenv("OPENBLAS_NUM_THREADS") : "unset", path, nx, nu, ny);
  printf("# titop_sim_new %.3f ms; titop_sim_linearize %.1f ms (%zu evaluations); fastest mode %.1f rad/s: RK4 stable "
         "below %.3g s, step used %.4g s\n", 1e3 * t_new, 1e3 * t_lin, 2 * (nx - 1 + nu), wmax, lim, h);
  printf("# one derivative evaluation (titop_sim_deriv): %.4f ms\n", 1e3 * t_eval);
  printf("# scenario: %g s from rest, rw1.Tm = 0.01 N m, bus.P.Mx = 0.05 N m; error: bus rates vs RK4 at h/8\n", T);
  result ref, r;
  run(spec, TITOP_SIM_RK4, h / 8.0, 0.0, T, &ref);
  printf("%-24s %10s %12s %12s %14s %12s\n", "integrator", "step [s]", "CPU [s]", "real-time x", "deriv share", "rel. error");
  /* RK4 includes its first-run stability check (one linearisation, 2 (nx - 1 + nu) evaluations) */
  double nev = 4.0 * floor(T / h + 0.5) + 2.0 * (double)(nx - 1 + nu);
  run(spec, TITOP_SIM_RK4, h, 0.0, T, &r);
  printf("%-24s %10.4g %12.3f %12.3f %13.1f%% %12.2e\n", "RK4 (stability limit)", h, r.wall, T / r.wall,
         100.0 * nev * t_eval / r.wall, rel_err(&r, &ref));
  free(r.w);
  const double fr[2] = {2.0, 8.0};
  for (int k = 0; k < 2; k++) {
    char name[64];
    snprintf(name, sizeof name, k ? "RK4 (reference, h/8)" : "RK4 (h/2)");
    if (k == 0) run(spec, TITOP_SIM_RK4, h / fr[k], 0.0, T, &r);
    const result *q = k ? &ref : &r;
    double ne = 4.0 * floor(T / (h / fr[k]) + 0.5) + 2.0 * (double)(nx - 1 + nu);
    if (k == 0)
      printf("%-24s %10.4g %12.3f %12.3f %13.1f%% %12.2e\n", name, h / fr[k], q->wall, T / q->wall,
             100.0 * ne * t_eval / q->wall, rel_err(q, &ref));
    else
      printf("%-24s %10.4g %12.3f %12.3f %13.1f%% %12s\n", name, h / fr[k], q->wall, T / q->wall,
             100.0 * ne * t_eval / q->wall, "-");
    if (k == 0) free(r.w);
  }
  const double rtols[3] = {1e-6, 1e-8, 1e-10};
  for (int k = 0; k < 3; k++) {
    char name[64];
    snprintf(name, sizeof name, "CVODE rtol %.0e", rtols[k]);
    run(spec, TITOP_SIM_CVODE, GRID, rtols[k], T, &r);
    /* CVODE's evaluations are not counted by the API: the share is given as the equivalent number
     * of evaluations (CPU time / time of one) */
    printf("%-24s %10.4g %12.3f %12.3f %10.0f ev %12.2e\n", name, GRID, r.wall, T / r.wall, r.wall / t_eval,
           rel_err(&r, &ref));
    free(r.w);
  }
  printf("# deriv share: (evaluations x time of one) / CPU time; for CVODE: CPU time in units of one evaluation\n");
  free(ref.w);
  free(x);
  free(dx);
  titop_spec_free(spec);
  return 0;
}
