/* titop/metrics.h -- ESA pointing error indices (APE, MPE, RPE, PDE, PRE) in the time
 * and the frequency domain (docs/metrics.md; shared/reference/simulation.md section C).
 *
 * Module index (e_k = e(k T_s) a sampled error, N = round(dt/T_s) samples per window,
 * Ns = round(dts/T_s) samples between window starts, m_j = (1/N) sum_{k=j}^{j+N-1} e_k)
 *   titop_metrics_spec_defaults(&s)           one index definition: index, RPE convention, dt, dts, T_s, weights
 *   titop_metrics_label(&s)                   "RPE[end]", "MPE", ... the name of an index and its convention
 *   titop_metrics_window_mean(n, e, N, m)     m_j, j = 0..n-N (sliding, O(n), compensated)
 *   titop_metrics_series_len(&s, n, &len)     number of index values of an n-sample series
 *   titop_metrics_series(&s, n, na, e, out)   APE e_k | MPE m_j | RPE e_{j+c} - m_j or windowed RMS
 *                                             | PDE m_{j+Ns} - m_j; 2 axes: the norm |(., .)|   (C.2)
 *   titop_metrics_pre_series(&s, na, nb, ..)  PRE m^b_j - m^a_j (windows at the same offset in two periods)
 *   titop_metrics_quantile(n, x, p, &q)       q = x_(ceil(p n)) (order statistic, inverse empirical CDF)
 *   titop_metrics_eval(&s, interp, p, ..)     temporal / ensemble / mixed statistics of |index| over runs
 *   titop_metrics_gauss_factor(p, &k)         P(|X| <= k sigma) = p, X Gaussian        (1.96 at 95 %)
 *   titop_metrics_rayleigh_factor(p, &k)      k = sqrt(-2 ln(1 - p)), 2-axis circular  (2.45 at 95 %)
 *   titop_metrics_wilks_runs(p, c, &n)        n = ceil(ln(1 - c) / ln p) runs for the worst-of-n bound
 *   titop_metrics_weight_eval(&s, nw, w, W)   W(w) = |F(jw)|^2: exact (C.3), sampled-window or PEET rational
 *   titop_metrics_psd_var(&s, nf, w, S, ..)   var = (1/pi) int_0^inf W(w) S(w) dw, S on a grid (two-sided PSD)
 *   titop_metrics_ss_var(&s, G, ..)           the same with S(w) = g(w) (G(jw) Q G(jw)^H)_ii from a titop_ss
 *
 * Conventions. Frequencies w in rad/s. A PSD S(w) is two-sided and even, in unit^2 s/rad:
 * var = (1/2 pi) int_{-inf}^{inf} S(w) dw. A one-sided PSD per Hz G(f) (var = int_0^inf G df)
 * converts as S(w) = G(w / 2 pi) / 2. White noise of intensity q (E w(t) w(s) = q delta(t - s))
 * has S = q. Index values are signed for one axis and nonnegative norms for two axes
 * (2-axis LOS angle: the index of each axis, then |(i_y, i_z)|). Statistics are taken on |index|.
 *
 * The RPE conventions (C.2 item 3, named in every result through titop_metrics_label):
 *   TITOP_METRICS_RPE_POOLED  t anywhere in the window: the series is the windowed RMS
 *                             sqrt((1/N) sum_k (e_k - m_j)^2); the pooled RMS over all windows and
 *                             all t is sqrt(mean_j of the windowed variances) (PEEH windowed variance);
 *   TITOP_METRICS_RPE_END     r_j = e_{j+N-1} - m_j (t at window end, causal);
 *   TITOP_METRICS_RPE_CENTRE  r_j = e_{j+floor(N/2)} - m_j (t at the window centre).
 *
 * Every function returns a titop_status (STYLE C4): negative = failure, outputs untouched,
 * titop_errmsg() names the culprit. The functions are stateless and thread safe.
 */
#ifndef TITOP_METRICS_H
#define TITOP_METRICS_H

#include <stddef.h>
#include "titop/ss.h"
#include "titop/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- types --------------------------------------------------------------- */

