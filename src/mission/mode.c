/* mode.c -- the mission's mode manager (titop/mission.h, docs/mission.md section 4): the
 * active phase of a scenario from the errors seen so far, with the hold and time-out rules.
 *
 * Each switch requirement keeps the last W samples of the error components it reads (W = 1 for
 * APE, N = round(dt/ts) for MPE and RPE, Ns + N for PDE, Ns = round(dts/ts)) in a ring buffer,
 * and is judged over that trailing window at every sample once the window is full.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "titop/mission.h"
#include "err.h"

/* Algorithmic constants */
#define STEP_RTOL 1e-9 /* a sample time may differ from the previous one + ts by this fraction of ts */

/* One judged quantity of a requirement: one error component, or two (the 2-axis angle). */
typedef struct check {
  int comp[2]; /* indices into [att x y z, los x y]; comp[1] < 0: one component */
} check;

typedef struct req_state {
  titop_scenario_req r;
  size_t w, n, ns; /* buffer length, averaging window, separation (samples) */
  size_t ncheck;
  check checks[3];
  double *buf;      /* 5 components x w samples, ring (only the components used are filled) */
  size_t count;     /* samples since the phase started (saturates at w) */
  size_t head;      /* next write position */
  double held_from; /* start of the current holding streak, NAN when not holding */
} req_state;

struct titop_mode_manager {
  const titop_scenario *sc;
  double ts, t_last;
  size_t phase, nreq;
  int started;
  double *start; /* nphases start times */
  req_state *req; /* one per requirement of the scenario (only switch ones get buffers) */
};

void titop_mode_manager_free(titop_mode_manager *mm) {
  if (!mm) return;
  for (size_t i = 0; i < mm->nreq; i++) free(mm->req[i].buf);
  free(mm->req);
  free(mm->start);
  free(mm);
}

static void reset(req_state *q) {
  q->count = 0;
  q->head = 0;
  q->held_from = NAN;
}

titop_status titop_mode_manager_new(const titop_scenario *sc, double ts, titop_mode_manager **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!sc) TITOP_FAIL(TITOP_E_NULL, "sc is NULL");
  if (!(ts > 0.0) || !isfinite(ts)) TITOP_FAIL(TITOP_E_RANGE, "ts = %g must be > 0", ts);
  titop_mode_manager *mm = NULL;
  if (titop__calloc(1, sizeof *mm, &mm) < 0) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  mm->sc = sc;
  mm->ts = ts;
  mm->nreq = titop_scenario_nreqs(sc);
  titop_status st = titop__calloc(titop_scenario_nphases(sc), sizeof *mm->start, &mm->start);
  if (st >= 0) st = titop__calloc(mm->nreq ? mm->nreq : 1, sizeof *mm->req, &mm->req);
  for (size_t i = 0; i < titop_scenario_nphases(sc) && st >= 0; i++) mm->start[i] = NAN;
  for (size_t i = 0; i < mm->nreq && st >= 0; i++) {
    req_state *q = &mm->req[i];
    titop_scenario_get_req(sc, i, &q->r);
    const titop_metrics_spec *m = &q->r.metric;
    q->n = m->index == TITOP_METRICS_APE ? 1 : (size_t)llround(m->dt / ts);
    q->ns = m->index == TITOP_METRICS_PDE || m->index == TITOP_METRICS_PRE ? (size_t)llround(m->dts / ts) : 0;
    if (q->n == 0) st = TITOP_RAISE(TITOP_E_RANGE, "requirement '%s': dt = %g s is shorter than ts = %g s", q->r.name, m->dt, ts);
    q->w = q->n + q->ns;
    /* the checks: each selected axis alone, the 2-axis angle as a pair */
    int base = q->r.signal == TITOP_SIGNAL_LOS ? 3 : 0;
    for (int b = 0; b < 3; b++)
      if (q->r.axes & (1u << b)) q->checks[q->ncheck++] = (check){{base + b, -1}};
    if (q->r.axes & TITOP_AXIS_LOS) q->checks[q->ncheck++] = (check){{3, 4}};
    if (st >= 0) st = titop__calloc(5 * q->w, sizeof *q->buf, &q->buf);
    reset(q);
  }
  if (st < 0) {
    titop_mode_manager_free(mm);
    return st;
  }
  *out = mm;
  return TITOP_OK;
}

/* Sample k samples back (0: the newest) of component c. */
static double back(const req_state *q, int c, size_t k) {
  size_t i = (q->head + q->w - 1 - k) % q->w;
  return q->buf[(size_t)c * q->w + i];
}

/* Mean of component c over n samples ending k back. */
static double mean_back(const req_state *q, int c, size_t k, size_t n) {
  double s = 0.0;
  for (size_t j = 0; j < n; j++) s += back(q, c, k + j);
  return s / (double)n;
}

