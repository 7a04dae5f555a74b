/* param_sample.c -- one Monte Carlo draw of a parameter from its distribution.
 *
 * Draw k of parameter p reads the Philox stream (seed, k, fnv1a64(p.name)): the value depends
 * only on the seed, the draw index and the parameter's own definition. titop_lft_sample (the
 * LFT's blocks) and the campaigns (the spec's parameters, titop/campaign.h) share this rule, so
 * sample k of a campaign is the spacecraft titop_lft_sample(L, seed, k) evaluates. */
#include <math.h>

#include "titop/rng.h"
#include "err.h"
#include "lft_internal.h"

/* Algorithmic constants */
#define FNV64_OFFSET UINT64_C(0xcbf29ce484222325)
#define FNV64_PRIME UINT64_C(0x100000001b3)
#define MAX_REJECT 1000 /* acceptance >= 1/3 per draw: 1000 failures has probability < 1e-170 */

static uint64_t fnv1a64(const char *s) {
  uint64_t h = FNV64_OFFSET;
  for (; *s; s++) {
    h ^= (unsigned char)*s;
    h *= FNV64_PRIME;
  }
  return h;
}

/* One draw of a truncated normal N(mu, sigma^2) on [lo, hi], mu in [lo, hi].
 * Wide range (hi - lo >= sigma): normal proposals, acceptance >= P(0 < Z < 1) = 0.34.
 * Narrow range: uniform proposals accepted with exp(-(x-mu)^2 / 2 sigma^2) >= e^-1/2. */
static int draw_truncnormal(titop_rng *r, double mu, double sigma, double lo, double hi, double *x) {
  for (int it = 0; it < MAX_REJECT; it++) {
    if (hi - lo >= sigma) {
      double z = mu + sigma * titop_rng_normal(r);
      if (z >= lo && z <= hi) {
        *x = z;
        return 1;
      }
    } else {
      double z = lo + (hi - lo) * titop_rng_uniform(r), e = (z - mu) / sigma;
      if (titop_rng_uniform(r) < exp(-0.5 * e * e)) {
        *x = z;
        return 1;
      }
    }
  }
  return 0;
}

titop_status titop_param_sample(const titop_param *p, uint64_t seed, uint64_t k, double *x) {
  TITOP_ENTER();
  if (!x) TITOP_FAIL(TITOP_E_NULL, "x is NULL");
  titop_status st = titop_param_check(p);
  if (st < 0) return st;
  titop_rng r;
  titop_rng_init(&r, seed, k, fnv1a64(p->name));
  if (p->dist == TITOP_DIST_NORMAL) {
    if (!draw_truncnormal(&r, p->nominal, p->sigma, p->lo, p->hi, x))
      TITOP_FAIL(TITOP_E_NOCONV, "parameter '%s': truncated normal rejection exhausted", p->name);
  } else {
    *x = p->lo + (p->hi - p->lo) * titop_rng_uniform(&r);
  }
  return TITOP_OK;
}
