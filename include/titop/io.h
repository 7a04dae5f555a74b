/* titop/io.h -- export of uncertain models to MAT v5 and CSV files, and import of .mat files.
 *
 * The file contract (DESIGN section 6, shared/reference/lft.md section F.3) is
 * documented variable by variable in docs/io.md; MATLAB and Octave users
 * rebuild the model with docs/matlab/titop_load.m.
 *
 * Module index
 *   titop_io_write_mat(path, L, meta)       .mat: nominal A B C D, LFT Ap Bp Cp Dp (Delta channels
 *                                           first), nw, blk, BlockStructure, names, meta   [io-mat-1]
 *   titop_io_write_mat_ss(path, G)          .mat: plain A B C D and names                    [io-mat-ss]
 *   titop_io_write_mat_arrays(path, n, vars, content)  .mat: named matrices and strings   [io-mat-arrays]
 *   titop_io_read_mat_array(path, name, &M, &text)  one named matrix or string of any .mat
 *   titop_io_read_mat(path, &L)             a titop export, or any .mat with plain A B C D   [io-read-1]
 *   titop_io_write_samples(path, L, n, seed)  .mat: n evaluated models as 3-D arrays         [io-samples]
 *   titop_io_write_samples_cb(..., progress, user)  the same with a progress report per sample
 *   titop_io_write_csv(dir, L)              one CSV per matrix, header naming the channels   [io-csv-1]
 *
 * Delta channel names [io-delta-names]: the k-th occurrence (k = 1..reps) of the
 * parameter <name> is the Delta channel "delta:<name>:<k>", on both sides of the
 * loop (w_k = d z_k). Ap..Dp have inputs [delta channels; InputName] and outputs
 * [delta channels; OutputName]; the .mat file lists them in DeltaName.
 *
 * Atomic writes [io-atomic] (DESIGN section 3): every writer creates a
 * temporary file in the destination's directory, writes and flushes it to disk,
 * checks its structure, and renames it over the destination only then. A failed
 * export removes the temporary file: it leaves nothing behind and never
 * truncates or alters an existing file.
 *
 * Strings are UTF-8 in titop and UTF-16 (miUINT16 char arrays, MATLAB's own
 * character type) in the .mat files; names that are not valid UTF-8 are rejected.
 */
#ifndef TITOP_IO_H
#define TITOP_IO_H

#include <stddef.h>
#include <stdint.h>
#include "titop/lft.h"
#include "titop/ss.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Version of the .mat layout written in meta.format (docs/io.md); a reader
 * rejects a file whose meta.format is larger than the one it knows. */
#define TITOP_IO_MAT_FORMAT 1

/* Prefix of the Delta channel names [io-delta-names]. */
#define TITOP_IO_DELTA_PREFIX "delta:"

/* Optional facts recorded in the `meta` struct of a .mat export. */
typedef struct titop_export_meta {
  const titop_reduce_info *reduce; /* the reduction that produced the model (occurrences and states
                                      before/after, tol, residual); NULL if it was not reduced */
  const char *source;              /* where the model comes from, e.g. the spec file name; NULL allowed */
} titop_export_meta;

/* ---- export ------------------------------------------------------------- */

