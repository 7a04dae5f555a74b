/* test_metrics_closed.c -- pointing indices against closed forms (issue 9, What-must-be-shown 1).
 *
 * Oracles (none computed by titop):
 *  - sine e_k = c + A sin(theta_k), theta_k = w0 k ts + phi: every window has a closed form,
 *      m_j - c = A D sin(theta_c), D = sin(N w0 ts / 2) / (N sin(w0 ts / 2)), theta_c the window centre,
 *      v_j = A^2/2 (1 - D2 cos 2 theta_c) - A^2 D^2 sin^2 theta_c, D2 = sin(N w0 ts) / (N sin(w0 ts)),
 *    and over whole periods the RMS values are A |1 - D e^{-j phi}| / sqrt 2; these tend to the
 *    continuous ECSS values (simulation.md C.3 with x = w0 dt / 2): MPE A sinc x, RPE[end]
 *    A sqrt(1 - 2 sinc x cos x + sinc^2 x), RPE[centre] A |1 - sinc x|, RPE[pooled]
 *    A sqrt((1 - sinc^2 x)/2) (RMS), as ts -> 0, with relative difference O((w0 ts)^2);
 *  - linear drift e_k = c + b k ts: PDE = b dts exactly, RPE[end] = b ts (N - 1)/2,
 *    RPE[pooled] = b ts sqrt((N^2 - 1)/12), PRE between two periods offset by delta = delta;
 *  - white noise of variance s^2: the windowed variance (RPE[pooled] mean square) equals
 *    s^2 (1 - 1/N) exactly in expectation (sampled weights: Parseval); with the continuous
 *    1 - sinc^2 weighting integrated over the flat PSD s^2 ts on [0, pi/ts] it is
 *    s^2 (1 - 1/N + O(1/N^2)); the time-domain value is compared within 5 batch-means standard errors;
 *  - 2-axis Gaussian errors: the p-quantile of |(x, y)| is sigma sqrt(-2 ln(1 - p)) (Rayleigh):
 *    2.4477 sigma at 95 %, 3.4393 sigma at 99.73 % (the 2.45 and 3.44 of simulation.md C.1),
 *    compared within 5 asymptotic standard deviations sqrt(p (1 - p) / n) / f(q) of an order statistic.
 * Tolerances (docs/metrics.md, validation table):
 *  - per-window closed forms: 2e-12 A: the data and the oracle both evaluate sin at arguments up to
 *    about 700 rad (argument rounding 700 eps = 1.6e-13) and the compensated window sums add 2 eps |c|;
 *  - drift: 1e-10 relative to b dts: each mean carries 2 eps |e| = 4e-18 against b dts = 2e-6;
 *  - RMS over whole periods against the discrete closed forms: 1e-9 relative (sums of 73 000 terms);
 *  - discrete vs continuous (ECSS) values: 1e-4 relative, the leading term being (w0 ts)^2 / 24 = 3.1e-6 in D
 *    amplified by sinc^2 / (1 - sinc^2) = 16 in the pooled RPE (measured 4.8e-5), 2e-5 for the maxima;
 *    RPE[end] and RPE[centre] take the sample half a sample from the continuous window's end or centre,
 *    a first-order term bounded by A (2 sin(w0 ts/4) + |D - sinc x|) / sqrt 2 (measured 1e-2 relative):
 *    the SAMPLED weights of titop_metrics_weight_eval describe the discrete series exactly.
 */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "mt_util.h"

static double sincx(double x) { return x == 0.0 ? 1.0 : sin(x) / x; }

/* ---- sine ------------------------------------------------------------------------- */

#define SINE_A 1e-5
#define SINE_C 3e-3     /* offset 300 A: compensated sums keep it out of the window values */
#define SINE_P 7.3      /* period [s] */
#define SINE_TS 0.01    /* 730 samples per period */
#define SINE_N 100      /* dt = 1 s */
#define SINE_J (730 * 100) /* windows: 100 whole periods */

static void sine_data(double **e, size_t *n, double *w0, double *phi) {
  *n = SINE_J + SINE_N - 1;
  *w0 = 2.0 * MT_PI / SINE_P;
  *phi = 0.3;
  *e = malloc(*n * sizeof **e);
  for (size_t k = 0; k < *n; k++) (*e)[k] = SINE_C + SINE_A * sin(*w0 * SINE_TS * (double)k + *phi);
}

