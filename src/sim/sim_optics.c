/* sim_optics.c -- the line of sight, the fast steering mirror and the fine guidance sensor in
 * the nonlinear simulator (docs/simulator.md section 11).
 *
 * LOS [sim-los]: the pointing reference is the telescope frame T at rest with the root
 * quaternion at identity, A0 (T -> inertial): the target is A0's +z. With A_T the current
 * orientation of T (the frame port's, rot_F^T), b = A0^T A_T e_z the boresight in the reference
 * and its angles b = Rx(thx) Ry(thy) e_z = (sin thy, -sin thx cos thy, cos thx cos thy):
 *     thx = atan2(-b_y, b_z),  thy = atan2(b_x, sqrt(b_y^2 + b_z^2))       (11.1)
 * (a rotation phi about x gives thx = phi at any angle, about y thy = phi up to 90 deg: the LFT's
 * small angles and sign, optics.md [optics-inv-rot]), to which the optics add the elastic part
 * and the FSM:
 *     theta = (11.1) + sum_{ports p != frame} K_p [t_p; phi_p] + G a        (11.2)
 * K_p the port columns of titop_optics_los_gain, G titop_optics_fsm_gain (the very matrices of
 * the LFT), [t_p; phi_p] the small motion of port p relative to T in the port's frame:
 *     R = rot_p^T A_T^T A_p = I + [phi_p]x,  t_p = rot_p^T (A_T^T (o_p - o_T) - c_p)
 * (phi_p from the skew part of R, exact to first order). By the rigid invariance of the optics
 * (sum_e S_e tau_{V_e O} = S_FRAME, optics.md [optics-inv-rot]) the linearisation of (11.2) is
 * the LFT's K [x_C1; ...] + G a at every configuration.
 *
 * FSM [sim-fsm]: per axis a'' = wn^2 (u - a) - 2 zeta wn a' (unit DC gain), the mirror angle
 * stopped at +-range: at the stop and pushed outward it stays (a' = a'' = 0), and after each
 * step an angle beyond the stop is put on it with its outward rate removed (an inelastic stop).
 * Without fsm_dynamics the FSM is static, a = u, as in the LFT.
 *
 * FGS [sim-fgs]: the sample at t_k is the mean of the LOS over [t_k - T_exp, t_k] (trapezoidal
 * on the step grid: exact for a LOS linear in time), plus bias and NEA noise from the sensor's
 * Philox stream (sim_sensor.c's conventions), valid when the LOS stayed in the square field
 * |thx|, |thy| <= fov over the exposure.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "io/spec_internal.h"
#include "sim_internal.h"

/* ---- algorithmic constants -------------------------------------------------------------------
 * TIME_TOL  relative tolerance on times: a grid time within TIME_TOL steps of an exposure
 *           start is at it; an exposure up to (1 + TIME_TOL) / rate is the sample period.     */
#define TIME_TOL 1e-6

static void mm3(const double a[9], const double b[9], double c[9]) { /* c = a b */
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) c[i + 3 * j] = a[i] * b[3 * j] + a[i + 3] * b[1 + 3 * j] + a[i + 6] * b[2 + 3 * j];
}
static void mtm3(const double a[9], const double b[9], double c[9]) { /* c = a^T b */
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) c[i + 3 * j] = a[3 * i] * b[3 * j] + a[1 + 3 * i] * b[1 + 3 * j] + a[2 + 3 * i] * b[2 + 3 * j];
}
static void mmt3(const double a[9], const double b[9], double c[9]) { /* c = a b^T */
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) c[i + 3 * j] = a[i] * b[j] + a[i + 3] * b[j + 3] + a[i + 6] * b[j + 6];
}
static void mv3(const double a[9], const double x[3], double y[3]) {
  for (int i = 0; i < 3; i++) y[i] = a[i] * x[0] + a[i + 3] * x[1] + a[i + 6] * x[2];
}
static void mtv3(const double a[9], const double x[3], double y[3]) {
  for (int i = 0; i < 3; i++) y[i] = a[3 * i] * x[0] + a[3 * i + 1] * x[1] + a[3 * i + 2] * x[2];
}

/* ---- telescopes ------------------------------------------------------------------------------ */

