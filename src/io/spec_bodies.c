/* spec_bodies.c -- each body of a spec as its TITOP element (docs/spec.md section 4;
 * titop/elements.h and the element-family headers; flexible bodies in spec_modal.c): the JSON fields are read into the
 * element's spec struct, physical signs are checked with the JSON path of the field, and
 * a failure of the constructor is reported with the body's path.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "titop/elements.h"
#include "err.h"
#include "elements/elements_internal.h"
#include "spec_internal.h"

/* ---- rigid-type bodies ------------------------------------------------------------------ */

static titop_status make_rigid(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out) {
  const cJSON *o = b->node;
  titop_rigid_spec *r = &b->elem.rigid;
#define rs (*r)
  titop_status st = spec__vec_field(s, o, "parent_point", 3, (const double[3]){0, 0, 0}, p, rs.parent);
  if (st >= 0) st = spec__qty_field(s, o, "mass", NULL, p, a, &rs.mass);
  if (st >= 0) st = spec__sign_check(s, &rs.mass, 1, p, "mass");
  if (st >= 0) st = spec__qvec3_field(s, o, "cog", p, a, rs.cog);
  if (st >= 0) st = spec__inertia_field(s, o, "inertia", 0, p, a, rs.inertia);
  rs.ports = spec__ports_of(b);
  if (st >= 0) st = titop_body_new_rigid(b->name, &rs, out);
#undef rs
  return st;
}

static titop_status make_point_mass(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out) {
  const cJSON *o = b->node;
  double *parent = b->elem.parent, *pos = b->elem.point_pos;
  titop_qty *mp = &b->elem.point_mass;
#define m (*mp)
  titop_status st = spec__vec_field(s, o, "parent_point", 3, (const double[3]){0, 0, 0}, p, parent);
  if (st >= 0) st = spec__vec_field(s, o, "position", 3, (const double[3]){0, 0, 0}, p, pos);
  if (st >= 0) st = spec__qty_field(s, o, "mass", NULL, p, a, &m);
  if (st >= 0) st = spec__sign_check(s, &m, 1, p, "mass");
  titop_ports pr = spec__ports_of(b);
  if (st >= 0) st = titop_body_new_point_mass(b->name, m, pos, parent, &pr, out);
#undef m
  return st;
}

static titop_status make_massless(titop_spec *s, spec_body *b, spec_path *p, titop_body **out) {
  double *parent = b->elem.parent;
  titop_status st = spec__vec_field(s, b->node, "parent_point", 3, (const double[3]){0, 0, 0}, p, parent);
  titop_ports pr = spec__ports_of(b);
  if (st >= 0) st = titop_body_new_massless(b->name, parent, &pr, out);
  return st;
}

/* ---- isolators, proof masses, wheels, tanks ------------------------------------------------- */

