/* sim_run.c -- the simulation object (titop/sim.h): life cycle, settings, the run loop with
 * the controller's zero-order hold, fixed-step RK4, the recorded histories, and the
 * numerical linearisation (docs/simulator.md sections 5-6).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "io/spec_internal.h"
#include "sim_internal.h"

/* ---- algorithmic constants ---------------------------------------------------------------------
 * DEFAULT_STEP   RK4 step when the spec gives no simulation.step (s): dt <= T_min / 100 for modes
 *                up to 16 Hz (simulation.md I).
 * GRID_TOL       relative tolerance for a period to be a whole number of steps.
 * RK4_LIMIT      w dt below which classical RK4 is stable for an undamped mode of w rad/s (the
 *                stability region meets the imaginary axis at 2 sqrt(2) = 2.83).
 * LIN_POS        relative perturbation of a position in the central differences (simulation.md H.2):
 *                truncation O(h^2) = 1e-10, round-off eps |f| / h.
 * LIN_VEL        relative perturbation of a speed or a command: the equations are exactly quadratic
 *                in the speeds and linear in the commands, so central differences are exact for any
 *                step, and a large one keeps the round-off of the large terms (spinning rotors,
 *                eps Omega^2 I_w) small.                                                          */
#define DEFAULT_STEP 1e-3
#define RK4_LIMIT 2.8
#define GRID_TOL 1e-9
#define LIN_POS 1e-5
#define LIN_VEL 1e-3

/* ---- helpers ----------------------------------------------------------------------------------- */

/* Failures of the run's helpers are reported under the public function's name. */
#define RUN_FAIL(code, ...) return titop__err_set((code), "titop_sim_run", __VA_ARGS__)

static void free_names(char **v, size_t n) {
  if (!v) return;
  for (size_t i = 0; i < n; i++) free(v[i]);
  free(v);
}

/* Restart the step count at the current time (a new step or controller phase); what was done at
 * this very time (controller call, record) stays done. */
static void rebase(titop_sim *s) {
  s->last_ctl = s->last_ctl == (long)s->kstep ? 0 : -1;
  s->last_rec = s->last_rec == (long)s->kstep ? 0 : -1;
  s->last_pwm = s->last_pwm == (long)s->kstep ? 0 : -1;
  s->t0 = s->t;
  s->kstep = 0;
}

static void clear_history(titop_sim *s) {
  s->nsamp = 0;
  s->last_rec = -1;
  s->last_ctl = -1;
  s->last_pwm = -1;
}

/* Steps of length s->step in dt, or 0 when dt is not a whole number of steps. */
static size_t steps_in(const titop_sim *s, double dt) {
  double r = dt / s->step, k = floor(r + 0.5);
  if (k < 1.0 || fabs(r - k) > GRID_TOL * k) return 0;
  return (size_t)k;
}

static titop_status record(titop_sim *s) {
  if (s->nsamp == s->scap) {
    size_t cap = s->scap ? 2 * s->scap : 256, nu = s->nin ? s->nin : 1, ny = s->nout ? s->nout : 1;
    double *t = realloc(s->ht, cap * sizeof *t);
    if (t) s->ht = t;
    double *x = t ? realloc(s->hx, cap * s->nx * sizeof *x) : NULL;
    if (x) s->hx = x;
    double *u = x ? realloc(s->hu, cap * nu * sizeof *u) : NULL;
    if (u) s->hu = u;
    double *y = u ? realloc(s->hy, cap * ny * sizeof *y) : NULL;
    if (y) s->hy = y;
    if (!y) RUN_FAIL(TITOP_E_NOMEM, "out of memory for %zu samples", cap);
    s->scap = cap;
  }
  size_t k = s->nsamp;
  s->ht[k] = s->t;
  memcpy(s->hx + k * s->nx, s->x, s->nx * sizeof *s->x);
  memcpy(s->hu + k * s->nin, s->u, s->nin * sizeof *s->u);
  sim__outputs(s, s->t, s->x, s->hy + k * s->nout);
  sim__sensor_apply(s, s->hy + k * s->nout); /* the held measurements */
  s->nsamp++;
  return TITOP_OK;
}

/* The controller at the current time: u = fn(t, y), checked finite. */
static titop_status control(titop_sim *s) {
  sim__outputs(s, s->t, s->x, s->y);
  sim__sensor_apply(s, s->y);
  memcpy(s->xt, s->u, s->nin * sizeof *s->u); /* the held commands, kept if the controller fails */
  titop__err_reset();
  titop_status st = s->ctl(s->ctl_user, s->t, s->nout, s->y, s->nin, s->xt);
  if (st < 0) {
    if (!titop_errmsg()[0]) RUN_FAIL(st, "the controller returned %s at t = %.9g", titop_status_name(st), s->t);
    return titop__err_wrap(st, "titop_sim_run");
  }
  for (size_t i = 0; i < s->nin; i++)
    if (!isfinite(s->xt[i]))
      RUN_FAIL(TITOP_E_NONFINITE, "the controller returned %g for input '%s' at t = %.9g", s->xt[i], s->unames[i], s->t);
  memcpy(s->u, s->xt, s->nin * sizeof *s->u);
  return TITOP_OK;
}

