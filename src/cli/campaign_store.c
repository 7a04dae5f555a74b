/* campaign_store.c -- the campaign directory (cli_campaign.h): settings, one file per run, the
 * results table and the resume/merge bookkeeping (docs/campaign.md sections 4-6).
 *
 * The rows in runs/ are the campaign's state: a run is done when its file exists. Each is
 * written atomically by the master, so a campaign killed at any instant leaves whole rows
 * only, and a resume runs exactly the runs that have no file. The table is a function of the
 * rows alone (sorted by run index, numbers printed to round-trip), so every engine, every shard
 * split and every interruption give the same bytes. */
#define _XOPEN_SOURCE 700
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "cli_campaign.h"

#define TABLE_WALL 1.0    /* s of wall-clock time between two rewrites of the table */
#define PROGRESS_WALL 1.0 /* s between two progress lines */
#define FNV64_OFFSET UINT64_C(0xcbf29ce484222325)
#define FNV64_PRIME UINT64_C(0x100000001b3)

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static char *dup_str(const char *s) {
  if (!s) return NULL;
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

char *camp_read_file(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 4096, n = 0;
  char *b = malloc(cap);
  while (b) {
    size_t k = fread(b + n, 1, cap - n - 1, f);
    n += k;
    if (n + 1 < cap) break;
    char *t = realloc(b, cap *= 2);
    if (!t) free(b);
    b = t;
  }
  int bad = ferror(f);
  fclose(f);
  if (!b || bad) {
    free(b);
    errno = bad ? EIO : ENOMEM;
    return NULL;
  }
  b[n] = '\0';
  if (len) *len = n;
  return b;
}

static int hash_file(const char *verb, const char *path, char out[17]) {
  size_t n = 0;
  char *b = camp_read_file(path, &n);
  if (!b) {
    fprintf(stderr, "titop %s: %s: cannot read: %s\n", verb, path, strerror(errno));
    return CLI_BAD_INPUT;
  }
  uint64_t h = FNV64_OFFSET;
  for (size_t i = 0; i < n; i++) h = (h ^ (unsigned char)b[i]) * FNV64_PRIME;
  free(b);
  snprintf(out, 17, "%016llx", (unsigned long long)h);
  return CLI_OK;
}

int camp_write_text(const char *verb, const char *path, const char *text) {
  cli_afile f;
  int rc = cli_afile_open(verb, path, 1, &f);
  if (rc == CLI_OK) {
    fputs(text, f.fp);
    rc = cli_afile_commit(verb, &f);
  }
  cli_afile_abort(&f);
  return rc;
}

/* ---- settings ------------------------------------------------------------------------------ */

void camp_settings_free(camp_settings *s) {
  free(s->spec), free(s->scenario), free(s->controller), free(s->ctl_args);
  memset(s, 0, sizeof *s);
}

static int absolute(const char *verb, char **path) {
  char buf[PATH_MAX];
  if (!realpath(*path, buf)) {
    fprintf(stderr, "titop %s: %s: %s\n", verb, *path, strerror(errno));
    return CLI_BAD_INPUT;
  }
  char *d = dup_str(buf);
  if (!d) return cli_fail(verb, TITOP_E_NOMEM);
  free(*path);
  *path = d;
  return CLI_OK;
}

int camp_settings_resolve(const char *verb, camp_settings *s) {
  int rc = absolute(verb, &s->spec);
  if (rc == CLI_OK) rc = absolute(verb, &s->scenario);
  if (rc == CLI_OK && s->controller) rc = absolute(verb, &s->controller);
  if (rc == CLI_OK) rc = hash_file(verb, s->spec, s->spec_hash);
  if (rc == CLI_OK) rc = hash_file(verb, s->scenario, s->scenario_hash);
  if (rc == CLI_OK && s->controller) rc = hash_file(verb, s->controller, s->controller_hash);
  return rc;
}

static const char *method_name(const camp_settings *s) {
  if (!s->have_method) return "default";
  return cli_method_name(s->method);
}

static char *settings_json(const camp_settings *s) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "titop_campaign", "1");
  cJSON_AddStringToObject(o, "kind", s->linear ? "linear" : "mission");
  cJSON_AddStringToObject(o, "spec", s->spec);
  cJSON_AddStringToObject(o, "spec_hash", s->spec_hash);
  cJSON_AddStringToObject(o, "scenario", s->scenario);
  cJSON_AddStringToObject(o, "scenario_hash", s->scenario_hash);
  cJSON_AddNumberToObject(o, "runs", (double)s->n);
  cJSON_AddNumberToObject(o, "seed", (double)s->seed);
  cJSON_AddStringToObject(o, "method", method_name(s));
  cJSON_AddNumberToObject(o, "step", s->step);
  if (s->controller) {
    cJSON_AddStringToObject(o, "controller", s->controller);
    cJSON_AddStringToObject(o, "controller_hash", s->controller_hash);
    cJSON_AddStringToObject(o, "controller_args", s->ctl_args ? s->ctl_args : "");
  }
  cJSON *sh = cJSON_AddArrayToObject(o, "shard");
  cJSON_AddItemToArray(sh, cJSON_CreateNumber((double)s->shard_k));
  cJSON_AddItemToArray(sh, cJSON_CreateNumber((double)s->shard_n));
  char *t = cJSON_Print(o);
  cJSON_Delete(o);
  return t;
}

