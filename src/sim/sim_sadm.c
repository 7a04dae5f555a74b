/* sim_sadm.c -- the solar-array drive mechanism as a stepper motor (docs/simulator.md section 10.5):
 * the motor follows a commanded rate profile, the array follows the motor through the joint's gear
 * stiffness and damping, and the microstepping adds a harmonic torque ripple.
 *
 *   theta_c(t) = int_0^t r(s) ds,  r(t) = rate before the first profile time, r_i from t_i on
 *   tau = -k (theta - theta_ref - theta_c(t)) - c (theta' - r(t))
 *         + A sum_k sin(2 pi k theta_c(t) / delta),  delta = step_angle / microsteps      [sim-sadm]
 *
 * so the ripple's frequencies are k r / delta = k r N M / (2 pi) (N = 2 pi / step_angle steps per
 * revolution of the output, M microsteps per step): the microstep frequency and its harmonics,
 * whose amplitude is the spec's disturbance_amplitude A (Tiryaki et al., stepper SADM jitter; the
 * harmonic model of titop.md's joint disturbance input). The joint's spring -k (theta - theta_ref)
 * and damper -c theta' are those of sim_dyn.c's applied forces; this file adds the commanded terms
 * k theta_c(t) + c r(t) and the ripple. The motor is position-controlled (its microsteps are not
 * resolved: the ripple stands for them) and the reaction of the motor's own inertia to the rate steps
 * is neglected; the torque is internal between the array and its parent (angular momentum is kept).
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "io/spec_internal.h"
#include "sim_internal.h"

#define TWO_PI 6.283185307179586

/* A number of the joint object, 0 when absent. */
static titop_status jnum(const titop_spec *spec, const cJSON *jn, const char *key, spec_path *p, double *v) {
  titop_status st = spec__num_field(spec, jn, key, 0.0, p, v);
  if (st < 0) return titop__err_wrap(st, "titop_sim_new");
  if (!isfinite(*v)) return spec__fail(spec, p, TITOP_E_SPEC, "%s: not finite", key);
  return TITOP_OK;
}

/* joint.profile [[t, rate], ...]: times increasing, >= 0. */
static titop_status read_profile(const titop_spec *spec, const cJSON *pr, spec_path *p, sim_sadm *a) {
  int n = cJSON_IsArray(pr) ? cJSON_GetArraySize(pr) : 0;
  if (n <= 0) return TITOP_OK;
  if (!(a->ts = malloc((size_t)n * sizeof *a->ts)) || !(a->rs = malloc((size_t)n * sizeof *a->rs)))
    TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  size_t l = spec__path_key(p, "profile");
  titop_status st = TITOP_OK;
  for (int i = 0; i < n && st >= 0; i++) {
    const cJSON *row = cJSON_GetArrayItem(pr, i);
    size_t l2 = spec__path_index(p, (size_t)i);
    for (int j = 0; j < 2 && st >= 0; j++) {
      size_t l3 = spec__path_index(p, (size_t)j);
      st = spec__num(spec, cJSON_GetArrayItem(row, j), p, j ? &a->rs[i] : &a->ts[i]);
      spec__path_pop(p, l3);
    }
    if (st < 0) st = titop__err_wrap(st, "titop_sim_new");
    else if (!isfinite(a->ts[i]) || !isfinite(a->rs[i])) st = spec__fail(spec, p, TITOP_E_SPEC, "not finite");
    else if (a->ts[i] < 0.0 || (i > 0 && !(a->ts[i] > a->ts[i - 1])))
      st = spec__fail(spec, p, TITOP_E_SPEC, "the times must be >= 0 and increasing (%g)", a->ts[i]);
    spec__path_pop(p, l2);
    a->nseg = (size_t)i + 1;
  }
  spec__path_pop(p, l);
  return st;
}

