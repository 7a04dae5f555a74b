/* mission_loop.c -- the loop of one wheel phase on the LFT (docs/mission.md sections 5.5 and 5.6),
 * the one construction the stability margins (mission_margins.c) and the frequency-domain pointing
 * budget (mission_budget.c) share.
 *
 * Plant P(s): the LFT at the sample (its minimal realisation: the modes the loop does not see,
 * such as the wheels' null-space momentum and the translation, are removed; the quasi-static
 * modes on their own scale, mission__loop_reduce), inputs the wheels' motor torques through the allocation (T -> Tm = -A^+ T: body torques), outputs the phase's
 * attitude sensor (STR.thx/y/z, sensor axes; with a LOS sensor FGS.thx/y the x, y errors through
 * G_los^-1 and z from the integrated gyro rate, as the law estimates them) and rate sensor. For
 * the budget the plant also has the FSM commands as inputs (a phase that drives them) and the
 * performance outputs: the root's attitude (the double integral of its angular acceleration
 * <root>.P.alx/y/z, titop_lft_integrate) and the line of sight LOS.thx/y when the spec has one.
 * Controller K(s): the law of ctl_baseline.c in continuous time [ctl-pid]: per axis
 *     T = -J (w_c^2 e + 2 zeta w_c w + (w_c^2 / T_i) int e),  e = R_m theta_s,
 * then the roll-off, the notches (their continuous prototypes: Tustin with prewarping matches
 * them at their own frequencies) and e^{-s ts/2} (the zero-order hold, first-order Pade). The
 * thruster phases are not analysed (pulse modulation is not a linear actuator). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "mission_internal.h"
#include "titop/channels.h"
#include "titop/lft.h"
#include "titop/modred.h"

/* Algorithmic constants: the plant's reduction (mission__loop_reduce): one tolerance for the whole free-floating
 * model is either too loose or too tight: at 1e-6 relative it cut part of a sloshing mode's
 * coupling on a sampled SPCM (its closed-loop pole moved to +1.1e-3 + 0.162j, stable in the
 * unreduced model), and below 1e-7 it left quasi-static modes at |s| < 1e-7 that the stability
 * test calls unstable. So the modes below SLOW_W (the rigid body, the drifts: nothing physical of
 * the loop is that slow, the lowest closed-loop pole being the integrator's 1 / T_i) are reduced
 * on their own scale at SLOW_TOL, the rest at the default tolerance (round-off). */
#define SLOW_W MISSION_SLOW_W /* rad/s (mission_internal.h) */
#define SLOW_TOL 1e-6          /* relative to the slow part */

titop_status mission__loop_reduce(const titop_ss *P, titop_ss **out) {
  titop_status st = TITOP_OK;
  titop_ss *Pr = NULL, *Ps = NULL, *Pf = NULL, *Psm = NULL;
  double *A = NULL, *B = NULL, *C = NULL, *D = NULL;
  titop_mat a1, b1, c1, d1, a2, b2, c2, d2;
  size_t n1, n2, n, nu, ny;
  TITOP_TRY(titop_ss_minreal(P, 0.0, &Pr, NULL));
  TITOP_TRY(titop_modred_modal(Pr, 0.0, SLOW_W, 0, &Ps));
  TITOP_TRY(titop_modred_modal(Pr, nextafter(SLOW_W, INFINITY), INFINITY, 0, &Pf));
  TITOP_TRY(titop_ss_minreal(Ps, SLOW_TOL, &Psm, NULL));
  TITOP_TRY(titop_ss_get_abcd(Psm, &a1, &b1, &c1, &d1));
  TITOP_TRY(titop_ss_get_abcd(Pf, &a2, &b2, &c2, &d2));
  n1 = a1.rows, n2 = a2.rows, n = n1 + n2, nu = b2.cols, ny = c2.rows;
  TITOP_TRY(titop__calloc(n * n + 1, sizeof *A, &A));
  TITOP_TRY(titop__calloc(n * nu + 1, sizeof *B, &B));
  TITOP_TRY(titop__calloc(ny * n + 1, sizeof *C, &C));
  TITOP_TRY(titop__calloc(ny * nu + 1, sizeof *D, &D));
  for (size_t j = 0; j < n1; j++) /* [A_s 0; 0 A_f], [B_s; B_f], [C_s C_f], D once */
    for (size_t i = 0; i < n1; i++) A[i + n * j] = a1.data[i + a1.ld * j];
  for (size_t j = 0; j < n2; j++)
    for (size_t i = 0; i < n2; i++) A[n1 + i + n * (n1 + j)] = a2.data[i + a2.ld * j];
  for (size_t j = 0; j < nu; j++) {
    for (size_t i = 0; i < n1; i++) B[i + n * j] = b1.data[i + b1.ld * j];
    for (size_t i = 0; i < n2; i++) B[n1 + i + n * j] = b2.data[i + b2.ld * j];
    for (size_t i = 0; i < ny; i++) D[i + ny * j] = d2.data[i + d2.ld * j];
  }
  for (size_t i = 0; i < ny; i++) {
    for (size_t j = 0; j < n1; j++) C[i + ny * j] = c1.data[i + c1.ld * j];
    for (size_t j = 0; j < n2; j++) C[i + ny * (n1 + j)] = c2.data[i + c2.ld * j];
  }
  st = titop_ss_new(n, nu, ny, A, B, C, D, out);
done:
  titop_ss_free(Pr), titop_ss_free(Ps), titop_ss_free(Pf), titop_ss_free(Psm);
  free(A), free(B), free(C), free(D);
  return st;
}

