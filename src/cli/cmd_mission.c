/* cmd_mission.c -- `titop mission SPEC --scenario FILE ... -o DIR` (issue 9, docs/mission.md
 * section 7): fly the scenario's timeline on the nonlinear simulator with the baseline laws (or a
 * user controller library), judge every requirement, and write the report directory:
 *   DIR/run.mat       t, y, u with output_names, input_names (the simulator's histories)
 *   DIR/mission.mat   t, y = the mission channels (true and measured errors, guidance, phase) with
 *                     output_names (those the spacecraft has: no los.* without a LOS output):
 *                     `titop metrics DIR/mission.mat --signal att.x ...` reads it
 *   DIR/results.json  the phases, the compliance table, the science time, the settings
 *   DIR/report.md, DIR/index.html and the PNG plots   drawn by scripts/mission_report.py
 * Each file is written atomically; a run that fails part-way still writes what it recorded (the
 * results say why) and exits 1. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "cli.h"
#include "titop/mission.h"

#define PROGRESS_WALL 0.25 /* s of wall-clock time between two progress lines */
#define RAD2AS 206264.80624709636 /* arcsec per rad: the report's unit */

enum { OPT_SCENARIO = 1300, OPT_CONTROLLER, OPT_CONTROLLER_ARGS, OPT_NOREPORT, OPT_MARGINS, OPT_METHOD, OPT_STEP, OPT_BUDGET };
#define DEFAULT_MARGIN_SAMPLES 20 /* sampled spacecraft for the margins, besides the nominal */
#define MARGIN_SEED 1             /* their seed (titop_lft_sample), also the budget's */
#define DEFAULT_BUDGET_SAMPLES 0  /* sampled spacecraft for the budget, besides the nominal */

typedef struct mission_args {
  const char *spec, *scenario, *out, *controller, *ctl_args;
  size_t nset;
  char **names;
  double *vals;
  int have_seed, quiet, noreport;
  long margins, budget;
  int have_method;
  titop_sim_method method;
  double step;
  unsigned long long seed;
} mission_args;

typedef struct progress {
  double t0, last;
  int quiet, shown;
} progress;

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void on_progress(void *user, double t, double duration) {
  progress *p = user;
  double w = now();
  if (p->quiet || (w - p->last < PROGRESS_WALL && t < duration)) return;
  p->last = w;
  p->shown = 1;
  fprintf(stderr, "\rtitop mission: t = %.6g of %g s (%3.0f %%), %.3g x real time", t, duration,
          100.0 * t / (duration > 0 ? duration : 1), w > p->t0 ? t / (w - p->t0) : 0.0);
  fflush(stderr);
}

