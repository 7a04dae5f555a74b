/* window.c -- sliding window means and variances in O(n) with compensated summation.
 *
 * Implements simulation.md C.2 item 2 (m_j by a running sum) and the windowed variance of
 * item 3a. The running sum uses Neumaier's compensated summation (A. Neumaier, "Rundungsfehler-
 * analyse einiger Verfahren zur Summation endlicher Summen", ZAMM 54 (1974) 39-51); the
 * variance the sliding form of Welford's update (B. P. Welford, Technometrics 4 (1962) 419-420;
 * T. F. Chan, G. H. Golub, R. J. LeVeque, "Algorithms for computing the sample variance",
 * Am. Stat. 37 (1983) 242-247). Both are re-anchored periodically by a fresh computation over
 * the window, so their error does not grow with the length of the series.
 */
#include <math.h>

#include "titop/metrics.h"
#include "err.h"
#include "metrics_internal.h"

/* ---- Algorithmic constants --------------------------------------------------
 * ANCHOR_MIN  re-anchoring period in windows is max(N, ANCHOR_MIN): the fresh N-term sums then
 *             cost at most one extra addition per sample, and between anchors at most
 *             max(N, 256) compensated updates accumulate (error ~ 2 eps per update on the
 *             compensated value, negligible). */
#define ANCHOR_MIN 256

static size_t anchor_period(size_t nwin) { return nwin > ANCHOR_MIN ? nwin : ANCHOR_MIN; }

void titop__slider_init(titop__slider *sl, const double *e, size_t nwin) {
  sl->e = e;
  sl->nwin = nwin;
  sl->per = anchor_period(nwin);
  sl->j = 0;
  sl->k.s = sl->k.c = 0.0;
  sl->m2.s = sl->m2.c = 0.0;
  sl->mprev = 0.0;
}

double titop__slider_mean(titop__slider *sl) {
  size_t j = sl->j++, nwin = sl->nwin;
  const double *e = sl->e;
  if (j % sl->per == 0) {
    sl->k.s = 0.0;
    sl->k.c = 0.0;
    for (size_t i = 0; i < nwin; i++) titop__ksum_add(&sl->k, e[j + i]);
  } else {
    titop__ksum_add(&sl->k, e[j + nwin - 1]);
    titop__ksum_add(&sl->k, -e[j - 1]);
  }
  /* division rather than multiplication by 1/N: m_j is then correctly rounded from the sum */
  return titop__ksum_val(&sl->k) / (double)nwin;
}

double titop__slider_var(titop__slider *sl) {
  size_t j = sl->j, nwin = sl->nwin;
  const double *e = sl->e;
  double m = titop__slider_mean(sl);
  if (j % sl->per == 0) {
    /* corrected two-pass (Chan, Golub, LeVeque eq. 1.7): sum d^2 - (sum d)^2 / N, d = e - m */
    titop__ksum sq = {0.0, 0.0}, sd = {0.0, 0.0};
    for (size_t i = 0; i < nwin; i++) {
      double d = e[j + i] - m;
      titop__ksum_add(&sq, d * d);
      titop__ksum_add(&sd, d);
    }
    double s1 = titop__ksum_val(&sd);
    sl->m2.s = titop__ksum_val(&sq) - s1 * s1 / (double)nwin;
    sl->m2.c = 0.0;
  } else {
    /* sliding Welford: M2 += (x_in - x_out)((x_in - m_new) + (x_out - m_old)) */
    double xin = e[j + nwin - 1], xout = e[j - 1];
    titop__ksum_add(&sl->m2, (xin - xout) * ((xin - m) + (xout - sl->mprev)));
  }
  sl->mprev = m;
  double val = titop__ksum_val(&sl->m2);
  return val > 0.0 ? val / (double)nwin : 0.0;
}

void titop__metrics_wmean(size_t n, const double *e, size_t nwin, double *m) {
  titop__slider sl;
  titop__slider_init(&sl, e, nwin);
  for (size_t j = 0, nj = n - nwin + 1; j < nj; j++) m[j] = titop__slider_mean(&sl);
}

titop_status titop_metrics_window_mean(size_t n, const double *e, size_t nwin, double *m) {
  TITOP_ENTER();
  if (!e) TITOP_FAIL(TITOP_E_NULL, "e is NULL");
  if (!m) TITOP_FAIL(TITOP_E_NULL, "m is NULL");
  if (n == 0) TITOP_FAIL(TITOP_E_ARG, "n = 0: empty series");
  if (nwin == 0) TITOP_FAIL(TITOP_E_ARG, "nwin = 0: empty window");
  if (nwin > n) TITOP_FAIL(TITOP_E_DIM, "nwin: window of %zu samples is longer than the series (%zu samples)", nwin, n);
  titop_status st = titop__metrics_check_finite(__func__, "e", n, e);
  if (st) return st;
  titop__metrics_wmean(n, e, nwin, m);
  return TITOP_OK;
}
