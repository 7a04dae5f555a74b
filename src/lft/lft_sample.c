/* lft_sample.c -- deterministic sampling of the parameter box: Monte Carlo
 * draws from each parameter's distribution, and regular grids.
 *
 * Parameter i of sample k reads the Philox stream (seed, k, fnv1a64(name_i)):
 * the value depends only on the seed, the sample index and the parameter's own
 * definition, so adding a parameter to a model, reordering the samples or
 * computing them on another process never changes any other value. */
#include <math.h>
#include <string.h>

#include "err.h"
#include "lft_internal.h"

titop_status titop_lft_sample(const titop_lft *a, uint64_t seed, uint64_t k, double *values) {
  TITOP_ENTER();
  if (!a) TITOP_FAIL(TITOP_E_NULL, "a is NULL");
  if (a->nblk && !values) TITOP_FAIL(TITOP_E_NULL, "values is NULL");
  for (size_t b = 0; b < a->nblk; b++) {
    const titop__pdef *d = &a->par[b];
    titop_param p = {d->name, d->unit, d->nominal, d->lo, d->hi, d->kind, d->dist, d->sigma};
    titop_status st = titop_param_sample(&p, seed, k, &values[b]);
    if (st < 0) return st;
  }
  return TITOP_OK;
}

titop_status titop_lft_grid_point(const titop_lft *a, size_t npts, uint64_t k, double *values) {
  TITOP_ENTER();
  if (!a) TITOP_FAIL(TITOP_E_NULL, "a is NULL");
  if (a->nblk && !values) TITOP_FAIL(TITOP_E_NULL, "values is NULL");
  if (npts == 0) TITOP_FAIL(TITOP_E_ARG, "npts = 0: a grid needs at least one point per parameter");
  uint64_t total = 1;
  for (size_t b = 0; b < a->nblk; b++) {
    if (total > UINT64_MAX / npts) TITOP_FAIL(TITOP_E_OVERFLOW, "%zu^%zu grid points overflow uint64", npts, a->nblk);
    total *= npts;
  }
  if (k >= total) TITOP_FAIL(TITOP_E_ARG, "k = %llu >= %llu grid points", (unsigned long long)k, (unsigned long long)total);
  for (size_t b = 0; b < a->nblk; b++) {
    const titop__pdef *p = &a->par[b];
    uint64_t j = k % npts;
    k /= npts;
    values[b] = npts == 1 ? p->nominal : p->lo + (double)j * (p->hi - p->lo) / (double)(npts - 1);
    if (npts > 1 && j == npts - 1) values[b] = p->hi; /* exact end point */
  }
  return TITOP_OK;
}
