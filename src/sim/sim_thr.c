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
    titop_status st = spec__num_field(spec, node, "thrust_max", 0.0, &p, &th->fmax);
    if (st >= 0) st = spec__num_field(spec, node, "min_on_time", 0.0, &p, &th->tmin);
    if (st >= 0) st = spec__num_field(spec, node, "min_impulse_bit", 0.0, &p, &th->mib);
    if (st < 0) return titop__err_wrap(st, "titop_sim_new");
    if (!(th->fmax >= 0.0) || !(th->tmin >= 0.0) || !(th->mib >= 0.0))
      return spec__fail(spec, &p, TITOP_E_SPEC, "thrust_max, min_on_time and min_impulse_bit must be >= 0");
    th->pwm = th->fmax > 0.0;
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

/* A new modulation period [t, t + period): on-times from the held commands (eq. [sim-thr-pwm]). */
void sim__thr_schedule(titop_sim *s, double t, double period) {
  for (size_t i = 0; i < s->nthr; i++) {
    sim_thr *th = &s->thrs[i];
    if (!th->pwm) continue;
    double ka = factor(s, th, t), ton = fmax(0.0, fmin(1.0, s->u[th->input] / th->fmax)) * period;
    if (s->pwm_quantum > 0.0) ton = fmin(period, floor(ton / s->pwm_quantum + 0.5) * s->pwm_quantum);
    if (ton < th->tmin * (1.0 - LIMIT_TOL) || th->fmax * ton < th->mib * (1.0 - LIMIT_TOL)) ton = 0.0;
    th->ka = ka;
    th->ta = t;
    th->tb = t + ton;
  }
}

/* The thrust at t (N): F_max kappa(t) when modulated, else the command itself. */
double sim__thr_force(const titop_sim *s, const sim_thr *th, double t, double u) {
  if (!th->pwm || !(s->effects & TITOP_SIM_EFFECT_THRUSTER_PWM) || s->linearizing) return u; /* the mean thrust */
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
