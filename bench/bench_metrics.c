/* bench_metrics.c -- cost of the pointing metrics (titop/metrics.h), side by side with baselines.
 *
 * Time domain: titop_metrics_series on 10^7 samples of seeded white noise for every index, one and
 * two axes, windows of N = 100 and N = 10 000 samples, against the direct O(n N) evaluation of the
 * same window means (each window summed afresh, the textbook loop); titop_metrics_eval (series plus
 * quickselect) for the temporal 95 % quantile. Reported in ms per million samples.
 * Frequency domain: titop_metrics_ss_var for a 40-mode flexible model (zeta = 5e-3, natural
 * frequencies 1 .. 240 rad/s) against a trapezoid on 10^6 log-spaced frequencies (titop_freqresp_eval per
 * point, the brute-force baseline), with the two results and the quadrature's error estimate.
 * Run: build/bench/bench_metrics [--quick]   (--quick: 10^6 samples) */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "titop/freq.h"
#include "titop/metrics.h"
#include "titop/rng.h"
#include "titop/ss.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* best of 3 */
static double time_series(const titop_metrics_spec *s, size_t n, size_t naxes, const double *e, double *out) {
  double best = 1e30;
  for (int r = 0; r < 3; r++) {
    double t0 = now();
    if (titop_metrics_series(s, n, naxes, e, out) != TITOP_OK) {
      fprintf(stderr, "series: %s\n", titop_errmsg());
      exit(1);
    }
    best = fmin(best, now() - t0);
  }
  return best;
}