/* Sensor samples due now (sim_sensor.c), from the ideal outputs. */
static void sense(titop_sim *s) {
  sim__fgs_expose(s); /* the FGS exposures integrate the LOS at every step (sim_optics.c) */
  if (!s->nsens || !sim__sensor_due(s, s->t)) return;
  sim__outputs(s, s->t, s->x, s->y);
  sim__sensor_sample(s, s->t, s->y);
}

/* Sensors, controller, thruster modulation and record at step index k, each once. */
static titop_status sample(titop_sim *s, size_t kctl, size_t krec, size_t kpwm) {
  titop_status st;
  long k = (long)s->kstep;
  sense(s);
  if (s->ctl && kctl && s->kstep % kctl == 0 && s->last_ctl != k) {
    s->last_ctl = k;
    if ((st = control(s)) < 0) return st;
  }
  if (s->nthr && sim__thr_delay_step(s, s->t, (double)kpwm * s->step, kpwm && s->kstep % kpwm == 0)) s->thr_jump = 1;
  if (s->nthr && kpwm && s->kstep % kpwm == 0 && s->last_pwm != k) {
    s->last_pwm = k;
    sim__thr_schedule(s, s->t, (double)kpwm * s->step);
  }
  if (krec && s->kstep % krec == 0 && s->last_rec != k) {
    s->last_rec = k;
    if ((st = record(s)) < 0) return st;
  }
  return TITOP_OK;
}

titop_status sim__check_state(const titop_sim *s, const double *x, double t) {
  for (size_t i = 0; i < s->nx; i++)
    if (!isfinite(x[i])) RUN_FAIL(TITOP_E_NONFINITE, "state '%s' is %g at t = %.9g", s->xnames[i], x[i], t);
  return TITOP_OK;
}

/* One classical RK4 step of length h from (t, x), commands held (eq. (S7)). */
static titop_status rk4_step(titop_sim *s, double t, double h) {
  size_t nx = s->nx;
  titop_status st;
  if ((st = sim__deriv(s, t, s->x, s->u, s->k1)) < 0) return st;
  for (size_t i = 0; i < nx; i++) s->xt[i] = s->x[i] + 0.5 * h * s->k1[i];
  if ((st = sim__check_state(s, s->xt, t + 0.5 * h)) < 0 || (st = sim__deriv(s, t + 0.5 * h, s->xt, s->u, s->k2)) < 0) return st;
  for (size_t i = 0; i < nx; i++) s->xt[i] = s->x[i] + 0.5 * h * s->k2[i];
  if ((st = sim__check_state(s, s->xt, t + 0.5 * h)) < 0 || (st = sim__deriv(s, t + 0.5 * h, s->xt, s->u, s->k3)) < 0) return st;
  for (size_t i = 0; i < nx; i++) s->xt[i] = s->x[i] + h * s->k3[i];
  if ((st = sim__check_state(s, s->xt, t + h)) < 0 || (st = sim__deriv(s, t + h, s->xt, s->u, s->k4)) < 0) return st;
  for (size_t i = 0; i < nx; i++) s->xt[i] = s->x[i] + h / 6.0 * (s->k1[i] + 2.0 * s->k2[i] + 2.0 * s->k3[i] + s->k4[i]);
  if ((st = sim__check_state(s, s->xt, t + h)) < 0) return st;
  memcpy(s->x, s->xt, nx * sizeof *s->x);
  return TITOP_OK;
}

/* The fixed step must keep RK4 stable for the fastest mode: w_max from the linearised model at the
 * state of the first run (its eigenvalues, titop_ss_damp), kept for the later runs. */
static titop_status rk4_stable(titop_sim *s) {
  if (s->wmax < 0.0) {
    titop_ss *g = NULL;
    double *wn = NULL;
    size_t n = 0;
    s->wmax = 0.0;
    if (titop_sim_linearize(s, &g) >= 0 && titop__calloc(s->nx, sizeof *wn, &wn) >= 0 && titop_ss_damp(g, &n, wn, NULL) >= 0)
      for (size_t i = 0; i < n; i++) s->wmax = fmax(s->wmax, wn[i]);
    titop_ss_free(g);
    free(wn);
    titop__err_reset();
  }
  if (s->wmax * s->step > RK4_LIMIT)
    RUN_FAIL(TITOP_E_ARG, "RK4 step %g s is unstable: the fastest mode is %.4g rad/s, the step must be < %.3g s "
             "(titop_sim_set_method)", s->step, s->wmax, RK4_LIMIT / s->wmax);
  return TITOP_OK;
}