/* A SISO section in state space (at most 2 states). */
typedef struct sec {
  size_t n;
  double a[4], b[2], c[2], d;
} sec;

/* g = g2 g1 (g1 first): A = [A1 0; B2 C1 A2], B = [B1; B2 D1], C = [D2 C1 C2], D = D2 D1. */
static void series(size_t *n, double *A, double *B, double *C, double *D, const sec *s2) {
  size_t n1 = *n, n2 = s2->n, N = n1 + n2;
  double An[64 * 64] = {0}, Bn[64] = {0}, Cn[64] = {0};
  for (size_t i = 0; i < n1; i++) {
    for (size_t j = 0; j < n1; j++) An[i + N * j] = A[i + n1 * j];
    Bn[i] = B[i];
    Cn[i] = s2->d * C[i];
  }
  for (size_t i = 0; i < n2; i++) {
    for (size_t j = 0; j < n1; j++) An[n1 + i + N * j] = s2->b[i] * C[j];
    for (size_t j = 0; j < n2; j++) An[n1 + i + N * (n1 + j)] = s2->a[i + n2 * j];
    Bn[n1 + i] = s2->b[i] * *D;
    Cn[n1 + i] = s2->c[i];
  }
  *D = s2->d * *D;
  *n = N;
  memcpy(A, An, N * N * sizeof *A);
  memcpy(B, Bn, N * sizeof *B);
  memcpy(C, Cn, N * sizeof *C);
}

/* The per-axis filter chain of law l: roll-off, notches, the hold's delay. */
static void chain(const ctl_law *l, size_t *n, double *A, double *B, double *C, double *D) {
  *n = 0;
  *D = 1.0;
  if (l->rolloff > 0.0) { /* w^2 / (s^2 + 2 z w s + w^2): x1' = x2, x2' = -w^2 x1 - 2 z w x2 + u, y = w^2 x1 */
    double w = l->rolloff;
    sec s = {2, {0.0, -w * w, 1.0, -1.4 * w}, {0.0, 1.0}, {w * w, 0.0}, 0.0};
    series(n, A, B, C, D, &s);
  }
  for (size_t k = 0; k < l->nnotch; k++) { /* 1 + 2 (zz - zp) w s / (s^2 + 2 zp w s + w^2) */
    double w = l->notch[k];
    sec s = {2, {0.0, -w * w, 1.0, -0.8 * w}, {0.0, 1.0}, {0.0, 2.0 * (0.02 - 0.4) * w}, 1.0};
    series(n, A, B, C, D, &s);
  }
  double tau = 0.5 * l->ts; /* e^{-s tau} ~ (1 - s tau/2) / (1 + s tau/2) = -1 + 2 / (1 + s tau / 2) */
  sec s = {1, {-2.0 / tau}, {2.0 / tau}, {2.0}, -1.0};
  series(n, A, B, C, D, &s);
}

/* K(s): inputs [measurement (na = 3 attitude angles, or 2 LOS angles); w (3)], outputs minus the
 * body torque (3). The attitude error e = Ee_s s + Ee_u u: with a star tracker e = R_m theta_s;
 * with a LOS sensor e_z = z, z' = w_z (the gyro-propagated estimate, [ctl-est]) and
 * e_xy = G_xy^-1 (theta_los - G_z z). */
