/* mission_eval.c -- a requirement judged on the mission's true errors (docs/mission.md section 6):
 * the samples of its evaluation window [t_phase + start, t_phase + start + length) (length 0: to
 * the phase's end; clipped at it), its index series per selected axis (or the 2-axis LOS angle),
 * the statistic of its interpretation at its probability (titop_metrics_eval, one run), and the
 * largest value over the axes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "mission_internal.h"
#include "titop/metrics.h"
#include "titop/mission.h"

#define WIN_EPS 1e-6 /* window edges: a sample belongs when t >= t0 - eps ts and t < t1 - eps ts */

titop_status mission__eval_req(const titop_scenario *sc, size_t k, const double *hist, size_t nh, size_t nrow,
                               double ts, const double *pstart, const double *pend, titop_mission_result *res) {
  titop_scenario_req r;
  titop_status st = titop_scenario_get_req(sc, k, &r);
  if (st < 0) return st;
  memset(res, 0, sizeof *res);
  res->name = r.name;
  r.metric.ts = ts;
  res->label = titop_metrics_label(&r.metric);
  res->bound = r.bound;
  res->value = res->margin = res->t0 = res->t1 = NAN;
  if (isnan(pstart[r.phase])) return TITOP_OK; /* the phase never started */
  double t0 = pstart[r.phase] + r.start, t1 = r.length > 0.0 ? t0 + r.length : pend[r.phase];
  t1 = fmin(t1, pend[r.phase]);
  res->t0 = t0;
  res->t1 = t1;
  size_t a = 0, b;
  while (a < nh && hist[nrow * a] < t0 - WIN_EPS * ts) a++;
  b = a;
  while (b < nh && hist[nrow * b] < t1 - WIN_EPS * ts) b++;
  size_t n = b - a, len = 0;
  res->nsamples = n;
  if (n == 0 || titop_metrics_series_len(&r.metric, n, &len) < 0 || len == 0) {
    titop__err_reset(); /* a window too short for its index: not evaluated */
    return TITOP_OK;
  }
  double *e = NULL;
  if ((st = titop__calloc(2 * n, sizeof *e, &e)) < 0) return st;
  int base = r.signal == TITOP_SIGNAL_ATTITUDE ? TITOP_MISSION_ATT : TITOP_MISSION_LOS;
  double worst = -1.0;
  for (int ax = 0; ax < 4 && st >= 0; ax++) {
    if (!(r.axes & (1u << ax))) continue;
    size_t na = ax == 3 ? 2 : 1;
    int ok = 1;
    for (size_t j = 0; j < n; j++)
      for (size_t c = 0; c < na; c++) {
        double v = hist[nrow * (a + j) + 1 + base + (ax == 3 ? (int)c : ax)];
        e[j + n * c] = v;
        ok &= isfinite(v);
      }
    if (!ok) { /* no such signal in this model (a spec without LOS), or not finite: not evaluated */
      free(e);
      return TITOP_OK;
    }
    titop_metrics_result mr;
    st = titop_metrics_eval(&r.metric, r.interp, r.probability, 1, n, na, e, &mr);
    if (st >= 0 && mr.value > worst) worst = mr.value, res->worst_axis = (size_t)ax;
  }
  free(e);
  if (st < 0) return st;
  res->evaluated = 1;
  res->value = worst;
  res->margin = (r.bound - worst) / r.bound;
  res->pass = worst <= r.bound;
  return TITOP_OK;
}
