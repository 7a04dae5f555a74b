/* matread.c -- the .mat reader [io-read-1], [io-read-2] (docs/io.md sections 1 and 5).
 *
 * The file is first proved to be a well-formed MAT v5 container (matscan.c), then
 * libmatio reads the variables by name and every one is validated before use:
 * class, shape, finiteness, the consistency of the sizes with nw and blk.reps, the
 * block records, the strings. Each message names the path and the variable. A
 * titop export is recognised by any of its LFT variables (Ap Bp Cp Dp nw blk);
 * otherwise the file must hold a plain state-space system A B C D.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "io_internal.h"

/* Algorithmic constants */
#define NOMINAL_RTOL 1e-8     /* A B C D against the nominal closing of Ap..Dp, relative to max|.| of both */
#define RANGE_ULPS 4.0        /* center and halfwidth against (lo +- hi)/2, in units of eps max(|lo|, |hi|) */
#define MAX_COUNT 2147483647.0 /* an occurrence count or offset must fit a MAT v5 dimension */
enum { MAX_VARS = 24 };

typedef struct {
  const char *fn, *path;
  mat_t *mat;
  int own; /* the header says titop wrote it: every contract variable is required */
  matvar_t *held[MAX_VARS]; /* every variable read, freed at the end */
  size_t nheld;
} reader;

static titop_status get_var(reader *r, const char *name, int required, matvar_t **out);
static int has_var(reader *r, const char *name);
static titop_status check_double(reader *r, const matvar_t *v, const char *what, size_t *rows, size_t *cols);
static titop_status get_scalar(reader *r, const matvar_t *v, const char *what, double *x);
static titop_status get_count(reader *r, const matvar_t *v, const char *what, double min, size_t *n);
static titop_status get_string(reader *r, const matvar_t *v, const char *what, char **out);
static titop_status get_cellstr(reader *r, const matvar_t *v, const char *what, size_t n, char ***out);
static titop_status get_field(reader *r, matvar_t *s, const char *field, size_t b, int required, matvar_t **out);
static const char *class_name(enum matio_classes c);
static titop_status check_sizes(reader *r, const char *const nm[4], const size_t rows[4], const size_t cols[4],
                                size_t nw, size_t *nx, size_t *nu, size_t *ny);
static titop_status read_four(reader *r, const char *const nm[4], const double *x[4], size_t rows[4],
                              size_t cols[4]);
static titop_status read_names(reader *r, titop_lft *a, const char *var, titop_chan kind, size_t n);
static titop_status read_meta(reader *r, const char **content_seen);

/* ---- variables ----------------------------------------------------------- */

static int has_var(reader *r, const char *name) {
  matvar_t *info = Mat_VarReadInfo(r->mat, name);
  int found = info != NULL;
  Mat_VarFree(info);
  return found;
}

static titop_status get_var(reader *r, const char *name, int required, matvar_t **out) {
  *out = NULL;
  if (!has_var(r, name)) {
    if (required) return titop__err_set(TITOP_E_SPEC, r->fn, "%s: variable %s is missing", r->path, name);
    return TITOP_OK;
  }
  if (r->nheld == MAX_VARS) return titop__err_set(TITOP_E_STATE, r->fn, "%s: too many variables held", r->path);
  matvar_t *v = Mat_VarRead(r->mat, name);
  if (!v) return titop__err_set(TITOP_E_IO, r->fn, "%s: %s: libmatio cannot read its data (corrupt or unsupported)",
                                r->path, name);
  r->held[r->nheld++] = v;
  *out = v;
  return TITOP_OK;
}

static const char *class_name(enum matio_classes c) {
  switch (c) {
  case MAT_C_CELL: return "cell";
  case MAT_C_STRUCT: return "struct";
  case MAT_C_OBJECT: return "object";
  case MAT_C_CHAR: return "char";
  case MAT_C_SPARSE: return "sparse";
  case MAT_C_DOUBLE: return "double";
  case MAT_C_SINGLE: return "single";
  case MAT_C_INT8: return "int8";
  case MAT_C_UINT8: return "uint8";
  case MAT_C_INT16: return "int16";
  case MAT_C_UINT16: return "uint16";
  case MAT_C_INT32: return "int32";
  case MAT_C_UINT32: return "uint32";
  case MAT_C_INT64: return "int64";
  case MAT_C_UINT64: return "uint64";
  case MAT_C_FUNCTION: return "function handle";
  case MAT_C_OPAQUE: return "opaque object";
  default: return "unknown class";
  }
}

