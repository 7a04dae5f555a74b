/* titop/fem.h -- finite-element data: sparse matrices and the readers of Matrix Market,
 * Harwell-Boeing, NASTRAN OUTPUT4, DMIG punch and f06 tables.
 *
 * Every reader takes either a path or a memory buffer with a label (the label plays the part
 * of the file name in messages). A malformed file gives TITOP_E_SPEC and a message naming the
 * file and the line (text formats) or the record and byte offset (binary OUTPUT4), e.g.
 *     "titop_fem_read_mtx: k.mtx:12: entry (3, 60): row 60 > 48 rows".
 * A reader never crashes on bad input: every reader is fuzzed (docs/modules/fem.md).
 * Formats and the layout details relied on: docs/modules/fem.md "Readers".
 *
 * Module index
 *   titop_spmat_new_triplet(m, n, nz, I, J, X, Z, &A)  A = sum of triplets (CSC, duplicates summed)
 *   titop_spmat_copy, titop_spmat_free                    life cycle
 *   titop_spmat_dims(A, &m, &n, &nnz), titop_spmat_is_complex(A), titop_spmat_name(A)
 *   titop_spmat_get_csc(A, &p, &i, &x, &z)                borrowed CSC arrays
 *   titop_spmat_get(A, i, j, &re, &im)                    one entry
 *   titop_spmat_to_dense(A, &Re, &Im)                     dense titop_mat (real and imaginary parts)
 *   titop_spmat_symmetry(A, &asym)                        max |A - A^T| / max |A|
 *   titop_spmat_row_dofs / col_dofs(A, &n)                NASTRAN (grid, component) labels (DMIG)
 *   titop_fem_read_mtx(path, &A)                          Matrix Market coordinate or array, real/integer/pattern
 *   titop_fem_read_hb(path, &A)                           Harwell-Boeing RSA / RUA / RRA
 *   titop_fem_read_op4(path, &S)                          every matrix of an OUTPUT4 file (text or binary)
 *   titop_fem_read_op4_named(path, name, &A)              one matrix of an OUTPUT4 file
 *   titop_fem_read_dmig(path, &S), titop_fem_read_dmig_named(path, name, &A)   DMIG punch
 *   titop_fem_read(path, format, name, &A)               any of the four, format from extension or content
 *   titop_fem_matset_count / name / get / find / take     the named matrices of one file
 *   titop_f06_read(path, &F), titop_f06_free(F)           f06 tables
 *   titop_f06_get_gpwg(F, &g)                             grid-point weight generator
 *   titop_f06_get_eigenvalues(F, &n, &rows)               real eigenvalue table
 *   titop_f06_get_participation / get_effective_mass(F, &n, &rows)   modal tables (if printed)
 *   titop_f06_get_eigenvector(F, mode, ngrid, grids, v)   eigenvector of a mode at requested grids
 *   every reader has a _mem variant: (label, data, size, ...)
 */
#ifndef TITOP_FEM_H
#define TITOP_FEM_H

#include <stddef.h>
#include "titop/mat.h"
#include "titop/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- types ------------------------------------------------------------------ */

/* A sparse matrix in compressed sparse column form, real or complex, always stored in full
 * (a symmetric file is expanded to both triangles). Opaque. */
typedef struct titop_spmat titop_spmat;

/* A NASTRAN degree-of-freedom label: grid (or scalar point) id and component (1..6 for a grid,
 * 0 for a scalar point). */
typedef struct titop_fem_dof {
  long grid;
  int comp;
} titop_fem_dof;

/* The named matrices read from one OUTPUT4 or punch file, in file order. Opaque. */
typedef struct titop_fem_matset titop_fem_matset;

/* ---- sparse matrices: life cycle ---------------------------------------------- */

/* titop_spmat_new_triplet -- sparse matrix from (row, column, value) triplets.
 * Purpose:   A(i_k, j_k) += x_k (+ 1i z_k), k = 0..nz-1, stored as CSC with sorted rows;
 *            duplicates are summed; explicit zeros are kept.
 * Arguments: rows, cols [in] sizes; nz [in] triplets; ti, tj [in] 0-based indices (NULL when
 *            nz = 0); x [in] real parts; z [in] imaginary parts or NULL (real matrix); out [out].
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (an index out of range, naming k);
 *            TITOP_E_NONFINITE (x_k or z_k); TITOP_E_OVERFLOW; TITOP_E_NOMEM.
 * Method:    counting sort by column then by row (two passes, O(nz + rows + cols)).
 * Ownership: caller frees *out with titop_spmat_free.
 * Verified:  tests/fem/test_fem_errors.c (range and NULL rules), tests/fem/test_fem_cb_beam.c
 *            (Rayleigh damping assembled from triplets).
 */
