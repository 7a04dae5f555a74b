/* cmd_analysis.c -- the analysis verbs (issue 7): `titop freq`, `titop norm`, `titop margins`,
 * `titop reduce`, `titop mu` (docs/modules/analysis_freq.md section "The titop command").
 *
 * Each verb loads MODEL with cli_model_load (a spec is built as by `titop build`; a .mat is a
 * titop export or any file holding plain A B C D, [io-read-2]), selects channels (--from,
 * --to, --loop: names, globs or 1-based indices), takes the nominal state-space model
 * (titop_lft_nominal; mu works on the LFT itself) and calls the library: titop_freqresp_*,
 * titop_norm_*, titop_margins_*, titop_modred_* and titop_ss_minreal, titop_robstab and
 * titop_mu_bounds. CSV files are written atomically (cli_file.c), .mat files by the library.
 * Exit codes as every verb (cli.h): 1 for input that makes no sense for the model (the
 * message names the option, channel, value or eigenvalue), 2 for a malformed command line. */
#define _POSIX_C_SOURCE 200809L

#include <fnmatch.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* Algorithmic constants */
#define GRID_MAX 10000000     /* --w N above this is refused: a mistake, not a grid */
#define MARGIN_CAP 64         /* crossings of a SISO loop printed (all are counted) */
#define PI 3.14159265358979323846

/* getopt_long codes of the analysis options (after cli.h's shared ones) */
enum {
  OPT_FROM = 1100,
  OPT_TO,
  OPT_W,
  OPT_LOG,
  OPT_MAG,
  OPT_PHASE,
  OPT_PNG,
  OPT_H2,
  OPT_HINF,
  OPT_LINF,
  OPT_LOOP,
  OPT_DISK,
  OPT_SKEW,
  OPT_ORDER,
  OPT_TOL,
  OPT_WMAX,
  OPT_METHOD,
  OPT_BALFREE,
  OPT_DC
};

/* the options every analysis verb takes: how a spec is built, and the channels */
#define BUILD_OPTIONS                                                                               \
  {"reduce", required_argument, NULL, OPT_REDUCE}, {"no-reduce", no_argument, NULL, OPT_NO_REDUCE}, \
      {"clamped", no_argument, NULL, OPT_CLAMPED}
#define CHANNEL_OPTIONS {"from", required_argument, NULL, OPT_FROM}, {"to", required_argument, NULL, OPT_TO}

/* What the verbs share on the command line. */
typedef struct an_args {
  cli_build b;
  const char *model;   /* MODEL */
  const char *from;    /* --from list, or NULL: every input */
  const char *to;      /* --to list, or NULL: every output */
  const char *wspec;   /* --w WMIN:WMAX:N, or NULL */
  const char *out;     /* -o file, or NULL */
  const char *png;     /* --png file, or NULL */
  int log;             /* --log */
} an_args;

/* The analysed model: MODEL, its selected channels, and its nominal state-space value. */
typedef struct an_model {
  cli_model m;
  titop_lft *sel; /* the selection (NULL: the whole model) */
  titop_ss *g;    /* nominal value of the selection (NULL when not asked for) */
} an_model;

static int common_option(an_args *a, int c, const char *arg, const char *cur, const cli_verb *v, int *rc);
static int positional(int argc, char **argv, const cli_verb *v, an_args *a);
static int fail_model(const char *verb, const char *path, titop_status st);
static int grid_parse(const char *verb, const cli_verb *v, const char *spec, int log, size_t *n, double **w);
static int channels_parse(const char *verb, const char *opt, const titop_lft *l, titop_chan kind, const char *list,
                          size_t *n, size_t *idx);
static int model_open(const char *verb, const an_args *a, int want_ss, an_model *am);
static const titop_lft *model_lft(const an_model *am);
static void model_close(an_model *am);
static void csv_field(FILE *f, const char *s);
static int csv_open(const char *verb, const an_args *a, cli_afile *af, FILE **f);
static int csv_finish(const char *verb, const an_args *a, cli_afile *csv, const char *title, const char *ylabel,
                      int db);
static double db20(double x);
static int parse_size(const char *s, size_t *n);
static int parse_double(const char *s, double *x);
static int margins_siso(const an_args *a, const titop_ss *g);
static int margins_disk(const an_args *a, const titop_ss *g, double skew);
static int modal_band(const an_args *a, const titop_ss *g, size_t order, double *whi);
static int print_poles(const an_args *a, const titop_ss *r);
static int reduce_bt(const an_args *a, const titop_ss *g, size_t order, double tol, int balfree, titop_ss **r);

/* ---- shared parts ----------------------------------------------------------------------- */

/* Apply an option shared by the analysis verbs: 0 when c is one of them (*rc set), 1 if not. */
static int common_option(an_args *a, int c, const char *arg, const char *cur, const cli_verb *v, int *rc) {
  *rc = CLI_OK;
  switch (c) {
    case OPT_REDUCE:
    case OPT_NO_REDUCE:
    case OPT_CLAMPED: *rc = cli_build_option(&a->b, c, arg, v); return 0;
    case OPT_FROM: a->from = arg; return 0;
    case OPT_TO: a->to = arg; return 0;
    case OPT_W: a->wspec = arg; return 0;
    case OPT_LOG: a->log = 1; return 0;
    case OPT_PNG: a->png = arg; return 0;
    case 'o': a->out = arg; return 0;
    case '?': *rc = cli_usage(v, "unknown option or missing value: %s", cur); return 0;
    default: return 1;
  }
}

/* The one positional argument (MODEL) after the options. */
static int positional(int argc, char **argv, const cli_verb *v, an_args *a) {
  if (optind != argc - 1)
    return cli_usage(v, optind >= argc ? "expected a MODEL (spec or .mat)" : "expected one MODEL, got more");
  a->model = argv[optind];
  return CLI_OK;
}

