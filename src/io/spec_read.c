/* spec_read.c -- reading a spec: life cycle, constants, parameters, the check of every
 * expression, and the references between bodies, ports, sensors and thrusters (pass 3 of
 * docs/spec.md "Reading"); then every body is constructed (spec_bodies.c) so that a spec
 * that reads without error also builds.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "titop/geom.h"
#include "err.h"
#include "spec_internal.h"

/* Algorithmic constants */
#define SAME_REL 1e-12 /* two declarations of one parameter agree when within this relative difference */
#define UNIT_TOL 1e-9  /* a direction must be within this of unit length after normalisation's input check */

static const spec_const BUILTINS[] = {{"pi", 3.14159265358979323846},
                                      {"deg", 3.14159265358979323846 / 180.0},
                                      {"rpm", 3.14159265358979323846 / 30.0}};

/* ---- life cycle -------------------------------------------------------------------- */

void titop_spec_free(titop_spec *s) {
  if (!s) return;
  for (size_t i = 0; i < s->nconst; i++) free(s->consts[i].name);
  free(s->consts);
  for (size_t i = 0; i < s->nparam; i++) {
    free((char *)s->params[i]->name);
    free((char *)s->params[i]->unit);
    free(s->params[i]);
  }
  free(s->params);
  for (size_t i = 0; i < s->nbody; i++) {
    spec_body *b = &s->bodies[i];
    free(b->name);
    for (size_t k = 0; k < b->nports; k++) free(b->port_names[k]);
    free(b->port_names);
    free(b->port_points);
    titop_body_free(b->body);
    spec__elem_free(&b->elem);
  }
  free(s->bodies);
  for (size_t i = 0; i < s->nmount; i++) {
    free(s->mounts[i].name);
    free(s->mounts[i].port);
  }
  free(s->mounts);
  spec__optics_free(s);
  cJSON_Delete(s->root);
  free(s->text);
  free(s->origin);
  free(s->dir);
  free(s->name);
  free(s);
}

const char *titop_spec_name(const titop_spec *s) { return s && s->name ? s->name : ""; }

size_t titop_spec_nparams(const titop_spec *s) { return s ? s->nparam : 0; }

titop_status titop_spec_get_param(const titop_spec *s, size_t i, titop_param *p) {
  TITOP_ENTER();
  if (!s || !p) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !s ? "s" : "p");
  if (i >= s->nparam) TITOP_FAIL(TITOP_E_DIM, "i = %zu: the spec has %zu parameters", i, s->nparam);
  *p = *s->params[i];
  return TITOP_OK;
}

/* ---- constants and parameters -------------------------------------------------------- */

static titop_status read_constants(titop_spec *s, spec_path *p) {
  size_t nb = sizeof BUILTINS / sizeof BUILTINS[0];
  const cJSON *c = cJSON_GetObjectItemCaseSensitive(s->root, "constants");
  size_t n = nb + (c ? (size_t)cJSON_GetArraySize(c) : 0);
  s->consts = calloc(n, sizeof *s->consts);
  if (!s->consts) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  for (size_t i = 0; i < nb; i++) {
    if (titop__strdup(BUILTINS[i].name, &s->consts[i].name) < 0) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
    s->consts[i].value = BUILTINS[i].value;
    s->nconst++;
  }
  if (!c) return TITOP_OK;
  size_t l0 = spec__path_key(p, "constants");
  titop_status st = TITOP_OK;
  for (const cJSON *k = c->child; k && st >= 0; k = k->next) {
    size_t l = spec__path_key(p, k->string);
    for (size_t i = 0; i < nb && st >= 0; i++)
      if (strcmp(k->string, BUILTINS[i].name) == 0)
        st = spec__fail(s, p, TITOP_E_DUPLICATE, "'%s' is a built-in constant", k->string);
    double v = 0.0;
    if (st >= 0) st = spec__num(s, k, p, &v); /* only the constants above are known yet */
    if (st >= 0 && titop__strdup(k->string, &s->consts[s->nconst].name) < 0)
      st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
    if (st >= 0) s->consts[s->nconst++].value = v;
    spec__path_pop(p, l);
  }
  spec__path_pop(p, l0);
  return st;
}