/* ---- life cycle -------------------------------------------------------------------------------- */

void titop_sim_free(titop_sim *s) {
  if (!s) return;
  sim__cvode_free(s);
  sim__exp_free(s);
  for (size_t i = 0; i < s->nlink; i++) {
    free(s->links[i].L);
    free(s->links[i].mphi);
  }
  free(s->links);
  sim__optics_free(s);
  free(s->dofs);
  free(s->isos);
  free(s->inputs);
  free(s->outputs);
  free_names(s->xnames, s->nx);
  free_names(s->unames, s->nin);
  free_names(s->ynames, s->nout);
  free(s->root_name);
  free(s->x);
  free(s->u);
  free(s->M);
  free(s->rhs);
  free(s->tau);
  free(s->acc);
  free(s->k1);
  free(s->k2);
  free(s->k3);
  free(s->k4);
  free(s->xt);
  free(s->y);
  free(s->lend);
  free(s->desc);
  free(s->lam);
  free(s->ht);
  free(s->hx);
  free(s->hu);
  free(s->hy);
  sim__wheel_free(s);
  sim__thr_free(s);
  sim__sensor_free(s);
  sim__sadm_free(s);
  free(s->ueff);
  free(s->xs);
  free(s);
}

titop_status titop_sim_new(const titop_spec *spec, size_t n, const char *const *names, const double *values,
                           titop_sim **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!spec) TITOP_FAIL(TITOP_E_NULL, "spec is NULL");
  if (n && (!names || !values)) TITOP_FAIL(TITOP_E_NULL, "%s is NULL with n = %zu", names ? "values" : "names", n);
  titop_status st = TITOP_OK, warn = TITOP_OK;
  for (size_t i = 0; i < n; i++) {
    if (!names[i]) TITOP_FAIL(TITOP_E_NULL, "names[%zu] is NULL", i);
    long ip = spec__find_param(spec, names[i]);
    if (ip < 0) TITOP_FAIL(TITOP_E_UNKNOWN_NAME, "names[%zu]: '%s' is not a parameter of the spec", i, names[i]);
    if (!isfinite(values[i])) TITOP_FAIL(TITOP_E_NONFINITE, "values[%zu] (%s) is %g", i, names[i], values[i]);
    if (values[i] < spec->params[ip]->lo || values[i] > spec->params[ip]->hi) warn = TITOP_W_OUTOFRANGE;
  }
  titop_sim *s = NULL;
  if ((st = titop__calloc(1, sizeof *s, &s)) < 0) return st;
  st = sim__build(s, spec, n, names, values);
  size_t nn = s->n, nx = s->nx;
  if (st >= 0) st = titop__calloc(nn * nn, sizeof *s->M, &s->M);
  if (st >= 0) st = titop__calloc(nn, sizeof *s->rhs, &s->rhs);
  if (st >= 0) st = titop__calloc(nn, sizeof *s->tau, &s->tau);
  if (st >= 0) st = titop__calloc(nn, sizeof *s->acc, &s->acc);
  if (st >= 0) st = titop__calloc(nx, sizeof *s->k1, &s->k1);
  if (st >= 0) st = titop__calloc(nx, sizeof *s->k2, &s->k2);
  if (st >= 0) st = titop__calloc(nx, sizeof *s->k3, &s->k3);
  if (st >= 0) st = titop__calloc(nx, sizeof *s->k4, &s->k4);
  if (st >= 0) st = titop__calloc(nx > s->nin ? nx : s->nin, sizeof *s->xt, &s->xt);
  if (st >= 0) st = titop__calloc(s->nout ? s->nout : 1, sizeof *s->y, &s->y);
  if (st >= 0) st = titop__calloc(s->nlink, sizeof *s->lend, &s->lend);
  if (st >= 0) st = titop__calloc(s->nlink, sizeof *s->desc, &s->desc);
  if (st >= 0) st = titop__calloc(s->nin ? s->nin : 1, sizeof *s->ueff, &s->ueff);
  if (st >= 0) st = titop__calloc(nx, sizeof *s->xs, &s->xs);
  if (st >= 0) st = titop__calloc(nn, sizeof *s->lam, &s->lam);
  if (st >= 0) { /* subtree ends: parents precede their children */
    for (size_t i = 0; i < s->nlink; i++) s->lend[i] = i + 1;
    for (size_t i = s->nlink; i-- > 1;)
      if (s->lend[i] > s->lend[s->links[i].parent]) s->lend[s->links[i].parent] = s->lend[i];
  }
  size_t *lastd = NULL;
  if (st >= 0 && (st = titop__calloc(s->nlink, sizeof *lastd, &lastd)) >= 0 && sim__dof_tree(s, s->lam, lastd) < 0)
    st = titop__err_set(TITOP_E_MISUSE, __func__, "internal: the dofs are not in link order");
  free(lastd);
  if (st < 0) {
    titop_sim_free(s);
    return titop__err_wrap(st, __func__);
  }
  s->method = TITOP_SIM_RK4;
  s->step = DEFAULT_STEP;
  const cJSON *sim = spec__field(spec->root, "simulation"), *stp = sim ? spec__field(sim, "step") : NULL;
  if (stp) { /* a number or a constant expression */
    spec_path p;
    double v = 0.0;
    spec__path_init(&p, "simulation");
    spec__path_key(&p, "step");
    if (spec__num(spec, stp, &p, &v) >= 0 && v > 0.0) s->step = v;
    titop__err_reset();
  }
  s->rtol = 1e-10;
  s->atol = 1e-12;
  s->wmax = -1.0;
  s->seg_mid = NAN;
  clear_history(s);
  /* the mass matrix at rest must be positive definite (a massless free root is not) */
  if ((st = sim__deriv(s, 0.0, s->x, s->u, s->k1)) < 0) {
    titop_sim_free(s);
    return titop__err_wrap(st, __func__);
  }
  *out = s;
  return warn;
}

