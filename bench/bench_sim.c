/* bench_sim.c -- the nonlinear simulator on the full SPCM (data/spcm.json: every mode, 4 wheels on
 * isolators, slosh, sensors at their rates, every effect): real-time factor on one core of RK4 at
 * its stability-limited step, of the exponential integrator EXPRK4 (ETDRK4, docs/simulator.md
 * (S7b)) at several steps and of CVODE, each with its error against a reference run, and the cost
 * split: one derivative evaluation (titop_sim_deriv: kinematics, Newton-Euler bias, mass matrix,
 * Cholesky, effects), the outputs and sensors (titop_sim_outputs, once per record and sample), the
 * linearisation, EXPRK4's set-up (linearisation and phi-functions, once per run setting), and
 * the share of each run its derivative evaluations explain (the rest: the integrator's own
 * algebra -- EXPRK4's 13 matrix-vector products per step, CVODE's Jacobians and LU --, sensors,
 * recording).
 * Scenario: from rest at the nominal parameter values, a held 0.01 N m step on rw1's motor and
 * 0.05 N m about the bus x axis, for T s (default 2), recorded every 0.01 s.
 * Usage: bench_sim [SPEC [T]] (defaults: data/spcm.json of the source tree, 2).
 * Prints CPU seconds of the process (one thread: OPENBLAS_NUM_THREADS=1), the real-time factor
 * (simulated / CPU time), the CPU time a 2700 s mission would take at that factor, and two relative
 * errors against EXPRK4 at a quarter of RK4's step (its own error is checked by the RK4 run at an
 * eighth of the step printed against it): the bus rates (max over the samples, relative to their
 * peak) and every state (each relative to its peak, the max over the states). */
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
  double wall, *w, *x; /* CPU time of the run; bus rates: 3 x ns; states: nx x ns */
  size_t ns, nx;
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
  const double *x;
  CHECK(titop_sim_history(s, TITOP_SIM_STATES, &x, &r->nx, &r->ns));
  r->x = malloc(r->nx * r->ns * sizeof *r->x);
  memcpy(r->x, x, r->nx * r->ns * sizeof *x);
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

/* max over the states of (max |x - x_ref|) / (max |x_ref|), states with a nonzero peak */
static double state_err(const result *a, const result *ref) {
  double worst = 0.0;
  if (a->ns != ref->ns) return NAN;
  for (size_t i = 0; i < ref->nx; i++) {
    double e = 0.0, p = 0.0;
    for (size_t k = 0; k < ref->ns; k++) {
      e = fmax(e, fabs(a->x[i + ref->nx * k] - ref->x[i + ref->nx * k]));
      p = fmax(p, fabs(ref->x[i + ref->nx * k]));
    }
    if (p > 0.0) worst = fmax(worst, e / p);
  }
  return worst;
}

static void release(result *r) {
  free(r->w);
  free(r->x);
}

/* One row: the run, its real-time factor, the 2700 s mission's CPU time, the share of its derivative
 * evaluations (nev < 0: not counted, printed as the CPU time in units of one evaluation) and its errors. */
