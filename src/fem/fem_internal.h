/* fem_internal.h -- private structures and helpers of the fem module: the sparse matrix, the
 * named-matrix set, the whole-file buffer with its line cursor, Fortran-style number fields and
 * a growable triplet list. Nothing here prints; every failure goes through err.h. */
#ifndef TITOP_SRC_FEM_INTERNAL_H
#define TITOP_SRC_FEM_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "titop/fem.h"
#include "err.h"

struct titop_spmat {
  size_t m, n;          /* rows, columns */
  size_t *p;            /* n + 1 column pointers */
  size_t *i;            /* p[n] sorted row indices per column */
  double *x, *z;        /* values; z imaginary parts or NULL */
  char *name;           /* never NULL ("" when unnamed) */
  titop_fem_dof *rdof;  /* m row labels or NULL */
  titop_fem_dof *cdof;  /* n column labels or NULL */
};

struct titop_fem_matset {
  size_t n, cap;
  titop_spmat **mat;
};

/* Error jumps that name the public function `func` (a local const char *), not the helper:
 * "titop_fem_read_mtx: k.mtx:12: ...". Both need `titop_status st` and a `done:` label. */
#define FEM_GOTO(code, ...)                                \
  do {                                                     \
    st = titop__err_set((code), func, __VA_ARGS__);        \
    goto done;                                             \
  } while (0)
#define FEM_TRY(expr)                                      \
  do {                                                     \
    titop_status fem_s_ = (expr);                          \
    if (fem_s_ < 0) {                                      \
      st = titop__err_wrap(fem_s_, func);                  \
      goto done;                                           \
    }                                                      \
  } while (0)

/* ---- files and lines (text.c) --------------------------------------------------- */

/* Upper bound on a file the readers load (bytes): a guard, not a format limit. */
#define TITOP_FEM_MAX_FILE ((size_t)1 << 36)

/* Largest number of rows or columns a reader accepts: a guard against headers that would make
 * the column-pointer array absurdly large (documented in docs/modules/fem.md). */
#ifndef TITOP_FEM_MAX_DIM /* the fuzz build lowers it (tests/fuzz/build_fuzzers.sh) */
#define TITOP_FEM_MAX_DIM ((size_t)1 << 26)
#endif

/* Read the whole file into a NUL-terminated buffer (*size excludes the NUL). */
titop_status titop__fem_slurp(const char *func, const char *path, char **buf, size_t *size);

/* A reader of a one-matrix format (Matrix Market, Harwell-Boeing) on a buffer. */
typedef titop_status (*titop__fem_mat_reader)(const char *func, const char *label, const void *data, size_t size,
                                              titop_spmat **out);
/* The matrix of the file `path` read by rd (the whole file in memory, then freed). */
titop_status titop__fem_read_mat_file(const char *func, const char *path, titop__fem_mat_reader rd, titop_spmat **out);
/* A reader of a multi-matrix format on a buffer: every matrix, or only the one named `only`. */
typedef titop_status (*titop__fem_set_reader)(const char *func, const char *label, const void *data, size_t size,
                                              const char *only, titop_fem_matset **out);
/* The matrices of the file `path` read by rd (the whole file in memory, then freed). */
titop_status titop__fem_read_set_file(const char *func, const char *path, titop__fem_set_reader rd, const char *only,
                                      titop_fem_matset **out);
/* The matrix named `only` of the file `path` read by rd (the set's only matrix, taken over). */
titop_status titop__fem_read_named_file(const char *func, const char *path, titop__fem_set_reader rd, const char *only,
                                        titop_spmat **out);

/* Line cursor over a buffer (not necessarily NUL-terminated). */
typedef struct fem_text {
  const char *label;     /* file name for messages */
  const char *buf;
  size_t size, pos;
  size_t line;           /* 1-based number of the line last returned */
} fem_text;

void titop__fem_text_init(fem_text *t, const char *label, const void *data, size_t size);
/* Next line: *s and *len (without the end of line, CR stripped); 0 at end of buffer. */
int titop__fem_text_next(fem_text *t, const char **s, size_t *len);

/* Parse a number of at most len characters (leading/trailing blanks allowed, D or d as
 * exponent letter, Fortran/NASTRAN short exponents "1.5-3" when short_exp). 1 on success. */
int titop__fem_parse_double(const char *s, size_t len, int short_exp, double *v);
/* Integer field (blanks around); 1 on success, 0 for junk, overflow or an empty field. */
int titop__fem_parse_long(const char *s, size_t len, long *v);
/* A Fortran edit descriptor for a card: fields per card and field width, from "(16I5)",
 * "(1P,4E20.12)", "1P,3E23.16", "(5D16.8)", "(4F20.8)" (scale factor and parentheses optional). */
typedef struct fem_ffmt {
  long per;
  long width;
  char letter; /* I, E, D, F or G */
} fem_ffmt;
int titop__fem_parse_ffmt(const char *s, size_t len, fem_ffmt *f);
/* Split a line into at most max blank-separated tokens; returns the count (excess ignored,
 * *more set when there were more). */
size_t titop__fem_tokens(const char *s, size_t len, const char **tok, size_t *tlen, size_t max, int *more);
/* 1 when the line is blank. */
int titop__fem_blank(const char *s, size_t len);
/* Case-insensitive prefix / substring tests on a line. */
int titop__fem_has(const char *s, size_t len, const char *needle);

/* ---- triplets (spmat.c) --------------------------------------------------------- */

typedef struct fem_trip {
  size_t n, cap;
  size_t *i, *j;
  double *x, *z;  /* z allocated only for complex lists */
  int cplx;
} fem_trip;

void titop__fem_trip_init(fem_trip *t, int cplx);
titop_status titop__fem_trip_add(fem_trip *t, size_t i, size_t j, double x, double z);
void titop__fem_trip_free(fem_trip *t);
/* CSC matrix of the list (duplicates summed), named. */
titop_status titop__fem_trip_build(const fem_trip *t, size_t m, size_t n, const char *name, titop_spmat **out);

/* Set the name of a matrix (copy). */
titop_status titop__spmat_set_name(titop_spmat *a, const char *name);
/* Append a matrix to a set (ownership moves to the set, also on failure). */
titop_status titop__matset_push(titop_fem_matset *s, titop_spmat *a);
/* Empty set. */
titop_status titop__matset_new(titop_fem_matset **out);
/* Names of a set, comma-separated, for messages (static thread-local storage). */
const char *titop__matset_names(const titop_fem_matset *s);

/* Maximum |a_ij| over stored entries (modulus for complex). */
double titop__spmat_maxabs(const titop_spmat *a);

#endif /* TITOP_SRC_FEM_INTERNAL_H */