/* ---- configuration ------------------------------------------------------------------------------ */

titop_status titop_sim_set_method(titop_sim *s, titop_sim_method method, double step, double rtol, double atol) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  if (method != TITOP_SIM_RK4 && method != TITOP_SIM_CVODE && method != TITOP_SIM_EXPRK4) TITOP_FAIL(TITOP_E_ARG, "method: unknown (%d)", (int)method);
  if (!isfinite(step)) TITOP_FAIL(TITOP_E_NONFINITE, "step is %g", step);
  if (!(step > 0.0)) TITOP_FAIL(TITOP_E_ARG, "step = %g must be > 0", step);
  if (method == TITOP_SIM_CVODE) {
    if (!isfinite(rtol) || !isfinite(atol)) TITOP_FAIL(TITOP_E_NONFINITE, "rtol, atol = %g, %g", rtol, atol);
    if (!(rtol > 0.0) || !(atol > 0.0)) TITOP_FAIL(TITOP_E_ARG, "rtol = %g, atol = %g must be > 0", rtol, atol);
    s->rtol = rtol;
    s->atol = atol;
  }
  rebase(s);
  s->method = method;
  s->step = step;
  sim__cvode_free(s);
  sim__exp_reset(s);
  return TITOP_OK;
}

titop_status titop_sim_set_controller(titop_sim *s, titop_sim_controller_fn fn, void *user, double rate) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  if (!fn) {
    s->ctl = NULL;
    return TITOP_OK;
  }
  if (!isfinite(rate)) TITOP_FAIL(TITOP_E_NONFINITE, "rate is %g", rate);
  if (!(rate > 0.0)) TITOP_FAIL(TITOP_E_ARG, "rate = %g Hz must be > 0", rate);
  if (!steps_in(s, 1.0 / rate))
    TITOP_FAIL(TITOP_E_ARG, "rate = %g Hz: the period %g s is not a whole number of steps of %g s", rate, 1.0 / rate, s->step);
  rebase(s);
  s->ctl = fn;
  s->ctl_user = user;
  s->ctl_period = 1.0 / rate;
  s->last_ctl = -1; /* first call at the current time */
  return TITOP_OK;
}

titop_status titop_sim_set_input(titop_sim *s, const char *name, double value) {
  TITOP_ENTER();
  size_t i;
  titop_status st = titop_sim_find(s, TITOP_CHAN_INPUT, name, &i);
  if (st < 0) return st;
  if (!isfinite(value)) TITOP_FAIL(TITOP_E_NONFINITE, "input '%s': value %g", name, value);
  s->u[i] = value;
  return TITOP_OK;
}

titop_status titop_sim_set_record_interval(titop_sim *s, double dt) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  if (!isfinite(dt)) TITOP_FAIL(TITOP_E_NONFINITE, "dt is %g", dt);
  if (!(dt > 0.0) || !steps_in(s, dt)) TITOP_FAIL(TITOP_E_ARG, "dt = %g s must be a whole number (>= 1) of steps of %g s", dt, s->step);
  rebase(s);
  s->rec_dt = dt;
  return TITOP_OK;
}

titop_status titop_sim_set_state(titop_sim *s, size_t n, const double *x) {
  TITOP_ENTER();
  if (!s || !x) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", s ? "x" : "sim");
  if (n != s->nx) TITOP_FAIL(TITOP_E_DIM, "n = %zu, the simulation has %zu states", n, s->nx);
  titop_status st = sim__check_state(s, x, s->t);
  if (st < 0) return st;
  double qn = sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
  if (!(qn > 0.0)) TITOP_FAIL(TITOP_E_ARG, "x[3..6]: the quaternion is zero");
  memcpy(s->x, x, n * sizeof *x);
  for (int k = 3; k < 7; k++) s->x[k] /= qn;
  s->t0 = s->t;
  s->kstep = 0;
  clear_history(s);
  sim__cvode_free(s);
  sim__exp_reset(s); /* linearised again at the new state */
  return TITOP_OK;
}