titop_status sim__sadm_add(titop_sim *s, const titop_spec *spec, size_t body, size_t dof) {
  const cJSON *jn = spec__field(spec->bodies[body].node, "joint");
  if (!jn || (!spec__field(jn, "rate") && !spec__field(jn, "profile") && !spec__field(jn, "step_angle"))) return TITOP_OK;
  sim_sadm *na = realloc(s->sadms, (s->nsadm + 1) * sizeof *na);
  if (!na) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  s->sadms = na;
  sim_sadm *a = &s->sadms[s->nsadm++];
  memset(a, 0, sizeof *a);
  a->dof = dof;
  spec_path p;
  spec__path_init(&p, "bodies");
  spec__path_index(&p, body);
  spec__path_key(&p, "joint");
  double step = 0.0, micro = 0.0;
  titop_status st = jnum(spec, jn, "rate", &p, &a->r0);
  if (st >= 0) st = jnum(spec, jn, "step_angle", &p, &step);
  if (st >= 0) st = jnum(spec, jn, "microsteps", &p, &micro);
  if (st >= 0) st = jnum(spec, jn, "disturbance_amplitude", &p, &a->amp);
  if (st >= 0) st = read_profile(spec, spec__field(jn, "profile"), &p, a);
  if (st < 0) return st;
  if (step < 0.0) return spec__fail(spec, &p, TITOP_E_SPEC, "step_angle: must be > 0 (%g)", step);
  if (spec__field(jn, "microsteps") && micro < 1.0)
    return spec__fail(spec, &p, TITOP_E_SPEC, "microsteps: must be >= 1 (%g)", micro);
  a->delta = step / (micro >= 1.0 ? micro : 1.0);
  const cJSON *hs = spec__field(jn, "harmonics");
  int nh = !hs ? 1 : cJSON_IsArray(hs) ? cJSON_GetArraySize(hs) : 1;
  if (nh > 0 && !(a->h = malloc((size_t)nh * sizeof *a->h))) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  size_t l = spec__path_key(&p, "harmonics");
  for (int i = 0; i < nh && st >= 0; i++) {
    const cJSON *h = !hs ? NULL : cJSON_IsArray(hs) ? cJSON_GetArrayItem(hs, i) : hs;
    size_t l2 = cJSON_IsArray(hs) ? spec__path_index(&p, (size_t)i) : 0;
    a->h[i] = 1.0; /* the microstep frequency itself by default */
    if (h && (st = spec__num(spec, h, &p, &a->h[i])) < 0) st = titop__err_wrap(st, "titop_sim_new");
    else if (!(a->h[i] > 0.0) || !isfinite(a->h[i])) st = spec__fail(spec, &p, TITOP_E_SPEC, "must be > 0 (%g)", a->h[i]);
    if (cJSON_IsArray(hs)) spec__path_pop(&p, l2);
    a->nh = (size_t)i + 1;
  }
  spec__path_pop(&p, l);
  return st;
}

void sim__sadm_free(titop_sim *s) {
  for (size_t i = 0; i < s->nsadm; i++) {
    free(s->sadms[i].ts);
    free(s->sadms[i].rs);
    free(s->sadms[i].h);
  }
  free(s->sadms);
}

/* The commanded angle theta_c(t) and rate r(t) of the profile (piecewise-constant rate). */
static void command(const sim_sadm *a, double t, double *th, double *r) {
  double acc = 0.0, t0 = 0.0, rate = a->r0;
  for (size_t i = 0; i < a->nseg && a->ts[i] <= t; i++) {
    acc += rate * (a->ts[i] - t0);
    t0 = a->ts[i];
    rate = a->rs[i];
  }
  *th = acc + rate * (t - t0);
  *r = rate;
}

/* The generalised force the drive adds on its joint at t: k theta_c + c r + ripple (eq. [sim-sadm]). */
double sim__sadm_torque(const titop_sim *s, const sim_sadm *a, double t) {
  if (!(s->effects & TITOP_SIM_EFFECT_SADM)) return 0.0;
  const sim_dof *df = &s->dofs[a->dof];
  double th, r, tau;
  command(a, t, &th, &r);
  tau = df->k * th + df->c * r;
  if (a->delta > 0.0 && a->amp != 0.0)
    for (size_t k = 0; k < a->nh; k++) tau += a->amp * sin(TWO_PI * a->h[k] * th / a->delta);
  return tau;
}
