/* cmd_sim.c -- the simulator verbs (issue 8, "Interfaces"; docs/simulator.md section 9):
 * `titop sim` (time histories of the nonlinear simulator, optionally closed by a controller
 * loaded from a shared library, titop/controller.h) and `titop linearize` (its numerical
 * Jacobian about rest, in the channel names of the LFT).
 *
 * Output files are atomic: the .mat by the library (titop_io_write_mat_arrays,
 * titop_io_write_mat_ss), the CSV files by cli_afile (all written and synced, then renamed).
 * A run that fails part-way still writes what it recorded (the file's `status` says why) and
 * exits 1 with the library's message. */
#define _POSIX_C_SOURCE 200809L
#include <getopt.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "titop/mission.h"

/* Algorithmic constants */
#define DEFAULT_DURATION 10.0 /* s, when neither --duration nor the spec's simulation.duration */
#define PROGRESS_CHUNKS 100   /* the run is advanced in about this many pieces for the progress report */
#define PROGRESS_WALL 0.25    /* s of wall-clock time between two progress lines */

enum {
  OPT_DURATION = 1100,
  OPT_METHOD,
  OPT_STEP,
  OPT_RECORD,
  OPT_CONTROLLER,
  OPT_CONTROLLER_ARGS,
  OPT_INPUT,
  OPT_STATE,
  OPT_RTOL,
  OPT_ATOL,
  OPT_IDEAL,
  OPT_EFFECTS,
  OPT_SCENARIO
};

/* NAME=VALUE pairs of --set, --input, --state (pointing into argv). */
typedef struct kv_list {
  size_t n;
  char **names;
  double *vals;
} kv_list;

typedef struct sim_args {
  const char *spec, *out, *csv, *controller, *ctl_args, *scenario;
  kv_list set, input, state;
  double duration, step, record, rtol, atol;
  int have_duration, have_seed, quiet, ideal, effects;
  unsigned long long seed;
  titop_sim_method method;
} sim_args;

static int kv_add(kv_list *l, char *arg, const char *opt, const cli_verb *v);
static double now(void);
static char *join_names(const titop_sim *sim, titop_chan kind, size_t n);
static int write_mat(const sim_args *a, titop_sim *sim, const char *status, const titop_spec *spec);
static int write_csv(const sim_args *a, titop_sim *sim);

/* ---- helpers --------------------------------------------------------------------------- */