static int parse(int argc, char **argv, const cli_verb *v, mission_args *a) {
  static const struct option opts[] = {{"output", required_argument, NULL, 'o'},
                                       {"scenario", required_argument, NULL, OPT_SCENARIO},
                                       {"set", required_argument, NULL, OPT_SET},
                                       {"seed", required_argument, NULL, OPT_SEED},
                                       {"controller", required_argument, NULL, OPT_CONTROLLER},
                                       {"controller-args", required_argument, NULL, OPT_CONTROLLER_ARGS},
                                       {"no-report", no_argument, NULL, OPT_NOREPORT},
                                       {"margins", required_argument, NULL, OPT_MARGINS},
                                       {"budget", required_argument, NULL, OPT_BUDGET},
                                       {"method", required_argument, NULL, OPT_METHOD},
                                       {"step", required_argument, NULL, OPT_STEP},
                                       {"quiet", no_argument, NULL, OPT_QUIET},
                                       {NULL, 0, NULL, 0}};
  int c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "o:", opts, NULL)) != -1) {
    char *end = NULL, *eq;
    const char *oname = argv[optind - 1];
    switch (c) {
      case 'o': a->out = optarg; break;
      case OPT_SCENARIO: a->scenario = optarg; break;
      case OPT_CONTROLLER: a->controller = optarg; break;
      case OPT_CONTROLLER_ARGS: a->ctl_args = optarg; break;
      case OPT_NOREPORT: a->noreport = 1; break;
      case OPT_METHOD:
        a->have_method = 1;
        if (!cli_method_parse(optarg, &a->method)) return cli_usage(v, "--method %s: expected rk4, exprk4 or cvode", optarg);
        break;
      case OPT_STEP:
        a->step = strtod(optarg, &end);
        if (!end || end == optarg || *end || !(a->step > 0.0) || !isfinite(a->step))
          return cli_usage(v, "--step %s: expected a number > 0", optarg);
        break;
      case OPT_MARGINS:
        a->margins = strtol(optarg, &end, 10);
        if (!end || end == optarg || *end || a->margins < -1)
          return cli_usage(v, "--margins %s: expected a number of samples >= 0 (-1: none)", optarg);
        break;
      case OPT_BUDGET:
        a->budget = strtol(optarg, &end, 10);
        if (!end || end == optarg || *end || a->budget < -1)
          return cli_usage(v, "--budget %s: expected a number of samples >= 0 (-1: none)", optarg);
        break;
      case OPT_QUIET: a->quiet = 1; break;
      case OPT_SEED:
        a->seed = strtoull(optarg, &end, 0);
        if (!end || end == optarg || *end || optarg[0] == '-')
          return cli_usage(v, "--seed %s: expected a non-negative integer", optarg);
        a->have_seed = 1;
        break;
      case OPT_SET:
        eq = strchr(optarg, '=');
        if (!eq || eq == optarg) return cli_usage(v, "--set %s: expected NAME=VALUE", optarg);
        *eq = '\0';
        a->vals[a->nset] = strtod(eq + 1, &end);
        if (!end || end == eq + 1 || *end) return cli_usage(v, "--set %s=%s: VALUE is not a number", optarg, eq + 1);
        a->names[a->nset++] = optarg;
        break;
      default: return cli_usage(v, "unknown option or missing value: %s", oname);
    }
  }
  if (optind != argc - 1) return cli_usage(v, optind >= argc ? "expected a SPEC" : "expected one SPEC, got more");
  a->spec = argv[optind];
  if (!a->scenario) return cli_usage(v, "--scenario FILE is required");
  if (!a->out) return cli_usage(v, "-o DIR is required");
  return CLI_OK;
}

/* The names of one kind of channel joined by commas (the .mat strings); caller frees. */
static char *join(size_t n, const char *(*get)(const void *, size_t), const void *ctx) {
  size_t len = 1;
  for (size_t i = 0; i < n; i++) len += strlen(get(ctx, i)) + 1;
  char *s = malloc(len), *p = s;
  if (!s) return NULL;
  *p = '\0';
  for (size_t i = 0; i < n; i++) p += sprintf(p, "%s%s", i ? "," : "", get(ctx, i));
  return s;
}
static const char *get_out(const void *sim, size_t i) { return titop_sim_get_name(sim, TITOP_CHAN_OUTPUT, i); }
static const char *get_in(const void *sim, size_t i) { return titop_sim_get_name(sim, TITOP_CHAN_INPUT, i); }
static const char *get_ch(const void *ctx, size_t i) {
  (void)ctx;
  return titop_mission_channel(i);
}

/* rows x ns (library layout, row0 offset) to ns x rows columns */
static double *columns(const double *d, size_t ld, size_t row0, size_t nrow, size_t ns) {
  double *t = malloc((nrow * ns > 0 ? nrow * ns : 1) * sizeof *t);
  if (!t) return NULL;
  for (size_t k = 0; k < ns; k++)
    for (size_t j = 0; j < nrow; j++) t[k + ns * j] = d[row0 + j + ld * k];
  return t;
}

