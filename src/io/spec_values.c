/* spec_values.c -- values of the spec: numbers, constant expressions and expressions of
 * parameters realised through the LFT algebra (docs/spec.md "Values"), and matrices inline
 * or from data files.
 *
 * Grammar (precedence low to high; '^' is right-associative and binds tighter than unary minus):
 *   expr  := term (('+' | '-') term)*
 *   term  := unary (('*' | '/') unary)*
 *   unary := ('-' | '+') unary | power
 *   power := atom ('^' unary)?
 *   atom  := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
 * A name is a constant (built-ins pi, deg = pi/180, rpm = 2 pi/60, then the spec's
 * constants) or a parameter. With parameters the value is a 1 x 1 static LFT: sums and
 * products are titop_lft_add / titop_lft_mul, a product by a number titop_lft_scale, a
 * quotient by an expression titop_lft_inv (lft.md A.4), an integer power repeated
 * products; so the expression is exact and each parameter occurs once per factor in which
 * it appears. Functions (sqrt, sin, ...) are not rational and take numbers only.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "titop/fem.h"
#include "err.h"
#include "spec_internal.h"

/* Algorithmic constants */
#define EXPR_DEPTH 64     /* deepest nesting of parentheses and unary operators */
#define POW_MAX 16        /* largest |integer exponent| of an expression with parameters */
#define SIGN_BLOCKS 12    /* a denominator with up to this many parameters is checked at every vertex */

typedef struct parser {
  const titop_spec *s;
  const char *text, *pos;
  int allow_params, depth;
  spec_path *p;
} parser;

static titop_status parse_expr(parser *ps, spec_value *out);

void spec__value_free(spec_value *v) {
  if (!v) return;
  titop_lft_free(v->lft);
  v->lft = NULL;
}

static titop_status perr(parser *ps, titop_status code, const char *msg, const char *arg) {
  return spec__fail(ps->s, ps->p, code, "in \"%s\", at column %zu: %s%s", ps->text, (size_t)(ps->pos - ps->text) + 1,
                    msg, arg ? arg : "");
}

static void skip(parser *ps) {
  while (isspace((unsigned char)*ps->pos)) ps->pos++;
}

long spec__find_param(const titop_spec *s, const char *name) {
  for (size_t i = 0; i < s->nparam; i++)
    if (strcmp(s->params[i]->name, name) == 0) return (long)i;
  return -1;
}

static int find_const(const titop_spec *s, const char *name, double *v) {
  for (size_t i = 0; i < s->nconst; i++)
    if (strcmp(s->consts[i].name, name) == 0) {
      *v = s->consts[i].value;
      return 1;
    }
  return 0;
}

/* A number as an LFT (for mixed sums). */
static titop_status as_lft(const spec_value *v, titop_lft **out) {
  if (v->lft) return titop_lft_copy(v->lft, out);
  return titop_lft_new_const(1, 1, &v->num, out);
}

static titop_status combine_add(parser *ps, spec_value *a, spec_value *b, int sign) {
  if (!a->lft && !b->lft) {
    a->num = sign > 0 ? a->num + b->num : a->num - b->num;
    return TITOP_OK;
  }
  titop_lft *la = NULL, *lb = NULL, *r = NULL;
  titop_status st = as_lft(a, &la);
  if (st >= 0) st = as_lft(b, &lb);
  if (st >= 0) st = sign > 0 ? titop_lft_add(la, lb, &r) : titop_lft_sub(la, lb, &r);
  titop_lft_free(la);
  titop_lft_free(lb);
  if (st < 0) return spec__wrap(ps->s, ps->p, st);
  spec__value_free(a);
  a->lft = r;
  return TITOP_OK;
}