titop_status spec__add_param(titop_spec *s, const titop_param *q, spec_path *path) {
  long i = spec__find_param(s, q->name);
  if (i >= 0) {
    const titop_param *e = s->params[i];
    double sc = fmax(fabs(e->nominal), fmax(fabs(e->lo), fabs(e->hi)));
    if (fabs(e->nominal - q->nominal) > SAME_REL * sc || fabs(e->lo - q->lo) > SAME_REL * sc ||
        fabs(e->hi - q->hi) > SAME_REL * sc || e->kind != q->kind)
      return spec__fail(s, path, TITOP_E_DUPLICATE,
                        "parameter '%s' is already defined with nominal %.10g in [%.10g, %.10g]; here nominal %.10g in "
                        "[%.10g, %.10g]",
                        q->name, e->nominal, e->lo, e->hi, q->nominal, q->lo, q->hi);
    return TITOP_OK;
  }
  for (size_t k = 0; k < s->nconst; k++)
    if (strcmp(s->consts[k].name, q->name) == 0)
      return spec__fail(s, path, TITOP_E_DUPLICATE, "'%s' is both a constant and a parameter", q->name);
  if (s->nparam == s->param_cap) {
    size_t cap = s->param_cap ? 2 * s->param_cap : 16;
    titop_param **np = realloc(s->params, cap * sizeof *np);
    if (!np) return spec__fail(s, path, TITOP_E_NOMEM, "out of memory");
    s->params = np;
    s->param_cap = cap;
  }
  titop_param *d = malloc(sizeof *d);
  if (!d) return spec__fail(s, path, TITOP_E_NOMEM, "out of memory");
  *d = *q;
  d->name = NULL;
  d->unit = NULL;
  char *nm = NULL, *un = NULL;
  if (titop__strdup(q->name, &nm) < 0 || titop__strdup(q->unit, &un) < 0) {
    free(nm);
    free(d);
    return spec__fail(s, path, TITOP_E_NOMEM, "out of memory");
  }
  d->name = nm;
  d->unit = un;
  s->params[s->nparam++] = d;
  return TITOP_OK;
}

static titop_status read_param(titop_spec *s, const cJSON *o, spec_path *p) {
  titop_param q;
  memset(&q, 0, sizeof q);
  q.name = o->string;
  titop_status st = spec__num_field(s, o, "nominal", 0.0, p, &q.nominal);
  if (st < 0) return st;
  const cJSON *range = cJSON_GetObjectItemCaseSensitive(o, "range");
  const cJSON *pct = cJSON_GetObjectItemCaseSensitive(o, "percent");
  const cJSON *delta = cJSON_GetObjectItemCaseSensitive(o, "delta");
  int forms = !!range + !!pct + !!delta;
  if (forms != 1)
    return spec__fail(s, p, TITOP_E_SPEC, "give exactly one of range, percent or delta (found %d)", forms);
  if (range) {
    double r[2];
    if ((st = spec__vec_field(s, o, "range", 2, NULL, p, r)) < 0) return st;
    q.lo = r[0];
    q.hi = r[1];
  } else {
    double h;
    if ((st = spec__num_field(s, o, pct ? "percent" : "delta", 0.0, p, &h)) < 0) return st;
    size_t l = spec__path_key(p, pct ? "percent" : "delta");
    if (!(h > 0.0)) st = spec__fail(s, p, TITOP_E_RANGE, "must be > 0 (found %g)", h);
    if (st >= 0 && pct && q.nominal == 0.0)
      st = spec__fail(s, p, TITOP_E_RANGE, "a percentage of a zero nominal is an empty range: use range or delta");
    spec__path_pop(p, l);
    if (st < 0) return st;
    if (pct) h = fabs(q.nominal) * h / 100.0;
    q.lo = q.nominal - h;
    q.hi = q.nominal + h;
  }
  if (!(q.lo < q.hi)) {
    size_t l = spec__path_key(p, "range");
    st = spec__fail(s, p, TITOP_E_RANGE, "inverted or empty range [%g, %g]: needs lo < hi", q.lo, q.hi);
    spec__path_pop(p, l);
    return st;
  }
  if (!(q.nominal >= q.lo && q.nominal <= q.hi)) {
    size_t l = spec__path_key(p, "nominal");
    st = spec__fail(s, p, TITOP_E_OUTOFRANGE, "nominal %g outside the range [%g, %g]", q.nominal, q.lo, q.hi);
    spec__path_pop(p, l);
    return st;
  }
  const cJSON *kind = cJSON_GetObjectItemCaseSensitive(o, "kind");
  q.kind = kind && strcmp(kind->valuestring, "varying") == 0 ? TITOP_PARAM_VARYING : TITOP_PARAM_UNCERTAIN;
  const cJSON *unit = cJSON_GetObjectItemCaseSensitive(o, "unit");
  q.unit = unit ? unit->valuestring : NULL;
  const cJSON *dist = cJSON_GetObjectItemCaseSensitive(o, "distribution");
  const cJSON *sig = cJSON_GetObjectItemCaseSensitive(o, "sigma");
  if (dist && strcmp(dist->valuestring, "normal") == 0) {
    q.dist = TITOP_DIST_NORMAL;
    if (!sig) return spec__fail(s, p, TITOP_E_SPEC, "a normal distribution needs sigma");
    if ((st = spec__num_field(s, o, "sigma", 0.0, p, &q.sigma)) < 0) return st;
    if (!(q.sigma > 0.0)) {
      size_t l = spec__path_key(p, "sigma");
      st = spec__fail(s, p, TITOP_E_RANGE, "must be > 0 (found %g)", q.sigma);
      spec__path_pop(p, l);
      return st;
    }
  } else if (sig) {
    size_t l = spec__path_key(p, "sigma");
    st = spec__fail(s, p, TITOP_E_SPEC, "sigma is only used with \"distribution\": \"normal\"");
    spec__path_pop(p, l);
    return st;
  }
  if (spec__find_param(s, q.name) >= 0) return spec__fail(s, p, TITOP_E_DUPLICATE, "parameter defined twice");
  return spec__add_param(s, &q, p);
}