titop_status titop_sim_get_state(const titop_sim *s, size_t n, double *x) {
  TITOP_ENTER();
  if (!s || !x) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", s ? "x" : "sim");
  if (n != s->nx) TITOP_FAIL(TITOP_E_DIM, "n = %zu, the simulation has %zu states", n, s->nx);
  memcpy(x, s->x, n * sizeof *x);
  return TITOP_OK;
}

/* ---- operations ---------------------------------------------------------------------------------- */

titop_status titop_sim_deriv(titop_sim *s, double t, const double *x, const double *u, double *dx) {
  TITOP_ENTER();
  if (!s || !x || !dx) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !s ? "sim" : !x ? "x" : "dx");
  titop_status st = sim__check_state(s, x, t);
  if (st < 0) return st;
  if (u)
    for (size_t i = 0; i < s->nin; i++)
      if (!isfinite(u[i])) TITOP_FAIL(TITOP_E_NONFINITE, "u[%zu] ('%s') is %g", i, s->unames[i], u[i]);
  return sim__deriv(s, t, x, u ? u : s->u, dx);
}

titop_status titop_sim_outputs(titop_sim *s, double t, const double *x, double *y) {
  TITOP_ENTER();
  if (!s || !x || !y) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !s ? "sim" : !x ? "x" : "y");
  sim__outputs(s, t, x, y);
  return TITOP_OK;
}

titop_status titop_sim_invariants(titop_sim *s, double t, const double *x, double inv[8]) {
  TITOP_ENTER();
  if (!s || !x || !inv) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !s ? "sim" : !x ? "x" : "inv");
  sim__invariants(s, t, x, inv);
  return TITOP_OK;
}

titop_status titop_sim_run(titop_sim *s, double duration) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  if (!isfinite(duration)) TITOP_FAIL(TITOP_E_NONFINITE, "duration is %g", duration);
  if (duration < 0.0) TITOP_FAIL(TITOP_E_ARG, "duration = %g must be >= 0", duration);
  size_t nsteps = duration == 0.0 ? 0 : steps_in(s, duration);
  if (duration > 0.0 && !nsteps)
    TITOP_FAIL(TITOP_E_ARG, "duration = %g s is not a whole number of steps of %g s", duration, s->step);
  size_t kctl = s->ctl ? steps_in(s, s->ctl_period) : 0;
  size_t krec = s->rec_dt > 0.0 ? steps_in(s, s->rec_dt) : (s->method == TITOP_SIM_CVODE && kctl ? kctl : 1);
  if (s->ctl && !kctl) /* the step changed after the controller was set */
    TITOP_FAIL(TITOP_E_ARG, "the controller period %g s is not a whole number of steps of %g s", s->ctl_period, s->step);
  if (!krec) TITOP_FAIL(TITOP_E_ARG, "the record interval %g s is not a whole number of steps of %g s", s->rec_dt, s->step);
  size_t kpwm = s->pwm_period > 0.0 ? steps_in(s, s->pwm_period) : kctl ? kctl : 1;
  if (!kpwm) TITOP_FAIL(TITOP_E_ARG, "the PWM period %g s is not a whole number of steps of %g s", s->pwm_period, s->step);
  titop_status st = TITOP_OK;
  if (s->method == TITOP_SIM_RK4 && nsteps && (st = rk4_stable(s)) < 0) return st;
  if ((st = sim__sensor_prepare(s)) < 0 || (st = sim__thr_prepare(s)) < 0) return st;
  int reinit = 1;
  for (size_t k = 0; k < nsteps; k++) {
    long before = s->last_ctl, pbefore = s->last_pwm;
    if ((st = sample(s, kctl, krec, kpwm)) < 0) break;
    double t = s->t, tend = s->t0 + (double)(s->kstep + 1) * s->step;
    if (s->last_ctl != before || s->last_pwm != pbefore || s->thr_jump) reinit = 1; /* the commands jumped: restart CVODE */
    s->thr_jump = 0;
    int split = 0;
    while (t < tend) { /* sub-steps ended by the thrusters' valve closings (events, sim_thr.c) */
      double te = sim__thr_next_edge(s, t, tend);
      if (te < tend && !split++) memcpy(s->xs, s->x, s->nx * sizeof *s->x);
      s->seg_mid = 0.5 * (t + te);
      if (s->method == TITOP_SIM_RK4) {
        st = rk4_step(s, t, te - t);
      } else if (s->method == TITOP_SIM_EXPRK4) {
        st = sim__exp_step(s, t, te - t);
      } else {
        s->t = t;
        st = sim__cvode_advance(s, te, reinit);
        reinit = te < tend;
      }
      if (st < 0) break;
      if (sim__optics_stop(s, s->x)) reinit = 1; /* an FSM on its stop: the state jumped */
      t = te;
    }
    s->seg_mid = NAN;
    s->t = s->t0 + (double)s->kstep * s->step;
    if (st < 0 && split) memcpy(s->x, s->xs, s->nx * sizeof *s->x); /* the last good sample's state */
    if (st < 0) return st;
    s->kstep++;
    s->t = s->t0 + (double)s->kstep * s->step;
  }
  if (st < 0) return st;
  return sample(s, kctl, krec, kpwm);
}

