/* test_metrics_tdfd.c -- time domain against frequency domain (issue 9, What-must-be-shown 2).
 *
 * A lightly damped second-order filter G(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2) (wn = 2 pi 0.5 rad/s,
 * zeta = 0.02) driven by continuous white noise of intensity q is sampled exactly: the state
 * x = [y; y'] obeys x_{k+1} = Phi x_k + w_k, w_k ~ N(0, Qd), Phi = e^{A ts},
 * Qd = int_0^ts e^{A t} B q B^T e^{A^T t} dt, both from one matrix exponential (C. F. Van Loan,
 * "Computing integrals involving the matrix exponential", IEEE TAC 23 (1978) 395-404; the exponential
 * by scaling and squaring of an order-18 Taylor series, in this file), each run started from the
 * stationary covariance P = diag(q wn / (4 zeta), q wn^3 / (4 zeta)), so the samples are exact samples
 * of the stationary continuous process (no discretisation error, no transient).
 *
 * NRUN independent runs (streams of the seeded Philox generator) of NS samples each. For every index
 * (APE, MPE, RPE in its three conventions, PDE) the mean square of the time-domain series of each run
 * (titop_metrics_series) is an unbiased estimate of the frequency-domain variance
 * (titop_metrics_ss_var with the SAMPLED weights, exact for sampled series). Error bound used: five
 * standard errors of the mean over the NRUN independent runs (run-to-run spread / sqrt(NRUN)); with
 * 30 runs, P(|t_29| > 5) = 2.4e-5 for a false failure. The EXACT (continuous-window) weights differ from
 * the sampled ones by a discretisation term (first order in ts for RPE[end] and RPE[centre]); they are
 * asserted within 5 standard errors plus that difference. Quantiles: the temporal 95 % quantile of
 * |APE| and |RPE[end]| (Gaussian indices) against 1.96 sigma_fd (titop_metrics_gauss_factor), and the
 * 2-axis LOS RPE[end] of two independent axes against the Rayleigh factor 2.4477 sigma_fd, each within
 * 5 standard errors of the per-run values.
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
#include "titop/ss.h"

#define NRUN 30
#define NS 400000
#define WN (2 * MT_PI * 0.5)
#define ZETA 0.02
#define Q 2.5e-13 /* rad^2 s: sigma_APE = sqrt(q wn / 4 zeta) = 2.2e-6 rad */
#define TS 0.02
#define DT 1.0
#define DTS 3.0

/* ---- matrix exponential (4 x 4, column-major) ----------------------------------------- */
static void mm4(const double *a, const double *b, double *c) {
  for (int j = 0; j < 4; j++)
    for (int i = 0; i < 4; i++) {
      double s = 0.0;
      for (int k = 0; k < 4; k++) s += a[i + 4 * k] * b[k + 4 * j];
      c[i + 4 * j] = s;
    }
}

static void expm4(const double *m, double *e) {
  double nrm = 0.0, a[16], t[16], term[16];
  for (int j = 0; j < 4; j++) {
    double s = 0.0;
    for (int i = 0; i < 4; i++) s += fabs(m[i + 4 * j]);
    nrm = fmax(nrm, s);
  }
  int sq = 0;
  while (nrm > 0.25) {
    nrm /= 2;
    sq++;
  }
  for (int i = 0; i < 16; i++) {
    a[i] = m[i] / ldexp(1.0, sq);
    e[i] = (i % 5 == 0) ? 1.0 : 0.0;
    term[i] = e[i];
  }
  for (int k = 1; k <= 18; k++) {
    mm4(term, a, t);
    for (int i = 0; i < 16; i++) {
      term[i] = t[i] / k;
      e[i] += term[i];
    }
  }
  for (int s = 0; s < sq; s++) {
    mm4(e, e, t);
    memcpy(e, t, sizeof t);
  }
}

typedef struct {
  double phi[4], l[3]; /* Phi (2 x 2), Cholesky factor of Qd: [l0 0; l1 l2] */
  double p0, p1;       /* stationary standard deviations of y and y' */
} disc;