static int get_str(cJSON *o, const char *key, char **out) {
  cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!cJSON_IsString(v)) return 0;
  *out = dup_str(v->valuestring);
  return *out != NULL;
}

static int get_hash(cJSON *o, const char *key, char out[17]) {
  cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!cJSON_IsString(v) || strlen(v->valuestring) != 16) return 0;
  memcpy(out, v->valuestring, 17);
  return 1;
}

static int get_u64(cJSON *o, const char *key, uint64_t *out) {
  cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
  if (!cJSON_IsNumber(v) || !(v->valuedouble >= 0.0) || v->valuedouble != floor(v->valuedouble)) return 0;
  *out = (uint64_t)v->valuedouble;
  return 1;
}

int camp_settings_read(const char *verb, const char *dir, camp_settings *s) {
  char path[PATH_MAX];
  snprintf(path, sizeof path, "%s/campaign.json", dir);
  memset(s, 0, sizeof *s);
  char *text = camp_read_file(path, NULL);
  if (!text) {
    fprintf(stderr, "titop %s: %s: cannot read: %s (not a campaign directory?)\n", verb, path, strerror(errno));
    return CLI_BAD_INPUT;
  }
  cJSON *o = cJSON_Parse(text), *v;
  free(text);
  const char *bad = !o ? "not JSON" : NULL;
  char *meth = NULL, *kind = NULL;
  if (!bad && (!get_str(o, "kind", &kind) || (strcmp(kind, "linear") && strcmp(kind, "mission")))) bad = "kind";
  if (!bad) s->linear = strcmp(kind, "linear") == 0;
  if (!bad && !get_str(o, "spec", &s->spec)) bad = "spec";
  if (!bad && !get_hash(o, "spec_hash", s->spec_hash)) bad = "spec_hash";
  if (!bad && !get_str(o, "scenario", &s->scenario)) bad = "scenario";
  if (!bad && !get_hash(o, "scenario_hash", s->scenario_hash)) bad = "scenario_hash";
  if (!bad && !get_u64(o, "runs", &s->n)) bad = "runs";
  if (!bad && !get_u64(o, "seed", &s->seed)) bad = "seed";
  if (!bad && !get_str(o, "method", &meth)) bad = "method";
  if (!bad && strcmp(meth, "default") != 0) {
    s->have_method = 1;
    if (!cli_method_parse(meth, &s->method)) bad = "method";
  }
  if (!bad && !cJSON_IsNumber(v = cJSON_GetObjectItemCaseSensitive(o, "step"))) bad = "step";
  if (!bad) s->step = v->valuedouble;
  if (!bad && cJSON_GetObjectItemCaseSensitive(o, "controller")) {
    if (!get_str(o, "controller", &s->controller) || !get_hash(o, "controller_hash", s->controller_hash) ||
        !get_str(o, "controller_args", &s->ctl_args))
      bad = "controller";
    else if (!s->ctl_args[0]) free(s->ctl_args), s->ctl_args = NULL;
  }
  v = !bad ? cJSON_GetObjectItemCaseSensitive(o, "shard") : NULL;
  if (!bad && (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 2)) bad = "shard";
  if (!bad) {
    double a = cJSON_GetArrayItem(v, 0)->valuedouble, b = cJSON_GetArrayItem(v, 1)->valuedouble;
    if (!(a >= 1 && b >= a && a == floor(a) && b == floor(b))) bad = "shard";
    s->shard_k = (uint64_t)a, s->shard_n = (uint64_t)b;
  }
  cJSON_Delete(o);
  free(meth), free(kind);
  if (bad) {
    fprintf(stderr, "titop %s: %s: %s missing or invalid\n", verb, path, bad);
    camp_settings_free(s);
    return CLI_BAD_INPUT;
  }
  return CLI_OK;
}

