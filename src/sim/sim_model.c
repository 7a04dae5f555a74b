/* sim_model.c -- the multibody model of a spec (docs/simulator.md section 2): each body's
 * element description (spec__elem, the data its TITOP constructor was given) evaluated at the
 * parameter values (spec__qty_eval) and turned into links, joints and degrees of freedom;
 * the command, output and state lists.
 *
 * Link frames: a body's links have the body's axes; a body's first link has its origin at the
 * body's parent point P (where the joint is), so that a port X of the body is at X - P in it
 * (the isolator's moving link: at X - C; the wheel's housing: X - P).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "io/spec_internal.h"
#include "sim_internal.h"

/* ---- helpers ------------------------------------------------------------------------------ */

typedef struct ctx {
  titop_sim *s;
  const titop_spec *spec;
  size_t n;
  const char *const *names;
  const double *values;
  size_t *entry;  /* per body: its first link (SIZE_MAX before it is built) */
} ctx;

static titop_status grow(void **p, size_t *cap, size_t need, size_t sz) {
  if (need <= *cap) return TITOP_OK;
  size_t nc = *cap ? 2 * *cap : 16;
  while (nc < need) nc *= 2;
  void *np = realloc(*p, nc * sz);
  if (!np) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  memset((char *)np + *cap * sz, 0, (nc - *cap) * sz);
  *p = np;
  *cap = nc;
  return TITOP_OK;
}

static titop_status qv(const ctx *c, const titop_qty *q, const char *body, const char *field, double *out) {
  titop_status st = spec__qty_eval(q, c->n, c->names, c->values, out);
  if (st < 0) return titop__err_wrap(st, "titop_sim_new");
  if (!isfinite(*out)) TITOP_FAIL(TITOP_E_NONFINITE, "%s.%s: not finite at the parameter values", body, field);
  return TITOP_OK;
}

static void eye3(double r[9]) {
  memset(r, 0, 9 * sizeof *r);
  r[0] = r[4] = r[8] = 1.0;
}


static void mat3mul(const double a[9], const double b[9], double c[9]) {
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) c[i + 3 * j] = a[i] * b[3 * j] + a[i + 3] * b[1 + 3 * j] + a[i + 6] * b[2 + 3 * j];
}

/* Spatial inertia at the origin of a rigid body: mass m, centre of mass c (origin coordinates),
 * inertia j (3 x 3 column-major) about c: D = tau_GO^T diag(m I, J) tau_GO (titop.md 2.1). */
static void rigid_inertia(double m, const double c[3], const double j[9], double d[36]) {
  double r[3] = {-c[0], -c[1], -c[2]}; /* r_GO = O - G */
  double rx[9] = {0, r[2], -r[1], -r[2], 0, r[0], r[1], -r[0], 0};
  double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      d[a + 6 * b] += m * (a == b);
      d[a + 6 * (b + 3)] += m * rx[a + 3 * b];     /* m [r]x */
      d[(a + 3) + 6 * b] += m * rx[b + 3 * a];     /* m [r]x^T */
      d[(a + 3) + 6 * (b + 3)] += j[a + 3 * b] + m * (rr * (a == b) - r[a] * r[b]);
    }
}

static void inertia_tensor(const double v[6], double j[9]) {
  double t[9] = {v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2]};
  memcpy(j, t, sizeof t);
}

static titop_status add_link(titop_sim *s, size_t parent, size_t body, size_t *out) {
  titop_status st = grow((void **)&s->links, &s->nlcap, s->nlink + 1, sizeof *s->links);
  if (st < 0) return st;
  sim_link *l = &s->links[s->nlink];
  memset(l, 0, sizeof *l);
  l->parent = parent;
  l->body = body;
  l->jtype = SJ_FIXED;
  eye3(l->R0);
  l->dof = SIZE_MAX;
  l->msrc = SIZE_MAX;
  *out = s->nlink++;
  return TITOP_OK;
}

static titop_status add_dof(titop_sim *s, sim_dkind kind, size_t link, size_t *out) {
  titop_status st = grow((void **)&s->dofs, &s->ndcap, s->ndof + 1, sizeof *s->dofs);
  if (st < 0) return st;
  sim_dof *d = &s->dofs[s->ndof];
  memset(d, 0, sizeof *d);
  d->kind = kind;
  d->link = link;
  *out = s->ndof++;
  return TITOP_OK;
}

static titop_status add_input(titop_sim *s, const sim_input *in) {
  titop_status st = grow((void **)&s->inputs, &s->nincap, s->nin + 1, sizeof *s->inputs);
  if (st < 0) return st;
  s->inputs[s->nin++] = *in;
  return TITOP_OK;
}

static titop_status add_output(titop_sim *s, const sim_output *o) {
  titop_status st = grow((void **)&s->outputs, &s->noutcap, s->nout + 1, sizeof *s->outputs);
  if (st < 0) return st;
  s->outputs[s->nout++] = *o;
  return TITOP_OK;
}