/* titop_io_write_mat -- export an uncertain model to a MAT v5 file.
 * Purpose:   write the contract of docs/io.md section 1 [io-mat-1]: A B C D = the nominal
 *            model F_u(M, Delta_nom), d_nom,i = (nominal_i - c_i)/h_i (titop/param.h);
 *            Ap Bp Cp Dp = M with the Delta channels first (titop_lft_get_abcd); nw; the
 *            block table blk (1 x k struct: name, kind, reps, nominal, lo, hi, center,
 *            halfwidth, unit, offset, dist, sigma); BlockStructure (k x 2, [-reps 0] per
 *            block, MATLAB mussv coding); InputName, OutputName, StateName, DeltaName
 *            (cell columns of strings); meta (library, version, format, reduction facts,
 *            source).
 * Arguments: path [in] destination file (UTF-8 path of the OS); its directory must exist.
 *            An existing regular file is replaced atomically and keeps its permission bits.
 *            a [in] the model. meta [in] or NULL; meta->reduce, when given, must describe a
 *            reduction whose result has a's sizes (nw_after = nw, nx_after = nx).
 * Returns:   TITOP_OK; a warning of the nominal closing (TITOP_W_ILLCOND: the file is
 *            written, its A B C D are as accurate as that closing);
 *            TITOP_E_NULL (path, a); TITOP_E_ARG (empty path; meta->reduce inconsistent
 *            with a; a name that is not valid UTF-8: the message names the channel);
 *            TITOP_E_ILLPOSED (the loop is singular at the nominal values);
 *            TITOP_E_OVERFLOW (a dimension above 2^31 - 1 or a variable above the MAT v5
 *            limit of 2^32 bytes); TITOP_E_NOMEM;
 *            TITOP_E_IO (the directory does not exist or is not writable, the destination
 *            is a directory or a read-only file, a write, flush, sync or rename failed, the
 *            written file is shorter than its contents: the message names the path, the
 *            step and the system's reason). On failure nothing is left behind and an
 *            existing file at path is unchanged.
 * Method:    libmatio (Mat_CreateVer MAT_FT_MAT5, uncompressed, a fixed header text without
 *            date so identical models give identical files); atomic replacement [io-atomic].
 * Cost:      O(nw^3 + N^2 nw) for the nominal closing (N = nx + nw); O(file size) I/O.
 * Ownership: nothing is retained. Distinct calls on distinct paths may run concurrently.
 * Verified:  tests/io/test_io_mat.c (round trip through titop_io_read_mat, bitwise; atomicity
 *            under a failing write, a missing and a read-only directory),
 *            tests/io/test_io_scipy.py (scipy.io.loadmat: every variable, shapes and values;
 *            F_u rebuilt in numpy = titop at a sampled Delta, 1e-9),
 *            tests/io/test_io_octave.m (Octave's load and lft + freqresp = titop, 1e-9).
 */
TITOP_API titop_status titop_io_write_mat(const char *path, const titop_lft *a, const titop_export_meta *meta);

/* titop_io_write_mat_ss -- export a state-space system to a MAT v5 file.
 * Purpose:   plain A B C D, InputName, OutputName, StateName and meta [io-mat-ss]: the file
 *            any MATLAB/Octave/scipy user loads directly (ss(A, B, C, D)).
 * Arguments: path [in] as titop_io_write_mat; g [in].
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (empty path, a name not valid UTF-8);
 *            TITOP_E_OVERFLOW; TITOP_E_NOMEM; TITOP_E_IO (as titop_io_write_mat; nothing
 *            left behind on failure).
 * Cost:      O(file size). Ownership: nothing is retained.
 * Verified:  tests/io/test_io_mat.c (read back as an LFT with no Delta, bitwise).
 */
TITOP_API titop_status titop_io_write_mat_ss(const char *path, const titop_ss *g);

/* A variable of titop_io_write_mat_arrays: a rows x cols double matrix (column-major, leading
 * dimension rows) or, when text is not NULL, a character row vector. */
typedef struct titop_io_array {
  const char *name;   /* a valid MATLAB name: a letter, then letters, digits, '_'; at most 63 */
  size_t rows, cols;  /* 0 x 0 allowed */
  const double *data; /* rows * cols values (NULL when empty or text) */
  const char *text;   /* UTF-8 string, or NULL */
} titop_io_array;

/* titop_io_write_mat_arrays -- named matrices and strings in a MAT v5 file [io-mat-arrays].
 * Purpose:   the file of a computation that is not a model (a Craig-Bampton reduction, the
 *            modal data of a flexible body): vars in order, then meta (format, titop version,
 *            content = `content`), written atomically as every titop .mat file.
 * Arguments: path [in]; n, vars [in] (distinct valid names, not "meta"); content [in] a short
 *            word naming what the file holds (e.g. "fem_cb"), or NULL ("arrays").
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (empty path, an invalid or repeated name, a
 *            string not valid UTF-8); TITOP_E_NONFINITE (a NaN or Inf, naming the variable and
 *            the entry); TITOP_E_OVERFLOW; TITOP_E_NOMEM; TITOP_E_IO.
 * Cost:      O(file size). Ownership: nothing is retained.
 * Verified:  tests/cli/test_cli_fem.py (scipy.io.loadmat reads every variable back).
 */
TITOP_API titop_status titop_io_write_mat_arrays(const char *path, size_t n, const titop_io_array *vars,
                                                 const char *content);