static titop_status read_params(titop_spec *s, spec_path *p) {
  const cJSON *ps = cJSON_GetObjectItemCaseSensitive(s->root, "parameters");
  if (!ps) return TITOP_OK;
  size_t l0 = spec__path_key(p, "parameters");
  titop_status st = TITOP_OK;
  for (const cJSON *o = ps->child; o && st >= 0; o = o->next) {
    size_t l = spec__path_key(p, o->string);
    st = read_param(s, o, p);
    spec__path_pop(p, l);
  }
  spec__path_pop(p, l0);
  return st;
}

/* ---- every expression parses ----------------------------------------------------------- */

static titop_status check_expr(const titop_spec *s, const cJSON *n, int allow, spec_path *p) {
  if (!cJSON_IsString(n)) return TITOP_OK;
  spec_value v;
  titop_status st = spec__expr(s, n->valuestring, allow, p, &v);
  spec__value_free(&v);
  return st;
}

/* Walk the document with its schema and evaluate every expression once, so that a spec
 * with an unknown name or a malformed expression anywhere fails on reading. */
static titop_status walk_exprs(const titop_spec *s, const cJSON *n, const spec_type *t, spec_path *p) {
  titop_status st = TITOP_OK;
  switch (t->kind) {
    case SK_NUMBER:
      return check_expr(s, n, 0, p);
    case SK_QTY:
      return check_expr(s, n, 1, p);
    case SK_VEC:
    case SK_NUMS:
    case SK_QVEC:
    case SK_QTYS: {
      int allow = t->kind == SK_QVEC || t->kind == SK_QTYS;
      if (!cJSON_IsArray(n)) return check_expr(s, n, allow, p);
      size_t i = 0;
      for (const cJSON *c = n->child; c && st >= 0; c = c->next, i++) {
        size_t l = spec__path_index(p, i);
        st = check_expr(s, c, allow, p);
        spec__path_pop(p, l);
      }
      return st;
    }
    case SK_OBJECT:
    case SK_VARIANT: {
      for (const cJSON *c = n->child; c && st >= 0; c = c->next) {
        const spec_field *f = NULL;
        for (const spec_field *g = t->fields; g && g->name && !f; g++)
          if (strcmp(g->name, c->string) == 0) f = g;
        if (!f && t->kind == SK_VARIANT) {
          const cJSON *tag = cJSON_GetObjectItemCaseSensitive(n, "type");
          for (const spec_variant *v = t->variants; v->tag && !f; v++)
            if (strcmp(v->tag, tag->valuestring) == 0)
              for (const spec_field *g = v->fields; g->name && !f; g++)
                if (strcmp(g->name, c->string) == 0) f = g;
        }
        if (!f || (n == s->root && strcmp(c->string, "constants") == 0)) continue; /* constants: read in order */
        size_t l = spec__path_key(p, c->string);
        st = walk_exprs(s, c, f->type, p);
        spec__path_pop(p, l);
      }
      return st;
    }
    case SK_ARRAY:
    case SK_MAP: {
      size_t i = 0;
      for (const cJSON *c = n->child; c && st >= 0; c = c->next, i++) {
        size_t l = t->kind == SK_ARRAY ? spec__path_index(p, i) : spec__path_key(p, c->string);
        st = walk_exprs(s, c, t->items, p);
        spec__path_pop(p, l);
      }
      return st;
    }
    default:
      return TITOP_OK;
  }
}

/* ---- geometry helpers --------------------------------------------------------------------- */

