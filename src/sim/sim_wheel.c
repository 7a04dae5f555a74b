/* sim_wheel.c -- reaction-wheel non-idealities (docs/simulator.md section 10.3): torque and
 * speed saturation of the motor, Coulomb + viscous + Stribeck friction and friction spikes,
 * static and dynamic imbalance, and the empirical harmonic disturbances.
 *
 *   T_m = sat(u, torque_max), and 0 when |Omega| >= speed_max with u Omega > 0   [sim-rw-sat]
 *   f(Omega) = sqrt(2 e) (T_st - T_c) exp(-(Omega/beta)^2 / 2) Omega / (beta sqrt 2)
 *              + T_c tanh(10 Omega / beta) + c_v Omega                         [sim-rw-fric]
 *   (beta = 0: T_c tanh(Omega / OMEGA_EPS) + c_v Omega); the rotor's generalised force is T_m - f.
 *   Imbalance: the rotor's centre of mass at d = U_s / m along the rotor-fixed transverse axis e1,
 *   and the product of inertia U_d between e1 and the spin axis u (I_rotor += U_d (u e1^T + e1 u^T))
 *                                                                                [sim-rw-imb]
 *
 * The friction is the smooth form of Basilisk's reactionWheelStateEffector Stribeck branch,
 * applied at every speed (its hump of height T_st - T_c peaks at Omega = beta, its tanh is the
 * regularised Coulomb sign; simulation.md A.3, D.2), acting between rotor and housing (an internal
 * torque: the angular momentum is unchanged by it). The imbalance is the "fully coupled" model
 * (Basilisk JitterFullyCoupled, simulation.md D.1 rule 3): the wheel's mass m moves off the axis
 * with the rotor angle phi, a state, so the radial force m d Omega^2 = U_s Omega^2 and the
 * rocking torque U_d Omega^2 rotate with phi at the wheel speed, come out of the Newton-Euler
 * equations with their gyroscopic and reaction terms, and energy and momentum are conserved.
 *
 * Friction spikes [sim-rw-spike]: a pulse of torque A_j opposing the relative rotation while the
 * rotor angle is in [a_j, a_j + 2 pi w_j) modulo 2 pi (a bearing or cage defect met once per
 * revolution): the mean drag per revolution is A_j w_j. Harmonics [sim-rw-harm] (Masterson, Miller
 * and Grogan, J. Sound Vib. 249(3), 2002; simulation.md D.1 rules 1-2, Basilisk JitterSimple): the
 * empirical forces and rocking torques
 *   F = sum_i C_i Omega^2 e(h_i phi + p_i),  M = sum_i D_i Omega^2 e(h_i phi + p_i),
 *   e(a) = cos(a) e1 + sin(a) (u x e1)  (radial, turning with the wheel at h_i Omega)
 * applied to the housing at the wheel centre as an external wrench (the measured disturbance of a
 * wheel on a dynamometer: it does not conserve momentum, hence its own effect bit).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "io/spec_internal.h"
#include "sim_internal.h"

/* ---- algorithmic constants -------------------------------------------------------------------
 * OMEGA_EPS  width of the tanh regularising the Coulomb sign when the spec gives no Stribeck
 *            speed (rad/s): the friction is linear below it (Basilisk's linear zone, 1e-4 rad/s,
 *            would make the rotor equation stiff: T_c / (OMEGA_EPS I_w) is its rate, 1/s).      */
#define OMEGA_EPS 1e-2
#define TWO_PI 6.283185307179586

static titop_status rd(const titop_spec *spec, const cJSON *o, const char *key, spec_path *p, double *v) {
  titop_status st = spec__num_field(spec, o, key, 0.0, p, v);
  if (st < 0) return titop__err_wrap(st, "titop_sim_new");
  if (!isfinite(*v) || *v < 0.0) return spec__fail(spec, p, TITOP_E_SPEC, "%s: must be >= 0 (%g)", key, *v);
  return TITOP_OK;
}

/* friction.spikes [{amplitude, width, angle}] */
static titop_status read_spikes(const titop_spec *spec, sim_wheel *w, const cJSON *arr, spec_path *p) {
  int n = cJSON_IsArray(arr) ? cJSON_GetArraySize(arr) : 0;
  if (n <= 0) return TITOP_OK;
  if (!(w->spk = calloc((size_t)n, sizeof *w->spk))) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  size_t l = spec__path_key(p, "friction");
  spec__path_key(p, "spikes");
  titop_status st = TITOP_OK;
  for (int i = 0; i < n && st >= 0; i++) {
    const cJSON *o = cJSON_GetArrayItem(arr, i);
    sim_spike *k = &w->spk[w->nsp++];
    size_t l2 = spec__path_index(p, (size_t)i);
    st = rd(spec, o, "amplitude", p, &k->amp);
    if (st >= 0) st = rd(spec, o, "width", p, &k->width);
    if (st >= 0) st = spec__num_field(spec, o, "angle", 0.0, p, &k->a0);
    if (st >= 0 && !(k->width > 0.0 && k->width <= 1.0))
      st = spec__fail(spec, p, TITOP_E_SPEC, "width: a fraction of a revolution in (0, 1] (%g)", k->width);
    if (st >= 0 && !isfinite(k->a0)) st = spec__fail(spec, p, TITOP_E_SPEC, "angle: not finite");
    spec__path_pop(p, l2);
  }
  spec__path_pop(p, l);
  return st < 0 ? titop__err_wrap(st, "titop_sim_new") : TITOP_OK;
}

