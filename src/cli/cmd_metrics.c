/* cmd_metrics.c -- `titop metrics RUN --signal NAMES --index I ...`: ESA pointing indices of
 * recorded time histories (titop/metrics.h, docs/metrics.md).
 *
 * RUN is a `titop sim` run file (t and the outputs y with output_names; --series x|u for the
 * states or inputs) or a CSV file whose first column is the time and whose header names the
 * channels (the files of `titop sim --csv`). Each --signal is one channel (one axis) or two
 * (the 2-axis angle sqrt(a^2 + b^2)); the samples with --from <= t <= --to are used.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* the numeric options first and in this order: they index num[] in cmd_metrics */
enum { OPT_DT = 1200, OPT_DTS, OPT_P, OPT_FROM, OPT_TO, OPT_BOUND, OPT_SIGNAL, OPT_INDEX, OPT_RPE, OPT_INTERP,
       OPT_SERIES };
enum { MAX_SIGNALS = 64 };
#define UNIFORM_RTOL 1e-6 /* sample intervals must agree to this fraction of the mean interval */

/* Recorded histories: ns samples of nch channels, column j at y[j ns]. */
typedef struct run_data {
  size_t ns, nch;
  double *t, *y;
  char **names;
} run_data;

static void run_free(run_data *r) {
  if (r->names)
    for (size_t j = 0; j < r->nch; j++) free(r->names[j]);
  free(r->names);
  free(r->t);
  free(r->y);
  memset(r, 0, sizeof *r);
}

/* Split "a,b,c" into n malloc'ed names. */
static int split_names(const char *s, char ***out, size_t *n) {
  size_t cap = 1;
  for (const char *c = s; *c; c++) cap += *c == ',';
  char **v = calloc(cap, sizeof *v);
  if (!v) return -1;
  size_t k = 0;
  const char *start = s;
  for (const char *c = s;; c++)
    if (*c == ',' || *c == '\0' || *c == '\n' || *c == '\r') {
      if (c > start && !(v[k++] = strndup(start, (size_t)(c - start)))) return -1;
      if (*c == '\0' || *c == '\n') break;
      start = c + 1;
    }
  *out = v;
  *n = k;
  return 0;
}

static int load_mat(const char *path, const char *series, run_data *r) {
  titop_mat *t = NULL, *y = NULL;
  char *names = NULL, var[32];
  snprintf(var, sizeof var, "%s_names", strcmp(series, "x") == 0 ? "state" : strcmp(series, "u") == 0 ? "input" : "output");
  titop_status st = titop_io_read_mat_array(path, "t", &t, NULL);
  if (st >= 0) st = titop_io_read_mat_array(path, series, &y, NULL);
  if (st >= 0) st = titop_io_read_mat_array(path, var, NULL, &names);
  int rc = st < 0 ? cli_fail("metrics", st) : CLI_OK;
  if (rc == CLI_OK && (t->cols != 1 || y->rows != t->rows)) {
    fprintf(stderr, "titop metrics: %s: t is %zu x %zu and %s %zu x %zu: expected ns x 1 and ns x channels\n", path,
            t->rows, t->cols, series, y->rows, y->cols);
    rc = CLI_BAD_INPUT;
  }
  if (rc == CLI_OK && split_names(names, &r->names, &r->nch) < 0) rc = cli_fail("metrics", TITOP_E_NOMEM);
  if (rc == CLI_OK && r->nch != y->cols) {
    fprintf(stderr, "titop metrics: %s: %zu names in %s for %zu columns of %s\n", path, r->nch, var, y->cols, series);
    rc = CLI_BAD_INPUT;
  }
  if (rc == CLI_OK) {
    r->ns = t->rows;
    r->t = malloc(r->ns * sizeof *r->t + 1);
    r->y = malloc(r->ns * r->nch * sizeof *r->y + 1);
    if (!r->t || !r->y) rc = cli_fail("metrics", TITOP_E_NOMEM);
  }
  for (size_t k = 0; rc == CLI_OK && k < r->ns; k++) {
    r->t[k] = TITOP_MAT(t, k, 0);
    for (size_t j = 0; j < r->nch; j++) r->y[k + r->ns * j] = TITOP_MAT(y, k, j);
  }
  titop_mat_free(t);
  titop_mat_free(y);
  free(names);
  return rc;
}

