/* campaign_summary.c -- summary.json of a campaign directory (cli_campaign.h, docs/campaign.md
 * section 5): per metric the statistics over the runs that ran, the worst run with its
 * parameters, and the quantile statements of the order-statistics rule
 * (titop_campaign_order_stat) with the runs they rest on. */
#define _POSIX_C_SOURCE 200809L
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "cli_campaign.h"

static int cmp_dbl_desc(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x < y) - (x > y);
}

/* The quantile statements on column j's values over the rows that ran (and gave a number):
 * sense > 0, the r-th largest bounds the p-quantile from above; sense < 0, the r-th smallest
 * bounds the (1 - p)-quantile from below (a margin that p of the spacecraft exceed). */
static cJSON *statements(const camp_master *m, size_t j, double bound, int sense) {
  static const double P[3] = {0.95, 0.99, 0.9973};
  const double conf = 0.95;
  double *v = malloc((m->nrow ? m->nrow : 1) * sizeof *v);
  size_t n = 0;
  for (size_t r = 0; v && r < m->nrow; r++)
    if (m->rows[r].code >= 0 && !isnan(m->rows[r].metric[j])) v[n++] = sense * m->rows[r].metric[j];
  cJSON *a = cJSON_CreateArray();
  if (!v) return a;
  qsort(v, n, sizeof *v, cmp_dbl_desc); /* worst first */
  for (int i = 0; i < 3; i++) {
    size_t rk = 0, need = 0;
    titop_campaign_order_stat(n, P[i], conf, &rk);
    titop_metrics_wilks_runs(P[i], conf, &need);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "probability", P[i]);
    cJSON_AddNumberToObject(o, "confidence", conf);
    cJSON_AddNumberToObject(o, "runs", (double)n);
    cJSON_AddNumberToObject(o, "runs_needed", (double)need);
    cJSON_AddNumberToObject(o, "order", (double)rk);
    cJSON_AddStringToObject(o, "side", sense > 0 ? "upper" : "lower");
    cJSON_AddItemToObject(o, "bound", rk ? camp_jnum(sense * v[rk - 1]) : cJSON_CreateNull());
    if (isfinite(bound)) cJSON_AddItemToObject(o, "met", rk ? cJSON_CreateBool(v[rk - 1] <= bound) : cJSON_CreateNull());
    cJSON_AddItemToArray(a, o);
  }
  free(v);
  return a;
}

static cJSON *params_of(const camp_master *m, const camp_row *w) {
  cJSON *o = cJSON_CreateObject();
  for (size_t i = 0; i < titop_campaign_nparams(m->c); i++) {
    titop_param q;
    titop_campaign_get_param(m->c, i, &q);
    cJSON_AddItemToObject(o, q.name, camp_jnum(w->param[i]));
  }
  return o;
}

/* The requirement bound of column j (a mission's requirement value, a linear campaign's
 * frequency-domain `<name>.fd`), else NaN. */
static double column_bound(const camp_master *m, size_t j) {
  char name[512];
  size_t i, len;
  titop_scenario_req q;
  snprintf(name, sizeof name, "%s", titop_campaign_column(m->c, j));
  len = strlen(name);
  if (m->set.linear && len > 3 && strcmp(name + len - 3, ".fd") == 0) name[len - 3] = '\0';
  else if (m->set.linear) return NAN;
  if (titop_scenario_find_req(m->sc, name, &i) != TITOP_OK) return NAN;
  titop_scenario_get_req(m->sc, i, &q);
  return q.bound;
}