/* A library failure about MODEL: "titop <verb>: <MODEL>: <message> (<status>)". */
static int fail_model(const char *verb, const char *path, titop_status st) {
  fprintf(stderr, "titop %s: %s: %s (%s)\n", verb, path, titop_errmsg()[0] ? titop_errmsg() : titop_status_str(st),
          titop_status_name(st));
  return CLI_BAD_INPUT;
}

static int parse_size(const char *s, size_t *n) {
  char *end = NULL;
  if (!s[0] || s[0] == '-' || s[0] == '+') return 0;
  unsigned long long k = strtoull(s, &end, 10);
  if (*end || k > GRID_MAX) return 0;
  *n = (size_t)k;
  return 1;
}

static int parse_double(const char *s, double *x) {
  char *end = NULL;
  *x = strtod(s, &end);
  return s[0] && end && !*end;
}

/* --w WMIN:WMAX:N: N frequencies (rad/s) from WMIN to WMAX, linear or (log) logarithmic
 * spacing, both ends exact. CLI_USAGE when the text is not three numbers; CLI_BAD_INPUT
 * when they make no grid (the culprit named); *w owned by the caller on success. */
static int grid_parse(const char *verb, const cli_verb *v, const char *spec, int log, size_t *n, double **w) {
  *w = NULL;
  if (!spec) return cli_usage(v, "--w WMIN:WMAX:N is required");
  char buf[256];
  if (strlen(spec) >= sizeof buf) return cli_usage(v, "--w %.40s...: too long", spec);
  strcpy(buf, spec);
  char *c1 = strchr(buf, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
  if (!c1 || !c2 || strchr(c2 + 1, ':')) return cli_usage(v, "--w %s: expected WMIN:WMAX:N", spec);
  *c1 = *c2 = '\0';
  double wmin, wmax, nd;
  if (!parse_double(buf, &wmin) || !parse_double(c1 + 1, &wmax) || !parse_double(c2 + 1, &nd))
    return cli_usage(v, "--w %s: expected three numbers WMIN:WMAX:N", spec);
  const char *why = NULL;
  char msg[160];
  if (!isfinite(wmin) || !isfinite(wmax))
    why = "WMIN and WMAX must be finite";
  else if (nd != floor(nd) || !(nd >= 0))
    why = "N must be a whole number";
  else if (nd == 0)
    why = "empty grid (N = 0)";
  else if (nd < 2)
    why = "N = 1: the grid needs N >= 2 frequencies";
  else if (nd > GRID_MAX)
    snprintf(msg, sizeof msg, "N = %.17g: more than %d frequencies", nd, GRID_MAX), why = msg;
  else if (wmin < 0)
    snprintf(msg, sizeof msg, "WMIN = %.17g < 0", wmin), why = msg;
  else if (wmin >= wmax)
    snprintf(msg, sizeof msg, "WMIN = %.17g >= WMAX = %.17g", wmin, wmax), why = msg;
  else if (log && wmin == 0)
    why = "--log needs WMIN > 0";
  if (why) {
    fprintf(stderr, "titop %s: --w %s: %s\n", verb, spec, why);
    return CLI_BAD_INPUT;
  }
  *n = (size_t)nd;
  double *g = malloc(*n * sizeof *g);
  if (!g) return cli_fail(verb, TITOP_E_NOMEM);
  double l0 = log ? log10(wmin) : wmin, l1 = log ? log10(wmax) : wmax;
  for (size_t k = 0; k < *n; k++) {
    double t = l0 + (l1 - l0) * (double)k / (double)(*n - 1);
    g[k] = log ? pow(10.0, t) : t;
  }
  g[0] = wmin;
  g[*n - 1] = wmax;
  for (size_t k = 1; k < *n; k++)
    if (!(g[k] > g[k - 1])) {
      fprintf(stderr, "titop %s: --w %s: N too large for the interval (frequencies %zu and %zu are equal)\n", verb,
              spec, k, k + 1);
      free(g);
      return CLI_BAD_INPUT;
    }
  *w = g;
  return CLI_OK;
}

/* A channel list (comma-separated names, shell globs, 1-based indices) resolved to 0-based
 * indices, in the order given, repeats dropped. idx has room for every channel of that kind. */
static int channels_parse(const char *verb, const char *opt, const titop_lft *l, titop_chan kind, const char *list,
                          size_t *n, size_t *idx) {
  size_t nu, ny;
  titop_lft_dims(l, NULL, NULL, &nu, &ny);
  size_t total = kind == TITOP_CHAN_INPUT ? nu : ny;
  const char *what = kind == TITOP_CHAN_INPUT ? "input" : "output";
  *n = 0;
  for (const char *p = list;;) {
    const char *comma = strchr(p, ',');
    size_t len = comma ? (size_t)(comma - p) : strlen(p);
    char item[256];
    if (len == 0 || len >= sizeof item) {
      fprintf(stderr, "titop %s: %s %s: %s channel name\n", verb, opt, list, len ? "too long a" : "empty");
      return CLI_BAD_INPUT;
    }
    memcpy(item, p, len);
    item[len] = '\0';
    size_t k, found = 0;
    if (strspn(item, "0123456789") == len) {
      unsigned long long i = strtoull(item, NULL, 10);
      if (i < 1 || i > total) {
        fprintf(stderr, "titop %s: %s %s: index %s out of range 1..%zu (the model has %zu %ss)\n", verb, opt, list,
                item, total, total, what);
        return CLI_BAD_INPUT;
      }
      k = (size_t)i - 1;
      found = 1;
      for (size_t j = 0; j < *n && found; j++) found = idx[j] != k;
      if (found) idx[(*n)++] = k;
      found = 1;
    } else {
      int glob = strpbrk(item, "*?[") != NULL;
      for (k = 0; k < total; k++) {
        const char *name = titop_lft_get_name(l, kind, k);
        if (!name || (glob ? fnmatch(item, name, 0) != 0 : strcmp(item, name) != 0)) continue;
        found++;
        int fresh = 1;
        for (size_t j = 0; j < *n && fresh; j++) fresh = idx[j] != k;
        if (fresh) idx[(*n)++] = k;
      }
    }
    if (!found) {
      fprintf(stderr, "titop %s: %s %s: %s '%s' (the model has %zu %ss; `titop info MODEL` lists them)\n", verb, opt,
              list, strpbrk(item, "*?[") ? "no channel matches" : "unknown channel", item, total, what);
      return CLI_BAD_INPUT;
    }
    if (!comma) break;
    p = comma + 1;
  }
  return CLI_OK;
}

/* Load MODEL, select --from/--to, and with want_ss take the nominal state-space value. */
static int model_open(const char *verb, const an_args *a, int want_ss, an_model *am) {
  memset(am, 0, sizeof *am);
  int rc = cli_model_load(verb, a->model, &a->b, &am->m);
  if (rc != CLI_OK) return rc;
  if (a->from || a->to) {
    size_t nu, ny, ni = 0, no = 0;
    titop_lft_dims(am->m.lft, NULL, NULL, &nu, &ny);
    size_t *ii = malloc((nu ? nu : 1) * sizeof *ii), *oi = malloc((ny ? ny : 1) * sizeof *oi);
    if (!ii || !oi) rc = cli_fail(verb, TITOP_E_NOMEM);
    if (rc == CLI_OK && a->from) rc = channels_parse(verb, "--from", am->m.lft, TITOP_CHAN_INPUT, a->from, &ni, ii);
    if (rc == CLI_OK && a->to) rc = channels_parse(verb, "--to", am->m.lft, TITOP_CHAN_OUTPUT, a->to, &no, oi);
    if (rc == CLI_OK && !a->from)
      for (ni = 0; ni < nu; ni++) ii[ni] = ni;
    if (rc == CLI_OK && !a->to)
      for (no = 0; no < ny; no++) oi[no] = no;
    titop_status st = rc == CLI_OK ? titop_lft_select(am->m.lft, no, oi, ni, ii, &am->sel) : TITOP_OK;
    if (st < 0) rc = fail_model(verb, a->model, st);
    free(ii);
    free(oi);
  }
  if (rc == CLI_OK && want_ss) {
    titop_status st = titop_lft_nominal(model_lft(am), &am->g);
    if (st < 0)
      rc = fail_model(verb, a->model, st);
    else if (st > 0)
      fprintf(stderr, "titop %s: %s: warning: %s\n", verb, a->model, titop_errmsg());
  }
  if (rc != CLI_OK) model_close(am);
  return rc;
}

static const titop_lft *model_lft(const an_model *am) {
  return am->sel ? am->sel : am->m.lft;
}

static void model_close(an_model *am) {
  titop_ss_free(am->g);
  titop_lft_free(am->sel);
  cli_model_free(&am->m);
  memset(am, 0, sizeof *am);
}

/* One CSV field, quoted as RFC 4180 when it holds a comma, a quote, a line break or outer blanks. */
static void csv_field(FILE *f, const char *s) {
  size_t n = strlen(s);
  if (!strpbrk(s, ",\"\r\n") && !(n && (s[0] == ' ' || s[n - 1] == ' '))) {
    fputs(s, f);
    return;
  }
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"') fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

/* Where the CSV goes: -o (atomic), or a temporary file next to --png (for the plot only, removed
 * afterwards), or stdout (*f = stdout, af empty). */
static int csv_open(const char *verb, const an_args *a, cli_afile *af, FILE **f) {
  memset(af, 0, sizeof *af);
  *f = stdout;
  if (!a->out && !a->png) return CLI_OK;
  int rc = cli_afile_open(verb, a->out ? a->out : a->png, 1, af);
  if (rc == CLI_OK) *f = af->fp;
  return rc;
}

/* Draw the plot (--png) from the CSV, then commit both files, or neither on failure. */
static int csv_finish(const char *verb, const an_args *a, cli_afile *csv, const char *title, const char *ylabel,
                      int db) {
  int rc = CLI_OK;
  if (!csv->fp) return fflush(stdout) == 0 ? CLI_OK : CLI_BAD_INPUT; /* stdout */
  if (fflush(csv->fp) != 0 || ferror(csv->fp)) {
    fprintf(stderr, "titop %s: %s: write failed; nothing written\n", verb, csv->final);
    cli_afile_abort(csv);
    return CLI_BAD_INPUT;
  }
  cli_afile png;
  memset(&png, 0, sizeof png);
  if (a->png) {
    rc = cli_afile_open(verb, a->png, 0, &png);
    if (rc == CLI_OK) rc = cli_plot(verb, csv->tmp, png.tmp, title, ylabel, a->log, db);
  }
  if (rc == CLI_OK && a->png) rc = cli_afile_commit(verb, &png);
  if (rc == CLI_OK && a->out) rc = cli_afile_commit(verb, csv);
  cli_afile_abort(&png);
  cli_afile_abort(csv);
  if (rc == CLI_OK && a->out) printf("wrote %s\n", a->out);
  if (rc == CLI_OK && a->png) printf("wrote %s\n", a->png);
  return rc;
}

static double db20(double x) {
  return 20.0 * log10(x);
}

/* ---- titop freq -------------------------------------------------------------------------- */

int cmd_freq(int argc, char **argv) {
  static const struct option opts[] = {BUILD_OPTIONS,
                                       CHANNEL_OPTIONS,
                                       {"w", required_argument, NULL, OPT_W},
                                       {"log", no_argument, NULL, OPT_LOG},
                                       {"mag", no_argument, NULL, OPT_MAG},
                                       {"phase", no_argument, NULL, OPT_PHASE},
                                       {"output", required_argument, NULL, 'o'},
                                       {"png", required_argument, NULL, OPT_PNG},
                                       {NULL, 0, NULL, 0}};
  const cli_verb *v = cli_find_verb("freq");
  an_args a = {0};
  cli_build_defaults(&a.b);
  int mag = 0, phase = 0, c, rc = CLI_OK;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "o:", opts, NULL)) != -1) {
    if (!common_option(&a, c, optarg, argv[optind - 1], v, &rc)) {
      if (rc != CLI_OK) return rc;
    } else if (c == OPT_MAG) {
      mag = 1;
    } else if (c == OPT_PHASE) {
      phase = 1;
    }
  }
  if ((rc = positional(argc, argv, v, &a)) != CLI_OK) return rc;
  if (!a.wspec) return cli_usage(v, "--w WMIN:WMAX:N is required");
  an_model am;
  size_t nw = 0, nx, nu, ny;
  double *w = NULL, *re = NULL, *im = NULL;
  if ((rc = model_open("freq", &a, 1, &am)) != CLI_OK) return rc;
  if ((rc = grid_parse("freq", v, a.wspec, a.log, &nw, &w)) != CLI_OK) {
    model_close(&am);
    return rc;
  }
  titop_ss_dims(am.g, &nx, &nu, &ny);
  size_t r = nu < ny ? nu : ny, ncol = mag || phase ? (size_t)(mag + phase) * nu * ny : r;
  titop_freqresp *fr = NULL; /* evaluates the pairs, and reports its path and error estimate */
  titop_status st = TITOP_OK;
  if (ncol == 0) {
    fprintf(stderr, "titop freq: %s: the selection has %zu inputs and %zu outputs: nothing to evaluate\n", a.model, nu,
            ny);
    rc = CLI_BAD_INPUT;
  } else if ((st = titop_freqresp_new(am.g, &fr)) < 0) {
    rc = fail_model("freq", a.model, st);
  }
  if (rc == CLI_OK) {
    re = malloc(nu * ny * sizeof *re);
    im = malloc(nu * ny * sizeof *im);
    if (!re || !im) rc = cli_fail("freq", TITOP_E_NOMEM);
  }
  cli_afile af;
  FILE *f = stdout;
  memset(&af, 0, sizeof af);
  if (rc == CLI_OK) rc = csv_open("freq", &a, &af, &f);
  if (rc == CLI_OK) { /* header */
    fputs("w_rad_s", f);
    char name[600];
    for (size_t k = 0; k < ncol; k++) {
      fputc(',', f);
      if (!mag && !phase) {
        snprintf(name, sizeof name, "sigma%zu", k + 1);
      } else {
        size_t per = (size_t)(mag + phase), pair = k / per; /* pair = i + j ny: output i, input j */
        int is_phase = phase && (!mag || k % per == 1);
        snprintf(name, sizeof name, "%s:%s->%s", is_phase ? "phase_deg" : "mag",
                 titop_ss_get_name(am.g, TITOP_CHAN_INPUT, pair / ny),
                 titop_ss_get_name(am.g, TITOP_CHAN_OUTPUT, pair % ny));
      }
      csv_field(f, name);
    }
    fputc('\n', f);
  }
  double peak = -1.0, wpeak = 0.0;
  double *sv = rc == CLI_OK && !mag && !phase ? malloc(r * nw * sizeof *sv) : NULL;
  if (rc == CLI_OK && !mag && !phase) {
    if (!sv)
      rc = cli_fail("freq", TITOP_E_NOMEM);
    else if ((st = titop_freqresp_sigma(am.g, nw, w, sv)) < 0)
      rc = fail_model("freq", a.model, st);
  }
  for (size_t k = 0; rc == CLI_OK && k < nw; k++) {
    fprintf(f, "%.17g", w[k]);
    if (sv) {
      for (size_t i = 0; i < r; i++) fprintf(f, ",%.17g", sv[i + k * r]);
      if (sv[k * r] > peak) peak = sv[k * r], wpeak = w[k];
    } else if ((st = titop_freqresp_eval(fr, w[k], re, im)) < 0) {
      rc = fail_model("freq", a.model, st);
    } else {
      for (size_t p = 0; p < nu * ny; p++) {
        double m = hypot(re[p], im[p]);
        if (mag) fprintf(f, ",%.17g", m);
        double deg = atan2(im[p], re[p]) * (180.0 / PI);
        if (phase) fprintf(f, ",%.17g", deg > -180.0 ? deg : deg + 360.0); /* (-180, 180] */
        if (m > peak) peak = m, wpeak = w[k];
      }
    }
    fputc('\n', f);
  }
  if (rc == CLI_OK && f != stdout) { /* the summary, unless the CSV itself goes to stdout */
    titop_freq_path path;
    double cond, err;
    titop_freqresp_info(fr, &path, &cond, &err);
    printf("freq: %s: %zu inputs -> %zu outputs, %zu states%s; %zu frequencies in [%.6g, %.6g] rad/s (%s)\n", a.model,
           nu, ny, nx, titop_lft_nblocks(model_lft(&am)) ? " (nominal parameter values)" : "", nw, w[0], w[nw - 1],
           a.log ? "log" : "linear");
    if (path == TITOP_FREQ_MODAL)
      printf("method: modal (block-diagonal) form, transformation condition number %.3g; backward error %.2g\n", cond,
             err);
    else
      printf("method: Hessenberg form (the modal basis was ill-conditioned); backward error %.2g\n", err);
    printf("peak %s %.10g (%.4f dB) at %.10g rad/s (on the grid)\n", sv ? "sigma1" : "magnitude", peak, db20(peak),
           wpeak);
  }
  char title[512];
  snprintf(title, sizeof title, "%s of %s%s%s%s%s", sv ? "Singular values" : "Magnitude", a.model,
           a.from ? ", from " : "", a.from ? a.from : "", a.to ? ", to " : "", a.to ? a.to : "");
  if (rc == CLI_OK)
    rc = csv_finish("freq", &a, &af, title, sv ? "singular values" : "magnitude", 1);
  else
    cli_afile_abort(&af);
  free(sv);
  free(re);
  free(im);
  free(w);
  titop_freqresp_free(fr);
  model_close(&am);
  return rc;
}

