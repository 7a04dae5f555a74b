/* mtx.c -- Matrix Market reader (Boisvert, Pozo, Remington, "The Matrix Market exchange
 * formats: initial design", NISTIR 5935, 1996).
 *   banner   %%MatrixMarket matrix <coordinate|array> <real|integer|pattern> <general|symmetric|skew-symmetric>
 *   comments lines starting with '%'
 *   coordinate: size M N NNZ, entries I J [V], 1-based; symmetric files store the lower
 *               triangle (I >= J), expanded here;
 *   array:      size M N, then the values one per line, column by column (symmetric: the lower
 *               triangle column by column; skew-symmetric: below the diagonal), as dense data
 *               (modal participation factors, mode shapes) are usually written.
 * Complex and hermitian files are refused with a message saying so. */
#include <stdlib.h>
#include <string.h>

#include "fem_internal.h"

enum { SYM_GENERAL, SYM_SYMMETRIC, SYM_SKEW };

static int tok_is(const char *t, size_t n, const char *w) {
  return strlen(w) == n && titop__fem_has(t, n, w);
}

/* The reader proper on a buffer; messages "label:line: ...". */
static titop_status read_mtx(const char *func, const char *label, const void *data, size_t size, titop_spmat **out) {
  titop_status st = TITOP_OK;
  fem_text tx;
  fem_trip tr;
  const char *s = NULL, *tok[6];
  size_t len = 0, tl[6], nt = 0, got = 0;
  long m = 0, n = 0, nnz = 0;
  int sym = SYM_GENERAL, pattern = 0, more = 0, have_size = 0, array = 0;
  long ai = 0, aj = 0; /* array format: the next entry's row and column (0-based) */
  titop__fem_text_init(&tx, label, data, size);
  titop__fem_trip_init(&tr, 0);
  if (!titop__fem_text_next(&tx, &s, &len)) FEM_GOTO(TITOP_E_SPEC, "%s: empty file", tx.label);
  nt = titop__fem_tokens(s, len, tok, tl, 6, &more);
  if (nt < 5 || !tok_is(tok[0], tl[0], "%%MatrixMarket"))
    FEM_GOTO(TITOP_E_SPEC, "%s:1: not a Matrix Market file (expected the banner '%%%%MatrixMarket matrix coordinate ...')",
               tx.label);
  if (!tok_is(tok[1], tl[1], "matrix")) FEM_GOTO(TITOP_E_SPEC, "%s:1: object '%.*s' is not 'matrix'", tx.label, (int)tl[1], tok[1]);
  if (tok_is(tok[2], tl[2], "array"))
    array = 1;
  else if (!tok_is(tok[2], tl[2], "coordinate"))
    FEM_GOTO(TITOP_E_SPEC, "%s:1: format '%.*s' not supported (coordinate or array)", tx.label, (int)tl[2], tok[2]);
  if (tok_is(tok[3], tl[3], "pattern") && !array)
    pattern = 1;
  else if (!tok_is(tok[3], tl[3], "real") && !tok_is(tok[3], tl[3], "integer") && !tok_is(tok[3], tl[3], "double"))
    FEM_GOTO(TITOP_E_SPEC, "%s:1: field '%.*s' not supported (real, integer or pattern)", tx.label, (int)tl[3], tok[3]);
  if (tok_is(tok[4], tl[4], "symmetric"))
    sym = SYM_SYMMETRIC;
  else if (tok_is(tok[4], tl[4], "skew-symmetric"))
    sym = SYM_SKEW;
  else if (!tok_is(tok[4], tl[4], "general"))
    FEM_GOTO(TITOP_E_SPEC, "%s:1: symmetry '%.*s' not supported (general, symmetric or skew-symmetric)", tx.label,
               (int)tl[4], tok[4]);
  while (titop__fem_text_next(&tx, &s, &len)) {
    if (titop__fem_blank(s, len) || s[0] == '%') continue;
    nt = titop__fem_tokens(s, len, tok, tl, 4, &more);
    if (!have_size && array) {
      if (nt != 2 || more || !titop__fem_parse_long(tok[0], tl[0], &m) || !titop__fem_parse_long(tok[1], tl[1], &n))
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: size line of an array file must be 'M N' (two integers)", tx.label, tx.line);
      if (m < 0 || n < 0 || (size_t)m > TITOP_FEM_MAX_DIM || (size_t)n > TITOP_FEM_MAX_DIM)
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: size %ld x %ld out of range (0 .. %zu)", tx.label, tx.line, m, n,
                 (size_t)TITOP_FEM_MAX_DIM);
      if (sym != SYM_GENERAL && m != n)
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: a symmetric matrix must be square, not %ld x %ld", tx.label, tx.line, m, n);
      /* entries stored: all, the lower triangle, or below the diagonal */
      nnz = sym == SYM_GENERAL ? m * n : sym == SYM_SYMMETRIC ? n * (n + 1) / 2 : n * (n - 1) / 2;
      ai = sym == SYM_SKEW ? 1 : 0;
      have_size = 1;
      continue;
    }
    if (array) {
      double v = 0.0;
      if (nt != 1 || more || !titop__fem_parse_double(tok[0], tl[0], 0, &v))
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: an array entry is one finite number per line", tx.label, tx.line);
      if (got == (size_t)nnz) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: more entries than the %ld of the array", tx.label, tx.line, nnz);
      FEM_TRY(titop__fem_trip_add(&tr, (size_t)ai, (size_t)aj, v, 0.0));
      if (sym != SYM_GENERAL && ai != aj)
        FEM_TRY(titop__fem_trip_add(&tr, (size_t)aj, (size_t)ai, sym == SYM_SKEW ? -v : v, 0.0));
      got++;
      if (++ai == m) { /* next column: from the top, the diagonal or below it */
        aj++;
        ai = sym == SYM_GENERAL ? 0 : sym == SYM_SYMMETRIC ? aj : aj + 1;
      }
      continue;
    }
    if (!have_size) {
      if (nt != 3 || more || !titop__fem_parse_long(tok[0], tl[0], &m) || !titop__fem_parse_long(tok[1], tl[1], &n) ||
          !titop__fem_parse_long(tok[2], tl[2], &nnz))
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: size line must be 'M N NNZ' (three integers)", tx.label, tx.line);
      if (m < 0 || n < 0 || nnz < 0 || (size_t)m > TITOP_FEM_MAX_DIM || (size_t)n > TITOP_FEM_MAX_DIM)
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: size %ld x %ld with %ld entries out of range (0 .. %zu)", tx.label, tx.line, m,
                   n, nnz, (size_t)TITOP_FEM_MAX_DIM);
      if (sym != SYM_GENERAL && m != n)
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: a symmetric matrix must be square, not %ld x %ld", tx.label, tx.line, m, n);
      have_size = 1;
      continue;
    }
    long i = 0, j = 0;
    double v = 1.0;
    if (nt != (size_t)(pattern ? 2 : 3) || more)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: entry must be 'I J%s'", tx.label, tx.line, pattern ? "" : " V");
    if (!titop__fem_parse_long(tok[0], tl[0], &i) || !titop__fem_parse_long(tok[1], tl[1], &j) ||
        (!pattern && !titop__fem_parse_double(tok[2], tl[2], 0, &v)))
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: entry does not parse as integers and a finite number", tx.label, tx.line);
    if (got == (size_t)nnz) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: more entries than the %ld declared", tx.label, tx.line, nnz);
    if (i < 1 || i > m || j < 1 || j > n)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: entry (%ld, %ld) outside the %ld x %ld matrix", tx.label, tx.line, i, j, m, n);
    if (sym == SYM_SYMMETRIC && i < j)
      FEM_GOTO(TITOP_E_SPEC,
                 "%s:%zu: entry (%ld, %ld) above the diagonal of a matrix declared symmetric (only the lower "
                 "triangle may be stored)",
                 tx.label, tx.line, i, j);
    if (sym == SYM_SKEW && i <= j)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: entry (%ld, %ld) on or above the diagonal of a skew-symmetric matrix", tx.label,
                 tx.line, i, j);
    FEM_TRY(titop__fem_trip_add(&tr, (size_t)(i - 1), (size_t)(j - 1), v, 0.0));
    if (sym != SYM_GENERAL && i != j)
      FEM_TRY(titop__fem_trip_add(&tr, (size_t)(j - 1), (size_t)(i - 1), sym == SYM_SKEW ? -v : v, 0.0));
    got++;
  }
  if (!have_size) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: truncated: no size line", tx.label, tx.line);
  if (got != (size_t)nnz)
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: truncated: %zu of the %ld declared entries", tx.label, tx.line, got, nnz);
  FEM_TRY(titop__fem_trip_build(&tr, (size_t)m, (size_t)n, "", out));
done:
  titop__fem_trip_free(&tr);
  return st;
}

titop_status titop_fem_read_mtx_mem(const char *label, const void *data, size_t size, titop_spmat **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!data && size) TITOP_FAIL(TITOP_E_NULL, "data is NULL");
  return read_mtx(__func__, label, data, size, out);
}

titop_status titop_fem_read_mtx(const char *path, titop_spmat **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  return titop__fem_read_mat_file(__func__, path, read_mtx, out);
}