/* The judged quantity of one component (its square for the pooled RPE: a variance). */
static double quantity(const req_state *q, int c) {
  const titop_metrics_spec *m = &q->r.metric;
  double e = back(q, c, 0);
  switch (m->index) {
    case TITOP_METRICS_APE: return e;
    case TITOP_METRICS_MPE: return mean_back(q, c, 0, q->n);
    case TITOP_METRICS_RPE:
      if (m->rpe == TITOP_METRICS_RPE_POOLED) {
        double mu = mean_back(q, c, 0, q->n), v = 0.0;
        for (size_t j = 0; j < q->n; j++) v += (back(q, c, j) - mu) * (back(q, c, j) - mu);
        return v / (double)q->n;
      }
      return e - mean_back(q, c, 0, q->n);
    default: return mean_back(q, c, 0, q->n) - mean_back(q, c, q->ns, q->n); /* PDE */
  }
}

/* Whether requirement q holds over its trailing window (full windows only). */
static int holds(const req_state *q) {
  if (q->count < q->w) return 0;
  int pooled = q->r.metric.index == TITOP_METRICS_RPE && q->r.metric.rpe == TITOP_METRICS_RPE_POOLED;
  for (size_t k = 0; k < q->ncheck; k++) {
    double a = quantity(q, q->checks[k].comp[0]), v;
    if (q->checks[k].comp[1] < 0)
      v = pooled ? sqrt(a) : fabs(a);
    else {
      double b = quantity(q, q->checks[k].comp[1]);
      v = pooled ? sqrt(a + b) : sqrt(a * a + b * b);
    }
    if (!(v <= q->r.bound)) return 0;
  }
  return 1;
}

titop_status titop_mode_manager_step(titop_mode_manager *mm, double t, const double *att, const double *los,
                                     size_t *phase, int *switched) {
  TITOP_ENTER();
  if (!mm || !phase) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !mm ? "mm" : "phase");
  if (switched) *switched = 0;
  if (!isfinite(t)) TITOP_FAIL(TITOP_E_NONFINITE, "t = %g", t);
  if (mm->started && !(fabs(t - mm->t_last - mm->ts) <= STEP_RTOL * mm->ts))
    TITOP_FAIL(TITOP_E_ARG, "t = %.17g s: the next sample is %.17g s (ts = %g s)", t, mm->t_last + mm->ts, mm->ts);
  titop_scenario_phase ph;
  titop_scenario_get_phase(mm->sc, mm->phase, &ph);
  double e[5] = {0, 0, 0, 0, 0};
  for (size_t k = 0; k < ph.nswitch; k++) {
    const req_state *q = &mm->req[ph.switch_reqs[k]];
    const double *src = q->r.signal == TITOP_SIGNAL_LOS ? los : att;
    if (!src) TITOP_FAIL(TITOP_E_NULL, "%s is NULL: requirement '%s' of phase '%s' reads it",
                         q->r.signal == TITOP_SIGNAL_LOS ? "los" : "att", q->r.name, ph.name);
  }
  for (int c = 0; c < 5; c++) {
    const double *src = c < 3 ? att : los;
    if (!src) continue;
    e[c] = src[c < 3 ? c : c - 3];
    if (!isfinite(e[c])) TITOP_FAIL(TITOP_E_NONFINITE, "%s[%d] = %g at t = %g s", c < 3 ? "att" : "los", c < 3 ? c : c - 3, e[c], t);
  }
  /* every input checked: the sample is taken */
  if (!mm->started) {
    mm->started = 1;
    mm->start[0] = t;
  }
  mm->t_last = t;
  /* judge the active phase's switch requirements at t */
  int all = ph.nswitch > 0;
  for (size_t k = 0; k < ph.nswitch; k++) {
    req_state *q = &mm->req[ph.switch_reqs[k]];
    for (int c = 0; c < 5; c++) q->buf[(size_t)c * q->w + q->head] = e[c];
    q->head = (q->head + 1) % q->w;
    if (q->count < q->w) q->count++;
    if (holds(q)) {
      if (isnan(q->held_from)) q->held_from = t;
    } else
      q->held_from = NAN;
    all = all && !isnan(q->held_from) && t - q->held_from >= ph.hold - STEP_RTOL * mm->ts;
  }
  double elapsed = t - mm->start[mm->phase];
  int last = mm->phase + 1 == titop_scenario_nphases(mm->sc);
  if (!last && ((all && elapsed >= ph.min_duration - STEP_RTOL * mm->ts) || elapsed >= ph.max_duration - STEP_RTOL * mm->ts)) {
    mm->phase++;
    mm->start[mm->phase] = t;
    titop_scenario_get_phase(mm->sc, mm->phase, &ph);
    for (size_t k = 0; k < ph.nswitch; k++) reset(&mm->req[ph.switch_reqs[k]]);
    if (switched) *switched = 1;
  }
  *phase = mm->phase;
  return TITOP_OK;
}

titop_status titop_mode_manager_phase_start(const titop_mode_manager *mm, size_t i, double *t0) {
  TITOP_ENTER();
  if (!mm || !t0) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !mm ? "mm" : "t0");
  if (i >= titop_scenario_nphases(mm->sc)) TITOP_FAIL(TITOP_E_ARG, "phase %zu: the scenario has %zu", i, titop_scenario_nphases(mm->sc));
  *t0 = mm->start[i];
  return TITOP_OK;
}
