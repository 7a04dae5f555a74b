/* test_metrics_freq.c -- frequency-domain weights and variances (titop_metrics_weight_eval,
 * titop_metrics_psd_var, titop_metrics_ss_var).
 *
 * Oracles:
 *  - sampled weights: |sum_k c_k e^{-j w k ts}|^2 of the window taps c_k, summed directly in the test;
 *    exact weights: the C.3 table evaluated naively where that is accurate (x >= 0.1) and its Taylor
 *    limits (x^2/3 for RPE[pooled]) where it is not;
 *  - PEET limits stated in simulation.md C.3: F_RPE ~ 1 - sinc^2 at low frequency, F_MPE ~ the sinc
 *    envelope 2/(w dt) at high frequency, white-noise MPE variance 4/3 of the exact one;
 *  - second-order resonance G = wn^2 / (s^2 + 2 zeta wn s + wn^2) under white noise q:
 *    APE variance q wn / (4 zeta) (closed form), zeta from 0.3 down to 1e-7;
 *    MPE, RPE (three conventions) and PDE by the lag-domain (Wiener-Khinchin) integrals of the
 *    autocovariance R(tau) = s2 e^{-zeta wn tau} (cos wd tau + zeta / sqrt(1 - zeta^2) sin wd tau):
 *      var_MPE = (2/dt^2) int_0^dt (dt - tau) R, cov(e_end, m) = (1/dt) int_0^dt R,
 *      cov(e_centre, m) = (2/dt) int_0^{dt/2} R, cov(m1, m2) = (1/dt) int_{-dt}^{dt} (1 - |tau|/dt) R(dts + tau),
 *    by composite Simpson (2 10^5 panels, error < 1e-13 relative), and their sampled counterparts
 *    (finite sums of R(k ts)) for the SAMPLED weights;
 *  - PEET weights: the H2 norm (titop_norm_h2, a Lyapunov solve) of the rational filter in series with
 *    the plant, var = q ||F G||_2^2;
 *  - first-order lag 1/(s + 1) (PSD decaying like w^-2 only) with the sampled weights: finite sums of
 *    R(k ts) = (q/2) e^{-|k| ts};
 *  - Brownian motion (G = 1/s): windowed variance q dt / 6, RPE[end] q dt / 3, RPE[centre] q dt / 12,
 *    PDE q (dts - dt/3) (dts >= dt); its APE and MPE diverge (TITOP_E_NOCONV).
 * Tolerances: quadrature reltol 1e-9 (default); asserted 1e-7 relative (the error estimate is also
 * asserted to bound the true error); PSD grid: 1e-4 (linear interpolation of S on 20 000 points,
 * error ~ (dw / (zeta wn))^2 / 8 ~ 3e-5 near the resonance).
 */
#include <complex.h>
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
#include "titop/norms.h"
#include "titop/ss.h"

/* ---- weights ---------------------------------------------------------------------- */

/* |F|^2 from the taps of the discrete index relative to sample 0 of window 0 */
static double taps_weight(titop_metrics_index idx, titop_metrics_rpe rpe, size_t N, size_t Ns, double u) {
  double complex F = 0.0;
  if (idx == TITOP_METRICS_MPE) {
    for (size_t k = 0; k < N; k++) F += cexp(-I * u * (double)k) / (double)N;
    return creal(F * conj(F));
  }
  if (idx == TITOP_METRICS_PDE) {
    for (size_t k = 0; k < N; k++) F += (cexp(-I * u * (double)(k + Ns)) - cexp(-I * u * (double)k)) / (double)N;
    return creal(F * conj(F));
  }
  if (rpe == TITOP_METRICS_RPE_POOLED) { /* mean over t in the window of |e^{-j u t} - mean|^2 */
    double acc = 0.0;
    double complex m = 0.0;
    for (size_t k = 0; k < N; k++) m += cexp(-I * u * (double)k) / (double)N;
    for (size_t t = 0; t < N; t++) {
      double complex d = cexp(-I * u * (double)t) - m;
      acc += creal(d * conj(d)) / (double)N;
    }
    return acc;
  }
  size_t off = rpe == TITOP_METRICS_RPE_END ? N - 1 : N / 2;
  F = cexp(-I * u * (double)off);
  for (size_t k = 0; k < N; k++) F -= cexp(-I * u * (double)k) / (double)N;
  return creal(F * conj(F));
}