/* An orientation object to a rotation (column-major, v_parent = R v_child). */
titop_status spec__rotation(const titop_spec *s, const cJSON *o, spec_path *p, double r[9]) {
  static const double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(r, eye, sizeof eye);
  if (!o) return TITOP_OK;
  const cJSON *dcm = cJSON_GetObjectItemCaseSensitive(o, "dcm");
  const cJSON *axis = cJSON_GetObjectItemCaseSensitive(o, "axis");
  const cJSON *angle = cJSON_GetObjectItemCaseSensitive(o, "angle");
  const cJSON *seq = cJSON_GetObjectItemCaseSensitive(o, "sequence");
  int forms = !!dcm + !!(axis || angle) + !!seq;
  if (forms != 1) return spec__fail(s, p, TITOP_E_SPEC, "give exactly one of dcm, axis and angle, or sequence");
  titop_status st = TITOP_OK;
  if (dcm) {
    double *m = NULL;
    size_t nr, nc;
    size_t l = spec__path_key(p, "dcm");
    st = spec__matrix(s, dcm, 3, 3, p, &m, &nr, &nc);
    if (st >= 0) {
      memcpy(r, m, 9 * sizeof *r);
      if (titop_geom_check_dcm(r, 1e-9) < 0) st = spec__fail(s, p, TITOP_E_SPEC, "not a rotation matrix (R^T R = I, det R = +1, to 1e-9)");
    }
    free(m);
    spec__path_pop(p, l);
    return st;
  }
  const cJSON *items = seq ? seq->child : o;
  size_t i = 0;
  for (const cJSON *it = items; it && st >= 0; it = seq ? it->next : NULL, i++) {
    size_t l = seq ? spec__path_key(p, "sequence") : p->len;
    if (seq) spec__path_index(p, i);
    double ax[3], th = 0.0, ri[9], acc[9];
    if (!cJSON_GetObjectItemCaseSensitive(it, "axis") || !cJSON_GetObjectItemCaseSensitive(it, "angle"))
      st = spec__fail(s, p, TITOP_E_SPEC, "a rotation needs both axis and angle");
    if (st >= 0) st = spec__vec_field(s, it, "axis", 3, NULL, p, ax);
    if (st >= 0) st = spec__num_field(s, it, "angle", 0.0, p, &th);
    if (st >= 0) {
      double nn = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
      if (!(nn > 0.0)) {
        size_t la = spec__path_key(p, "axis");
        st = spec__fail(s, p, TITOP_E_SPEC, "zero axis");
        spec__path_pop(p, la);
      } else {
        for (int k = 0; k < 3; k++) ax[k] /= nn;
        titop_geom_rot_axis(ax, th, ri);
        for (int a = 0; a < 3; a++) /* acc = r ri */
          for (int b = 0; b < 3; b++)
            acc[a + 3 * b] = r[a] * ri[3 * b] + r[a + 3] * ri[1 + 3 * b] + r[a + 6] * ri[2 + 3 * b];
        memcpy(r, acc, sizeof acc);
      }
    }
    spec__path_pop(p, l);
  }
  return st;
}

/* A direction field: non-zero, returned normalised. */
titop_status spec__unit_field(const titop_spec *s, const cJSON *o, const char *key, spec_path *p, double u[3]) {
  titop_status st = spec__vec_field(s, o, key, 3, NULL, p, u);
  if (st < 0) return st;
  double nn = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  if (!(nn > 0.0)) {
    size_t l = spec__path_key(p, key);
    st = spec__fail(s, p, TITOP_E_SPEC, "a direction cannot be zero");
    spec__path_pop(p, l);
    return st;
  }
  for (int k = 0; k < 3; k++) u[k] /= nn;
  return TITOP_OK;
}

/* ---- bodies, ports and mounts --------------------------------------------------------------- */

static long find_body(const titop_spec *s, const char *name) {
  for (size_t i = 0; i < s->nbody; i++)
    if (strcmp(s->bodies[i].name, name) == 0) return (long)i;
  return -1;
}

static long find_port(const spec_body *b, const char *name) {
  for (size_t k = 0; k < b->nports; k++)
    if (strcmp(b->port_names[k], name) == 0) return (long)k;
  return -1;
}

static titop_status add_port(titop_spec *s, spec_body *b, const char *name, const double pt[3], spec_path *p) {
  char **nn = realloc(b->port_names, (b->nports + 1) * sizeof *nn);
  if (!nn) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  b->port_names = nn;
  double *np = realloc(b->port_points, 3 * (b->nports + 1) * sizeof *np);
  if (!np) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  b->port_points = np;
  if (titop__strdup(name, &b->port_names[b->nports]) < 0) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  memcpy(b->port_points + 3 * b->nports, pt, 3 * sizeof *pt);
  b->nports++;
  return TITOP_OK;
}