/* One or two numbers (tip, tilt) of field `key`; 0 when absent. */
static titop_status pair(const titop_spec *spec, const cJSON *o, const char *key, spec_path *p, double v[2]) {
  const cJSON *n = spec__field(o, key);
  v[0] = v[1] = 0.0;
  if (!n) return TITOP_OK;
  size_t l = spec__path_key(p, key);
  titop_status st = TITOP_OK;
  int cnt = cJSON_IsArray(n) ? cJSON_GetArraySize(n) : 0;
  if (cJSON_IsArray(n) && cnt != 1 && cnt != 2) {
    st = spec__fail(spec, p, TITOP_E_SPEC, "expected 1 or 2 values (tip, tilt), got %d", cnt);
  } else {
    for (int i = 0; i < (cnt ? cnt : 1) && st >= 0; i++) {
      size_t l2 = cnt ? spec__path_index(p, (size_t)i) : 0;
      st = spec__num(spec, cnt ? cJSON_GetArrayItem(n, i) : n, p, &v[i]);
      if (cnt) spec__path_pop(p, l2);
    }
    if (cnt != 2) v[1] = v[0];
    if (st >= 0 && !(v[0] > 0.0 && v[1] > 0.0 && isfinite(v[0]) && isfinite(v[1])))
      st = spec__fail(spec, p, TITOP_E_SPEC, "must be > 0 and finite (rad)");
  }
  spec__path_pop(p, l);
  return st < 0 ? titop__err_wrap(st, "titop_sim_new") : TITOP_OK;
}

/* A positive finite number field of o (required: the schema says so). */
static titop_status positive(const titop_spec *spec, const cJSON *o, const char *key, int zero_ok, spec_path *p,
                             double *v) {
  titop_status st = spec__num_field(spec, o, key, 0.0, p, v);
  if (st < 0) return titop__err_wrap(st, "titop_sim_new");
  if (!isfinite(*v) || *v < 0.0 || (!zero_ok && *v == 0.0)) {
    size_t l = spec__path_key(p, key);
    st = spec__fail(spec, p, TITOP_E_SPEC, "must be %s and finite, got %g", zero_ok ? ">= 0" : "> 0", *v);
    spec__path_pop(p, l);
    return titop__err_wrap(st, "titop_sim_new");
  }
  return TITOP_OK;
}

titop_status sim__optics_add(titop_sim *s, const titop_spec *spec, size_t k, const size_t *link, const double *pt,
                             double *const *phi) {
  sim_optics *no = realloc(s->opt, (s->nopt + 1) * sizeof *no);
  if (!no) {
    for (int q = 0; q < TITOP_OPTICS_NELEM; q++) free(phi[q]);
    TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  }
  s->opt = no;
  sim_optics *o = &s->opt[s->nopt++];
  memset(o, 0, sizeof *o);
  memcpy(o->phi, phi, sizeof o->phi);
  o->x0 = SIZE_MAX;
  const spec_optics *t = &spec->optics[k];
  titop_optics_mount m[TITOP_OPTICS_NELEM];
  for (int e = 0; e < TITOP_OPTICS_NELEM; e++) { /* the mounts of titop_optics_los_gain, as spec_optics.c sets them */
    m[e].port = t->channel[e];
    m[e].point = t->channel[e] ? t->point + 3 * e : NULL;
    m[e].rot = t->channel[e] ? t->rot + 9 * e : NULL;
    if (!t->channel[e]) continue;
    size_t q = o->nport++; /* the slot order of titop_optics_los_gain's columns */
    if (e == TITOP_OPTICS_FRAME) o->frame = q;
    o->link[q] = link[q];
    memcpy(o->pt + 3 * q, pt + 3 * q, 3 * sizeof *pt);
    memcpy(o->rot + 9 * q, t->rot + 9 * e, 9 * sizeof *o->rot);
    memcpy(o->cpt + 3 * q, t->point + 3 * e, 3 * sizeof *o->cpt);
  }
  size_t np = 0;
  titop_status st = titop_optics_los_gain(t->optics, m, o->K, NULL, &np); /* succeeded when the spec was read */
  if (st >= 0) st = titop_optics_fsm_gain(t->optics, o->G);
  if (st < 0) return titop__err_wrap(st, "titop_sim_new");
  const cJSON *node = cJSON_GetArrayItem(spec__field(spec->root, "optics"), (int)k), *fd = spec__field(node, "fsm_dynamics");
  if (!fd) return TITOP_OK;
  spec_path p;
  spec__path_init(&p, "optics");
  spec__path_index(&p, k);
  spec__path_key(&p, "fsm_dynamics");
  double f;
  if ((st = positive(spec, fd, "frequency", 0, &p, &f)) < 0 || (st = positive(spec, fd, "damping", 1, &p, &o->zeta)) < 0 ||
      (st = pair(spec, fd, "range", &p, o->range)) < 0)
    return st;
  o->wn = 2.0 * 3.14159265358979323846 * f;
  o->x0 = 0; /* placed by make_names */
  s->nfsm++;
  return TITOP_OK;
}