static titop_status make_isolator(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out) {
  const cJSON *o = b->node;
  titop_isolator_spec *isp = &b->elem.iso;
#define is (*isp)
  titop_status st = TITOP_OK;
  const cJSON *kd = spec__field(o, "stiffness"), *km = spec__field(o, "stiffness_matrix"), *su = spec__field(o, "struts"),
              *hx = spec__field(o, "hexapod");
  int forms = !!kd + !!km + !!su + !!hx;
  if (forms != 1) return spec__fail(s, p, TITOP_E_SPEC, "give exactly one of stiffness, stiffness_matrix, struts, hexapod");
  if (spec__field(o, "damping") && !kd) return spec__fail(s, p, TITOP_E_SPEC, "damping (6 values) goes with stiffness");
  if (spec__field(o, "damping_matrix") && !km) return spec__fail(s, p, TITOP_E_SPEC, "damping_matrix goes with stiffness_matrix");
  double hdef[3] = {0.0, 0.0, 0.0};
  if (hx && (st = spec__num_field(s, hx, "height", 0.0, p, &hdef[2])) < 0) return st;
  if ((st = spec__vec_field(s, o, "parent_point", 3, (const double[3]){0, 0, 0}, p, is.parent)) < 0) return st;
  if ((st = spec__vec_field(s, o, "center", 3, hdef, p, is.center)) < 0) return st;
  double *kf = NULL, *cf = NULL, *dir = NULL, *pt = NULL;
  titop_qty *qk = NULL, *qc = NULL;
  size_t n, nr, nc;
  if (kd) {
    is.form = TITOP_ISO_DIAG;
    st = spec__qvec_field(s, o, "stiffness", 6, 0, 6, p, a, is.k_diag, &n);
    for (int k = 0; k < 6 && st >= 0; k++) is.c_diag[k] = titop_qty_num(0.0);
    if (st >= 0 && spec__field(o, "damping")) st = spec__qvec_field(s, o, "damping", 6, 0, 6, p, a, is.c_diag, &n);
    for (size_t k = 0; k < 6 && st >= 0; k++) {
      size_t l = spec__path_key(p, "stiffness");
      spec__path_index(p, k);
      st = spec__sign_check(s, &is.k_diag[k], 1, p, NULL);
      spec__path_pop(p, l);
      if (st >= 0) {
        l = spec__path_key(p, "damping");
        spec__path_index(p, k);
        st = spec__sign_check(s, &is.c_diag[k], 0, p, NULL);
        spec__path_pop(p, l);
      }
    }
  } else if (km) {
    is.form = TITOP_ISO_FULL;
    size_t l = spec__path_key(p, "stiffness_matrix");
    st = spec__matrix(s, km, 6, 6, p, &kf, &nr, &nc);
    spec__path_pop(p, l);
    if (st >= 0 && spec__field(o, "damping_matrix")) {
      l = spec__path_key(p, "damping_matrix");
      st = spec__matrix(s, spec__field(o, "damping_matrix"), 6, 6, p, &cf, &nr, &nc);
      spec__path_pop(p, l);
    }
    is.k_full = kf;
    is.c_full = cf;
  } else {
    is.form = TITOP_ISO_STRUTS;
    size_t ns = su ? (size_t)cJSON_GetArraySize(su) : 6;
    if (titop__calloc(3 * ns, sizeof *dir, &dir) < 0 || titop__calloc(3 * ns, sizeof *pt, &pt) < 0 ||
        titop__calloc(ns, sizeof *qk, &qk) < 0 || titop__calloc(ns, sizeof *qc, &qc) < 0)
      st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
    if (su) {
      size_t i = 0;
      for (const cJSON *c = su->child; c && st >= 0; c = c->next, i++) {
        size_t l = spec__path_key(p, "struts");
        spec__path_index(p, i);
        titop_qty zero = titop_qty_num(0.0);
        st = spec__vec_field(s, c, "point", 3, NULL, p, pt + 3 * i);
        if (st >= 0) st = spec__unit_field(s, c, "direction", p, dir + 3 * i);
        if (st >= 0) st = spec__qty_field(s, c, "stiffness", NULL, p, a, &qk[i]);
        if (st >= 0) st = spec__sign_check(s, &qk[i], 1, p, "stiffness");
        if (st >= 0) st = spec__qty_field(s, c, "damping", &zero, p, a, &qc[i]);
        if (st >= 0) st = spec__sign_check(s, &qc[i], 0, p, "damping");
        spec__path_pop(p, l);
      }
    } else { /* hexapod: strut j from (rb, base_j, 0) to (rt, top_j, h), acting at its top joint */
      size_t l = spec__path_key(p, "hexapod");
      double rb = 0, rt = 0, ab[6], at[6];
      titop_qty zero = titop_qty_num(0.0), k1, c1;
      st = spec__num_field(s, hx, "base_radius", 0.0, p, &rb);
      if (st >= 0) st = spec__num_field(s, hx, "top_radius", 0.0, p, &rt);
      if (st >= 0) st = spec__vec_field(s, hx, "base_angles", 6, NULL, p, ab);
      if (st >= 0) st = spec__vec_field(s, hx, "top_angles", 6, NULL, p, at);
      if (st >= 0) st = spec__qty_field(s, hx, "stiffness", NULL, p, a, &k1);
      if (st >= 0) st = spec__sign_check(s, &k1, 1, p, "stiffness");
      if (st >= 0) st = spec__qty_field(s, hx, "damping", &zero, p, a, &c1);
      if (st >= 0) st = spec__sign_check(s, &c1, 0, p, "damping");
      if (st >= 0 && !(rb > 0.0 && rt > 0.0 && hdef[2] > 0.0))
        st = spec__fail(s, p, TITOP_E_RANGE, "radii and height must be > 0");
      for (size_t j = 0; j < 6 && st >= 0; j++) {
        double bj[3] = {rb * cos(ab[j]), rb * sin(ab[j]), 0.0}, tj[3] = {rt * cos(at[j]), rt * sin(at[j]), hdef[2]};
        double d[3] = {tj[0] - bj[0], tj[1] - bj[1], tj[2] - bj[2]}, nn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int c = 0; c < 3; c++) {
          dir[3 * j + c] = d[c] / nn;
          pt[3 * j + c] = tj[c];
        }
        qk[j] = k1;
        qc[j] = c1;
      }
      spec__path_pop(p, l);
    }
    is.nstruts = ns;
    is.strut_dir = dir;
    is.strut_pt = pt;
    is.strut_k = qk;
    is.strut_c = qc;
  }
  if (st >= 0) st = spec__qty_field(s, o, "mass", NULL, p, a, &is.mass);
  if (st >= 0) st = spec__sign_check(s, &is.mass, 1, p, "mass");
  if (st >= 0) st = spec__qvec3_field(s, o, "cog", p, a, is.cog);
  if (st >= 0) st = spec__inertia_field(s, o, "inertia", 0, p, a, is.inertia);
  is.ports = spec__ports_of(b);
  if (st >= 0) st = titop_body_new_isolator(b->name, &is, out);
