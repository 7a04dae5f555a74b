/* cmd_campaign.c -- `titop campaign` (issue 10, docs/campaign.md): Monte Carlo campaigns of
 * missions or of linear analyses over the uncertain parameters and noise seeds.
 *   titop campaign SPEC --scenario FILE -n N [--seed S] -o DIR [--linear] [-j W] [--shard K/M] ...
 *   titop campaign rerun DIR --run K [--report OUT]
 *   titop campaign merge -o OUT DIR... 
 * The directory layout and the engines: cli_campaign.h. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_campaign.h"

enum {
  OPT_SCENARIO = 1400, OPT_LINEAR, OPT_SHARD, OPT_METHOD, OPT_STEP, OPT_CONTROLLER, OPT_CONTROLLER_ARGS,
  OPT_NOREPORT, OPT_RUN, OPT_REPORT
};
#define DEFAULT_SEED 1

static char *dup_str(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

static int parse_u64(const char *s, uint64_t *v) {
  char *end = NULL;
  errno = 0;
  unsigned long long x = strtoull(s, &end, 0);
  if (!end || end == s || *end || s[0] == '-' || errno) return 0;
  *v = x;
  return 1;
}

typedef struct run_args {
  camp_settings set;
  const char *out;
  long workers;
  int quiet, noreport, have_n;
} run_args;

static int parse_run(int argc, char **argv, const cli_verb *v, run_args *a) {
  static const struct option opts[] = {{"output", required_argument, NULL, 'o'},
                                       {"runs", required_argument, NULL, 'n'},
                                       {"jobs", required_argument, NULL, 'j'},
                                       {"scenario", required_argument, NULL, OPT_SCENARIO},
                                       {"seed", required_argument, NULL, OPT_SEED},
                                       {"linear", no_argument, NULL, OPT_LINEAR},
                                       {"shard", required_argument, NULL, OPT_SHARD},
                                       {"method", required_argument, NULL, OPT_METHOD},
                                       {"step", required_argument, NULL, OPT_STEP},
                                       {"controller", required_argument, NULL, OPT_CONTROLLER},
                                       {"controller-args", required_argument, NULL, OPT_CONTROLLER_ARGS},
                                       {"no-report", no_argument, NULL, OPT_NOREPORT},
                                       {"quiet", no_argument, NULL, OPT_QUIET},
                                       {NULL, 0, NULL, 0}};
  camp_settings *s = &a->set;
  s->seed = DEFAULT_SEED, s->shard_k = 1, s->shard_n = 1;
  int c;
  optind = 1;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "o:n:j:", opts, NULL)) != -1) {
    char *end = NULL;
    const char *oname = argv[optind - 1];
    switch (c) {
      case 'o': a->out = optarg; break;
      case 'n':
        if (!parse_u64(optarg, &s->n) || s->n == 0) return cli_usage(v, "-n %s: expected a number of runs >= 1", optarg);
        a->have_n = 1;
        break;
      case 'j':
        a->workers = strtol(optarg, &end, 10);
        if (!end || end == optarg || *end || a->workers < 1)
          return cli_usage(v, "-j %s: expected a number of workers >= 1", optarg);
        break;
      case OPT_SCENARIO: free(s->scenario), s->scenario = dup_str(optarg); break;
      case OPT_SEED:
        if (!parse_u64(optarg, &s->seed)) return cli_usage(v, "--seed %s: expected a non-negative integer", optarg);
        break;
      case OPT_LINEAR: s->linear = 1; break;
      case OPT_SHARD: {
        unsigned long long k = 0, n = 0;
        char tail;
        if (sscanf(optarg, "%llu/%llu%c", &k, &n, &tail) != 2 || k < 1 || k > n)
          return cli_usage(v, "--shard %s: expected K/N with 1 <= K <= N", optarg);
        s->shard_k = k, s->shard_n = n;
        break;
      }
      case OPT_METHOD:
        s->have_method = 1;
        if (!cli_method_parse(optarg, &s->method)) return cli_usage(v, "--method %s: expected rk4, exprk4 or cvode", optarg);
        break;
      case OPT_STEP:
        s->step = strtod(optarg, &end);
        if (!end || end == optarg || *end || !(s->step > 0.0) || !isfinite(s->step))
          return cli_usage(v, "--step %s: expected a number > 0", optarg);
        break;
      case OPT_CONTROLLER: free(s->controller), s->controller = dup_str(optarg); break;
      case OPT_CONTROLLER_ARGS: free(s->ctl_args), s->ctl_args = dup_str(optarg); break;
      case OPT_NOREPORT: a->noreport = 1; break;
      case OPT_QUIET: a->quiet = 1; break;
      default: return cli_usage(v, "unknown option or missing value: %s", oname);
    }
  }
  if (optind != argc - 1) return cli_usage(v, optind >= argc ? "expected a SPEC" : "expected one SPEC, got more");
  s->spec = dup_str(argv[optind]);
  if (!s->scenario) return cli_usage(v, "--scenario FILE is required");
  if (!a->have_n) return cli_usage(v, "-n N is required");
  if (!a->out) return cli_usage(v, "-o DIR is required");
  if (s->step > 0.0 && !s->have_method) return cli_usage(v, "--step needs --method");
  if (s->linear && (s->controller || s->have_method))
    return cli_usage(v, "--linear analyses the baseline laws on the LFT: no --controller, --method or --step");
  return CLI_OK;
}

static int campaign_run(int argc, char **argv, const cli_verb *v) {
  run_args a;
  memset(&a, 0, sizeof a);
  long cores = sysconf(_SC_NPROCESSORS_ONLN);
  a.workers = 0;
  int rc = parse_run(argc, argv, v, &a);
  if (rc == CLI_OK) rc = camp_settings_resolve("campaign", &a.set);
  if (rc == CLI_OK && camp_mpi_active()) {
    rc = camp_run_mpi("campaign", a.out, &a.set, a.quiet, !a.noreport);
    camp_settings_free(&a.set);
    return rc;
  }
  camp_master m;
  memset(&m, 0, sizeof m);
  if (rc == CLI_OK) rc = camp_master_open(&m, "campaign", a.out, &a.set, a.quiet);
  if (rc == CLI_OK) {
    long w = a.workers ? a.workers : cores > 0 ? cores : 1;
    if ((uint64_t)w > m.ntodo && m.ntodo > 0) w = (long)m.ntodo;
    if (!a.quiet)
      fprintf(stderr, "titop campaign: %s: %zu of %llu runs to do (shard %llu/%llu), %ld worker%s\n", a.out, m.ntodo,
              (unsigned long long)m.set.n, (unsigned long long)m.set.shard_k, (unsigned long long)m.set.shard_n, w,
              w > 1 ? "s" : "");
    rc = camp_run_local(&m, (int)w);
    if (rc == CLI_OK) rc = camp_master_finish(&m, !a.noreport);
    if (rc == CLI_OK && !a.quiet)
      printf("%zu runs, %zu failed; wrote %s/{campaign.json, runs/, results.csv, results.mat, summary.json%s}\n",
             m.nrow, m.nfail, a.out, a.noreport ? "" : ", summary.md, index.html, *.png");
  }
  camp_master_close(&m);
  camp_settings_free(&a.set);
  return rc;
}

/* `titop mission` on run k's spacecraft and seed: its full report in out. */
static int rerun_report(const camp_settings *s, const titop_campaign *c, uint64_t k, const char *out, int quiet) {
  size_t np = titop_campaign_nparams(c), na = 0;
  double *p = malloc((np ? np : 1) * sizeof *p);
  char **argv = calloc(2 * np + 24, sizeof *argv), **own = calloc(np + 2, sizeof *own);
  uint64_t seed = 0;
  int rc = p && argv && own ? CLI_OK : cli_fail("campaign", TITOP_E_NOMEM);
  char seedtxt[32], steptxt[40];
  if (rc == CLI_OK) {
    titop_campaign_draw(c, k, p, &seed);
    snprintf(seedtxt, sizeof seedtxt, "%llu", (unsigned long long)seed);
    argv[na++] = "mission", argv[na++] = s->spec, argv[na++] = "--scenario", argv[na++] = s->scenario;
    argv[na++] = "--seed", argv[na++] = seedtxt;
    for (size_t i = 0; i < np && rc == CLI_OK; i++) {
      titop_param q;
      titop_campaign_get_param(c, i, &q);
      size_t len = strlen(q.name) + 32;
      if (!(own[i] = malloc(len))) rc = cli_fail("campaign", TITOP_E_NOMEM);
      else snprintf(own[i], len, "%s=%.17g", q.name, p[i]); /* 17 digits: strtod gives the bits back */
      argv[na++] = "--set", argv[na++] = own[i];
    }
    if (s->have_method) {
      argv[na++] = "--method";
      argv[na++] = (char *)cli_method_name(s->method);
    }
    if (s->step > 0.0) snprintf(steptxt, sizeof steptxt, "%.17g", s->step), argv[na++] = "--step", argv[na++] = steptxt;
    if (s->controller) argv[na++] = "--controller", argv[na++] = s->controller;
    if (s->ctl_args) argv[na++] = "--controller-args", argv[na++] = s->ctl_args;
    if (quiet) argv[na++] = "--quiet";
    argv[na++] = "-o", argv[na++] = (char *)out;
    if (!quiet) {
      fprintf(stderr, "titop campaign: run %llu's report:", (unsigned long long)k);
      for (size_t i = 0; i < na; i++) fprintf(stderr, " %s", argv[i]);
      fputc('\n', stderr);
    }
  }
  if (rc == CLI_OK) rc = cmd_mission((int)na, argv);
  for (size_t i = 0; own && i < np; i++) free(own[i]);
  free(own), free(argv), free(p);
  return rc;
}