/* ---- queries ----------------------------------------------------------------------------------------- */

titop_status titop_sim_dims(const titop_sim *s, size_t *nx, size_t *nu, size_t *ny) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  if (nx) *nx = s->nx;
  if (nu) *nu = s->nin;
  if (ny) *ny = s->nout;
  return TITOP_OK;
}

double titop_sim_time(const titop_sim *s) { return s ? s->t : NAN; }

const char *titop_sim_get_name(const titop_sim *s, titop_chan kind, size_t i) {
  if (!s) return NULL;
  if (kind == TITOP_CHAN_STATE) return i < s->nx ? s->xnames[i] : NULL;
  if (kind == TITOP_CHAN_INPUT) return i < s->nin ? s->unames[i] : NULL;
  if (kind == TITOP_CHAN_OUTPUT) return i < s->nout ? s->ynames[i] : NULL;
  return NULL;
}

titop_status titop_sim_find(const titop_sim *s, titop_chan kind, const char *name, size_t *index) {
  TITOP_ENTER();
  if (!s || !name || !index) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !s ? "sim" : !name ? "name" : "index");
  size_t n = kind == TITOP_CHAN_STATE ? s->nx : kind == TITOP_CHAN_INPUT ? s->nin : kind == TITOP_CHAN_OUTPUT ? s->nout : 0;
  for (size_t i = 0; i < n; i++)
    if (strcmp(titop_sim_get_name(s, kind, i), name) == 0) {
      *index = i;
      return TITOP_OK;
    }
  TITOP_FAIL(TITOP_E_UNKNOWN_NAME, "no %s named '%s'",
             kind == TITOP_CHAN_STATE ? "state" : kind == TITOP_CHAN_INPUT ? "input" : "output", name);
}

titop_status titop_sim_history(const titop_sim *s, titop_sim_series series, const double **data, size_t *nrow,
                               size_t *nsamples) {
  TITOP_ENTER();
  if (!s || !data || !nrow || !nsamples) TITOP_FAIL(TITOP_E_NULL, "sim, data, nrow and nsamples must not be NULL");
  switch (series) {
    case TITOP_SIM_TIME: *data = s->ht; *nrow = 1; break;
    case TITOP_SIM_STATES: *data = s->hx; *nrow = s->nx; break;
    case TITOP_SIM_OUTPUTS: *data = s->hy; *nrow = s->nout; break;
    case TITOP_SIM_INPUTS: *data = s->hu; *nrow = s->nin; break;
    default: TITOP_FAIL(TITOP_E_ARG, "series: unknown (%d)", (int)series);
  }
  *nsamples = s->nsamp;
  return TITOP_OK;
}

/* ---- linearisation ------------------------------------------------------------------------------------ */

/* Minimal coordinates z = [r; th; qd; v; ud] (nz = nx - 1) to the state x about x0:
 * q = q0 (x) [cos(|th|/2); sin(|th|/2) th/|th|]. */
static void z_to_x(const titop_sim *s, const double *x0, const double *z, double *x) {
  memcpy(x, z, 3 * sizeof *x);
  double th = sqrt(z[3] * z[3] + z[4] * z[4] + z[5] * z[5]), c = cos(0.5 * th), sn = th > 0.0 ? sin(0.5 * th) / th : 0.5;
  double d[4] = {c, sn * z[3], sn * z[4], sn * z[5]}, *q = x + 3;
  const double *p = x0 + 3;
  q[0] = p[0] * d[0] - p[1] * d[1] - p[2] * d[2] - p[3] * d[3];
  q[1] = p[0] * d[1] + p[1] * d[0] + p[2] * d[3] - p[3] * d[2];
  q[2] = p[0] * d[2] - p[1] * d[3] + p[2] * d[0] + p[3] * d[1];
  q[3] = p[0] * d[3] + p[1] * d[2] - p[2] * d[1] + p[3] * d[0];
  memcpy(x + 7, z + 6, (s->nx - 7) * sizeof *x); /* q_d, V_0, u_d and the FSM states */
}