static void test_weights_sampled(void **state) {
  (void)state;
  const size_t Nlist[] = {1, 2, 3, 4, 7, 10, 64};
  const titop_metrics_index idx[5] = {TITOP_METRICS_MPE, TITOP_METRICS_RPE, TITOP_METRICS_RPE, TITOP_METRICS_RPE,
                                      TITOP_METRICS_PDE};
  const titop_metrics_rpe rpe[5] = {0, TITOP_METRICS_RPE_POOLED, TITOP_METRICS_RPE_END, TITOP_METRICS_RPE_CENTRE, 0};
  const double ts = 0.01;
  double emax = 0.0;
  for (size_t in = 0; in < sizeof Nlist / sizeof Nlist[0]; in++) {
    size_t N = Nlist[in], Ns = N + 3;
    for (int c = 0; c < 5; c++) {
      titop_metrics_spec s = mt_spec(idx[c], rpe[c], (double)N * ts, (double)Ns * ts, ts);
      s.weight = TITOP_METRICS_WEIGHT_SAMPLED;
      double w[40], wt[40];
      for (int k = 0; k < 40; k++) w[k] = (k < 30) ? 0.37 * k / ts : 2 * MT_PI * (k - 30) / ts; /* incl. 2 pi k / ts */
      OK(titop_metrics_weight_eval(&s, 40, w, wt));
      for (int k = 0; k < 40; k++) {
        double ref = taps_weight(idx[c], rpe[c], N, Ns, w[k] * ts);
        emax = fmax(emax, fabs(wt[k] - ref));
      }
    }
  }
  printf("sampled weights vs window taps: max abs difference %.3g\n", emax);
  assert_true(emax <= 1e-12);
}

static void test_weights_exact(void **state) {
  (void)state;
  const double dt = 2.0, dts = 5.0;
  double emax = 0.0;
  for (int k = 1; k <= 200; k++) {
    double w = 0.05 * k, x = w * dt / 2, sx = sin(x) / x, wt;
    titop_metrics_spec s = mt_spec(TITOP_METRICS_MPE, 0, dt, dts, 1e-3);
    OK(titop_metrics_weight_eval(&s, 1, &w, &wt));
    emax = fmax(emax, fabs(wt - sx * sx));
    s = mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_POOLED, dt, dts, 1e-3);
    OK(titop_metrics_weight_eval(&s, 1, &w, &wt));
    emax = fmax(emax, fabs(wt - (1 - sx * sx)));
    s.rpe = TITOP_METRICS_RPE_CENTRE;
    OK(titop_metrics_weight_eval(&s, 1, &w, &wt));
    emax = fmax(emax, fabs(wt - (1 - sx) * (1 - sx)));
    s.rpe = TITOP_METRICS_RPE_END;
    OK(titop_metrics_weight_eval(&s, 1, &w, &wt));
    emax = fmax(emax, fabs(wt - (1 - 2 * sx * cos(x) + sx * sx)));
    s = mt_spec(TITOP_METRICS_PDE, 0, dt, dts, 1e-3);
    OK(titop_metrics_weight_eval(&s, 1, &w, &wt));
    emax = fmax(emax, fabs(wt - 4 * pow(sin(w * dts / 2), 2) * sx * sx));
    s = mt_spec(TITOP_METRICS_APE, 0, dt, dts, 1e-3);
    OK(titop_metrics_weight_eval(&s, 1, &w, &wt));
    assert_true(wt == 1.0);
  }
  printf("exact weights vs C.3 table: max abs difference %.3g\n", emax);
  assert_true(emax <= 1e-14);
  /* small x: the Taylor limits (the naive 1 - sinc^2 would lose all digits) */
  double w = 1e-7, x = w * dt / 2, wt;
  titop_metrics_spec s = mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_POOLED, dt, dts, 1e-3);
  OK(titop_metrics_weight_eval(&s, 1, &w, &wt));
  assert_true(fabs(wt / (x * x / 3) - 1) <= 1e-12);
  s.rpe = TITOP_METRICS_RPE_CENTRE; /* (x^2/6)^2 */
  OK(titop_metrics_weight_eval(&s, 1, &w, &wt));
  assert_true(fabs(wt / pow(x * x / 6, 2) - 1) <= 1e-12);
  s.rpe = TITOP_METRICS_RPE_END; /* |1 - (1 - x^2/6)(1 - j x)|^2 ~ x^2 */
  OK(titop_metrics_weight_eval(&s, 1, &w, &wt));
  assert_true(fabs(wt / (x * x) - 1) <= 1e-10);
}