static titop_status controller(const char *func, const ctl_law *l, const ctl_design *d, const double Re[9], int los,
                               titop_ss **out) {
  double Af[64 * 64], Bf[64], Cf[64], Df;
  size_t nf;
  chain(l, &nf, Af, Bf, Cf, &Df);
  size_t na = los ? 2 : 3, nu = na + 3, nz = los ? 1 : 0, ni = l->ti > 0.0 ? 3 : 0, ns = nz + ni, N = ns + 3 * nf;
  double kp = l->wc * l->wc, kd = 2.0 * l->zeta * l->wc, ki = ni ? kp / l->ti : 0.0;
  double Es[3 * 4] = {0}, Eu[3 * 6] = {0}, Gi[4] = {0}; /* e = Es [z; x] + Eu u (ld 3) */
  if (los) {
    const double *G = d->Glos; /* 2 x 3 column-major: columns x, y, z */
    double det = G[0] * G[3] - G[2] * G[1];
    if (!(fabs(det) > 0.0))
      return titop__err_set(TITOP_E_SINGULAR, func, "the LOS does not see the x, y rotations");
    Gi[0] = G[3] / det, Gi[2] = -G[2] / det, Gi[1] = -G[1] / det, Gi[3] = G[0] / det;
    for (int r = 0; r < 2; r++) {
      for (int c = 0; c < 2; c++) Eu[r + 3 * c] = Gi[r + 2 * c];
      Es[r] = -(Gi[r] * G[4] + Gi[r + 2] * G[5]);
    }
    Es[2] = 1.0;
  } else {
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) Eu[r + 3 * c] = Re[r + 3 * c];
  }
  /* -T = J (kp e + kd w + ki x) = Ms [z; x] + Mu u */
  double Ms[3 * 4] = {0}, Mu[3 * 6] = {0}, D[3 * 6] = {0};
  for (int r = 0; r < 3; r++) {
    for (size_t c = 0; c < ns; c++) {
      double v = 0.0;
      for (int k = 0; k < 3; k++) v += d->J[r + 3 * k] * (kp * Es[k + 3 * c] + (c >= nz && c - nz == (size_t)k ? ki : 0.0));
      Ms[r + 3 * c] = v;
    }
    for (size_t c = 0; c < nu; c++) {
      double v = 0.0;
      for (int k = 0; k < 3; k++) v += d->J[r + 3 * k] * (kp * Eu[k + 3 * c] + (c == na + (size_t)k ? kd : 0.0));
      Mu[r + 3 * c] = v;
    }
  }
  double *A = calloc(N * N + 1, sizeof *A), *B = calloc(N * nu + 1, sizeof *B), *C = calloc(3 * N + 1, sizeof *C);
  titop_status st;
  if (!A || !B || !C) {
    free(A), free(B), free(C);
    return titop__err_set(TITOP_E_NOMEM, func, "controller of %zu states", N);
  }
  if (nz) B[0 + N * (na + 2)] = 1.0; /* z' = w_z */
  for (size_t a = 0; a < ni; a++) { /* x' = e */
    for (size_t c = 0; c < ns; c++) A[nz + a + N * c] = Es[a + 3 * c];
    for (size_t c = 0; c < nu; c++) B[nz + a + N * c] = Eu[a + 3 * c];
  }
  for (size_t ax = 0; ax < 3; ax++) {
    size_t o = ns + ax * nf;
    for (size_t i = 0; i < nf; i++) {
      for (size_t j = 0; j < nf; j++) A[o + i + N * (o + j)] = Af[i + nf * j];
      for (size_t j = 0; j < ns; j++) A[o + i + N * j] = Bf[i] * Ms[ax + 3 * j];
      for (size_t c = 0; c < nu; c++) B[o + i + N * c] = Bf[i] * Mu[ax + 3 * c];
      C[ax + 3 * (o + i)] = Cf[i];
    }
    for (size_t j = 0; j < ns; j++) C[ax + 3 * j] = Df * Ms[ax + 3 * j];
    for (size_t c = 0; c < nu; c++) D[ax + 3 * c] = Df * Mu[ax + 3 * c];
  }
  st = titop_ss_new(N, nu, 3, A, B, C, D, out);
  free(A), free(B), free(C);
  return st;
}


int mission__loop_analysed(const ctl_law *l) { return l->use_wheels && !l->use_thr; }