static titop_status combine_mul(parser *ps, spec_value *a, spec_value *b) {
  titop_lft *r = NULL;
  titop_status st = TITOP_OK;
  if (!a->lft && !b->lft) {
    a->num *= b->num;
    return TITOP_OK;
  }
  if (!a->lft)
    st = titop_lft_scale(b->lft, a->num, &r);
  else if (!b->lft)
    st = titop_lft_scale(a->lft, b->num, &r);
  else
    st = titop_lft_mul(a->lft, b->lft, &r);
  if (st < 0) return spec__wrap(ps->s, ps->p, st);
  spec__value_free(a);
  a->lft = r;
  return TITOP_OK;
}

/* The value of a 1 x 1 static LFT at normalised parameter values d. */
static titop_status static_value(const titop_lft *l, const double *d, double *v) {
  titop_ss *g = NULL;
  titop_status st = titop_lft_eval_delta(l, d, &g);
  if (st < 0) return st;
  titop_mat a, b, c, dm;
  titop_ss_get_abcd(g, &a, &b, &c, &dm);
  *v = TITOP_MAT(&dm, 0, 0);
  titop_ss_free(g);
  return TITOP_OK;
}

titop_status spec__box_min(const titop_lft *l, double *vmin, double *vmax) {
  size_t k = titop_lft_nblocks(l);
  double d[SIGN_BLOCKS], v;
  memset(d, 0, sizeof d);
  titop_status st = static_value(l, d, &v);
  if (st < 0) return st;
  *vmin = *vmax = v;
  if (k > SIGN_BLOCKS) return TITOP_OK;
  for (unsigned long m = 0; m < (1ul << k); m++) {
    for (size_t i = 0; i < k; i++) d[i] = (m >> i) & 1 ? 1.0 : -1.0;
    if ((st = static_value(l, d, &v)) < 0) return st;
    *vmin = fmin(*vmin, v);
    *vmax = fmax(*vmax, v);
  }
  return TITOP_OK;
}

/* 1 / b for an expression b: b must keep one sign over the parameter box; checked at
 * every vertex and at the centre (exact for a denominator monotone in each parameter,
 * which covers the affine and product forms a spec writes). */
static titop_status invert(parser *ps, spec_value *b) {
  double lo, hi;
  titop_status st = spec__box_min(b->lft, &lo, &hi);
  if (st < 0) return spec__wrap(ps->s, ps->p, st);
  if (!(lo > 0.0 || hi < 0.0))
    return perr(ps, TITOP_E_SINGULAR, "the denominator vanishes or changes sign within the parameter box", NULL);
  titop_lft *r = NULL;
  st = titop_lft_inv(b->lft, &r);
  if (st < 0) return spec__wrap(ps->s, ps->p, st);
  spec__value_free(b);
  b->lft = r;
  return TITOP_OK;
}

static titop_status combine_div(parser *ps, spec_value *a, spec_value *b) {
  if (!b->lft) {
    if (b->num == 0.0) return perr(ps, TITOP_E_SPEC, "division by zero", NULL);
    if (!a->lft) { /* a correctly rounded quotient, as C's a / b */
      a->num /= b->num;
      return TITOP_OK;
    }
    spec_value inv = {1.0 / b->num, NULL}; /* an expression times 1/b (titop_lft_scale) */
    return combine_mul(ps, a, &inv);
  }
  titop_status st = invert(ps, b);
  if (st < 0) return st;
  return combine_mul(ps, a, b);
}

static titop_status combine_pow(parser *ps, spec_value *a, spec_value *b) {
  if (b->lft) return perr(ps, TITOP_E_SPEC, "an exponent must be a number (not rational in the parameters)", NULL);
  if (!a->lft) {
    errno = 0;
    double r = pow(a->num, b->num);
    if (!isfinite(r)) return perr(ps, TITOP_E_SPEC, "power is not finite", NULL);
    a->num = r;
    return TITOP_OK;
  }
  double e = b->num;
  if (e != floor(e) || fabs(e) > POW_MAX)
    return perr(ps, TITOP_E_SPEC, "a parameter expression takes integer powers between -16 and 16 only", NULL);
  int n = (int)fabs(e);
  spec_value acc = {1.0, NULL};
  titop_status st = TITOP_OK;
  for (int i = 0; i < n && st >= 0; i++) {
    spec_value f = {0.0, NULL};
    st = titop_lft_copy(a->lft, &f.lft);
    if (st < 0) {
      st = spec__wrap(ps->s, ps->p, st);
      break;
    }
    st = combine_mul(ps, &acc, &f);
    spec__value_free(&f);
  }
  if (st >= 0 && e < 0) st = acc.lft ? invert(ps, &acc) : TITOP_OK;
  if (st < 0) {
    spec__value_free(&acc);
    return st;
  }
  spec__value_free(a);
  *a = acc;
  return TITOP_OK;
}