/* Port `port` of body b: the link carrying it and its point in that link's coordinates. */
static titop_status port_of(const ctx *c, size_t b, const char *port, size_t *link, double pt[3]) {
  const spec_body *sb = &c->spec->bodies[b];
  const spec_elem *e = spec__elem(c->spec, b);
  size_t k = 0;
  while (k < sb->nports && strcmp(sb->port_names[k], port) != 0) k++;
  if (k == sb->nports) TITOP_FAIL(TITOP_E_UNKNOWN_NAME, "body '%s' has no port '%s'", sb->name, port);
  const double *x = sb->port_points + 3 * k;
  const double *o;
  size_t l = c->entry[b];
  switch (e->kind) {
    case SPEC_RIGID: o = e->rigid.parent; break;
    case SPEC_FLEXIBLE: o = e->flex.parent; break;
    case SPEC_BEAM:
    case SPEC_FEM: o = e->modal->parent; break;
    case SPEC_ISOLATOR: o = e->iso.center; l += 6; break;
    case SPEC_WHEEL: o = e->wheel.parent; break;
    case SPEC_TANK: o = e->tank.parent; break;
    default: o = e->parent; break; /* point mass, massless */
  }
  for (int i = 0; i < 3; i++) pt[i] = x[i] - o[i];
  *link = l;
  return TITOP_OK;
}

/* The mode shapes of port `port` of body b: row r (0..5: translation, rotation, in the body's
 * link frame) of mode j at phi[r + ld j]; phi NULL for a body without modes. */
static titop_status port_modes(const ctx *c, size_t b, const char *port, const double **phi, size_t *ld) {
  const spec_elem *e = spec__elem(c->spec, b);
  const spec_body *sb = &c->spec->bodies[b];
  size_t kp = 0;
  *phi = NULL;
  if (e->kind == SPEC_FLEXIBLE) {
    while (strcmp(sb->port_names[kp], port) != 0) kp++;
    *ld = e->flex.phi_rows;
    *phi = e->flex.phi + 6 * kp;
  } else if (e->kind == SPEC_BEAM || e->kind == SPEC_FEM) {
    const titop_modal *md = e->modal;
    while (kp < md->nports && strcmp(md->port_names[kp], port) != 0) kp++;
    if (kp == md->nports) TITOP_FAIL(TITOP_E_UNKNOWN_NAME, "beam '%s': no mode shapes at port '%s'", sb->name, port);
    *ld = 6 * md->nports;
    *phi = md->phi + 6 * kp;
  }
  return TITOP_OK;
}

/* Where a child, sensor or thruster sits on port `port` of body b: for a flexible body, the end
 * of a chain of 3 prismatic and 3 revolute joints at the port (x y z, then about x y' z'') whose
 * coordinates are the rows of the port's mode shapes Phi_C times eta (titop.md 3.2:
 * a_C = tau_CP a_P + Phi_C eta''), at its origin; else the port itself (port_of). */
static titop_status attach_point(const ctx *c, size_t b, const char *port, size_t *link, double pt[3]) {
  titop_sim *s = c->s;
  titop_status st = port_of(c, b, port, link, pt);
  const double *phi = NULL;
  size_t ld = 0;
  if (st >= 0) st = port_modes(c, b, port, &phi, &ld);
  if (st < 0 || !phi) return st;
  size_t src = *link, nm = s->links[src].nm, prev = src;
  for (int k = 0; k < 6; k++) {
    size_t l;
    if ((st = add_link(s, prev, b, &l)) < 0) return st;
    sim_link *lk = &s->links[l];
    lk->jtype = k < 3 ? SJ_PRISMATIC : SJ_REVOLUTE;
    lk->axis[k % 3] = 1.0;
    if (k == 0) memcpy(lk->p, pt, 3 * sizeof *pt);
    lk->msrc = src;
    if ((st = titop__calloc(nm ? nm : 1, sizeof *lk->mphi, &lk->mphi)) < 0) return st;
    for (size_t j = 0; j < nm; j++) lk->mphi[j] = phi[(size_t)k + ld * j];
    prev = l;
  }
  *link = prev;
  pt[0] = pt[1] = pt[2] = 0.0;
  return TITOP_OK;
}

/* ---- bodies -------------------------------------------------------------------------------- */

static titop_status rigid_props(const ctx *c, const char *nm, const titop_qty *mass, const titop_qty cog[3],
                                const titop_qty inertia[6], const double origin[3], double d[36]) {
  double m, g[3], jv[6], j[9];
  titop_status st = qv(c, mass, nm, "mass", &m);
  for (int i = 0; i < 3 && st >= 0; i++) st = qv(c, &cog[i], nm, "cog", &g[i]);
  for (int i = 0; i < 6 && st >= 0; i++) st = qv(c, &inertia[i], nm, "inertia", &jv[i]);
  if (st < 0) return st;
  for (int i = 0; i < 3; i++) g[i] -= origin[i];
  inertia_tensor(jv, j);
  rigid_inertia(m, g, j, d);
  return TITOP_OK;
}

/* A modal link: D_P, L_P (nmodes x 6, ld ldl, first nk rows), frequencies and damping ratios. */
static titop_status modal_link(const ctx *c, size_t l, const char *nm, const double *dp, const double *lp, size_t ldl,
                               size_t nk, const titop_qty *omega, const double *omega_num, const titop_qty *xi) {
  titop_sim *s = c->s;
  sim_link *lk = &s->links[l];
  if (dp)
    for (int i = 0; i < 36; i++) lk->Isp[i] += dp[i];
  titop_status st = titop__calloc(nk ? 6 * nk : 1, sizeof *lk->L, &lk->L);
  if (st < 0) return st;
  for (size_t k = 0; k < nk; k++)
    for (size_t j = 0; j < 6; j++) s->links[l].L[k + nk * j] = lp[k + ldl * j];
  s->links[l].nm = nk;
  s->links[l].mdof = s->ndof;
  for (size_t k = 0; k < nk; k++) {
    double w = omega_num ? omega_num[k] : 0.0, z = 0.0;
    if (omega && (st = qv(c, &omega[k], nm, "omega", &w)) < 0) return st;
    if (xi && (st = qv(c, &xi[k], nm, "damping", &z)) < 0) return st;
    size_t d;
    if ((st = add_dof(s, SD_MODE, l, &d)) < 0) return st;
    s->dofs[d].k = w * w;
    s->dofs[d].c = 2.0 * z * w;
  }
  return TITOP_OK;
}