/* ---- titop norm -------------------------------------------------------------------------- */

int cmd_norm(int argc, char **argv) {
  static const struct option opts[] = {BUILD_OPTIONS,
                                       CHANNEL_OPTIONS,
                                       {"h2", no_argument, NULL, OPT_H2},
                                       {"hinf", no_argument, NULL, OPT_HINF},
                                       {"linf", no_argument, NULL, OPT_LINF},
                                       {NULL, 0, NULL, 0}};
  const cli_verb *v = cli_find_verb("norm");
  an_args a = {0};
  cli_build_defaults(&a.b);
  int want[3] = {0, 0, 0}, c, rc = CLI_OK; /* h2, hinf, linf */
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
    if (c >= OPT_H2 && c <= OPT_LINF)
      want[c - OPT_H2] = 1;
    else if (!common_option(&a, c, optarg, argv[optind - 1], v, &rc) && rc != CLI_OK)
      return rc;
  }
  if ((rc = positional(argc, argv, v, &a)) != CLI_OK) return rc;
  if (!want[0] && !want[1] && !want[2]) return cli_usage(v, "choose --h2, --hinf or --linf");
  an_model am;
  if ((rc = model_open("norm", &a, 1, &am)) != CLI_OK) return rc;
  for (int k = 0; k < 3 && rc == CLI_OK; k++) {
    if (!want[k]) continue;
    double val = 0.0, wp = 0.0;
    titop_status st = k == 0   ? titop_norm_h2(am.g, &val)
                      : k == 1 ? titop_norm_hinf(am.g, 0.0, &val, &wp)
                               : titop_norm_linf(am.g, 0.0, &val, &wp);
    if (st < 0) {
      rc = fail_model("norm", a.model, st);
      break;
    }
    static const char *const names[] = {"h2", "hinf", "linf"};
    printf("%s %.17g", names[k], val);
    if (k > 0) printf(" w_peak_rad_s %.17g", wp);
    printf("\n");
  }
  model_close(&am);
  return rc;
}

