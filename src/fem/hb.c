/* hb.c -- Harwell-Boeing reader for assembled real (and pattern) matrices: RSA, RUA, RRA, PSA,
 * PUA, PRA, RZA (Duff, Grimes, Lewis, "Users' guide for the Harwell-Boeing sparse matrix
 * collection (release I)", CERFACS TR/PA/92/86, 1992, section 2.1):
 *   card 1   TITLE (A72) KEY (A8)
 *   card 2   TOTCRD PTRCRD INDCRD VALCRD RHSCRD (5I14)
 *   card 3   MXTYPE (A3) 11 blanks NROW NCOL NNZERO NELTVL (4I14)
 *   card 4   PTRFMT (A16) INDFMT (A16) VALFMT (A20) RHSFMT (A20)
 *   card 5   RHSTYP NRHS NRHSIX, present only when RHSCRD > 0
 *   then PTRCRD cards of NCOL+1 column pointers, INDCRD cards of NNZERO row indices and VALCRD
 *   cards of NNZERO values, each in its Fortran format (fixed-width fields). Symmetric and
 *   skew-symmetric matrices store the lower triangle by columns; they are expanded here.
 * The right-hand sides, if any, are not read. */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "fem_internal.h"

/* Read `cards` cards of fixed-width fields into want numbers (ints when iv != NULL). */
static titop_status read_fields(const char *func, fem_text *tx, const char *what, long cards, const fem_ffmt *f,
                                size_t want, long *iv, double *dv) {
  titop_status st = TITOP_OK;
  const char *s = NULL;
  size_t len = 0, got = 0;
  for (long c = 0; c < cards; c++) {
    if (!titop__fem_text_next(tx, &s, &len))
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: truncated in the %s (card %ld of %ld)", tx->label, tx->line, what, c + 1, cards);
    for (long k = 0; k < f->per && got < want; k++) {
      size_t b = (size_t)(k * f->width);
      if (b >= len) break;
      size_t w = (size_t)f->width;
      if (b + w > len) w = len - b;
      if (titop__fem_blank(s + b, w)) break;
      int ok = iv ? titop__fem_parse_long(s + b, w, &iv[got]) : titop__fem_parse_double(s + b, w, 0, &dv[got]);
      if (!ok)
        FEM_GOTO(TITOP_E_SPEC, "%s:%zu: %s field %ld ('%.*s') does not parse", tx->label, tx->line, what, k + 1, (int)w,
                 s + b);
      got++;
    }
  }
  if (got != want) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: %zu %s read, %zu expected", tx->label, tx->line, got, what, want);
done:
  return st;
}