int camp_settings_differ(const camp_settings *a, const camp_settings *b, const char **field) {
  const char *f = NULL;
  if (a->linear != b->linear) f = "kind (--linear)";
  else if (strcmp(a->spec_hash, b->spec_hash)) f = "spec (its content)";
  else if (strcmp(a->scenario_hash, b->scenario_hash)) f = "scenario (its content)";
  else if (a->n != b->n) f = "runs (-n)";
  else if (a->seed != b->seed) f = "seed (--seed)";
  else if (a->have_method != b->have_method || (a->have_method && a->method != b->method)) f = "method (--method)";
  else if (a->step != b->step) f = "step (--step)";
  else if (!a->controller != !b->controller || (a->controller && strcmp(a->controller_hash, b->controller_hash)))
    f = "controller (--controller)";
  else if (strcmp(a->ctl_args ? a->ctl_args : "", b->ctl_args ? b->ctl_args : "")) f = "controller arguments";
  if (field) *field = f;
  return f != NULL;
}

int camp_open(const char *verb, const camp_settings *s, titop_spec **spec, titop_scenario **sc, titop_campaign **c) {
  titop_status st;
  *spec = NULL, *sc = NULL, *c = NULL;
  if ((st = titop_spec_read_file(s->spec, spec)) < 0) return cli_fail(verb, st);
  if ((st = titop_scenario_read_file(s->scenario, sc)) < 0) return cli_fail(verb, st);
  st = titop_campaign_new(*spec, *sc, s->linear ? TITOP_CAMPAIGN_LINEAR : TITOP_CAMPAIGN_MISSION, s->seed, c);
  if (st >= 0 && s->have_method) st = titop_campaign_set_method(*c, s->method, s->step);
  if (st >= 0 && s->controller) st = titop_campaign_set_controller(*c, s->controller, s->ctl_args);
  return st < 0 ? cli_fail(verb, st) : CLI_OK;
}

/* ---- rows ---------------------------------------------------------------------------------- */

/* A number as JSON: finite values as numbers (round-trip digits), NaN as null, +-Inf as strings. */
cJSON *camp_jnum(double v) {
  if (isfinite(v)) return cJSON_CreateNumber(v);
  return isnan(v) ? cJSON_CreateNull() : cJSON_CreateString(v > 0 ? "inf" : "-inf");
}

static int jget(const cJSON *v, double *x) {
  if (cJSON_IsNumber(v)) *x = v->valuedouble;
  else if (cJSON_IsNull(v)) *x = NAN;
  else if (cJSON_IsString(v) && strcmp(v->valuestring, "inf") == 0) *x = INFINITY;
  else if (cJSON_IsString(v) && strcmp(v->valuestring, "-inf") == 0) *x = -INFINITY;
  else return 0;
  return 1;
}