static int kv_add(kv_list *l, char *arg, const char *opt, const cli_verb *v) {
  char *eq = strchr(arg, '='), *end = NULL;
  if (!eq || eq == arg) return cli_usage(v, "%s %s: expected NAME=VALUE", opt, arg);
  *eq = '\0';
  double x = strtod(eq + 1, &end);
  if (!end || end == eq + 1 || *end) return cli_usage(v, "%s %s=%s: VALUE is not a number", opt, arg, eq + 1);
  l->names[l->n] = arg;
  l->vals[l->n++] = x;
  return CLI_OK;
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The names of one kind of channel joined by commas (the .mat strings); caller frees. */
static char *join_names(const titop_sim *sim, titop_chan kind, size_t n) {
  size_t len = 1;
  for (size_t i = 0; i < n; i++) len += strlen(titop_sim_get_name(sim, kind, i)) + 1;
  char *s = malloc(len), *p = s;
  if (!s) return NULL;
  *p = '\0';
  for (size_t i = 0; i < n; i++) p += sprintf(p, "%s%s", i ? "," : "", titop_sim_get_name(sim, kind, i));
  return s;
}

/* A series as an nsamp x nrow matrix (one column per channel), from the library's nrow x nsamp. */
static double *transposed(const double *d, size_t nrow, size_t ns) {
  double *t = malloc((nrow * ns > 0 ? nrow * ns : 1) * sizeof *t);
  if (!t) return NULL;
  for (size_t k = 0; k < ns; k++)
    for (size_t j = 0; j < nrow; j++) t[k + ns * j] = d[j + nrow * k];
  return t;
}

/* run.mat: t (ns x 1), x (ns x nx), y (ns x ny), u (ns x nu), the names, the settings, status. */
static int write_mat(const sim_args *a, titop_sim *sim, const char *status, const titop_spec *spec) {
  const titop_sim_series ser[4] = {TITOP_SIM_TIME, TITOP_SIM_STATES, TITOP_SIM_OUTPUTS, TITOP_SIM_INPUTS};
  double *m[4] = {NULL, NULL, NULL, NULL};
  size_t rows[4] = {0, 0, 0, 0}, ns = 0;
  char *xn = NULL, *yn = NULL, *un = NULL;
  int rc = CLI_OK;
  for (int k = 0; k < 4 && rc == CLI_OK; k++) {
    const double *d;
    titop_status st = titop_sim_history(sim, ser[k], &d, &rows[k], &ns);
    if (st < 0) rc = cli_fail("sim", st);
    else if (!(m[k] = transposed(d, rows[k], ns))) rc = cli_fail("sim", TITOP_E_NOMEM);
  }
  if (rc == CLI_OK) {
    xn = join_names(sim, TITOP_CHAN_STATE, rows[1]);
    yn = join_names(sim, TITOP_CHAN_OUTPUT, rows[2]);
    un = join_names(sim, TITOP_CHAN_INPUT, rows[3]);
    if (!xn || !yn || !un) rc = cli_fail("sim", TITOP_E_NOMEM);
  }
  if (rc == CLI_OK) {
    /* [duration, step, record interval (0: every step), seed (-1: none given)] */
    double settings[4] = {a->duration, a->step, a->record, a->have_seed ? (double)a->seed : -1.0};
    titop_io_array v[] = {{"t", ns, 1, m[0], NULL},
                          {"x", ns, rows[1], m[1], NULL},
                          {"y", ns, rows[2], m[2], NULL},
                          {"u", ns, rows[3], m[3], NULL},
                          {"state_names", 0, 0, NULL, xn},
                          {"output_names", 0, 0, NULL, yn},
                          {"input_names", 0, 0, NULL, un},
                          {"settings", 1, 4, settings, NULL},
                          {"method", 0, 0, NULL, cli_method_name(a->method)},
                          {"spec", 0, 0, NULL, titop_spec_name(spec)[0] ? titop_spec_name(spec) : a->spec},
                          {"controller", 0, 0, NULL, a->controller ? a->controller : ""},
                          {"status", 0, 0, NULL, status}};
    titop_status st = titop_io_write_mat_arrays(a->out, sizeof v / sizeof v[0], v, "sim");
    if (st < 0) rc = cli_fail("sim", st);
  }
  for (int k = 0; k < 4; k++) free(m[k]);
  free(xn);
  free(yn);
  free(un);
  return rc;
}

/* DIR/states.csv, outputs.csv, inputs.csv: header t,<names>, one row per sample (%.17g). All
 * three are written and synced under temporary names, then renamed. */
static int write_csv(const sim_args *a, titop_sim *sim) {
  static const char *const file[3] = {"states.csv", "outputs.csv", "inputs.csv"};
  const titop_sim_series ser[3] = {TITOP_SIM_STATES, TITOP_SIM_OUTPUTS, TITOP_SIM_INPUTS};
  const titop_chan kind[3] = {TITOP_CHAN_STATE, TITOP_CHAN_OUTPUT, TITOP_CHAN_INPUT};
  cli_afile af[3];
  memset(af, 0, sizeof af);
  const double *t;
  size_t one, ns;
  int rc = CLI_OK;
  titop_sim_history(sim, TITOP_SIM_TIME, &t, &one, &ns);
  for (int f = 0; f < 3 && rc == CLI_OK; f++) {
    size_t len = strlen(a->csv) + strlen(file[f]) + 2;
    char *path = malloc(len);
    if (!path) {
      rc = cli_fail("sim", TITOP_E_NOMEM);
      break;
    }
    snprintf(path, len, "%s/%s", a->csv, file[f]);
    rc = cli_afile_open("sim", path, 1, &af[f]);
    free(path);
    if (rc != CLI_OK) break;
    const double *d;
    size_t nrow, n2;
    titop_sim_history(sim, ser[f], &d, &nrow, &n2);
    fprintf(af[f].fp, "t");
    for (size_t j = 0; j < nrow; j++) fprintf(af[f].fp, ",%s", titop_sim_get_name(sim, kind[f], j));
    fputc('\n', af[f].fp);
    for (size_t k = 0; k < ns; k++) {
      fprintf(af[f].fp, "%.17g", t[k]);
      for (size_t j = 0; j < nrow; j++) fprintf(af[f].fp, ",%.17g", d[j + nrow * k]);
      fputc('\n', af[f].fp);
    }
  }
  for (int f = 0; f < 3 && rc == CLI_OK; f++) rc = cli_afile_commit("sim", &af[f]);
  for (int f = 0; f < 3; f++) cli_afile_abort(&af[f]);
  return rc;
}

/* Parse the options shared by sim and linearize (lin: only --set, --input, -o). */
static int parse(int argc, char **argv, const cli_verb *v, int lin, sim_args *a) {
  static const struct option opts[] = {{"output", required_argument, NULL, 'o'},
                                       {"set", required_argument, NULL, OPT_SET},
                                       {"input", required_argument, NULL, OPT_INPUT},
                                       {"state", required_argument, NULL, OPT_STATE},
                                       {"csv", required_argument, NULL, OPT_CSV},
                                       {"duration", required_argument, NULL, OPT_DURATION},
                                       {"seed", required_argument, NULL, OPT_SEED},
                                       {"method", required_argument, NULL, OPT_METHOD},
                                       {"step", required_argument, NULL, OPT_STEP},
                                       {"record", required_argument, NULL, OPT_RECORD},
                                       {"rtol", required_argument, NULL, OPT_RTOL},
                                       {"atol", required_argument, NULL, OPT_ATOL},
                                       {"controller", required_argument, NULL, OPT_CONTROLLER},
                                       {"controller-args", required_argument, NULL, OPT_CONTROLLER_ARGS},
                                       {"quiet", no_argument, NULL, OPT_QUIET},
                                       {"ideal", no_argument, NULL, OPT_IDEAL},
                                       {"with-effects", no_argument, NULL, OPT_EFFECTS},
                                       {"scenario", required_argument, NULL, OPT_SCENARIO},
                                       {NULL, 0, NULL, 0}};
  int c, rc = CLI_OK;
  optind = 1;
  opterr = 0;
  while (rc == CLI_OK && (c = getopt_long(argc, argv, "o:", opts, NULL)) != -1) {
    char *end = NULL;
    double *dst = NULL;
    const char *oname = argv[optind - 1];
    if (lin && c != 'o' && c != OPT_SET && c != OPT_INPUT && c != OPT_STATE && c != OPT_EFFECTS && c != '?')
      return cli_usage(v, "unknown option %s", oname);
    if (!lin && c == OPT_EFFECTS) return cli_usage(v, "unknown option %s", oname);
    switch (c) {
      case 'o': a->out = optarg; break;
      case OPT_CSV: a->csv = optarg; break;
      case OPT_SET: rc = kv_add(&a->set, optarg, "--set", v); break;
      case OPT_INPUT: rc = kv_add(&a->input, optarg, "--input", v); break;
      case OPT_STATE: rc = kv_add(&a->state, optarg, "--state", v); break;
      case OPT_CONTROLLER: a->controller = optarg; break;
      case OPT_CONTROLLER_ARGS: a->ctl_args = optarg; break;
      case OPT_SCENARIO: a->scenario = optarg; break;
      case OPT_QUIET: a->quiet = 1; break;
      case OPT_IDEAL: a->ideal = 1; break;
      case OPT_EFFECTS: a->effects = 1; break;
      case OPT_METHOD:
        if (!cli_method_parse(optarg, &a->method)) rc = cli_usage(v, "--method %s: expected rk4, exprk4 or cvode", optarg);
        break;
      case OPT_SEED:
        a->seed = strtoull(optarg, &end, 0);
        if (!end || end == optarg || *end || optarg[0] == '-')
          rc = cli_usage(v, "--seed %s: expected a non-negative integer", optarg);
        a->have_seed = 1;
        break;
      case OPT_DURATION: dst = &a->duration; a->have_duration = 1; break;
      case OPT_STEP: dst = &a->step; break;
      case OPT_RECORD: dst = &a->record; break;
      case OPT_RTOL: dst = &a->rtol; break;
      case OPT_ATOL: dst = &a->atol; break;
      default: return cli_usage(v, "unknown option or missing value: %s", oname);
    }
    if (dst) {
      *dst = strtod(optarg, &end);
      if (!end || end == optarg || *end || !isfinite(*dst) || *dst < 0.0 || (*dst == 0.0 && c != OPT_DURATION))
        rc = cli_usage(v, "%s %s: expected a number > 0", oname, optarg);
    }
  }
  if (rc != CLI_OK) return rc;
  if (optind != argc - 1) return cli_usage(v, optind >= argc ? "expected a SPEC" : "expected one SPEC, got more");
  a->spec = argv[optind];
  if (!lin && !a->out && !a->csv) return cli_usage(v, "-o run.mat or --csv DIR is required");
  if (a->scenario && (a->have_duration || a->input.n || a->state.n || a->ideal || a->record > 0.0))
    return cli_usage(v, "--scenario flies the scenario's timeline: no --duration, --input, --state, --ideal or --record");
  if (lin && !a->out) return cli_usage(v, "-o lin.mat is required");
  return CLI_OK;
}

static int args_alloc(sim_args *a, int argc) {
  memset(a, 0, sizeof *a);
  kv_list *l[3] = {&a->set, &a->input, &a->state};
  for (int k = 0; k < 3; k++) {
    l[k]->names = calloc((size_t)argc + 1, sizeof *l[k]->names);
    l[k]->vals = calloc((size_t)argc + 1, sizeof *l[k]->vals);
    if (!l[k]->names || !l[k]->vals) return CLI_BAD_INPUT;
  }
  a->rtol = 1e-8;
  a->atol = 1e-10;
  return CLI_OK;
}

static void args_free(sim_args *a) {
  kv_list *l[3] = {&a->set, &a->input, &a->state};
  for (int k = 0; k < 3; k++) {
    free(l[k]->names);
    free(l[k]->vals);
  }
}

/* Read the spec and create the simulation at the --set values, with --input commands and
 * --state components applied. */
static int make_sim(const char *verb, const sim_args *a, titop_spec **spec, titop_sim **sim) {
  titop_status st = titop_spec_read_file(a->spec, spec);
  if (st < 0) return cli_fail(verb, st);
  st = titop_sim_new(*spec, a->set.n, (const char *const *)a->set.names, a->set.vals, sim);
  if (st < 0) return cli_fail(verb, st);
  if (st > 0) fprintf(stderr, "titop %s: warning: %s\n", verb, titop_errmsg());
  if (a->ideal && (st = titop_sim_set_effects(*sim, 0u)) < 0) return cli_fail(verb, st);
  if (a->have_seed && (st = titop_sim_set_seed(*sim, (uint64_t)a->seed)) < 0) return cli_fail(verb, st);
  for (size_t i = 0; i < a->input.n; i++)
    if ((st = titop_sim_set_input(*sim, a->input.names[i], a->input.vals[i])) < 0) return cli_fail(verb, st);
  if (a->state.n) {
    size_t nx;
    titop_sim_dims(*sim, &nx, NULL, NULL);
    double *x = calloc(nx, sizeof *x);
    if (!x) return cli_fail(verb, TITOP_E_NOMEM);
    titop_sim_get_state(*sim, nx, x);
    for (size_t i = 0; i < a->state.n; i++) {
      size_t k;
      if ((st = titop_sim_find(*sim, TITOP_CHAN_STATE, a->state.names[i], &k)) < 0) {
        free(x);
        return cli_fail(verb, st);
      }
      x[k] = a->state.vals[i];
    }
    st = titop_sim_set_state(*sim, nx, x);
    free(x);
    if (st < 0) return cli_fail(verb, st);
  }
  return CLI_OK;
}

/* ---- titop sim --scenario: the scenario's timeline with its controllers (titop/mission.h) ---- */

static int sim_scenario(sim_args *a) {
  titop_spec *spec = NULL;
  titop_scenario *sc = NULL;
  titop_mission *m = NULL;
  titop_status st;
  int rc = CLI_OK;
  char status[1024] = "ok";
  if ((st = titop_scenario_read_file(a->scenario, &sc)) < 0 || (st = titop_spec_read_file(a->spec, &spec)) < 0 ||
      (st = titop_mission_new(spec, sc, a->set.n, (const char *const *)a->set.names, a->set.vals, &m)) < 0 ||
      (a->controller && (st = titop_mission_set_controller(m, a->controller, a->ctl_args)) < 0) ||
      (a->have_seed && (st = titop_mission_set_seed(m, (uint64_t)a->seed)) < 0) ||
      ((a->step > 0.0 || a->method != TITOP_SIM_RK4) &&
       (st = titop_mission_set_method(m, a->method, a->step > 0.0 ? a->step : 5e-3)) < 0))
    rc = cli_fail("sim", st);
  if (rc == CLI_OK) {
    titop_sim_get_method(titop_mission_sim(m), NULL, &a->step, NULL, NULL);
    a->duration = titop_scenario_duration(sc);
    if (!a->quiet) fprintf(stderr, "titop sim: %s: the timeline of %s (%g s)\n", a->spec, a->scenario, a->duration);
    if ((st = titop_mission_run(m)) < 0) {
      snprintf(status, sizeof status, "%s (%s)", titop_errmsg(), titop_status_name(st));
      rc = cli_fail("sim", st);
    }
    int wrc = a->out ? write_mat(a, titop_mission_sim(m), status, spec) : CLI_OK;
    if (wrc == CLI_OK && a->csv) wrc = write_csv(a, titop_mission_sim(m));
    if (rc == CLI_OK) rc = wrc;
  }
  titop_mission_free(m);
  titop_scenario_free(sc);
  titop_spec_free(spec);
  return rc;
}

/* ---- titop sim -------------------------------------------------------------------------- */

int cmd_sim(int argc, char **argv) {
  const cli_verb *v = cli_find_verb("sim");
  sim_args a;
  titop_spec *spec = NULL;
  titop_sim *sim = NULL;
  titop_sim_plugin *plug = NULL;
  int rc = args_alloc(&a, argc);
  if (rc != CLI_OK) {
    args_free(&a);
    return cli_fail("sim", TITOP_E_NOMEM);
  }
  rc = parse(argc, argv, v, 0, &a);
  if (rc == CLI_OK && a.scenario) {
    rc = sim_scenario(&a);
    args_free(&a);
    return rc;
  }
  if (rc == CLI_OK) rc = make_sim("sim", &a, &spec, &sim);
  titop_status st = TITOP_OK;
  if (rc == CLI_OK && a.step == 0.0) titop_sim_get_method(sim, NULL, &a.step, NULL, NULL); /* the spec's grid */
  if (rc == CLI_OK && (st = titop_sim_set_method(sim, a.method, a.step, a.rtol, a.atol)) < 0) rc = cli_fail("sim", st);
  if (rc == CLI_OK && a.controller && (st = titop_sim_plugin_new(sim, a.controller, a.ctl_args, &plug)) < 0)
    rc = cli_fail("sim", st);
  if (rc == CLI_OK && a.record > 0.0 && (st = titop_sim_set_record_interval(sim, a.record)) < 0)
    rc = cli_fail("sim", st);
  double T = a.have_duration ? a.duration : DEFAULT_DURATION;
  a.duration = T;
  char status[1024] = "ok";
  int ran = 0;
  if (rc == CLI_OK) {
    size_t nx, nu, ny;
    titop_sim_dims(sim, &nx, &nu, &ny);
    double rate = 0.0;
    if (plug) titop_sim_plugin_get(plug, &rate, NULL, NULL);
    if (!a.quiet)
      fprintf(stderr, "titop sim: %s: %zu states, %zu commands, %zu outputs; %s, %g s%s%s\n", a.spec, nx, nu, ny,
              a.method == TITOP_SIM_CVODE ? "CVODE" : a.method == TITOP_SIM_EXPRK4 ? "EXPRK4" : "RK4", T, plug ? ", controller " : "",
              plug ? a.controller : "");
    /* about PROGRESS_CHUNKS pieces, each a whole number of controller periods and records */
    double piece = T;
    if (T > 0.0) {
      double nsteps = floor(T / a.step + 0.5), per = 1.0;
      if (rate > 0.0) per = floor(1.0 / (rate * a.step) + 0.5);
      double k = fmax(per, ceil(nsteps / PROGRESS_CHUNKS / per) * per);
      if (k < nsteps) piece = k * a.step;
    }
    double t0 = now(), last = t0, done = 0.0;
    int shown = 0;
    ran = 1;
    while (st >= 0 && done < T - 1e-12 * T) {
      double d = fmin(piece, T - done);
      if (T - done - d < 1e-9 * piece) d = T - done;
      st = titop_sim_run(sim, d);
      if (st < 0) break;
      done += d;
      double w = now();
      if (!a.quiet && (w - last >= PROGRESS_WALL || done >= T - 1e-12 * T)) {
        last = w;
        shown = 1;
        fprintf(stderr, "\rtitop sim: run 1 of 1: t = %.6g of %g s (%3.0f %%), %.3g x real time", titop_sim_time(sim),
                T, 100.0 * done / (T > 0 ? T : 1), w > t0 ? done / (w - t0) : 0.0);
        fflush(stderr);
      }
    }
    if (shown) fputc('\n', stderr);
    if (st < 0) {
      snprintf(status, sizeof status, "%s (%s)", titop_errmsg(), titop_status_name(st));
      rc = cli_fail("sim", st);
      fprintf(stderr, "titop sim: stopped at t = %.9g s; writing the histories recorded so far\n", titop_sim_time(sim));
    }
  }
  if (ran) {
    int wrc = CLI_OK;
    if (a.out) wrc = write_mat(&a, sim, status, spec);
    if (wrc == CLI_OK && a.csv) wrc = write_csv(&a, sim);
    if (wrc == CLI_OK && !a.quiet) {
      const double *d;
      size_t one, ns;
      titop_sim_history(sim, TITOP_SIM_TIME, &d, &one, &ns);
      if (a.out) printf("wrote %s: %zu samples of t, x, y, u with their names\n", a.out, ns);
      if (a.csv) printf("wrote states.csv, outputs.csv, inputs.csv in %s\n", a.csv);
    }
    if (rc == CLI_OK) rc = wrc;
  }
  titop_sim_free(sim);
  titop_sim_plugin_free(plug);
  titop_spec_free(spec);
  args_free(&a);
  return rc;
}

/* ---- titop linearize -------------------------------------------------------------------- */

int cmd_linearize(int argc, char **argv) {
  const cli_verb *v = cli_find_verb("linearize");
  sim_args a;
  titop_spec *spec = NULL;
  titop_sim *sim = NULL;
  titop_ss *g = NULL;
  int rc = args_alloc(&a, argc);
  if (rc != CLI_OK) {
    args_free(&a);
    return cli_fail("linearize", TITOP_E_NOMEM);
  }
  rc = parse(argc, argv, v, 1, &a);
  a.ideal = !a.effects; /* the LFT's physics: no environment, friction, saturation, noise */
  if (rc == CLI_OK) rc = make_sim("linearize", &a, &spec, &sim);
  titop_status st;
  if (rc == CLI_OK && (st = titop_sim_linearize(sim, &g)) < 0) rc = cli_fail("linearize", st);
  if (rc == CLI_OK && (st = titop_io_write_mat_ss(a.out, g)) < 0) rc = cli_fail("linearize", st);
  if (rc == CLI_OK) {
    size_t nx, nu, ny;
    titop_ss_dims(g, &nx, &nu, &ny);
    printf("linearised %s about rest (%zu parameter%s set): %zu states, %zu inputs, %zu outputs\n", a.spec, a.set.n,
           a.set.n == 1 ? "" : "s", nx, nu, ny);
    printf("wrote %s\n", a.out);
  }
  titop_ss_free(g);
  titop_sim_free(sim);
  titop_spec_free(spec);
  args_free(&a);
  return rc;
}