TITOP_API titop_status titop_spmat_new_triplet(size_t rows, size_t cols, size_t nz, const size_t *ti,
                                               const size_t *tj, const double *x, const double *z,
                                               titop_spmat **out);
/* titop_spmat_copy -- deep copy (name and labels included). Returns TITOP_OK, TITOP_E_NULL, TITOP_E_NOMEM. */
TITOP_API titop_status titop_spmat_copy(const titop_spmat *a, titop_spmat **out);
/* titop_spmat_free -- release; NULL is a no-op. */
TITOP_API void titop_spmat_free(titop_spmat *a);

/* ---- sparse matrices: queries ------------------------------------------------- */

/* titop_spmat_dims -- rows, columns and stored entries (any output may be NULL).
 * Returns TITOP_OK; TITOP_E_NULL (a). */
TITOP_API titop_status titop_spmat_dims(const titop_spmat *a, size_t *rows, size_t *cols, size_t *nnz);
/* titop_spmat_is_complex -- 1 for a complex matrix, 0 for a real one or NULL. */
TITOP_API int titop_spmat_is_complex(const titop_spmat *a);
/* titop_spmat_name -- name in the file (OUTPUT4, DMIG, HB key, "" otherwise); borrowed, valid
 * until a is freed; NULL for NULL. */
TITOP_API const char *titop_spmat_name(const titop_spmat *a);
/* titop_spmat_get_csc -- borrowed CSC arrays: column j holds rows i[p[j]..p[j+1]-1] (sorted)
 * with values x[.] (+ 1i z[.]); z is NULL for a real matrix. Valid until a is freed.
 * Returns TITOP_OK; TITOP_E_NULL (a). Any output pointer may be NULL. */
TITOP_API titop_status titop_spmat_get_csc(const titop_spmat *a, const size_t **p, const size_t **i,
                                           const double **x, const double **z);
/* titop_spmat_get -- entry (i, j) (0 when not stored); im may be NULL.
 * Returns TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (index out of range). Cost O(log nnz(column)). */
TITOP_API titop_status titop_spmat_get(const titop_spmat *a, size_t i, size_t j, double *re, double *im);
/* titop_spmat_to_dense -- dense copies of the real part and (complex matrices) the imaginary part.
 * Arguments: re [out] rows x cols; im [out] or NULL (for a complex matrix the imaginary part
 *            is then dropped; for a real one *im is set to NULL).
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_OVERFLOW; TITOP_E_NOMEM.
 * Ownership: caller frees with titop_mat_free. Verified: tests/fem/test_fem_op4.c. */
TITOP_API titop_status titop_spmat_to_dense(const titop_spmat *a, titop_mat **re, titop_mat **im);
/* titop_spmat_symmetry -- relative asymmetry max |A(i,j) - A(j,i)| / max |A| (0 for a zero
 * matrix; complex: modulus, no conjugation). Returns TITOP_OK; TITOP_E_NULL; TITOP_E_DIM
 * (not square); TITOP_E_NOMEM. Cost O(nnz log). */
TITOP_API titop_status titop_spmat_symmetry(const titop_spmat *a, double *asym);
/* titop_spmat_row_dofs, titop_spmat_col_dofs -- the NASTRAN labels of the rows / columns of a
 * DMIG matrix (sorted by grid then component), NULL (and *n = 0) for other readers. Borrowed. */
TITOP_API const titop_fem_dof *titop_spmat_row_dofs(const titop_spmat *a, size_t *n);
TITOP_API const titop_fem_dof *titop_spmat_col_dofs(const titop_spmat *a, size_t *n);

/* ---- readers: single-matrix formats ------------------------------------------- */