static void test_sine_windows(void **state) {
  (void)state;
  double *e, w0, phi;
  size_t n;
  sine_data(&e, &n, &w0, &phi);
  const double A = SINE_A, ts = SINE_TS, N = SINE_N;
  double u = w0 * ts, D = sin(N * u / 2) / (N * sin(u / 2)), D2 = sin(N * u) / (N * sin(u));
  double *out = malloc(n * sizeof *out);
  size_t len;
  const titop_metrics_rpe conv[3] = {TITOP_METRICS_RPE_POOLED, TITOP_METRICS_RPE_END, TITOP_METRICS_RPE_CENTRE};
  /* MPE */
  titop_metrics_spec s = mt_spec(TITOP_METRICS_MPE, 0, N * ts, 1.0, ts);
  OK(titop_metrics_series_len(&s, n, &len));
  assert_int_equal(len, SINE_J);
  OK(titop_metrics_series(&s, n, 1, e, out));
  double emax = 0.0;
  for (size_t j = 0; j < len; j++) {
    double tc = w0 * ts * ((double)j + (N - 1) / 2) + phi;
    emax = fmax(emax, fabs(out[j] - (SINE_C + A * D * sin(tc))));
  }
  printf("sine MPE: max |m_j - closed form| = %.3g A\n", emax / A);
  assert_true(emax <= 2e-12 * A);
  /* RPE, the three conventions */
  for (int c = 0; c < 3; c++) {
    s = mt_spec(TITOP_METRICS_RPE, conv[c], N * ts, 1.0, ts);
    OK(titop_metrics_series(&s, n, 1, e, out));
    emax = 0.0;
    for (size_t j = 0; j < len; j++) {
      double tc = w0 * ts * ((double)j + (N - 1) / 2) + phi, ref;
      if (conv[c] == TITOP_METRICS_RPE_POOLED) {
        double v = A * A / 2 * (1 - D2 * cos(2 * tc)) - A * A * D * D * sin(tc) * sin(tc);
        ref = sqrt(v);
      } else {
        size_t off = conv[c] == TITOP_METRICS_RPE_END ? SINE_N - 1 : SINE_N / 2;
        ref = A * sin(w0 * ts * (double)(j + off) + phi) - A * D * sin(tc);
      }
      emax = fmax(emax, fabs(out[j] - ref));
    }
    printf("sine %s: max |r_j - closed form| = %.3g A\n", titop_metrics_label(&s), emax / A);
    assert_true(emax <= 2e-12 * A);
  }
  free(out);
  free(e);
}

