/* titop/scenario.h -- the mission scenario of the benchmark: timeline, phases and pointing
 * requirements (docs/mission.md; data/scenario.json is the SPCM's).
 *
 * A scenario is a JSON file checked as a spec is (origin:line: JSON path in every message):
 * the timeline `duration`, the `slew`, the `phases` in order (each with its controller, sensors
 * and actuators, and its hand-over rule: the earliest time `min_duration`, the time-out
 * `max_duration` and the `switch` requirements that must hold for `hold` seconds), and the
 * `requirements`, each an ESA pointing index (titop/metrics.h) on a signal and its axes, with a
 * bound, a probability level, a statistical interpretation and an evaluation window inside its
 * phase.
 *
 * Module index
 *   titop_scenario_read_file(path, &S), titop_scenario_read_string(text, len, origin, &S)
 *   titop_scenario_free(S)
 *   titop_scenario_name, titop_scenario_spec_path, titop_scenario_duration, titop_scenario_slew
 *   titop_scenario_nphases, titop_scenario_get_phase(S, i, &ph)
 *   titop_scenario_nreqs, titop_scenario_get_req(S, i, &r), titop_scenario_find_req
 */
#ifndef TITOP_SCENARIO_H
#define TITOP_SCENARIO_H

#include <stddef.h>

#include "titop/metrics.h"
#include "titop/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct titop_scenario titop_scenario;

/* The error signal a requirement applies to. */
typedef enum titop_scenario_signal {
  TITOP_SIGNAL_ATTITUDE = 0, /* attitude error of the LOS frame: axes x, y, z (rad) */
  TITOP_SIGNAL_LOS = 1       /* line-of-sight error thx, thy (rad): axes x, y, or the 2-axis angle */
} titop_scenario_signal;

/* Axis selection: a bit per axis; TITOP_AXIS_LOS is the 2-axis angle sqrt(x^2 + y^2). */
enum { TITOP_AXIS_X = 1, TITOP_AXIS_Y = 2, TITOP_AXIS_Z = 4, TITOP_AXIS_LOS = 8 };

/* A phase (borrowed strings, valid until the scenario is freed). */
typedef struct titop_scenario_phase {
  const char *name, *controller;
  size_t nsensors, nactuators;
  const char *const *sensors;   /* sensor names */
  const char *const *actuators; /* actuator channel patterns */
  double min_duration;          /* earliest hand-over after the phase start, s */
  double max_duration;          /* latest hand-over, s (the last phase: to the end of the timeline) */
  size_t nswitch;
  const size_t *switch_reqs;    /* requirement indices that must hold to hand over */
  double hold;                  /* for this long, s */
} titop_scenario_phase;

/* A pointing requirement. */
typedef struct titop_scenario_req {
  const char *name;
  size_t phase;                     /* phase index */
  titop_metrics_spec metric;        /* index, RPE convention, dt, dts (ts: set by the evaluator) */
  titop_scenario_signal signal;
  unsigned axes;                    /* TITOP_AXIS_* bits */
  double bound;                     /* rad, > 0 */
  double probability;               /* P_C in (0, 1) */
  titop_metrics_interp interp;
  double start, length;             /* evaluation window in the phase, s; length 0: to the phase end */
} titop_scenario_req;

/* titop_scenario_read_file, titop_scenario_read_string -- read and check a scenario.
 * Purpose:   parse the JSON, check it against the scenario schema, evaluate the numbers
 *            (constant expressions: "15*deg"), resolve the phase and requirement names, and check
 *            the timeline: durations > 0 and min <= max, phase minima fitting in the timeline,
 *            every requirement's window inside its phase (start + length <= max_duration, and
 *            longer than its averaging windows: dt, dts + dt for PDE/PRE), dt > 0 where the index
 *            needs it, bound > 0, probability in (0, 1), axes valid for the signal.
 * Arguments: path [in] (or text, len [in], origin [in] the name in messages, may be NULL); out [out].
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_IO; TITOP_E_SPEC (syntax, schema, a rule above; the
 *            message names the file, line and JSON path); TITOP_E_UNKNOWN_NAME (a phase or
 *            requirement named but not defined); TITOP_E_DUPLICATE (a name twice); TITOP_E_RANGE
 *            (a negative duration, a bound, a probability); TITOP_E_NOMEM.
 * Cost:      O(file size). Ownership: caller frees *out with titop_scenario_free.
 * Verified:  tests/io/test_io_scenario.c (data/scenario.json read back field by field; every
 *            bad case of its table named with its path).
 */
TITOP_API titop_status titop_scenario_read_file(const char *path, titop_scenario **out);
TITOP_API titop_status titop_scenario_read_string(const char *text, size_t len, const char *origin,
                                                  titop_scenario **out);

/* titop_scenario_free -- release; NULL is a no-op. */
TITOP_API void titop_scenario_free(titop_scenario *sc);

/* The scenario's name (""), the spacecraft spec it names resolved against its directory (NULL
 * when it names none), the timeline length (s), and the slew (axis unit, angle rad, reference
 * bandwidth rad/s, 0 when absent); borrowed strings. */
TITOP_API const char *titop_scenario_name(const titop_scenario *sc);
TITOP_API const char *titop_scenario_spec_path(const titop_scenario *sc);
TITOP_API double titop_scenario_duration(const titop_scenario *sc);
TITOP_API titop_status titop_scenario_slew(const titop_scenario *sc, double axis[3], double *angle, double *omega);

/* Phases and requirements by index (TITOP_E_ARG out of range), a requirement by name
 * (TITOP_E_UNKNOWN_NAME). */
TITOP_API size_t titop_scenario_nphases(const titop_scenario *sc);
TITOP_API titop_status titop_scenario_get_phase(const titop_scenario *sc, size_t i, titop_scenario_phase *ph);
TITOP_API size_t titop_scenario_nreqs(const titop_scenario *sc);
TITOP_API titop_status titop_scenario_get_req(const titop_scenario *sc, size_t i, titop_scenario_req *r);
TITOP_API titop_status titop_scenario_find_req(const titop_scenario *sc, const char *name, size_t *index);

#ifdef __cplusplus
}
#endif
#endif /* TITOP_SCENARIO_H */