static titop_status read_bodies(titop_spec *s, spec_path *p) {
  const cJSON *bs = cJSON_GetObjectItemCaseSensitive(s->root, "bodies");
  size_t n = (size_t)cJSON_GetArraySize(bs);
  size_t l0 = spec__path_key(p, "bodies");
  titop_status st = TITOP_OK;
  if (n == 0) st = spec__fail(s, p, TITOP_E_SPEC, "a spacecraft needs at least one body");
  s->bodies = calloc(n ? n : 1, sizeof *s->bodies);
  if (!s->bodies) st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  size_t i = 0;
  for (const cJSON *o = bs->child; o && st >= 0; o = o->next, i++) {
    size_t l = spec__path_index(p, i);
    spec_body *b = &s->bodies[i];
    b->node = o;
    b->parent = SIZE_MAX;
    const char *name = cJSON_GetObjectItemCaseSensitive(o, "name")->valuestring;
    if (find_body(s, name) >= 0) {
      size_t ln = spec__path_key(p, "name");
      st = spec__fail(s, p, TITOP_E_DUPLICATE, "body '%s' is defined twice (first at bodies[%ld])", name, find_body(s, name));
      spec__path_pop(p, ln);
    }
    if (st >= 0 && titop__strdup(name, &b->name) < 0) st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
    if (st >= 0) s->nbody++;
    const cJSON *ports = cJSON_GetObjectItemCaseSensitive(o, "ports");
    if (ports && st >= 0) {
      size_t lp = spec__path_key(p, "ports");
      for (const cJSON *q = ports->child; q && st >= 0; q = q->next) {
        size_t lq = spec__path_key(p, q->string);
        double pt[3];
        if (strcmp(q->string, "P") == 0) st = spec__fail(s, p, TITOP_E_SPEC, "'P' is the parent port; name child ports otherwise");
        if (st >= 0) st = spec__vec_field(s, ports, q->string, 3, NULL, p, pt);
        spec__path_pop(p, lq);
        if (st >= 0) st = add_port(s, b, q->string, pt, p);
      }
      spec__path_pop(p, lp);
    }
    if (st >= 0) {
      size_t lr = spec__path_key(p, "orientation");
      st = spec__rotation(s, cJSON_GetObjectItemCaseSensitive(o, "orientation"), p, b->rot);
      spec__path_pop(p, lr);
    }
    spec__path_pop(p, l);
  }
  /* parents and ports, once every body is known */
  i = 0;
  size_t nroot = 0;
  for (const cJSON *o = bs->child; o && st >= 0; o = o->next, i++) {
    size_t l = spec__path_index(p, i);
    spec_body *b = &s->bodies[i];
    const cJSON *par = cJSON_GetObjectItemCaseSensitive(o, "parent");
    const cJSON *port = cJSON_GetObjectItemCaseSensitive(o, "port");
    if (!par) {
      if (port) st = spec__fail(s, p, TITOP_E_SPEC, "'port' without 'parent'");
      if (cJSON_GetObjectItemCaseSensitive(o, "joint"))
        st = spec__fail(s, p, TITOP_E_SPEC, "the root body cannot have a joint (it has no parent)");
      s->root_body = i;
      nroot++;
    } else {
      size_t lk = spec__path_key(p, "parent");
      long ip = find_body(s, par->valuestring);
      if (ip < 0) st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "unknown parent body '%s'", par->valuestring);
      if (st >= 0 && (size_t)ip == i) st = spec__fail(s, p, TITOP_E_SPEC, "a body cannot be its own parent");
      spec__path_pop(p, lk);
      if (st >= 0 && !port) st = spec__fail(s, p, TITOP_E_SPEC, "missing 'port': the child port of '%s' this body sits on", par->valuestring);
      if (st >= 0) {
        lk = spec__path_key(p, "port");
        if (find_port(&s->bodies[ip], port->valuestring) < 0)
          st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "body '%s' has no port '%s'", par->valuestring, port->valuestring);
        for (size_t j = 0; j < i && st >= 0; j++)
          if (s->bodies[j].parent == (size_t)ip && strcmp(s->bodies[j].port, port->valuestring) == 0)
            st = spec__fail(s, p, TITOP_E_SPEC, "port '%s' of '%s' already carries body '%s'", port->valuestring,
                            par->valuestring, s->bodies[j].name);
        spec__path_pop(p, lk);
      }
      if (st >= 0) {
        b->parent = (size_t)ip;
        b->port = port->valuestring;
      }
    }
    spec__path_pop(p, l);
  }
  if (st >= 0 && nroot != 1)
    st = spec__fail(s, p, TITOP_E_SPEC, nroot ? "%zu bodies have no parent: a spacecraft has one root"
                                               : "every body has a parent (%zu roots): the bodies form a cycle",
                    nroot);
  /* cycles: following parents from any body must reach the root within n steps */
  for (size_t k = 0; k < s->nbody && st >= 0; k++) {
    size_t j = k, steps = 0;
    while (j != SIZE_MAX && steps <= s->nbody) j = s->bodies[j].parent, steps++;
    if (j != SIZE_MAX) {
      size_t l = spec__path_index(p, k);
      st = spec__fail(s, p, TITOP_E_SPEC, "body '%s' is on a cycle of parents (it never reaches the root)", s->bodies[k].name);
      spec__path_pop(p, l);
    }
  }
  const cJSON *root = cJSON_GetObjectItemCaseSensitive(s->root, "root");
  spec__path_pop(p, l0);
  if (st >= 0 && root && strcmp(root->valuestring, s->bodies[s->root_body].name) != 0) {
    size_t l = spec__path_key(p, "root");
    st = spec__fail(s, p, TITOP_E_SPEC, "the root of the tree is '%s', not '%s'", s->bodies[s->root_body].name,
                    root->valuestring);
    spec__path_pop(p, l);
  }
  return st;
}