/* Pointing error index (ECSS-E-ST-60-10C section 3.2; simulation.md C.1). */
typedef enum titop_metrics_index {
  TITOP_METRICS_APE = 0, /* absolute: e(t) */
  TITOP_METRICS_MPE = 1, /* mean: window mean over dt */
  TITOP_METRICS_RPE = 2, /* relative: e(t) - window mean, t in the window (see titop_metrics_rpe) */
  TITOP_METRICS_PDE = 3, /* drift: difference of two window means dts apart, same observation */
  TITOP_METRICS_PRE = 4  /* reproducibility: the same, windows in different observation periods */
} titop_metrics_index;

/* RPE window convention (simulation.md C.2 item 3). */
typedef enum titop_metrics_rpe {
  TITOP_METRICS_RPE_POOLED = 0, /* t anywhere in the window (windowed variance) */
  TITOP_METRICS_RPE_END = 1,    /* t at the window end */
  TITOP_METRICS_RPE_CENTRE = 2  /* t at the window centre */
} titop_metrics_rpe;

/* Frequency-domain weighting function (simulation.md C.3). */
typedef enum titop_metrics_weight {
  TITOP_METRICS_WEIGHT_EXACT = 0,   /* continuous windows of length dt: sinc^2(w dt / 2) family (C.3 table) */
  TITOP_METRICS_WEIGHT_SAMPLED = 1, /* windows of N = round(dt/ts) samples: Dirichlet kernel D_N(w ts);
                                       exact for the time-domain series of titop_metrics_series */
  TITOP_METRICS_WEIGHT_PEET = 2     /* PEET rational filters (IQClab fPEET; PDE: ours, C.3) */
} titop_metrics_weight;

/* Statistical interpretation of a requirement (ECSS-E-ST-60-10C; simulation.md C.1). */
typedef enum titop_metrics_interp {
  TITOP_METRICS_TEMPORAL = 0, /* per run, the p-quantile over time; the worst run */
  TITOP_METRICS_ENSEMBLE = 1, /* per time, the p-quantile over runs; the worst time */
  TITOP_METRICS_MIXED = 2     /* the p-quantile over all runs and times pooled */
} titop_metrics_interp;

/* One index definition, shared by the time and the frequency domain. Set every field
 * with titop_metrics_spec_defaults, then change what differs. */
typedef struct titop_metrics_spec {
  titop_metrics_index index;   /* default TITOP_METRICS_APE */
  titop_metrics_rpe rpe;       /* RPE convention; default TITOP_METRICS_RPE_POOLED; ignored otherwise */
  double dt;                   /* window length Delta t [s] (MPE, RPE, PDE, PRE); default 1 */
  double dts;                  /* start-to-start separation Delta t_s of the two windows [s] (PDE, PRE);
                                  a gap g between windows is dts = dt + g; default 1 */
  double ts;                   /* sample period T_s [s] of the series (time domain, SAMPLED weights);
                                  default 1 */
  titop_metrics_weight weight; /* frequency-domain weighting; default TITOP_METRICS_WEIGHT_EXACT */
} titop_metrics_spec;

/* Statistics of |index| over runs and time (titop_metrics_eval). */
typedef struct titop_metrics_result {
  const char *label;    /* titop_metrics_label of the spec (static storage), e.g. "RPE[end]" */
  titop_metrics_interp interp;
  size_t naxes;         /* 1 (signed values) or 2 (LOS norm) */
  size_t nrun;          /* runs (ensemble members) */
  size_t len;           /* index values per run */
  double p;             /* probability level P_C of the quantile */
  double mean;          /* mean of the index values (all runs and times) */
  double std;           /* standard deviation (1/(n) normalisation) of the values */
  double rms;           /* sqrt(mean of squares): for RPE_POOLED the pooled RMS over windows and t */
  double maxabs;        /* max |value| */
  double value;         /* the statistic of the interpretation: p-quantile of |value| (see interp) */
  size_t worst;         /* TEMPORAL: the worst run; ENSEMBLE: the worst time index; MIXED: 0 */
} titop_metrics_result;

/* Optional shaping of white noise: S_w(w) = shape(w, ctx) Q, shape(w) >= 0 (coloured noise). */
typedef double (*titop_metrics_shape_fn)(double w, void *ctx);

/* ---- configuration --------------------------------------------------------- */