/* A real, full, 2-D double matrix whose entries are all finite. */
static titop_status check_double(reader *r, const matvar_t *v, const char *what, size_t *rows, size_t *cols) {
  if (v->class_type != MAT_C_DOUBLE || v->isLogical)
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: class %s%s, expected a real full double matrix", r->path, what,
                          v->isLogical ? "logical " : "", class_name(v->class_type));
  if (v->isComplex)
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: complex, expected a real double matrix", r->path, what);
  if (v->rank != 2)
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: %d-D array, expected a matrix", r->path, what, v->rank);
  size_t m = v->dims[0], n = v->dims[1], bytes = 0;
  if (!titop__mul_ok(m, n, &bytes) || !titop__mul_ok(bytes, sizeof(double), &bytes))
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: %zu x %zu overflows", r->path, what, m, n);
  if (bytes && (!v->data || v->data_type != MAT_T_DOUBLE || v->nbytes < bytes))
    return titop__err_set(TITOP_E_IO, r->fn, "%s: %s: data missing or short", r->path, what);
  const double *x = v->data;
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < m; i++)
      if (!isfinite(x[i + j * m]))
        return titop__err_set(TITOP_E_NONFINITE, r->fn, "%s: %s(%zu,%zu) = %g is not finite (1-based indices)",
                              r->path, what, i + 1, j + 1, x[i + j * m]);
  *rows = m;
  *cols = n;
  return TITOP_OK;
}

static titop_status get_scalar(reader *r, const matvar_t *v, const char *what, double *x) {
  size_t m = 0, n = 0;
  titop_status st = check_double(r, v, what, &m, &n);
  if (st < 0) return st;
  if (m != 1 || n != 1)
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: %zu x %zu, expected a scalar", r->path, what, m, n);
  *x = *(const double *)v->data;
  return TITOP_OK;
}

/* A scalar integer count >= min. */
static titop_status get_count(reader *r, const matvar_t *v, const char *what, double min, size_t *n) {
  double x = 0.0;
  titop_status st = get_scalar(r, v, what, &x);
  if (st < 0) return st;
  if (x != floor(x) || x < min || x > MAX_COUNT)
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s = %.17g, expected an integer in [%g, 2^31 - 1]", r->path, what,
                          x, min);
  *n = (size_t)x;
  return TITOP_OK;
}

/* A char row vector (or an empty char array, or an empty [] that a MATLAB user wrote
 * for '') as UTF-8. */
static titop_status get_string(reader *r, const matvar_t *v, const char *what, char **out) {
  *out = NULL;
  if (v->class_type == MAT_C_DOUBLE && v->rank == 2 && v->dims[0] * v->dims[1] == 0) {
    *out = calloc(1, 1);
    return *out ? TITOP_OK : titop__err_set(TITOP_E_NOMEM, r->fn, "%s: %s: out of memory", r->path, what);
  }
  if (v->class_type != MAT_C_CHAR)
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: class %s, expected a char row vector", r->path, what,
                          class_name(v->class_type));
  if (v->rank != 2 || (v->dims[0] > 1 && v->dims[1] > 0))
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: a %d-D or multi-row char array, expected one row", r->path,
                          what, v->rank);
  size_t len = v->dims[0] == 0 ? 0 : v->dims[1];
  int ok;
  char *s = NULL;
  if (len && !v->data) return titop__err_set(TITOP_E_IO, r->fn, "%s: %s: data missing", r->path, what);
  switch (v->data_type) {
  case MAT_T_UINT16:
  case MAT_T_INT16:
  case MAT_T_UTF16:
    if (v->nbytes < 2 * len) return titop__err_set(TITOP_E_IO, r->fn, "%s: %s: data short", r->path, what);
    ok = titop__utf16_to_utf8(v->data, len, &s);
    break;
  case MAT_T_UINT8:
  case MAT_T_INT8:
  case MAT_T_UTF8:
    if (v->nbytes < len) return titop__err_set(TITOP_E_IO, r->fn, "%s: %s: data short", r->path, what);
    /* miUTF8 (scipy's choice): dims count characters, the data element holds the bytes */
    if (v->data_type == MAT_T_UTF8 && len) {
      len = v->nbytes;
      while (len && ((const char *)v->data)[len - 1] == '\0') len--;
    }
    s = malloc(len + 1);
    ok = s ? 1 : -1;
    if (s) {
      memcpy(s, v->data, len);
      s[len] = '\0';
      if (!titop__utf8_valid(s, len)) ok = 0;
    }
    break;
  default:
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: character data of type %d, expected UTF-16 or UTF-8", r->path,
                          what, (int)v->data_type);
  }
  if (ok < 0) return titop__err_set(TITOP_E_NOMEM, r->fn, "%s: %s: out of memory", r->path, what);
  if (ok == 0) {
    free(s);
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: not a valid Unicode string", r->path, what);
  }
  if (memchr(s, '\0', len)) {
    free(s);
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: contains a NUL character", r->path, what);
  }
  *out = s;
  return TITOP_OK;
}