typedef double (*fun1)(double);
static const struct {
  const char *name;
  fun1 f;
} FUN1[] = {{"sqrt", sqrt}, {"sin", sin},   {"cos", cos}, {"tan", tan}, {"asin", asin},
            {"acos", acos}, {"atan", atan}, {"exp", exp}, {"log", log}, {"abs", fabs}};

static titop_status call(parser *ps, const char *name, size_t nargs, const spec_value *args, spec_value *out) {
  for (size_t i = 0; i < nargs; i++)
    if (args[i].lft) return perr(ps, TITOP_E_SPEC, "functions take numbers only, not parameters: ", name);
  double r = NAN;
  if (strcmp(name, "atan2") == 0) {
    if (nargs != 2) return perr(ps, TITOP_E_SPEC, "atan2 takes 2 arguments", NULL);
    r = atan2(args[0].num, args[1].num);
  } else {
    size_t k = 0;
    while (k < sizeof FUN1 / sizeof FUN1[0] && strcmp(FUN1[k].name, name) != 0) k++;
    if (k == sizeof FUN1 / sizeof FUN1[0]) return perr(ps, TITOP_E_UNKNOWN_NAME, "unknown function ", name);
    if (nargs != 1) return perr(ps, TITOP_E_SPEC, "this function takes 1 argument: ", name);
    r = FUN1[k].f(args[0].num);
  }
  if (!isfinite(r)) return perr(ps, TITOP_E_SPEC, "result is not finite (argument out of the domain of) ", name);
  out->num = r;
  out->lft = NULL;
  return TITOP_OK;
}

static titop_status parse_atom(parser *ps, spec_value *out) {
  skip(ps);
  out->num = 0.0;
  out->lft = NULL;
  const char *c = ps->pos;
  if (*c == '(') {
    ps->pos++;
    titop_status st = parse_expr(ps, out);
    if (st < 0) return st;
    skip(ps);
    if (*ps->pos != ')') {
      spec__value_free(out);
      return perr(ps, TITOP_E_SPEC, "expected ')'", NULL);
    }
    ps->pos++;
    return TITOP_OK;
  }
  if (isdigit((unsigned char)*c) || *c == '.') {
    char *end;
    errno = 0;
    out->num = strtod(c, &end);
    if (end == c || errno == ERANGE) return perr(ps, TITOP_E_SPEC, "bad number", NULL);
    ps->pos = end;
    return TITOP_OK;
  }
  if (isalpha((unsigned char)*c) || *c == '_') {
    char name[64];
    size_t n = 0;
    while ((isalnum((unsigned char)ps->pos[0]) || ps->pos[0] == '_') && n + 1 < sizeof name) name[n++] = *ps->pos++;
    name[n] = '\0';
    skip(ps);
    if (*ps->pos == '(') { /* function call */
      spec_value args[2] = {{0.0, NULL}, {0.0, NULL}};
      size_t na = 0;
      titop_status st = TITOP_OK;
      ps->pos++;
      do {
        if (na == 2) {
          st = perr(ps, TITOP_E_SPEC, "too many arguments to ", name);
          break;
        }
        st = parse_expr(ps, &args[na]);
        if (st < 0) break;
        na++;
        skip(ps);
      } while (*ps->pos == ',' && ps->pos++);
      if (st >= 0 && *ps->pos != ')') st = perr(ps, TITOP_E_SPEC, "expected ')' after the arguments of ", name);
      if (st >= 0) {
        ps->pos++;
        st = call(ps, name, na, args, out);
      }
      spec__value_free(&args[0]);
      spec__value_free(&args[1]);
      return st;
    }
    if (find_const(ps->s, name, &out->num)) return TITOP_OK;
    long ip = spec__find_param(ps->s, name);
    if (ip >= 0) {
      if (!ps->allow_params) {
        ps->pos = c;
        return perr(ps, TITOP_E_SPEC, "a number is required here; not a parameter: ", name);
      }
      titop_status st = titop_lft_new_param(ps->s->params[ip], &out->lft);
      return st < 0 ? spec__wrap(ps->s, ps->p, st) : TITOP_OK;
    }
    ps->pos = c;
    return perr(ps, TITOP_E_UNKNOWN_NAME, "unknown name ", name);
  }
  if (*c == '\0') return perr(ps, TITOP_E_SPEC, "unexpected end of the expression", NULL);
  char tok[2] = {*c, '\0'};
  return perr(ps, TITOP_E_SPEC, "unexpected character ", tok);
}