/* titop_metrics_spec_defaults -- set every field of an index definition to its default.
 * Purpose:   index APE, RPE convention POOLED, dt = dts = ts = 1 s, EXACT weights.
 * Arguments: s [out] the definition.
 * Returns:   TITOP_OK; TITOP_E_NULL (s).
 * Method:    assignments. Cost: O(1). Ownership: caller's struct.
 * Verified:  tests/metrics/test_metrics_errors.c, tests/metrics/test_metrics_stats.c.
 */
TITOP_API titop_status titop_metrics_spec_defaults(titop_metrics_spec *s);

/* titop_metrics_label -- name of an index and its window convention.
 * Purpose:   the label printed with a result: "APE", "MPE", "RPE[pooled]", "RPE[end]",
 *            "RPE[centre]", "PDE", "PRE" (simulation.md C.2: the convention must be stated).
 * Arguments: s [in] the definition, or NULL.
 * Returns:   a static string; "?" for NULL or an invalid index (a query that cannot fail).
 * Method:    table lookup. Cost: O(1).
 * Ownership: static storage; thread safe.
 * Verified:  tests/metrics/test_metrics_stats.c.
 */
TITOP_API const char *titop_metrics_label(const titop_metrics_spec *s);

/* ---- time domain ------------------------------------------------------------ */

/* titop_metrics_window_mean -- sliding window means of a series.
 * Purpose:   m_j = (1/N) sum_{k=j}^{j+N-1} e_k, j = 0..n-N (simulation.md C.2 item 2).
 * Arguments: n [in] samples, >= 1; e [in] n finite values; nwin [in] N, 1 <= N <= n;
 *            m [out] n - N + 1 values, untouched on failure.
 * Returns:   TITOP_OK; TITOP_E_NULL (e, m); TITOP_E_ARG (n = 0: empty series, N = 0);
 *            TITOP_E_DIM (N > n: window longer than the series); TITOP_E_NONFINITE (e[k], named).
 * Method:    running sum updated by +e_{j+N} - e_j with Neumaier's compensated summation,
 *            re-anchored by a fresh compensated sum of the window every max(N, 256) steps, so
 *            the error of each m_j is that of one compensated N-term sum, independent of n:
 *            about 2 eps max|e| (A. Neumaier, ZAMM 54 (1974) 39-51).
 * Cost:      O(n) (at most 3n additions); no allocation.
 * Ownership: caller's arrays. Thread safe.
 * Verified:  tests/metrics/test_metrics_closed.c (sampled sine and drift, closed forms to 1e-13).
 */
TITOP_API titop_status titop_metrics_window_mean(size_t n, const double *e, size_t nwin, double *m);

/* titop_metrics_series_len -- number of index values of an n-sample series.
 * Purpose:   APE n; MPE and RPE n - N + 1; PDE n - N - Ns + 1; PRE min(na, nb) - N + 1
 *            (pass n = min(na, nb)), with N = round(dt/ts), Ns = round(dts/ts).
 * Arguments: s [in] definition; n [in] samples; len [out].
 * Returns:   TITOP_OK; TITOP_E_NULL (s, len); TITOP_E_ARG (invalid field of s, named; n = 0);
 *            TITOP_E_DIM (window, or two windows dts apart, longer than the series).
 * Method:    validation of s (titop_metrics_series's rules), then the count.
 * Cost:      O(1). Ownership: caller's struct and output. Thread safe.
 * Verified:  tests/metrics/test_metrics_errors.c, tests/metrics/test_metrics_closed.c.
 */
TITOP_API titop_status titop_metrics_series_len(const titop_metrics_spec *s, size_t n, size_t *len);