/* A cell vector of n non-empty strings. */
static titop_status get_cellstr(reader *r, const matvar_t *v, const char *what, size_t n, char ***out) {
  char label[256];
  *out = NULL;
  if (v->class_type != MAT_C_CELL)
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: class %s, expected a cell array of strings", r->path, what,
                          class_name(v->class_type));
  size_t cnt = 1;
  for (int k = 0; k < v->rank; k++)
    if (!titop__mul_ok(cnt, v->dims[k], &cnt))
      return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: cell dimensions overflow", r->path, what);
  int vector = v->rank == 2 && (v->dims[0] == 1 || v->dims[1] == 1 || cnt == 0);
  if (!vector || cnt != n)
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: %zu x %zu cell, expected %zu names (one per channel)", r->path,
                          what, v->rank >= 1 ? v->dims[0] : 0, v->rank >= 2 ? v->dims[1] : 0, n);
  char **names = calloc(n ? n : 1, sizeof *names);
  if (!names) return titop__err_set(TITOP_E_NOMEM, r->fn, "%s: %s: out of memory", r->path, what);
  for (size_t i = 0; i < n; i++) {
    matvar_t *c = Mat_VarGetCell((matvar_t *)v, (int)i);
    snprintf(label, sizeof label, "%s{%zu}", what, i + 1);
    titop_status st = c ? get_string(r, c, label, &names[i])
                        : titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: missing cell", r->path, label);
    if (st == TITOP_OK && names[i][0] == '\0')
      st = titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: empty name", r->path, label);
    if (st < 0) {
      titop__names_free(names, n);
      return st;
    }
  }
  *out = names;
  return TITOP_OK;
}

/* Field `field` of element b of struct s (NULL and TITOP_E_SPEC when absent and required). */
static titop_status get_field(reader *r, matvar_t *s, const char *field, size_t b, int required, matvar_t **out) {
  *out = NULL;
  char *const *names = Mat_VarGetStructFieldnames(s);
  unsigned nf = Mat_VarGetNumberOfFields(s);
  int exists = 0;
  for (unsigned f = 0; f < nf && names; f++)
    if (names[f] && strcmp(names[f], field) == 0) exists = 1;
  if (!exists) {
    if (required) return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: no field '%s'", r->path, s->name, field);
    return TITOP_OK;
  }
  *out = Mat_VarGetStructFieldByName(s, field, b);
  if (!*out) return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s(%zu).%s: missing value", r->path, s->name, b + 1, field);
  return TITOP_OK;
}

/* ---- the block table ------------------------------------------------------ */

typedef struct {
  titop_param *par;
  size_t *reps;
  char **strs; /* 2 per block: name, unit */
  size_t k;
} blocks;

static void blocks_free(blocks *bl);
static titop_status read_blocks(reader *r, matvar_t *s, blocks *bl, size_t *nw);

static void blocks_free(blocks *bl) {
  if (bl->strs)
    for (size_t i = 0; i < 2 * bl->k; i++) free(bl->strs[i]);
  free(bl->strs);
  free(bl->par);
  free(bl->reps);
}