void sim__optics_free(titop_sim *s) {
  for (size_t k = 0; k < s->nopt; k++)
    for (int q = 0; q < TITOP_OPTICS_NELEM; q++) free(s->opt[k].phi[q]);
  free(s->opt);
  free(s->fgs);
}

/* The pose of mounting port q at the current kinematics and state x: A (port frame ->
 * inertial) and its point o. A port on a modal link moves by its mode shapes to first order
 * (titop.md 3.2): point pt + Phi_t eta, rotation I + [Phi_r eta]x, exact to the order of the
 * sensitivities that use it. */
static void port_pose(const titop_sim *s, const sim_optics *o, size_t q, const double *x, double a[9], double p[3]) {
  const sim_link *l = &s->links[o->link[q]];
  double d[6] = {0, 0, 0, 0, 0, 0}, r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, w[3];
  if (o->phi[q])
    for (size_t j = 0; j < l->nm; j++)
      for (int i = 0; i < 6; i++) d[i] += o->phi[q][i + 6 * j] * x[7 + l->mdof + j];
  r[5] = d[3], r[7] = -d[3], r[6] = d[4], r[2] = -d[4], r[1] = d[5], r[3] = -d[5]; /* I + [d_r]x, column-major */
  for (int i = 0; i < 3; i++) d[i] += o->pt[3 * q + i];
  mm3(l->A, r, a);
  mv3(l->A, d, w);
  for (int i = 0; i < 3; i++) p[i] = l->o[i] + w[i];
}

/* The LOS (11.2) of telescope o at the current kinematics and state x, with the FSM angles a. */
static void los(const titop_sim *s, const sim_optics *o, const double *x, const double *a, double th[2]) {
  double af[9], at[9], pf[3], ot[3], b[3], w[3];
  port_pose(s, o, o->frame, x, af, pf);
  mmt3(af, o->rot + 9 * o->frame, at); /* A_T = A_F rot_F^T */
  mv3(at, o->cpt + 3 * o->frame, w);
  for (int i = 0; i < 3; i++) ot[i] = pf[i] - w[i]; /* T's origin */
  mtv3(o->A0, at + 6, b);
  th[0] = atan2(-b[1], b[2]);
  th[1] = atan2(b[0], hypot(b[1], b[2]));
  for (size_t q = 0; q < o->nport; q++) {
    if (q == o->frame) continue; /* the frame moves with T: no relative motion */
    const double *rp = o->rot + 9 * q;
    double ap[9], pp[3], m1[9], r[9], d[3], m[6];
    port_pose(s, o, q, x, ap, pp);
    mtm3(at, ap, m1);
    mtm3(rp, m1, r);
    m[3] = 0.5 * (r[5] - r[7]);
    m[4] = 0.5 * (r[6] - r[2]);
    m[5] = 0.5 * (r[1] - r[3]);
    for (int i = 0; i < 3; i++) w[i] = pp[i] - ot[i];
    mtv3(at, w, d);
    for (int i = 0; i < 3; i++) d[i] -= o->cpt[3 * q + i];
    mtv3(rp, d, m);
    for (int i = 0; i < 2; i++)
      for (int c = 0; c < 6; c++) th[i] += o->K[i + 2 * (6 * q + (size_t)c)] * m[c];
  }
  for (int i = 0; i < 2; i++) th[i] += o->G[i] * a[0] + o->G[i + 2] * a[1];
}

/* The FSM angles: its states, or the commands of a static FSM. */
static const double *fsm_angles(const sim_optics *o, const double *x, const double *u) {
  return o->x0 != SIZE_MAX ? x + o->x0 : u + o->in0;
}