/* titop_metrics_series -- time series of a pointing error index, per axis or 2-axis LOS.
 * Purpose:   simulation.md C.2 items 1-4 on e_k = e(k T_s), N = round(dt/ts), Ns = round(dts/ts):
 *            APE e_k; MPE m_j; RPE_END e_{j+N-1} - m_j; RPE_CENTRE e_{j+floor(N/2)} - m_j;
 *            RPE_POOLED the windowed RMS sqrt((1/N) sum_{k=j}^{j+N-1} (e_k - m_j)^2);
 *            PDE m_{j+Ns} - m_j. Two axes: the norm of the two axis values (for RPE_POOLED
 *            sqrt(v_y + v_z)), the 2-axis LOS angle for small angles.
 * Arguments: s [in] definition (index must not be PRE: see titop_metrics_pre_series);
 *            n [in] samples per axis; naxes [in] 1 or 2; e [in] n x naxes column-major
 *            (axis a at e[a n]), finite, in rad; out [out] titop_metrics_series_len values,
 *            untouched on failure.
 * Returns:   TITOP_OK; TITOP_E_NULL (s, e, out); TITOP_E_ARG (invalid s field, naxes, n = 0,
 *            PRE); TITOP_E_DIM (window longer than the series); TITOP_E_NONFINITE (e, named).
 * Method:    streaming compensated window means (as titop_metrics_window_mean); the windowed
 *            variance by the sliding Welford update M2 += (x_in - x_out)(x_in - m_new + x_out - m_old),
 *            re-anchored by a corrected two-pass computation every max(N, 256) windows (no
 *            cancellation of sum e^2 - N m^2 when the mean is large, e.g. a drift).
 * Cost:      O(n naxes) time (about 10 ns per sample and axis), no allocation.
 * Ownership: caller's arrays. Thread safe.
 * Verified:  tests/metrics/test_metrics_closed.c (sine: every window against its closed form;
 *            linear drift: exact PDE and RPE), tests/metrics/test_metrics_tdfd.c.
 */
TITOP_API titop_status titop_metrics_series(const titop_metrics_spec *s, size_t n, size_t naxes, const double *e,
                                            double *out);

/* titop_metrics_pre_series -- reproducibility error between two observation periods.
 * Purpose:   d_j = m^b_j - m^a_j: the means of the windows that start at the same offset
 *            j T_s in period a and in period b (simulation.md C.2 item 5); 2 axes: |(d_y, d_z)|.
 * Arguments: s [in] definition (index ignored, dt and ts used); na, nb [in] samples of each
 *            period; naxes [in] 1 or 2; ea (na x naxes), eb (nb x naxes) [in] column-major;
 *            out [out] min(na, nb) - N + 1 values.
 * Returns:   as titop_metrics_series (the culprit is named "ea" or "eb").
 * Method:    two streaming compensated sliding means (as titop_metrics_window_mean).
 * Cost:      O((na + nb) naxes), no allocation. Ownership: caller's arrays. Thread safe.
 * Verified:  tests/metrics/test_metrics_closed.c (two drifting periods: exact offset),
 *            tests/metrics/test_metrics_errors.c.
 */
TITOP_API titop_status titop_metrics_pre_series(const titop_metrics_spec *s, size_t na, const double *ea, size_t nb,
                                                const double *eb, size_t naxes, double *out);

/* ---- statistics ---------------------------------------------------------------- */

/* titop_metrics_quantile -- p-quantile of a sample by order statistics.
 * Purpose:   q = x_(k), k = max(1, ceil(p n)), the k-th smallest value: the smallest sample value
 *            q with #{x_i <= q} >= p n (inverse of the empirical CDF, Hyndman-Fan type 1);
 *            conservative for a requirement "x <= bound with probability p".
 * Arguments: n [in] >= 1; x [in] n finite values; p [in] in (0, 1]; q [out].
 * Returns:   TITOP_OK; TITOP_E_NULL (x, q); TITOP_E_ARG (n = 0: empty input);
 *            TITOP_E_OUTOFRANGE (p not in (0, 1] or NaN: bad probability); TITOP_E_NONFINITE (x[i]);
 *            TITOP_E_NOMEM.
 * Method:    quickselect (median-of-3 pivots) on a copy, falling back to heapsort of the
 *            remaining range when the partitions do not shrink (introselect, Musser 1997).
 * Cost:      O(n) expected, O(n log n) worst; O(n) scratch. Thread safe.
 * Verified:  tests/metrics/test_metrics_stats.c (hand-computed order statistics).
 */
TITOP_API titop_status titop_metrics_quantile(size_t n, const double *x, double p, double *q);