/* titop_fem_read_mtx -- Matrix Market coordinate or array file.
 * Purpose:   "%%MatrixMarket matrix coordinate <field> <symmetry>", field real, integer or
 *            pattern (pattern entries are 1), symmetry general, symmetric or skew-symmetric
 *            (lower triangle stored, expanded on reading); or "%%MatrixMarket matrix array
 *            real <symmetry>": the values column by column (the lower triangle for symmetric,
 *            below the diagonal for skew-symmetric). Complex files are refused.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_IO (cannot open or read, naming the path);
 *            TITOP_E_SPEC (bad banner, size line, entry, an index out of range, an entry above
 *            the diagonal of a symmetric file, fewer or more entries than declared; the
 *            message gives file:line); TITOP_E_NONFINITE; TITOP_E_OVERFLOW; TITOP_E_NOMEM.
 * Method:    line reader; strtod; titop_spmat_new_triplet (duplicates summed, as the MM spec allows).
 * Cost:      O(file size + nnz). Ownership: caller frees *out.
 * Verified:  tests/fem/test_fem_hb_mtx.c (BCSSTK01 MTX = RSA), tests/fem/test_fem_errors.c.
 */
TITOP_API titop_status titop_fem_read_mtx(const char *path, titop_spmat **out);
TITOP_API titop_status titop_fem_read_mtx_mem(const char *label, const void *data, size_t size, titop_spmat **out);

/* titop_fem_read_hb -- Harwell-Boeing file, assembled real matrix (RSA, RUA, RRA; also P..A
 * pattern, entries 1). Fortran formats (nIw) and (nEw.d), (nDw.d), (nFw.d), (nGw.d) with an
 * optional scale factor kP are parsed from the header; D exponents accepted.
 * Returns:   as titop_fem_read_mtx; TITOP_E_SPEC also for an unsupported type (complex,
 *            elemental), a pointer array that is not non-decreasing, a row index out of range,
 *            an entry above the diagonal of a symmetric matrix.
 * Method:    the header's card counts and Fortran field widths (Duff, Grimes, Lewis, "Users'
 *            guide for the Harwell-Boeing sparse matrix collection", 1992).
 * Verified:  tests/fem/test_fem_hb_mtx.c, tests/fem/test_fem_errors.c.
 */
TITOP_API titop_status titop_fem_read_hb(const char *path, titop_spmat **out);
TITOP_API titop_status titop_fem_read_hb_mem(const char *label, const void *data, size_t size, titop_spmat **out);

/* ---- readers: multi-matrix formats --------------------------------------------- */

/* titop_fem_read_op4 -- every matrix of a NASTRAN OUTPUT4 file, text or binary (detected from
 * the first record), dense, sparse-string and BIGMAT columns, real or complex, single or double.
 * Purpose:   text: header "NCOL NROW NF NTYPE" (4I8) NAME (A8) Fortran format (kEw.d); column
 *            records ICOL IROW NW; IROW > 0: dense, NW numbers from row IROW; IROW = 0: strings,
 *            each with header IS = IROW + 65536 (L+1) (or, BIGMAT = negative NROW, the two
 *            integers L+1, IROW), L words (a double is two words, a complex double four);
 *            the column ICOL = NCOL + 1 ends the matrix. Binary: Fortran sequential records with
 *            4-byte length markers, either byte order; the same records with 4-byte words
 *            (dense NW in words). Form 6 (symmetric) matrices are checked for symmetry.
 * Arguments: path [in]; out [out] the set of named matrices (file order).
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_IO; TITOP_E_SPEC (bad header, type or format;
 *            truncated record; row or column out of range; columns not increasing; a symmetric
 *            form whose matrix is not; text/binary mismatch; the message gives file:line or
 *            file: record r (byte b)); TITOP_E_NONFINITE; TITOP_E_OVERFLOW; TITOP_E_NOMEM.
 * Method:    one pass over the buffer; triplets per matrix, then titop_spmat_new_triplet.
 * Cost:      O(file size). Ownership: caller frees *out with titop_fem_matset_free.
 * Verified:  tests/fem/test_fem_op4.c (six layouts identical, closed-form matrices, KGG),
 *            tests/fem/test_fem_cb_n11.c (NASTRAN Craig-Bampton KAA, MAA), tests/fem/test_fem_errors.c.
 */
TITOP_API titop_status titop_fem_read_op4(const char *path, titop_fem_matset **out);
TITOP_API titop_status titop_fem_read_op4_mem(const char *label, const void *data, size_t size,
                                              titop_fem_matset **out);