/* imbalance.harmonics [{order, force, torque, phase}] */
static titop_status read_harmonics(const titop_spec *spec, sim_wheel *w, const cJSON *arr, spec_path *p) {
  int n = cJSON_IsArray(arr) ? cJSON_GetArraySize(arr) : 0;
  if (n <= 0) return TITOP_OK;
  if (!(w->harm = calloc((size_t)n, sizeof *w->harm))) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  size_t l = spec__path_key(p, "imbalance");
  spec__path_key(p, "harmonics");
  titop_status st = TITOP_OK;
  for (int i = 0; i < n && st >= 0; i++) {
    const cJSON *o = cJSON_GetArrayItem(arr, i);
    sim_harm *h = &w->harm[w->nh++];
    size_t l2 = spec__path_index(p, (size_t)i);
    st = rd(spec, o, "order", p, &h->h);
    if (st >= 0) st = rd(spec, o, "force", p, &h->cf);
    if (st >= 0) st = rd(spec, o, "torque", p, &h->ct);
    if (st >= 0) st = spec__num_field(spec, o, "phase", 0.0, p, &h->ph);
    if (st >= 0 && !(h->h > 0.0)) st = spec__fail(spec, p, TITOP_E_SPEC, "order: must be > 0 (%g)", h->h);
    if (st >= 0 && !isfinite(h->ph)) st = spec__fail(spec, p, TITOP_E_SPEC, "phase: not finite");
    spec__path_pop(p, l2);
  }
  spec__path_pop(p, l);
  return st < 0 ? titop__err_wrap(st, "titop_sim_new") : TITOP_OK;
}

titop_status sim__wheel_add(titop_sim *s, const titop_spec *spec, size_t body, size_t rotor, size_t dof, double mass) {
  sim_wheel *nw = realloc(s->wheels, (s->nwheel + 1) * sizeof *nw);
  if (!nw) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  s->wheels = nw;
  sim_wheel *w = &s->wheels[s->nwheel];
  memset(w, 0, sizeof *w);
  w->dof = dof;
  w->rotor = rotor;
  w->input = SIZE_MAX;
  const cJSON *node = spec->bodies[body].node, *fr = spec__field(node, "friction"), *im = spec__field(node, "imbalance");
  spec_path p;
  spec__path_init(&p, "bodies");
  spec__path_index(&p, body);
  titop_status st = rd(spec, node, "torque_max", &p, &w->tmax);
  if (st >= 0) st = rd(spec, node, "speed_max", &p, &w->smax);
  size_t l = spec__path_key(&p, "friction");
  if (st >= 0) st = rd(spec, fr, "coulomb", &p, &w->tc);
  if (st >= 0) st = rd(spec, fr, "viscous", &p, &w->cv);
  if (st >= 0) st = rd(spec, fr, "stribeck_speed", &p, &w->beta);
  if (st >= 0) st = rd(spec, fr, "breakaway", &p, &w->tst);
  spec__path_pop(&p, l);
  l = spec__path_key(&p, "imbalance");
  if (st >= 0) st = rd(spec, im, "static", &p, &w->us);
  if (st >= 0) st = rd(spec, im, "dynamic", &p, &w->ud);
  spec__path_pop(&p, l);
  if (st < 0) return st;
  if ((st = read_spikes(spec, w, spec__field(fr, "spikes"), &p)) < 0 ||
      (st = read_harmonics(spec, w, spec__field(im, "harmonics"), &p)) < 0) { /* not counted yet: freed here */
    free(w->spk);
    free(w->harm);
    return st;
  }
  /* e1: the housing's x (or y, when the spin axis is near x) made normal to u */
  const double *u = s->links[rotor].axis;
  double ref[3] = {fabs(u[0]) < 0.9 ? 1.0 : 0.0, fabs(u[0]) < 0.9 ? 0.0 : 1.0, 0.0}, ru = ref[0] * u[0] + ref[1] * u[1];
  double nn = 0.0;
  for (int a = 0; a < 3; a++) {
    w->e1[a] = ref[a] - ru * u[a];
    nn += w->e1[a] * w->e1[a];
  }
  for (int a = 0; a < 3; a++) w->e1[a] /= sqrt(nn);
  /* the increment of the rotor's spatial inertia at its origin (the wheel centre): mass m moved
   * by c = d e1 (first moment m [-c]x = -U_s [e1]x, m (|c|^2 1 - c c^T)) and the product U_d */
  if (mass > 0.0 && (w->us > 0.0 || w->ud > 0.0)) {
    const double *e = w->e1;
    double ex[9] = {0, e[2], -e[1], -e[2], 0, e[0], e[1], -e[0], 0}, d2 = w->us * w->us / mass;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        w->dI[a + 6 * (b + 3)] = -w->us * ex[a + 3 * b];
        w->dI[(a + 3) + 6 * b] = -w->us * ex[b + 3 * a];
        w->dI[(a + 3) + 6 * (b + 3)] = d2 * ((a == b) - e[a] * e[b]) + w->ud * (u[a] * e[b] + e[a] * u[b]);
      }
  }
  s->dofs[dof].wheel1 = ++s->nwheel;
  return TITOP_OK;
}