titop_status mission__loop_new(const char *func, const titop_mission *m, const titop_lft *full, size_t phase,
                               int perf, mission_loop *lp) {
  titop_status st = TITOP_OK;
  titop_lft *src = NULL, *sel = NULL;
  const ctl_design *d = mission__design_of(m);
  const ctl_law *l = mission__law_of(m, phase);
  memset(lp, 0, sizeof *lp);
  lp->phase = phase;
  /* the plant's channels: the attitude sensor (or the LOS sensor for x, y), the rate sensor, then
   * the performance outputs */
  char on[TITOP_LOOP_MAXOUT][TITOP_CHANNEL_NAME_MAX], in[CTL_MAXWHEEL + 2][TITOP_CHANNEL_NAME_MAX];
  const char *op[TITOP_LOOP_MAXOUT], *ip[CTL_MAXWHEEL + 2];
  lp->los = l->yq == SIZE_MAX || (l->ylos != SIZE_MAX && d->has_los); /* the law's x, y source */
  lp->meas = lp->los ? l->ylos : l->yq;
  lp->rate = l->yw;
  const char *att = mission__output_name(m, lp->meas), *gyr = mission__output_name(m, lp->rate);
  size_t na = lp->na = lp->los ? 2 : 3, no = na + 3, ni = d->nw;
  double Re[9];
  ctl__qdcm(l->qmount, Re); /* sensor -> body */
  static const char *const ax[3] = {"thx", "thy", "thz"}, *const wx[3] = {"wx", "wy", "wz"};
  for (size_t k = 0; k < na; k++) snprintf(on[k], sizeof on[k], "%.*s.%s", (int)(strchr(att, '.') - att), att, ax[k]);
  for (int k = 0; k < 3; k++) snprintf(on[na + k], sizeof on[na + k], "%.*s.%s", (int)(strchr(gyr, '.') - gyr), gyr, wx[k]);
  src = (titop_lft *)full;
  if (perf) { /* the root's attitude: <root>.P.al* integrated twice (the root's outputs come first) */
    size_t nyf = 0, ial = SIZE_MAX;
    titop_lft_dims(full, NULL, NULL, NULL, &nyf);
    for (size_t i = 0; i < nyf && ial == SIZE_MAX; i++) {
      const char *nm = titop_lft_get_name(full, TITOP_CHAN_OUTPUT, i);
      size_t len = strlen(nm);
      if (len > 4 && strcmp(nm + len - 4, ".alx") == 0) ial = i;
    }
    if (ial == SIZE_MAX || ial + 2 >= nyf)
      TITOP_GOTO(TITOP_E_SPEC, "the model has no angular acceleration output of its root (<root>.P.alx)");
    size_t idx[3] = {ial, ial + 1, ial + 2};
    src = NULL;
    TITOP_TRY(titop_lft_integrate(full, 3, idx, 2, &src));
    for (int k = 0; k < 3; k++)
      snprintf(on[no + k], sizeof on[no + k], "%s.int2", titop_lft_get_name(full, TITOP_CHAN_OUTPUT, ial + (size_t)k));
    lp->natt = 3;
    if (d->has_los) {
      snprintf(on[no + 3], sizeof on[no + 3], "LOS.thx");
      snprintf(on[no + 4], sizeof on[no + 4], "LOS.thy");
      lp->nlos = 2;
    }
  }
  for (size_t k = 0; k < no + lp->natt + lp->nlos; k++) op[k] = on[k];
  for (size_t i = 0; i < d->nw; i++) {
    snprintf(in[i], sizeof in[i], "%s", mission__input_name(m, d->wu[i]));
    ip[i] = in[i];
  }
  if (perf && lp->los && l->use_fsm && d->nf == 2) { /* the FSM commands, after the wheels */
    for (size_t k = 0; k < 2; k++) {
      snprintf(in[ni + k], sizeof in[ni + k], "%s", mission__input_name(m, d->fu[k]));
      ip[ni + k] = in[ni + k];
    }
    lp->nfsm = 2;
  }
  TITOP_TRY(titop_lft_select_names(src, no + lp->natt + lp->nlos, op, ni + lp->nfsm, ip, &sel));
  double G[CTL_MAXWHEEL * 3];
  for (size_t i = 0; i < d->nw; i++)
    for (int c = 0; c < 3; c++) G[i + d->nw * c] = -d->wpinv[i + d->nw * c];
  TITOP_TRY(titop_lft_gain_in(sel, 0, d->nw, 3, G, &lp->plant));
  TITOP_TRY(controller(func, l, d, Re, lp->los, &lp->K));
done:
  if (src != full) titop_lft_free(src);
  titop_lft_free(sel);
  if (st < 0) mission__loop_free(lp);
  return st;
}

titop_status mission__loop_plant(const mission_loop *lp, const titop_mission *m, const titop_lft *full, size_t k,
                                 uint64_t seed, double *vals, titop_ss **out) {
  titop_status st;
  titop_ss *P = NULL;
  if (k == 0) { /* the mission's own values */
    size_t np;
    const char *const *pn;
    const double *pv;
    mission__params_of(m, &np, &pn, &pv);
    st = titop_lft_eval(lp->plant, np, pn, pv, &P);
  } else if ((st = titop_lft_sample(full, seed, k - 1, vals)) >= 0) {
    st = titop_lft_eval_values(lp->plant, vals, &P);
  }
  if (st < 0) return st;
  titop_status sr = mission__loop_reduce(P, out);
  titop_ss_free(P);
  return sr < 0 ? sr : st > 0 ? st : sr;
}

void mission__loop_free(mission_loop *lp) {
  if (!lp) return;
  titop_lft_free(lp->plant);
  titop_ss_free(lp->K);
  lp->plant = NULL;
  lp->K = NULL;
}