static void test_weights_peet(void **state) {
  (void)state;
  const double dt = 0.5, dts = 3.0;
  titop_metrics_spec s = mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_POOLED, dt, dts, 1e-3), e = s;
  s.weight = TITOP_METRICS_WEIGHT_PEET;
  double w = 1e-3, wp, we;
  OK(titop_metrics_weight_eval(&s, 1, &w, &wp));
  OK(titop_metrics_weight_eval(&e, 1, &w, &we));
  assert_true(fabs(wp / we - 1) <= 1e-5); /* both w^2 dt^2 / 12 */
  w = 1e7;
  OK(titop_metrics_weight_eval(&s, 1, &w, &wp));
  assert_true(fabs(wp - 1) <= 1e-12);
  s.index = TITOP_METRICS_MPE;
  OK(titop_metrics_weight_eval(&s, 1, &w, &wp));
  assert_true(fabs(wp * (w * dt) * (w * dt) / 4 - 1) <= 1e-6); /* envelope (2 / (w dt))^2 */
  s.index = TITOP_METRICS_PDE;
  w = 1e-4;
  OK(titop_metrics_weight_eval(&s, 1, &w, &wp));
  assert_true(fabs(wp / (w * w * dts * dts) - 1) <= 1e-6);
  /* white noise: PEET MPE variance is 4/3 of the exact one (C.3); grid to W = 1e4 / dt plus the
   * analytic tails 2/W (exact, mean of sinc^2 envelope) and 4/W (PEET) */
  const double Wt = 1e4 / dt;
  double g[2] = {0.0, Wt}, S[2] = {1.0, 1.0}, ve, vp;
  titop_metrics_spec m = mt_spec(TITOP_METRICS_MPE, 0, dt, dts, 1e-3), mp = m;
  mp.weight = TITOP_METRICS_WEIGHT_PEET;
  OK(titop_metrics_psd_var(&m, 2, g, S, 1e-12, &ve, NULL));
  OK(titop_metrics_psd_var(&mp, 2, g, S, 1e-12, &vp, NULL));
  ve += 2.0 / (Wt * dt * dt) / MT_PI;
  vp += 4.0 / (Wt * dt * dt) / MT_PI;
  printf("white MPE: exact %.12g (pi/dt/pi = %.12g), PEET %.12g, ratio %.10f\n", ve, 1 / dt, vp, vp / ve);
  assert_true(fabs(ve * dt - 1) <= 1e-8);
  assert_true(fabs(vp / ve - 4.0 / 3.0) <= 1e-8);
  /* no rational filter for RPE[end] */
  s = mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_END, dt, dts, 1e-3);
  s.weight = TITOP_METRICS_WEIGHT_PEET;
  EXPECT(titop_metrics_weight_eval(&s, 1, &w, &wp), TITOP_E_ARG, "RPE[end]");
}

/* ---- second-order resonance -------------------------------------------------------- */

static titop_ss *second_order(double wn, double zeta) {
  double a[4] = {0.0, -wn * wn, 1.0, -2 * zeta * wn}, b[2] = {0.0, wn * wn}, c[2] = {1.0, 0.0};
  titop_ss *g = NULL;
  assert_int_equal(titop_ss_new(2, 1, 1, a, b, c, NULL, &g), TITOP_OK);
  return g;
}