static int write_mats(const mission_args *a, titop_mission *m, const char *status) {
  titop_sim *sim = titop_mission_sim(m);
  const double *d;
  size_t nr, ns, ny, nu, nx;
  char path[4096];
  int rc = CLI_OK;
  titop_sim_dims(sim, &nx, &nu, &ny);
  double *t = NULL, *y = NULL, *u = NULL, *mt = NULL, *my = NULL;
  char *yn = join(ny, get_out, sim), *un = join(nu, get_in, sim), *cn = join(TITOP_MISSION_NCHAN, get_ch, NULL);
  titop_sim_history(sim, TITOP_SIM_TIME, &d, &nr, &ns);
  t = columns(d, 1, 0, 1, ns);
  titop_sim_history(sim, TITOP_SIM_OUTPUTS, &d, &nr, &ns);
  y = columns(d, nr, 0, nr, ns);
  titop_sim_history(sim, TITOP_SIM_INPUTS, &d, &nr, &ns);
  u = columns(d, nr, 0, nr, ns);
  size_t mnr, mns;
  titop_mission_history(m, &d, &mnr, &mns);
  mt = columns(d, mnr, 0, 1, mns);
  my = columns(d, mnr, 1, mnr - 1, mns);
  size_t nkeep = 0; /* the channels this spacecraft has: a channel NaN throughout (no LOS) is left out */
  if (my && cn) {
    char *q = cn;
    cn[0] = '\0';
    for (size_t j = 0; j < mnr - 1; j++) {
      int fin = 1;
      for (size_t k = 0; k < mns && fin; k++) fin = isfinite(my[k + mns * j]);
      if (!fin) continue;
      if (nkeep != j) memmove(my + mns * nkeep, my + mns * j, mns * sizeof *my);
      q += sprintf(q, "%s%s", nkeep ? "," : "", titop_mission_channel(j));
      nkeep++;
    }
  }
  if (!yn || !un || !cn || !t || !y || !u || !mt || !my) rc = cli_fail("mission", TITOP_E_NOMEM);
  if (rc == CLI_OK) {
    titop_io_array v[] = {{"t", ns, 1, t, NULL},           {"y", ns, ny, y, NULL},
                          {"u", ns, nu, u, NULL},           {"output_names", 0, 0, NULL, yn},
                          {"input_names", 0, 0, NULL, un},  {"spec", 0, 0, NULL, a->spec},
                          {"status", 0, 0, NULL, status}};
    snprintf(path, sizeof path, "%s/run.mat", a->out);
    titop_status st = titop_io_write_mat_arrays(path, sizeof v / sizeof v[0], v, "mission");
    if (st < 0) rc = cli_fail("mission", st);
  }
  if (rc == CLI_OK) {
    titop_io_array v[] = {{"t", mns, 1, mt, NULL},
                          {"y", mns, nkeep, my, NULL},
                          {"output_names", 0, 0, NULL, cn},
                          {"status", 0, 0, NULL, status}};
    snprintf(path, sizeof path, "%s/mission.mat", a->out);
    titop_status st = titop_io_write_mat_arrays(path, sizeof v / sizeof v[0], v, "mission");
    if (st < 0) rc = cli_fail("mission", st);
  }
  free(t), free(y), free(u), free(mt), free(my), free(yn), free(un), free(cn);
  return rc;
}