/* RMS and maxima over whole periods against the continuous (ECSS) analytic values. */
static void test_sine_analytic(void **state) {
  (void)state;
  double *e, w0, phi;
  size_t n;
  sine_data(&e, &n, &w0, &phi);
  /* remove the offset: APE-type RMS values are about the sine */
  for (size_t k = 0; k < n; k++) e[k] -= SINE_C;
  const double A = SINE_A, ts = SINE_TS, N = SINE_N, dt = N * ts, x = w0 * dt / 2, sx = sincx(x);
  struct {
    titop_metrics_rpe conv;
    titop_metrics_index idx;
    double amp; /* continuous amplitude: RMS = amp / sqrt 2 (pooled: the RMS itself) */
  } cases[4] = {
      {0, TITOP_METRICS_MPE, A * fabs(sx)},
      {TITOP_METRICS_RPE_POOLED, TITOP_METRICS_RPE, A * sqrt(1 - sx * sx)},
      {TITOP_METRICS_RPE_END, TITOP_METRICS_RPE, A * sqrt(1 - 2 * sx * cos(x) + sx * sx)},
      {TITOP_METRICS_RPE_CENTRE, TITOP_METRICS_RPE, A * fabs(1 - sx)},
  };
  for (int c = 0; c < 4; c++) {
    titop_metrics_spec s = mt_spec(cases[c].idx, cases[c].conv, dt, 1.0, ts);
    titop_metrics_result r;
    OK(titop_metrics_eval(&s, TITOP_METRICS_TEMPORAL, 1.0, 1, n, 1, e, &r));
    double rms_ref = cases[c].amp / sqrt(2.0);
    double rel = fabs(r.rms - rms_ref) / rms_ref;
    /* the discrete closed form over whole periods */
    double u = w0 * ts, D = sin(N * u / 2) / (N * sin(u / 2)), ph, amp_d;
    if (cases[c].idx == TITOP_METRICS_MPE)
      amp_d = A * fabs(D);
    else if (cases[c].conv == TITOP_METRICS_RPE_POOLED)
      amp_d = A * sqrt(1 - D * D);
    else {
      ph = cases[c].conv == TITOP_METRICS_RPE_END ? u * (N - 1) / 2 : u * ((double)(SINE_N / 2) - (N - 1) / 2);
      amp_d = A * hypot(1 - D * cos(ph), D * sin(ph));
    }
    double reld = fabs(r.rms - amp_d / sqrt(2.0)) / (amp_d / sqrt(2.0));
    printf("sine %-12s rms %.12g A, discrete closed form rel %.2e, continuous analytic %.12g A, rel %.2e\n", r.label,
           r.rms / A, reld, rms_ref / A, rel);
    assert_true(reld <= 1e-9);
    /* continuous: (w0 ts)^2 / 24 = 3.1e-6 relative in D, amplified by sinc^2 / (1 - sinc^2) = 16 in the
     * pooled RPE. END and CENTRE: the end (centre) sample lies half a sample before the end (after the
     * centre) of the continuous window of length N ts that the N samples represent, a first-order
     * effect: rms(r_discrete - r_continuous) <= A (2 sin(w0 ts / 4) + |D - sinc x|) / sqrt 2. */
    double tol = 1e-4;
    if (cases[c].idx == TITOP_METRICS_RPE && cases[c].conv != TITOP_METRICS_RPE_POOLED)
      tol = A * (2 * sin(u / 4) + fabs(D - sx)) / sqrt(2.0) / rms_ref;
    assert_true(rel <= tol);
    if (cases[c].conv != TITOP_METRICS_RPE_POOLED || cases[c].idx == TITOP_METRICS_MPE) { /* pooled: RMS only */
      /* the maximum over sliding windows approaches the amplitude (a window every 1/730 period:
       * deficit <= (w0 ts)^2 / 8 = 9e-6) */
      double relm = fabs(r.maxabs - cases[c].amp) / cases[c].amp, bm = tol == 1e-4 ? 2e-5 : sqrt(2.0) * tol + 1e-5;
      printf("sine %-12s max %.12g A, amplitude %.12g A, rel %.2e (bound %.2e)\n", r.label, r.maxabs / A,
             cases[c].amp / A, relm, bm);
      assert_true(relm <= bm);
      /* the temporal quantile at p = 1 is the maximum */
      assert_true(r.value == r.maxabs);
    }
  }
  free(e);
}

/* ---- drift ------------------------------------------------------------------------ */