typedef struct {
  double s2, zeta, wn, wd;
  int first; /* 1: first-order lag wn / (s + wn), R = s2 e^{-wn |tau|} */
} acov;

static double R(const acov *r, double tau) {
  tau = fabs(tau);
  if (r->first) return r->s2 * exp(-r->wn * tau);
  return r->s2 * exp(-r->zeta * r->wn * tau) *
         (cos(r->wd * tau) + r->zeta / sqrt(1 - r->zeta * r->zeta) * sin(r->wd * tau));
}

/* composite Simpson of f(tau) = k(tau) R(tau + shift) on [a, b] */
static double simpson(const acov *r, double a, double b, double shift, double dt, int kind) {
  const int n = 200000;
  double h = (b - a) / n, acc = 0.0;
  for (int i = 0; i <= n; i++) {
    double t = a + h * i, k;
    switch (kind) {
      case 0: k = dt - t; break;             /* (dt - tau) */
      case 1: k = 1.0; break;                /* 1 */
      default: k = 1.0 - fabs(t) / dt; break; /* triangle */
    }
    double f = k * R(r, t + shift);
    acc += f * ((i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0));
  }
  return acc * h / 3.0;
}

typedef struct {
  double ape, mpe, pooled, end, centre, pde;
} oracle;

static oracle lag_oracle(const acov *r, double dt, double dts) {
  oracle o;
  o.ape = r->s2;
  o.mpe = 2.0 / (dt * dt) * simpson(r, 0.0, dt, 0.0, dt, 0);
  o.pooled = r->s2 - o.mpe;
  o.end = r->s2 - 2.0 / dt * simpson(r, 0.0, dt, 0.0, dt, 1) + o.mpe;
  o.centre = r->s2 - 4.0 / dt * simpson(r, 0.0, dt / 2, 0.0, dt, 1) + o.mpe;
  double cov = (simpson(r, -dt, 0.0, dts, dt, 2) + simpson(r, 0.0, dt, dts, dt, 2)) / dt;
  o.pde = 2 * o.mpe - 2 * cov;
  return o;
}

/* sampled counterparts: finite sums of R(k ts) */
static oracle sum_oracle(const acov *r, size_t N, size_t Ns, double ts) {
  oracle o;
  double n = (double)N;
  o.ape = r->s2;
  o.mpe = 0.0;
  for (long m = -(long)N + 1; m < (long)N; m++) o.mpe += (1 - labs(m) / n) * R(r, m * ts) / n;
  o.pooled = r->s2 - o.mpe;
  double ce = 0.0, cc = 0.0, cv = 0.0;
  for (size_t k = 0; k < N; k++) {
    ce += R(r, (double)(N - 1 - k) * ts) / n;
    cc += R(r, ((double)k - (double)(N / 2)) * ts) / n;
  }
  o.end = r->s2 - 2 * ce + o.mpe;
  o.centre = r->s2 - 2 * cc + o.mpe;
  for (long m = -(long)N + 1; m < (long)N; m++) cv += (1 - labs(m) / n) * R(r, ((double)Ns + m) * ts) / n;
  o.pde = 2 * o.mpe - 2 * cv;
  return o;
}

static void check_all(const titop_ss *g, double q, double dt, double dts, double ts, titop_metrics_weight kind,
                      const oracle *o, double tol, const char *tag) {
  const titop_metrics_index idx[6] = {TITOP_METRICS_APE, TITOP_METRICS_MPE, TITOP_METRICS_RPE,
                                      TITOP_METRICS_RPE, TITOP_METRICS_RPE, TITOP_METRICS_PDE};
  const titop_metrics_rpe rpe[6] = {0, 0, TITOP_METRICS_RPE_POOLED, TITOP_METRICS_RPE_END, TITOP_METRICS_RPE_CENTRE, 0};
  const double ref[6] = {o->ape, o->mpe, o->pooled, o->end, o->centre, o->pde};
  size_t sel = 0;
  for (int c = 0; c < 6; c++) {
    titop_metrics_spec s = mt_spec(idx[c], rpe[c], dt, dts, ts);
    s.weight = kind;
    double v, e;
    OK(titop_metrics_ss_var(&s, g, 1, &sel, &q, NULL, NULL, 0, &v, &e));
    double rel = fabs(v - ref[c]) / ref[c];
    printf("%s %-12s var %.12g oracle %.12g rel %.2e (estimate %.2e)\n", tag, titop_metrics_label(&s), v, ref[c], rel,
           e / ref[c]);
    assert_true(rel <= tol);
  }
}