static titop_status read_blocks(reader *r, matvar_t *s, blocks *bl, size_t *nw) {
  const char *fn = r->fn;
  char what[256];
  titop_status st = TITOP_OK;
  char *kind = NULL, *dist = NULL;
  if (s->class_type != MAT_C_STRUCT)
    return titop__err_set(TITOP_E_SPEC, fn, "%s: blk: class %s, expected a struct array", r->path,
                          class_name(s->class_type));
  size_t k = 1;
  for (int d = 0; d < s->rank; d++)
    if (!titop__mul_ok(k, s->dims[d], &k))
      return titop__err_set(TITOP_E_SPEC, fn, "%s: blk: struct dimensions overflow", r->path);
  if (s->rank != 2 || (k && s->dims[0] != 1 && s->dims[1] != 1))
    return titop__err_set(TITOP_E_SPEC, fn, "%s: blk: %zu x %zu struct, expected a 1 x k struct array", r->path,
                          s->dims[0], s->rank > 1 ? s->dims[1] : 0);
  bl->k = k;
  TITOP_IO_TRY(titop__calloc(k, sizeof *bl->par, &bl->par));
  TITOP_IO_TRY(titop__calloc(k, sizeof *bl->reps, &bl->reps));
  TITOP_IO_TRY(titop__calloc(2 * k, sizeof *bl->strs, &bl->strs));
  *nw = 0;
  for (size_t b = 0; b < k; b++) {
    titop_param *p = &bl->par[b];
    matvar_t *f = NULL;
    double x = 0.0;
    memset(p, 0, sizeof *p);
    p->kind = TITOP_PARAM_UNCERTAIN;
    p->dist = TITOP_DIST_UNIFORM;
#define FIELD(name, req) TITOP_IO_TRY(get_field(r, s, name, b, req, &f))
#define LABEL(name) snprintf(what, sizeof what, "blk(%zu).%s", b + 1, name)
    FIELD("name", 1);
    LABEL("name");
    TITOP_IO_TRY(get_string(r, f, what, &bl->strs[2 * b]));
    if (!bl->strs[2 * b][0]) TITOP_IO_GOTO(TITOP_E_SPEC, "%s: %s: empty parameter name", r->path, what);
    p->name = bl->strs[2 * b];
    FIELD("kind", 1);
    LABEL("kind");
    TITOP_IO_TRY(get_string(r, f, what, &kind));
    if (strcmp(kind, "uncertain") == 0)
      p->kind = TITOP_PARAM_UNCERTAIN;
    else if (strcmp(kind, "varying") == 0)
      p->kind = TITOP_PARAM_VARYING;
    else
      TITOP_IO_GOTO(TITOP_E_SPEC, "%s: %s = '%s', expected 'uncertain' or 'varying'", r->path, what, kind);
    free(kind);
    kind = NULL;
    FIELD("reps", 1);
    LABEL("reps");
    TITOP_IO_TRY(get_count(r, f, what, 1.0, &bl->reps[b]));
    FIELD("nominal", 1);
    LABEL("nominal");
    TITOP_IO_TRY(get_scalar(r, f, what, &p->nominal));
    FIELD("lo", 1);
    LABEL("lo");
    TITOP_IO_TRY(get_scalar(r, f, what, &p->lo));
    FIELD("hi", 1);
    LABEL("hi");
    TITOP_IO_TRY(get_scalar(r, f, what, &p->hi));
    p->sigma = (p->hi - p->lo) / 6.0; /* titop_param_init_range's default when the file has none */
    FIELD("unit", 0);
    if (f) {
      LABEL("unit");
      TITOP_IO_TRY(get_string(r, f, what, &bl->strs[2 * b + 1]));
      p->unit = bl->strs[2 * b + 1][0] ? bl->strs[2 * b + 1] : NULL;
    }
    FIELD("dist", 0);
    if (f) {
      LABEL("dist");
      TITOP_IO_TRY(get_string(r, f, what, &dist));
      if (strcmp(dist, "uniform") == 0)
        p->dist = TITOP_DIST_UNIFORM;
      else if (strcmp(dist, "normal") == 0)
        p->dist = TITOP_DIST_NORMAL;
      else
        TITOP_IO_GOTO(TITOP_E_SPEC, "%s: %s = '%s', expected 'uniform' or 'normal'", r->path, what, dist);
      free(dist);
      dist = NULL;
    }
    FIELD("sigma", 0);
    if (f) {
      LABEL("sigma");
      TITOP_IO_TRY(get_scalar(r, f, what, &p->sigma));
    }
    {
      titop_status ps = titop_param_check(p);
      if (ps < 0) {
        char msg[1024];
        snprintf(msg, sizeof msg, "%s", titop_errmsg());
        TITOP_IO_GOTO(ps, "%s: blk(%zu): %s", r->path, b + 1, msg);
      }
    }
    /* derived fields must agree with lo and hi (up to the rounding of another tool's formula) */
    double tol = RANGE_ULPS * DBL_EPSILON * fmax(fabs(p->lo), fabs(p->hi));
    FIELD("center", 0);
    if (f) {
      LABEL("center");
      TITOP_IO_TRY(get_scalar(r, f, what, &x));
      if (fabs(x - titop_param_center(p)) > tol)
        TITOP_IO_GOTO(TITOP_E_SPEC, "%s: %s = %.17g but (lo + hi)/2 = %.17g", r->path, what, x, titop_param_center(p));
    }
    FIELD("halfwidth", 0);
    if (f) {
      LABEL("halfwidth");
      TITOP_IO_TRY(get_scalar(r, f, what, &x));
      if (fabs(x - titop_param_halfwidth(p)) > tol)
        TITOP_IO_GOTO(TITOP_E_SPEC, "%s: %s = %.17g but (hi - lo)/2 = %.17g", r->path, what, x,
                   titop_param_halfwidth(p));
    }
    FIELD("offset", 0);
    if (f) {
      size_t off = 0;
      LABEL("offset");
      TITOP_IO_TRY(get_count(r, f, what, 1.0, &off));
      if (off != *nw + 1)
        TITOP_IO_GOTO(TITOP_E_SPEC, "%s: %s = %zu, expected %zu (1 + the reps of the blocks before)", r->path, what, off,
                   *nw + 1);
    }
#undef FIELD
#undef LABEL
    if (!titop__add_ok(*nw, bl->reps[b], nw)) TITOP_IO_GOTO(TITOP_E_OVERFLOW, "%s: blk.reps: sum overflows", r->path);
  }
done:
  free(kind);
  free(dist);
  return st;
}

