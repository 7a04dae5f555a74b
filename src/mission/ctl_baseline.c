/* ctl_baseline.c -- the baseline attitude laws of the mission (docs/mission.md section 5).
 *
 * Every phase runs the same structure with its own sensors, actuators and tuning
 * (simulation.controllers of the spec):
 *   attitude estimate  q: the attitude sensor's quaternion moved to the body frame when the phase
 *                      has one (star tracker), else propagated with the gyro rate
 *                      (q <- q (x) exp(w ts / 2)); with a LOS sensor (FGS) in its field the x, y
 *                      errors come from the measured line of sight instead      [ctl-est]
 *   error              q_e = q_ref^-1 (x) q, e = 2 sgn(q_e0) vec(q_e), w_e = w - w_ref
 *   PID (rigid body)   T_fb = -J (w_c^2 e + 2 zeta w_c w_e + (w_c^2 / T_i) int e dt)  [ctl-pid]
 *                      (closed loop s^3 + 2 zeta w_c s^2 + w_c^2 s + w_c^2 / T_i on J theta'' = T)
 *   filters            T_fb through a roll-off w_r^2 / (s^2 + 1.4 w_r s + w_r^2) and notches at the
 *                      structural frequencies, per axis (ctl_filter.c)
 *   command            T = T_fb,f + J a_ref + w x (J w + h_w)  (feed-forward, gyroscopic terms)
 *   allocation         wheels: tau = -A^+ T - k_n I_w (n . (Omega - Omega_t)) n, scaled into the
 *                      torque limits, Omega_t = Omega_0 + (c_t - n . Omega_0) n the speeds the
 *                      null-space loop holds: c_t = n . Omega_0 (the initial speeds), or with an
 *                      operating speed B (wheel_speed) c_t = sgn(n . Omega_0) N B / sum |n_i|, whose
 *                      wheels turn at a mean |Omega_i| = B at zero body momentum (a symmetric
 *                      pyramid: every one at B) [ctl-bias]; the null-space torque is capped at
 *                      NULL_TFRAC of each wheel's limit, so a spin-up leaves the rest to the law;
 *                      thrusters: f >= 0 minimising |B_T f - T|^2 + (w_F |B_F f|)^2
 *                      (NNLS: couples, no net force), each thrust through an impulse modulator
 *                      (a pulse when the impulse asked for since the last one reaches the impulse
 *                      bit, so small torques are delivered on average instead of lost) [ctl-mod];
 *                      FSM: a PI-integrator on the measured LOS (gains[0] w_f the loop
 *                      bandwidth, gains[1] w_i the PI zero) [ctl-fsm].
 * The laws see exactly what a user controller sees: the named outputs of the mission (sensors,
 * the reference channels mission.*) and write named commands. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "err.h"
#include "mission_internal.h"

/* Algorithmic constants */
#define ROLLOFF_ZETA 0.7    /* damping of the roll-off filter */
#define NOTCH_ZZ 0.02       /* notch zeros' damping: depth 20 log10(0.02 / 0.4) = -26 dB */
#define NOTCH_ZP 0.4        /* notch poles' damping: width about +-40 % of the frequency */
#define NULL_GAIN 0.01      /* null-space wheel-speed loop, 1/s */
#define NULL_TFRAC 0.25     /* the null-space loop's share of a wheel's torque limit (a spin-up) */
#define FORCE_WEIGHT 0.5    /* m: a newton of net thrust weighs as 0.5 N m of torque error */

static void matvec3(const double *A, const double *x, double *y) {
  for (int a = 0; a < 3; a++) y[a] = A[a] * x[0] + A[a + 3] * x[1] + A[a + 6] * x[2];
}