/* A port can be created at any point of a body whose ports move rigidly (every element but
 * an inline flexible body, whose ports need their mode shapes, and an FE body, whose ports need
 * their tied DOFs; a beam's must be on a node). */
static int rigid_like(const cJSON *body) {
  const char *t = cJSON_GetObjectItemCaseSensitive(body, "type")->valuestring;
  return strcmp(t, "flexible") != 0 && strcmp(t, "fem") != 0;
}

/* A sensor or thruster: its body, and the port it uses (declared and free, or created). */
static titop_status read_mount(titop_spec *s, const cJSON *o, int thruster, spec_path *p) {
  spec_mount *m = &s->mounts[s->nmount];
  memset(m, 0, sizeof *m);
  m->optics = -1;
  titop_status st = TITOP_OK;
  const char *name = cJSON_GetObjectItemCaseSensitive(o, "name")->valuestring;
  for (size_t k = 0; k < s->nmount; k++)
    if (strcmp(s->mounts[k].name, name) == 0) {
      size_t l = spec__path_key(p, "name");
      st = spec__fail(s, p, TITOP_E_DUPLICATE, "'%s' names another %s already", name,
                      s->mounts[k].thruster ? "thruster" : "sensor");
      spec__path_pop(p, l);
      return st;
    }
  if (titop__strdup(name, &m->name) < 0) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  s->nmount++;
  m->thruster = thruster;
  static const double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(m->rot, eye, sizeof eye);
  if (!thruster) {
    static const char *const kinds[] = {"gyro", "star_tracker", "accelerometer", "fgs", "tachometer"};
    const char *t = cJSON_GetObjectItemCaseSensitive(o, "type")->valuestring;
    for (int k = 0; k < 5; k++)
      if (strcmp(t, kinds[k]) == 0) m->kind = (titop_sensor_kind)k;
    size_t l = spec__path_key(p, "orientation");
    st = spec__rotation(s, cJSON_GetObjectItemCaseSensitive(o, "orientation"), p, m->rot);
    spec__path_pop(p, l);
    if (st < 0) return st;
  } else {
    if ((st = spec__unit_field(s, o, "direction", p, m->dir)) < 0) return st;
  }
  const cJSON *body = cJSON_GetObjectItemCaseSensitive(o, "body");
  const cJSON *port = cJSON_GetObjectItemCaseSensitive(o, "port");
  const cJSON *pos = cJSON_GetObjectItemCaseSensitive(o, "position");
  if (!thruster && m->kind == TITOP_SENSOR_TACHOMETER) {
    const cJSON *w = cJSON_GetObjectItemCaseSensitive(o, "wheel");
    size_t l = spec__path_key(p, "wheel");
    long iw = find_body(s, w->valuestring);
    if (iw < 0)
      st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "unknown wheel '%s'", w->valuestring);
    else if (strcmp(cJSON_GetObjectItemCaseSensitive(s->bodies[iw].node, "type")->valuestring, "wheel") != 0)
      st = spec__fail(s, p, TITOP_E_SPEC, "body '%s' is not a wheel", w->valuestring);
    spec__path_pop(p, l);
    if (st >= 0 && (body || port || pos))
      st = spec__fail(s, p, TITOP_E_SPEC, "a tachometer measures its wheel: no body, port or position");
    m->body = iw < 0 ? 0 : (size_t)iw;
    return st;
  }
  if (cJSON_GetObjectItemCaseSensitive(o, "telescope")) { /* resolved by spec__read_optics */
    if (thruster || m->kind != TITOP_SENSOR_FGS) {
      size_t l = spec__path_key(p, "telescope");
      st = spec__fail(s, p, TITOP_E_SPEC, "only a fine guidance sensor (type fgs) measures a telescope");
      spec__path_pop(p, l);
      return st;
    }
    if (body || port || pos)
      return spec__fail(s, p, TITOP_E_SPEC, "an FGS on a telescope measures its line of sight: no body, port or position");
    m->optics = -2;
    return TITOP_OK;
  }
  st = spec__mount_port(s, o, m->name, "a sensor or thruster", NULL, NULL, p, &m->body, &m->port, &m->created);
  for (size_t k = 0; k + 1 < s->nmount && st >= 0 && !m->created; k++)
    if (s->mounts[k].body == m->body && strcmp(s->mounts[k].port, m->port) == 0) {
      size_t l = spec__path_key(p, "port");
      st = spec__fail(s, p, TITOP_E_SPEC, "port '%s' is used by '%s' already", m->port, s->mounts[k].name);
      spec__path_pop(p, l);
    }
  return st;
}