static int load_csv(const char *path, run_data *r) {
  FILE *f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "titop metrics: %s: %s\n", path, strerror(errno));
    return CLI_BAD_INPUT;
  }
  char *line = NULL;
  size_t cap = 0, nrow = 0, rcap = 0, lineno = 1;
  int rc = CLI_OK;
  char **hdr = NULL;
  size_t ncol = 0;
  if (getline(&line, &cap, f) < 0 || split_names(line, &hdr, &ncol) < 0 || ncol < 2) {
    fprintf(stderr, "titop metrics: %s: line 1: expected a header t,<channel>,...\n", path);
    rc = CLI_BAD_INPUT;
  }
  double *rows = NULL;
  while (rc == CLI_OK && getline(&line, &cap, f) >= 0) {
    lineno++;
    if (line[0] == '\n' || line[0] == '\0') continue;
    if (nrow == rcap) {
      rcap = rcap ? 2 * rcap : 1024;
      double *nr = realloc(rows, rcap * ncol * sizeof *nr);
      if (!nr) {
        rc = cli_fail("metrics", TITOP_E_NOMEM);
        break;
      }
      rows = nr;
    }
    char *p = line, *end;
    for (size_t j = 0; j < ncol && rc == CLI_OK; j++) {
      errno = 0;
      double v = strtod(p, &end);
      if (end == p || errno || !isfinite(v) || (j + 1 < ncol ? *end != ',' : (*end && *end != '\n' && *end != '\r'))) {
        fprintf(stderr, "titop metrics: %s: line %zu, column %zu: not a finite number (%zu columns expected)\n", path,
                lineno, j + 1, ncol);
        rc = CLI_BAD_INPUT;
      }
      rows[nrow * ncol + j] = v;
      p = end + 1;
    }
    nrow++;
  }
  free(line);
  fclose(f);
  if (rc == CLI_OK) {
    r->ns = nrow;
    r->nch = ncol - 1;
    r->names = calloc(r->nch, sizeof *r->names);
    r->t = malloc(nrow * sizeof *r->t + 1);
    r->y = malloc(nrow * r->nch * sizeof *r->y + 1);
    if (!r->names || !r->t || !r->y) rc = cli_fail("metrics", TITOP_E_NOMEM);
  }
  for (size_t j = 0; rc == CLI_OK && j < r->nch; j++) {
    r->names[j] = hdr[j + 1];
    hdr[j + 1] = NULL;
  }
  for (size_t k = 0; rc == CLI_OK && k < nrow; k++) {
    r->t[k] = rows[k * ncol];
    for (size_t j = 0; j < r->nch; j++) r->y[k + nrow * j] = rows[k * ncol + j + 1];
  }
  for (size_t j = 0; hdr && j < ncol; j++) free(hdr[j]);
  free(hdr);
  free(rows);
  return rc;
}

static long find_channel(const run_data *r, const char *name) {
  for (size_t j = 0; j < r->nch; j++)
    if (strcmp(r->names[j], name) == 0) return (long)j;
  return -1;
}

static long pick(const char *v, const char *const *names, int n) {
  for (int k = 0; k < n; k++)
    if (strcmp(v, names[k]) == 0) return k;
  return -1;
}