static titop_status build_isolator(const ctx *c, size_t b, size_t first) {
  titop_sim *s = c->s;
  const spec_elem *e = spec__elem(c->spec, b);
  const titop_isolator_spec *is = &e->iso;
  const char *nm = c->spec->bodies[b].name;
  titop_status st;
  double K[36] = {0}, D[36] = {0}, v;
  if (is->form == TITOP_ISO_DIAG) {
    for (int i = 0; i < 6; i++) {
      if ((st = qv(c, &is->k_diag[i], nm, "stiffness", &v)) < 0) return st;
      K[i * 7] = v;
      if ((st = qv(c, &is->c_diag[i], nm, "damping", &v)) < 0) return st;
      D[i * 7] = v;
    }
  } else if (is->form == TITOP_ISO_FULL) {
    memcpy(K, is->k_full, sizeof K);
    if (is->c_full) memcpy(D, is->c_full, sizeof D);
  } else {
    for (size_t j = 0; j < is->nstruts; j++) {
      const double *n = is->strut_dir + 3 * j, *bp = is->strut_pt + 3 * j;
      double r[3] = {bp[0] - is->center[0], bp[1] - is->center[1], bp[2] - is->center[2]};
      double g[6] = {n[0], n[1], n[2], r[1] * n[2] - r[2] * n[1], r[2] * n[0] - r[0] * n[2], r[0] * n[1] - r[1] * n[0]};
      double kj, cj = 0.0;
      if ((st = qv(c, &is->strut_k[j], nm, "struts.stiffness", &kj)) < 0) return st;
      if (is->strut_c && (st = qv(c, &is->strut_c[j], nm, "struts.damping", &cj)) < 0) return st;
      for (int a = 0; a < 6; a++)
        for (int q = 0; q < 6; q++) {
          K[a + 6 * q] += kj * g[a] * g[q];
          D[a + 6 * q] += cj * g[a] * g[q];
        }
    }
  }
  if ((st = grow((void **)&s->isos, &s->nicap, s->niso + 1, sizeof *s->isos)) < 0) return st;
  sim_iso *iso = &s->isos[s->niso];
  memcpy(iso->K, K, sizeof K);
  memcpy(iso->D, D, sizeof D);
  iso->dof0 = s->ndof;
  /* 3 prismatic then 3 revolute joints at C (Euler angles x-y-z): delta = [x y z rx ry rz] */
  size_t prev = first;
  for (int k = 0; k < 6; k++) {
    size_t l, d;
    if ((st = add_link(s, prev, b, &l)) < 0) return st;
    sim_link *lk = &s->links[l];
    lk->jtype = k < 3 ? SJ_PRISMATIC : SJ_REVOLUTE;
    lk->axis[k % 3] = 1.0;
    if (k == 0)
      for (int i = 0; i < 3; i++) lk->p[i] = is->center[i] - is->parent[i];
    if ((st = add_dof(s, SD_ISO, l, &d)) < 0) return st;
    s->links[l].dof = d;
    s->dofs[d].iso = s->niso;
    s->dofs[d].icoord = (size_t)k;
    prev = l;
  }
  s->niso++;
  return rigid_props(c, nm, &is->mass, is->cog, is->inertia, is->center, s->links[prev].Isp);
}

/* Proof-mass actuator: the base is the (massless) first link; the proof mass m a point mass on a
 * prismatic joint along n at G, on its spring k and damper c, with the actuator force f between them
 * (the command <b>.f, a generalised force on the coordinate: its reaction acts on the base). Its state
 * is one unnumbered slosh-like coordinate <b>.x, <b>.dx, the LFT's names (titop_body_new_pma). */
static titop_status build_pma(const ctx *c, size_t b, size_t first) {
  titop_sim *s = c->s;
  const titop_pma_spec *ps = &spec__elem(c->spec, b)->pma;
  const char *nm = c->spec->bodies[b].name;
  double m, k, cd, z[9] = {0}, o[3] = {0, 0, 0};
  titop_status st = qv(c, &ps->mass, nm, "mass", &m);
  if (st >= 0) st = qv(c, &ps->stiffness, nm, "stiffness", &k);
  if (st >= 0) st = qv(c, &ps->damping, nm, "damping", &cd);
  if (st < 0) return st;
  size_t l, d;
  if ((st = add_link(s, first, b, &l)) < 0) return st;
  sim_link *lk = &s->links[l];
  lk->jtype = SJ_PRISMATIC;
  memcpy(lk->axis, ps->axis, sizeof lk->axis);
  for (int a = 0; a < 3; a++) lk->p[a] = ps->point[a] - ps->parent[a];
  rigid_inertia(m, o, z, lk->Isp);
  if ((st = add_dof(s, SD_SLOSH, l, &d)) < 0) return st;
  s->links[l].dof = d;
  s->dofs[d].k = k;
  s->dofs[d].c = cd;
  s->dofs[d].icoord = SIZE_MAX; /* unnumbered, and commanded */
  return TITOP_OK;
}