void sim__optics_reference(titop_sim *s) {
  if (!s->nopt) return;
  sim__kinematics(s, 0.0, s->x); /* the rest state: root quaternion 1, joints at their configuration */
  for (size_t k = 0; k < s->nopt; k++) {
    sim_optics *o = &s->opt[k];
    double af[9], pf[3];
    port_pose(s, o, o->frame, s->x, af, pf);
    mmt3(af, o->rot + 9 * o->frame, o->A0r);
    memcpy(o->A0, o->A0r, sizeof o->A0);
  }
}

titop_status titop_sim_set_pointing(titop_sim *s, const double q[4]) {
  TITOP_ENTER();
  if (!s || !q) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", s ? "q" : "sim");
  for (int i = 0; i < 4; i++)
    if (!isfinite(q[i])) TITOP_FAIL(TITOP_E_NONFINITE, "q[%d] = %g", i, q[i]);
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]), qn[4], R[9];
  if (!(n > 0.0)) TITOP_FAIL(TITOP_E_ARG, "q is the zero quaternion");
  for (int i = 0; i < 4; i++) qn[i] = q[i] / n;
  sim__quat_dcm(qn, R);
  for (size_t k = 0; k < s->nopt; k++) { /* A0 = A(q) A0r: the telescope frame of the root at q */
    sim_optics *o = &s->opt[k];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        o->A0[a + 3 * b] = R[a] * o->A0r[3 * b] + R[a + 3] * o->A0r[1 + 3 * b] + R[a + 6] * o->A0r[2 + 3 * b];
  }
  return TITOP_OK;
}

void sim__optics_eval(titop_sim *s, double t, const double *x, const double *u, double *th) {
  sim__kinematics(s, t, x);
  for (size_t k = 0; k < s->nopt; k++) los(s, &s->opt[k], x, fsm_angles(&s->opt[k], x, u), th + 2 * k);
}

/* 1 when the LOS th is inside the square field of half-width fov (0: unlimited). */
static int in_field(double fov, const double th[2]) { return fov <= 0.0 || (fabs(th[0]) <= fov && fabs(th[1]) <= fov); }

void sim__optics_outputs(titop_sim *s, const double *x, double *y) {
  for (size_t i = 0; i < s->nout; i++) {
    const sim_output *op = &s->outputs[i];
    if (op->kind != SO_LOS && op->kind != SO_FGS) continue;
    double th[2];
    const sim_optics *o = &s->opt[op->link];
    los(s, o, x, fsm_angles(o, x, s->u), th);
    if (op->comp < 2) {
      y[i] = th[op->comp];
      continue;
    }
    double fov = 0.0; /* the ideal FGS's valid flag: the LOS in the field now */
    for (size_t f = 0; f < s->nfgs; f++)
      if (s->sens[s->fgs[f].sens].out0 + 2 == i) fov = s->fgs[f].fov;
    y[i] = in_field(fov, th);
  }
}

/* ---- the fast steering mirror ---------------------------------------------------------------- */

void sim__optics_deriv(const titop_sim *s, const double *x, const double *u, double *dx) {
  for (size_t k = 0; k < s->nopt; k++) {
    const sim_optics *o = &s->opt[k];
    if (o->x0 == SIZE_MAX) continue;
    for (size_t a = 0; a < 2; a++) {
      double q = x[o->x0 + a], v = x[o->x0 + 2 + a], r = o->range[a];
      double f = o->wn * o->wn * (u[o->in0 + a] - q) - 2.0 * o->zeta * o->wn * v;
      int held = r > 0.0 && fabs(q) >= r && q * v >= 0.0 && q * f >= 0.0; /* on the stop, pushed into it */
      dx[o->x0 + a] = held ? 0.0 : v;
      dx[o->x0 + 2 + a] = held ? 0.0 : f;
    }
  }
}

int sim__optics_stop(const titop_sim *s, double *x) {
  int hit = 0;
  for (size_t k = 0; k < s->nopt; k++) {
    const sim_optics *o = &s->opt[k];
    if (o->x0 == SIZE_MAX) continue;
    for (size_t a = 0; a < 2; a++) {
      double *q = x + o->x0 + a, *v = x + o->x0 + 2 + a, r = o->range[a];
      if (r <= 0.0) continue;
      if (fabs(*q) > r) {
        *q = copysign(r, *q);
        hit = 1;
      }
      if (fabs(*q) >= r && *q * *v > 0.0) {
        *v = 0.0;
        hit = 1;
      }
    }
  }
  return hit;
}

/* ---- the fine guidance sensor ---------------------------------------------------------------- */