static titop_status parse_unary(parser *ps, spec_value *out);

static titop_status parse_power(parser *ps, spec_value *out) {
  titop_status st = parse_atom(ps, out);
  if (st < 0) return st;
  skip(ps);
  if (*ps->pos != '^') return TITOP_OK;
  ps->pos++;
  spec_value e = {0.0, NULL};
  st = parse_unary(ps, &e);
  if (st >= 0) st = combine_pow(ps, out, &e);
  spec__value_free(&e);
  if (st < 0) spec__value_free(out);
  return st;
}

static titop_status parse_unary(parser *ps, spec_value *out) {
  skip(ps);
  if (++ps->depth > EXPR_DEPTH) return perr(ps, TITOP_E_SPEC, "expression nested too deeply", NULL);
  titop_status st;
  if (*ps->pos == '-' || *ps->pos == '+') {
    int neg = *ps->pos == '-';
    ps->pos++;
    st = parse_unary(ps, out);
    if (st >= 0 && neg) {
      spec_value m = {-1.0, NULL};
      st = combine_mul(ps, out, &m);
      if (st < 0) spec__value_free(out);
    }
  } else {
    st = parse_power(ps, out);
  }
  ps->depth--;
  return st;
}

static titop_status parse_term(parser *ps, spec_value *out) {
  titop_status st = parse_unary(ps, out);
  while (st >= 0) {
    skip(ps);
    char op = *ps->pos;
    if (op != '*' && op != '/') break;
    ps->pos++;
    spec_value b = {0.0, NULL};
    st = parse_unary(ps, &b);
    if (st >= 0) st = op == '*' ? combine_mul(ps, out, &b) : combine_div(ps, out, &b);
    spec__value_free(&b);
  }
  if (st < 0) spec__value_free(out);
  return st;
}

static titop_status parse_expr(parser *ps, spec_value *out) {
  if (++ps->depth > EXPR_DEPTH) return perr(ps, TITOP_E_SPEC, "expression nested too deeply", NULL);
  titop_status st = parse_term(ps, out);
  while (st >= 0) {
    skip(ps);
    char op = *ps->pos;
    if (op != '+' && op != '-') break;
    ps->pos++;
    spec_value b = {0.0, NULL};
    st = parse_term(ps, &b);
    if (st >= 0) st = combine_add(ps, out, &b, op == '+' ? 1 : -1);
    spec__value_free(&b);
  }
  if (st < 0) spec__value_free(out);
  ps->depth--;
  return st;
}