/* Tank: the fixed liquid on the first link, each sloshing mass a point mass on a prismatic joint
 * along e_i at S_i with its spring (k_i, or m_i a0 / l_i for a pendulum mode) and damper. */
static titop_status build_tank(const ctx *c, size_t b, size_t first) {
  titop_sim *s = c->s;
  const titop_slosh_spec *ts = &spec__elem(c->spec, b)->tank;
  const char *nm = c->spec->bodies[b].name;
  titop_status st = rigid_props(c, nm, &ts->fixed_mass, (const titop_qty[3]){titop_qty_num(ts->fixed_point[0]),
                                titop_qty_num(ts->fixed_point[1]), titop_qty_num(ts->fixed_point[2])},
                                ts->fixed_inertia, ts->parent, s->links[first].Isp);
  for (size_t i = 0; i < ts->nmodes && st >= 0; i++) {
    const titop_slosh_mode *md = &ts->modes[i];
    double m, k = 0.0, cd, z[9] = {0}, o[3] = {0, 0, 0};
    if ((st = qv(c, &md->mass, nm, "modes.mass", &m)) < 0) return st;
    if (md->pendulum_length > 0.0)
      k = m * ts->accel / md->pendulum_length;
    else if ((st = qv(c, &md->stiffness, nm, "modes.stiffness", &k)) < 0)
      return st;
    if ((st = qv(c, &md->damping, nm, "modes.damping", &cd)) < 0) return st;
    size_t l, d;
    if ((st = add_link(s, first, b, &l)) < 0) return st;
    sim_link *lk = &s->links[l];
    lk->jtype = SJ_PRISMATIC;
    memcpy(lk->axis, md->dir, sizeof lk->axis);
    for (int a = 0; a < 3; a++) lk->p[a] = md->point[a] - ts->parent[a];
    rigid_inertia(m, o, z, lk->Isp);
    if ((st = add_dof(s, SD_SLOSH, l, &d)) < 0) return st;
    s->links[l].dof = d;
    s->dofs[d].k = k;
    s->dofs[d].c = cd;
    s->dofs[d].icoord = i;
  }
  return st;
}

static titop_status build_wheel(const ctx *c, size_t b, size_t first) {
  titop_sim *s = c->s;
  const titop_wheel_spec *w = &spec__elem(c->spec, b)->wheel;
  const char *nm = c->spec->bodies[b].name;
  double m, iw, it;
  titop_status st = qv(c, &w->mass, nm, "mass", &m);
  if (st >= 0) st = qv(c, &w->axial, nm, "axial_inertia", &iw);
  if (st >= 0) st = qv(c, &w->transverse, nm, "transverse_inertia", &it);
  if (st < 0) return st;
  const double *u = w->axis;
  double g[3], j[9];
  for (int i = 0; i < 3; i++) g[i] = w->center[i] - w->parent[i];
  for (int a = 0; a < 3; a++)
    for (int q = 0; q < 3; q++) j[a + 3 * q] = it * ((a == q) - u[a] * u[q]);
  rigid_inertia(m, g, j, s->links[first].Isp); /* housing: the mass and the transverse inertia */
  size_t l, d;
  if ((st = add_link(s, first, b, &l)) < 0) return st;
  sim_link *r = &s->links[l];
  r->jtype = SJ_REVOLUTE;
  memcpy(r->axis, u, sizeof r->axis);
  memcpy(r->p, g, sizeof g);
  for (int a = 0; a < 3; a++)
    for (int q = 0; q < 3; q++) r->Isp[(a + 3) + 6 * (q + 3)] = iw * u[a] * u[q]; /* rotor: axial inertia */
  if ((st = add_dof(s, SD_ROTOR, l, &d)) < 0) return st;
  s->links[l].dof = d;
  return sim__wheel_add(s, c->spec, b, l, d, m); /* limits, friction, imbalance (sim_wheel.c) */
}

