/* campaign.c -- the plan of a Monte Carlo campaign and one run of it (titop/campaign.h,
 * docs/campaign.md sections 1-3).
 *
 * Run k is a pure function of (seed, k): its spacecraft is titop_param_sample(p_i, seed, k) for
 * every uncertain parameter of the spec, its noise seed the first 53 bits of the Philox stream
 * (seed, k, NOISE_STREAM). Nothing else enters a run, so the scheduler may hand any run to any
 * process in any order. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "titop/campaign.h"
#include "titop/rng.h"
#include "err.h"

/* The sub-stream of a run's noise seed: "noise" in ASCII (any constant distinct from the
 * parameters' name hashes would do; this one is the documented one). */
#define NOISE_STREAM UINT64_C(0x6e6f697365)
#define SEED_BITS UINT64_C(0x1fffffffffffff) /* 53 bits: exact in a double (the results table) */
#define MARGIN_GM_DB 6.0                       /* the margins a linear run must meet (issue 9) */
#define MARGIN_PM_DEG 30.0
/* A linear run's columns per analysed phase: disk-based (smallest over the axes) and classical margins */
#define LIN_MCOLS 7
static const char *const lin_suffix[LIN_MCOLS] = {".stable", ".gm_db", ".pm_deg", ".disk_alpha", ".multi_alpha",
                                                  ".classical_pm_deg", ".delay_margin_s"};
#define NAME_MAX_LEN 256 /* a column name; twice this: a run's message */

struct titop_campaign {
  const titop_spec *spec;
  const titop_scenario *sc;
  titop_campaign_kind kind;
  uint64_t seed;
  size_t np;
  titop_param *par;  /* the sampled parameters (strings borrowed from the spec) */
  const char **pname;
  size_t ncol;
  char **col;
  int *sense;        /* per column: +1 larger is worse, -1 smaller is worse, 0 neither */
  size_t nlin;       /* linear: the analysed phases */
  size_t *lin_phase;
  size_t nlreq;      /* linear: the requirements of the frequency-domain budget */
  size_t *lin_req;
  char *ctl, *ctl_args;
  int have_method;
  titop_sim_method method;
  double step;
};