/* titop_io_write_samples -- export n evaluated samples of an uncertain model.
 * Purpose:   sample k (k = 0..n-1) is values_k = titop_lft_sample(a, seed, k) and
 *            G_k = titop_lft_eval_values(a, values_k) [io-samples]; the file holds
 *            A (nx x nx x n), B (nx x nu x n), C (ny x nx x n), D (ny x nu x n) with
 *            G_k in page k+1, values (n x k physical values, one column per block),
 *            delta (n x k normalised values (p - c)/h), ParameterName (1 x k cell naming
 *            the columns), seed (uint64 scalar), blk, InputName, OutputName, StateName
 *            and meta.
 * Arguments: path [in] as titop_io_write_mat; a [in]; n [in] number of samples (0 allowed:
 *            empty pages); seed [in] of the Philox streams (titop_lft_sample).
 * Returns:   TITOP_OK; the first warning of an evaluation (TITOP_W_ILLCOND: a sample's
 *            closing was ill-conditioned, the message names the sample); TITOP_E_NULL;
 *            TITOP_E_ARG (empty path, names not UTF-8); TITOP_E_ILLPOSED (sample k's loop
 *            is singular: names k and the values); TITOP_E_OVERFLOW (n times the model size
 *            overflows, or exceeds the MAT v5 variable limit); TITOP_E_NOMEM; TITOP_E_IO as
 *            titop_io_write_mat. Nothing is left behind on failure.
 * Method:    the samples are evaluated before the file is created, through one
 *            titop_lft_evaluator (the kernel of titop_lft_eval_values, bit for bit), so page k
 *            is bit-identical to a caller's titop_lft_sample + titop_lft_eval_values.
 * Cost:      n (nw^3 + N^2 nw); memory n (nx + ny)(nx + nu) doubles.
 * Ownership: nothing is retained.
 * Verified:  tests/io/test_io_mat.c (pages bit-identical to titop_lft_sample +
 *            titop_lft_eval_values, read back with libmatio), tests/io/test_io_scipy.py
 *            (shapes read by scipy).
 */
TITOP_API titop_status titop_io_write_samples(const char *path, const titop_lft *a, size_t n, uint64_t seed);

/* A progress report: `done` of `total` items finished; `user` as given. It must not call titop. */
typedef void (*titop_io_progress)(size_t done, size_t total, void *user);

/* titop_io_write_samples_cb -- titop_io_write_samples with a progress report after each sample
 * (progress may be NULL). The library itself never prints: a caller shows the progress (the
 * titop command does on stderr). Returns and file as titop_io_write_samples. */
TITOP_API titop_status titop_io_write_samples_cb(const char *path, const titop_lft *a, size_t n, uint64_t seed,
                                                 titop_io_progress progress, void *user);

/* titop_io_write_csv -- export the matrices of a model as CSV files.
 * Purpose:   in directory dir, one file per matrix [io-csv-1]: A.csv B.csv C.csv D.csv
 *            (nominal model), Ap.csv Bp.csv Cp.csv Dp.csv (the LFT, Delta channels first),
 *            and blk.csv (the block table). Each matrix file has a header row: the matrix
 *            name, then the names of the column channels; each further row: the name of
 *            the row channel, then the values (%.17g: parsing gives back the same doubles).
 *            Fields are quoted as RFC 4180 when they contain a comma, a quote, a line
 *            break or leading/trailing blanks; lines end with "\n"; UTF-8.
 * Arguments: dir [in] an existing directory; a [in].
 * Returns:   TITOP_OK; a warning of the nominal closing; TITOP_E_NULL; TITOP_E_ARG (empty
 *            dir); TITOP_E_ILLPOSED; TITOP_E_NOMEM; TITOP_E_IO (dir missing or not
 *            writable, a write failed: names the file). Each file is replaced atomically,
 *            and the renames happen only after all nine files were written and synced: a
 *            failure while writing leaves the directory as it was.
 * Cost:      O(file size) I/O plus the nominal closing.
 * Ownership: nothing is retained.
 * Verified:  tests/io/test_io_csv.c (parsed back in C: same doubles, names, quoting),
 *            tests/io/test_io_scipy.py (numpy.loadtxt gives the same matrices).
 */
TITOP_API titop_status titop_io_write_csv(const char *dir, const titop_lft *a);

/* ---- import ------------------------------------------------------------- */