int camp_write_summary(camp_master *m) {
  size_t nc = titop_campaign_ncols(m->c), nok = 0, npass = 0;
  cJSON *root = cJSON_CreateObject(), *cols = cJSON_CreateArray(), *fails = cJSON_CreateArray();
  cJSON_AddStringToObject(root, "kind", m->set.linear ? "linear" : "mission");
  cJSON_AddStringToObject(root, "spec", m->set.spec);
  cJSON_AddStringToObject(root, "scenario", m->set.scenario);
  cJSON_AddNumberToObject(root, "seed", (double)m->set.seed);
  cJSON_AddNumberToObject(root, "runs_planned", (double)m->set.n);
  cJSON_AddNumberToObject(root, "runs_done", (double)m->nrow);
  for (size_t r = 0; r < m->nrow; r++) {
    const camp_row *w = &m->rows[r];
    if (w->code < 0) {
      cJSON *o = cJSON_CreateObject();
      cJSON_AddNumberToObject(o, "run", (double)w->run);
      cJSON_AddNumberToObject(o, "seed", (double)w->seed);
      cJSON_AddStringToObject(o, "status", titop_status_name((titop_status)w->code));
      cJSON_AddStringToObject(o, "message", w->message);
      cJSON_AddItemToObject(o, "parameters", params_of(m, w));
      cJSON_AddItemToArray(fails, o);
    } else {
      nok++;
      npass += w->metric[nc - 1] == 1.0; /* all_pass is the last column */
    }
  }
  cJSON_AddNumberToObject(root, "runs_failed", (double)(m->nrow - nok));
  cJSON_AddNumberToObject(root, "runs_all_pass", (double)npass);
  for (size_t j = 0; j < nc; j++) {
    const char *name = titop_campaign_column(m->c, j);
    size_t len = strlen(name);
    if (len > 5 && strcmp(name + len - 5, ".pass") == 0) continue; /* summarised with their value */
    double bound = column_bound(m, j), lo = INFINITY, hi = -INFINITY, sum = 0.0;
    size_t n = 0, iw = SIZE_MAX, ib = SIZE_MAX, npj = 0;
    for (size_t r = 0; r < m->nrow; r++) {
      double x = m->rows[r].metric[j];
      if (m->rows[r].code < 0 || isnan(x)) continue;
      n++, sum += x;
      if (x > hi) hi = x, iw = r;
      if (x < lo) lo = x, ib = r;
      npj += isfinite(bound) && x <= bound;
    }
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", name);
    cJSON_AddNumberToObject(o, "runs", (double)n);
    cJSON_AddItemToObject(o, "min", n ? camp_jnum(lo) : cJSON_CreateNull());
    cJSON_AddItemToObject(o, "max", n ? camp_jnum(hi) : cJSON_CreateNull());
    cJSON_AddItemToObject(o, "mean", n ? camp_jnum(sum / (double)n) : cJSON_CreateNull());
    if (isfinite(bound)) {
      cJSON_AddNumberToObject(o, "bound", bound);
      cJSON_AddNumberToObject(o, "runs_pass", (double)npj);
    }
    int sense = titop_campaign_column_sense(m->c, j); /* the worst case: the largest or the smallest */
    size_t wr = sense > 0 ? iw : sense < 0 ? ib : SIZE_MAX;
    if (wr != SIZE_MAX) {
      cJSON *wo = cJSON_AddObjectToObject(o, "worst");
      cJSON_AddNumberToObject(wo, "run", (double)m->rows[wr].run);
      cJSON_AddNumberToObject(wo, "seed", (double)m->rows[wr].seed);
      cJSON_AddItemToObject(wo, "value", camp_jnum(m->rows[wr].metric[j]));
      cJSON_AddItemToObject(wo, "parameters", params_of(m, &m->rows[wr]));
    }
    if (sense && strcmp(name, "all_pass") != 0) cJSON_AddItemToObject(o, "quantiles", statements(m, j, bound, sense));
    cJSON_AddItemToArray(cols, o);
  }
  cJSON_AddItemToObject(root, "metrics", cols);
  cJSON_AddItemToObject(root, "failures", fails);
  char *text = cJSON_Print(root), path[PATH_MAX];
  cJSON_Delete(root);
  if (!text) return cli_fail(m->verb, TITOP_E_NOMEM);
  snprintf(path, sizeof path, "%s/summary.json", m->dir);
  int rc = camp_write_text(m->verb, path, text);
  free(text);
  return rc;
}