titop_status spec__mount_port(titop_spec *s, const cJSON *o, const char *create, const char *who, const double *at,
                              const char *at_key, spec_path *p, size_t *body, char **port_name, int *created) {
  const cJSON *body_f = cJSON_GetObjectItemCaseSensitive(o, "body");
  const cJSON *port = cJSON_GetObjectItemCaseSensitive(o, "port");
  const cJSON *pos = cJSON_GetObjectItemCaseSensitive(o, "position");
  titop_status st = TITOP_OK;
  *created = 0;
  if (!body_f) return spec__fail(s, p, TITOP_E_SPEC, "missing required field 'body'");
  size_t l = spec__path_key(p, "body");
  long ib = find_body(s, body_f->valuestring);
  if (ib < 0) st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "unknown body '%s'", body_f->valuestring);
  spec__path_pop(p, l);
  if (st < 0) return st;
  *body = (size_t)ib;
  spec_body *b = &s->bodies[ib];
  if (!at && !!port == !!pos) return spec__fail(s, p, TITOP_E_SPEC, "give exactly one of port and position");
  if (port) {
    l = spec__path_key(p, "port");
    if (find_port(b, port->valuestring) < 0)
      st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "body '%s' has no port '%s'", b->name, port->valuestring);
    for (size_t j = 0; j < s->nbody && st >= 0; j++)
      if (s->bodies[j].parent == (size_t)ib && strcmp(s->bodies[j].port, port->valuestring) == 0)
        st = spec__fail(s, p, TITOP_E_SPEC, "port '%s' carries body '%s'; %s needs a free port", port->valuestring,
                        s->bodies[j].name, who);
    spec__path_pop(p, l);
    if (st >= 0 && titop__strdup(port->valuestring, port_name) < 0) st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
    return st;
  }
  if (!rigid_like(b->node)) {
    l = spec__path_key(p, at ? at_key : "position");
    st = spec__fail(s, p, TITOP_E_SPEC,
                    "body '%s' is flexible: mount on one of its ports (with its mode shapes), not at a position", b->name);
    spec__path_pop(p, l);
    return st;
  }
  double pt[3];
  if (at)
    memcpy(pt, at, sizeof pt);
  else if ((st = spec__vec_field(s, o, "position", 3, NULL, p, pt)) < 0)
    return st;
  if (find_port(b, create) >= 0) {
    l = spec__path_key(p, "name");
    st = spec__fail(s, p, TITOP_E_DUPLICATE, "body '%s' already has a port '%s'", b->name, create);
    spec__path_pop(p, l);
    return st;
  }
  if ((st = add_port(s, b, create, pt, p)) < 0) return st;
  *created = 1;
  return titop__strdup(create, port_name) < 0 ? spec__fail(s, p, TITOP_E_NOMEM, "out of memory") : TITOP_OK;
}

static titop_status read_mounts(titop_spec *s, spec_path *p) {
  const cJSON *sen = cJSON_GetObjectItemCaseSensitive(s->root, "sensors");
  const cJSON *thr = cJSON_GetObjectItemCaseSensitive(s->root, "thrusters");
  size_t n = (sen ? (size_t)cJSON_GetArraySize(sen) : 0) + (thr ? (size_t)cJSON_GetArraySize(thr) : 0);
  s->mounts = calloc(n ? n : 1, sizeof *s->mounts);
  if (!s->mounts) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  titop_status st = TITOP_OK;
  const cJSON *lists[2] = {sen, thr};
  const char *keys[2] = {"sensors", "thrusters"};
  for (int t = 0; t < 2 && st >= 0; t++) {
    if (!lists[t]) continue;
    size_t l0 = spec__path_key(p, keys[t]), i = 0;
    for (const cJSON *o = lists[t]->child; o && st >= 0; o = o->next, i++) {
      size_t l = spec__path_index(p, i);
      st = read_mount(s, o, t, p);
      spec__path_pop(p, l);
    }
    spec__path_pop(p, l0);
  }
  return st;
}

/* ---- reading ---------------------------------------------------------------------------- */