static disc discretise(void) {
  const double A[4] = {0.0, -WN * WN, 1.0, -2 * ZETA * WN}; /* column-major 2 x 2 */
  const double Bv[2] = {0.0, WN * WN};
  double M[16] = {0}, E[16];
  /* Van Loan: M = [-A  B q B^T; 0  A^T] ts, e^M = [. F12; 0 F22]; Phi = F22^T, Qd = F22^T F12 */
  for (int j = 0; j < 2; j++)
    for (int i = 0; i < 2; i++) {
      M[i + 4 * j] = -A[i + 2 * j] * TS;
      M[(i + 2) + 4 * (j + 2)] = A[j + 2 * i] * TS;
      M[i + 4 * (j + 2)] = Bv[i] * Q * Bv[j] * TS;
    }
  expm4(M, E);
  disc d;
  double f22[4], f12[4], qd[4];
  for (int j = 0; j < 2; j++)
    for (int i = 0; i < 2; i++) {
      f22[i + 2 * j] = E[(i + 2) + 4 * (j + 2)];
      f12[i + 2 * j] = E[i + 4 * (j + 2)];
    }
  for (int j = 0; j < 2; j++)
    for (int i = 0; i < 2; i++) d.phi[i + 2 * j] = f22[j + 2 * i];
  for (int j = 0; j < 2; j++)
    for (int i = 0; i < 2; i++) qd[i + 2 * j] = d.phi[i] * f12[2 * j] + d.phi[i + 2] * f12[1 + 2 * j];
  double q00 = qd[0], q10 = 0.5 * (qd[1] + qd[2]), q11 = qd[3];
  d.l[0] = sqrt(q00);
  d.l[1] = q10 / d.l[0];
  d.l[2] = sqrt(q11 - d.l[1] * d.l[1]);
  d.p0 = sqrt(Q * WN / (4 * ZETA));
  d.p1 = sqrt(Q * WN * WN * WN / (4 * ZETA));
  return d;
}

static void simulate(const disc *d, uint64_t stream, size_t n, double *y) {
  titop_rng r;
  titop_rng_init(&r, 20261213, stream, 0);
  double x0 = d->p0 * titop_rng_normal(&r), x1 = d->p1 * titop_rng_normal(&r);
  for (size_t k = 0; k < n; k++) {
    y[k] = x0;
    double w0 = titop_rng_normal(&r), w1 = titop_rng_normal(&r);
    double n0 = d->phi[0] * x0 + d->phi[2] * x1 + d->l[0] * w0;
    double n1 = d->phi[1] * x0 + d->phi[3] * x1 + d->l[1] * w0 + d->l[2] * w1;
    x0 = n0;
    x1 = n1;
  }
}

static void mean_se(const double *x, size_t n, double *mean, double *se) {
  double m = 0.0, v = 0.0;
  for (size_t i = 0; i < n; i++) m += x[i] / (double)n;
  for (size_t i = 0; i < n; i++) v += (x[i] - m) * (x[i] - m);
  *mean = m;
  *se = sqrt(v / (double)(n - 1) / (double)n);
}

#define NIDX 6