/* The rotors' spatial inertia with or without the imbalance (TITOP_SIM_EFFECT_WHEEL_IMBALANCE). */
void sim__wheel_effects(titop_sim *s) {
  int on = (s->effects & TITOP_SIM_EFFECT_WHEEL_IMBALANCE) != 0;
  for (size_t i = 0; i < s->nwheel; i++) {
    sim_link *r = &s->links[s->wheels[i].rotor];
    for (int k = 0; k < 36; k++) r->Isp[k] = r->Isp0[k] + (on ? s->wheels[i].dI[k] : 0.0);
  }
}

void sim__wheel_free(titop_sim *s) {
  for (size_t i = 0; i < s->nwheel; i++) {
    free(s->wheels[i].harm);
    free(s->wheels[i].spk);
  }
  free(s->wheels);
}

/* The harmonics' wrench on each housing at the rotor angle phi and speed Omega of x (eq.
 * [sim-rw-harm]), into w->fh; 1 when any acts. Kinematics must be current (the rotor's joint point). */
int sim__wheel_disturbance(titop_sim *s, const double *x) {
  int any = 0;
  if (!(s->effects & TITOP_SIM_EFFECT_WHEEL_HARMONICS)) return 0;
  for (size_t i = 0; i < s->nwheel; i++) {
    sim_wheel *w = &s->wheels[i];
    if (!w->nh) continue;
    const sim_link *r = &s->links[w->rotor];
    const double *u = r->axis, *e1 = w->e1, *pt = r->pt;
    double phi = x[7 + w->dof], om = x[13 + s->ndof + w->dof], o2 = om * om, e2[3], F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
    e2[0] = u[1] * e1[2] - u[2] * e1[1];
    e2[1] = u[2] * e1[0] - u[0] * e1[2];
    e2[2] = u[0] * e1[1] - u[1] * e1[0];
    for (size_t j = 0; j < w->nh; j++) {
      const sim_harm *h = &w->harm[j];
      double a = h->h * phi + h->ph, c = cos(a), sn = sin(a);
      for (int k = 0; k < 3; k++) {
        double e = c * e1[k] + sn * e2[k];
        F[k] += h->cf * o2 * e;
        M[k] += h->ct * o2 * e;
      }
    }
    /* the rotor's axis and e1 are in the housing's coordinates (R0 = I); moved to its origin: M + pt x F */
    w->fh[0] = F[0];
    w->fh[1] = F[1];
    w->fh[2] = F[2];
    w->fh[3] = M[0] + pt[1] * F[2] - pt[2] * F[1];
    w->fh[4] = M[1] + pt[2] * F[0] - pt[0] * F[2];
    w->fh[5] = M[2] + pt[0] * F[1] - pt[1] * F[0];
    any = 1;
  }
  return any;
}

/* The generalised force on the rotor: the motor torque u limited, minus the friction at Omega and
 * the spikes met at the rotor angle phi. */
double sim__wheel_torque(const titop_sim *s, const sim_wheel *w, double u, double phi, double om) {
  double t = u;
  if (s->effects & TITOP_SIM_EFFECT_WHEEL_LIMITS) {
    if (w->tmax > 0.0) t = fmax(-w->tmax, fmin(w->tmax, t));
    if (w->smax > 0.0 && fabs(om) >= w->smax && t * om > 0.0) t = 0.0;
  }
  if (s->effects & TITOP_SIM_EFFECT_WHEEL_FRICTION) {
    double f = w->cv * om;
    if (w->beta > 0.0) {
      double r = om / w->beta;
      f += w->tc * tanh(10.0 * r);
      if (w->tst > w->tc) f += sqrt(2.0 * 2.718281828459045) * (w->tst - w->tc) * exp(-0.5 * r * r) * r / sqrt(2.0);
    } else {
      f += w->tc * tanh(om / OMEGA_EPS);
    }
    for (size_t j = 0; j < w->nsp; j++) { /* the pulse while (phi - a) mod 2 pi < 2 pi width */
      const sim_spike *k = &w->spk[j];
      double a = fmod(phi - k->a0, TWO_PI);
      if (a < 0.0) a += TWO_PI;
      if (a < TWO_PI * k->width) f += k->amp * tanh(om / OMEGA_EPS);
    }
    t -= f;
  }
  return t;
}