/* ---- the model ------------------------------------------------------------ */

/* Sizes of the LFT matrices: Ap nx x nx, Bp nx x (nw+nu), Cp (nw+ny) x nx, Dp (nw+ny) x (nw+nu).
 * An empty Bp or Cp (0 x 0 from a MATLAB user's []) is accepted when nx = 0. */
static titop_status check_sizes(reader *r, const char *const nm[4], const size_t rows[4], const size_t cols[4],
                                size_t nw, size_t *nx, size_t *nu, size_t *ny) {
  if (rows[0] != cols[0])
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: %zu x %zu, expected a square matrix (nx x nx)", r->path, nm[0],
                          rows[0], cols[0]);
  *nx = rows[0];
  if (rows[3] < nw || cols[3] < nw)
    return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: %zu x %zu, expected at least nw = %zu rows and columns",
                          r->path, nm[3], rows[3], cols[3], nw);
  *ny = rows[3] - nw;
  *nu = cols[3] - nw;
  size_t er[2] = {*nx, nw + *ny}, ec[2] = {nw + *nu, *nx};
  const char *shape[2] = {"nx x (nw + nu)", "(nw + ny) x nx"};
  for (int q = 0; q < 2; q++) {
    int ok = (rows[1 + q] == er[q] && cols[1 + q] == ec[q]) || (*nx == 0 && rows[1 + q] == 0 && cols[1 + q] == 0);
    if (!ok)
      return titop__err_set(TITOP_E_SPEC, r->fn, "%s: %s: %zu x %zu, expected %zu x %zu (%s, with nw = %zu from blk)",
                            r->path, nm[1 + q], rows[1 + q], cols[1 + q], er[q], ec[q], shape[q], nw);
  }
  return TITOP_OK;
}

/* Read four matrices named nm[0..3] (all required). */
static titop_status read_four(reader *r, const char *const nm[4], const double *x[4], size_t rows[4],
                              size_t cols[4]) {
  titop_status st = TITOP_OK;
  const char *fn = r->fn;
  for (int q = 0; q < 4; q++) {
    matvar_t *v = NULL;
    TITOP_IO_TRY(get_var(r, nm[q], 1, &v));
    TITOP_IO_TRY(check_double(r, v, nm[q], &rows[q], &cols[q]));
    x[q] = v->data;
  }
done:
  return st;
}

/* Set the channel names of kind `kind` from variable `var` when the file has it. */
static titop_status read_names(reader *r, titop_lft *a, const char *var, titop_chan kind, size_t n) {
  matvar_t *v = NULL;
  char **names = NULL;
  titop_status st = TITOP_OK;
  const char *fn = r->fn;
  TITOP_IO_TRY(get_var(r, var, r->own, &v));
  if (!v) return TITOP_OK;
  TITOP_IO_TRY(get_cellstr(r, v, var, n, &names));
  for (size_t i = 0; i < n; i++) TITOP_IO_TRY(titop_lft_set_name(a, kind, i, names[i]));
done:
  titop__names_free(names, n);
  return st;
}