/* titop_metrics_eval -- an index with its statistical interpretation over runs.
 * Purpose:   index series x_r(j) = titop_metrics_series of each run r (PRE: pairs run r with
 *            run 0, ensemble of nrun - 1 pairs), then with a_r(j) = |x_r(j)| and the p-quantile
 *            Q_p of titop_metrics_quantile (ECSS-E-ST-60-10C statistical interpretations):
 *            TEMPORAL value = max_r Q_p{a_r(j) : j}   (worst run of the fraction of time);
 *            ENSEMBLE value = max_j Q_p{a_r(j) : r}   (worst time of the fraction of runs);
 *            MIXED    value = Q_p{a_r(j) : r, j}       (random run at random time).
 *            Also mean, std, rms, max|.| of the values pooled over runs and time.
 * Arguments: s [in] definition; interp [in]; p [in] in (0, 1]; nrun [in] >= 1 (>= 2 for PRE);
 *            n [in] samples per run and axis; naxes [in] 1 or 2; e [in] n x naxes x nrun
 *            (axis a of run r at e[n (a + naxes r)]); res [out] untouched on failure.
 * Returns:   as titop_metrics_series; TITOP_E_ARG (interp, nrun); TITOP_E_OUTOFRANGE (p).
 * Method:    series per run; selection per run / per time / pooled (quickselect).
 * Cost:      O(n naxes nrun) time, O(n nrun) scratch.
 * Ownership: res->label is static. Thread safe.
 * Verified:  tests/metrics/test_metrics_stats.c (hand-made ensembles for the three
 *            interpretations), tests/metrics/test_metrics_closed.c (Rayleigh quantiles).
 */
TITOP_API titop_status titop_metrics_eval(const titop_metrics_spec *s, titop_metrics_interp interp, double p,
                                          size_t nrun, size_t n, size_t naxes, const double *e,
                                          titop_metrics_result *res);

/* titop_metrics_gauss_factor -- two-sided Gaussian factor n_P.
 * Purpose:   k with P(|X - mu| <= k sigma) = p for Gaussian X: k = sqrt(2) erfinv(p)
 *            (0.6827 -> 1, 0.9545 -> 2, 0.9973 -> 3; budget mu + k sigma <= e_max, C.1).
 * Arguments: p [in] in (0, 1); k [out].
 * Returns:   TITOP_OK; TITOP_E_NULL (k); TITOP_E_OUTOFRANGE (p not in (0, 1)).
 * Method:    Newton on erfc(k / sqrt 2) = 1 - p from a log-asymptotic start, safeguarded by
 *            bisection; converged to a few eps. Cost: O(1). Ownership: caller's output. Thread safe.
 * Verified:  tests/metrics/test_metrics_stats.c (erf(k/sqrt 2) = p to 1e-15; 1.959963984540054).
 */
TITOP_API titop_status titop_metrics_gauss_factor(double p, double *k);

/* titop_metrics_rayleigh_factor -- 2-axis (circular Gaussian) factor.
 * Purpose:   k with P(|(X, Y)| <= k sigma) = p for independent zero-mean X, Y of equal sigma
 *            (Rayleigh): k = sqrt(-2 ln(1 - p)); 2.4477 at 95 %, 3.4393 at 99.73 % (C.1).
 * Arguments: p [in] in [0, 1); k [out].
 * Returns:   TITOP_OK; TITOP_E_NULL (k); TITOP_E_OUTOFRANGE (p not in [0, 1)).
 * Method:    closed form with log1p. Cost: O(1). Ownership: caller's output. Thread safe.
 * Verified:  tests/metrics/test_metrics_closed.c (quantiles of 4e6 seeded Gaussian pairs).
 */
TITOP_API titop_status titop_metrics_rayleigh_factor(double p, double *k);

/* titop_metrics_wilks_runs -- runs needed for the worst-of-n quantile bound.
 * Purpose:   the smallest n with 1 - p^n >= c: the worst of n runs bounds the p-quantile with
 *            confidence c (Wilks, first order; simulation.md H.3: 59 / 299 / 1109 runs for
 *            p = 0.95 / 0.99 / 0.9973 at c = 0.95).
 * Arguments: p, c [in] in (0, 1); n [out].
 * Returns:   TITOP_OK; TITOP_E_NULL (n); TITOP_E_OUTOFRANGE (p, c; more than 1e15 runs).
 * Method:    n = ceil(ln(1 - c) / ln p) with the quantile's rounding guard.
 * Cost:      O(1). Ownership: caller's output. Thread safe.
 * Verified:  tests/metrics/test_metrics_stats.c.
 */