void ctl__law_init(ctl_law *l) {
  for (int a = 0; a < 3; a++) {
    if (l->rolloff > 0.0) ctl__biquad_lowpass(&l->f[a][0], l->rolloff, ROLLOFF_ZETA, l->ts);
    else l->f[a][0] = (ctl_biquad){1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (size_t k = 0; k < l->nnotch; k++) ctl__biquad_notch(&l->f[a][1 + k], l->notch[k], NOTCH_ZZ, NOTCH_ZP, l->ts);
  }
}

/* c_t - n . Omega_0 [ctl-bias]: how far the operating speed B moves the null-space coordinate from the
 * initial speeds' (0 without B, so that Omega_t = Omega_0 bit for bit). */
static double null_shift(const ctl_design *d, const ctl_law *l) {
  double c0 = 0.0, s = 0.0;
  for (size_t i = 0; i < d->nw; i++) c0 += d->wnull[i] * d->wspeed0[i], s += fabs(d->wnull[i]);
  if (!(l->wbias > 0.0) || !(s > 0.0)) return 0.0;
  return (c0 < 0.0 ? -1.0 : 1.0) * (double)d->nw * l->wbias / s - c0;
}

/* Wheel torques for the body torque T (on the spacecraft), with the null-space speed loop. */
static void wheels(const ctl_design *d, const ctl_law *l, const double *y, const double T[3], double *u) {
  double tau[CTL_MAXWHEEL], nh = 0.0, scale = 1.0, dc = null_shift(d, l);
  for (size_t i = 0; i < d->nw; i++)
    if (d->wy[i] != SIZE_MAX) nh += d->wnull[i] * (y[d->wy[i]] - (d->wspeed0[i] + dc * d->wnull[i]));
  for (size_t i = 0; i < d->nw; i++) /* the cap: |k_n I_w nh n_i| <= NULL_TFRAC torque_max */
    if (d->wtmax[i] > 0.0 && d->wnull[i] != 0.0) {
      double cap = NULL_TFRAC * d->wtmax[i] / (NULL_GAIN * d->Iw[i] * fabs(d->wnull[i]));
      nh = fmax(-cap, fmin(cap, nh));
    }
  for (size_t i = 0; i < d->nw; i++) {
    tau[i] = -(d->wpinv[i] * T[0] + d->wpinv[i + d->nw] * T[1] + d->wpinv[i + 2 * d->nw] * T[2]);
    tau[i] -= NULL_GAIN * d->Iw[i] * nh * d->wnull[i];
    if (d->wtmax[i] > 0.0 && fabs(tau[i]) * scale > d->wtmax[i]) scale = d->wtmax[i] / fabs(tau[i]);
  }
  for (size_t i = 0; i < d->nw; i++) u[d->wu[i]] = scale * tau[i]; /* the direction is kept */
}

/* Thrusts f >= 0 for the body torque T with no net force (NNLS on [B_T; w_F B_F]). */
static titop_status thrusters(ctl_baseline *c, const double T[3], double *u) {
  const ctl_design *d = c->d;
  double A[6 * CTL_MAXTHR], b[6] = {T[0], T[1], T[2], 0, 0, 0}, f[CTL_MAXTHR];
  for (size_t j = 0; j < d->nt; j++)
    for (int r = 0; r < 6; r++) A[r + 6 * j] = d->tB[r + 6 * j] * (r < 3 ? 1.0 : FORCE_WEIGHT);
  titop_status st = ctl__nnls(6, d->nt, A, b, f, c->work, c->iwork);
  if (st < 0) return st;
  for (size_t j = 0; j < d->nt; j++) {
    double fj = d->tmax[j] > 0.0 ? fmin(f[j], d->tmax[j]) : f[j];
    if (d->tmib[j] > 0.0) { /* [ctl-mod]: pulses of at least the impulse bit, the deficit carried over */
      double ts = c->law[c->cur].ts, acc = c->thr_acc[j] + fj * ts;
      fj = acc >= d->tmib[j] ? fmin(d->tmax[j], acc / ts) : 0.0;
      c->thr_acc[j] = acc - fj * ts;
    }
    u[d->tu[j]] = fj;
  }
  return TITOP_OK;
}

titop_status ctl__baseline_step(ctl_baseline *c, size_t phase, double t, const double *y, double *u) {
  const ctl_design *d = c->d;
  ctl_law *l = &c->law[phase];
  (void)t;
  const double *qr = y + c->yref, *wr = qr + 4, *ar = qr + 7;
  double w[3] = {0, 0, 0};
  if (l->yw != SIZE_MAX) memcpy(w, y + l->yw, sizeof w);
  /* [ctl-est] */
  if (l->yq != SIZE_MAX) {
    double qs[4], mi[4] = {l->qmount[0], -l->qmount[1], -l->qmount[2], -l->qmount[3]};
    memcpy(qs, y + l->yq, sizeof qs);
    ctl__qmul(qs, mi, c->qest);
    ctl__qnorm(c->qest);
  } else if (c->started) {
    double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) * l->ts, dq[4] = {1, 0, 0, 0}, q[4];
    if (th > 0.0)
      for (int a = 0; a < 3; a++) dq[1 + a] = sin(0.5 * th) * w[a] * l->ts / th;
    dq[0] = cos(0.5 * th);
    ctl__qmul(c->qest, dq, q);
    memcpy(c->qest, q, sizeof q);
    ctl__qnorm(c->qest);
  }
  double e[3], we[3];
  ctl__qerr(qr, c->qest, e);
  if (l->ylos != SIZE_MAX && d->has_los && (l->ylosv == SIZE_MAX || y[l->ylosv] > 0.5)) {
    /* the body's share of the measured LOS (the FSM's removed), x and y from G_los[:, 0:2] */
    double s0 = y[l->ylos], s1 = y[l->ylos + 1];
    if (d->nf == 2) {
      s0 -= d->Gfsm[0] * c->fsm[0] + d->Gfsm[2] * c->fsm[1];
      s1 -= d->Gfsm[1] * c->fsm[0] + d->Gfsm[3] * c->fsm[1];
    }
    const double *G = d->Glos; /* 2 x 3 column-major */
    double det = G[0] * G[3] - G[2] * G[1];
    if (fabs(det) > 0.0) {
      s0 -= G[4] * e[2];
      s1 -= G[5] * e[2];
      e[0] = (G[3] * s0 - G[2] * s1) / det;
      e[1] = (-G[1] * s0 + G[0] * s1) / det;
    }
  }
  for (int a = 0; a < 3; a++) we[a] = w[a] - wr[a];
  /* [ctl-pid] */
  double kp = l->wc * l->wc, kd = 2.0 * l->zeta * l->wc, ki = l->ti > 0.0 ? kp / l->ti : 0.0, acc[3], tfb[3];
  for (int a = 0; a < 3; a++) {
    if (ki > 0.0) c->integ[a] += e[a] * l->ts;
    acc[a] = -(kp * e[a] + kd * we[a] + ki * c->integ[a]);
  }
  matvec3(d->J, acc, tfb);
  if (phase != c->cur || !c->started) /* bumpless hand-over: the new filters start where the old ended */
    for (int a = 0; a < 3; a++)
      for (size_t k = 0; k <= l->nnotch; k++) ctl__biquad_prime(&l->f[a][k], c->started ? c->tfb[a] : tfb[a]);
  for (int a = 0; a < 3; a++) {
    double v = tfb[a];
    for (size_t k = 0; k <= l->nnotch; k++) v = ctl__biquad_step(&l->f[a][k], v);
    c->tfb[a] = v;
  }
  double Jw[3], Ja[3], T[3];
  matvec3(d->J, w, Jw);
  matvec3(d->J, ar, Ja);
  for (size_t i = 0; i < d->nw; i++)
    if (d->wy[i] != SIZE_MAX)
      for (int a = 0; a < 3; a++) Jw[a] += d->Iw[i] * y[d->wy[i]] * d->wa[3 * i + a];
  T[0] = c->tfb[0] + Ja[0] + w[1] * Jw[2] - w[2] * Jw[1];
  T[1] = c->tfb[1] + Ja[1] + w[2] * Jw[0] - w[0] * Jw[2];
  T[2] = c->tfb[2] + Ja[2] + w[0] * Jw[1] - w[1] * Jw[0];
  if (l->use_wheels) wheels(d, l, y, T, u);
  if (l->use_thr) {
    titop_status st = thrusters(c, T, u);
    if (st < 0) return st;
  }
  if (l->use_fsm && d->nf == 2 && l->ylos != SIZE_MAX && (l->ylosv == SIZE_MAX || y[l->ylosv] > 0.5)) {
    /* [ctl-fsm] PI-integrator on the measured LOS, e = -G_fsm^-1 LOS: I <- I + ts e,
     * fsm <- fsm + w_f ts (e + w_i I) (w_i = 0: the pure integrator fsm <- fsm + w_f ts e) */
    const double *G = d->Gfsm;
    double det = G[0] * G[3] - G[2] * G[1], k = l->wfsm * l->ts;
    if (fabs(det) > 0.0) {
      double s0 = y[l->ylos], s1 = y[l->ylos + 1];
      double n[2] = {G[3] * s0 - G[2] * s1, -G[1] * s0 + G[0] * s1}; /* e = -n / det */
      for (int a = 0; a < 2; a++) {
        c->fsm[a] -= k * n[a] / det;
        if (l->wfsmi > 0.0) { /* the PI zero: the pure integrator's arithmetic is kept without it */
          c->fsmi[a] -= l->ts * n[a] / det;
          c->fsm[a] += k * l->wfsmi * c->fsmi[a];
        }
      }
    }
    u[d->fu[0]] = c->fsm[0];
    u[d->fu[1]] = c->fsm[1];
  }
  c->cur = phase;
  c->started = 1;
  return TITOP_OK;
}