/* ---- titop margins ----------------------------------------------------------------------- */

/* The classical margins of the SISO loop g (titop_margins_siso). */
static int margins_siso(const an_args *a, const titop_ss *g) {
  titop_margin_cross pc[MARGIN_CAP], gc[MARGIN_CAP];
  titop_margins mg;
  titop_status st = titop_margins_siso(g, MARGIN_CAP, pc, gc, &mg);
  if (st < 0) return fail_model("margins", a->model, st);
  printf("loop: %s -> %s of %s (L, negative feedback u = r - y)\n", titop_ss_get_name(g, TITOP_CHAN_INPUT, 0),
         titop_ss_get_name(g, TITOP_CHAN_OUTPUT, 0), a->model);
  printf("closed loop: %s\n", mg.stable ? "stable" : "UNSTABLE (the margins below are not stability margins)");
  if (isinf(mg.gm))
    printf("gain margin: inf (no phase crossing)\n");
  else
    printf("gain margin: %.10g (%.4f dB) at %.10g rad/s\n", mg.gm, db20(mg.gm), mg.w_gm);
  if (isinf(mg.pm))
    printf("phase margin: inf (no gain crossing)\n");
  else
    printf("phase margin: %.10g deg at %.10g rad/s\n", mg.pm * (180.0 / PI), mg.w_pm);
  if (isinf(mg.dm))
    printf("delay margin: inf\n");
  else
    printf("delay margin: %.10g s at %.10g rad/s\n", mg.dm, mg.w_dm);
  size_t np = mg.n_phase < MARGIN_CAP ? mg.n_phase : MARGIN_CAP, ng = mg.n_gain < MARGIN_CAP ? mg.n_gain : MARGIN_CAP;
  printf("phase crossings (%zu%s): w rad/s, gain margin, dB\n", mg.n_phase, np < mg.n_phase ? ", first shown" : "");
  for (size_t k = 0; k < np; k++) printf("  %18.10g  %18.10g  %10.4f\n", pc[k].w, pc[k].margin, db20(pc[k].margin));
  printf("gain crossings (%zu%s): w rad/s, phase margin deg, delay margin s\n", mg.n_gain,
         ng < mg.n_gain ? ", first shown" : "");
  for (size_t k = 0; k < ng; k++)
    printf("  %18.10g  %18.10g  %18.10g\n", gc[k].w, gc[k].margin * (180.0 / PI), gc[k].delay);
  return CLI_OK;
}