static void test_resonance_ape(void **state) {
  (void)state;
  const double wn = 2 * MT_PI * 3.0, q = 4e-12, zetas[6] = {0.3, 1e-2, 1e-3, 1e-4, 1e-6, 1e-7};
  for (int i = 0; i < 6; i++) {
    titop_ss *g = second_order(wn, zetas[i]);
    titop_metrics_spec s = mt_spec(TITOP_METRICS_APE, 0, 1.0, 1.0, 1.0);
    size_t sel = 0;
    double v, e, ref = q * wn / (4 * zetas[i]);
    OK(titop_metrics_ss_var(&s, g, 1, &sel, &q, NULL, NULL, 0, &v, &e));
    double rel = fabs(v - ref) / ref;
    printf("resonance zeta %.0e: APE var rel error %.2e, estimate %.2e\n", zetas[i], rel, e / ref);
    assert_true(rel <= 1e-8);
    assert_true(fabs(v - ref) <= e + 4 * DBL_EPSILON * ref); /* the estimate bounds the error */
    titop_ss_free(g);
  }
}

static void test_resonance_windows(void **state) {
  (void)state;
  const double wn = 2 * MT_PI * 1.0, q = 1.0, ts = 0.01;
  const double zetas[2] = {0.05, 1e-3};
  for (int i = 0; i < 2; i++) {
    acov r = {q * wn / (4 * zetas[i]), zetas[i], wn, wn * sqrt(1 - zetas[i] * zetas[i]), 0};
    titop_ss *g = second_order(wn, zetas[i]);
    const double dts_list[2] = {1.7, 0.3}; /* dts > dt and dts < dt (overlapping windows) */
    for (int k = 0; k < 2; k++) {
      double dt = 0.7, dts = dts_list[k];
      oracle o = lag_oracle(&r, dt, dts);
      char tag[64];
      snprintf(tag, sizeof tag, "exact   zeta %.0e dts %.1f", zetas[i], dts);
      check_all(g, q, dt, dts, ts, TITOP_METRICS_WEIGHT_EXACT, &o, 1e-7, tag);
      o = sum_oracle(&r, 70, (size_t)lround(dts / ts), ts);
      snprintf(tag, sizeof tag, "sampled zeta %.0e dts %.1f", zetas[i], dts);
      check_all(g, q, dt, dts, ts, TITOP_METRICS_WEIGHT_SAMPLED, &o, 1e-7, tag);
    }
    titop_ss_free(g);
  }
}

/* A first-order lag: its PSD decays only like w^-2, so the periodic sampled weights need the
 * period-averaged tail (psd.c); oracle: the finite sums of R(k ts) = (q/2) e^{-|k| ts}. */
static void test_first_order_sampled(void **state) {
  (void)state;
  double a = -1.0, b = 1.0, c = 1.0, q = 1.0, ts = 0.01;
  titop_ss *g = NULL;
  OK(titop_ss_new(1, 1, 1, &a, &b, &c, NULL, &g));
  acov r = {0.5, 0.0, 1.0, 0.0, 1};
  oracle o = sum_oracle(&r, 50, 200, ts);
  check_all(g, q, 0.5, 2.0, ts, TITOP_METRICS_WEIGHT_SAMPLED, &o, 1e-8, "first-order sampled");
  titop_ss_free(g);
}