titop_status spec__expr(const titop_spec *s, const char *text, int allow_params, spec_path *p, spec_value *out) {
  parser ps = {s, text, text, allow_params, 0, p};
  out->num = 0.0;
  out->lft = NULL;
  titop_status st = parse_expr(&ps, out);
  if (st < 0) return st;
  skip(&ps);
  if (*ps.pos != '\0') {
    spec__value_free(out);
    char tok[2] = {*ps.pos, '\0'};
    return perr(&ps, TITOP_E_SPEC, "unexpected character ", tok);
  }
  if (!out->lft && !isfinite(out->num)) return perr(&ps, TITOP_E_NONFINITE, "value is not finite", NULL);
  return TITOP_OK;
}

/* ---- number fields ------------------------------------------------------------------- */

titop_status spec__num(const titop_spec *s, const cJSON *node, spec_path *p, double *out) {
  if (cJSON_IsNumber(node)) {
    *out = node->valuedouble;
    return TITOP_OK;
  }
  if (!cJSON_IsString(node)) return spec__fail(s, p, TITOP_E_SPEC, "expected a number");
  spec_value v;
  titop_status st = spec__expr(s, node->valuestring, 0, p, &v);
  if (st < 0) return st;
  *out = v.num;
  return TITOP_OK;
}

titop_status spec__num_field(const titop_spec *s, const cJSON *obj, const char *key, double def, spec_path *p,
                             double *out) {
  const cJSON *n = cJSON_GetObjectItemCaseSensitive(obj, key);
  if (!n) {
    *out = def;
    return TITOP_OK;
  }
  size_t l = spec__path_key(p, key);
  titop_status st = spec__num(s, n, p, out);
  spec__path_pop(p, l);
  return st;
}

titop_status spec__vec_field(const titop_spec *s, const cJSON *obj, const char *key, size_t n, const double *def,
                             spec_path *p, double *out) {
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(obj, key);
  if (!a) {
    if (!def) return spec__fail(s, p, TITOP_E_SPEC, "missing required field '%s'", key);
    memcpy(out, def, n * sizeof *out);
    return TITOP_OK;
  }
  size_t l = spec__path_key(p, key);
  titop_status st = TITOP_OK;
  if (!cJSON_IsArray(a) || (size_t)cJSON_GetArraySize(a) != n)
    st = spec__fail(s, p, TITOP_E_DIM, "expected %zu numbers", n);
  size_t i = 0;
  for (const cJSON *c = a->child; st >= 0 && c; c = c->next, i++) {
    size_t li = spec__path_index(p, i);
    st = spec__num(s, c, p, &out[i]);
    spec__path_pop(p, li);
  }
  spec__path_pop(p, l);
  return st;
}

/* ---- matrices --------------------------------------------------------------------------- */

/* Dense CSV: numbers separated by commas (or blanks); '#' starts a comment line; the first
 * other line may be a header (it does not start with a number). Row-major text to
 * column-major storage. */