/* meta.format and meta.content, when present. */
static titop_status read_meta(reader *r, const char **content_seen) {
  matvar_t *m = NULL, *f = NULL;
  titop_status st = TITOP_OK;
  const char *fn = r->fn;
  char *content = NULL;
  *content_seen = NULL;
  if (r->own && !has_var(r, "meta"))
    TITOP_IO_GOTO(TITOP_E_SPEC, "%s: variable meta is missing, and titop writes it last: the file is truncated",
                  r->path);
  TITOP_IO_TRY(get_var(r, "meta", 0, &m));
  if (!m) return TITOP_OK;
  if (m->class_type != MAT_C_STRUCT || m->rank != 2 || m->dims[0] != 1 || m->dims[1] != 1)
    TITOP_IO_GOTO(TITOP_E_SPEC, "%s: meta: expected a 1 x 1 struct", r->path);
  TITOP_IO_TRY(get_field(r, m, "format", 0, 0, &f));
  if (f) {
    size_t fmt = 0;
    TITOP_IO_TRY(get_count(r, f, "meta.format", 1.0, &fmt));
    if (fmt > TITOP_IO_MAT_FORMAT)
      TITOP_IO_GOTO(TITOP_E_SPEC, "%s: meta.format = %zu: written by a newer titop (this one reads format %d)", r->path,
                 fmt, TITOP_IO_MAT_FORMAT);
  }
  TITOP_IO_TRY(get_field(r, m, "content", 0, 0, &f));
  if (f) {
    TITOP_IO_TRY(get_string(r, f, "meta.content", &content));
    if (strcmp(content, "lft") && strcmp(content, "ss") && strcmp(content, "samples"))
      TITOP_IO_GOTO(TITOP_E_SPEC, "%s: meta.content = '%s', expected 'lft', 'ss' or 'samples'", r->path, content);
    *content_seen = strcmp(content, "lft") == 0 ? "lft" : strcmp(content, "ss") == 0 ? "ss" : "samples";
  }
done:
  free(content);
  return st;
}

/* ---- exported function --------------------------------------------------- */