static int campaign_rerun(int argc, char **argv, const cli_verb *v) {
  static const struct option opts[] = {{"run", required_argument, NULL, OPT_RUN},
                                       {"report", required_argument, NULL, OPT_REPORT},
                                       {"quiet", no_argument, NULL, OPT_QUIET},
                                       {NULL, 0, NULL, 0}};
  uint64_t k = 0;
  int have_k = 0, quiet = 0, c;
  const char *report = NULL;
  optind = 2; /* argv[0] "campaign", argv[1] "rerun" */
  opterr = 0;
  while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
    if (c == OPT_RUN && parse_u64(optarg, &k)) have_k = 1;
    else if (c == OPT_RUN) return cli_usage(v, "--run %s: expected a run index >= 0", optarg);
    else if (c == OPT_REPORT) report = optarg;
    else if (c == OPT_QUIET) quiet = 1;
    else return cli_usage(v, "unknown option or missing value: %s", argv[optind - 1]);
  }
  if (optind != argc - 1) return cli_usage(v, "rerun: expected one DIR");
  if (!have_k) return cli_usage(v, "rerun: --run K is required");
  const char *dir = argv[optind];
  camp_settings s, now;
  int rc = camp_settings_read("campaign", dir, &s);
  if (rc != CLI_OK) return rc;
  memset(&now, 0, sizeof now);
  now = s;
  now.spec = dup_str(s.spec), now.scenario = dup_str(s.scenario);
  now.controller = s.controller ? dup_str(s.controller) : NULL, now.ctl_args = s.ctl_args ? dup_str(s.ctl_args) : NULL;
  const char *field = NULL;
  if ((rc = camp_settings_resolve("campaign", &now)) == CLI_OK && camp_settings_differ(&s, &now, &field)) {
    fprintf(stderr, "titop campaign: %s: the %s changed since the campaign ran: run %llu cannot be reproduced\n", dir,
            field, (unsigned long long)k);
    rc = CLI_BAD_INPUT;
  }
  if (rc == CLI_OK && k >= s.n) {
    fprintf(stderr, "titop campaign: run %llu: the campaign has runs 0 to %llu\n", (unsigned long long)k,
            (unsigned long long)s.n - 1);
    rc = CLI_USAGE;
  }
  titop_spec *spec = NULL;
  titop_scenario *sc = NULL;
  titop_campaign *cp = NULL;
  char path[PATH_MAX], *old = NULL, *text = NULL;
  camp_row ro, rn;
  memset(&ro, 0, sizeof ro), memset(&rn, 0, sizeof rn);
  if (rc == CLI_OK) rc = camp_open("campaign", &s, &spec, &sc, &cp);
  if (rc == CLI_OK) {
    snprintf(path, sizeof path, "%s/runs/run_%06llu.json", dir, (unsigned long long)k);
    if (!(old = camp_read_file(path, NULL))) {
      fprintf(stderr, "titop campaign: %s: run %llu was not recorded (not run yet, or another shard's)\n", path,
              (unsigned long long)k);
      rc = CLI_BAD_INPUT;
    }
  }
  if (rc == CLI_OK && (rc = camp_row_parse("campaign", cp, old, path, &ro)) == CLI_OK) {
    text = camp_work(cp, k);
    rc = text ? camp_row_parse("campaign", cp, text, "the rerun", &rn) : cli_fail("campaign", TITOP_E_NOMEM);
  }
  if (rc == CLI_OK) {
    size_t nc = titop_campaign_ncols(cp), ndiff = 0;
    if (!quiet) printf("run %llu, seed %llu, status %s%s%s\n", (unsigned long long)k, (unsigned long long)rn.seed,
                       titop_status_name((titop_status)rn.code), rn.message[0] ? ": " : "", rn.message);
    if (!quiet) printf("%-24s %24s %24s\n", "metric", "recorded", "rerun");
    for (size_t i = 0; i < nc; i++) {
      int same = memcmp(&ro.metric[i], &rn.metric[i], sizeof(double)) == 0 ||
                 (isnan(ro.metric[i]) && isnan(rn.metric[i]));
      ndiff += !same;
      if (!quiet || !same)
        printf("%-24s %24.17g %24.17g%s\n", titop_campaign_column(cp, i), ro.metric[i], rn.metric[i],
               same ? "" : "  DIFFERS");
    }
    int identical = strcmp(old, text) == 0;
    printf("run %llu %s\n", (unsigned long long)k,
           identical ? "reproduced bit-identically" : ndiff ? "NOT reproduced: the metrics differ" : "NOT reproduced: the row differs");
    if (!identical) rc = CLI_BAD_INPUT;
  }
  if (rc == CLI_OK && report) {
    if (s.linear) rc = cli_usage(v, "rerun --report: a linear campaign's run has no mission to report");
    else rc = rerun_report(&s, cp, k, report, quiet);
  }
  camp_row_free(&ro), camp_row_free(&rn);
  free(old), free(text);
  titop_campaign_free(cp);
  titop_scenario_free(sc);
  titop_spec_free(spec);
  camp_settings_free(&s), camp_settings_free(&now);
  return rc;
}