#undef is
  void *const kept[] = {kf, cf, dir, pt, qk, qc};
  titop_status ks = spec__store_keep_all(s, p, a, sizeof kept / sizeof kept[0], kept);
  return st < 0 ? st : ks < 0 ? ks : st;
}

static titop_status make_pma(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out) {
  const cJSON *o = b->node;
  titop_pma_spec *psp = &b->elem.pma;
#define ps (*psp)
  titop_qty zero = titop_qty_num(0.0);
  titop_status st = spec__vec_field(s, o, "parent_point", 3, (const double[3]){0, 0, 0}, p, ps.parent);
  if (st >= 0) st = spec__vec_field(s, o, "point", 3, NULL, p, ps.point);
  if (st >= 0) st = spec__unit_field(s, o, "axis", p, ps.axis);
  if (st >= 0) st = spec__qty_field(s, o, "mass", NULL, p, a, &ps.mass);
  if (st >= 0) st = spec__sign_check(s, &ps.mass, 1, p, "mass");
  if (st >= 0) st = spec__qty_field(s, o, "stiffness", NULL, p, a, &ps.stiffness);
  if (st >= 0) st = spec__sign_check(s, &ps.stiffness, 1, p, "stiffness");
  if (st >= 0) st = spec__qty_field(s, o, "damping", &zero, p, a, &ps.damping);
  if (st >= 0) st = spec__sign_check(s, &ps.damping, 0, p, "damping");
  ps.ports = spec__ports_of(b);
  if (st >= 0) st = titop_body_new_pma(b->name, &ps, out);
#undef ps
  return st;
}