/* The disk margins of the square loop g (titop_margins_disk), loop-at-a-time and multi-loop. */
static int margins_disk(const an_args *a, const titop_ss *g, double skew) {
  size_t nu, ny;
  titop_ss_dims(g, NULL, &nu, &ny);
  if (nu != ny || nu == 0) {
    fprintf(stderr,
            "titop margins: %s: --disk: L is %zu x %zu (outputs x inputs): disk margins need a square loop "
            "transfer (choose the loops with --from and --to)\n",
            a->model, ny, nu);
    return CLI_BAD_INPUT;
  }
  titop_disk_margin *loops = malloc(nu * sizeof *loops), multi;
  if (!loops) return cli_fail("margins", TITOP_E_NOMEM);
  titop_status st = titop_margins_disk(g, NULL, TITOP_LOOP_INPUT, skew, 0, NULL, loops, &multi, NULL, NULL);
  if (st < 0) {
    free(loops);
    return fail_model("margins", a->model, st);
  }
  printf("disk margins of %s (L, %zu loop%s, skew %g): alpha, gain margin [low, high] (factor; dB), phase margin "
         "deg, at rad/s\n",
         a->model, nu, nu > 1 ? "s" : "", skew);
  for (size_t i = 0; i <= nu; i++) {
    const titop_disk_margin *d = i < nu ? &loops[i] : &multi;
    if (i < nu)
      printf("loop %zu (%s -> %s):\n", i + 1, titop_ss_get_name(g, TITOP_CHAN_INPUT, i),
             titop_ss_get_name(g, TITOP_CHAN_OUTPUT, i));
    else
      printf("multi-loop (all %zu loops at once): alpha in [%.10g, %.10g]\n", nu, d->alpha, d->alpha_ub);
    printf("  alpha %.10g  gain margin [%.10g, %.10g] ([%.4f, %.4f] dB)  phase margin %.10g deg  at %.10g rad/s\n",
           d->alpha, d->gm_lo, d->gm_hi, d->gm_lo > 0 ? db20(d->gm_lo) : -INFINITY, db20(d->gm_hi),
           d->pm * (180.0 / PI), d->w);
  }
  free(loops);
  return CLI_OK;
}