static int campaign_merge(int argc, char **argv, const cli_verb *v) {
  static const struct option opts[] = {{"output", required_argument, NULL, 'o'},
                                       {"no-report", no_argument, NULL, OPT_NOREPORT},
                                       {"quiet", no_argument, NULL, OPT_QUIET},
                                       {NULL, 0, NULL, 0}};
  const char *out = NULL;
  int quiet = 0, noreport = 0, c;
  optind = 2;
  opterr = 0;
  while ((c = getopt_long(argc, argv, "o:", opts, NULL)) != -1) {
    if (c == 'o') out = optarg;
    else if (c == OPT_NOREPORT) noreport = 1;
    else if (c == OPT_QUIET) quiet = 1;
    else return cli_usage(v, "unknown option or missing value: %s", argv[optind - 1]);
  }
  if (!out) return cli_usage(v, "merge: -o OUT is required");
  if (optind >= argc) return cli_usage(v, "merge: expected the campaign directories to merge");
  camp_settings s;
  int rc = camp_settings_read("campaign", argv[optind], &s);
  if (rc != CLI_OK) return rc;
  s.shard_k = s.shard_n = 1; /* the merged campaign is whole */
  camp_master m;
  memset(&m, 0, sizeof m);
  rc = camp_master_open(&m, "campaign", out, &s, quiet);
  if (rc == CLI_OK) rc = camp_master_merge(&m, (size_t)(argc - optind), argv + optind);
  if (rc == CLI_OK) rc = camp_master_finish(&m, !noreport);
  if (rc == CLI_OK) {
    size_t missing = (size_t)m.set.n - m.nrow;
    if (missing) fprintf(stderr, "titop campaign: merge: %zu of %llu runs are in none of the directories\n", missing,
                         (unsigned long long)m.set.n);
    if (!quiet) printf("%zu runs, %zu failed; wrote %s\n", m.nrow, m.nfail, out);
  }
  camp_master_close(&m);
  camp_settings_free(&s);
  return rc;
}

int cmd_campaign(int argc, char **argv) {
  const cli_verb *v = cli_find_verb("campaign");
  if (argc >= 2 && strcmp(argv[1], "rerun") == 0) return campaign_rerun(argc, argv, v);
  if (argc >= 2 && strcmp(argv[1], "merge") == 0) return campaign_merge(argc, argv, v);
  return campaign_run(argc, argv, v);
}