static titop_status make_wheel(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out) {
  const cJSON *o = b->node;
  titop_wheel_spec *wsp = &b->elem.wheel;
#define ws (*wsp)
  titop_qty zero = titop_qty_num(0.0);
  titop_status st = spec__vec_field(s, o, "parent_point", 3, (const double[3]){0, 0, 0}, p, ws.parent);
  if (st >= 0) st = spec__vec_field(s, o, "center", 3, (const double[3]){0, 0, 0}, p, ws.center);
  if (st >= 0) st = spec__unit_field(s, o, "axis", p, ws.axis);
  if (st >= 0) st = spec__qty_field(s, o, "mass", NULL, p, a, &ws.mass);
  if (st >= 0) st = spec__sign_check(s, &ws.mass, 1, p, "mass");
  if (st >= 0) st = spec__qty_field(s, o, "axial_inertia", NULL, p, a, &ws.axial);
  if (st >= 0) st = spec__sign_check(s, &ws.axial, 1, p, "axial_inertia");
  if (st >= 0) st = spec__qty_field(s, o, "transverse_inertia", &zero, p, a, &ws.transverse);
  if (st >= 0) st = spec__sign_check(s, &ws.transverse, 0, p, "transverse_inertia");
  if (st >= 0) st = spec__qty_field(s, o, "speed", NULL, p, a, &ws.speed);
  ws.ports = spec__ports_of(b);
  if (st >= 0) st = titop_body_new_wheel(b->name, &ws, out);
#undef ws
  return st;
}

/* "(a)*(b)^2"-style products of two quantity fields as text, evaluated like any expression:
 * the number printed with %.17g reads back exactly. */
static void operand(const cJSON *n, char *buf, size_t cap) {
  if (cJSON_IsNumber(n))
    snprintf(buf, cap, "%.17g", n->valuedouble);
  else
    snprintf(buf, cap, "%s", n->valuestring);
}