titop_status titop_io_read_mat(const char *path, titop_lft **out) {
  static const char *const lft_nm[4] = {"Ap", "Bp", "Cp", "Dp"};
  static const char *const ss_nm[4] = {"A", "B", "C", "D"};
  const char *fn = __func__;
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  if (!path[0]) TITOP_FAIL(TITOP_E_ARG, "path is empty");

  titop_status st = TITOP_OK;
  reader r;
  memset(&r, 0, sizeof r);
  r.fn = fn;
  r.path = path;
  blocks bl;
  memset(&bl, 0, sizeof bl);
  titop_lft *a = NULL;
  titop_ss *g = NULL;
  double *m = NULL;
  char **dnames = NULL, **dexp = NULL;
  size_t nw = 0, nx = 0, nu = 0, ny = 0, ndexp = 0;
  const char *content = NULL;
  const double *x[4] = {NULL, NULL, NULL, NULL};
  size_t rows[4] = {0, 0, 0, 0}, cols[4] = {0, 0, 0, 0};
  size_t mr = 0, mc = 0, ld = 1, nel = 0;
  int is_lft = 0;

  TITOP_IO_TRY(titop__mat_scan(fn, path, path));
  r.mat = Mat_Open(path, MAT_ACC_RDONLY);
  if (!r.mat) TITOP_IO_GOTO(TITOP_E_IO, "%s: libmatio cannot open it as a MAT file", path);
  {
    const char *hdr = Mat_GetHeader(r.mat);
    r.own = hdr && strncmp(hdr, TITOP__MAT_HEADER_PREFIX, strlen(TITOP__MAT_HEADER_PREFIX)) == 0;
  }
  TITOP_IO_TRY(read_meta(&r, &content));
  if (content && strcmp(content, "samples") == 0)
    TITOP_IO_GOTO(TITOP_E_SPEC, "%s: a samples file (meta.content = 'samples', 3-D arrays), not one model", path);
  {
    static const char *const lft_vars[6] = {"Ap", "Bp", "Cp", "Dp", "nw", "blk"};
    for (int q = 0; q < 6; q++) is_lft |= has_var(&r, lft_vars[q]);
  }
  if (!is_lft && !has_var(&r, "A") && !has_var(&r, "B") && !has_var(&r, "C") && !has_var(&r, "D"))
    TITOP_IO_GOTO(TITOP_E_SPEC, "%s: neither an LFT (variables Ap Bp Cp Dp nw blk) nor a state-space system (A B C D)",
               path);

  if (is_lft) {
    matvar_t *vblk = NULL, *vnw = NULL, *v = NULL;
    size_t nw_file = 0;
    TITOP_IO_TRY(get_var(&r, "blk", 1, &vblk));
    TITOP_IO_TRY(read_blocks(&r, vblk, &bl, &nw));
    TITOP_IO_TRY(get_var(&r, "nw", 1, &vnw));
    TITOP_IO_TRY(get_count(&r, vnw, "nw", 0.0, &nw_file));
    if (nw_file != nw) TITOP_IO_GOTO(TITOP_E_SPEC, "%s: nw = %zu but sum(blk.reps) = %zu", path, nw_file, nw);
    TITOP_IO_TRY(read_four(&r, lft_nm, x, rows, cols));
    TITOP_IO_TRY(check_sizes(&r, lft_nm, rows, cols, nw, &nx, &nu, &ny));
    /* BlockStructure, when present: k x 2 rows [-reps 0] */
    TITOP_IO_TRY(get_var(&r, "BlockStructure", r.own, &v));
    if (v) {
      size_t br = 0, bc = 0;
      TITOP_IO_TRY(check_double(&r, v, "BlockStructure", &br, &bc));
      if (!(br == bl.k && bc == 2) && !(bl.k == 0 && br * bc == 0))
        TITOP_IO_GOTO(TITOP_E_SPEC, "%s: BlockStructure: %zu x %zu, expected %zu x 2 (one row per block of blk)", path, br,
                   bc, bl.k);
      const double *bs = v->data;
      for (size_t b = 0; b < bl.k; b++)
        if (bs[b] != -(double)bl.reps[b] || bs[b + bl.k] != 0.0)
          TITOP_IO_GOTO(TITOP_E_SPEC, "%s: BlockStructure(%zu,:) = [%g %g] but blk(%zu).reps = %zu: expected [-%zu 0]",
                     path, b + 1, bs[b], bs[b + bl.k], b + 1, bl.reps[b], bl.reps[b]);
    }
  } else {
    TITOP_IO_TRY(read_four(&r, ss_nm, x, rows, cols));
    TITOP_IO_TRY(check_sizes(&r, ss_nm, rows, cols, 0, &nx, &nu, &ny));
  }

  /* M = [A B; C D] in titop's layout (lft.md section 0), then the model */
  mr = nx + nw + ny;
  mc = nx + nw + nu;
  ld = mr ? mr : 1;
  if (!titop__mul_ok(ld, mc ? mc : 1, &nel)) TITOP_IO_GOTO(TITOP_E_OVERFLOW, "%s: model too large", path);
  TITOP_IO_TRY(titop__calloc(nel, sizeof *m, &m));
  {
    size_t r0[4] = {0, 0, nx, nx}, c0[4] = {0, nx, 0, nx};
    for (int q = 0; q < 4; q++)
      if (rows[q] && cols[q])
        for (size_t j = 0; j < cols[q]; j++)
          memcpy(m + r0[q] + (c0[q] + j) * ld, x[q] + j * rows[q], rows[q] * sizeof *m);
  }
  {
    titop_status ns = titop_lft_new(nx, nu, ny, bl.k, bl.par, bl.reps, m, ld, &a);
    if (ns < 0) {
      char msg[1024];
      snprintf(msg, sizeof msg, "%s", titop_errmsg());
      TITOP_IO_GOTO(ns, "%s: blk: %s", path, msg);
    }
  }
  TITOP_IO_TRY(read_names(&r, a, "InputName", TITOP_CHAN_INPUT, nu));
  TITOP_IO_TRY(read_names(&r, a, "OutputName", TITOP_CHAN_OUTPUT, ny));
  TITOP_IO_TRY(read_names(&r, a, "StateName", TITOP_CHAN_STATE, nx));

  if (is_lft) {
    matvar_t *v = NULL;
    /* DeltaName, when present, must follow [io-delta-names] */
    TITOP_IO_TRY(get_var(&r, "DeltaName", r.own, &v));
    if (v) {
      TITOP_IO_TRY(get_cellstr(&r, v, "DeltaName", nw, &dnames));
      TITOP_IO_TRY(titop__delta_names(fn, a, &dexp, &ndexp));
      for (size_t i = 0; i < nw; i++)
        if (strcmp(dnames[i], dexp[i]) != 0)
          TITOP_IO_GOTO(TITOP_E_SPEC, "%s: DeltaName{%zu} = '%s' but blk gives '%s'", path, i + 1, dnames[i], dexp[i]);
    }
    /* the nominal A B C D, when present, must be the nominal closing of what was read */
    int any = 0;
    for (int q = 0; q < 4; q++) any |= has_var(&r, ss_nm[q]);
    if (any || r.own) {
      const double *y[4];
      size_t yr[4], yc[4];
      titop_mat gm[4];
      TITOP_IO_TRY(read_four(&r, ss_nm, y, yr, yc));
      titop_status ns = titop_lft_nominal(a, &g);
      if (ns < 0) {
        char msg[1024];
        snprintf(msg, sizeof msg, "%s", titop_errmsg());
        TITOP_IO_GOTO(TITOP_E_SPEC, "%s: A B C D: the model read cannot be closed at its nominal values: %s", path, msg);
      }
      titop_ss_get_abcd(g, &gm[0], &gm[1], &gm[2], &gm[3]);
      double diff = 0.0, scale = DBL_MIN;
      int worst = 0;
      for (int q = 0; q < 4; q++) {
        int empty_ok = (yr[q] * yc[q] == 0) && (gm[q].rows * gm[q].cols == 0);
        if (!empty_ok && (yr[q] != gm[q].rows || yc[q] != gm[q].cols))
          TITOP_IO_GOTO(TITOP_E_SPEC, "%s: %s: %zu x %zu, but the nominal model of Ap..Dp is %zu x %zu", path, ss_nm[q],
                     yr[q], yc[q], gm[q].rows, gm[q].cols);
        if (empty_ok) continue;
        for (size_t j = 0; j < yc[q]; j++)
          for (size_t i = 0; i < yr[q]; i++) {
            double e = fabs(y[q][i + j * yr[q]] - TITOP_MAT(&gm[q], i, j));
            scale = fmax(scale, fmax(fabs(y[q][i + j * yr[q]]), fabs(TITOP_MAT(&gm[q], i, j))));
            if (e > diff) {
              diff = e;
              worst = q;
            }
          }
      }
      if (diff > NOMINAL_RTOL * scale)
        TITOP_IO_GOTO(TITOP_E_SPEC,
                   "%s: %s differs from the nominal closing of Ap..Dp by %.3g (relative %.3g > %g): inconsistent file",
                   path, ss_nm[worst], diff, diff / scale, NOMINAL_RTOL);
    }
  }
  *out = a;
  a = NULL;
done:
  for (size_t i = 0; i < r.nheld; i++) Mat_VarFree(r.held[i]);
  if (r.mat) Mat_Close(r.mat);
  blocks_free(&bl);
  titop_lft_free(a);
  titop_ss_free(g);
  free(m);
  titop__names_free(dnames, nw);
  titop__names_free(dexp, ndexp);
  return st;
}

