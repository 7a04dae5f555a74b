/* qty.c -- physical quantities (number, parameter or expression) and the
 * builder of rank-revealing terms q M used by every element (titop.md 10.1:
 * a quantity entering a constant matrix M occurs rank(M) times). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "titop/la.h"
#include "dense.h"
#include "err.h"
#include "elements_internal.h"
#include "lft/lft_internal.h"

int titop__qty_is_num(const titop_qty *q) { return !q->par && !q->expr; }

static titop_status check_qty(const char *func, const char *what, const titop_qty *q) {
  if (q->par && q->expr) return titop__err_set(TITOP_E_ARG, func, "%s: give a parameter or an expression, not both", what);
  if (titop__qty_is_num(q) && !isfinite(q->value))
    return titop__err_set(TITOP_E_NONFINITE, func, "%s = %g is not finite", what, q->value);
  if (q->expr) {
    size_t nx, nu, ny;
    titop_lft_dims(q->expr, &nx, NULL, &nu, &ny);
    if (nx || nu != 1 || ny != 1)
      return titop__err_set(TITOP_E_DIM, func, "%s: an expression must be a 1 x 1 static LFT (got %zu x %zu, %zu states)",
                            what, ny, nu, nx);
  }
  if (q->par) {
    titop_status st = titop_param_check(q->par);
    if (st != TITOP_OK) return titop__err_set(st, func, "%s: %s", what, titop_errmsg());
  }
  return TITOP_OK;
}

titop_status titop__qty_lft(const char *func, const char *what, const titop_qty *q, titop_lft **out) {
  titop_status st = check_qty(func, what, q);
  if (st != TITOP_OK) return st;
  if (q->par) st = titop_lft_new_param(q->par, out);
  else if (q->expr) st = titop_lft_copy(q->expr, out);
  else st = titop_lft_new_const(1, 1, &q->value, out);
  return st == TITOP_OK ? st : titop__err_wrap(st, func);
}

titop_status titop__qty_nominal(const char *func, const char *what, const titop_qty *q, double *value) {
  titop_status st = check_qty(func, what, q);
  if (st != TITOP_OK) return st;
  if (q->par) {
    *value = q->par->nominal;
  } else if (q->expr) {
    titop_ss *g = NULL;
    titop_mat d;
    st = titop_lft_nominal(q->expr, &g);
    if (st < 0) return titop__err_set(st, func, "%s: %s", what, titop_errmsg());
    titop_ss_get_abcd(g, NULL, NULL, NULL, &d);
    *value = TITOP_MAT(&d, 0, 0);
    titop_ss_free(g);
  } else {
    *value = q->value;
  }
  return TITOP_OK;
}

titop_status titop__qty_check_sign(const char *func, const char *what, const titop_qty *q, int strict,
                                   double *nominal) {
  double v = 0.0;
  titop_status st = titop__qty_nominal(func, what, q, &v);
  if (st != TITOP_OK) return st;
  const char *rel = strict ? ">" : ">=";
  if (strict ? !(v > 0.0) : !(v >= 0.0)) return titop__err_set(TITOP_E_RANGE, func, "%s = %g must be %s 0", what, v, rel);
  if (q->par && (strict ? !(q->par->lo > 0.0) : !(q->par->lo >= 0.0)))
    return titop__err_set(TITOP_E_RANGE, func, "%s: parameter '%s' range [%g, %g] must stay %s 0 over all of it", what,
                          q->par->name, q->par->lo, q->par->hi, rel);
  if (nominal) *nominal = v;
  return TITOP_OK;
}

titop_status titop__lft_term(const titop_lft *q, size_t ny, size_t nu, const double *m, titop_lft **out) {
  titop_status st = TITOP_OK;
  size_t p = ny < nu ? ny : nu, r = 0, nw;
  double *u = NULL, *s = NULL, *vt = NULL, *w = NULL, *lu = NULL, *rv = NULL;
  titop_lft *left = NULL, *right = NULL, *rep = NULL, *t = NULL;
  const titop_lft **copies = NULL;
  titop_lft_dims(q, NULL, &nw, NULL, NULL);
  if (nw == 0) { /* a number: scale the matrix */
    titop_ss *g = NULL;
    titop_mat d;
    TITOP_TRY(titop_lft_nominal(q, &g));
    titop_ss_get_abcd(g, NULL, NULL, NULL, &d);
    double c = TITOP_MAT(&d, 0, 0);
    titop_ss_free(g);
    TITOP_TRY(titop__mat_alloc(ny, nu, &w));
    for (size_t i = 0; i < ny * nu; i++) w[i] = c * m[i];
    TITOP_TRY(titop_lft_new_const(ny, nu, w, out));
    goto done;
  }
  TITOP_TRY(titop__mat_alloc(ny, nu, &w));
  TITOP_TRY(titop__mat_alloc(ny, p, &u));
  TITOP_TRY(titop__mat_alloc(p, 1, &s));
  TITOP_TRY(titop__mat_alloc(p, nu, &vt));
  titop__copy(ny, nu, m, ny, w, ny);
  {
    titop_mat wm, um, vm;
    titop_mat_wrap(w, ny, nu, ny, &wm);
    titop_mat_wrap(u, ny, p, ny, &um);
    titop_mat_wrap(vt, p, nu, p, &vm);
    TITOP_TRY(titop_la_svd(&wm, s, &um, &vm));
  }
  while (r < p && s[r] > (double)(ny > nu ? ny : nu) * DBL_EPSILON * s[0]) r++;
  if (r == 0) { /* q 0 = 0 */
    TITOP_TRY(titop__mat_alloc(ny, nu, &lu));
    TITOP_TRY(titop_lft_new_const(ny, nu, lu, out));
    goto done;
  }
  TITOP_TRY(titop__mat_alloc(ny, r, &lu));
  TITOP_TRY(titop__mat_alloc(r, nu, &rv));
  for (size_t k = 0; k < r; k++) {
    double g = sqrt(s[k]);
    for (size_t i = 0; i < ny; i++) lu[i + k * ny] = g * u[i + k * ny];
    for (size_t j = 0; j < nu; j++) rv[k + j * r] = g * vt[k + j * p];
  }
  TITOP_TRY(titop__calloc(r, sizeof *copies, &copies));
  for (size_t k = 0; k < r; k++) copies[k] = q;
  TITOP_TRY(titop__lft_append_list(copies, r, &rep)); /* q I_r */
  TITOP_TRY(titop_lft_new_const(ny, r, lu, &left));
  TITOP_TRY(titop_lft_new_const(r, nu, rv, &right));
  TITOP_TRY(titop_lft_mul(left, rep, &t));
  TITOP_TRY(titop_lft_mul(t, right, out));
done:
  free(u);
  free(s);
  free(vt);
  free(w);
  free(lu);
  free(rv);
  free(copies);
  titop_lft_free(left);
  titop_lft_free(right);
  titop_lft_free(rep);
  titop_lft_free(t);
  return st;
}

titop_status titop__acc_add(titop_lft **acc, titop_lft *t) {
  if (!*acc) {
    *acc = t;
    return TITOP_OK;
  }
  titop_lft *s = NULL;
  titop_status st = titop_lft_add(*acc, t, &s);
  titop_lft_free(t);
  if (st < 0) return st;
  titop_lft_free(*acc);
  *acc = s;
  return st;
}

titop_status titop__acc_mul(titop_lft **acc, titop_lft *t) {
  if (!*acc) {
    *acc = t;
    return TITOP_OK;
  }
  titop_lft *s = NULL;
  titop_status st = titop_lft_mul(*acc, t, &s);
  titop_lft_free(t);
  if (st < 0) return st;
  titop_lft_free(*acc);
  *acc = s;
  return st;
}