char *camp_row_text(const titop_campaign *c, uint64_t k, uint64_t seed, const double *param, titop_status code,
                    const char *msg, const double *metric) {
  size_t np = titop_campaign_nparams(c), nc = titop_campaign_ncols(c);
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "run", (double)k);
  cJSON_AddNumberToObject(o, "seed", (double)seed);
  cJSON_AddStringToObject(o, "status", titop_status_name(code));
  cJSON_AddStringToObject(o, "message", msg);
  cJSON *po = cJSON_AddObjectToObject(o, "parameters"), *mo = cJSON_AddObjectToObject(o, "metrics");
  for (size_t i = 0; i < np; i++) {
    titop_param q;
    titop_campaign_get_param(c, i, &q);
    cJSON_AddItemToObject(po, q.name, camp_jnum(param[i]));
  }
  for (size_t i = 0; i < nc; i++) cJSON_AddItemToObject(mo, titop_campaign_column(c, i), camp_jnum(metric ? metric[i] : NAN));
  char *text = cJSON_Print(o);
  cJSON_Delete(o);
  return text;
}

char *camp_work(titop_campaign *c, uint64_t k) {
  size_t np = titop_campaign_nparams(c), nc = titop_campaign_ncols(c);
  double *p = malloc((np ? np : 1) * sizeof *p), *x = malloc((nc ? nc : 1) * sizeof *x);
  char msg[2048] = "";
  uint64_t seed = 0;
  titop_status code = TITOP_OK;
  char *text = NULL;
  if (p && x && titop_campaign_draw(c, k, p, &seed) >= 0 && titop_campaign_run(c, k, x, &code, msg, sizeof msg) >= 0)
    text = camp_row_text(c, k, seed, p, code, msg, x);
  free(p), free(x);
  return text;
}

void camp_row_free(camp_row *r) {
  free(r->message), free(r->param), free(r->metric), free(r->text);
  memset(r, 0, sizeof *r);
}

/* The status code of its name (titop_status_name). */
static int status_code(const char *name, int *code) {
  for (int s = -40; s <= 10; s++)
    if (strcmp(titop_status_name((titop_status)s), name) == 0) return *code = s, 1;
  return 0;
}

int camp_row_parse(const char *verb, const titop_campaign *c, const char *text, const char *origin, camp_row *r) {
  size_t np = titop_campaign_nparams(c), nc = titop_campaign_ncols(c);
  memset(r, 0, sizeof *r);
  cJSON *o = cJSON_Parse(text), *po = NULL, *mo = NULL, *v;
  const char *bad = !o ? "not JSON (a truncated file?)" : NULL;
  if (!bad && !get_u64(o, "run", &r->run)) bad = "run";
  if (!bad && !get_u64(o, "seed", &r->seed)) bad = "seed";
  if (!bad && (!cJSON_IsString(v = cJSON_GetObjectItemCaseSensitive(o, "status")) ||
               !status_code(v->valuestring, &r->code)))
    bad = "status";
  if (!bad && !get_str(o, "message", &r->message)) bad = "message";
  if (!bad && !cJSON_IsObject(po = cJSON_GetObjectItemCaseSensitive(o, "parameters"))) bad = "parameters";
  if (!bad && !cJSON_IsObject(mo = cJSON_GetObjectItemCaseSensitive(o, "metrics"))) bad = "metrics";
  r->param = malloc((np ? np : 1) * sizeof *r->param);
  r->metric = malloc((nc ? nc : 1) * sizeof *r->metric);
  r->text = dup_str(text);
  if (!bad && (!r->param || !r->metric || !r->text)) bad = "out of memory";
  static char what[300];
  for (size_t i = 0; !bad && i < np; i++) {
    titop_param q;
    titop_campaign_get_param(c, i, &q);
    if (!jget(cJSON_GetObjectItemCaseSensitive(po, q.name), &r->param[i]))
      snprintf(what, sizeof what, "parameters.%s", q.name), bad = what;
  }
  for (size_t i = 0; !bad && i < nc; i++)
    if (!jget(cJSON_GetObjectItemCaseSensitive(mo, titop_campaign_column(c, i)), &r->metric[i]))
      snprintf(what, sizeof what, "metrics.%s", titop_campaign_column(c, i)), bad = what;
  if (!bad && (cJSON_GetArraySize(po) != (int)np || cJSON_GetArraySize(mo) != (int)nc))
    bad = "parameters or metrics: not this campaign's";
  cJSON_Delete(o);
  if (bad) {
    fprintf(stderr, "titop %s: %s: %s missing or invalid\n", verb, origin, bad);
    camp_row_free(r);
    return CLI_BAD_INPUT;
  }
  return CLI_OK;
}