int cmd_margins(int argc, char **argv) {
  static const struct option opts[] = {BUILD_OPTIONS,
                                       CHANNEL_OPTIONS,
                                       {"loop", required_argument, NULL, OPT_LOOP},
                                       {"disk", no_argument, NULL, OPT_DISK},
                                       {"skew", required_argument, NULL, OPT_SKEW},
                                       {NULL, 0, NULL, 0}};
  const cli_verb *v = cli_find_verb("margins");
  an_args a = {0};
  cli_build_defaults(&a.b);
  const char *loop = NULL;
  double skew = 0.0;
  int disk = 0, c, rc = CLI_OK;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
    if (c == OPT_LOOP) {
      loop = optarg;
    } else if (c == OPT_DISK) {
      disk = 1;
    } else if (c == OPT_SKEW) {
      if (!parse_double(optarg, &skew) || !isfinite(skew)) return cli_usage(v, "--skew %s: expected a number", optarg);
    } else if (!common_option(&a, c, optarg, argv[optind - 1], v, &rc) && rc != CLI_OK) {
      return rc;
    }
  }
  if ((rc = positional(argc, argv, v, &a)) != CLI_OK) return rc;
  if (loop && (a.from || a.to)) return cli_usage(v, "--loop IN,OUT and --from/--to exclude each other");
  char in[256], out[256];
  if (loop) {
    const char *comma = strchr(loop, ',');
    if (!comma || strchr(comma + 1, ',') || comma == loop || !comma[1] || strlen(loop) >= sizeof in)
      return cli_usage(v, "--loop %s: expected IN,OUT (one input and one output)", loop);
    memcpy(in, loop, (size_t)(comma - loop));
    in[comma - loop] = '\0';
    strcpy(out, comma + 1);
    a.from = in;
    a.to = out;
  }
  an_model am;
  if ((rc = model_open("margins", &a, 1, &am)) != CLI_OK) return rc;
  size_t nu, ny;
  titop_ss_dims(am.g, NULL, &nu, &ny);
  if (loop && (nu != 1 || ny != 1)) {
    fprintf(stderr, "titop margins: %s: --loop %s: %s names %zu %ss, expected one\n", a.model, loop,
            nu != 1 ? in : out, nu != 1 ? nu : ny, nu != 1 ? "input" : "output");
    rc = CLI_BAD_INPUT;
  } else if (!disk && (nu != 1 || ny != 1)) {
    fprintf(stderr,
            "titop margins: %s: L has %zu inputs and %zu outputs: choose a SISO loop with --loop IN,OUT (or "
            "--disk for MIMO disk margins)\n",
            a.model, nu, ny);
    rc = CLI_BAD_INPUT;
  } else {
    rc = disk ? margins_disk(&a, am.g, skew) : margins_siso(&a, am.g);
  }
  model_close(&am);
  return rc;
}

/* ---- titop reduce ------------------------------------------------------------------------ */

/* The band [0, *whi] of natural frequencies holding exactly the `order` slowest states of g
 * (complex pairs whole, modes of equal frequency together): modal truncation by order. */
static int modal_band(const an_args *a, const titop_ss *g, size_t order, double *whi) {
  size_t nx, nm = 0;
  titop_ss_dims(g, &nx, NULL, NULL);
  double *wn = malloc((nx ? nx : 1) * sizeof *wn), *z = malloc((nx ? nx : 1) * sizeof *z);
  titop_status st = wn && z ? titop_ss_damp(g, &nm, wn, z) : TITOP_E_NOMEM;
  if (st < 0) {
    free(wn);
    free(z);
    return fail_model("reduce", a->model, st);
  }
  size_t cum = 0, below = 0, above = 0;
  int ok = 0;
  for (size_t k = 0; k < nm && !ok; k++) {
    cum += fabs(z[k]) == 1.0 ? 1 : 2; /* titop_ss_damp: zeta = +-1 exactly for a real pole */
    int boundary = k + 1 == nm || wn[k + 1] > wn[k] * (1.0 + 1e-9);
    if (!boundary) continue;
    if (cum == order) {
      ok = 1;
      *whi = k + 1 == nm ? INFINITY : wn[k] > 0 ? sqrt(wn[k] * wn[k + 1]) : 0.5 * wn[k + 1];
    } else if (cum < order) {
      below = cum;
    } else if (!above) {
      above = cum;
    }
  }
  free(wn);
  free(z);
  if (!ok) {
    fprintf(stderr,
            "titop reduce: %s: --order %zu would split a complex pair or modes of equal frequency; the nearest "
            "orders are %zu and %zu\n",
            a->model, order, below, above);
    return CLI_BAD_INPUT;
  }
  return CLI_OK;
}