static titop_status read_hb(const char *func, const char *label, const void *data, size_t size, titop_spmat **out) {
  titop_status st = TITOP_OK;
  fem_text tx;
  fem_trip tr;
  const char *s = NULL, *tok[6];
  size_t len = 0, tl[6], nt = 0;
  long crd[5] = {0, 0, 0, 0, 0}, dim[4] = {0, 0, 0, 0}, m = 0, n = 0, nnz = 0;
  long *ptr = NULL, *ind = NULL;
  double *val = NULL;
  char key[9] = "", type[4] = "";
  fem_ffmt fp, fi, fv;
  int more = 0;
  titop__fem_text_init(&tx, label, data, size);
  titop__fem_trip_init(&tr, 0);
  if (!titop__fem_text_next(&tx, &s, &len)) FEM_GOTO(TITOP_E_SPEC, "%s: empty file", tx.label);
  if (len > 72) {
    size_t kl = len - 72 < 8 ? len - 72 : 8, a = 0;
    for (size_t k = 0; k < kl; k++)
      if (!isspace((unsigned char)s[72 + k])) key[a++] = s[72 + k];
    key[a] = '\0';
  }
  if (!titop__fem_text_next(&tx, &s, &len)) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: truncated header", tx.label, tx.line);
  nt = titop__fem_tokens(s, len, tok, tl, 5, &more);
  if (nt < 4 || more)
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: card 2 must hold TOTCRD PTRCRD INDCRD VALCRD [RHSCRD]: not a Harwell-Boeing file",
             tx.label, tx.line);
  for (size_t k = 0; k < nt; k++)
    if (!titop__fem_parse_long(tok[k], tl[k], &crd[k]) || crd[k] < 0 || crd[k] > (long)TITOP_FEM_MAX_DIM)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: card count %zu ('%.*s') is not a valid integer: not a Harwell-Boeing file",
               tx.label, tx.line, k + 1, (int)tl[k], tok[k]);
  if (!titop__fem_text_next(&tx, &s, &len)) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: truncated header", tx.label, tx.line);
  if (len < 3) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: card 3 has no matrix type", tx.label, tx.line);
  for (int k = 0; k < 3; k++) type[k] = (char)toupper((unsigned char)s[k]);
  type[3] = '\0';
  nt = titop__fem_tokens(s + 3, len - 3, tok, tl, 6, &more);
  if (nt < 3 || more) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: card 3 must hold MXTYPE NROW NCOL NNZERO [NELTVL]", tx.label, tx.line);
  for (size_t k = 0; k < nt && k < 4; k++)
    if (!titop__fem_parse_long(tok[k], tl[k], &dim[k]) || dim[k] < 0)
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: size field %zu ('%.*s') is not a non-negative integer", tx.label, tx.line, k + 1,
               (int)tl[k], tok[k]);
  if (!(type[0] == 'R' || type[0] == 'P'))
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix type '%s' not supported (real or pattern only)", tx.label, tx.line, type);
  if (!(type[1] == 'S' || type[1] == 'U' || type[1] == 'R' || type[1] == 'Z'))
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix type '%s': symmetry letter must be S, U, R or Z", tx.label, tx.line, type);
  if (type[2] != 'A')
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: matrix type '%s' not supported (assembled 'A' only, not elemental)", tx.label,
             tx.line, type);
  m = dim[0];
  n = dim[1];
  nnz = dim[2];
  if ((size_t)m > TITOP_FEM_MAX_DIM || (size_t)n > TITOP_FEM_MAX_DIM || (size_t)nnz > TITOP_FEM_MAX_DIM)
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: size %ld x %ld with %ld entries out of range", tx.label, tx.line, m, n, nnz);
  /* every pointer and index takes at least one character: larger counts mean a truncated file */
  if ((size_t)n + 1 > size || (size_t)nnz > size)
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: truncated: %ld columns and %ld entries cannot fit in %zu bytes", tx.label, tx.line,
             n, nnz, size);
  if ((type[1] == 'S' || type[1] == 'Z') && m != n)
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: symmetric type '%s' but %ld x %ld", tx.label, tx.line, type, m, n);
  if (!titop__fem_text_next(&tx, &s, &len)) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: truncated header", tx.label, tx.line);
  if (!titop__fem_parse_ffmt(s, len < 16 ? len : 16, &fp) || len < 32 || !titop__fem_parse_ffmt(s + 16, 16, &fi))
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: pointer or index format is not a Fortran integer format like (16I5)", tx.label,
             tx.line);
  if (type[0] == 'R' && (len <= 32 || !titop__fem_parse_ffmt(s + 32, len - 32 < 20 ? len - 32 : 20, &fv)))
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: value format is not a Fortran real format like (4E20.12)", tx.label, tx.line);
  if (crd[4] > 0 && !titop__fem_text_next(&tx, &s, &len))
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: truncated header (card 5)", tx.label, tx.line);
  FEM_TRY(titop__calloc((size_t)n + 1, sizeof *ptr, &ptr));
  FEM_TRY(titop__calloc((size_t)nnz, sizeof *ind, &ind));
  FEM_TRY(read_fields(func, &tx, "column pointers", crd[1], &fp, (size_t)n + 1, ptr, NULL));
  if (ptr[0] != 1) FEM_GOTO(TITOP_E_SPEC, "%s:%zu: first column pointer is %ld, not 1", tx.label, tx.line, ptr[0]);
  for (long j = 0; j < n; j++)
    if (ptr[j + 1] < ptr[j])
      FEM_GOTO(TITOP_E_SPEC, "%s:%zu: column pointers decrease at column %ld (%ld then %ld)", tx.label, tx.line, j + 1,
               ptr[j], ptr[j + 1]);
  if (ptr[n] != nnz + 1)
    FEM_GOTO(TITOP_E_SPEC, "%s:%zu: last column pointer %ld but NNZERO = %ld", tx.label, tx.line, ptr[n], nnz);
  FEM_TRY(read_fields(func, &tx, "row indices", crd[2], &fi, (size_t)nnz, ind, NULL));
  if (type[0] == 'R') {
    FEM_TRY(titop__calloc((size_t)nnz, sizeof *val, &val));
    FEM_TRY(read_fields(func, &tx, "values", crd[3], &fv, (size_t)nnz, NULL, val));
  }
  for (long j = 0; j < n; j++)
    for (long k = ptr[j] - 1; k < ptr[j + 1] - 1; k++) {
      long i = ind[k];
      double v = val ? val[k] : 1.0;
      if (i < 1 || i > m)
        FEM_GOTO(TITOP_E_SPEC, "%s: entry %ld: row index %ld outside 1..%ld (column %ld)", tx.label, k + 1, i, m, j + 1);
      if (type[1] == 'S' && i < j + 1)
        FEM_GOTO(TITOP_E_SPEC,
                 "%s: entry %ld: (%ld, %ld) above the diagonal of a matrix declared symmetric ('%s' stores the lower "
                 "triangle)",
                 tx.label, k + 1, i, j + 1, type);
      if (type[1] == 'Z' && i <= j + 1)
        FEM_GOTO(TITOP_E_SPEC, "%s: entry %ld: (%ld, %ld) on or above the diagonal of a skew-symmetric matrix",
                 tx.label, k + 1, i, j + 1);
      FEM_TRY(titop__fem_trip_add(&tr, (size_t)(i - 1), (size_t)j, v, 0.0));
      if ((type[1] == 'S' || type[1] == 'Z') && i != j + 1)
        FEM_TRY(titop__fem_trip_add(&tr, (size_t)j, (size_t)(i - 1), type[1] == 'Z' ? -v : v, 0.0));
    }
  FEM_TRY(titop__fem_trip_build(&tr, (size_t)m, (size_t)n, key, out));
done:
  free(ptr);
  free(ind);
  free(val);
  titop__fem_trip_free(&tr);
  return st;
}

titop_status titop_fem_read_hb_mem(const char *label, const void *data, size_t size, titop_spmat **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!data && size) TITOP_FAIL(TITOP_E_NULL, "data is NULL");
  return read_hb(__func__, label, data, size, out);
}

titop_status titop_fem_read_hb(const char *path, titop_spmat **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  return titop__fem_read_mat_file(__func__, path, read_hb, out);
}