/* The joint of body b on its first link l (docs/simulator.md section 2.3). */
static titop_status build_joint(const ctx *c, size_t b, size_t l) {
  titop_sim *s = c->s;
  const spec_elem *e = spec__elem(c->spec, b);
  const titop_joint_spec *js = &e->joint;
  const char *nm = c->spec->bodies[b].name;
  double ref = js->angle, k, cd, jj, jm;
  if (js->sigma) {
    double sg;
    titop_qty q = titop_qty_par(js->sigma);
    titop_status st = qv(c, &q, nm, "joint.sigma", &sg);
    if (st < 0) return st;
    ref = 4.0 * atan(sg);
  }
  titop_status st = qv(c, &js->stiffness, nm, "joint.stiffness", &k);
  if (st >= 0) st = qv(c, &js->damping, nm, "joint.damping", &cd);
  if (st >= 0) st = qv(c, &js->inertia, nm, "joint.inertia", &jj);
  if (st >= 0) st = qv(c, &js->motor_inertia, nm, "joint.motor_inertia", &jm);
  if (st < 0) return st;
  sim_link *lk = &s->links[l];
  memcpy(lk->axis, js->axis, sizeof lk->axis);
  for (int a = 0; a < 3; a++) /* local joint inertia J_j about the axis through P */
    for (int q = 0; q < 3; q++) lk->Isp[(a + 3) + 6 * (q + 3)] += jj * js->axis[a] * js->axis[q];
  if (js->mode == TITOP_JOINT_LOCKED) {
    double r[9], r0[9];
    sim__rot_axis(js->axis, ref, r);
    memcpy(r0, lk->R0, sizeof r0);
    mat3mul(r0, r, lk->R0);
    return TITOP_OK;
  }
  if (js->mode == TITOP_JOINT_DRIVEN) {
    double rate = 0.0;
    const cJSON *jn = spec__field(c->spec->bodies[b].node, "joint"), *rn = jn ? spec__field(jn, "rate") : NULL;
    if (rn) { /* a number or a constant expression ("0.06*deg"), checked by the reader */
      spec_path p;
      spec__path_init(&p, "bodies");
      spec__path_index(&p, b);
      spec__path_key(&p, "joint");
      spec__path_key(&p, "rate");
      if ((st = spec__num(c->spec, rn, &p, &rate)) < 0) return titop__err_wrap(st, "titop_sim_new");
    }
    lk->jtype = SJ_PRESCRIBED;
    lk->q0 = ref;
    lk->rate = rate;
    return TITOP_OK;
  }
  size_t d;
  if ((st = add_dof(s, SD_JOINT, l, &d)) < 0) return st;
  s->links[l].jtype = SJ_REVOLUTE;
  s->links[l].dof = d;
  s->dofs[d].k = k;
  s->dofs[d].c = cd;
  s->dofs[d].ref = ref;
  s->dofs[d].extra = js->gear_ratio * js->gear_ratio * jm;
  return sim__sadm_add(s, c->spec, b, d); /* a stepper drive's rate profile and ripple (sim_sadm.c) */
}

/* Body b attached at (parent link pl, point pt), or the root (pl = SIZE_MAX). */
static titop_status build_body(ctx *c, size_t b, size_t pl, const double pt[3]) {
  titop_sim *s = c->s;
  const spec_body *sb = &c->spec->bodies[b];
  const spec_elem *e = spec__elem(c->spec, b);
  const char *nm = sb->name;
  size_t l;
  titop_status st = add_link(s, pl, b, &l);
  if (st < 0) return st;
  c->entry[b] = l;
  if (pl == SIZE_MAX) {
    s->links[l].jtype = SJ_FREE;
  } else {
    memcpy(s->links[l].R0, sb->rot, sizeof sb->rot);
    memcpy(s->links[l].p, pt, 3 * sizeof *pt);
  }
  switch (e->kind) {
    case SPEC_RIGID:
      st = rigid_props(c, nm, &e->rigid.mass, e->rigid.cog, e->rigid.inertia, e->rigid.parent, s->links[l].Isp);
      break;
    case SPEC_POINT_MASS: {
      double m, g[3], z[9] = {0};
      st = qv(c, &e->point_mass, nm, "mass", &m);
      for (int i = 0; i < 3; i++) g[i] = e->point_pos[i] - e->parent[i];
      if (st >= 0) rigid_inertia(m, g, z, s->links[l].Isp);
      break;
    }
    case SPEC_MASSLESS: break;
    case SPEC_FLEXIBLE: {
      const titop_flex_spec *f = &e->flex;
      double dp[36] = {0};
      if (f->dp)
        memcpy(dp, f->dp, sizeof dp);
      else
        st = rigid_props(c, nm, &f->mass, f->cog, f->inertia, f->parent, dp);
      size_t nk = f->nkeep ? f->nkeep : f->nmodes;
      if (st >= 0) st = modal_link(c, l, nm, dp, f->lp, f->nmodes, nk, f->omega, NULL, f->xi);
      break;
    }
    case SPEC_BEAM:
    case SPEC_FEM: {
      const titop_modal *md = e->modal;
      st = modal_link(c, l, nm, md->dp, md->lp, md->nmodes, md->nmodes, e->omega, md->omega, e->xi);
      break;
    }
    case SPEC_ISOLATOR: st = build_isolator(c, b, l); break;
    case SPEC_WHEEL: st = build_wheel(c, b, l); break;
    case SPEC_TANK: st = build_tank(c, b, l); break;
    case SPEC_PMA: st = build_pma(c, b, l); break;
    default: TITOP_FAIL(TITOP_E_MISUSE, "body '%s': an element the simulator does not model", nm);
  }
  if (st < 0) return st;
  if (e->has_joint && (st = build_joint(c, b, l)) < 0) return st;
  /* the children, in spec order */
  for (size_t k = 0; k < c->spec->nbody; k++) {
    const spec_body *ch = &c->spec->bodies[k];
    if (ch->parent != b) continue;
    size_t cl;
    double cp[3];
    if ((st = attach_point(c, b, ch->port, &cl, cp)) < 0) return st;
    /* the child's link origin is its parent point P, which sits on the port */
    if ((st = build_body(c, k, cl, cp)) < 0) return st;
  }
  return TITOP_OK;
}

/* The telescopes (docs/simulator.md section 11): each mounting port's link, point and mode
 * shapes (the LOS needs the port's pose only: not the chain of links attach_point makes, which
 * every dynamics pass would carry). */