static char *dup_str(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

static titop_status add_col(titop_campaign *c, const char *a, const char *b, int sense) {
  char buf[NAME_MAX_LEN];
  snprintf(buf, sizeof buf, "%s%s", a, b);
  if (!(c->col[c->ncol] = dup_str(buf))) TITOP_FAIL(TITOP_E_NOMEM, "column names");
  c->sense[c->ncol++] = sense;
  return TITOP_OK;
}

/* The spec's uncertain parameters. */
static titop_status plan_params(titop_campaign *c) {
  size_t n = titop_spec_nparams(c->spec);
  c->par = calloc(n ? n : 1, sizeof *c->par);
  c->pname = calloc(n ? n : 1, sizeof *c->pname);
  if (!c->par || !c->pname) TITOP_FAIL(TITOP_E_NOMEM, "%zu parameters", n);
  for (size_t i = 0; i < n; i++) {
    titop_param p;
    titop_status st = titop_spec_get_param(c->spec, i, &p);
    if (st < 0) return st;
    if (p.kind != TITOP_PARAM_UNCERTAIN) continue;
    c->pname[c->np] = p.name;
    c->par[c->np++] = p;
  }
  return TITOP_OK;
}

/* The linear analysis of the spacecraft at values: margins of each wheel phase and the
 * frequency-domain budget of its requirements, at sample 0 (the mission's values). */
typedef struct lin_result {
  size_t nm, nb;
  titop_mission_margin *mm;       /* nph */
  titop_mission_budget_entry *be; /* nreq */
} lin_result;

static titop_status analyse(const titop_campaign *c, const double *values, lin_result *r) {
  size_t nph = titop_scenario_nphases(c->sc), nrq = titop_scenario_nreqs(c->sc);
  titop_mission *m = NULL;
  char msg[NAME_MAX_LEN * 2] = "";
  r->nm = r->nb = 0;
  r->mm = calloc(nph ? nph : 1, sizeof *r->mm);
  r->be = calloc(nrq ? nrq : 1, sizeof *r->be);
  if (!r->mm || !r->be) TITOP_FAIL(TITOP_E_NOMEM, "the analysis");
  titop_status st = titop_mission_new(c->spec, c->sc, c->np, c->pname, values, &m), s2;
  if (st >= 0 && (s2 = titop_mission_margins(m, c->spec, 0, 0, nph, r->mm, &r->nm)) != TITOP_OK && (s2 < 0 || !st))
    st = s2;
  if (st >= 0 && (s2 = titop_mission_budget(m, c->spec, 0, 0, nrq, r->be, &r->nb)) != TITOP_OK && (s2 < 0 || !st))
    st = s2;
  if (st != TITOP_OK) snprintf(msg, sizeof msg, "%s", titop_errmsg());
  titop_mission_free(m); /* may reset the message: the analysis's is restored */
  if (st != TITOP_OK) return titop__err_set(st, "run", "%s", msg);
  return st;
}

static void lin_free(lin_result *r) {
  free(r->mm);
  free(r->be);
}

static titop_status plan_columns(titop_campaign *c) {
  size_t nph = titop_scenario_nphases(c->sc), nrq = titop_scenario_nreqs(c->sc);
  size_t cap = c->kind == TITOP_CAMPAIGN_MISSION ? 2 * nrq + nph + 2 : LIN_MCOLS * nph + nrq + 1;
  c->col = calloc(cap, sizeof *c->col);
  c->sense = calloc(cap, sizeof *c->sense);
  if (!c->col || !c->sense) TITOP_FAIL(TITOP_E_NOMEM, "%zu columns", cap);
  titop_status st = TITOP_OK;
  if (c->kind == TITOP_CAMPAIGN_MISSION) {
    for (size_t i = 0; i < nrq && st >= 0; i++) {
      titop_scenario_req q;
      titop_scenario_get_req(c->sc, i, &q);
      if ((st = add_col(c, q.name, "", 1)) >= 0) st = add_col(c, q.name, ".pass", -1);
    }
    for (size_t i = 0; i < nph && st >= 0; i++) {
      titop_scenario_phase p;
      titop_scenario_get_phase(c->sc, i, &p);
      st = add_col(c, p.name, ".start", 0);
    }
    if (st >= 0) st = add_col(c, "science_time", "", -1);
    return st >= 0 ? add_col(c, "all_pass", "", -1) : st;
  }
  /* linear: which phases and requirements the analysis covers, found on the nominal spacecraft */
  double *nom = malloc((c->np ? c->np : 1) * sizeof *nom);
  lin_result r = {0, 0, NULL, NULL};
  if (!nom) st = TITOP_RAISE(TITOP_E_NOMEM, "the nominal analysis");
  for (size_t i = 0; st >= 0 && i < c->np; i++) nom[i] = c->par[i].nominal;
  if (st >= 0 && (st = analyse(c, nom, &r)) < 0) titop__err_wrap(st, "titop_campaign_new (nominal)");
  if (st >= 0 && (!(c->lin_phase = calloc(r.nm ? r.nm : 1, sizeof *c->lin_phase)) ||
                  !(c->lin_req = calloc(r.nb ? r.nb : 1, sizeof *c->lin_req))))
    st = TITOP_RAISE(TITOP_E_NOMEM, "phases");
  for (size_t i = 0; st >= 0 && i < r.nm; i++) {
    titop_scenario_phase p;
    titop_scenario_get_phase(c->sc, r.mm[i].phase, &p);
    c->lin_phase[c->nlin++] = r.mm[i].phase;
    for (int k = 0; k < LIN_MCOLS && st >= 0; k++) st = add_col(c, p.name, lin_suffix[k], -1);
  }
  for (size_t i = 0; st >= 0 && i < r.nb; i++) {
    titop_scenario_req q;
    titop_scenario_get_req(c->sc, r.be[i].req, &q);
    c->lin_req[c->nlreq++] = r.be[i].req;
    st = add_col(c, q.name, ".fd", 1);
  }
  if (st >= 0) st = add_col(c, "all_pass", "", -1);
  free(nom);
  lin_free(&r);
  return st;
}

titop_status titop_campaign_new(const titop_spec *spec, const titop_scenario *sc, titop_campaign_kind kind,
                                uint64_t seed, titop_campaign **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!spec || !sc) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", spec ? "sc" : "spec");
  if (kind != TITOP_CAMPAIGN_MISSION && kind != TITOP_CAMPAIGN_LINEAR)
    TITOP_FAIL(TITOP_E_ARG, "kind %d: expected TITOP_CAMPAIGN_MISSION or TITOP_CAMPAIGN_LINEAR", (int)kind);
  titop_campaign *c = calloc(1, sizeof *c);
  if (!c) TITOP_FAIL(TITOP_E_NOMEM, "the campaign");
  c->spec = spec, c->sc = sc, c->kind = kind, c->seed = seed;
  titop_status st = plan_params(c);
  if (st >= 0) st = plan_columns(c);
  if (st < 0) {
    titop_campaign_free(c);
    return st;
  }
  *out = c;
  return st;
}

void titop_campaign_free(titop_campaign *c) {
  if (!c) return;
  for (size_t i = 0; i < c->ncol; i++) free(c->col[i]);
  free(c->col);
  free(c->sense);
  free(c->par);
  free(c->pname);
  free(c->lin_phase);
  free(c->lin_req);
  free(c->ctl);
  free(c->ctl_args);
  free(c);
}