static titop_status make_tank(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **out) {
  const cJSON *o = b->node, *modes = spec__field(o, "modes");
  titop_slosh_spec *tsp = &b->elem.tank;
#define ts (*tsp)
  titop_status st = spec__vec_field(s, o, "parent_point", 3, (const double[3]){0, 0, 0}, p, ts.parent);
  if (st >= 0) st = spec__qty_field(s, o, "fixed_mass", NULL, p, a, &ts.fixed_mass);
  if (st >= 0) st = spec__sign_check(s, &ts.fixed_mass, 1, p, "fixed_mass");
  if (st >= 0) st = spec__vec_field(s, o, "fixed_point", 3, (const double[3]){0, 0, 0}, p, ts.fixed_point);
  if (st >= 0) st = spec__inertia_field(s, o, "fixed_inertia", 1, p, a, ts.fixed_inertia);
  if (st >= 0) st = spec__num_field(s, o, "acceleration", 0.0, p, &ts.accel);
  size_t nm = modes ? (size_t)cJSON_GetArraySize(modes) : 0, i = 0;
  titop_slosh_mode *md = NULL;
  if (st >= 0 && titop__calloc(nm, sizeof *md, &md) < 0) st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  for (const cJSON *c = modes ? modes->child : NULL; c && st >= 0; c = c->next, i++) {
    size_t l = spec__path_key(p, "modes");
    spec__path_index(p, i);
    titop_slosh_mode *m = &md[i];
    titop_qty zero = titop_qty_num(0.0);
    st = spec__vec_field(s, c, "point", 3, NULL, p, m->point);
    if (st >= 0) st = spec__unit_field(s, c, "direction", p, m->dir);
    if (st >= 0) st = spec__qty_field(s, c, "mass", NULL, p, a, &m->mass);
    if (st >= 0) st = spec__sign_check(s, &m->mass, 1, p, "mass");
    if (st >= 0) st = spec__num_field(s, c, "pendulum_length", 0.0, p, &m->pendulum_length);
    const cJSON *k = spec__field(c, "stiffness"), *w = spec__field(c, "omega"), *cd = spec__field(c, "damping"), *xi = spec__field(c, "xi");
    if (st >= 0 && m->pendulum_length > 0.0 && (k || w))
      st = spec__fail(s, p, TITOP_E_SPEC, "a pendulum mode takes its stiffness from the acceleration: no stiffness or omega");
    if (st >= 0 && m->pendulum_length > 0.0 && !(ts.accel > 0.0))
      st = spec__fail(s, p, TITOP_E_SPEC, "a pendulum mode needs the tank's acceleration > 0");
    if (st >= 0 && !(m->pendulum_length > 0.0) && !!k == !!w)
      st = spec__fail(s, p, TITOP_E_SPEC, "give exactly one of stiffness and omega");
    if (st >= 0 && cd && xi) st = spec__fail(s, p, TITOP_E_SPEC, "give at most one of damping and xi");
    if (st >= 0 && xi && !w) st = spec__fail(s, p, TITOP_E_SPEC, "xi needs omega (damping = 2 xi mass omega)");
    char ms[256], ws[256], xs[256], ex[800];
    operand(spec__field(c, "mass"), ms, sizeof ms);
    if (st >= 0 && k) {
      st = spec__qty_field(s, c, "stiffness", NULL, p, a, &m->stiffness);
      if (st >= 0) st = spec__sign_check(s, &m->stiffness, 1, p, "stiffness");
    } else if (st >= 0 && w) { /* k = m omega^2 */
      operand(w, ws, sizeof ws);
      snprintf(ex, sizeof ex, "(%s)*(%s)^2", ms, ws);
      size_t lw = spec__path_key(p, "omega");
      cJSON *tmp = cJSON_CreateString(ex);
      st = tmp ? spec__qty_of(s, tmp, p, a, &m->stiffness) : spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
      cJSON_Delete(tmp);
      if (st >= 0) st = spec__sign_check(s, &m->stiffness, 1, p, NULL);
      spec__path_pop(p, lw);
    }
    if (st >= 0 && xi) { /* c = 2 xi m omega */
      operand(w, ws, sizeof ws);
      operand(xi, xs, sizeof xs);
      snprintf(ex, sizeof ex, "2*(%s)*(%s)*(%s)", xs, ms, ws);
      size_t lx = spec__path_key(p, "xi");
      cJSON *tmp = cJSON_CreateString(ex);
      st = tmp ? spec__qty_of(s, tmp, p, a, &m->damping) : spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
      cJSON_Delete(tmp);
      if (st >= 0) st = spec__sign_check(s, &m->damping, 0, p, NULL);
      spec__path_pop(p, lx);
    } else if (st >= 0) {
      st = spec__qty_field(s, c, "damping", &zero, p, a, &m->damping);
      if (st >= 0) st = spec__sign_check(s, &m->damping, 0, p, "damping");
    }
    spec__path_pop(p, l);
  }
  ts.nmodes = nm;
  ts.modes = md;
  ts.ports = spec__ports_of(b);
  if (st >= 0) st = titop_body_new_slosh(b->name, &ts, out);
#undef ts
  titop_status ks = spec__store_keep(s, p, a, md);
  return st < 0 ? st : ks < 0 ? ks : st;
}

/* ---- the joint ------------------------------------------------------------------------------ */