static void test_time_vs_frequency(void **state) {
  (void)state;
  disc d = discretise();
  /* the discretisation reproduces the stationary covariance: Phi P Phi^T + Qd = P (y component) */
  {
    double p00 = d.p0 * d.p0, p11 = d.p1 * d.p1;
    double y00 = d.phi[0] * d.phi[0] * p00 + d.phi[2] * d.phi[2] * p11 + d.l[0] * d.l[0];
    assert_true(fabs(y00 / p00 - 1) <= 1e-10);
  }
  const titop_metrics_index idx[NIDX] = {TITOP_METRICS_APE, TITOP_METRICS_MPE, TITOP_METRICS_RPE,
                                         TITOP_METRICS_RPE, TITOP_METRICS_RPE, TITOP_METRICS_PDE};
  const titop_metrics_rpe rpe[NIDX] = {0, 0, TITOP_METRICS_RPE_POOLED, TITOP_METRICS_RPE_END,
                                       TITOP_METRICS_RPE_CENTRE, 0};
  double a[4] = {0.0, -WN * WN, 1.0, -2 * ZETA * WN}, b[2] = {0.0, WN * WN}, c[2] = {1.0, 0.0}, q = Q;
  titop_ss *g = NULL;
  OK(titop_ss_new(2, 1, 1, a, b, c, NULL, &g));
  double fd_s[NIDX], fd_e[NIDX];
  size_t sel = 0;
  for (int i = 0; i < NIDX; i++) {
    titop_metrics_spec s = mt_spec(idx[i], rpe[i], DT, DTS, TS);
    s.weight = TITOP_METRICS_WEIGHT_SAMPLED;
    OK(titop_metrics_ss_var(&s, g, 1, &sel, &q, NULL, NULL, 0, &fd_s[i], NULL));
    s.weight = TITOP_METRICS_WEIGHT_EXACT;
    OK(titop_metrics_ss_var(&s, g, 1, &sel, &q, NULL, NULL, 0, &fd_e[i], NULL));
  }
  double *y = malloc(2 * NS * sizeof *y), *out = malloc(NS * sizeof *out);
  double ms[NIDX][NRUN], qa[NRUN], qe[NRUN], qlos[NRUN];
  for (int r = 0; r < NRUN; r++) {
    simulate(&d, 2 * (uint64_t)r, NS, y);
    simulate(&d, 2 * (uint64_t)r + 1, NS, y + NS); /* an independent second axis */
    for (int i = 0; i < NIDX; i++) {
      titop_metrics_spec s = mt_spec(idx[i], rpe[i], DT, DTS, TS);
      size_t len;
      OK(titop_metrics_series_len(&s, NS, &len));
      OK(titop_metrics_series(&s, NS, 1, y, out));
      double acc = 0.0;
      for (size_t j = 0; j < len; j++) acc += out[j] * out[j];
      ms[i][r] = acc / (double)len;
    }
    titop_metrics_result res;
    titop_metrics_spec s = mt_spec(TITOP_METRICS_APE, 0, DT, DTS, TS);
    OK(titop_metrics_eval(&s, TITOP_METRICS_TEMPORAL, 0.95, 1, NS, 1, y, &res));
    qa[r] = res.value;
    s = mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_END, DT, DTS, TS);
    OK(titop_metrics_eval(&s, TITOP_METRICS_TEMPORAL, 0.95, 1, NS, 1, y, &res));
    qe[r] = res.value;
    OK(titop_metrics_eval(&s, TITOP_METRICS_TEMPORAL, 0.95, 1, NS, 2, y, &res));
    assert_string_equal(res.label, "RPE[end]");
    qlos[r] = res.value;
  }
  printf("%d runs of %d samples (%.0f s each, %.0f correlation times 1/(zeta wn))\n", NRUN, NS, NS * TS,
         NS * TS * ZETA * WN);
  for (int i = 0; i < NIDX; i++) {
    titop_metrics_spec s = mt_spec(idx[i], rpe[i], DT, DTS, TS);
    double m, se;
    mean_se(ms[i], NRUN, &m, &se);
    double dev = fabs(m - fd_s[i]), dexact = fabs(fd_e[i] - fd_s[i]);
    printf("%-12s time %.6e  freq sampled %.6e (dev %.2f se, se/var %.2e)  freq exact %.6e (rel diff %.2e)\n",
           titop_metrics_label(&s), m, fd_s[i], dev / se, se / fd_s[i], fd_e[i], dexact / fd_s[i]);
    assert_true(dev <= 5 * se);
    assert_true(fabs(m - fd_e[i]) <= 5 * se + dexact);
  }
  /* quantiles of Gaussian indices */
  double k95, kr;
  OK(titop_metrics_gauss_factor(0.95, &k95));
  OK(titop_metrics_rayleigh_factor(0.95, &kr));
  double m, se, ref;
  mean_se(qa, NRUN, &m, &se);
  ref = k95 * sqrt(fd_s[0]);
  printf("APE 95%% temporal quantile: time %.6e, 1.96 sigma_fd %.6e (dev %.2f se)\n", m, ref, fabs(m - ref) / se);
  assert_true(fabs(m - ref) <= 5 * se);
  mean_se(qe, NRUN, &m, &se);
  ref = k95 * sqrt(fd_s[3]);
  printf("RPE[end] 95%% temporal quantile: time %.6e, 1.96 sigma_fd %.6e (dev %.2f se)\n", m, ref, fabs(m - ref) / se);
  assert_true(fabs(m - ref) <= 5 * se);
  mean_se(qlos, NRUN, &m, &se);
  ref = kr * sqrt(fd_s[3]);
  printf("LOS RPE[end] 95%% temporal quantile: time %.6e, 2.4477 sigma_fd %.6e (dev %.2f se)\n", m, ref,
         fabs(m - ref) / se);
  assert_true(fabs(m - ref) <= 5 * se);
  free(y);
  free(out);
  titop_ss_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_time_vs_frequency),
  };
  return cmocka_run_group_tests_name("metrics.tdfd", tests, NULL, NULL);
}