/* PEET weights through titop_metrics_ss_var against the H2 norm of the rational filter in series with
 * the plant (titop_norm_h2: a Lyapunov solve, no frequency integration): var = q ||F G||_2^2. */
static titop_ss *cascade(size_t nf, const double *af, const double *bf, const double *cf, double df) {
  /* plant: 2nd order wn = 4, zeta = 0.01; x' = A x + B w, e = x1; z' = Af z + Bf e; y = Cf z + Df e */
  const double wn = 4.0, zeta = 0.01;
  size_t n = 2 + nf;
  double *A = calloc(n * n, sizeof *A), *B = calloc(n, sizeof *B), *C = calloc(n, sizeof *C);
  A[0 + 1 * n] = 1.0;
  A[1 + 0 * n] = -wn * wn;
  A[1 + 1 * n] = -2 * zeta * wn;
  B[1] = wn * wn;
  for (size_t i = 0; i < nf; i++) {
    A[(2 + i) + 0 * n] = bf[i]; /* Bf e, e = x1 */
    for (size_t j = 0; j < nf; j++) A[(2 + i) + (2 + j) * n] = af[i + j * nf];
    C[2 + i] = cf[i];
  }
  C[0] = df;
  titop_ss *g = NULL;
  assert_int_equal(titop_ss_new(n, 1, 1, A, B, C, NULL, &g), TITOP_OK);
  free(A);
  free(B);
  free(C);
  return g;
}

static void test_peet_h2(void **state) {
  (void)state;
  const double dt = 0.8, dts = 2.5, q = 3.0, a0 = 12 / (dt * dt), a1 = 6 / dt;
  double wnv = 4.0, zeta = 0.01;
  double ap[4] = {0.0, -wnv * wnv, 1.0, -2 * zeta * wnv}, bp[2] = {0.0, wnv * wnv}, cp[2] = {1.0, 0.0};
  titop_ss *plant = NULL;
  OK(titop_ss_new(2, 1, 1, ap, bp, cp, NULL, &plant));
  size_t sel = 0;
  /* F_MPE = (b1 s + b0) / (s^2 + a1 s + a0), b1 = 2/dt, b0 = 12/dt^2 (controllable form) */
  double af[4] = {0.0, -a0, 1.0, -a1}, bf[2] = {0.0, 1.0}, cm[2] = {a0, 2 / dt};
  /* F_RPE = 1 + ((sqrt12/dt - a1) s - a0) / (s^2 + a1 s + a0) */
  double cr[2] = {-a0, sqrt(12.0) / dt - a1};
  /* F_PDE = F_MPE H, H = 2 - (4/dts)/(s + 2/dts): third state p' = -(2/dts) p + y_MPE */
  double af3[9] = {0.0, -a0, a0, 1.0, -a1, 2 / dt, 0.0, 0.0, -2 / dts}, bf3[3] = {0.0, 1.0, 0.0};
  double cp3[3] = {2 * a0, 2 * 2 / dt, -4 / dts};
  struct {
    titop_metrics_index idx;
    titop_ss *g;
  } cases[3] = {{TITOP_METRICS_MPE, cascade(2, af, bf, cm, 0.0)},
                {TITOP_METRICS_RPE, cascade(2, af, bf, cr, 1.0)},
                {TITOP_METRICS_PDE, cascade(3, af3, bf3, cp3, 0.0)}};
  for (int k = 0; k < 3; k++) {
    titop_metrics_spec s = mt_spec(cases[k].idx, TITOP_METRICS_RPE_POOLED, dt, dts, 0.01);
    s.weight = TITOP_METRICS_WEIGHT_PEET;
    double v, h2;
    OK(titop_metrics_ss_var(&s, plant, 1, &sel, &(double){q}, NULL, NULL, 0, &v, NULL));
    OK(titop_norm_h2(cases[k].g, &h2));
    double ref = q * h2 * h2;
    printf("PEET %-12s ss_var %.12g, q ||F G||_2^2 %.12g, rel %.2e\n", titop_metrics_label(&s), v, ref,
           fabs(v - ref) / ref);
    assert_true(fabs(v - ref) <= 1e-8 * ref);
    titop_ss_free(cases[k].g);
  }
  titop_ss_free(plant);
}