TITOP_API titop_status titop_metrics_wilks_runs(double p, double c, size_t *n);

/* ---- frequency domain ------------------------------------------------------------ */

/* titop_metrics_weight_eval -- squared gain W(w) = |F(jw)|^2 of an index.
 * Purpose:   with x = w dt / 2 (EXACT, simulation.md C.3 table):
 *              APE 1; MPE sinc^2 x; RPE_POOLED 1 - sinc^2 x; RPE_CENTRE (1 - sinc x)^2;
 *              RPE_END 1 - 2 sinc x cos x + sinc^2 x; PDE, PRE 4 sin^2(w dts / 2) sinc^2 x.
 *            SAMPLED: sinc x replaced by the Dirichlet kernel D(w) = sin(N w ts / 2) / (N sin(w ts / 2)),
 *            the phase x by w ts (N - 1) / 2 (END) or w ts ((N - 1)/2 - floor(N/2)) (CENTRE), dts by
 *            Ns ts: the exact weights of titop_metrics_series on samples of the process.
 *            PEET: |F(jw)|^2 of F_MPE = 2(dt s + 6)/(dt^2 s^2 + 6 dt s + 12),
 *            F_RPE = dt s (dt s + sqrt 12)/(dt^2 s^2 + 6 dt s + 12) (RPE_POOLED only),
 *            F_PDE = F_MPE 2 dts s / (dts s + 2) (ours, C.3); APE 1.
 * Arguments: s [in] definition; nw [in] >= 1; w [in] nw finite frequencies (rad/s);
 *            wt [out] nw weights.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (invalid s field, nw = 0, PEET with RPE_END or
 *            RPE_CENTRE: no rational filter); TITOP_E_NONFINITE (w[k]).
 * Method:    closed forms; 1 - sinc x by its Taylor series below |x| = 0.5 (no cancellation, no 0/0);
 *            the sampled kernel as sinc(N y) / sinc(y), y = (w ts mod 2 pi) / 2.
 * Cost:      O(nw). Ownership: caller's arrays. Thread safe.
 * Verified:  tests/metrics/test_metrics_freq.c (sampled weights against the DTFT sum of the window
 *            taps; exact weights against the C.3 table and its Taylor limits; PEET limits of C.3).
 */
TITOP_API titop_status titop_metrics_weight_eval(const titop_metrics_spec *s, size_t nw, const double *w, double *wt);

/* titop_metrics_psd_var -- variance of an index from a PSD sampled on a frequency grid.
 * Purpose:   var = (1/pi) int_{w_0}^{w_{nf-1}} W(w) S(w) dw (simulation.md C.3), S the
 *            two-sided even PSD interpolated linearly between the grid points and zero outside.
 * Arguments: s [in] definition; nf [in] >= 2; w [in] nf strictly increasing frequencies >= 0;
 *            S [in] nf values >= 0 (unit^2 s/rad); reltol [in] relative tolerance of the
 *            quadrature, <= 0 for 1e-10; var [out]; err [out] or NULL: the error estimate of
 *            the quadrature (the interpolation of S is taken as exact).
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (nf < 2, reltol NaN, s field);
 *            TITOP_E_NONFINITE (w, S); TITOP_E_OUTOFRANGE (w not increasing or negative, S < 0);
 *            TITOP_E_NOCONV (tolerance not met in 200 000 intervals; message gives the estimate);
 *            TITOP_E_NOMEM.
 * Method:    each grid segment is a breakpoint interval; the oscillation of W (zeros every 2 pi/dt)
 *            is resolved by globally adaptive Gauss-Kronrod 7-15 bisection on the largest error
 *            estimate (QUADPACK QAG, Piessens et al. 1983, error (200 |K - G|)^1.5 rule).
 * Cost:      O(nf + intervals) weight evaluations times 15; O(intervals) memory.
 * Ownership: caller's arrays. Thread safe.
 * Verified:  tests/metrics/test_metrics_closed.c (white noise: windowed variance against
 *            1 - sinc^2 integrated over its PSD), tests/metrics/test_metrics_freq.c.
 */
