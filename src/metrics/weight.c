/* weight.c -- frequency-domain weighting functions W(w) = |F(jw)|^2 of the pointing indices.
 *
 * EXACT: the squared gains of continuous windows of length dt (simulation.md C.3 table; the
 * window mean is the filter (1 - e^{-s dt}) / (s dt), |.| = |sinc(w dt / 2)|).
 * SAMPLED: the same filters on N-sample windows, (1/N) sum_{k<N} z^-k at z = e^{j w ts},
 * |.| = D(w) = sin(N w ts / 2) / (N sin(w ts / 2)); for samples e_k = e(k ts) of a stationary
 * process of PSD S the variance of a discrete index is exactly (1/pi) int_0^inf W S dw
 * (the periodic W folds the aliased PSD).
 * PEET: rational approximations used by the ESA Pointing Error Engineering Tool
 * (Ott et al., ESA GNC 2011/2014), as implemented in IQClab auxiliary/fPEET.m; the PDE filter
 * is ours (simulation.md C.3). Only MPE, RPE (pooled) and PDE/PRE have one.
 */
#include <math.h>

#include "titop/metrics.h"
#include "err.h"
#include "metrics_internal.h"

/* ---- Algorithmic constants --------------------------------------------------
 * SINC_SERIES  |x| below which 1 - sinc x is summed from its Taylor series (8 terms: the
 *              truncation error is below x^18 / 19! < 1e-17 relative at |x| = 0.5). */
#define SINC_SERIES 0.5

/* ---- static helpers ------------------------------------------------------- */
static double omsinc(double x);
static double sinc(double x);
static double rpe_phase_gain(double omd, double d, double phi);

/* 1 - sin(x)/x without cancellation. */
static double omsinc(double x) {
  double ax = fabs(x);
  if (ax < SINC_SERIES) {
    /* sum_{k=1}^{8} (-1)^{k+1} x^{2k} / (2k+1)!, Horner in x^2 */
    static const double c[8] = {1.0 / 6.0,           -1.0 / 120.0,          1.0 / 5040.0,
                                -1.0 / 362880.0,     1.0 / 39916800.0,      -1.0 / 6227020800.0,
                                1.0 / 1307674368000.0, -1.0 / 355687428096000.0};
    double x2 = x * x, t = c[7];
    for (int k = 6; k >= 0; k--) t = c[k] + x2 * t;
    return x2 * t;
  }
  return 1.0 - sin(x) / x;
}

static double sinc(double x) { return 1.0 - omsinc(x); }

/* |1 - D e^{-j phi}|^2 with 1 - D = omd, without cancellation at small phi and omd. */
static double rpe_phase_gain(double omd, double d, double phi) {
  double sh = sin(0.5 * phi);
  double re = omd + d * 2.0 * sh * sh, im = d * sin(phi);
  return re * re + im * im;
}