static titop_status read_spec(titop_spec *s) {
  spec_path p;
  spec__path_init(&p, NULL);
  titop_status st = spec__parse(s);
  if (st < 0) return st;
  if ((st = spec__validate(s, s->root, &spec__schema_root, &p)) < 0) return st;
  const cJSON *ver = cJSON_GetObjectItemCaseSensitive(s->root, "titop");
  if (ver->valuedouble != 1.0) {
    spec__path_key(&p, "titop");
    return spec__fail(s, &p, TITOP_E_SPEC, "format version %g: this reader knows version 1", ver->valuedouble);
  }
  const cJSON *nm = cJSON_GetObjectItemCaseSensitive(s->root, "name");
  if (titop__strdup(nm ? nm->valuestring : "", &s->name) < 0) return spec__fail(s, &p, TITOP_E_NOMEM, "out of memory");
  if ((st = read_constants(s, &p)) < 0) return st;
  if ((st = read_params(s, &p)) < 0) return st;
  if ((st = walk_exprs(s, s->root, &spec__schema_root, &p)) < 0) return st;
  if ((st = read_bodies(s, &p)) < 0) return st;
  if ((st = read_mounts(s, &p)) < 0) return st;
  if ((st = spec__read_optics(s, &p)) < 0) return st;
  titop_status warn = TITOP_OK;
  size_t l0 = spec__path_key(&p, "bodies");
  for (size_t i = 0; i < s->nbody && st >= 0; i++) {
    size_t l = spec__path_index(&p, i);
    st = spec__construct_body(s, i, &p);
    if (st > 0 && warn == TITOP_OK) warn = st;
    spec__path_pop(&p, l);
  }
  spec__path_pop(&p, l0);
  return st < 0 ? st : warn;
}

static titop_status new_spec(const char *origin, titop_spec **out) {
  titop_spec *s = calloc(1, sizeof *s);
  if (!s) return TITOP_RAISE(TITOP_E_NOMEM, "out of memory");
  const char *o = origin ? origin : "<string>";
  if (titop__strdup(o, &s->origin) < 0) {
    free(s);
    return TITOP_RAISE(TITOP_E_NOMEM, "out of memory");
  }
  const char *slash = origin ? strrchr(origin, '/') : NULL;
  size_t dl = slash ? (size_t)(slash - origin) : 0;
  s->dir = malloc(dl + 2);
  if (!s->dir) {
    titop_spec_free(s);
    return TITOP_RAISE(TITOP_E_NOMEM, "out of memory");
  }
  if (slash && dl == 0)
    strcpy(s->dir, "/");
  else {
    memcpy(s->dir, origin ? origin : "", dl);
    s->dir[dl] = '\0';
  }
  *out = s;
  return TITOP_OK;
}

titop_status spec__read_doc(const char *path, const char *text, size_t len, const char *origin, const spec_type *schema,
                           titop_spec **out) {
  *out = NULL;
  titop_spec *s = NULL;
  titop_status st = new_spec(path ? path : origin, &s);
  if (st < 0) return st;
  if (path)
    st = spec__load_text(path, &s->text, &s->text_len);
  else if (!(s->text = malloc(len + 1)))
    st = TITOP_RAISE(TITOP_E_NOMEM, "out of memory");
  else {
    memcpy(s->text, text, len);
    s->text[len] = '\0';
    s->text_len = len;
  }
  spec_path p;
  spec__path_init(&p, NULL);
  if (st >= 0) st = spec__parse(s);
  if (st >= 0) st = spec__validate(s, s->root, schema, &p);
  if (st >= 0) st = read_constants(s, &p);
  if (st < 0) {
    titop_spec_free(s);
    return st;
  }
  *out = s;
  return st;
}

titop_status titop_spec_read_string(const char *text, size_t len, const char *origin, titop_spec **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!text) TITOP_FAIL(TITOP_E_NULL, "text is NULL");
  titop_spec *s = NULL;
  titop_status st = new_spec(origin, &s);
  if (st < 0) return st;
  s->text = malloc(len + 1);
  if (!s->text) {
    titop_spec_free(s);
    TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  }
  memcpy(s->text, text, len);
  s->text[len] = '\0';
  s->text_len = len;
  st = read_spec(s);
  if (st < 0) {
    titop_spec_free(s);
    return st;
  }
  *out = s;
  return st;
}

titop_status titop_spec_read_file(const char *path, titop_spec **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  char *text = NULL;
  size_t len = 0;
  titop_status st = spec__load_text(path, &text, &len);
  if (st < 0) return st;
  titop_spec *s = NULL;
  st = new_spec(path, &s);
  if (st < 0) {
    free(text);
    return st;
  }
  s->text = text;
  s->text_len = len;
  st = read_spec(s);
  if (st < 0) {
    titop_spec_free(s);
    return st;
  }
  *out = s;
  return st;
}