static cJSON *num(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

/* results.json: what the report shows, every number as the library computed it. */
static int write_results(const mission_args *a, titop_mission *m, const titop_scenario *sc, const char *status,
                         double wall, size_t nmar, const titop_mission_margin *mar, size_t nbud,
                         const titop_mission_budget_entry *bud) {
  cJSON *root = cJSON_CreateObject(), *ph = cJSON_AddArrayToObject(root, "phases"),
        *rq = cJSON_AddArrayToObject(root, "requirements");
  cJSON_AddStringToObject(root, "scenario", titop_scenario_name(sc));
  cJSON_AddStringToObject(root, "scenario_file", a->scenario);
  cJSON_AddStringToObject(root, "spec", a->spec);
  cJSON_AddStringToObject(root, "controller", a->controller ? a->controller : "baseline");
  cJSON_AddItemToObject(root, "seed", a->have_seed ? cJSON_CreateNumber((double)a->seed) : cJSON_CreateNull());
  cJSON *set = cJSON_AddObjectToObject(root, "parameters");
  for (size_t i = 0; i < a->nset; i++) cJSON_AddNumberToObject(set, a->names[i], a->vals[i]);
  cJSON_AddStringToObject(root, "status", status);
  cJSON_AddNumberToObject(root, "duration", titop_scenario_duration(sc));
  cJSON_AddItemToObject(root, "science_time", num(titop_mission_science_time(m)));
  cJSON_AddNumberToObject(root, "wall_time", wall);
  int all = 1;
  for (size_t i = 0; i < titop_scenario_nphases(sc); i++) {
    titop_scenario_phase p;
    double t0, t1;
    titop_scenario_get_phase(sc, i, &p);
    titop_mission_phase_time(m, i, &t0, &t1);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", p.name);
    cJSON_AddStringToObject(o, "controller", p.controller ? p.controller : p.name);
    cJSON_AddItemToObject(o, "start", num(t0));
    cJSON_AddItemToObject(o, "end", num(t1));
    cJSON_AddItemToArray(ph, o);
  }
  static const char *const axis[4] = {"x", "y", "z", "los"};
  for (size_t i = 0; i < titop_mission_nreqs(m); i++) {
    titop_mission_result r;
    titop_scenario_req q;
    if (titop_mission_get_result(m, i, &r) < 0) continue;
    titop_scenario_get_req(sc, i, &q);
    titop_scenario_phase p;
    titop_scenario_get_phase(sc, q.phase, &p);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", r.name);
    cJSON_AddStringToObject(o, "phase", p.name);
    cJSON_AddStringToObject(o, "index", r.label);
    cJSON_AddStringToObject(o, "signal", q.signal == TITOP_SIGNAL_ATTITUDE ? "attitude" : "los");
    cJSON_AddNumberToObject(o, "probability", q.probability);
    cJSON_AddNumberToObject(o, "dt", q.metric.dt);
    cJSON_AddNumberToObject(o, "dts", q.metric.dts);
    cJSON_AddBoolToObject(o, "evaluated", r.evaluated);
    cJSON_AddBoolToObject(o, "pass", r.pass);
    cJSON_AddItemToObject(o, "value", num(r.value));
    cJSON_AddItemToObject(o, "bound", num(r.bound));
    cJSON_AddItemToObject(o, "margin", num(r.margin));
    cJSON_AddItemToObject(o, "value_arcsec", num(r.value * RAD2AS));
    cJSON_AddItemToObject(o, "bound_arcsec", num(r.bound * RAD2AS));
    cJSON_AddStringToObject(o, "worst_axis", r.evaluated ? axis[r.worst_axis] : "");
    cJSON_AddItemToObject(o, "t0", num(r.t0));
    cJSON_AddItemToObject(o, "t1", num(r.t1));
    cJSON_AddNumberToObject(o, "samples", (double)r.nsamples);
    cJSON_AddItemToArray(rq, o);
    all &= r.evaluated && r.pass;
  }
  cJSON_AddBoolToObject(root, "all_pass", all);
  /* the margins: per phase the worst over the samples, and every sample */
  cJSON *mg = cJSON_AddArrayToObject(root, "margins");
  for (size_t i = 0; i < nmar; i++) {
    const titop_mission_margin *r = &mar[i];
    titop_scenario_phase p;
    titop_scenario_get_phase(sc, r->phase, &p);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "phase", p.name);
    cJSON_AddNumberToObject(o, "sample", (double)r->sample);
    cJSON_AddBoolToObject(o, "stable", r->stable);
    double gm = INFINITY, pm = INFINITY, al = INFINITY;
    for (int k = 0; k < 3; k++) gm = fmin(gm, r->gm_db[k]), pm = fmin(pm, r->pm_deg[k]), al = fmin(al, r->alpha[k]);
    cJSON_AddItemToObject(o, "disk_alpha", num(al));
    cJSON_AddItemToObject(o, "gain_margin_db", num(gm));
    cJSON_AddItemToObject(o, "phase_margin_deg", num(pm));
    cJSON_AddItemToObject(o, "multi_alpha", num(r->multi_alpha));
    cJSON_AddItemToObject(o, "multi_gain_margin_db", num(r->multi_gm_db));
    cJSON_AddItemToObject(o, "multi_phase_margin_deg", num(r->multi_pm_deg));
    cJSON_AddBoolToObject(o, "meets_6db_30deg", r->stable && gm >= 6.0 && pm >= 30.0);
    /* the classical margins of the same loops, the worst axis of each (disk-based <= classical) */
    double up = INFINITY, down = -INFINITY, cpm = INFINITY, dm = INFINITY, wu = NAN, wd = NAN, wp = NAN;
    for (int k = 0; k < 3 && r->stable; k++) {
      if (r->cgm_up_db[k] < up) up = r->cgm_up_db[k], wu = r->w_gm_up[k];
      if (r->cgm_down_db[k] > down) down = r->cgm_down_db[k], wd = r->w_gm_down[k];
      if (fabs(r->cpm_deg[k]) < cpm) cpm = fabs(r->cpm_deg[k]), wp = r->w_pm[k];
      dm = fmin(dm, r->dm[k]);
    }
    cJSON_AddItemToObject(o, "classical_gm_up_db", num(r->stable ? up : NAN));
    cJSON_AddItemToObject(o, "classical_w_gm_up", num(wu));
    cJSON_AddItemToObject(o, "classical_gm_down_db", num(r->stable ? down : NAN));
    cJSON_AddItemToObject(o, "classical_w_gm_down", num(wd));
    cJSON_AddItemToObject(o, "classical_pm_deg", num(r->stable ? cpm : NAN));
    cJSON_AddItemToObject(o, "classical_w_pm", num(wp));
    cJSON_AddItemToObject(o, "delay_margin_s", num(r->stable ? dm : NAN));
    cJSON_AddItemToArray(mg, o);
  }
  /* the frequency-domain budget beside the time-domain value of each requirement */
  cJSON *bg = cJSON_AddArrayToObject(root, "budget");
  for (size_t i = 0; i < nbud; i++) {
    const titop_mission_budget_entry *b = &bud[i];
    titop_mission_result r;
    titop_scenario_req q;
    titop_scenario_phase p;
    titop_scenario_get_req(sc, b->req, &q);
    titop_scenario_get_phase(sc, b->phase, &p);
    int have = titop_mission_get_result(m, b->req, &r) >= 0 && r.evaluated;
    cJSON *o = cJSON_CreateObject(), *sg = cJSON_CreateArray();
    cJSON_AddStringToObject(o, "requirement", q.name);
    cJSON_AddStringToObject(o, "phase", p.name);
    cJSON_AddStringToObject(o, "index", titop_metrics_label(&q.metric));
    cJSON_AddStringToObject(o, "signal", q.signal == TITOP_SIGNAL_ATTITUDE ? "attitude" : "los");
    cJSON_AddNumberToObject(o, "sample", (double)b->sample);
    cJSON_AddBoolToObject(o, "stable", b->stable);
    cJSON_AddBoolToObject(o, "evaluated", b->evaluated);
    for (int k = 0; k < 4; k++) cJSON_AddItemToArray(sg, num(b->evaluated ? b->sigma[k] * RAD2AS : NAN));
    cJSON_AddItemToObject(o, "sigma_arcsec", sg);
    cJSON_AddItemToObject(o, "factor", num(b->evaluated ? b->factor : NAN));
    cJSON_AddStringToObject(o, "worst_axis", b->evaluated ? axis[b->worst_axis] : "");
    cJSON_AddItemToObject(o, "frequency_domain_arcsec", num(b->evaluated ? b->value * RAD2AS : NAN));
    cJSON_AddItemToObject(o, "time_domain_arcsec", num(have && b->sample == 0 ? r.value * RAD2AS : NAN));
    cJSON_AddItemToObject(o, "bound_arcsec", num(b->bound * RAD2AS));
    cJSON_AddItemToObject(o, "relative_error", num(b->evaluated ? b->relerr : NAN));
    cJSON_AddItemToArray(bg, o);
  }
  char *text = cJSON_Print(root), path[4096];
  cJSON_Delete(root);
  if (!text) return cli_fail("mission", TITOP_E_NOMEM);
  snprintf(path, sizeof path, "%s/results.json", a->out);
  cli_afile f;
  int rc = cli_afile_open("mission", path, 1, &f);
  if (rc == CLI_OK) {
    fputs(text, f.fp);
    fputc('\n', f.fp);
    rc = cli_afile_commit("mission", &f);
  }
  cli_afile_abort(&f);
  free(text);
  return rc;
}