/* titop_io_read_mat -- load an uncertain model from a MAT v5 (or v7, compressed) file.
 * Purpose:   rebuild the LFT of a titop export [io-read-1] from Ap Bp Cp Dp, nw and blk
 *            (names from InputName, OutputName, StateName when present); or, for a file
 *            without Ap, the state-space system A B C D as an LFT with no Delta [io-read-2].
 * Arguments: path [in]; out [out] new model, NULL on failure.
 * Returns:   TITOP_OK; TITOP_E_NULL (path, out); TITOP_E_ARG (empty path; a normal law with
 *            sigma <= 0: names blk(i));
 *            TITOP_E_IO (cannot open or read the file; not a MAT file; a MAT v4 or v7.3
 *            (HDF5) file; truncated or structurally corrupt: the message gives the byte
 *            offset); TITOP_E_SPEC (a missing variable, a wrong class or shape,
 *            inconsistent sizes, a bad string or block field: the message names the path and
 *            the variable, e.g. "model.mat: Bp: 4 x 7, expected 4 x 6 (nx x (nw + nu))");
 *            TITOP_E_NONFINITE (names the variable and entry); TITOP_E_RANGE,
 *            TITOP_E_OUTOFRANGE (a block's range or nominal: names blk(i));
 *            TITOP_E_DUPLICATE (two blocks with one name); TITOP_E_OVERFLOW; TITOP_E_NOMEM.
 * Method:    a structural scan of the MAT v5 element tags (no libmatio parsing of a file that
 *            fails it), then libmatio reads the variables by name and each is validated
 *            (docs/io.md section 5): the MAT v5 elements tile the file exactly (no
 *            truncation); each variable has the expected class (real full double, char row,
 *            cell vector, struct) and shape; Ap Bp Cp Dp are consistent with one nx and with
 *            nw + nu, nw + ny; nw = sum(blk.reps); every value is finite; blk records are
 *            valid parameters (titop_param_check) with center and halfwidth matching lo and
 *            hi, offsets consecutive, kind and dist known; BlockStructure = [-reps 0];
 *            DeltaName follows [io-delta-names]; names are non-empty valid strings, one per
 *            channel; when present, A B C D equal the nominal closing of the read model (1e-8
 *            of the largest entry); meta.format is at most TITOP_IO_MAT_FORMAT. A file whose
 *            header says titop wrote it must hold every variable of the contract (a cut
 *            between two variables is detected).
 * Cost:      O(file size) for the scan and the data, plus one pass over the variable tags
 *            per variable looked up (libmatio keeps no index); O((nx + nw)^2 nw) for the
 *            nominal check.
 * Ownership: caller frees *out with titop_lft_free.
 * Verified:  tests/io/test_io_mat.c (round trips, bitwise; truncated, foreign, inconsistent
 *            and incomplete files: status, path and variable in the message; a compressed
 *            file written by libmatio), tests/io/test_io_scipy.py (files written by
 *            scipy.io.savemat, compressed or not), tests/io/test_io_octave.m (files saved
 *            by Octave with -v7 and -v6: the same model, bitwise).
 */
TITOP_API titop_status titop_io_read_mat(const char *path, titop_lft **out);

/* titop_io_read_mat_array -- one named variable of a MAT v5 file (a simulation run, a
 * Craig-Bampton result, any file titop_io_write_mat_arrays or MATLAB wrote).
 * Purpose:   a real full 2-D double matrix into *m (column-major copy, finite entries), or a
 *            character array into *text (UTF-8).
 * Arguments: path, name [in]; m [out] or NULL; text [out] or NULL (at least one).
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_IO (not a readable MAT file: as titop_io_read_mat);
 *            TITOP_E_UNKNOWN_NAME (no such variable); TITOP_E_SPEC (another class or shape than
 *            asked, complex, N-D); TITOP_E_NONFINITE (naming the entry); TITOP_E_NOMEM.
 * Cost:      O(variable size). Ownership: caller frees *m (titop_mat_free) and *text (free).
 * Verified:  tests/cli/test_cli_metrics.py (the run files of titop sim and scipy's files). */
TITOP_API titop_status titop_io_read_mat_array(const char *path, const char *name, titop_mat **m, char **text);

#ifdef __cplusplus
}
#endif
#endif /* TITOP_IO_H */