static titop_status build_optics(const ctx *c) {
  for (size_t k = 0; k < c->spec->noptics; k++) {
    const spec_optics *t = &c->spec->optics[k];
    size_t link[TITOP_OPTICS_NELEM], np = 0;
    double pt[3 * TITOP_OPTICS_NELEM], *modes[TITOP_OPTICS_NELEM] = {NULL};
    titop_status st = TITOP_OK;
    for (int e = 0; e < TITOP_OPTICS_NELEM && st >= 0; e++) {
      if (!t->channel[e]) continue;
      const double *phi = NULL;
      size_t ld = 0, q = np++;
      st = port_of(c, t->body[e], t->port[e], &link[q], pt + 3 * q);
      if (st >= 0) st = port_modes(c, t->body[e], t->port[e], &phi, &ld);
      size_t nm = st >= 0 ? c->s->links[link[q]].nm : 0;
      if (st >= 0 && phi && (st = titop__calloc(nm ? 6 * nm : 1, sizeof *modes[q], &modes[q])) >= 0)
        for (size_t j = 0; j < nm; j++) memcpy(modes[q] + 6 * j, phi + ld * j, 6 * sizeof *phi);
    }
    if (st < 0) {
      for (size_t q = 0; q < np; q++) free(modes[q]);
      return st;
    }
    if ((st = sim__optics_add(c->s, c->spec, k, link, pt, modes)) < 0) return st; /* it owns the modes, also on failure */
  }
  return TITOP_OK;
}

/* ---- names ---------------------------------------------------------------------------------- */

static titop_status name_list(char ***list, size_t n) { return titop__calloc(n ? n : 1, sizeof **list, list); }

static titop_status set_name(char **slot, const char *fmt, const char *a, const char *b) {
  char buf[512];
  snprintf(buf, sizeof buf, fmt, a, b);
  return titop__strdup(buf, slot);
}