int main(int argc, char **argv) {
  size_t n = (argc > 1 && strcmp(argv[1], "--quick") == 0) ? 1000000 : 10000000;
  double *e = malloc(2 * n * sizeof *e), *out = malloc(n * sizeof *out);
  titop_rng r;
  titop_rng_init(&r, 1, 0, 0);
  for (size_t i = 0; i < 2 * n; i++) e[i] = titop_rng_normal(&r);
  memset(out, 0, n * sizeof *out);
  printf("# titop pointing metrics benchmark: %zu samples; ms per million samples (best of 3)\n", n);
  printf("%-12s %7s %6s %12s %12s %10s\n", "index", "N", "axes", "titop", "direct", "ratio");
  const titop_metrics_index idx[6] = {TITOP_METRICS_APE, TITOP_METRICS_MPE, TITOP_METRICS_RPE, TITOP_METRICS_RPE,
                                      TITOP_METRICS_RPE, TITOP_METRICS_PDE};
  const titop_metrics_rpe rpe[6] = {0, 0, TITOP_METRICS_RPE_POOLED, TITOP_METRICS_RPE_END, TITOP_METRICS_RPE_CENTRE,
                                    0};
  const size_t Ns[2] = {100, 10000};
  for (int iw = 0; iw < 2; iw++) {
    for (int i = 0; i < 6; i++) {
      for (size_t ax = 1; ax <= 2; ax++) {
        titop_metrics_spec s;
        titop_metrics_spec_defaults(&s);
        s.index = idx[i];
        s.rpe = rpe[i];
        s.dt = (double)Ns[iw];
        s.dts = 2.0 * (double)Ns[iw];
        s.ts = 1.0;
        double t = time_series(&s, n, ax, e, out);
        double td = -1.0;
        if (idx[i] == TITOP_METRICS_MPE && ax == 1) {
          /* direct O(n N) window means on a prefix, scaled */
          size_t nd = Ns[iw] > 1000 ? n / 1000 : n / 10, N = Ns[iw];
          double t0 = now(), chk = 0.0;
          for (size_t j = 0; j + N <= nd + N - 1 && j + N <= n; j++) {
            double acc = 0.0;
            for (size_t k = 0; k < N; k++) acc += e[j + k];
            chk += acc / (double)N;
          }
          td = (now() - t0) * (double)n / (double)nd;
          if (chk == 12345.678) printf("#");
        }
        printf("%-12s %7zu %6zu %12.2f", titop_metrics_label(&s), Ns[iw], ax, t / (double)n * 1e9);
        if (td > 0)
          printf(" %12.2f %10.1f\n", td / (double)n * 1e9, td / t);
        else
          printf(" %12s %10s\n", "-", "-");
      }
    }
  }
  {
    titop_metrics_spec s;
    titop_metrics_spec_defaults(&s);
    s.index = TITOP_METRICS_RPE;
    s.rpe = TITOP_METRICS_RPE_END;
    s.dt = 100;
    titop_metrics_result res;
    double t0 = now();
    if (titop_metrics_eval(&s, TITOP_METRICS_TEMPORAL, 0.95, 1, n, 2, e, &res) != TITOP_OK) return 1;
    printf("eval RPE[end] 2 axes, temporal 95 %% quantile (series + quickselect): %.2f ms per million samples\n",
           (now() - t0) / (double)n * 1e9);
  }
  /* frequency domain */
  {
    const int nm = 40, nx = 2 * nm;
    double *A = calloc((size_t)(nx * nx), sizeof *A), *B = calloc((size_t)nx, sizeof *B), *C = calloc((size_t)nx, sizeof *C);
    for (int k = 0; k < nm; k++) {
      double wn = pow(1.15, k), z = 5e-3;
      A[2 * k + (2 * k + 1) * nx] = 1.0;
      A[2 * k + 1 + (2 * k) * nx] = -wn * wn;
      A[2 * k + 1 + (2 * k + 1) * nx] = -2 * z * wn;
      B[2 * k + 1] = 1.0;
      C[2 * k] = 1.0 / (1 + k);
    }
    titop_ss *g = NULL;
    titop_ss_new((size_t)nx, 1, 1, A, B, C, NULL, &g);
    titop_metrics_spec s;
    titop_metrics_spec_defaults(&s);
    s.index = TITOP_METRICS_RPE;
    s.rpe = TITOP_METRICS_RPE_END;
    s.dt = 2.0;
    s.ts = 0.01;
    size_t sel = 0;
    double v, err, t0 = now();
    if (titop_metrics_ss_var(&s, g, 1, &sel, NULL, NULL, NULL, 0, &v, &err) != TITOP_OK) {
      fprintf(stderr, "%s\n", titop_errmsg());
      return 1;
    }
    double tq = now() - t0;
    /* brute force: trapezoid on 10^6 log-spaced frequencies in [1e-4, 1e4] rad/s (relative spacing
     * 1.8e-5: about 280 points per half-power band of the 1 rad/s mode) */
    titop_freqresp *fr = NULL;
    titop_freqresp_new(g, &fr);
    const size_t nf = 1000000;
    double acc = 0.0, wprev = 0.0, fprev = 0.0;
    t0 = now();
    for (size_t k = 0; k < nf; k++) {
      double w = 1e-4 * pow(10.0, 8.0 * (double)k / (double)(nf - 1)), re, im, wt;
      titop_freqresp_eval(fr, w, &re, &im);
      titop_metrics_weight_eval(&s, 1, &w, &wt);
      double f = wt * (re * re + im * im);
      if (k > 0) acc += 0.5 * (f + fprev) * (w - wprev);
      wprev = w;
      fprev = f;
    }
    double vt = acc / 3.141592653589793;
    double tt = now() - t0;
    printf("ss_var 40 modes RPE[end]: adaptive %.3f ms (var %.12g, estimate %.1e); log trapezoid 1e6 points %.1f ms"
           " (var %.12g, rel diff %.1e); ratio %.0f\n",
           tq * 1e3, v, err / v, tt * 1e3, vt, fabs(vt - v) / v, tt / tq);
    titop_freqresp_free(fr);
    titop_ss_free(g);
    free(A);
    free(B);
    free(C);
  }
  free(e);
  free(out);
  return 0;
}