static titop_status wrap_joint(titop_spec *s, spec_body *b, spec_path *p, spec_store *a, titop_body **body) {
  const cJSON *j = spec__field(b->node, "joint");
  size_t l = spec__path_key(p, "joint");
  titop_joint_spec *jsp = &b->elem.joint;
#define js (*jsp)
  b->elem.has_joint = 1;
  titop_qty zero = titop_qty_num(0.0);
  titop_status st = spec__unit_field(s, j, "axis", p, js.axis);
  static const char *const modes[] = {"locked", "free", "torque", "driven"};
  const char *mode = spec__field(j, "mode")->valuestring;
  for (int k = 0; k < 4; k++)
    if (strcmp(mode, modes[k]) == 0) js.mode = (titop_joint_mode)k;
  js.mount = b->rot;
  const cJSON *sig = spec__field(j, "sigma");
  if (st >= 0 && sig && spec__field(j, "angle")) st = spec__fail(s, p, TITOP_E_SPEC, "give at most one of angle and sigma");
  if (st >= 0 && sig) {
    long ip = spec__find_param(s, sig->valuestring);
    size_t ls = spec__path_key(p, "sigma");
    if (ip < 0)
      st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "unknown parameter '%s'", sig->valuestring);
    else if (s->params[ip]->lo < -1.0 || s->params[ip]->hi > 1.0)
      st = spec__fail(s, p, TITOP_E_OUTOFRANGE, "parameter '%s' has range [%g, %g]: sigma = tan(theta/4) lies in [-1, 1]",
                      sig->valuestring, s->params[ip]->lo, s->params[ip]->hi);
    else
      js.sigma = s->params[ip];
    spec__path_pop(p, ls);
  }
  if (st >= 0) st = spec__num_field(s, j, "angle", 0.0, p, &js.angle);
  const char *qkeys[4] = {"stiffness", "damping", "inertia", "motor_inertia"};
  titop_qty *qs[4] = {&js.stiffness, &js.damping, &js.inertia, &js.motor_inertia};
  for (int k = 0; k < 4 && st >= 0; k++) {
    st = spec__qty_field(s, j, qkeys[k], &zero, p, a, qs[k]);
    if (st >= 0) st = spec__sign_check(s, qs[k], 0, p, qkeys[k]);
  }
  if (st >= 0) st = spec__num_field(s, j, "gear_ratio", 1.0, p, &js.gear_ratio);
  const cJSON *dist = spec__field(j, "disturbance");
  js.disturbance = dist && cJSON_IsTrue(dist);
  titop_body *jb = NULL;
  if (st >= 0) {
    st = titop_body_new_joint(*body, &js, &jb);
    if (st < 0) st = spec__wrap(s, p, st);
  }
#undef js
  spec__path_pop(p, l);
  if (st >= 0) {
    titop_body_free(*body);
    *body = jb;
  }
  return st;
}

titop_status spec__construct_body(titop_spec *s, size_t i, spec_path *p) {
  spec_body *b = &s->bodies[i];
  const char *type = spec__field(b->node, "type")->valuestring;
  spec_store *a = &b->elem.store;
  titop_body *body = NULL;
  titop_status st;
  static const char *const kinds[] = {"rigid", "point_mass", "massless", "flexible", "beam",
                                      "isolator", "pma", "wheel", "tank", "fem"};
  for (int k = 0; k < (int)(sizeof kinds / sizeof kinds[0]); k++)
    if (strcmp(type, kinds[k]) == 0) b->elem.kind = (spec_elem_kind)k;
  switch (b->elem.kind) {
    case SPEC_RIGID: st = make_rigid(s, b, p, a, &body); break;
    case SPEC_POINT_MASS: st = make_point_mass(s, b, p, a, &body); break;
    case SPEC_MASSLESS: st = make_massless(s, b, p, &body); break;
    case SPEC_FLEXIBLE: st = spec__make_flexible(s, b, p, a, &body); break;
    case SPEC_BEAM: st = spec__make_beam(s, b, p, a, &body); break;
    case SPEC_FEM: st = spec__make_fem(s, b, p, a, &body); break;
    case SPEC_ISOLATOR: st = make_isolator(s, b, p, a, &body); break;
    case SPEC_PMA: st = make_pma(s, b, p, a, &body); break;
    case SPEC_WHEEL: st = make_wheel(s, b, p, a, &body); break;
    case SPEC_TANK: st = make_tank(s, b, p, a, &body); break;
    default: st = spec__fail(s, p, TITOP_E_SPEC, "unknown body type '%s'", type); break;
  }
  /* an element's own message names the body and field; prefix the body's JSON path */
  if (st < 0 && strncmp(titop_errmsg(), "titop_spec:", 11) != 0) st = spec__wrap(s, p, st);
  if (st >= 0 && spec__field(b->node, "joint")) st = wrap_joint(s, b, p, a, &body);
  if (st < 0) {
    titop_body_free(body);
    return st;
  }
  b->body = body;
  return st;
}
