/* titop/campaign.h -- Monte Carlo campaigns: many missions (or linear analyses) over the
 * uncertain parameters and the noise seeds (docs/campaign.md).
 *
 * A campaign is a plan plus a pure function of the run index: run k draws its spacecraft and
 * its noise seed from (seed, k) only, so any process computes any run, in any order, and gets
 * the same bits. The library does the planning and one run at a time; the scheduling (threads,
 * processes, MPI ranks, Slurm array slices), the results table and the summary are the
 * caller's (the titop command: src/cli/cmd_campaign.c).
 *
 * Module index
 *   titop_campaign_new(spec, sc, kind, seed, &C), titop_campaign_free(C)
 *   titop_campaign_set_controller(C, path, args)   a user controller library for every run
 *   titop_campaign_set_method(C, method, step)     the integrator of every mission
 *   titop_campaign_nparams(C), titop_campaign_get_param(C, i, &p)   the sampled parameters
 *   titop_campaign_draw(C, k, values, &seed)       run k's parameter values and noise seed
 *   titop_campaign_ncols(C), titop_campaign_column(C, i), titop_campaign_column_sense(C, i)
 *                                                  the metrics each run yields, which way is worse
 *   titop_campaign_run(C, k, metrics, &run_status, msg, cap)   run k
 *   titop_campaign_order_stat(n, p, c, &r)          the quantile bound n runs support
 */
#ifndef TITOP_CAMPAIGN_H
#define TITOP_CAMPAIGN_H

#include <stddef.h>
#include <stdint.h>

#include "titop/mission.h"
#include "titop/param.h"
#include "titop/scenario.h"
#include "titop/sim.h"
#include "titop/spec.h"
#include "titop/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct titop_campaign titop_campaign;

typedef enum titop_campaign_kind {
  TITOP_CAMPAIGN_MISSION = 0, /* each run flies the scenario's mission on the nonlinear simulator */
  TITOP_CAMPAIGN_LINEAR = 1   /* each run analyses the baseline laws on the LFT (no simulation) */
} titop_campaign_kind;

/* titop_campaign_new -- the plan of a campaign of the scenario on the spacecraft of spec.
 * Purpose:   the sampled parameters are the spec's uncertain ones (varying parameters -- wheel
 *            speeds, array angles -- are the simulator's states, left to it); run k draws
 *            parameter i as titop_param_sample(p_i, seed, k), so the spacecraft of run k is the
 *            one titop_lft_sample(L, seed, k) gives for the spec's LFT, and its noise seed as
 *            the first 53 bits of the Philox stream (seed, k, "noise") (exact in a double).
 *            A linear campaign checks at once that the nominal spacecraft's laws can be
 *            analysed (it analyses them: the columns depend on which phases are analysed).
 * Arguments: spec, sc [in] borrowed: both must outlive the campaign; kind [in]; seed [in];
 *            out [out].
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (kind); for a linear campaign the errors of
 *            titop_mission_new and titop_mission_margins at the nominal; TITOP_E_NOMEM.
 * Cost:      O(parameters + requirements); a linear campaign one nominal analysis more.
 * Ownership: caller frees *out with titop_campaign_free (NULL-safe).
 * Verified:  tests/campaign/test_campaign_plan.c. */
TITOP_API titop_status titop_campaign_new(const titop_spec *spec, const titop_scenario *sc, titop_campaign_kind kind,
                                          uint64_t seed, titop_campaign **out);
TITOP_API void titop_campaign_free(titop_campaign *c);

/* titop_campaign_set_controller -- every run's controller is the library at path (titop/controller.h)
 *            with args (may be NULL), as titop_mission_set_controller; NULL path: the baseline laws.
 *            Checked when a run starts (a library that does not load fails that run).
 * Returns:   TITOP_OK; TITOP_E_NULL (c); TITOP_E_MISUSE (a linear campaign: it analyses the
 *            baseline laws); TITOP_E_NOMEM. */
TITOP_API titop_status titop_campaign_set_controller(titop_campaign *c, const char *path, const char *args);

/* titop_campaign_set_method -- every mission's integrator and step (titop_mission_set_method);
 *            step 0: the method's default. Returns TITOP_OK; TITOP_E_NULL; TITOP_E_ARG
 *            (method unknown, step negative or not finite). */
TITOP_API titop_status titop_campaign_set_method(titop_campaign *c, titop_sim_method method, double step);

/* titop_campaign_nparams, titop_campaign_get_param -- the sampled parameters, in the spec's order.
 * get_param: p [out] borrows the campaign's strings. Returns TITOP_OK; TITOP_E_NULL; TITOP_E_ARG
 * (i out of range). */
