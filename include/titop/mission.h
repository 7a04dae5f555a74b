/* titop/mission.h -- the mission's mode manager: which phase of a scenario is active, from the
 * pointing errors observed so far (docs/mission.md section 4).
 *
 * A phase hands over to the next when it has lasted min_duration and every requirement of its
 * switch list has held for `hold` seconds, or when it reaches max_duration (the time-out). While
 * a phase runs, a requirement "holds" at a sample when its index over the trailing window, per
 * selected axis, is within the bound: APE |e(t)|; MPE |mean of the last dt|; RPE the end or pooled
 * deviation of the last dt from its mean (RPE[centre] is judged as RPE[end]: the centre of the
 * last window is in the past); PDE |mean of the last dt - mean of the dt window dts earlier|.
 * This is a deterministic on-line test for the hand-over; the requirement's probability level
 * applies to the mission's final evaluation (titop/metrics.h), not to the switch.
 *
 * Module index
 *   titop_mode_manager_new(S, ts, &M), titop_mode_manager_free(M)
 *   titop_mode_manager_step(M, t, att, los, &phase, &switched)
 *   titop_mode_manager_phase_start(M, i, &t0)
 */
#ifndef TITOP_MISSION_H
#define TITOP_MISSION_H

#include <stddef.h>

#include "titop/scenario.h"
#include "titop/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct titop_mode_manager titop_mode_manager;

/* titop_mode_manager_new -- a mode manager for scenario sc, fed every ts seconds.
 * Arguments: sc [in] (borrowed: it must outlive the manager); ts [in] > 0, the sample period of
 *            the errors given to titop_mode_manager_step; out [out].
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_RANGE (ts not > 0 or not finite; a window of a
 *            switch requirement shorter than ts); TITOP_E_NOMEM.
 * Cost:      O(sum of the switch requirements' windows / ts) memory.
 * Ownership: caller frees *out with titop_mode_manager_free.
 * Verified:  tests/io/test_io_mission.c (closed-form hand-over times of synthetic errors). */
TITOP_API titop_status titop_mode_manager_new(const titop_scenario *sc, double ts, titop_mode_manager **out);

/* titop_mode_manager_free -- release; NULL is a no-op. */
TITOP_API void titop_mode_manager_free(titop_mode_manager *mm);

/* titop_mode_manager_step -- feed the errors at time t, get the active phase.
 * Purpose:   the first call starts phase 0 at t; each call judges the active phase's switch
 *            requirements at t and hands over (the next phase starts at t) when the rule above
 *            is met; the last phase runs to the end of the timeline.
 * Arguments: t [in] the sample time, s (the previous one + ts, within 1e-9 ts); att [in] 3
 *            attitude errors of the LOS frame, rad; los [in] 2 LOS errors, rad (either may be
 *            NULL when no requirement of the active phase uses it); phase [out] the phase index
 *            after this sample; switched [out] or NULL: 1 when the phase changed at this sample.
 * Returns:   TITOP_OK; TITOP_E_NULL (mm, phase, a signal the active phase needs); TITOP_E_ARG (t
 *            not the next sample); TITOP_E_NONFINITE (an error value, naming it).
 * Cost:      O(number of switch requirements), no allocation. */
TITOP_API titop_status titop_mode_manager_step(titop_mode_manager *mm, double t, const double *att, const double *los,
                                               size_t *phase, int *switched);

/* titop_mode_manager_phase_start -- the start time of phase i (NAN when not reached yet).
 * Returns: TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (i out of range). */
TITOP_API titop_status titop_mode_manager_phase_start(const titop_mode_manager *mm, size_t i, double *t0);

#ifdef __cplusplus
}
#endif
#endif /* TITOP_MISSION_H */