titop_status titop_campaign_set_controller(titop_campaign *c, const char *path, const char *args) {
  TITOP_ENTER();
  if (!c) TITOP_FAIL(TITOP_E_NULL, "c is NULL");
  if (c->kind == TITOP_CAMPAIGN_LINEAR && path)
    TITOP_FAIL(TITOP_E_MISUSE, "a linear campaign analyses the baseline laws: no controller library");
  char *p = path ? dup_str(path) : NULL, *a = path && args ? dup_str(args) : NULL;
  if ((path && !p) || (path && args && !a)) {
    free(p), free(a);
    TITOP_FAIL(TITOP_E_NOMEM, "controller path");
  }
  free(c->ctl), free(c->ctl_args);
  c->ctl = p, c->ctl_args = a;
  return TITOP_OK;
}

titop_status titop_campaign_set_method(titop_campaign *c, titop_sim_method method, double step) {
  TITOP_ENTER();
  if (!c) TITOP_FAIL(TITOP_E_NULL, "c is NULL");
  if (method != TITOP_SIM_RK4 && method != TITOP_SIM_EXPRK4 && method != TITOP_SIM_CVODE)
    TITOP_FAIL(TITOP_E_ARG, "method %d unknown", (int)method);
  if (!(step >= 0.0) || !isfinite(step)) TITOP_FAIL(TITOP_E_ARG, "step %g: expected >= 0 (0: the default)", step);
  c->have_method = 1, c->method = method, c->step = step;
  return TITOP_OK;
}

size_t titop_campaign_nparams(const titop_campaign *c) { return c ? c->np : 0; }

titop_status titop_campaign_get_param(const titop_campaign *c, size_t i, titop_param *p) {
  TITOP_ENTER();
  if (!c || !p) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", c ? "p" : "c");
  if (i >= c->np) TITOP_FAIL(TITOP_E_ARG, "parameter %zu of %zu", i, c->np);
  *p = c->par[i];
  return TITOP_OK;
}

titop_status titop_campaign_draw(const titop_campaign *c, uint64_t k, double *values, uint64_t *seed) {
  TITOP_ENTER();
  if (!c || !seed || (c->np && !values)) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !c ? "c" : !seed ? "seed" : "values");
  for (size_t i = 0; i < c->np; i++) {
    titop_status st = titop_param_sample(&c->par[i], c->seed, k, &values[i]);
    if (st < 0) return st;
  }
  titop_rng r;
  titop_rng_init(&r, c->seed, k, NOISE_STREAM);
  *seed = titop_rng_u64(&r) & SEED_BITS;
  return TITOP_OK;
}

size_t titop_campaign_ncols(const titop_campaign *c) { return c ? c->ncol : 0; }

const char *titop_campaign_column(const titop_campaign *c, size_t i) { return c && i < c->ncol ? c->col[i] : NULL; }

int titop_campaign_column_sense(const titop_campaign *c, size_t i) { return c && i < c->ncol ? c->sense[i] : 0; }

/* A mission run: the compliance table into metrics (columns of plan_columns). */
static titop_status fly(const titop_campaign *c, const double *values, uint64_t seed, double *metrics) {
  titop_mission *m = NULL;
  char warn[NAME_MAX_LEN * 2] = "";
  titop_status st = titop_mission_new(c->spec, c->sc, c->np, c->pname, values, &m), s2 = TITOP_OK;
  if (st > 0) snprintf(warn, sizeof warn, "%s", titop_errmsg()); /* the next calls reset the message */
  if (st >= 0 && c->ctl) s2 = titop_mission_set_controller(m, c->ctl, c->ctl_args);
  if (st >= 0 && s2 >= 0 && c->have_method) {
    titop_sim_method meth;
    double step;
    titop_sim_get_method(titop_mission_sim(m), &meth, &step, NULL, NULL);
    s2 = titop_mission_set_method(m, c->method, c->step > 0.0 ? c->step : step);
  }
  if (st >= 0 && s2 >= 0) s2 = titop_mission_set_seed(m, seed);
  if (st >= 0 && s2 >= 0) s2 = titop_mission_run(m);
  if (st >= 0 && s2 != TITOP_OK && (s2 < 0 || st == TITOP_OK)) {
    st = s2;
    snprintf(warn, sizeof warn, "%s", titop_errmsg());
  }
  if (st < 0 && !warn[0]) snprintf(warn, sizeof warn, "%s", titop_errmsg());
  if (st >= 0) {
    size_t j = 0, nrq = titop_mission_nreqs(m), nph = titop_scenario_nphases(c->sc);
    int all = 1;
    for (size_t i = 0; i < nrq; i++) {
      titop_mission_result r;
      titop_mission_get_result(m, i, &r);
      metrics[j++] = r.evaluated ? r.value : NAN;
      metrics[j++] = r.evaluated && r.pass;
      all &= r.evaluated && r.pass;
    }
    for (size_t i = 0; i < nph; i++) {
      double t0, t1;
      titop_mission_phase_time(m, i, &t0, &t1);
      metrics[j++] = t0;
    }
    metrics[j++] = titop_mission_science_time(m);
    metrics[j] = all;
  }
  titop_mission_free(m); /* may reset the message: the run's is restored */
  if (st != TITOP_OK && warn[0]) return titop__err_set(st, "run", "%s", warn);
  return st;
}