static double shape_lag(double w, void *ctx) {
  double tau = *(const double *)ctx;
  return 1.0 / (1.0 + tau * tau * w * w);
}

static void test_coloured_and_q(void **state) {
  (void)state;
  /* shaped white noise vs the shaping filter 1/(tau s + 1) in series (3 states) */
  const double wn = 5.0, zeta = 0.02, tau = 0.3;
  double a[9] = {0.0, -wn * wn, 0.0, 1.0, -2 * zeta * wn, 0.0, 0.0, wn * wn, -1.0 / tau};
  double b[3] = {0.0, 0.0, 1.0 / tau}, c[3] = {1.0, 0.0, 0.0};
  titop_ss *g3 = NULL, *g2 = second_order(wn, zeta);
  OK(titop_ss_new(3, 1, 1, a, b, c, NULL, &g3));
  titop_metrics_spec s = mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_END, 0.4, 1.0, 0.01);
  size_t sel = 0;
  double v3, v2, t = tau;
  OK(titop_metrics_ss_var(&s, g3, 1, &sel, NULL, NULL, NULL, 0, &v3, NULL));
  OK(titop_metrics_ss_var(&s, g2, 1, &sel, NULL, shape_lag, &t, 0, &v2, NULL));
  printf("coloured noise: shaped %.12g, filter in series %.12g, rel %.2e\n", v2, v3, fabs(v2 - v3) / v3);
  assert_true(fabs(v2 - v3) <= 1e-8 * v3);
  /* two inputs with Q = diag(q1, q2) and a correlation: the symmetric Q form equals the sum over
   * a rotated set of independent inputs */
  double a2[4] = {0.0, -wn * wn, 1.0, -2 * zeta * wn}, b2[4] = {0.0, wn * wn, 0.0, 0.5}, c2[2] = {1.0, 0.0};
  titop_ss *gq = NULL;
  OK(titop_ss_new(2, 2, 1, a2, b2, c2, NULL, &gq));
  double Q[4] = {2.0, 0.6, 0.6, 1.0}, vq;
  OK(titop_metrics_ss_var(&s, gq, 1, &sel, Q, NULL, NULL, 0, &vq, NULL));
  /* Q = L L^T, L = [sqrt2 0; 0.6/sqrt2 sqrt(1 - 0.18)]: the system G L with unit white noise */
  double l11 = sqrt(2.0), l21 = 0.6 / sqrt(2.0), l22 = sqrt(1.0 - 0.18);
  double bl[4] = {b2[0] * l11 + b2[2] * l21, b2[1] * l11 + b2[3] * l21, b2[2] * l22, b2[3] * l22};
  titop_ss *gl = NULL;
  OK(titop_ss_new(2, 2, 1, a2, bl, c2, NULL, &gl));
  double vl;
  OK(titop_metrics_ss_var(&s, gl, 1, &sel, NULL, NULL, NULL, 0, &vl, NULL));
  printf("noise intensity Q: %.12g vs G L unit noise %.12g\n", vq, vl);
  assert_true(fabs(vq - vl) <= 1e-8 * vl);
  titop_ss_free(g3);
  titop_ss_free(g2);
  titop_ss_free(gq);
  titop_ss_free(gl);
}