/* dz/dt from dx/dt at x: th' = 2 vec(q^* (x) q') (the body rate at th = 0). */
static void dx_to_dz(const titop_sim *s, const double *x, const double *dx, double *dz) {
  const double *q = x + 3, *dq = dx + 3;
  memcpy(dz, dx, 3 * sizeof *dz);
  dz[3] = 2.0 * (q[0] * dq[1] - q[1] * dq[0] - q[2] * dq[3] + q[3] * dq[2]);
  dz[4] = 2.0 * (q[0] * dq[2] + q[1] * dq[3] - q[2] * dq[0] - q[3] * dq[1]);
  dz[5] = 2.0 * (q[0] * dq[3] - q[1] * dq[2] + q[2] * dq[1] - q[3] * dq[0]);
  memcpy(dz + 6, dx + 7, (s->nx - 7) * sizeof *dz);
}

titop_status titop_sim_linearize(titop_sim *s, titop_ss **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  size_t nx = s->nx, nz = nx - 1, nu = s->nin, nd = s->ndof, nl = 2 * s->nopt, ny = nz + 6 + nl;
  double *lp = NULL, *lm = NULL; /* the LOS at the perturbed points (section 11) */
  double *z0 = NULL, *z = NULL, *x = NULL, *dx = NULL, *dzp = NULL, *dzm = NULL, *a = NULL, *b = NULL, *c = NULL,
         *d = NULL, *u = NULL;
  titop_ss *g = NULL;
  titop_status st = TITOP_OK;
  TITOP_TRY(titop__calloc(nz, sizeof *z0, &z0));
  TITOP_TRY(titop__calloc(nz, sizeof *z, &z));
  TITOP_TRY(titop__calloc(nx, sizeof *x, &x));
  TITOP_TRY(titop__calloc(nx, sizeof *dx, &dx));
  TITOP_TRY(titop__calloc(nz, sizeof *dzp, &dzp));
  TITOP_TRY(titop__calloc(nz, sizeof *dzm, &dzm));
  TITOP_TRY(titop__calloc(nz * nz, sizeof *a, &a));
  TITOP_TRY(titop__calloc(nz * (nu ? nu : 1), sizeof *b, &b));
  TITOP_TRY(titop__calloc(ny * nz, sizeof *c, &c));
  TITOP_TRY(titop__calloc(ny * (nu ? nu : 1), sizeof *d, &d));
  TITOP_TRY(titop__calloc(nu ? nu : 1, sizeof *u, &u));
  TITOP_TRY(titop__calloc(nl ? nl : 1, sizeof *lp, &lp));
  TITOP_TRY(titop__calloc(nl ? nl : 1, sizeof *lm, &lm));
  memcpy(z0, s->x, 3 * sizeof *z0);
  memcpy(z0 + 6, s->x + 7, (nx - 7) * sizeof *z0);
  for (size_t j = 0; j < nz + nu; j++) {
    double h;
    for (int sg = 0; sg < 2; sg++) {
      memcpy(z, z0, nz * sizeof *z);
      memcpy(u, s->u, nu * sizeof *u);
      if (j < nz) {
        h = (j < 6 + nd ? LIN_POS : LIN_VEL) * fmax(1.0, fabs(z0[j]));
        z[j] += sg ? -h : h;
      } else {
        h = LIN_VEL * fmax(1.0, fabs(u[j - nz]));
        u[j - nz] += sg ? -h : h;
      }
      z_to_x(s, s->x, z, x);
      s->linearizing = 1;
      st = sim__deriv(s, s->t, x, u, dx);
      s->linearizing = 0;
      TITOP_TRY(st);
      dx_to_dz(s, x, dx, sg ? dzm : dzp);
      if (nl) sim__optics_eval(s, s->t, x, u, sg ? lm : lp);
    }
    double *col = j < nz ? a + nz * j : b + nz * (j - nz), *row = j < nz ? c + ny * j : d + ny * (j - nz);
    for (size_t i = 0; i < nz; i++) col[i] = (dzp[i] - dzm[i]) / (2.0 * h);
    for (size_t i = 0; i < nl; i++) row[nz + 6 + i] = (lp[i] - lm[i]) / (2.0 * h);
  }
  for (size_t i = 0; i < nz; i++) c[i + ny * i] = 1.0;
  for (size_t r = 0; r < 6; r++) { /* the root's acceleration: the rows of its speeds */
    size_t ir = 6 + nd + r;
    for (size_t j = 0; j < nz; j++) c[nz + r + ny * j] = a[ir + nz * j];
    for (size_t j = 0; j < nu; j++) d[nz + r + ny * j] = b[ir + nz * j];
  }
  TITOP_TRY(titop_ss_new(nz, nu, ny, a, b, c, d, &g));
  static const char *const th[3] = {"thx", "thy", "thz"}, *const acc[6] = {"ax", "ay", "az", "alx", "aly", "alz"};
  char buf[512];
  for (size_t i = 0; i < nz; i++) {
    const char *nm = i < 3 ? s->xnames[i] : i < 6 ? NULL : s->xnames[i + 1];
    if (!nm) {
      snprintf(buf, sizeof buf, "%s.%s", s->root_name, th[i - 3]);
      nm = buf;
    }
    TITOP_TRY(titop_ss_set_name(g, TITOP_CHAN_STATE, i, nm));
    TITOP_TRY(titop_ss_set_name(g, TITOP_CHAN_OUTPUT, i, nm));
  }
  for (size_t r = 0; r < 6; r++) {
    snprintf(buf, sizeof buf, "%s.P.%s", s->root_name, acc[r]);
    TITOP_TRY(titop_ss_set_name(g, TITOP_CHAN_OUTPUT, nz + r, buf));
  }
  for (size_t k = 0; k < s->nopt; k++)
    for (size_t q = 0; q < 2; q++) TITOP_TRY(titop_ss_set_name(g, TITOP_CHAN_OUTPUT, nz + 6 + 2 * k + q, s->ynames[s->opt[k].y0 + q]));
  for (size_t j = 0; j < nu; j++) TITOP_TRY(titop_ss_set_name(g, TITOP_CHAN_INPUT, j, s->unames[j]));
  *out = g;
  g = NULL;
done:
  titop_ss_free(g);
  free(z0);
  free(z);
  free(x);
  free(dx);
  free(dzp);
  free(dzm);
  free(a);
  free(b);
  free(c);
  free(d);
  free(u);
  free(lp);
  free(lm);
  return st;
}