/* A linear run: the margins of each analysed phase and the budget of its requirements (columns
 * of plan_columns). */
static titop_status linear(const titop_campaign *c, const double *values, double *metrics) {
  lin_result r = {0, 0, NULL, NULL};
  titop_status st = analyse(c, values, &r);
  if (st >= 0 && (r.nm != c->nlin || r.nb != c->nlreq))
    st = TITOP_RAISE(TITOP_E_STATE, "%zu phases and %zu requirements analysed, the nominal had %zu and %zu", r.nm,
                     r.nb, c->nlin, c->nlreq);
  int all = 1;
  for (size_t i = 0; st >= 0 && i < r.nm; i++) {
    const titop_mission_margin *q = &r.mm[i];
    double gm = INFINITY, pm = INFINITY, al = INFINITY, cpm = INFINITY, dm = INFINITY;
    for (int a = 0; a < 3; a++) {
      gm = fmin(gm, q->gm_db[a]), pm = fmin(pm, q->pm_deg[a]), al = fmin(al, q->alpha[a]);
      cpm = fmin(cpm, fabs(q->cpm_deg[a])), dm = fmin(dm, q->dm[a]);
    }
    double *o = metrics + LIN_MCOLS * i, v[LIN_MCOLS] = {q->stable, gm, pm, al, q->multi_alpha, cpm, dm};
    o[0] = v[0];
    for (int k = 1; k < LIN_MCOLS; k++) o[k] = q->stable ? v[k] : NAN;
    all &= q->stable && gm >= MARGIN_GM_DB && pm >= MARGIN_PM_DEG;
  }
  for (size_t i = 0; st >= 0 && i < r.nb; i++)
    metrics[LIN_MCOLS * r.nm + i] = r.be[i].evaluated ? r.be[i].value : NAN;
  if (st >= 0) metrics[LIN_MCOLS * r.nm + r.nb] = all;
  lin_free(&r);
  return st;
}

titop_status titop_campaign_run(titop_campaign *c, uint64_t k, double *metrics, titop_status *run_status, char *msg,
                                size_t cap) {
  TITOP_ENTER();
  if (!c || !metrics || !run_status || (cap && !msg))
    TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !c ? "c" : !metrics ? "metrics" : !run_status ? "run_status" : "msg");
  for (size_t i = 0; i < c->ncol; i++) metrics[i] = NAN;
  double *values = malloc((c->np ? c->np : 1) * sizeof *values);
  if (!values) TITOP_FAIL(TITOP_E_NOMEM, "run %llu's values", (unsigned long long)k);
  uint64_t seed = 0;
  titop_status st = titop_campaign_draw(c, k, values, &seed);
  if (st >= 0) st = c->kind == TITOP_CAMPAIGN_MISSION ? fly(c, values, seed, metrics) : linear(c, values, metrics);
  free(values);
  *run_status = st;
  if (cap) snprintf(msg, cap, "%s", st == TITOP_OK ? "" : titop_errmsg());
  if (st < 0)
    for (size_t i = 0; i < c->ncol; i++) metrics[i] = NAN; /* a failed run gives no partial metrics */
  return TITOP_OK;
}

titop_status titop_campaign_order_stat(size_t n, double p, double c, size_t *r) {
  TITOP_ENTER();
  if (!r) TITOP_FAIL(TITOP_E_NULL, "r is NULL");
  if (!(p > 0.0 && p < 1.0) || !(c > 0.0 && c < 1.0))
    TITOP_FAIL(TITOP_E_OUTOFRANGE, "p = %g, c = %g: expected both in (0, 1)", p, c);
  /* X = runs at or above the p-quantile ~ Bin(n, q), q = 1 - p; tail(j) = P(X >= j), summed
   * from j = n down: the first j with tail(j) >= c is the largest such r */
  double q = 1.0 - p, lq = log(q), lp = log(p), ln1 = lgamma((double)n + 1.0), tail = 0.0;
  *r = 0;
  for (size_t j = n; j >= 1; j--) {
    double lj = ln1 - lgamma((double)j + 1.0) - lgamma((double)(n - j) + 1.0) + (double)j * lq + (double)(n - j) * lp;
    tail += exp(lj);
    if (tail >= c) {
      *r = j;
      break;
    }
  }
  return TITOP_OK;
}