static titop_status read_csv(const titop_spec *s, const char *file, spec_path *p, double **out, size_t *rows,
                             size_t *cols) {
  char *text = NULL;
  size_t len = 0, nr = 0, nc = 0, cap = 0, n = 0;
  double *v = NULL;
  titop_status st = spec__load_text(file, &text, &len);
  if (st < 0) return spec__wrap(s, p, st);
  char *line = text;
  size_t lineno = 0;
  int seen = 0; /* a header line was skipped already */
  while (line && *line && st >= 0) {
    char *next = strchr(line, '\n');
    if (next) *next++ = '\0';
    lineno++;
    char *q = line;
    while (isspace((unsigned char)*q)) q++;
    int comment = *q == '#' || *q == '\0';
    int header = !comment && nr == 0 && !seen && !(isdigit((unsigned char)*q) || strchr("+-.", *q));
    if (comment || header) {
      seen = seen || header;
      line = next;
      continue;
    }
    size_t k = 0;
    while (*q && st >= 0) {
      char *end;
      errno = 0;
      double x = strtod(q, &end);
      if (end == q) {
        st = spec__fail(s, p, TITOP_E_SPEC, "%s:%zu: not a number near '%.12s'", file, lineno, q);
        break;
      }
      if (!isfinite(x)) {
        st = spec__fail(s, p, TITOP_E_NONFINITE, "%s:%zu: value %zu is not finite", file, lineno, k + 1);
        break;
      }
      if (n == cap) {
        size_t nc2 = cap ? 2 * cap : 256;
        double *nv = realloc(v, nc2 * sizeof *nv);
        if (!nv) {
          st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory reading %s", file);
          break;
        }
        v = nv;
        cap = nc2;
      }
      v[n++] = x;
      k++;
      q = end;
      while (isspace((unsigned char)*q) || *q == ',' || *q == ';') q++;
    }
    if (st >= 0) {
      if (nr == 0) nc = k;
      if (k != nc) st = spec__fail(s, p, TITOP_E_DIM, "%s:%zu: %zu values, the first row has %zu", file, lineno, k, nc);
      nr++;
    }
    line = next;
  }
  free(text);
  if (st >= 0 && nr == 0) st = spec__fail(s, p, TITOP_E_SPEC, "%s: no data", file);
  if (st < 0) {
    free(v);
    return st;
  }
  double *m = NULL;
  if (titop__calloc(nr * nc, sizeof *m, &m) < 0) {
    free(v);
    return spec__fail(s, p, TITOP_E_NOMEM, "out of memory reading %s", file);
  }
  for (size_t i = 0; i < nr; i++)
    for (size_t j = 0; j < nc; j++) m[i + nr * j] = v[j + nc * i];
  free(v);
  *out = m;
  *rows = nr;
  *cols = nc;
  return TITOP_OK;
}

/* Matrix Market (coordinate or array) through the fem module's reader (titop_fem_read_mtx). */
static titop_status read_mtx(const titop_spec *s, const char *file, spec_path *p, double **out, size_t *rows,
                             size_t *cols) {
  titop_spmat *a = NULL;
  titop_mat *re = NULL, *im = NULL;
  titop_status st = titop_fem_read_mtx(file, &a);
  if (st >= 0) st = titop_spmat_to_dense(a, &re, &im);
  if (st >= 0 && im) st = titop__err_set(TITOP_E_SPEC, "titop_spec", "%s: a complex matrix (real data expected)", file);
  if (st >= 0) st = titop__calloc(re->rows * re->cols, sizeof **out, out);
  if (st >= 0) {
    for (size_t j = 0; j < re->cols; j++)
      for (size_t i = 0; i < re->rows; i++) (*out)[i + re->rows * j] = TITOP_MAT(re, i, j);
    *rows = re->rows;
    *cols = re->cols;
  }
  titop_mat_free(re);
  titop_mat_free(im);
  titop_spmat_free(a);
  return st < 0 ? spec__wrap(s, p, st) : TITOP_OK;
}

void spec__data_path(const titop_spec *s, const char *name, char *buf, size_t cap) {
  if (name[0] == '/' || !s->dir || !s->dir[0])
    snprintf(buf, cap, "%s", name);
  else
    snprintf(buf, cap, "%s/%s", s->dir, name);
}