static void test_drift(void **state) {
  (void)state;
  const size_t n = 1000000, N = 50, Ns = 200;
  const double ts = 0.1, c = 1e-2, b = 1e-7, dts = (double)Ns * ts, delta = 3e-7;
  double *e = malloc(n * sizeof *e), *e2 = malloc(n * sizeof *e2), *out = malloc(n * sizeof *out);
  for (size_t k = 0; k < n; k++) {
    e[k] = c + b * ts * (double)k;
    e2[k] = e[k] + delta;
  }
  titop_metrics_spec s = mt_spec(TITOP_METRICS_PDE, 0, (double)N * ts, dts, ts);
  size_t len;
  OK(titop_metrics_series_len(&s, n, &len));
  assert_int_equal(len, n - N - Ns + 1);
  OK(titop_metrics_series(&s, n, 1, e, out));
  double ref = b * dts, emax = 0.0;
  for (size_t j = 0; j < len; j++) emax = fmax(emax, fabs(out[j] - ref));
  /* what a plain running sum would give, for the record (not asserted) */
  double naive = 0.0, sum = 0.0, nmax = 0.0;
  for (size_t i = 0; i < N; i++) sum += e[i];
  for (size_t j = 0; j + N < n; j++) {
    double m = sum / (double)N, mref = c + b * ts * ((double)j + (double)(N - 1) / 2);
    nmax = fmax(nmax, fabs(m - mref));
    sum += e[j + N] - e[j];
  }
  (void)naive;
  printf("drift PDE: max |d_j - b dts| = %.3g (relative %.3g); plain running sum mean error %.3g (relative to b dts %.3g)\n",
         emax, emax / ref, nmax, nmax / ref);
  assert_true(emax <= 1e-10 * ref);
  /* RPE on a drift: end b ts (N-1)/2, pooled b ts sqrt((N^2-1)/12) */
  s = mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_END, (double)N * ts, dts, ts);
  OK(titop_metrics_series(&s, n, 1, e, out));
  double rend = b * ts * (double)(N - 1) / 2;
  emax = 0.0;
  for (size_t j = 0; j < n - N + 1; j++) emax = fmax(emax, fabs(out[j] - rend));
  printf("drift RPE[end]: max rel error %.3g\n", emax / rend);
  assert_true(emax <= 1e-9 * rend);
  s.rpe = TITOP_METRICS_RPE_POOLED;
  OK(titop_metrics_series(&s, n, 1, e, out));
  double rp = b * ts * sqrt(((double)N * N - 1) / 12);
  emax = 0.0;
  for (size_t j = 0; j < n - N + 1; j++) emax = fmax(emax, fabs(out[j] - rp));
  printf("drift RPE[pooled]: max rel error %.3g (mean %.3g of the windowed std %.3g)\n", emax / rp, c, rp);
  /* v = sum d^2 / N of deviations computed from e - m, each carrying eps |c|: relative eps c / rp */
  assert_true(emax <= 1e-7 * rp);
  /* PRE between two periods offset by delta */
  s = mt_spec(TITOP_METRICS_PRE, 0, (double)N * ts, dts, ts);
  OK(titop_metrics_pre_series(&s, n, e, n, e2, 1, out));
  emax = 0.0;
  for (size_t j = 0; j < n - N + 1; j++) emax = fmax(emax, fabs(out[j] - delta));
  printf("drift PRE: max |d - delta| / delta = %.3g\n", emax / delta);
  assert_true(emax <= 1e-9 * delta);
  free(e);
  free(e2);
  free(out);
}

/* ---- white noise ------------------------------------------------------------------- */

static void test_white_windowed_variance(void **state) {
  (void)state;
  const size_t n = 2000000, N = 100;
  const double ts = 0.01, sig = 2e-6, dt = (double)N * ts;
  double *e = malloc(n * sizeof *e), *v = malloc(n * sizeof *v);
  mt_white(2026, 9, n, sig, e);
  titop_metrics_spec s = mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_POOLED, dt, 1.0, ts);
  OK(titop_metrics_series(&s, n, 1, e, v));
  size_t len = n - N + 1;
  for (size_t j = 0; j < len; j++) v[j] *= v[j]; /* windowed variances */
  double mean = 0.0;
  for (size_t j = 0; j < len; j++) mean += v[j];
  mean /= (double)len;
  double se = mt_batch_se(len, v, 100);
  /* frequency domain: the flat two-sided PSD sig^2 ts on [0, pi/ts] */
  double w[2] = {0.0, MT_PI / ts}, S[2] = {sig * sig * ts, sig * sig * ts}, fd_exact, fd_samp, err;
  OK(titop_metrics_psd_var(&s, 2, w, S, 0, &fd_exact, &err));
  titop_metrics_spec ss = s;
  ss.weight = TITOP_METRICS_WEIGHT_SAMPLED;
  OK(titop_metrics_psd_var(&ss, 2, w, S, 0, &fd_samp, NULL));
  double oracle = sig * sig * (1.0 - 1.0 / (double)N);
  printf("white RPE[pooled] mean square: time %.10g, 1-sinc^2 over PSD %.10g (err est %.2g), sampled weight %.12g,"
         " s^2(1-1/N) %.12g; 5 se = %.3g (relative %.2e)\n",
         mean / (sig * sig), fd_exact / (sig * sig), err / (sig * sig), fd_samp / (sig * sig), oracle / (sig * sig),
         5 * se / (sig * sig), 5 * se / oracle);
  /* Parseval: the sampled weight integrates exactly to 1 - 1/N */
  assert_true(fabs(fd_samp - oracle) <= 1e-9 * oracle);
  /* continuous weight: 1 - 1/N + 2/(N^2 pi^2) + O(1/N^3) */
  assert_true(fabs(fd_exact - oracle) <= 3.0 / ((double)N * N * MT_PI * MT_PI) * sig * sig);
  /* time domain within its sampling error (5 standard errors) plus the O(1/N^2) model difference */
  assert_true(fabs(mean - fd_exact) <= 5 * se + fabs(fd_exact - oracle));
  assert_true(fabs(mean - oracle) <= 5 * se);
  /* MPE of white noise: s^2 / N */
  s = mt_spec(TITOP_METRICS_MPE, 0, dt, 1.0, ts);
  titop_metrics_result r;
  OK(titop_metrics_eval(&s, TITOP_METRICS_MIXED, 0.5, 1, n, 1, e, &r));
  OK(titop_metrics_psd_var(&s, 2, w, S, 0, &fd_exact, NULL));
  double ref = sig * sig / (double)N;
  OK(titop_metrics_series(&s, n, 1, e, v));
  for (size_t j = 0; j < len; j++) v[j] *= v[j];
  se = mt_batch_se(len, v, 100);
  printf("white MPE mean square: time %.8g, sinc^2 over PSD %.8g, s^2/N %.8g, 5 se %.3g\n", r.rms * r.rms / ref,
         fd_exact / ref, 1.0, 5 * se / ref);
  assert_true(fabs(r.rms * r.rms - ref) <= 5 * se);
  assert_true(fabs(fd_exact - ref) <= 0.01 * ref); /* continuous weight: 1/N (1 - 2/(N pi^2)): 0.2 % */
  free(e);
  free(v);
}

