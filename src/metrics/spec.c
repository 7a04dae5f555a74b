/* spec.c -- index definitions: defaults, labels and validation (titop/metrics.h).
 *
 * One titop_metrics_spec describes an index for both domains: the window length dt and the
 * separation dts in seconds, the sample period ts that turns them into sample counts
 * N = round(dt/ts), Ns = round(dts/ts) (simulation.md C.2), the RPE convention and the
 * frequency-domain weighting (C.3).
 */
#include <math.h>
#include <stdint.h>

#include "titop/metrics.h"
#include "err.h"
#include "metrics_internal.h"

/* ---- Algorithmic constants --------------------------------------------------
 * WIN_MAX  largest window in samples: keeps N, N + Ns and N^2 (used by the sampled weights)
 *          far from size_t and double-integer limits. */
#define WIN_MAX 1e12

titop_status titop_metrics_spec_defaults(titop_metrics_spec *s) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "s is NULL");
  s->index = TITOP_METRICS_APE;
  s->rpe = TITOP_METRICS_RPE_POOLED;
  s->dt = 1.0;
  s->dts = 1.0;
  s->ts = 1.0;
  s->weight = TITOP_METRICS_WEIGHT_EXACT;
  return TITOP_OK;
}

const char *titop_metrics_label(const titop_metrics_spec *s) {
  if (!s) return "?";
  switch (s->index) {
    case TITOP_METRICS_APE: return "APE";
    case TITOP_METRICS_MPE: return "MPE";
    case TITOP_METRICS_RPE:
      switch (s->rpe) {
        case TITOP_METRICS_RPE_POOLED: return "RPE[pooled]";
        case TITOP_METRICS_RPE_END: return "RPE[end]";
        case TITOP_METRICS_RPE_CENTRE: return "RPE[centre]";
      }
      return "?";
    case TITOP_METRICS_PDE: return "PDE";
    case TITOP_METRICS_PRE: return "PRE";
  }
  return "?";
}

titop_status titop__metrics_check_spec(const char *fn, const titop_metrics_spec *s, size_t *nwin, size_t *nsep) {
  if (!s) return titop__err_set(TITOP_E_NULL, fn, "s is NULL");
  if ((unsigned)s->index > (unsigned)TITOP_METRICS_PRE)
    return titop__err_set(TITOP_E_ARG, fn, "s->index: %d is not a titop_metrics_index", (int)s->index);
  if ((unsigned)s->rpe > (unsigned)TITOP_METRICS_RPE_CENTRE)
    return titop__err_set(TITOP_E_ARG, fn, "s->rpe: %d is not a titop_metrics_rpe", (int)s->rpe);
  if ((unsigned)s->weight > (unsigned)TITOP_METRICS_WEIGHT_PEET)
    return titop__err_set(TITOP_E_ARG, fn, "s->weight: %d is not a titop_metrics_weight", (int)s->weight);
  if (!isfinite(s->ts) || !(s->ts > 0.0))
    return titop__err_set(TITOP_E_ARG, fn, "s->ts: sample period %g s must be finite and > 0", s->ts);
  int need_win = s->index != TITOP_METRICS_APE;
  int need_sep = s->index == TITOP_METRICS_PDE || s->index == TITOP_METRICS_PRE;
  size_t nw = 1, ns = 0;
  if (need_win) {
    if (!isfinite(s->dt) || !(s->dt > 0.0))
      return titop__err_set(TITOP_E_ARG, fn, "s->dt: window %g s must be finite and > 0", s->dt);
    double r = round(s->dt / s->ts);
    if (r < 1.0)
      return titop__err_set(TITOP_E_ARG, fn, "s->dt: window %g s is shorter than half a sample period (ts = %g s)",
                            s->dt, s->ts);
    if (r > WIN_MAX) return titop__err_set(TITOP_E_ARG, fn, "s->dt: window of %g samples is too long", r);
    nw = (size_t)r;
  }
  if (need_sep) {
    if (!isfinite(s->dts) || !(s->dts > 0.0))
      return titop__err_set(TITOP_E_ARG, fn, "s->dts: window separation %g s must be finite and > 0", s->dts);
    double r = round(s->dts / s->ts);
    if (r < 1.0)
      return titop__err_set(TITOP_E_ARG, fn, "s->dts: separation %g s is shorter than half a sample period (ts = %g s)",
                            s->dts, s->ts);
    if (r > WIN_MAX) return titop__err_set(TITOP_E_ARG, fn, "s->dts: separation of %g samples is too long", r);
    ns = (size_t)r;
  }
  if (nwin) *nwin = nw;
  if (nsep) *nsep = ns;
  return TITOP_OK;
}

titop_status titop__metrics_check_finite(const char *fn, const char *what, size_t n, const double *x) {
  for (size_t i = 0; i < n; i++)
    if (!isfinite(x[i])) return titop__err_set(TITOP_E_NONFINITE, fn, "%s[%zu] = %g is not finite", what, i, x[i]);
  return TITOP_OK;
}

titop_status titop_metrics_series_len(const titop_metrics_spec *s, size_t n, size_t *len) {
  TITOP_ENTER();
  size_t nw = 1, ns = 0;
  titop_status st = titop__metrics_check_spec(__func__, s, &nw, &ns);
  if (st) return st;
  if (!len) TITOP_FAIL(TITOP_E_NULL, "len is NULL");
  if (n == 0) TITOP_FAIL(TITOP_E_ARG, "n = 0: empty series");
  size_t need = nw + (s->index == TITOP_METRICS_PDE ? ns : 0);
  if (need > n) {
    if (s->index == TITOP_METRICS_PDE)
      TITOP_FAIL(TITOP_E_DIM, "s->dt, s->dts: two windows of %zu samples %zu apart need %zu samples, the series has %zu",
                 nw, ns, need, n);
    TITOP_FAIL(TITOP_E_DIM, "s->dt: window of %zu samples (dt = %g s) is longer than the series (%zu samples)", nw,
               s->dt, n);
  }
  *len = s->index == TITOP_METRICS_APE ? n : n - need + 1;
  return TITOP_OK;
}