/* titop_fem_read_op4_named -- the matrix `name` of an OUTPUT4 file (names compare without
 * trailing blanks). Returns as titop_fem_read_op4; TITOP_E_UNKNOWN_NAME (listing the names found). */
TITOP_API titop_status titop_fem_read_op4_named(const char *path, const char *name, titop_spmat **out);

/* titop_fem_read_dmig -- every DMIG matrix of a NASTRAN bulk-data / punch file.
 * Purpose:   header "DMIG NAME 0 IFO TIN TOUT POLAR . NCOL" then column entries
 *            "DMIG NAME GJ CJ . G1 C1 A1 B1 ..." in small-field (8), large-field ('*', 16) or
 *            free-field (comma) format, continuation lines '+', '*' or blank first field;
 *            numbers with E or D exponents or the NASTRAN short form "1.5-3". Forms
 *            IFO 1 (square), 6 (symmetric: one triangle given, mirrored; an entry given in both
 *            triangles must agree), 2 and 9 (rectangular); TIN 1, 2 real, 3, 4 complex
 *            (POLAR 1: magnitude and phase in degrees). Other bulk cards are skipped.
 *            Rows and columns are the sorted distinct (grid, component) pairs (for IFO 1 and 6
 *            the union of row and column DOFs); titop_spmat_row_dofs gives the labels.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_IO; TITOP_E_SPEC (bad header, a column entry
 *            without header, a bad field, an asymmetric pair in a symmetric matrix, no DMIG
 *            card; file:line); TITOP_E_NONFINITE; TITOP_E_OVERFLOW; TITOP_E_NOMEM.
 * Verified:  tests/fem/test_fem_dmig.c, tests/fem/test_fem_errors.c.
 */
TITOP_API titop_status titop_fem_read_dmig(const char *path, titop_fem_matset **out);
TITOP_API titop_status titop_fem_read_dmig_mem(const char *label, const void *data, size_t size,
                                               titop_fem_matset **out);
TITOP_API titop_status titop_fem_read_dmig_named(const char *path, const char *name, titop_spmat **out);

/* titop_fem_read -- one matrix from a Matrix Market, Harwell-Boeing, OUTPUT4 or DMIG file.
 * Purpose:   the reader for a user-named file: format "mtx", "hb", "op4" or "dmig"; NULL: from
 *            the extension (.mtx; .rsa .rb .hb; .op4; .pch .dmig .bdf .dat), else from the content
 *            (Matrix Market banner, a DMIG card, a binary record, a Harwell-Boeing type code on
 *            line 3, else text OUTPUT4). name: the matrix of an OUTPUT4 or punch file (NULL: the
 *            file must hold exactly one).
 * Returns:   as the format's reader; TITOP_E_ARG (unknown format; a name for a one-matrix format;
 *            no name for a file of several matrices, listing them); TITOP_E_IO.
 * Ownership: caller frees *out.
 * Verified:  tests/cli/test_cli_fem.py (OP4 by content, DMIG by name), tests/io/test_io_spec_fem.c.
 */
TITOP_API titop_status titop_fem_read(const char *path, const char *format, const char *name, titop_spmat **out);

/* Named-matrix sets: count, i-th name and matrix (borrowed, valid until the set is freed),
 * lookup by name (TITOP_E_UNKNOWN_NAME lists the names present), and take = a copy the caller owns. */
TITOP_API size_t titop_fem_matset_count(const titop_fem_matset *s);
TITOP_API const char *titop_fem_matset_name(const titop_fem_matset *s, size_t i);
TITOP_API const titop_spmat *titop_fem_matset_get(const titop_fem_matset *s, size_t i);
TITOP_API titop_status titop_fem_matset_find(const titop_fem_matset *s, const char *name, const titop_spmat **m);
TITOP_API titop_status titop_fem_matset_take(const titop_fem_matset *s, const char *name, titop_spmat **out);
TITOP_API void titop_fem_matset_free(titop_fem_matset *s);

/* ---- f06 tables ------------------------------------------------------------------ */

typedef struct titop_f06 titop_f06;

/* Grid-point weight generator (MSC/Simcenter "O U T P U T   F R O M   G R I D   P O I N T
 * W E I G H T   G E N E R A T O R"), as printed. Matrices column-major. */