/* ---- Rayleigh ------------------------------------------------------------------------ */

static void test_rayleigh(void **state) {
  (void)state;
  const size_t n = 4000000;
  const double sig = 1e-6;
  double *e = malloc(2 * n * sizeof *e);
  mt_white(7, 1, n, sig, e);
  mt_white(7, 2, n, sig, e + n);
  titop_metrics_spec s = mt_spec(TITOP_METRICS_APE, 0, 1.0, 1.0, 1.0);
  const double ps[2] = {0.95, 0.9973}, quoted[2] = {2.45, 3.44};
  for (int i = 0; i < 2; i++) {
    double k, p = ps[i];
    OK(titop_metrics_rayleigh_factor(p, &k));
    assert_true(fabs(k - sqrt(-2.0 * log(1.0 - p))) <= 4 * DBL_EPSILON * k);
    assert_true(fabs(k - quoted[i]) <= 0.005); /* the 2.45 / 3.44 of C.1 are k rounded */
    titop_metrics_result r;
    OK(titop_metrics_eval(&s, TITOP_METRICS_MIXED, p, 1, n, 2, e, &r));
    double f = k * (1 - p) / sig; /* Rayleigh density at the quantile */
    double sd = sqrt(p * (1 - p) / (double)n) / f;
    printf("Rayleigh p = %.4f: quantile %.5f sigma, factor %.5f (quoted %.2f), 5 sd = %.4f sigma\n", p, r.value / sig,
           k, quoted[i], 5 * sd / sig);
    assert_true(fabs(r.value - k * sig) <= 5 * sd);
    assert_string_equal(r.label, "APE");
    assert_int_equal(r.naxes, 2);
  }
  /* the 2-axis mean square is 2 sigma^2 */
  titop_metrics_result r;
  OK(titop_metrics_eval(&s, TITOP_METRICS_MIXED, 0.5, 1, n, 2, e, &r));
  assert_true(fabs(r.rms * r.rms / (2 * sig * sig) - 1) <= 5 * sqrt(1.0 / (double)n)); /* var of |x|^2/2s^2 is 1 */
  free(e);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sine_windows),
      cmocka_unit_test(test_sine_analytic),
      cmocka_unit_test(test_drift),
      cmocka_unit_test(test_white_windowed_variance),
      cmocka_unit_test(test_rayleigh),
  };
  return cmocka_run_group_tests_name("metrics.closed", tests, NULL, NULL);
}