/* ---- the master ---------------------------------------------------------------------------- */

static int mkdir_p(const char *verb, const char *d) {
  if (mkdir(d, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "titop %s: %s: cannot create the directory: %s\n", verb, d, strerror(errno));
    return CLI_BAD_INPUT;
  }
  return CLI_OK;
}

static int in_shard(const camp_settings *s, uint64_t k) { return k % s->shard_n == s->shard_k - 1; }

/* Keep row r (its run index checked, duplicates refused unless identical). */
static int add_row(camp_master *m, camp_row *r, const char *origin) {
  if (r->run >= m->set.n) {
    fprintf(stderr, "titop %s: %s: run %llu outside the campaign's %llu runs\n", m->verb, origin,
            (unsigned long long)r->run, (unsigned long long)m->set.n);
    return CLI_BAD_INPUT;
  }
  if (m->done[r->run]) {
    for (size_t i = 0; i < m->nrow; i++)
      if (m->rows[i].run == r->run && strcmp(m->rows[i].text, r->text) != 0) {
        fprintf(stderr, "titop %s: %s: run %llu recorded twice with different results\n", m->verb, origin,
                (unsigned long long)r->run);
        return CLI_BAD_INPUT;
      }
    camp_row_free(r);
    return CLI_OK;
  }
  if (m->nrow == m->caprow) {
    size_t cap = m->caprow ? 2 * m->caprow : 64;
    camp_row *t = realloc(m->rows, cap * sizeof *t);
    if (!t) return cli_fail(m->verb, TITOP_E_NOMEM);
    m->rows = t, m->caprow = cap;
  }
  m->rows[m->nrow++] = *r;
  m->done[r->run] = 1;
  m->nfail += r->code < 0;
  memset(r, 0, sizeof *r);
  return CLI_OK;
}

/* Load the rows of dir/runs. */
static int load_rows(camp_master *m, const char *dir) {
  char path[PATH_MAX];
  snprintf(path, sizeof path, "%s/runs", dir);
  DIR *d = opendir(path);
  if (!d) return errno == ENOENT ? CLI_OK : (fprintf(stderr, "titop %s: %s: %s\n", m->verb, path, strerror(errno)), CLI_BAD_INPUT);
  int rc = CLI_OK;
  struct dirent *e;
  while (rc == CLI_OK && (e = readdir(d))) {
    unsigned long long k;
    char tail[8];
    if (sscanf(e->d_name, "run_%llu.jso%1[n]%1s", &k, tail, tail + 2) != 2) continue; /* temporaries */
    snprintf(path, sizeof path, "%s/runs/%s", dir, e->d_name);
    char *text = camp_read_file(path, NULL);
    camp_row r;
    if (!text) {
      fprintf(stderr, "titop %s: %s: %s\n", m->verb, path, strerror(errno));
      rc = CLI_BAD_INPUT;
    } else if ((rc = camp_row_parse(m->verb, m->c, text, path, &r)) == CLI_OK) {
      if (r.run != k) {
        fprintf(stderr, "titop %s: %s: holds run %llu\n", m->verb, path, (unsigned long long)r.run);
        rc = CLI_BAD_INPUT;
        camp_row_free(&r);
      } else {
        rc = add_row(m, &r, path);
      }
    }
    free(text);
  }
  closedir(d);
  return rc;
}

