/* sim_thr.c -- thrusters by pulse-width modulation (docs/simulator.md section 10.2).
 *
 * At the start t_k of each modulation period T_c, the command u (N: the mean thrust asked for
 * over the period) becomes an on-time                                          [sim-thr-pwm]
 *   T_on = clip(u / F_max, 0, 1) T_c, rounded to a whole number of quanta q (if q > 0),
 *   T_on = 0 when T_on < min_on_time or F_max T_on < min_impulse_bit (the pulse is suppressed),
 * the valve is open over [t_k, t_k + T_on), and the thrust F_max kappa(t) follows it by a
 * first-order lag of time constant tau (Basilisk thrusterStateEffector's thrust factor,
 * kappa' = (valve - kappa) / tau, simulation.md E.1), solved in closed form:
 *   open:   kappa(t) = 1 - (1 - kappa_a) exp(-(t - t_k) / tau)
 *   closed: kappa(t) = kappa_b exp(-(t - t_b) / tau),  kappa_b = kappa(t_b)
 * (tau = 0: ideal edges). An isolated pulse thus delivers exactly F_max T_on (the rise loss equals
 * the tail). The run loop ends an integration step at every valve closing t_b that falls inside
 * it (an event), so that the thrust is smooth on each sub-step and RK4 keeps its order.
 *
 * Errors (TITOP_SIM_EFFECT_THRUSTER_ERRORS):                                  [sim-thr-err]
 *   misalignment: the direction d turned by the rotation vector a (spec, body frame):
 *     d' = Rot(a / |a|, |a|) d, the force F d' at the nozzle and the torque r x F d';
 *   delay: the thrust at t is the one commanded at t - delay (a pure delay of the command, the
 *     modulation included: a period started at t_k opens the valve at t_k + delay). The commands
 *     of every step are kept in a ring; the delay is a whole number of steps, so that the valve
 *     still opens on the time grid.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "io/spec_internal.h"
#include "sim_internal.h"

/* ---- algorithmic constants -------------------------------------------------------------------
 * LIMIT_TOL  relative slack of the minimum on-time and impulse-bit tests (a command that asks for
 *            exactly the minimum is kept despite round-off).
 * EDGE_TOL   an edge closer than this (relative to the step) to a grid time is on it.          */
#define LIMIT_TOL 1e-9
#define EDGE_TOL 1e-9


titop_status sim__thr_build(titop_sim *s, const titop_spec *spec) {
  size_t n = 0;
  for (size_t i = 0; i < s->nin; i++) n += s->inputs[i].kind == SI_THRUST;
  if (!n) return TITOP_OK;
  if (!(s->thrs = calloc(n, sizeof *s->thrs))) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  for (size_t i = 0; i < s->nin; i++) {
    if (s->inputs[i].kind != SI_THRUST) continue;
    sim_thr *th = &s->thrs[s->nthr++];
    th->input = i;
    size_t k = 0;
    const cJSON *node = sim__spec_item(spec, "thrusters", s->unames[i], &k);
    spec_path p;
    spec__path_init(&p, "thrusters");
    spec__path_index(&p, k);
    static const double zero[3] = {0, 0, 0};
    double mis[3];
    titop_status st = spec__num_field(spec, node, "thrust_max", 0.0, &p, &th->fmax);
    if (st >= 0) st = spec__num_field(spec, node, "min_on_time", 0.0, &p, &th->tmin);
    if (st >= 0) st = spec__num_field(spec, node, "min_impulse_bit", 0.0, &p, &th->mib);
    if (st >= 0) st = spec__num_field(spec, node, "delay", 0.0, &p, &th->delay);
    if (st >= 0) st = spec__vec_field(spec, node, "misalignment", 3, zero, &p, mis);
    if (st < 0) return titop__err_wrap(st, "titop_sim_new");
    if (!(th->fmax >= 0.0) || !(th->tmin >= 0.0) || !(th->mib >= 0.0))
      return spec__fail(spec, &p, TITOP_E_SPEC, "thrust_max, min_on_time and min_impulse_bit must be >= 0");
    if (!(th->delay >= 0.0) || !isfinite(th->delay)) return spec__fail(spec, &p, TITOP_E_SPEC, "delay: must be >= 0 s");
    if (!isfinite(mis[0]) || !isfinite(mis[1]) || !isfinite(mis[2]))
      return spec__fail(spec, &p, TITOP_E_SPEC, "misalignment: not finite");
    th->pwm = th->fmax > 0.0;
    /* the misaligned direction: Rodrigues about a / |a| by |a| */
    double a = sqrt(mis[0] * mis[0] + mis[1] * mis[1] + mis[2] * mis[2]), r[9];
    memcpy(th->dir0, s->inputs[i].dir, sizeof th->dir0);
    memcpy(th->dirm, th->dir0, sizeof th->dirm);
    if (a > 0.0) {
      double e[3] = {mis[0] / a, mis[1] / a, mis[2] / a}, *d = th->dir0;
      sim__rot_axis(e, a, r);
      for (int c = 0; c < 3; c++) th->dirm[c] = r[c] * d[0] + r[c + 3] * d[1] + r[c + 6] * d[2];
    }
  }
  return TITOP_OK;
}

