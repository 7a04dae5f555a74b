/* titop/param.h -- physical parameters: uncertain or varying real scalars.
 *
 * Module index
 *   titop_param_init_range(&p, name, nom, lo, hi)   p in [lo, hi], nominal nom
 *   titop_param_init_percent(&p, name, nom, pct)    p in nom (1 -/+ pct/100)
 *   titop_param_check(&p)                           validate a filled record
 *   titop_param_center(&p), titop_param_halfwidth(&p)   c = (lo+hi)/2, h = (hi-lo)/2
 *   titop_param_sample(&p, seed, k, &x)             draw k of its distribution (Philox stream)
 *
 * Normalisation (DESIGN section 5, lft.md section B.1): p = c + h d with
 * d in [-1, 1]; the uncertain LFT closes on d, never on p. The nominal value
 * need not be the centre: the nominal model is the LFT at d_nom = (nom - c)/h.
 */
#ifndef TITOP_PARAM_H
#define TITOP_PARAM_H

#include <stdint.h>

#include "titop/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum titop_param_kind {
  TITOP_PARAM_UNCERTAIN = 0, /* constant, unknown within its range (robustness analysis) */
  TITOP_PARAM_VARYING = 1    /* known at run time, scheduled (wheel speed, SADM angle) */
} titop_param_kind;

typedef enum titop_param_dist {
  TITOP_DIST_UNIFORM = 0, /* uniform on [lo, hi] */
  TITOP_DIST_NORMAL = 1   /* normal N(nominal, sigma^2) truncated to [lo, hi] */
} titop_param_dist;

/* A parameter record. Fill it with titop_param_init_* then adjust unit, kind,
 * dist, sigma. Strings are borrowed: every function that keeps a parameter
 * copies them. */
typedef struct titop_param {
  const char *name;      /* non-empty, unique within a model */
  const char *unit;      /* SI unit text, may be NULL */
  double nominal;        /* lo <= nominal <= hi */
  double lo, hi;         /* lo < hi */
  titop_param_kind kind; /* default TITOP_PARAM_UNCERTAIN */
  titop_param_dist dist; /* default TITOP_DIST_UNIFORM */
  double sigma;          /* standard deviation for TITOP_DIST_NORMAL (> 0), else ignored */
} titop_param;

/* titop_param_init_range -- fill a parameter from a nominal and a range.
 * Arguments: p [out]; name [in] borrowed, non-empty; nominal, lo, hi [in] finite.
 *            unit = NULL, kind uncertain, distribution uniform, sigma = (hi-lo)/6.
 * Returns:   TITOP_OK; TITOP_E_NULL (p, name); TITOP_E_ARG (empty name);
 *            TITOP_E_NONFINITE; TITOP_E_RANGE (lo >= hi); TITOP_E_OUTOFRANGE
 *            (nominal outside [lo, hi]). p is written only on success.
 * Verified:  tests/lft/test_lft_errors.c.
 */
TITOP_API titop_status titop_param_init_range(titop_param *p, const char *name, double nominal, double lo,
                                              double hi);

/* titop_param_init_percent -- fill a parameter from a nominal and a percentage.
 * Purpose:   range [nom - |nom| pct/100, nom + |nom| pct/100] (MATLAB ureal 'Percentage').
 * Arguments: as titop_param_init_range; pct [in] > 0.
 * Returns:   as titop_param_init_range; TITOP_E_RANGE also for pct <= 0 or nominal 0.
 * Verified:  tests/lft/test_lft_errors.c, tests/lft/test_lft_eval.c.
 */
TITOP_API titop_status titop_param_init_percent(titop_param *p, const char *name, double nominal, double pct);

/* titop_param_check -- validate a parameter record.
 * Returns:   TITOP_OK or the codes of titop_param_init_range; TITOP_E_ARG for an
 *            unknown kind or distribution or a non-positive sigma of a normal law.
 *            The message names the parameter.
 * Verified:  tests/lft/test_lft_errors.c.
 */
TITOP_API titop_status titop_param_check(const titop_param *p);

/* titop_param_sample -- draw k of a parameter from its distribution.
 * Purpose:   x ~ U[lo, hi] (uniform) or N(nominal, sigma^2) truncated to [lo, hi] (normal),
 *            from the Philox stream (seed, k, fnv1a64(name)): x depends only on (seed, k) and
 *            the parameter's own definition (titop/rng.h), never on other parameters or on the
 *            order of the draws. titop_lft_sample applies it to every block of an LFT.
 * Arguments: p [in] a valid record (titop_param_check); seed, k [in]; x [out].
 * Returns:   TITOP_OK; TITOP_E_NULL; the codes of titop_param_check; TITOP_E_NOCONV (the
 *            truncated normal's rejection exhausted: probability < 1e-170).
 * Method:    inverse-CDF uniform; truncated normal by rejection (normal proposals when the
 *            range is at least sigma wide, else uniform proposals weighted by the density).
 * Cost:      O(1) expected. Thread safe.
 * Verified:  tests/lft/test_lft_sample.c (moments, bit-identical repeats, = titop_lft_sample),
 *            tests/campaign/test_campaign_plan.c (campaign sample k = titop_lft_sample(k)).
 */
TITOP_API titop_status titop_param_sample(const titop_param *p, uint64_t seed, uint64_t k, double *x);

/* Centre c = (lo + hi)/2 and half-width h = (hi - lo)/2 (queries, no status). */
TITOP_API double titop_param_center(const titop_param *p);
TITOP_API double titop_param_halfwidth(const titop_param *p);

#ifdef __cplusplus
}
#endif
#endif /* TITOP_PARAM_H */