int cmd_mission(int argc, char **argv) {
  const cli_verb *v = cli_find_verb("mission");
  mission_args a;
  memset(&a, 0, sizeof a);
  a.margins = DEFAULT_MARGIN_SAMPLES;
  a.budget = DEFAULT_BUDGET_SAMPLES;
  a.names = calloc((size_t)argc + 1, sizeof *a.names);
  a.vals = calloc((size_t)argc + 1, sizeof *a.vals);
  titop_spec *spec = NULL;
  titop_scenario *sc = NULL;
  titop_mission *m = NULL;
  titop_status st = TITOP_OK;
  int rc = a.names && a.vals ? parse(argc, argv, v, &a) : cli_fail("mission", TITOP_E_NOMEM);
  if (rc == CLI_OK && (st = titop_scenario_read_file(a.scenario, &sc)) < 0) rc = cli_fail("mission", st);
  if (rc == CLI_OK && (st = titop_spec_read_file(a.spec, &spec)) < 0) rc = cli_fail("mission", st);
  if (rc == CLI_OK && (st = titop_mission_new(spec, sc, a.nset, (const char *const *)a.names, a.vals, &m)) < 0)
    rc = cli_fail("mission", st);
  if (rc == CLI_OK && st > 0) fprintf(stderr, "titop mission: warning: %s\n", titop_errmsg());
  if (rc == CLI_OK && a.controller && (st = titop_mission_set_controller(m, a.controller, a.ctl_args)) < 0)
    rc = cli_fail("mission", st);
  if (rc == CLI_OK && (a.have_method || a.step > 0.0)) {
    titop_sim_method meth;
    double step;
    titop_sim_get_method(titop_mission_sim(m), &meth, &step, NULL, NULL);
    if ((st = titop_mission_set_method(m, a.have_method ? a.method : meth, a.step > 0.0 ? a.step : step)) < 0)
      rc = cli_fail("mission", st);
  }
  if (rc == CLI_OK && a.have_seed && (st = titop_mission_set_seed(m, (uint64_t)a.seed)) < 0)
    rc = cli_fail("mission", st);
  if (rc == CLI_OK && mkdir(a.out, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "titop mission: %s: cannot create the directory: %s\n", a.out, strerror(errno));
    rc = CLI_BAD_INPUT;
  }
  if (rc == CLI_OK) {
    progress pr = {now(), 0.0, a.quiet, 0};
    char status[1024] = "ok";
    titop_mission_set_progress(m, on_progress, &pr);
    if (!a.quiet)
      fprintf(stderr, "titop mission: %s on %s, %g s, controller %s\n", titop_scenario_name(sc), a.spec,
              titop_scenario_duration(sc), a.controller ? a.controller : "baseline");
    st = titop_mission_run(m);
    if (pr.shown) fputc('\n', stderr);
    if (st < 0) {
      snprintf(status, sizeof status, "%s (%s)", titop_errmsg(), titop_status_name(st));
      rc = cli_fail("mission", st);
    }
    double wall = now() - pr.t0;
    int wrc = write_mats(&a, m, status);
    size_t nmar = 0, cap = 0;
    titop_mission_margin *mar = NULL;
    if (wrc == CLI_OK && !a.controller && a.margins >= 0) { /* the baseline laws' margins on the LFT */
      cap = (size_t)(a.margins + 1) * titop_scenario_nphases(sc);
      mar = calloc(cap, sizeof *mar);
      if (!mar) wrc = cli_fail("mission", TITOP_E_NOMEM);
      else if ((st = titop_mission_margins(m, spec, (size_t)a.margins, MARGIN_SEED, cap, mar, &nmar)) < 0)
        wrc = cli_fail("mission", st);
    }
    size_t nbud = 0;
    titop_mission_budget_entry *bud = NULL;
    if (wrc == CLI_OK && !a.controller && a.budget >= 0) { /* the baseline laws' frequency-domain budget */
      size_t bcap = (size_t)(a.budget + 1) * titop_scenario_nreqs(sc);
      bud = calloc(bcap + 1, sizeof *bud);
      if (!bud) wrc = cli_fail("mission", TITOP_E_NOMEM);
      else if ((st = titop_mission_budget(m, spec, (size_t)a.budget, MARGIN_SEED, bcap, bud, &nbud)) < 0)
        wrc = cli_fail("mission", st);
    }
    if (wrc == CLI_OK) wrc = write_results(&a, m, sc, status, wall, nmar, mar, nbud, bud);
    free(mar);
    free(bud);
    if (wrc == CLI_OK && !a.noreport) wrc = cli_report("mission", a.out);
    if (wrc == CLI_OK && !a.quiet) {
      printf("%-8s %-8s %-12s %12s %12s %8s  %s\n", "req", "phase", "index", "value [as]", "bound [as]", "margin",
             "result");
      for (size_t i = 0; i < titop_mission_nreqs(m); i++) {
        titop_mission_result r;
        titop_scenario_req q;
        titop_scenario_phase p;
        titop_mission_get_result(m, i, &r);
        titop_scenario_get_req(sc, i, &q);
        titop_scenario_get_phase(sc, q.phase, &p);
        printf("%-8s %-8s %-12s %12.4g %12.4g %8.3f  %s\n", r.name, p.name, r.label, r.value * RAD2AS,
               r.bound * RAD2AS, r.margin, !r.evaluated ? "not evaluated" : r.pass ? "pass" : "FAIL");
      }
      printf("science time %.1f s; wrote %s/{run.mat, mission.mat, results.json%s}\n", titop_mission_science_time(m),
             a.out, a.noreport ? "" : ", report.md, index.html, *.png");
    }
    if (rc == CLI_OK) rc = wrc;
  }
  titop_mission_free(m);
  titop_scenario_free(sc);
  titop_spec_free(spec);
  free(a.names);
  free(a.vals);
  return rc;
}