/* kappa(t) of a thruster's current schedule (t >= ta). Inside a run the phase (open or closed) is
 * that of the current sub-step's midpoint, so that a sub-step ending at t_b sees the open valve at
 * its last stage (the left limit) and the next one the closed valve. */
static double factor(const titop_sim *s, const sim_thr *th, double t) {
  double tau = s->pwm_tau, tm = isnan(s->seg_mid) ? t : s->seg_mid;
  if (tm < th->tb) return tau > 0.0 ? 1.0 - (1.0 - th->ka) * exp(-(t - th->ta) / tau) : 1.0;
  double kb = th->tb > th->ta ? (tau > 0.0 ? 1.0 - (1.0 - th->ka) * exp(-(th->tb - th->ta) / tau) : 1.0) : th->ka;
  return tau > 0.0 ? kb * exp(-(t - th->tb) / tau) : 0.0;
}

/* The delay acts (the spec gives one and the effect is on). */
static int delayed(const titop_sim *s, const sim_thr *th) {
  return th->delay > 0.0 && (s->effects & TITOP_SIM_EFFECT_THRUSTER_ERRORS);
}

/* One thruster's modulation period [t, t + period) for the command u (eq. [sim-thr-pwm]). */
static void schedule(const titop_sim *s, sim_thr *th, double t, double period, double u) {
  double ka = factor(s, th, t), ton = fmax(0.0, fmin(1.0, u / th->fmax)) * period;
  if (s->pwm_quantum > 0.0) ton = fmin(period, floor(ton / s->pwm_quantum + 0.5) * s->pwm_quantum);
  if (ton < th->tmin * (1.0 - LIMIT_TOL) || th->fmax * ton < th->mib * (1.0 - LIMIT_TOL)) ton = 0.0;
  th->ka = ka;
  th->ta = t;
  th->tb = t + ton;
}

/* A new modulation period at t for the thrusters without a delay, from the held commands. */
void sim__thr_schedule(titop_sim *s, double t, double period) {
  for (size_t i = 0; i < s->nthr; i++) {
    sim_thr *th = &s->thrs[i];
    if (th->pwm && !delayed(s, th)) schedule(s, th, t, period, s->u[th->input]);
  }
}

/* The delayed thrusters at the step starting at t [sim-thr-err]: keep the held command (and whether a
 * period starts) in the ring, take the command of t - delay and, when a period started then, the
 * period it asked for. 1 when a command or a schedule changed (CVODE restarts). */