int camp_master_open(camp_master *m, const char *verb, const char *dir, camp_settings *set, int quiet) {
  memset(m, 0, sizeof *m);
  m->verb = verb, m->dir = dir, m->set = *set, m->quiet = quiet;
  memset(set, 0, sizeof *set); /* owned by m now */
  char path[PATH_MAX];
  int rc = mkdir_p(verb, dir);
  snprintf(path, sizeof path, "%s/runs", dir);
  if (rc == CLI_OK) rc = mkdir_p(verb, path);
  snprintf(path, sizeof path, "%s/campaign.json", dir);
  struct stat sb;
  if (rc == CLI_OK && stat(path, &sb) == 0) { /* a resume: the same campaign, the same shard */
    camp_settings old;
    const char *field = NULL;
    if ((rc = camp_settings_read(verb, dir, &old)) == CLI_OK) {
      if (camp_settings_differ(&old, &m->set, &field) ||
          (old.shard_k != m->set.shard_k || old.shard_n != m->set.shard_n ? (field = "shard (--shard)") : NULL)) {
        fprintf(stderr, "titop %s: %s holds another campaign: its %s differs; use another -o DIR\n", verb, dir, field);
        rc = CLI_USAGE;
      }
      camp_settings_free(&old);
    }
  } else if (rc == CLI_OK) {
    char *t = settings_json(&m->set);
    rc = t ? camp_write_text(verb, path, t) : cli_fail(verb, TITOP_E_NOMEM);
    free(t);
  }
  if (rc == CLI_OK) rc = camp_open(verb, &m->set, &m->spec, &m->sc, &m->c);
  if (rc == CLI_OK && !(m->done = calloc(m->set.n ? m->set.n : 1, 1))) rc = cli_fail(verb, TITOP_E_NOMEM);
  if (rc == CLI_OK) rc = load_rows(m, dir);
  for (uint64_t k = 0; rc == CLI_OK && k < m->set.n; k++) m->ntodo += in_shard(&m->set, k) && !m->done[k];
  m->t0 = m->last_table = m->last_progress = now();
  return rc;
}

void camp_master_close(camp_master *m) {
  for (size_t i = 0; i < m->nrow; i++) camp_row_free(&m->rows[i]);
  free(m->rows);
  free(m->done);
  titop_campaign_free(m->c);
  titop_scenario_free(m->sc);
  titop_spec_free(m->spec);
  camp_settings_free(&m->set);
  memset(m, 0, sizeof *m);
}

uint64_t camp_master_next(camp_master *m) {
  while (m->next < m->set.n && (m->done[m->next] || !in_shard(&m->set, m->next))) m->next++;
  return m->next < m->set.n ? m->next++ : UINT64_MAX;
}

static int cmp_row(const void *a, const void *b) {
  uint64_t x = ((const camp_row *)a)->run, y = ((const camp_row *)b)->run;
  return (x > y) - (x < y);
}

/* A number in the CSV: round-trip digits; nan, inf, -inf as numpy reads them. */
static void csv_num(FILE *f, double v) {
  if (isnan(v)) fputs("nan", f);
  else if (isinf(v)) fputs(v > 0 ? "inf" : "-inf", f);
  else fprintf(f, "%.17g", v);
}

static void csv_text(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"') fputc('"', f);
    fputc(*s == '\n' ? ' ' : *s, f);
  }
  fputc('"', f);
}

