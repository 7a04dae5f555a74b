/* spec_qty.c -- the quantities of a body's description (numbers, parameters, expressions)
 * read from its JSON fields with their JSON paths and sign rules, and the storage that keeps
 * them (and the arrays an element spec points into) with the body (spec_store).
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

/* The LFTs of expression quantities and the arrays an element spec points into live in the
 * body's store as long as the spec (the simulator reads them). */

void spec__elem_free(spec_elem *e) {
  for (size_t i = 0; i < e->store.nlft; i++) titop_lft_free(e->store.lft[i]);
  for (size_t i = 0; i < e->store.nbuf; i++) free(e->store.buf[i]);
  free(e->store.lft);
  free(e->store.buf);
  titop_modal_free(e->modal);
  memset(e, 0, sizeof *e);
}

const spec_elem *spec__elem(const titop_spec *s, size_t i) { return s && i < s->nbody ? &s->bodies[i].elem : NULL; }

/* Take ownership of a malloc'd array (freed with the spec). */
titop_status spec__store_keep(const titop_spec *s, spec_path *p, spec_store *a, void *ptr) {
  if (!ptr) return TITOP_OK;
  if (a->nbuf == a->capbuf) {
    size_t cap = a->capbuf ? 2 * a->capbuf : 8;
    void **nb = realloc(a->buf, cap * sizeof *nb);
    if (!nb) {
      free(ptr);
      return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
    }
    a->buf = nb;
    a->capbuf = cap;
  }
  a->buf[a->nbuf++] = ptr;
  return TITOP_OK;
}

titop_status spec__store_keep_all(const titop_spec *s, spec_path *p, spec_store *a, size_t n, void *const *ptrs) {
  titop_status st = TITOP_OK;
  for (size_t k = 0; k < n; k++)
    if (st >= 0)
      st = spec__store_keep(s, p, a, ptrs[k]);
    else
      free(ptrs[k]); /* after a failure: the rest are not kept, nor leaked */
  return st;
}

titop_status spec__keep_lft(const titop_spec *s, spec_path *p, spec_store *a, titop_lft *l) {
  if (a->nlft == a->caplft) {
    size_t cap = a->caplft ? 2 * a->caplft : 16;
    titop_lft **nv = realloc(a->lft, cap * sizeof *nv);
    if (!nv) {
      titop_lft_free(l);
      return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
    }
    a->lft = nv;
    a->caplft = cap;
  }
  a->lft[a->nlft++] = l;
  return TITOP_OK;
}

const cJSON *spec__field(const cJSON *o, const char *key) { return cJSON_GetObjectItemCaseSensitive(o, key); }

/* ---- quantities ------------------------------------------------------------------------ */

titop_status spec__qty_of(const titop_spec *s, const cJSON *n, spec_path *p, spec_store *a, titop_qty *q) {
  if (cJSON_IsNumber(n)) {
    *q = titop_qty_num(n->valuedouble);
    return TITOP_OK;
  }
  long ip = spec__find_param(s, n->valuestring);
  if (ip >= 0) { /* a bare parameter name: the element sees the parameter itself */
    *q = titop_qty_par(s->params[ip]);
    return TITOP_OK;
  }
  spec_value v;
  titop_status st = spec__expr(s, n->valuestring, 1, p, &v);
  if (st < 0) return st;
  if (!v.lft) {
    *q = titop_qty_num(v.num);
    return TITOP_OK;
  }
  if ((st = spec__keep_lft(s, p, a, v.lft)) < 0) return st;
  *q = titop_qty_expr(v.lft);
  return TITOP_OK;
}

/* Field `key` of o as a quantity; def when absent (NULL def: required). */
titop_status spec__qty_field(const titop_spec *s, const cJSON *o, const char *key, const titop_qty *def,
                              spec_path *p, spec_store *a, titop_qty *q) {
  const cJSON *n = spec__field(o, key);
  if (!n) {
    if (!def) return spec__fail(s, p, TITOP_E_SPEC, "missing required field '%s'", key);
    *q = *def;
    return TITOP_OK;
  }
  size_t l = spec__path_key(p, key);
  titop_status st = spec__qty_of(s, n, p, a, q);
  spec__path_pop(p, l);
  return st;
}

/* The extreme values of a quantity over the parameter box. */
titop_status spec__qty_bounds(const titop_qty *q, double *lo, double *hi) {
  if (q->par) {
    *lo = q->par->lo;
    *hi = q->par->hi;
    return TITOP_OK;
  }
  if (q->expr) return spec__box_min(q->expr, lo, hi);
  *lo = *hi = q->value;
  return TITOP_OK;
}