static titop_status make_names(ctx *c) {
  titop_sim *s = c->s;
  const titop_spec *sp = c->spec;
  titop_status st;
  const char *root = s->root_name;
  size_t nd = s->ndof;
  s->n = 6 + nd;
  s->nx = 7 + nd + 6 + nd + 4 * s->nfsm; /* the FSM states last (section 11) */
  if ((st = name_list(&s->xnames, s->nx)) < 0) return st;
  for (size_t k = 0, j = 13 + 2 * nd; k < s->nopt; k++) {
    static const char *const fs[4] = {"fsm_tip", "fsm_tilt", "dfsm_tip", "dfsm_tilt"};
    if (s->opt[k].x0 == SIZE_MAX) continue;
    s->opt[k].x0 = j;
    for (int i = 0; i < 4; i++)
      if ((st = set_name(&s->xnames[j++], "%s.%s", sp->optics[k].name, fs[i])) < 0) return st;
  }
  static const char *const pos[7] = {"x", "y", "z", "q0", "q1", "q2", "q3"};
  static const char *const vel[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  for (int i = 0; i < 7; i++)
    if ((st = set_name(&s->xnames[i], "%s.%s", root, pos[i])) < 0) return st;
  for (int i = 0; i < 6; i++)
    if ((st = set_name(&s->xnames[7 + nd + i], "%s.%s", root, vel[i])) < 0) return st;
  for (size_t d = 0; d < nd; d++) {
    const sim_dof *df = &s->dofs[d];
    const char *bn = sp->bodies[s->links[df->link].body].name;
    char p1[64], p2[64];
    switch (df->kind) {
      case SD_JOINT: snprintf(p1, sizeof p1, "joint.q"); snprintf(p2, sizeof p2, "joint.dq"); break;
      case SD_ISO: snprintf(p1, sizeof p1, "delta%zu", df->icoord + 1); snprintf(p2, sizeof p2, "ddelta%zu", df->icoord + 1); break;
      case SD_ROTOR: snprintf(p1, sizeof p1, "phi"); snprintf(p2, sizeof p2, "Omega"); break;
      case SD_SLOSH:
        if (df->icoord == SIZE_MAX) { /* a proof-mass actuator */
          snprintf(p1, sizeof p1, "x");
          snprintf(p2, sizeof p2, "dx");
        } else {
          snprintf(p1, sizeof p1, "x%zu", df->icoord + 1);
          snprintf(p2, sizeof p2, "dx%zu", df->icoord + 1);
        }
        break;
      default: {
        size_t k = d - s->links[df->link].mdof + 1;
        snprintf(p1, sizeof p1, "eta%zu", k);
        snprintf(p2, sizeof p2, "deta%zu", k);
      }
    }
    if ((st = set_name(&s->xnames[7 + d], "%s.%s", bn, p1)) < 0) return st;
    if ((st = set_name(&s->xnames[13 + nd + d], "%s.%s", bn, p2)) < 0) return st;
  }
  /* commands: the root wrench, motor and joint torques, thrusters */
  static const char *const wr[6] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
  sim_input in;
  for (size_t i = 0; i < 6; i++) {
    memset(&in, 0, sizeof in);
    in.kind = SI_WRENCH;
    in.link = 0;
    in.comp = i;
    if ((st = add_input(s, &in)) < 0) return st;
  }
  for (size_t d = 0; d < nd; d++) {
    const titop_joint_spec *js = &spec__elem(sp, s->links[s->dofs[d].link].body)->joint;
    int joint = s->dofs[d].kind == SD_JOINT;
    memset(&in, 0, sizeof in);
    in.kind = SI_DOF;
    in.dof = d;
    int pma = s->dofs[d].kind == SD_SLOSH && s->dofs[d].icoord == SIZE_MAX;
    if ((s->dofs[d].kind == SD_ROTOR || pma || (joint && js->mode == TITOP_JOINT_TORQUE)) && (st = add_input(s, &in)) < 0)
      return st;
    in.comp = 1; /* the SADM disturbance torque, on the same axis */
    if (joint && js->disturbance && (st = add_input(s, &in)) < 0) return st;
  }
  for (size_t k = 0; k < sp->nmount; k++) {
    const spec_mount *m = &sp->mounts[k];
    if (!m->thruster) continue;
    memset(&in, 0, sizeof in);
    in.kind = SI_THRUST;
    if ((st = attach_point(c, m->body, m->port, &in.link, in.pt)) < 0) return st;
    memcpy(in.dir, m->dir, sizeof in.dir);
    if ((st = add_input(s, &in)) < 0) return st;
  }
  for (size_t k = 0; k < s->nopt; k++) { /* the FSM tip and tilt commands */
    s->opt[k].in0 = s->nin;
    for (size_t a = 0; a < 2; a++) {
      memset(&in, 0, sizeof in);
      in.kind = SI_FSM;
      in.link = k;
      in.comp = a;
      if ((st = add_input(s, &in)) < 0) return st;
    }
  }
  if ((st = name_list(&s->unames, s->nin)) < 0) return st;
  size_t tk = 0;
  for (size_t i = 0; i < s->nin; i++) {
    const sim_input *ip = &s->inputs[i];
    if (ip->kind == SI_WRENCH)
      st = set_name(&s->unames[i], "%s.P.%s", root, wr[ip->comp]);
    else if (ip->kind == SI_DOF)
      st = set_name(&s->unames[i], s->dofs[ip->dof].kind == SD_ROTOR ? "%s.Tm" : s->dofs[ip->dof].kind == SD_SLOSH ? "%s.f"
                    : ip->comp ? "%s.joint.Td" : "%s.joint.T", sp->bodies[s->links[s->dofs[ip->dof].link].body].name, "");
    else if (ip->kind == SI_FSM)
      st = set_name(&s->unames[i], "%s.%s", sp->optics[ip->link].name, ip->comp ? "fsm_tilt" : "fsm_tip");
    else {
      while (!sp->mounts[tk].thruster) tk++;
      st = set_name(&s->unames[i], "%s%s", sp->mounts[tk++].name, "");
    }
    if (st < 0) return st;
  }
  /* outputs: ideal sensors, then the truth channels */
  sim_output o;
  size_t first_sensor_out = 0;
  for (size_t k = 0; k < sp->nmount; k++) {
    const spec_mount *m = &sp->mounts[k];
    if (m->thruster) continue;
    memset(&o, 0, sizeof o);
    o.mount = k;
    memcpy(o.rot, m->rot, sizeof o.rot);
    if (m->kind == TITOP_SENSOR_TACHOMETER) {
      o.kind = SO_SPEED;
      o.dof = s->links[c->entry[m->body] + 1].dof; /* the rotor */
      if ((st = add_output(s, &o)) < 0) return st;
      continue;
    }
    if (m->kind == TITOP_SENSOR_FGS && m->optics >= 0) { /* an FGS on a telescope: thx, thy, valid (section 11) */
      o.kind = SO_FGS;
      o.link = (size_t)m->optics;
      for (o.comp = 0; o.comp < 3; o.comp++)
        if ((st = add_output(s, &o)) < 0) return st;
      continue;
    }
    if (m->kind != TITOP_SENSOR_GYRO && m->kind != TITOP_SENSOR_STAR_TRACKER) continue; /* not yet (docs/simulator.md) */
    double pt[3];
    if ((st = attach_point(c, m->body, m->port, &o.link, pt)) < 0) return st;
    o.kind = m->kind == TITOP_SENSOR_GYRO ? SO_GYRO : SO_QUAT;
    for (size_t i = 0; i < (o.kind == SO_GYRO ? 3u : 4u); i++) {
      o.comp = i;
      if ((st = add_output(s, &o)) < 0) return st;
    }
  }
  first_sensor_out = s->nout;
  s->nsens_out = first_sensor_out;
  static const sim_okind rk[4] = {SO_ROOTQ, SO_ROOTW, SO_ROOTR, SO_ROOTV};
  static const size_t rn[4] = {4, 3, 3, 3};
  for (int g = 0; g < 4; g++)
    for (size_t i = 0; i < rn[g]; i++) {
      memset(&o, 0, sizeof o);
      o.kind = rk[g];
      o.comp = i;
      if ((st = add_output(s, &o)) < 0) return st;
    }
  for (size_t d = 0; d < nd; d++)
    if (s->dofs[d].kind == SD_ROTOR || s->dofs[d].kind == SD_JOINT) {
      memset(&o, 0, sizeof o);
      o.kind = SO_POS;
      o.dof = d;
      if (s->dofs[d].kind == SD_JOINT && (st = add_output(s, &o)) < 0) return st;
      o.kind = SO_SPEED;
      if ((st = add_output(s, &o)) < 0) return st;
    }
  for (size_t k = 0; k < s->nopt; k++) { /* the lines of sight */
    s->opt[k].y0 = s->nout;
    for (size_t a = 0; a < 2; a++) {
      memset(&o, 0, sizeof o);
      o.kind = SO_LOS;
      o.link = k;
      o.comp = a;
      if ((st = add_output(s, &o)) < 0) return st;
    }
  }
  if ((st = name_list(&s->ynames, s->nout)) < 0) return st;
  static const char *const qn[4] = {"q0", "q1", "q2", "q3"}, *const wn[3] = {"wx", "wy", "wz"},
                           *const rnm[3] = {"x", "y", "z"}, *const vn[3] = {"vx", "vy", "vz"},
                           *const los[3] = {"thx", "thy", "valid"};
  for (size_t i = 0; i < s->nout; i++) {
    const sim_output *op = &s->outputs[i];
    char buf[256];
    if (i < first_sensor_out) { /* the sensor's name */
      const char *sn = sp->mounts[op->mount].name;
      if (op->kind == SO_SPEED)
        snprintf(buf, sizeof buf, "%s.Omega", sn);
      else if (op->kind == SO_FGS)
        snprintf(buf, sizeof buf, "%s.%s", sn, los[op->comp]);
      else
        snprintf(buf, sizeof buf, "%s.%s", sn, op->kind == SO_GYRO ? wn[op->comp] : qn[op->comp]);
    } else {
      const char *bn = op->kind <= SO_ROOTV ? root : op->kind == SO_LOS ? sp->optics[op->link].name : sp->bodies[s->links[s->dofs[op->dof].link].body].name;
      switch (op->kind) {
        case SO_ROOTQ: snprintf(buf, sizeof buf, "%s.%s", bn, qn[op->comp]); break;
        case SO_ROOTW: snprintf(buf, sizeof buf, "%s.%s", bn, wn[op->comp]); break;
        case SO_ROOTR: snprintf(buf, sizeof buf, "%s.%s", bn, rnm[op->comp]); break;
        case SO_ROOTV: snprintf(buf, sizeof buf, "%s.%s_N", bn, vn[op->comp]); break;
        case SO_POS: snprintf(buf, sizeof buf, "%s.joint.q", bn); break;
        case SO_LOS: snprintf(buf, sizeof buf, "%s.%s", bn, los[op->comp]); break;
        default:
          snprintf(buf, sizeof buf, s->dofs[op->dof].kind == SD_ROTOR ? "%s.Omega" : "%s.joint.dq", bn);
      }
    }
    if ((st = titop__strdup(buf, &s->ynames[i])) < 0) return st;
  }
  return TITOP_OK;
}

/* ---- the model --------------------------------------------------------------------------- */

titop_status sim__build(titop_sim *s, const titop_spec *spec, size_t n, const char *const *names,
                        const double *values) {
  ctx c = {s, spec, n, names, values, NULL};
  titop_status st = titop__calloc(spec->nbody, sizeof *c.entry, &c.entry);
  if (st < 0) return st;
  for (size_t i = 0; i < spec->nbody; i++) c.entry[i] = SIZE_MAX;
  st = titop__strdup(spec->bodies[spec->root_body].name, &s->root_name);
  if (st >= 0) st = build_body(&c, spec->root_body, SIZE_MAX, NULL);
  if (st >= 0) st = build_optics(&c);
  if (st >= 0) st = make_names(&c);
  /* the initial state: at rest, joints at their configuration angle, wheels at their speed */
  if (st >= 0) st = titop__calloc(s->nx, sizeof *s->x, &s->x);
  if (st >= 0) st = titop__calloc(s->nin ? s->nin : 1, sizeof *s->u, &s->u);
  if (st >= 0) {
    s->x[3] = 1.0;
    for (size_t d = 0; d < s->ndof; d++) {
      const sim_dof *df = &s->dofs[d];
      if (df->kind == SD_JOINT) s->x[7 + d] = df->ref;
      if (df->kind == SD_ROTOR) {
        size_t b = s->links[df->link].body;
        st = qv(&c, &spec__elem(spec, b)->wheel.speed, spec->bodies[b].name, "speed", &s->x[13 + s->ndof + d]);
        if (st < 0) break;
      }
    }
  }
  /* the non-ideal effects: environment, thrusters, sensors; the rotors' inertia without imbalance */
  if (st >= 0) st = sim__env_build(s, spec);
  if (st >= 0) st = sim__thr_build(s, spec);
  if (st >= 0) st = sim__sensor_build(s, spec);
  if (st >= 0) st = sim__fgs_build(s, spec);
  if (st >= 0) sim__optics_reference(s); /* the pointing reference: T at rest */
  if (st >= 0) {
    for (size_t i = 0; i < s->nlink; i++) memcpy(s->links[i].Isp0, s->links[i].Isp, sizeof s->links[i].Isp0);
    for (size_t i = 0; i < s->nin; i++)
      if (s->inputs[i].kind == SI_DOF && s->dofs[s->inputs[i].dof].wheel1)
        s->wheels[s->dofs[s->inputs[i].dof].wheel1 - 1].input = i;
    s->effects = TITOP_SIM_EFFECT_ALL;
    const cJSON *sim = spec__field(spec->root, "simulation"), *seed = sim ? spec__field(sim, "seed") : NULL;
    if (cJSON_IsNumber(seed) && seed->valuedouble >= 0.0) s->seed = (uint64_t)seed->valuedouble;
    sim__sensor_reset(s);
    sim__wheel_effects(s);
    sim__thr_effects(s);
  }
  free(c.entry);
  return st;
}