static void row(const char *name, double step, const result *r, double T, double nev, double t_eval, const result *ref) {
  char share[32];
  if (nev >= 0.0)
    snprintf(share, sizeof share, "%.1f%%", 100.0 * nev * t_eval / r->wall);
  else
    snprintf(share, sizeof share, "%.0f ev", r->wall / t_eval);
  printf("%-24s %10.4g %9.3f %11.2f %11.1f %12s %11.2e %11.2e\n", name, step, r->wall, T / r->wall, 2700.0 * r->wall / T,
         share, r == ref ? 0.0 : rel_err(r, ref), r == ref ? 0.0 : state_err(r, ref));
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
  /* the outputs and sensors: once per record (and per sensor sample) */
  double *y = calloc(ny, sizeof *y);
  t0 = now();
  for (int i = 0; i < NEVAL; i++) CHECK(titop_sim_outputs(s, 0.0, x, y));
  double t_out = (now() - t0) / NEVAL;
  titop_sim_free(s);
  printf("# titop %s simulator benchmark (OPENBLAS_NUM_THREADS=%s): %s, %zu states, %zu commands, %zu outputs\n",
         titop_version(), getenv("OPENBLAS_NUM_THREADS") ? getenv("OPENBLAS_NUM_THREADS") : "unset", path, nx, nu, ny);
  printf("# titop_sim_new %.3f ms; titop_sim_linearize %.1f ms (%zu evaluations); fastest mode %.1f rad/s: RK4 stable "
         "below %.3g s, step used %.4g s\n", 1e3 * t_new, 1e3 * t_lin, 2 * (nx - 1 + nu), wmax, lim, h);
  printf("# one derivative evaluation (titop_sim_deriv) %.4f ms; outputs and sensors (titop_sim_outputs) %.4f ms\n",
         1e3 * t_eval, 1e3 * t_out);
  /* EXPRK4's set-up: a run of one step minus the step's 4 evaluations */
  result one;
  run(spec, TITOP_SIM_EXPRK4, GRID, 0.0, GRID, &one);
  printf("# EXPRK4 set-up at a %.3g s step (linearisation, phi-functions of the %zu x %zu linear part) %.1f ms\n", GRID,
         nx - 7, nx - 7, 1e3 * (one.wall - 4.0 * t_eval));
  release(&one);
  printf("# scenario: %g s from rest, rw1.Tm = 0.01 N m, bus.P.Mx = 0.05 N m; errors against EXPRK4 at h/4\n", T);
  printf("%-24s %10s %9s %11s %11s %12s %11s %11s\n", "integrator", "step [s]", "CPU [s]", "real-time x", "2700 s [s]",
         "deriv share", "bus rates", "all states");
  result ref, r;
  double lin_ev = 2.0 * (double)(nx - 1 + nu); /* RK4's stability check, EXPRK4's L: one linearisation */
  run(spec, TITOP_SIM_EXPRK4, h / 4.0, 0.0, T, &ref);
  row("EXPRK4 (reference, h/4)", h / 4.0, &ref, T, 4.0 * floor(T / (h / 4.0) + 0.5) + lin_ev, t_eval, &ref);
  const double frk[3] = {1.0, 2.0, 8.0};
  for (int k = 0; k < 3; k++) {
    char name[64];
    snprintf(name, sizeof name, k == 0 ? "RK4 (stability limit)" : "RK4 (h/%.0f)", frk[k]);
    run(spec, TITOP_SIM_RK4, h / frk[k], 0.0, T, &r);
    row(name, h / frk[k], &r, T, 4.0 * floor(T / (h / frk[k]) + 0.5) + lin_ev, t_eval, &ref);
    release(&r);
  }
  const double hex[4] = {0.0, 2.5e-3, 5e-3, 1e-2}; /* 0: RK4's step */
  for (int k = 0; k < 4; k++) {
    char name[64];
    double he = hex[k] > 0.0 ? hex[k] : h;
    snprintf(name, sizeof name, hex[k] > 0.0 ? "EXPRK4" : "EXPRK4 (RK4's step)");
    run(spec, TITOP_SIM_EXPRK4, he, 0.0, T, &r);
    row(name, he, &r, T, 4.0 * floor(T / he + 0.5) + lin_ev, t_eval, &ref);
    release(&r);
  }
  const double rtols[2] = {1e-6, 1e-8};
  for (int k = 0; k < 2; k++) {
    char name[64];
    snprintf(name, sizeof name, "CVODE rtol %.0e", rtols[k]);
    run(spec, TITOP_SIM_CVODE, GRID, rtols[k], T, &r);
    row(name, GRID, &r, T, -1.0, t_eval, &ref); /* CVODE's evaluations are not counted by the API */
    release(&r);
  }
  printf("# deriv share: (evaluations x time of one) / CPU time; for CVODE: CPU time in units of one evaluation\n");
  release(&ref);
  free(x);
  free(dx);
  free(y);
  titop_spec_free(spec);
  return 0;
}