int cmd_metrics(int argc, char **argv) {
  static const struct option opts[] = {{"signal", required_argument, NULL, OPT_SIGNAL},
                                       {"index", required_argument, NULL, OPT_INDEX},
                                       {"dt", required_argument, NULL, OPT_DT},
                                       {"dts", required_argument, NULL, OPT_DTS},
                                       {"rpe", required_argument, NULL, OPT_RPE},
                                       {"p", required_argument, NULL, OPT_P},
                                       {"interpretation", required_argument, NULL, OPT_INTERP},
                                       {"from", required_argument, NULL, OPT_FROM},
                                       {"to", required_argument, NULL, OPT_TO},
                                       {"bound", required_argument, NULL, OPT_BOUND},
                                       {"series", required_argument, NULL, OPT_SERIES},
                                       {NULL, 0, NULL, 0}};
  static const char *const indices[] = {"APE", "MPE", "RPE", "PDE", "PRE"};
  static const char *const rpes[] = {"pooled", "end", "centre"};
  static const char *const interps[] = {"temporal", "ensemble", "mixed"};
  const cli_verb *v = cli_find_verb("metrics");
  const char *signals[MAX_SIGNALS], *series = "y";
  size_t nsig = 0;
  titop_metrics_spec ms;
  titop_metrics_spec_defaults(&ms);
  double p = 0.95, from = -INFINITY, to = INFINITY, bound = 0.0, *num[6] = {&ms.dt, &ms.dts, &p, &from, &to, &bound};
  int has_dt = 0, has_dts = 0, rc = CLI_OK, c, interp = 0;
  long ix = -1, rp;
  optind = 1;
  opterr = 0;
  while (rc == CLI_OK && (c = getopt_long(argc, argv, ":", opts, NULL)) != -1) {
    char *end = NULL;
    switch (c) {
      case OPT_SIGNAL:
        if (nsig == MAX_SIGNALS) rc = cli_usage(v, "at most %d --signal", MAX_SIGNALS);
        else signals[nsig++] = optarg;
        break;
      case OPT_INDEX:
        if ((ix = pick(optarg, indices, 5)) < 0) rc = cli_usage(v, "--index %s: APE, MPE, RPE, PDE or PRE", optarg);
        else ms.index = (titop_metrics_index)ix;
        break;
      case OPT_RPE:
        if ((rp = pick(optarg, rpes, 3)) < 0) rc = cli_usage(v, "--rpe %s: pooled, end or centre", optarg);
        else ms.rpe = (titop_metrics_rpe)rp;
        break;
      case OPT_INTERP:
        if ((rp = pick(optarg, interps, 3)) < 0) rc = cli_usage(v, "--interpretation %s: temporal, ensemble or mixed", optarg);
        else interp = (int)rp;
        break;
      case OPT_SERIES:
        if (strcmp(optarg, "x") && strcmp(optarg, "y") && strcmp(optarg, "u")) rc = cli_usage(v, "--series %s: x, y or u", optarg);
        series = optarg;
        break;
      case OPT_DT: case OPT_DTS: case OPT_P: case OPT_FROM: case OPT_TO: case OPT_BOUND: {
        double x = strtod(optarg, &end);
        if (end == optarg || *end || !isfinite(x)) rc = cli_usage(v, "%s %s: not a number", argv[optind - 1], optarg);
        *num[c - OPT_DT] = x;
        has_dt |= c == OPT_DT;
        has_dts |= c == OPT_DTS;
        break;
      }
      case ':': rc = cli_usage(v, "%s needs a value", argv[optind - 1]); break;
      default: rc = cli_usage(v, "unknown option %s", argv[optind - 1]); break;
    }
  }
  if (rc != CLI_OK) return rc;
  if (optind != argc - 1) return cli_usage(v, "expected one RUN file (a titop sim .mat or a CSV)");
  if (nsig == 0) return cli_usage(v, "give at least one --signal NAME or NAME,NAME");
  if (ix < 0) return cli_usage(v, "--index is required");
  if (ms.index == TITOP_METRICS_PRE) return cli_usage(v, "--index PRE compares two runs: not from one record");
  if (ms.index != TITOP_METRICS_APE && !has_dt) return cli_usage(v, "--index %s needs --dt (s)", indices[ix]);
  if (ms.index == TITOP_METRICS_PDE && !has_dts) return cli_usage(v, "--index PDE needs --dts (s)");
  const char *path = argv[optind];
  const char *ext = strrchr(path, '.');
  run_data r;
  memset(&r, 0, sizeof r);
  rc = ext && strcmp(ext, ".mat") == 0 ? load_mat(path, series, &r) : load_csv(path, &r);
  /* the evaluation window and its sample period (uniform sampling required) */
  size_t k0 = 0, k1 = 0;
  while (rc == CLI_OK && k0 < r.ns && r.t[k0] < from) k0++;
  for (k1 = k0; rc == CLI_OK && k1 < r.ns && r.t[k1] <= to;) k1++;
  if (rc == CLI_OK && k1 - k0 < 2) {
    fprintf(stderr, "titop metrics: %s: %zu samples in [%g, %g] s: at least 2 needed\n", path, k1 - k0, from, to);
    rc = CLI_BAD_INPUT;
  }
  if (rc == CLI_OK) {
    ms.ts = (r.t[k1 - 1] - r.t[k0]) / (double)(k1 - k0 - 1);
    for (size_t k = k0 + 1; k < k1 && rc == CLI_OK; k++)
      if (!(fabs(r.t[k] - r.t[k - 1] - ms.ts) <= UNIFORM_RTOL * ms.ts)) {
        fprintf(stderr, "titop metrics: %s: t(%zu) - t(%zu) = %g s, the mean interval %g s: the series must be uniformly "
                        "sampled (titop sim --record DT)\n", path, k + 1, k, r.t[k] - r.t[k - 1], ms.ts);
        rc = CLI_BAD_INPUT;
      }
  }
  size_t n = k1 - k0;
  double *e = rc == CLI_OK ? malloc(2 * n * sizeof *e) : NULL;
  if (rc == CLI_OK && !e) rc = cli_fail("metrics", TITOP_E_NOMEM);
  for (size_t s = 0; s < nsig && rc == CLI_OK; s++) {
    char **axes = NULL;
    size_t na = 0;
    if (split_names(signals[s], &axes, &na) < 0) {
      rc = cli_fail("metrics", TITOP_E_NOMEM);
      break;
    }
    if (na < 1 || na > 2) {
      rc = cli_usage(v, "--signal %s: one channel, or two for the 2-axis angle", signals[s]);
    }
    for (size_t a = 0; a < na && rc == CLI_OK; a++) {
      long j = find_channel(&r, axes[a]);
      if (j < 0) {
        fprintf(stderr, "titop metrics: %s: no channel '%s' in the %s series\n", path, axes[a], series);
        rc = CLI_BAD_INPUT;
      } else
        memcpy(e + a * n, r.y + k0 + r.ns * (size_t)j, n * sizeof *e);
    }
    titop_metrics_result res;
    titop_status st = rc == CLI_OK ? titop_metrics_eval(&ms, (titop_metrics_interp)interp, p, 1, n, na, e, &res) : 0;
    if (rc == CLI_OK && st < 0) rc = cli_fail("metrics", st);
    if (rc == CLI_OK) {
      printf("%s %s over %zu samples (ts %g s, t %g..%g s)", res.label, signals[s], n, ms.ts, r.t[k0], r.t[k1 - 1]);
      if (ms.index != TITOP_METRICS_APE) printf(", dt %g s", ms.dt);
      if (ms.index == TITOP_METRICS_PDE) printf(", dts %g s", ms.dts);
      printf(": %g-quantile %.10g (%.4g arcsec), rms %.4g, max %.4g", p, res.value, res.value * 206264.80624709636,
             res.rms, res.maxabs);
      if (bound > 0.0)
        printf("; bound %.4g: %s (margin %.1f %%)", bound, res.value <= bound ? "PASS" : "FAIL",
               100.0 * (bound - res.value) / bound);
      printf("\n");
    }
    for (size_t a = 0; a < na; a++) free(axes[a]);
    free(axes);
  }
  free(e);
  run_free(&r);
  return rc;
}