typedef struct titop_f06_gpwg {
  long ref_point;   /* REFERENCE POINT (0: basic origin) */
  double mo[36];    /* M0: 6 x 6 rigid mass matrix at the reference point */
  double s[9];      /* S: transformation to the mass axis system */
  double mass[3];   /* mass in the directions X, Y, Z of S */
  double cg[9];     /* cg[d + 3 c]: coordinate c (x, y, z) of the centre of mass seen in direction d */
  double is[9];     /* I(S): inertia about the centre of mass, in S */
  double iq[3];     /* I(Q): principal inertias */
  double q[9];      /* Q: principal directions */
} titop_f06_gpwg;

/* One row of the REAL EIGENVALUES table. */
typedef struct titop_f06_eigenvalue {
  long mode, order;
  double eigenvalue, radians, cycles, genmass, genstiff;
} titop_f06_eigenvalue;

/* One row of the MODAL PARTICIPATION FACTORS or MODAL EFFECTIVE MASS table:
 * mode, frequency (cycles) and the six values T1 T2 T3 R1 R2 R3. */
typedef struct titop_f06_modal_row {
  long mode;
  double freq;
  double v[6];
} titop_f06_modal_row;

/* titop_f06_read -- the tables of an f06 file a flexible TITOP needs (titop.md 3.4).
 * Purpose:   grid-point weight generator (first occurrence), REAL EIGENVALUES, MODAL
 *            PARTICIPATION FACTORS and MODAL EFFECTIVE MASS where printed (rows: mode,
 *            frequency, six values), REAL EIGENVECTOR blocks (POINT ID, TYPE G: six values,
 *            S: one value; blocks continued over page breaks are joined). Page headers
 *            ("1" in column 1) and blank lines are skipped.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_IO; TITOP_E_SPEC (a table cut short or a row
 *            that does not parse, file:line; a file with none of the tables);
 *            TITOP_E_OVERFLOW; TITOP_E_NOMEM.
 * Ownership: caller frees *out with titop_f06_free (NULL-safe).
 * Verified:  tests/fem/test_fem_f06.c (beam_modes.f06 values as printed), tests/fem/test_fem_errors.c.
 */
TITOP_API titop_status titop_f06_read(const char *path, titop_f06 **out);
TITOP_API titop_status titop_f06_read_mem(const char *label, const void *data, size_t size, titop_f06 **out);
TITOP_API void titop_f06_free(titop_f06 *f);
/* titop_f06_get_gpwg -- copy of the weight generator output. Returns TITOP_OK; TITOP_E_NULL;
 * TITOP_E_UNKNOWN_NAME (the file has no weight generator output). */
TITOP_API titop_status titop_f06_get_gpwg(const titop_f06 *f, titop_f06_gpwg *g);
/* titop_f06_get_eigenvalues, _participation, _effective_mass -- borrowed table rows (valid
 * until f is freed); *n = 0 and *rows = NULL when the table was not printed.
 * Returns TITOP_OK; TITOP_E_NULL. */
TITOP_API titop_status titop_f06_get_eigenvalues(const titop_f06 *f, size_t *n, const titop_f06_eigenvalue **rows);
TITOP_API titop_status titop_f06_get_participation(const titop_f06 *f, size_t *n, const titop_f06_modal_row **rows);
TITOP_API titop_status titop_f06_get_effective_mass(const titop_f06 *f, size_t *n, const titop_f06_modal_row **rows);
/* titop_f06_get_eigenvector -- mode shape of mode `mode` (1-based, as printed) at ngrid grids.
 * Arguments: v [out] 6 ngrid values, grid k in v[6k .. 6k+5] (T1 T2 T3 R1 R2 R3; a scalar
 *            point fills v[6k] and zeros); written only on success.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_UNKNOWN_NAME (mode not printed, or a grid not in
 *            its block, naming it). */
TITOP_API titop_status titop_f06_get_eigenvector(const titop_f06 *f, long mode, size_t ngrid, const long *grids,
                                                 double *v);
/* titop_f06_eigenvector_modes -- number of eigenvector blocks read (modes with printed shapes). */
TITOP_API size_t titop_f06_eigenvector_modes(const titop_f06 *f);

#ifdef __cplusplus
}
#endif

#include "titop/fem_cb.h"

#endif /* TITOP_FEM_H */