/* results.csv and results.mat from the rows (sorted by run). */
static int write_table(camp_master *m) {
  size_t np = titop_campaign_nparams(m->c), nc = titop_campaign_ncols(m->c), nr = m->nrow;
  char path[PATH_MAX];
  qsort(m->rows, nr, sizeof *m->rows, cmp_row);
  snprintf(path, sizeof path, "%s/results.csv", m->dir);
  cli_afile f;
  int rc = cli_afile_open(m->verb, path, 1, &f);
  if (rc != CLI_OK) return rc;
  fputs("run,seed,status", f.fp);
  for (size_t i = 0; i < np; i++) {
    titop_param q;
    titop_campaign_get_param(m->c, i, &q);
    fprintf(f.fp, ",%s", q.name);
  }
  for (size_t i = 0; i < nc; i++) fprintf(f.fp, ",%s", titop_campaign_column(m->c, i));
  fputs(",message\n", f.fp);
  for (size_t r = 0; r < nr; r++) {
    const camp_row *w = &m->rows[r];
    fprintf(f.fp, "%llu,%llu,%s", (unsigned long long)w->run, (unsigned long long)w->seed,
            titop_status_name((titop_status)w->code));
    for (size_t i = 0; i < np; i++) fputc(',', f.fp), csv_num(f.fp, w->param[i]);
    for (size_t i = 0; i < nc; i++) fputc(',', f.fp), csv_num(f.fp, w->metric[i]);
    fputc(',', f.fp);
    csv_text(f.fp, w->message);
    fputc('\n', f.fp);
  }
  rc = cli_afile_commit(m->verb, &f);
  cli_afile_abort(&f);
  if (rc != CLI_OK) return rc;
  /* the .mat: NaN is not storable (titop_io_write_mat_arrays refuses it), so each numeric block
   * comes with its mask of finite entries and the non-finite entries are 0 there */
  size_t len = 1;
  for (size_t i = 0; i < np; i++) {
    titop_param q;
    titop_campaign_get_param(m->c, i, &q);
    len += strlen(q.name) + 1;
  }
  for (size_t i = 0; i < nc; i++) len += strlen(titop_campaign_column(m->c, i)) + 1;
  for (size_t r = 0; r < nr; r++) len += strlen(m->rows[r].message) + 1;
  size_t nb = nr ? nr : 1;
  double *run = malloc(nb * sizeof *run), *seed = malloc(nb * sizeof *seed), *code = malloc(nb * sizeof *code),
         *par = malloc(nb * (np ? np : 1) * sizeof *par), *met = malloc(nb * (nc ? nc : 1) * sizeof *met),
         *fin = malloc(nb * (nc ? nc : 1) * sizeof *fin);
  char *names = malloc(len), *cols = malloc(len), *msgs = malloc(len);
  if (!run || !seed || !code || !par || !met || !fin || !names || !cols || !msgs) rc = cli_fail(m->verb, TITOP_E_NOMEM);
  if (rc == CLI_OK) {
    char *p = names, *q = cols, *s = msgs;
    *p = *q = *s = '\0';
    for (size_t i = 0; i < np; i++) {
      titop_param pp;
      titop_campaign_get_param(m->c, i, &pp);
      p += sprintf(p, "%s%s", i ? "," : "", pp.name);
    }
    for (size_t i = 0; i < nc; i++) q += sprintf(q, "%s%s", i ? "," : "", titop_campaign_column(m->c, i));
    for (size_t r = 0; r < nr; r++) {
      const camp_row *w = &m->rows[r];
      run[r] = (double)w->run, seed[r] = (double)w->seed, code[r] = w->code;
      for (size_t i = 0; i < np; i++) par[r + nr * i] = isfinite(w->param[i]) ? w->param[i] : 0.0;
      for (size_t i = 0; i < nc; i++) {
        fin[r + nr * i] = isfinite(w->metric[i]);
        met[r + nr * i] = isfinite(w->metric[i]) ? w->metric[i] : 0.0;
      }
      s += sprintf(s, "%s%s", r ? "\n" : "", w->message);
    }
    titop_io_array v[] = {{"run", nr, 1, run, NULL},
                          {"seed", nr, 1, seed, NULL},
                          {"status", nr, 1, code, NULL},
                          {"parameters", nr, np, par, NULL},
                          {"parameter_names", 0, 0, NULL, names},
                          {"metrics", nr, nc, met, NULL},
                          {"metrics_finite", nr, nc, fin, NULL},
                          {"metric_names", 0, 0, NULL, cols},
                          {"messages", 0, 0, NULL, msgs}};
    snprintf(path, sizeof path, "%s/results.mat", m->dir);
    titop_status st = titop_io_write_mat_arrays(path, sizeof v / sizeof v[0], v, "campaign");
    if (st < 0) rc = cli_fail(m->verb, st);
  }
  free(run), free(seed), free(code), free(par), free(met), free(fin), free(names), free(cols), free(msgs);
  m->last_table = now();
  return rc;
}