/* ---- non-ideal effects (docs/simulator.md section 10) ------------------------------------------------ */

titop_status titop_sim_set_effects(titop_sim *s, unsigned mask) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  if (mask & ~TITOP_SIM_EFFECT_ALL) TITOP_FAIL(TITOP_E_ARG, "mask = 0x%x has bits outside TITOP_SIM_EFFECT_ALL (0x%x)", mask, TITOP_SIM_EFFECT_ALL);
  s->effects = mask;
  sim__wheel_effects(s);
  sim__thr_effects(s);
  sim__cvode_free(s); /* the right-hand side changed */
  sim__exp_reset(s);
  return TITOP_OK;
}

titop_status titop_sim_get_effects(const titop_sim *s, unsigned *mask) {
  TITOP_ENTER();
  if (!s || !mask) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", s ? "mask" : "sim");
  *mask = s->effects;
  return TITOP_OK;
}

titop_status titop_sim_set_seed(titop_sim *s, uint64_t seed) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  s->seed = seed;
  sim__sensor_reset(s);
  return TITOP_OK;
}

titop_status titop_sim_set_pwm(titop_sim *s, double period, double quantum, double tau) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  if (!isfinite(period) || !isfinite(quantum) || !isfinite(tau))
    TITOP_FAIL(TITOP_E_NONFINITE, "period, quantum, tau = %g, %g, %g", period, quantum, tau);
  if (period < 0.0 || quantum < 0.0 || tau < 0.0)
    TITOP_FAIL(TITOP_E_ARG, "%s = %g must be >= 0", period < 0.0 ? "period" : quantum < 0.0 ? "quantum" : "tau",
               period < 0.0 ? period : quantum < 0.0 ? quantum : tau);
  if (period > 0.0 && !steps_in(s, period))
    TITOP_FAIL(TITOP_E_ARG, "period = %g s is not a whole number of steps of %g s", period, s->step);
  s->pwm_period = period;
  s->pwm_quantum = quantum;
  s->pwm_tau = tau;
  return TITOP_OK;
}

titop_status titop_sim_set_sun(titop_sim *s, const double dir[3]) {
  TITOP_ENTER();
  if (!s || !dir) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", s ? "dir" : "sim");
  if (!isfinite(dir[0]) || !isfinite(dir[1]) || !isfinite(dir[2]))
    TITOP_FAIL(TITOP_E_NONFINITE, "dir = [%g %g %g]", dir[0], dir[1], dir[2]);
  if (dir[0] == 0.0 && dir[1] == 0.0 && dir[2] == 0.0) TITOP_FAIL(TITOP_E_ARG, "dir is the zero vector");
  memcpy(s->sun, dir, 3 * sizeof *dir);
  return TITOP_OK;
}

titop_status titop_sim_env_wrench(titop_sim *s, double t, const double *x, double f[6]) {
  TITOP_ENTER();
  if (!s || !x || !f) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !s ? "sim" : !x ? "x" : "f");
  sim__kinematics(s, t, x);
  sim__env_wrench(s, t, x, f);
  return TITOP_OK;
}