int sim__thr_delay_step(titop_sim *s, double t, double period, int start) {
  int changed = 0;
  double tol = EDGE_TOL * s->step;
  for (size_t i = 0; i < s->nthr; i++) {
    sim_thr *th = &s->thrs[i];
    if (!delayed(s, th) || !th->rcap) continue;
    if (!th->rn || t > th->ring[(th->r0 + th->rn - 1) % th->rcap].t + tol) {
      if (th->rn == th->rcap) { /* full (cannot happen after sim__thr_prepare): the oldest goes */
        th->r0 = (th->r0 + 1) % th->rcap;
        th->rn--;
      }
      sim_cmd *c = &th->ring[(th->r0 + th->rn++) % th->rcap];
      c->t = t;
      c->u = s->u[th->input];
      c->start = start;
    }
    double tq = t - th->delay;
    while (th->rn >= 2 && th->ring[(th->r0 + 1) % th->rcap].t <= tq + tol) { /* older than needed */
      th->r0 = (th->r0 + 1) % th->rcap;
      th->rn--;
    }
    const sim_cmd *c = &th->ring[th->r0];
    double ud = c->t <= tq + tol ? c->u : 0.0; /* nothing was commanded before the first step kept */
    changed |= ud != th->ud;
    th->ud = ud;
    if (th->pwm && fabs(c->t - tq) <= tol && c->start) {
      schedule(s, th, t, period, c->u);
      changed = 1;
    }
  }
  return changed;
}

/* The rings must hold delay / step + 1 commands, and the delay be a whole number of steps: checked and
 * grown (oldest first) before each run, when the step may have changed. */
titop_status sim__thr_prepare(titop_sim *s) {
  for (size_t i = 0; i < s->nthr; i++) {
    sim_thr *th = &s->thrs[i];
    if (!(th->delay > 0.0)) continue;
    double r = th->delay / s->step, k = floor(r + 0.5);
    if (fabs(r - k) > EDGE_TOL * fmax(1.0, k) || k > 1e8)
      return titop__err_set(TITOP_E_ARG, "titop_sim_run", "thruster '%s': delay %g s is not a whole number of steps of %g s",
                            s->unames[th->input], th->delay, s->step);
    size_t cap = (size_t)k + 3;
    if (cap <= th->rcap) continue;
    sim_cmd *n = malloc(cap * sizeof *n);
    if (!n) return titop__err_set(TITOP_E_NOMEM, "titop_sim_run", "out of memory for the delay of thruster '%s'", s->unames[th->input]);
    for (size_t j = 0; j < th->rn; j++) n[j] = th->ring[(th->r0 + j) % th->rcap];
    free(th->ring);
    th->ring = n;
    th->rcap = cap;
    th->r0 = 0;
  }
  return TITOP_OK;
}

/* The direction in force: misaligned with the effect on (the run and the linearisation alike). */
void sim__thr_effects(titop_sim *s) {
  int on = (s->effects & TITOP_SIM_EFFECT_THRUSTER_ERRORS) != 0;
  for (size_t i = 0; i < s->nthr; i++) memcpy(s->inputs[s->thrs[i].input].dir, on ? s->thrs[i].dirm : s->thrs[i].dir0, 3 * sizeof(double));
}

void sim__thr_free(titop_sim *s) {
  for (size_t i = 0; i < s->nthr; i++) free(s->thrs[i].ring);
  free(s->thrs);
}

/* The thrust at t (N): F_max kappa(t) when modulated, else the command itself (of t - delay). */
double sim__thr_force(const titop_sim *s, const sim_thr *th, double t, double u) {
  if (s->linearizing) return u; /* the mean thrust */
  if (delayed(s, th)) u = th->ud;
  if (!th->pwm || !(s->effects & TITOP_SIM_EFFECT_THRUSTER_PWM)) return u;
  return th->fmax * factor(s, th, t);
}

/* The first valve edge strictly inside (t0, t1), or t1. */
double sim__thr_next_edge(const titop_sim *s, double t0, double t1) {
  double e = t1, tol = EDGE_TOL * (t1 - t0);
  if (!(s->effects & TITOP_SIM_EFFECT_THRUSTER_PWM)) return t1;
  for (size_t i = 0; i < s->nthr; i++) {
    const sim_thr *th = &s->thrs[i];
    if (th->pwm && th->tb > t0 + tol && th->tb < e - tol) e = th->tb;
  }
  return e;
}