/* A quantity that must be > 0 (strict) or >= 0 over the whole parameter box. */
titop_status spec__sign_check(const titop_spec *s, const titop_qty *q, int strict, spec_path *p, const char *key) {
  double lo, hi;
  titop_status st = spec__qty_bounds(q, &lo, &hi);
  size_t l = key ? spec__path_key(p, key) : p->len;
  if (st < 0)
    st = spec__wrap(s, p, st);
  else if (strict ? !(lo > 0.0) : !(lo >= 0.0)) {
    if (lo == hi)
      st = spec__fail(s, p, TITOP_E_RANGE, "%g must be %s 0", lo, strict ? ">" : ">=");
    else
      st = spec__fail(s, p, TITOP_E_RANGE, "ranges over [%g, %g]: must stay %s 0 over the parameter box", lo, hi,
                      strict ? ">" : ">=");
  }
  spec__path_pop(p, l);
  return st;
}

/* n quantities from an array (or a file of numbers) field; *count gets the length.
 * allowed: lengths accepted (a or b; 0 = any, then up to cap). */
titop_status spec__qvec_field(const titop_spec *s, const cJSON *o, const char *key, size_t a1, size_t a2, size_t cap,
                               spec_path *p, spec_store *a, titop_qty *q, size_t *count) {
  const cJSON *n = spec__field(o, key);
  size_t l = spec__path_key(p, key);
  titop_status st = TITOP_OK;
  size_t k = 0;
  if (cJSON_IsObject(n)) {
    double *m = NULL;
    size_t nr, nc;
    st = spec__matrix(s, n, 0, 0, p, &m, &nr, &nc);
    if (st >= 0 && nr != 1 && nc != 1) st = spec__fail(s, p, TITOP_E_DIM, "expected a vector, the file holds %zu x %zu", nr, nc);
    for (k = 0; st >= 0 && k < nr * nc; k++) {
      if (k >= cap) {
        st = spec__fail(s, p, TITOP_E_DIM, "more than %zu values", cap);
        break;
      }
      q[k] = titop_qty_num(m[k]);
    }
    free(m);
  } else if (cJSON_IsArray(n)) {
    for (const cJSON *c = n->child; c && st >= 0; c = c->next, k++) {
      if (k >= cap) {
        st = spec__fail(s, p, TITOP_E_DIM, "more than %zu values", cap);
        break;
      }
      size_t li = spec__path_index(p, k);
      st = spec__qty_of(s, c, p, a, &q[k]);
      spec__path_pop(p, li);
    }
  } else { /* a single value for all (SK_QTYS) */
    st = spec__qty_of(s, n, p, a, &q[0]);
    k = 1;
  }
  if (st >= 0 && (a1 || a2) && k != a1 && k != a2) {
    if (a2)
      st = spec__fail(s, p, TITOP_E_DIM, "expected %zu or %zu values, found %zu", a1, a2, k);
    else
      st = spec__fail(s, p, TITOP_E_DIM, "expected %zu values, found %zu", a1, k);
  }
  spec__path_pop(p, l);
  *count = k;
  return st;
}

/* A 3-vector of quantities (default zeros). */
titop_status spec__qvec3_field(const titop_spec *s, const cJSON *o, const char *key, spec_path *p, spec_store *a,
                                titop_qty q[3]) {
  for (int k = 0; k < 3; k++) q[k] = titop_qty_num(0.0);
  if (!spec__field(o, key)) return TITOP_OK;
  size_t n;
  return spec__qvec_field(s, o, key, 3, 0, 3, p, a, q, &n);
}

/* Inertia [xx yy zz] or [xx yy zz xy xz yz] (default zeros when not required). The nominal
 * tensor must be positive definite (a body) or semidefinite (allow_zero, a point-like part). */
titop_status spec__inertia_field(const titop_spec *s, const cJSON *o, const char *key, int allow_zero, spec_path *p,
                                  spec_store *a, titop_qty j[6]) {
  for (int k = 0; k < 6; k++) j[k] = titop_qty_num(0.0);
  if (!spec__field(o, key)) return allow_zero ? TITOP_OK : spec__fail(s, p, TITOP_E_SPEC, "missing required field '%s'", key);
  size_t n;
  titop_status st = spec__qvec_field(s, o, key, 3, 6, 6, p, a, j, &n);
  if (st < 0) return st;
  double v[6];
  int zero = 1;
  for (int k = 0; k < 6; k++) {
    if ((st = titop__qty_nominal("titop_spec", key, &j[k], &v[k])) < 0) return spec__wrap(s, p, st);
    zero = zero && v[k] == 0.0;
  }
  if (zero && allow_zero) return TITOP_OK;
  double jm[9] = {v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2]};
  size_t l = spec__path_key(p, key);
  st = titop__check_inertia("titop_spec", "nominal inertia", jm);
  if (st < 0) st = spec__wrap(s, p, st);
  spec__path_pop(p, l);
  return st;
}

titop_ports spec__ports_of(const spec_body *b) {
  titop_ports pr;
  pr.n = b->nports;
  pr.names = (const char *const *)b->port_names;
  pr.points = b->port_points;
  return pr;
}