/* The poles of the reduced model r: natural frequency, damping ratio (titop_ss_damp). */
static int print_poles(const an_args *a, const titop_ss *r) {
  size_t nx, nm = 0;
  titop_ss_dims(r, &nx, NULL, NULL);
  double *wn = malloc((nx ? nx : 1) * sizeof *wn), *z = malloc((nx ? nx : 1) * sizeof *z);
  titop_status st = wn && z ? titop_ss_damp(r, &nm, wn, z) : TITOP_E_NOMEM;
  if (st >= 0) {
    printf("modes kept (%zu): rad/s, damping ratio\n", nm);
    for (size_t k = 0; k < nm; k++) printf("  %4zu  %18.10g  %12.6g\n", k + 1, wn[k], z[k]);
  }
  free(wn);
  free(z);
  return st < 0 ? fail_model("reduce", a->model, st) : CLI_OK;
}

/* Balanced truncation: the Hankel singular values, the order kept and the error bounds. */
static int reduce_bt(const an_args *a, const titop_ss *g, size_t order, double tol, int balfree, titop_ss **r) {
  size_t nx;
  titop_ss_dims(g, &nx, NULL, NULL);
  double *hsv = malloc((nx ? nx : 1) * sizeof *hsv);
  if (!hsv) return cli_fail("reduce", TITOP_E_NOMEM);
  titop_modred_info info;
  titop_status st = titop_modred_hankel_sv(g, hsv);
  if (st >= 0) st = titop_modred_bt(g, balfree ? TITOP_BT_BALFREE : TITOP_BT_SQRT, order, tol, r, &info);
  if (st < 0) {
    free(hsv);
    return fail_model("reduce", a->model, st);
  }
  printf("balanced truncation (%s square-root method) of %s:\n", balfree ? "balancing-free" : "balanced", a->model);
  printf("Hankel singular values (%zu; * kept):\n", nx);
  for (size_t k = 0; k < nx; k++) printf("  %4zu %c %.17g\n", k + 1, k < info.nr ? '*' : ' ', hsv[k]);
  printf("states: %zu -> %zu (minimal order %zu)%s\n", info.nx_before, info.nr, info.nmin,
         order > info.nr ? "; the order asked for exceeds the minimal order" : "");
  printf("error bound: %.17g <= ||G - Gr||_inf <= %.17g (twice the sum of the discarded values)\n", info.err_lower,
         info.err_bound);
  free(hsv);
  return CLI_OK;
}

int cmd_reduce(int argc, char **argv) {
  static const struct option opts[] = {BUILD_OPTIONS,
                                       CHANNEL_OPTIONS,
                                       {"order", required_argument, NULL, OPT_ORDER},
                                       {"tol", required_argument, NULL, OPT_TOL},
                                       {"wmax", required_argument, NULL, OPT_WMAX},
                                       {"method", required_argument, NULL, OPT_METHOD},
                                       {"balfree", no_argument, NULL, OPT_BALFREE},
                                       {"dc", no_argument, NULL, OPT_DC},
                                       {"output", required_argument, NULL, 'o'},
                                       {NULL, 0, NULL, 0}};
  enum { BT, MODAL, MINREAL } method = BT;
  const cli_verb *v = cli_find_verb("reduce");
  an_args a = {0};
  cli_build_defaults(&a.b);
  size_t order = 0;
  double tol = 0.0, wmax = 0.0;
  int has_order = 0, has_tol = 0, has_wmax = 0, balfree = 0, dc = 0, c, rc = CLI_OK;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "o:", opts, NULL)) != -1) {
    if (c == OPT_ORDER) {
      if (!parse_size(optarg, &order) || order == 0) return cli_usage(v, "--order %s: expected an order >= 1", optarg);
      has_order = 1;
    } else if (c == OPT_TOL) {
      if (!parse_double(optarg, &tol) || !(tol >= 0) || isinf(tol))
        return cli_usage(v, "--tol %s: expected a tolerance >= 0", optarg);
      has_tol = 1;
    } else if (c == OPT_WMAX) {
      if (!parse_double(optarg, &wmax) || !(wmax >= 0)) return cli_usage(v, "--wmax %s: expected rad/s >= 0", optarg);
      has_wmax = 1;
    } else if (c == OPT_METHOD) {
      if (strcmp(optarg, "bt") == 0)
        method = BT;
      else if (strcmp(optarg, "modal") == 0)
        method = MODAL;
      else if (strcmp(optarg, "minreal") == 0)
        method = MINREAL;
      else
        return cli_usage(v, "--method %s: expected bt, modal or minreal", optarg);
    } else if (c == OPT_BALFREE) {
      balfree = 1;
    } else if (c == OPT_DC) {
      dc = 1;
    } else if (!common_option(&a, c, optarg, argv[optind - 1], v, &rc) && rc != CLI_OK) {
      return rc;
    }
  }
  if ((rc = positional(argc, argv, v, &a)) != CLI_OK) return rc;
  if (method == BT && (has_order + has_tol != 1 || has_wmax || dc))
    return cli_usage(v, "--method bt: give --order N or --tol T (not both); --wmax and --dc are for modal");
  if (method == MODAL && (has_order + has_wmax != 1 || has_tol || balfree))
    return cli_usage(v, "--method modal: give --order N or --wmax W (not both); --tol and --balfree are not for modal");
  if (method == MINREAL && (has_order || has_wmax || balfree || dc))
    return cli_usage(v, "--method minreal: only --tol T (relative rank tolerance)");
  an_model am;
  if ((rc = model_open("reduce", &a, 1, &am)) != CLI_OK) return rc;
  size_t nx;
  titop_ss_dims(am.g, &nx, NULL, NULL);
  titop_ss *r = NULL;
  titop_status st = TITOP_OK;
  if (has_order && order > nx) {
    fprintf(stderr, "titop reduce: %s: --order %zu: the model has %zu states\n", a.model, order, nx);
    rc = CLI_BAD_INPUT;
  } else if (method == BT) {
    rc = reduce_bt(&a, am.g, order, tol, balfree, &r);
  } else if (method == MODAL) {
    double whi = wmax;
    if (has_order) rc = modal_band(&a, am.g, order, &whi);
    if (rc == CLI_OK && (st = titop_modred_modal(am.g, 0.0, whi, dc, &r)) < 0) rc = fail_model("reduce", a.model, st);
    if (rc == CLI_OK && st > 0) fprintf(stderr, "titop reduce: %s: warning: %s\n", a.model, titop_errmsg());
    if (rc == CLI_OK) {
      size_t nr;
      titop_ss_dims(r, &nr, NULL, NULL);
      printf("modal truncation of %s: states %zu -> %zu (modes with |lambda| <= %.10g rad/s)%s\n", a.model, nx, nr,
             whi, dc ? "; the discarded modes' static gain added (--dc)" : "");
      rc = print_poles(&a, r);
    }
  } else {
    titop_reduce_info ri;
    if ((st = titop_ss_minreal(am.g, tol, &r, &ri)) < 0) {
      rc = fail_model("reduce", a.model, st);
    } else {
      if (st > 0) fprintf(stderr, "titop reduce: %s: warning: %s\n", a.model, titop_errmsg());
      printf("minimal realisation of %s: states %zu -> %zu (relative rank tolerance %.3g, residual %.3g)\n", a.model,
             ri.nx_before, ri.nx_after, ri.tol, ri.residual);
    }
  }
  if (rc == CLI_OK && a.out) {
    if ((st = titop_io_write_mat_ss(a.out, r)) < 0)
      rc = cli_fail("reduce", st);
    else
      printf("wrote %s\n", a.out);
  }
  titop_ss_free(r);
  model_close(&am);
  return rc;
}