titop_status spec__matrix(const titop_spec *s, const cJSON *node, size_t want_rows, size_t want_cols, spec_path *p,
                          double **out, size_t *rows, size_t *cols) {
  titop_status st = TITOP_OK;
  double *m = NULL;
  size_t nr = 0, nc = 0;
  *out = NULL;
  if (cJSON_IsObject(node)) {
    const cJSON *f = cJSON_GetObjectItemCaseSensitive(node, "file");
    const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(node, "format");
    char file[1024];
    spec__data_path(s, f->valuestring, file, sizeof file);
    const char *ext = strrchr(f->valuestring, '.');
    int mtx = fmt ? strcmp(fmt->valuestring, "mtx") == 0 : (ext && strcmp(ext, ".mtx") == 0);
    size_t l = spec__path_key(p, "file");
    st = mtx ? read_mtx(s, file, p, &m, &nr, &nc) : read_csv(s, file, p, &m, &nr, &nc);
    spec__path_pop(p, l);
    if (st < 0) return st;
  } else {
    nr = (size_t)cJSON_GetArraySize(node);
    nc = nr ? (size_t)cJSON_GetArraySize(node->child) : 0;
    if (titop__calloc(nr * nc, sizeof *m, &m) < 0) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
    size_t i = 0;
    for (const cJSON *r = node->child; r && st >= 0; r = r->next, i++) {
      size_t j = 0;
      for (const cJSON *c = r->child; c && st >= 0; c = c->next, j++) {
        size_t l1 = spec__path_index(p, i), l2 = spec__path_index(p, j);
        st = spec__num(s, c, p, &m[i + nr * j]);
        (void)l2;
        spec__path_pop(p, l1);
      }
    }
  }
  if (st >= 0 && ((want_rows && nr != want_rows) || (want_cols && nc != want_cols))) {
    char wr[24], wc[24];
    snprintf(wr, sizeof wr, want_rows ? "%zu" : "any", want_rows);
    snprintf(wc, sizeof wc, want_cols ? "%zu" : "any", want_cols);
    st = spec__fail(s, p, TITOP_E_DIM, "matrix is %zu x %zu, expected %s x %s", nr, nc, wr, wc);
  }
  if (st < 0) {
    free(m);
    return st;
  }
  *out = m;
  *rows = nr;
  *cols = nc;
  return TITOP_OK;
}

titop_status spec__fe_matrix(const titop_spec *s, const cJSON *node, spec_path *p, titop_spmat **out) {
  const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(node, "format");
  const cJSON *mat = cJSON_GetObjectItemCaseSensitive(node, "matrix");
  char file[1024];
  spec__data_path(s, cJSON_GetObjectItemCaseSensitive(node, "file")->valuestring, file, sizeof file);
  titop_status st = titop_fem_read(file, fmt ? fmt->valuestring : NULL, mat ? mat->valuestring : NULL, out);
  if (st >= 0 && titop_spmat_is_complex(*out))
    st = titop__err_set(TITOP_E_SPEC, "titop_spec", "%s: a complex matrix (real K and M expected)", file);
  if (st < 0) {
    titop_spmat_free(*out);
    *out = NULL;
    size_t l = spec__path_key(p, "file");
    st = spec__wrap(s, p, st);
    spec__path_pop(p, l);
  }
  return st;
}

/* ---- quantities at a parameter set --------------------------------------------------- */

titop_status spec__qty_eval(const titop_qty *q, size_t n, const char *const *names, const double *values, double *out) {
  if (!q->par && !q->expr) {
    *out = q->value;
    return TITOP_OK;
  }
  if (q->par) {
    *out = q->par->nominal;
    for (size_t i = 0; i < n; i++)
      if (strcmp(names[i], q->par->name) == 0) *out = values[i];
    return TITOP_OK;
  }
  /* an expression: the named parameters it involves, the others at their nominal values */
  size_t nb = titop_lft_nblocks(q->expr), k = 0;
  const char **nm = NULL;
  double *v = NULL;
  titop_status st = titop__calloc(nb, sizeof *nm, &nm);
  if (st >= 0) st = titop__calloc(nb, sizeof *v, &v);
  for (size_t b = 0; st >= 0 && b < nb; b++) {
    titop_param p;
    titop_lft_get_block(q->expr, b, &p, NULL, NULL);
    for (size_t i = 0; i < n; i++)
      if (strcmp(names[i], p.name) == 0) {
        nm[k] = names[i];
        v[k++] = values[i];
      }
  }
  titop_ss *g = NULL;
  if (st >= 0) st = titop_lft_eval(q->expr, k, nm, v, &g);
  if (st >= 0) {
    titop_mat d;
    titop_ss_get_abcd(g, NULL, NULL, NULL, &d);
    *out = TITOP_MAT(&d, 0, 0);
  }
  titop_ss_free(g);
  free(nm);
  free(v);
  return st;
}