static void test_brownian(void **state) {
  (void)state;
  double a = 0.0, b = 1.0, c = 1.0, q = 3e-10, dt = 2.0, dts = 5.0;
  titop_ss *g = NULL;
  OK(titop_ss_new(1, 1, 1, &a, &b, &c, NULL, &g));
  size_t sel = 0;
  const titop_metrics_index idx[4] = {TITOP_METRICS_RPE, TITOP_METRICS_RPE, TITOP_METRICS_RPE, TITOP_METRICS_PDE};
  const titop_metrics_rpe rpe[4] = {TITOP_METRICS_RPE_POOLED, TITOP_METRICS_RPE_END, TITOP_METRICS_RPE_CENTRE, 0};
  const double ref[4] = {q * dt / 6, q * dt / 3, q * dt / 12, q * (dts - dt / 3)};
  for (int k = 0; k < 4; k++) {
    titop_metrics_spec s = mt_spec(idx[k], rpe[k], dt, dts, 0.01);
    double v, e;
    OK(titop_metrics_ss_var(&s, g, 1, &sel, &q, NULL, NULL, 0, &v, &e));
    printf("Brownian %-12s var %.12g closed form %.12g rel %.2e\n", titop_metrics_label(&s), v, ref[k],
           fabs(v - ref[k]) / ref[k]);
    assert_true(fabs(v - ref[k]) <= 1e-7 * ref[k]);
  }
  titop_metrics_spec s = mt_spec(TITOP_METRICS_APE, 0, dt, dts, 0.01);
  double v;
  EXPECT(titop_metrics_ss_var(&s, g, 1, &sel, &q, NULL, NULL, 0, &v, NULL), TITOP_E_NOCONV, "diverges at low frequency");
  s.index = TITOP_METRICS_MPE;
  EXPECT(titop_metrics_ss_var(&s, g, 1, &sel, &q, NULL, NULL, 0, &v, NULL), TITOP_E_NOCONV, "MPE variance diverges");
  titop_ss_free(g);
}

static void test_psd_grid(void **state) {
  (void)state;
  const double wn = 2 * MT_PI, zeta = 0.05, q = 1.0;
  const size_t nf = 20000;
  double *w = malloc(nf * sizeof *w), *S = malloc(nf * sizeof *S);
  for (size_t k = 0; k < nf; k++) {
    w[k] = pow(10.0, -3.0 + 6.0 * (double)k / (double)(nf - 1));
    double re = wn * wn - w[k] * w[k], im = 2 * zeta * wn * w[k];
    S[k] = q * pow(wn, 4) / (re * re + im * im);
  }
  acov r = {q * wn / (4 * zeta), zeta, wn, wn * sqrt(1 - zeta * zeta), 0};
  oracle o = lag_oracle(&r, 0.7, 1.7);
  titop_metrics_spec s = mt_spec(TITOP_METRICS_APE, 0, 0.7, 1.7, 0.01);
  double v, e;
  OK(titop_metrics_psd_var(&s, nf, w, S, 0, &v, &e));
  printf("PSD grid APE: %.10g vs %.10g rel %.2e\n", v, o.ape, fabs(v - o.ape) / o.ape);
  assert_true(fabs(v - o.ape) <= 1e-4 * o.ape);
  s = mt_spec(TITOP_METRICS_PDE, 0, 0.7, 1.7, 0.01);
  OK(titop_metrics_psd_var(&s, nf, w, S, 0, &v, &e));
  printf("PSD grid PDE: %.10g vs %.10g rel %.2e\n", v, o.pde, fabs(v - o.pde) / o.pde);
  assert_true(fabs(v - o.pde) <= 1e-4 * o.pde);
  s = mt_spec(TITOP_METRICS_RPE, TITOP_METRICS_RPE_CENTRE, 0.7, 1.7, 0.01);
  OK(titop_metrics_psd_var(&s, nf, w, S, 0, &v, &e));
  printf("PSD grid RPE[centre]: %.10g vs %.10g rel %.2e\n", v, o.centre, fabs(v - o.centre) / o.centre);
  assert_true(fabs(v - o.centre) <= 1e-4 * o.centre);
  free(w);
  free(S);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_weights_sampled),   cmocka_unit_test(test_weights_exact),
      cmocka_unit_test(test_weights_peet),      cmocka_unit_test(test_resonance_ape),
      cmocka_unit_test(test_resonance_windows), cmocka_unit_test(test_coloured_and_q),
      cmocka_unit_test(test_brownian),          cmocka_unit_test(test_psd_grid),
      cmocka_unit_test(test_first_order_sampled), cmocka_unit_test(test_peet_h2),
  };
  return cmocka_run_group_tests_name("metrics.freq", tests, NULL, NULL);
}
