/* testutil.h -- helpers shared by the test programs (not part of libtitop).
 *
 * The frequency response here is deliberately the textbook dense complex
 * solve G(jw) = C (jw I - A)^-1 B + D (LAPACK zgesv per frequency): an
 * algorithm independent of everything the library does with A. */
#ifndef TITOP_TESTUTIL_H
#define TITOP_TESTUTIL_H

#include <complex.h>
#include <stddef.h>
#include <stdint.h>

#include "titop/titop.h"

/* Path of a file under ../shared/data (TITOP_SHARED_DATA). Static buffer. */
const char *tu_data_path(const char *rel);

/* Uniform random m x n matrix in [-1, 1] from stream (seed, stream). Caller frees. */
double *tu_rand(uint64_t seed, uint64_t stream, size_t m, size_t n);

/* G(jw) (ny x nu, column-major complex) of a state-space system; 0 on success. */
int tu_freqresp(const titop_ss *g, double w, double complex *out);

/* max over the given frequencies of ||G1(jw) - G2(jw)||_F / max(||G1(jw)||_F, floor). */
double tu_freq_relerr(const titop_ss *g1, const titop_ss *g2, size_t nw, const double *w, double floor);

/* Static gain D of a system with no state (asserts nx == 0). */
const double *tu_static_gain(const titop_ss *g, size_t *ld);

/* Relative error |a - b| / max(|b|, floor). */
double tu_rel(double a, double b, double floor);

/* SLICOT example files (FORMAT.txt): read every whitespace token after the
 * title line of a .dat file. Returns the count; tokens are static storage
 * valid until the next call. */
size_t tu_slicot_tokens(const char *path, char ***tokens);
/* Read a matrix printed in a .res file after the first line containing
 * `heading`: rows x cols numbers, row after row, into out (column-major). 0 on success. */
int tu_slicot_res_matrix(const char *path, const char *heading, size_t rows, size_t cols, double *out);

/* Fill a column-major rows x cols matrix from tokens[*pos..], reading row-wise
 * (rowwise = 1) or column-wise (0) as SLICOT's drivers do. */
void tu_tokens_matrix(char **tok, size_t *pos, size_t rows, size_t cols, int rowwise, double *out);

/* ---- uncertain models ---------------------------------------------------- */

/* A random dynamic LFT: nx states, nu inputs, ny outputs, parameters
 * names[i] (range [-1 - i/10, 2 + i/10], nominal 0.5) with reps[i]
 * occurrences. Dzw is scaled so that the model is well posed on the whole
 * box (||Dzw|| <= 0.3 / max range). */
titop_lft *tu_rand_lft(uint64_t seed, size_t nx, size_t nu, size_t ny, size_t nblk, const char *const *names,
                       const size_t *reps);

/* A scalar parameter LFT p in [lo, hi] (NULL on failure). */
titop_lft *tu_lft_param(const char *name, double nom, double lo, double hi);

/* *acc <- *acc f (or f when *acc is NULL); frees the operands. 0 on success. */
int tu_chain_mul(titop_lft **acc, titop_lft *f);

/* The parameter record used by tu_rand_lft for name index i. */
titop_param tu_param(const char *name, size_t i);

/* G(jw) of the model closed at block-order values (NULL: nominal). 0 on success. */
int tu_lft_freq(const titop_lft *a, const double *values, double w, double complex *out);

/* Complex column-major products and inverse: C = A B (m x k times k x n); A <- A^-1 (n x n). */
void tu_zmul(size_t m, size_t k, size_t n, const double complex *a, const double complex *b, double complex *c);
int tu_zinv(size_t n, double complex *a);
/* ||A - B||_F / max(||B||_F, floor) over n complex entries. */
double tu_zrelerr(size_t n, const double complex *a, const double complex *b, double floor);

/* ---- TITOP checks --------------------------------------------------------- */

/* DC gain D - C A^-1 B (ny x nu, column-major) of a system with invertible A. 0 on success. */
int tu_dc_gain(const titop_ss *g, double *out);

/* The system (Q^T A Q, Q^T B, C Q, D) for an orthogonal n x n Q (column-major; d may be NULL):
 * a state-space model in a random basis, the same transfer function. NULL on failure. */
titop_ss *tu_ss_rotated(size_t n, size_t m, size_t p, const double *q, const double *a, const double *b,
                        const double *c, const double *d);
/* The 6 x 6 rigid mass matrix at P of a body of mass m, centre of mass c and inertia J about c,
 * written out with the parallel-axis theorem (titop.md 2.1, not through titop). */
void tu_parallel_axis(double m, const double c[3], const double j[9], const double p[3], double d[36]);
/* Index of the channel named `name` (aborts the test with a message when absent). */
size_t tu_chan(const titop_lft *a, titop_chan kind, const char *name);

#endif /* TITOP_TESTUTIL_H */