TITOP_API size_t titop_campaign_nparams(const titop_campaign *c);
TITOP_API titop_status titop_campaign_get_param(const titop_campaign *c, size_t i, titop_param *p);

/* titop_campaign_draw -- run k's parameter values (nparams, the order of get_param) and noise seed.
 * Returns TITOP_OK; TITOP_E_NULL (c; values when there are parameters; seed). Pure in (seed, k). */
TITOP_API titop_status titop_campaign_draw(const titop_campaign *c, uint64_t k, double *values, uint64_t *seed);

/* titop_campaign_ncols, titop_campaign_column -- the metrics of a run, in order (names static to
 * the campaign). A mission campaign: per requirement `<name>` (the value, rad; NaN when not
 * evaluated) and `<name>.pass` (1/0), then `<phase>.start` per phase (s; NaN when not reached),
 * `science_time` (s) and `all_pass` (1/0). A linear campaign: per analysed phase `<phase>.stable`
 * (1/0), the disk-based `<phase>.gm_db`, `<phase>.pm_deg`, `<phase>.disk_alpha` (the smallest over
 * the three axes, loop-at-a-time), `<phase>.multi_alpha`, the classical `<phase>.classical_pm_deg`
 * and `<phase>.delay_margin_s` (smallest over the axes, titop_mission_margins); then per
 * requirement of the frequency-domain budget `<name>.fd` (rad, titop_mission_budget: the sensor
 * noise floor; NaN when not evaluated); then `all_pass` (every phase stable with at least 6 dB
 * and 30 deg disk-based). column returns NULL for i out of range. column_sense: +1 when a larger value
 * is worse (a requirement's value), -1 when a smaller one is (margins, pass flags, the science
 * time), 0 when neither (the phase start times); 0 for i out of range. */
TITOP_API size_t titop_campaign_ncols(const titop_campaign *c);
TITOP_API const char *titop_campaign_column(const titop_campaign *c, size_t i);
TITOP_API int titop_campaign_column_sense(const titop_campaign *c, size_t i);

/* titop_campaign_run -- run k of the campaign.
 * Purpose:   the mission (or the analysis) of run k's spacecraft with run k's noise seed; the
 *            run's own failure (a sample the model refuses, a controller returning NaN, an
 *            integrator that diverges) is the run's result, not the call's.
 * Arguments: c [in]; k [in]; metrics [out] ncols values (NaN where the run did not get them);
 *            run_status [out] the run's status (TITOP_OK, a warning, or the error that stopped
 *            it); msg [out] the run's message (titop_errmsg of the failure or warning, "" when
 *            TITOP_OK), cap [in] its capacity (msg may be NULL when cap = 0).
 * Returns:   TITOP_OK when the run was carried out, whatever its outcome; TITOP_E_NULL;
 *            TITOP_E_NOMEM.
 * Method:    titop_mission_new with the drawn values, the campaign's controller, method and
 *            the drawn seed, titop_mission_run, the compliance table; or titop_mission_margins
 *            and titop_mission_budget at the drawn values. Deterministic: the same k gives the
 *            same bits in any process.
 * Cost:      one mission (or one analysis). One campaign object per thread.
 * Verified:  tests/campaign/test_campaign_plan.c; tests/cli/test_cli_campaign.py (rerun
 *            bit-identical, = `titop mission` with the drawn --set values and --seed). */
TITOP_API titop_status titop_campaign_run(titop_campaign *c, uint64_t k, double *metrics, titop_status *run_status,
                                          char *msg, size_t cap);

/* titop_campaign_order_stat -- the order statistic n runs support for a quantile bound.
 * Purpose:   the largest r >= 1 such that the r-th largest of n independent runs bounds the
 *            p-quantile from above with confidence c: P(Bin(n, 1 - p) >= r) >= c (the number of
 *            runs at or above the quantile is binomial). r = 1 (the worst run) needs
 *            n >= titop_metrics_wilks_runs(p, c): 59 / 299 / 1109 runs for p = 0.95 / 0.99 /
 *            0.9973 at c = 0.95 (simulation.md H.3). 0 when n runs support no bound.
 * Arguments: n [in]; p, c [in] in (0, 1); r [out].
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_OUTOFRANGE (p or c).
 * Method:    the binomial upper tail summed from the top term down, in log space.
 * Cost:      O(n). Thread safe.
 * Verified:  tests/campaign/test_campaign_plan.c (59 / 299 / 1109; scipy.stats.binom in
 *            tests/cli/test_cli_campaign.py). */
TITOP_API titop_status titop_campaign_order_stat(size_t n, double p, double c, size_t *r);

#ifdef __cplusplus
}
#endif
#endif /* TITOP_CAMPAIGN_H */