titop_status sim__fgs_build(titop_sim *s, const titop_spec *spec) {
  size_t n = 0;
  for (size_t i = 0; i < s->nsens; i++) n += s->sens[i].kind == SO_FGS;
  if (!n) return TITOP_OK;
  if (!(s->fgs = calloc(n, sizeof *s->fgs))) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  for (size_t i = 0; i < s->nsens; i++) {
    const sim_sensor *se = &s->sens[i];
    if (se->kind != SO_FGS) continue;
    sim_fgs *f = &s->fgs[s->nfgs++];
    f->sens = i;
    f->tel = s->outputs[se->out0].link;
    size_t k = 0;
    const cJSON *node = sim__spec_item(spec, "sensors", spec->mounts[se->mount].name, &k);
    spec_path p;
    spec__path_init(&p, "sensors");
    spec__path_index(&p, k);
    titop_status st = positive(spec, node, "fov", 1, &p, &f->fov);
    if (st < 0) return st;
    f->texp = 0.0; /* the sample period */
    if (spec__field(node, "exposure")) {
      if ((st = positive(spec, node, "exposure", 0, &p, &f->texp)) < 0) return st;
      if (se->rate > 0.0 && f->texp > (1.0 + TIME_TOL) / se->rate) {
        spec__path_key(&p, "exposure");
        return titop__err_wrap(spec__fail(spec, &p, TITOP_E_SPEC, "%g s is longer than the sample period %g s", f->texp,
                                          1.0 / se->rate),
                               "titop_sim_new");
      }
    }
  }
  sim__fgs_reset(s);
  return TITOP_OK;
}

void sim__fgs_reset(titop_sim *s) {
  for (size_t i = 0; i < s->nfgs; i++) {
    sim_fgs *f = &s->fgs[i];
    f->acc[0] = f->acc[1] = f->span = 0.0;
    f->have = f->inval = 0;
    f->last[0] = f->last[1] = 0.0;
  }
}

void sim__fgs_expose(titop_sim *s) {
  if (!s->nfgs || !(s->effects & TITOP_SIM_EFFECT_SENSORS)) return;
  sim__kinematics(s, s->t, s->x);
  for (size_t i = 0; i < s->nfgs; i++) {
    sim_fgs *f = &s->fgs[i];
    const sim_sensor *se = &s->sens[f->sens];
    if (!se->model) continue;
    const sim_optics *o = &s->opt[f->tel];
    double l[2], t = s->t, T = se->rate > 0.0 ? 1.0 / se->rate : s->step;
    double ta = (double)(se->k + 1) * T - (f->texp > 0.0 && f->texp < T ? f->texp : T); /* this exposure's start */
    los(s, o, s->x, fsm_angles(o, s->x, s->u), l);
    if (f->have && t < f->tprev) f->have = 0; /* the time was reset */
    double lo = fmax(f->tprev, ta);
    if (f->have && t > lo) {
      for (int c = 0; c < 2; c++) { /* trapezoid over [lo, t], the LOS interpolated at lo */
        double llo = f->lprev[c] + (l[c] - f->lprev[c]) * (lo - f->tprev) / (t - f->tprev);
        f->acc[c] += 0.5 * (t - lo) * (llo + l[c]);
      }
      f->span += t - lo;
    }
    if (t >= ta - TIME_TOL * s->step && !in_field(f->fov, l)) f->inval = 1;
    f->tprev = t;
    memcpy(f->lprev, l, sizeof f->lprev);
    f->have = 1;
  }
}

void sim__fgs_sample(titop_sim *s, const sim_sensor *se, const double *yi, const double ne[2], double held[3]) {
  sim_fgs *f = s->fgs;
  while (&s->sens[f->sens] != se) f++;
  double m[2];
  for (int c = 0; c < 2; c++) m[c] = f->span > 0.0 ? f->acc[c] / f->span : yi[c]; /* no exposure yet: the instant */
  if (f->span <= 0.0 && !in_field(f->fov, yi)) f->inval = 1;
  if (!f->inval)
    for (int c = 0; c < 2; c++) f->last[c] = m[c] + se->bias[c] + se->nea[c] * ne[c];
  held[0] = f->last[0]; /* invalid: the last valid measurement held */
  held[1] = f->last[1];
  held[2] = !f->inval;
  f->acc[0] = f->acc[1] = f->span = 0.0;
  f->inval = 0;
}