TITOP_API titop_status titop_metrics_psd_var(const titop_metrics_spec *s, size_t nf, const double *w,
                                             const double *S, double reltol, double *var, double *err);

/* titop_metrics_ss_var -- variance of an index of the outputs of an LTI system driven by noise.
 * Purpose:   var_i = (1/pi) int_0^inf W(w) g(w) (G(jw) Q G(jw)^H)_ii dw for each selected output
 *            i of G(s) = C (sI - A)^-1 B + D driven by noise of two-sided PSD g(w) Q
 *            (white: g = 1, E w(t) w(s)^T = Q delta(t - s)). For a 2-axis LOS index the mean
 *            square of the norm is var_y + var_z; with equal, independent axes its p-quantile is
 *            titop_metrics_rayleigh_factor(p) sqrt(var_y) (C.1).
 * Arguments: s [in] definition; g [in] the system (nx, nu, ny); nsel [in] >= 1; sel [in] nsel
 *            output indices < ny; q [in] nu x nu symmetric noise intensity (column-major), NULL
 *            for I; shape [in] coloured-noise factor g(w) >= 0 or NULL (white); ctx [in] passed to
 *            shape; reltol [in] relative tolerance, <= 0 for 1e-9; var [out] nsel variances;
 *            err [out] nsel error estimates, or NULL.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (s field, nsel = 0, white noise through a
 *            nonzero D row: infinite variance); TITOP_E_DIM (sel[i] >= ny); TITOP_E_NONFINITE (q,
 *            shape value); TITOP_E_OUTOFRANGE (q not symmetric or negative diagonal, shape < 0);
 *            TITOP_E_NOCONV (tolerance not met: e.g. unbounded variance of an integrator's APE;
 *            the message gives the estimate); TITOP_E_SINGULAR (G singular on the axis);
 *            TITOP_E_OVERFLOW; TITOP_E_NOMEM.
 * Method:    G(jw) by titop_freqresp (A transformed once). Breakpoints: 10 per decade from
 *            1e-4 times the smallest to 10 times the largest of the system's natural frequencies,
 *            2 pi / dt and 2 pi / dts (SAMPLED: rounded up to whole periods 2 pi / ts); the weight
 *            zeros 2 pi k / dt and 2 pi k / dts, k <= 256;
 *            around each lightly damped mode (titop_ss_damp, zeta < 0.5) the points
 *            wn (1 + c zeta), c = 0, +-1/4, +-1/2, +-1, ..., +-64, so a resonance of any
 *            damping is split into intervals no wider than its half-power band before the
 *            adaptive Gauss-Kronrod bisection (as titop_metrics_psd_var) starts. Tail: T =
 *            int_{wmax}^inf S dw (mapped w = wmax/t, adaptive) is added with the high-frequency mean
 *            of W; the upper limit grows until the tail bound is below the tolerance: max(W) T (EXACT,
 *            PEET; 4x per step) or, for the periodic SAMPLED weights with wmax a multiple of the
 *            period 2 pi/ts, the period-averaging remainder max(W) (pi/ts)^2 |S'(wmax)| / 6
 *            (2x per step); the bound is added to the error estimate (docs/metrics.md).
 * Cost:      O(nx^3) once; O(nx nu ny + nu^2) per frequency, typically 10^3 to 10^5 frequencies.
 * Ownership: caller's arrays; g is not retained. Thread safe (own titop_freqresp).
 * Verified:  tests/metrics/test_metrics_freq.c (second-order resonance, zeta down to 1e-4,
 *            against closed forms and the lag-domain integrals of the autocorrelation),
 *            tests/metrics/test_metrics_tdfd.c (long simulated runs: time vs frequency domain).
 */
TITOP_API titop_status titop_metrics_ss_var(const titop_metrics_spec *s, const titop_ss *g, size_t nsel,
                                            const size_t *sel, const double *q, titop_metrics_shape_fn shape,
                                            void *ctx, double reltol, double *var, double *err);

#ifdef __cplusplus
}
#endif
#endif /* TITOP_METRICS_H */