static void progress(camp_master *m, int final) {
  double t = now();
  if (m->quiet || (!final && t - m->last_progress < PROGRESS_WALL)) return;
  m->last_progress = t;
  double el = t - m->t0, rate = el > 0 ? (double)m->ndone_here / el : 0.0;
  size_t left = m->ntodo - m->ndone_here;
  fprintf(stderr, "\rtitop %s: %zu of %llu runs done, %zu failed, %.3g runs/min, %s%.0f s left   ", m->verb,
          m->nrow, (unsigned long long)m->set.n, m->nfail, 60.0 * rate, rate > 0 ? "" : "~",
          rate > 0 ? (double)left / rate : 0.0);
  if (final) fputc('\n', stderr);
  fflush(stderr);
}

int camp_master_record(camp_master *m, uint64_t k, char *text) {
  double c0 = cpu_now();
  char path[PATH_MAX];
  snprintf(path, sizeof path, "%s/runs/run_%06llu.json", m->dir, (unsigned long long)k);
  camp_row r;
  int rc = camp_row_parse(m->verb, m->c, text, "a worker's row", &r);
  if (rc == CLI_OK && r.run != k) {
    fprintf(stderr, "titop %s: a worker returned run %llu for run %llu\n", m->verb, (unsigned long long)r.run,
            (unsigned long long)k);
    rc = CLI_BAD_INPUT;
  }
  if (rc == CLI_OK) rc = camp_write_text(m->verb, path, text);
  if (rc == CLI_OK) rc = add_row(m, &r, path);
  camp_row_free(&r);
  m->ndone_here++;
  if (rc == CLI_OK && now() - m->last_table >= TABLE_WALL) rc = write_table(m);
  progress(m, 0);
  m->record_cpu += cpu_now() - c0;
  return rc;
}

int camp_master_merge(camp_master *m, size_t ndir, char **dirs) {
  int rc = CLI_OK;
  for (size_t i = 0; rc == CLI_OK && i < ndir; i++) {
    camp_settings s;
    const char *field = NULL;
    if ((rc = camp_settings_read(m->verb, dirs[i], &s)) != CLI_OK) break;
    if (camp_settings_differ(&s, &m->set, &field)) {
      fprintf(stderr, "titop %s: %s is not a part of the campaign of %s: its %s differs\n", m->verb, dirs[i],
              dirs[0], field);
      rc = CLI_BAD_INPUT;
    }
    camp_settings_free(&s);
    size_t before = m->nrow;
    if (rc == CLI_OK) rc = load_rows(m, dirs[i]);
    if (rc == CLI_OK && !m->quiet)
      fprintf(stderr, "titop %s: %s: %zu runs\n", m->verb, dirs[i], m->nrow - before);
  }
  /* the merged rows into the output's runs/ */
  for (size_t i = 0; rc == CLI_OK && i < m->nrow; i++) {
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/runs/run_%06llu.json", m->dir, (unsigned long long)m->rows[i].run);
    rc = camp_write_text(m->verb, path, m->rows[i].text);
  }
  m->ntodo = 0;
  return rc;
}

int camp_master_finish(camp_master *m, int report) {
  int rc = write_table(m);
  if (rc == CLI_OK) rc = camp_write_summary(m);
  if (m->ntodo) progress(m, 1);
  if (m->ndone_here && !m->quiet)
    fprintf(stderr, "titop %s: the master spent %.3g ms of CPU per run recorded\n", m->verb,
            1e3 * m->record_cpu / (double)m->ndone_here);
  if (rc == CLI_OK && report) rc = cli_script(m->verb, "campaign_report.py", "TITOP_CAMPAIGN_REPORT_SCRIPT", m->dir);
  return rc;
}