double titop__metrics_weight(const titop_metrics_spec *s, size_t nwin, size_t nsep, double w) {
  if (s->index == TITOP_METRICS_APE) return 1.0;
  if (s->weight == TITOP_METRICS_WEIGHT_PEET) {
    double a = s->dt * w, t = a * a, den = t * t + 12.0 * t + 144.0;
    double mpe = 4.0 * (36.0 + t) / den;
    switch (s->index) {
      case TITOP_METRICS_MPE: return mpe;
      case TITOP_METRICS_RPE: return t * (t + 12.0) / den;
      default: {
        double b = s->dts * w;
        return mpe * 4.0 * b * b / (b * b + 4.0);
      }
    }
  }
  double d, omd, phi_end, phi_c, sep;
  if (s->weight == TITOP_METRICS_WEIGHT_EXACT) {
    double x = 0.5 * w * s->dt;
    omd = omsinc(x);
    d = 1.0 - omd;
    phi_end = x;  /* window centre dt/2 before its end */
    phi_c = 0.0;  /* the centre sample is the window centre */
    sep = sin(0.5 * w * s->dts);
  } else {
    /* D = sinc(N y) / sinc(y), y = u/2 with u = w ts reduced to [-pi, pi]: sinc(y) >= 2/pi */
    double u = remainder(w * s->ts, 2.0 * TITOP__PI), y = 0.5 * u, nn = (double)nwin;
    double sy = sinc(y);
    if (nwin == 1) {
      d = 1.0;
      omd = 0.0;
    } else {
      omd = (omsinc(nn * y) - omsinc(y)) / sy;
      d = 1.0 - omd;
    }
    phi_end = u * 0.5 * (nn - 1.0);
    phi_c = u * (0.5 * (nn - 1.0) - (double)(nwin / 2));
    sep = sin(0.5 * u * (double)nsep);
  }
  switch (s->index) {
    case TITOP_METRICS_MPE: return d * d;
    case TITOP_METRICS_RPE:
      switch (s->rpe) {
        case TITOP_METRICS_RPE_POOLED: return omd * (1.0 + d);
        case TITOP_METRICS_RPE_END: return rpe_phase_gain(omd, d, phi_end);
        case TITOP_METRICS_RPE_CENTRE: return rpe_phase_gain(omd, d, phi_c);
      }
      return 0.0;
    default: return 4.0 * sep * sep * d * d;
  }
}

void titop__metrics_weight_bounds(const titop_metrics_spec *s, double *wmax, double *wbar) {
  double mx = 1.0, mean = 1.0;
  size_t nw = 1, ns = 1;
  if (s->weight == TITOP_METRICS_WEIGHT_SAMPLED) {
    nw = (size_t)round(s->dt / s->ts);
    ns = (size_t)round(s->dts / s->ts);
  }
  double n = (double)nw;
  switch (s->index) {
    case TITOP_METRICS_APE: break;
    case TITOP_METRICS_MPE:
      mean = s->weight == TITOP_METRICS_WEIGHT_SAMPLED ? 1.0 / n : 0.0;
      break;
    case TITOP_METRICS_RPE:
      if (s->rpe != TITOP_METRICS_RPE_POOLED) mx = 4.0;
      mean = s->weight == TITOP_METRICS_WEIGHT_SAMPLED ? 1.0 - 1.0 / n : 1.0;
      break;
    default:
      mx = 4.0;
      /* sampled: sum of the squared taps of m_{j+Ns} - m_j (overlapping taps cancel) */
      mean = s->weight == TITOP_METRICS_WEIGHT_SAMPLED ? 2.0 * (ns < nw ? (double)ns : n) / (n * n) : 0.0;
      break;
  }
  *wmax = mx;
  *wbar = mean;
}

titop_status titop_metrics_weight_eval(const titop_metrics_spec *s, size_t nw, const double *w, double *wt) {
  TITOP_ENTER();
  size_t nwin, nsep;
  titop_status st = titop__metrics_check_spec(__func__, s, &nwin, &nsep);
  if (st) return st;
  if (!w) TITOP_FAIL(TITOP_E_NULL, "w is NULL");
  if (!wt) TITOP_FAIL(TITOP_E_NULL, "wt is NULL");
  if (nw == 0) TITOP_FAIL(TITOP_E_ARG, "nw = 0: empty frequency grid");
  if (s->weight == TITOP_METRICS_WEIGHT_PEET && s->index == TITOP_METRICS_RPE && s->rpe != TITOP_METRICS_RPE_POOLED)
    TITOP_FAIL(TITOP_E_ARG, "s->weight: PEET has no rational filter for %s (only RPE[pooled])", titop_metrics_label(s));
  st = titop__metrics_check_finite(__func__, "w", nw, w);
  if (st) return st;
  for (size_t k = 0; k < nw; k++) wt[k] = titop__metrics_weight(s, nwin, nsep, w[k]);
  return TITOP_OK;
}