/* ---- titop mu ---------------------------------------------------------------------------- */

int cmd_mu(int argc, char **argv) {
  static const struct option opts[] = {BUILD_OPTIONS,
                                       {"w", required_argument, NULL, OPT_W},
                                       {"log", no_argument, NULL, OPT_LOG},
                                       {"output", required_argument, NULL, 'o'},
                                       {"png", required_argument, NULL, OPT_PNG},
                                       {NULL, 0, NULL, 0}};
  const cli_verb *v = cli_find_verb("mu");
  an_args a = {0};
  cli_build_defaults(&a.b);
  int c, rc = CLI_OK;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "o:", opts, NULL)) != -1)
    if (!common_option(&a, c, optarg, argv[optind - 1], v, &rc) && rc != CLI_OK) return rc;
  if ((rc = positional(argc, argv, v, &a)) != CLI_OK) return rc;
  if (!a.wspec) return cli_usage(v, "--w WMIN:WMAX:N is required");
  an_model am;
  if ((rc = model_open("mu", &a, 0, &am)) != CLI_OK) return rc;
  const titop_lft *l = model_lft(&am);
  size_t nb = titop_lft_nblocks(l), nw = 0, nx, ndelta;
  double *w = NULL;
  if (nb == 0) {
    fprintf(stderr, "titop mu: %s: the model has no parameters: mu needs an uncertain LFT (a titop export or a spec)\n",
            a.model);
    model_close(&am);
    return CLI_BAD_INPUT;
  }
  if ((rc = grid_parse("mu", v, a.wspec, a.log, &nw, &w)) != CLI_OK) {
    model_close(&am);
    return rc;
  }
  titop_lft_dims(l, &nx, &ndelta, NULL, NULL);
  double *ub = malloc(nw * sizeof *ub), *lb = malloc(nw * sizeof *lb), *vals = malloc(nb * sizeof *vals);
  titop_robstab_info info;
  titop_status st = ub && lb && vals ? TITOP_OK : TITOP_E_NOMEM;
  if (st == TITOP_OK) st = titop_robstab(l, nw, w, NULL, &info, vals); /* first: checks stability at the centre */
  if (st >= 0) st = titop_mu_bounds(l, nw, w, NULL, ub, lb, NULL, NULL);
  if (st < 0) rc = fail_model("mu", a.model, st);
  cli_afile af;
  FILE *f = stdout;
  memset(&af, 0, sizeof af);
  if (rc == CLI_OK) rc = csv_open("mu", &a, &af, &f);
  if (rc == CLI_OK) {
    fputs("w_rad_s,mu_upper,mu_lower\n", f);
    for (size_t k = 0; k < nw; k++) fprintf(f, "%.17g,%.17g,%.17g\n", w[k], ub[k], lb[k]);
  }
  if (rc == CLI_OK && f != stdout) {
    printf("mu: %s: %zu parameters (%zu occurrences), %zu states; %zu frequencies in [%.6g, %.6g] rad/s (%s), plus 0 "
           "and inf\n",
           a.model, nb, ndelta, nx, nw, w[0], w[nw - 1], a.log ? "log" : "linear");
    printf("peak mu: upper bound %.10g at %.10g rad/s, lower bound %.10g at %.10g rad/s\n", info.mu_ub, info.w_ub,
           info.mu_lb, info.w_crit);
    printf("robust stability margin: %.10g <= k_m <= %.10g (normalised: > 1 is stable over the declared ranges)\n",
           info.margin_lb, info.margin_ub);
    if (isinf(info.margin_ub)) {
      printf("no destabilising parameter combination found\n");
    } else {
      printf("destabilising parameters (at %.10g rad/s): name, value, normalised d = (value - center)/halfwidth, "
             "range\n",
             info.w_crit);
      for (size_t b = 0; b < nb; b++) {
        titop_param p;
        titop_lft_get_block(l, b, &p, NULL, NULL);
        printf("  %-20s %18.10g  %+12.6f  [%.6g, %.6g]%s%s\n", p.name, vals[b],
               (vals[b] - titop_param_center(&p)) / titop_param_halfwidth(&p), p.lo, p.hi, p.unit ? " " : "",
               p.unit ? p.unit : "");
      }
    }
  }
  if (rc == CLI_OK)
    rc = csv_finish("mu", &a, &af, "Bounds of mu (normalised parameter box)", "mu", 0);
  else
    cli_afile_abort(&af);
  free(ub);
  free(lb);
  free(vals);
  free(w);
  model_close(&am);
  return rc;
}