titop_status titop_io_read_mat_array(const char *path, const char *name, titop_mat **m, char **text) {
  const char *fn = __func__;
  TITOP_ENTER();
  if (m) *m = NULL;
  if (text) *text = NULL;
  if (!path || !name) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !path ? "path" : "name");
  if (!m && !text) TITOP_FAIL(TITOP_E_NULL, "m and text are both NULL");
  titop_status st = TITOP_OK;
  reader r;
  memset(&r, 0, sizeof r);
  r.fn = fn;
  r.path = path;
  matvar_t *v = NULL;
  size_t rows = 0, cols = 0;
  TITOP_IO_TRY(titop__mat_scan(fn, path, path));
  r.mat = Mat_Open(path, MAT_ACC_RDONLY);
  if (!r.mat) TITOP_IO_GOTO(TITOP_E_IO, "%s: libmatio cannot open it as a MAT file", path);
  if (!has_var(&r, name)) TITOP_IO_GOTO(TITOP_E_UNKNOWN_NAME, "%s: no variable '%s'", path, name);
  TITOP_IO_TRY(get_var(&r, name, 1, &v));
  if (v->class_type == MAT_C_CHAR) {
    if (!text) TITOP_IO_GOTO(TITOP_E_SPEC, "%s: %s is a string, expected a real double matrix", path, name);
    TITOP_IO_TRY(get_string(&r, v, name, text));
  } else {
    if (!m) TITOP_IO_GOTO(TITOP_E_SPEC, "%s: %s is not a string (class %s)", path, name, class_name(v->class_type));
    TITOP_IO_TRY(check_double(&r, v, name, &rows, &cols));
    TITOP_IO_TRY(titop_mat_new_from(rows, cols, v->data, rows ? rows : 1, m));
  }
done:
  for (size_t k = 0; k < r.nheld; k++) Mat_VarFree(r.held[k]);
  if (r.mat) Mat_Close(r.mat);
  if (st < 0 && text) {
    free(*text);
    *text = NULL;
  }
  return st;
}
