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
 *   titop_mission_new(spec, sc, n, names, values, &M), titop_mission_free(M)   the mission runner
 *   titop_mission_set_controller(M, path, args)      a user controller library for every phase
 *   titop_mission_set_seed(M, seed)                  the noise seed
 *   titop_mission_set_method(M, method, step)        the integrator (RK4, EXPRK4, CVODE) and its grid
 *   titop_mission_set_progress(M, fn, user)          progress reports during the run
 *   titop_mission_run(M)                             the whole timeline, then the requirements
 *   titop_mission_sim(M)                             the simulation (its histories)
 *   titop_mission_history(M, &data, &nrow, &n)       the mission channels (names: titop_mission_channel)
 *   titop_mission_nreqs(M), titop_mission_get_result(M, i, &r)   compliance of each requirement
 *   titop_mission_get_design(M, &d)                  what the baseline laws know of the spacecraft
 *   titop_mission_margins(M, spec, n, seed, cap, out, &nout)   disk and classical margins of the laws on the LFT
 *   titop_mission_budget(M, spec, n, seed, cap, out, &nout)    frequency-domain pointing budget of the laws
 *   titop_mission_phase_time(M, i, &t0, &t1), titop_mission_science_time(M)
 */
#ifndef TITOP_MISSION_H
#define TITOP_MISSION_H

#include <stddef.h>
#include <stdint.h>

#include "titop/scenario.h"
#include "titop/sim.h"
#include "titop/spec.h"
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


/* ==== the mission runner (docs/mission.md sections 5-7) ====================================== */

typedef struct titop_mission titop_mission;

/* The channels the mission adds to the simulator's outputs (what every controller reads) and
 * records (titop_mission_history), in this order. */
enum {
  TITOP_MISSION_QREF = 0,  /* 4: the guidance attitude q_ref (body -> inertial), scalar first */
  TITOP_MISSION_WREF = 4,  /* 3: its rate, body frame, rad/s */
  TITOP_MISSION_AREF = 7,  /* 3: its angular acceleration, rad/s^2 */
  TITOP_MISSION_PHASE = 10, /* 1: the active phase index */
  TITOP_MISSION_NREF = 11, /* channels handed to controllers */
  TITOP_MISSION_ATT = 11,  /* 3: true attitude error of the LOS frame, rad (2 vec(q_ref^-1 (x) q)) */
  TITOP_MISSION_LOS = 14,  /* 2: true line-of-sight error, rad (NaN when the spec has no LOS) */
  TITOP_MISSION_MATT = 16, /* 3: the measured attitude error the mode manager judges */
  TITOP_MISSION_MLOS = 19, /* 2: the measured LOS error (0 when not valid) */
  TITOP_MISSION_MLOSV = 21, /* 1: 1 when a LOS sensor is in its field, else 0 */
  TITOP_MISSION_NCHAN = 22
};

/* Compliance of one requirement after titop_mission_run. */
typedef struct titop_mission_result {
  const char *name;   /* the requirement (borrowed from the scenario) */
  const char *label;  /* the index and its convention, e.g. "RPE[pooled]" (static) */
  int evaluated;      /* 0: its window was not reached (the phase did not run long enough) */
  int pass;           /* value <= bound */
  double value, bound, margin; /* rad; margin = (bound - value) / bound */
  double t0, t1;      /* the evaluation window, s of mission time */
  size_t nsamples;    /* samples in the window */
  size_t worst_axis;  /* the axis (0 x, 1 y, 2 z, 3 los) that gave the value */
} titop_mission_result;

/* What the baseline laws know of the spacecraft, measured on the simulator at rest
 * (docs/mission.md section 5.3), body (root) frame. */
#define TITOP_MISSION_MAXWHEEL 8
#define TITOP_MISSION_MAXTHR 32
typedef struct titop_mission_design {
  double J[9];             /* composite inertia about the centre of mass, kg m^2, column-major */
  size_t nwheels;          /* wheels: unit spin axes and rotor axial inertias (kg m^2) */
  double wheel_axis[3 * TITOP_MISSION_MAXWHEEL], wheel_inertia[TITOP_MISSION_MAXWHEEL];
  size_t nthrusters;       /* thrusters: torque about the centre of mass and force per newton */
  double thr_torque[3 * TITOP_MISSION_MAXTHR], thr_force[3 * TITOP_MISSION_MAXTHR];
  int has_los;             /* d(LOS)/d(theta) of a rigid rotation, 2 x 3 column-major */
  double los_gain[6];
  int has_fsm;             /* d(LOS)/d(FSM tip, tilt), 2 x 2 column-major */
  double fsm_gain[4];
} titop_mission_design;

/* titop_mission_new -- the scenario's mission on the spacecraft of spec at parameter values.
 * Purpose:   the simulation (titop_sim_new with every non-ideal effect of the spec), the mode
 *            manager of the scenario, and the baseline controller of each phase designed for
 *            the nominal spacecraft -- the given values of the varying parameters (wheel speeds,
 *            array angles: known at run time), the uncertain ones at their nominal: a law is
 *            designed once and flies every dispersed spacecraft (docs/mission.md 5.3) --
 *            from the phase's `controller` in the spec's simulation.controllers
 *            (type "pid": bandwidth, damping, integrator_time, rolloff, notches, gains[0] the
 *            FSM loop bandwidth, gains[1] its PI zero), its sensors and actuators from the scenario.
 * Arguments: spec [in] (not kept); sc [in] (borrowed: it must outlive the mission); n, names,
 *            values [in] parameter values as titop_sim_new; out [out].
 * Returns:   TITOP_OK; the errors of titop_sim_new; TITOP_E_UNKNOWN_NAME (a phase's controller
 *            not in simulation.controllers, a sensor or actuator pattern that matches nothing);
 *            TITOP_E_SPEC (a controller type other than "pid" or "library"; phases at different
 *            rates; a controller rate that is not a whole number of steps; a phase without
 *            an attitude or rate sensor); TITOP_E_NOMEM.
 * Method:    docs/mission.md section 5 (the laws) and 5.3 (the design from the simulator).
 * Cost:      one simulator build and O(nx + nu) evaluations of the dynamics for the design.
 * Ownership: caller frees *out with titop_mission_free.
 * Verified:  tests/mission/test_mission_run.c. */
TITOP_API titop_status titop_mission_new(const titop_spec *spec, const titop_scenario *sc, size_t n,
                                         const char *const *names, const double *values, titop_mission **out);

/* titop_mission_free -- release; NULL is a no-op. */
TITOP_API void titop_mission_free(titop_mission *m);

/* titop_mission_set_controller -- replace the baseline laws by a user controller library
 *            (titop/controller.h) for the whole timeline.
 * Purpose:   the library sees the simulator's outputs followed by the mission channels
 *            "mission.qref0..3", "mission.wref_x/y/z", "mission.aref_x/y/z", "mission.phase"
 *            (the guidance and the active phase), and writes any commands; it runs at its own
 *            rate, which becomes the mission's (the mode manager's sample period).
 * Returns:   TITOP_OK; the errors of titop_sim_plugin_new; TITOP_E_MISUSE (after a run).
 * Verified:  tests/cli/test_cli_mission.py (examples/c/mission_controller.c). */
TITOP_API titop_status titop_mission_set_controller(titop_mission *m, const char *path, const char *args);

/* titop_mission_set_method -- the simulator's integrator and time grid (titop_sim_set_method; the
 *            controller period must stay a whole number of steps).
 * Returns:   TITOP_OK; the errors of titop_sim_set_method and titop_sim_set_controller; TITOP_E_MISUSE
 *            (after a run). Verified: tests/cli/test_cli_mission.py (--method exprk4). */
TITOP_API titop_status titop_mission_set_method(titop_mission *m, titop_sim_method method, double step);

/* A progress report: the mission time reached and the timeline's length (s). */
typedef void (*titop_mission_progress_fn)(void *user, double t, double duration);

/* titop_mission_set_progress -- call fn about 100 times during titop_mission_run (fn NULL: none).
 * Returns TITOP_OK; TITOP_E_NULL (m). */
TITOP_API titop_status titop_mission_set_progress(titop_mission *m, titop_mission_progress_fn fn, void *user);

/* titop_mission_set_seed -- the noise seed (titop_sim_set_seed). Returns TITOP_OK; TITOP_E_NULL. */
TITOP_API titop_status titop_mission_set_seed(titop_mission *m, uint64_t seed);

/* titop_mission_run -- fly the timeline and judge every requirement.
 * Purpose:   from rest at the initial attitude, the guidance q_ref(t) = q(axis, theta_ref(t)) with
 *            theta_ref = theta_f (1 - (1 + w t) e^{-w t}) (the scenario's slew); every controller
 *            period the mode manager judges the measured errors and picks the phase, the phase's
 *            controller commands its actuators (the others are held at 0); afterwards each
 *            requirement's index is evaluated on the true errors over its window (titop_metrics_eval
 *            with its interpretation and probability).
 * Returns:   TITOP_OK (whether or not the requirements pass); the errors of titop_sim_run (the
 *            histories so far kept); TITOP_E_MISUSE (run twice).
 * Cost:      the simulation of the scenario's duration (docs/simulator.md 9.5 for its speed).
 * Verified:  tests/mission/test_mission_run.c, tests/cli/test_cli_mission.py. */
TITOP_API titop_status titop_mission_run(titop_mission *m);

/* titop_mission_sim -- the mission's simulation (borrowed; its histories after the run). */
TITOP_API titop_sim *titop_mission_sim(const titop_mission *m);

/* titop_mission_channel -- the name of mission channel i (TITOP_MISSION_*), NULL out of range. */
TITOP_API const char *titop_mission_channel(size_t i);

/* titop_mission_history -- the mission channels at every controller call: row j of sample k at
 *            data[j + nrow k], row 0 the time, rows 1.. the TITOP_MISSION_NCHAN channels.
 * Ownership: borrowed, valid until titop_mission_free. Returns TITOP_OK; TITOP_E_NULL. */
TITOP_API titop_status titop_mission_history(const titop_mission *m, const double **data, size_t *nrow,
                                             size_t *nsamples);

/* titop_mission_get_design -- the design data of the baseline laws.
 * Returns TITOP_OK; TITOP_E_NULL. Verified: tests/mission/test_mission_run.c (closed forms). */
TITOP_API titop_status titop_mission_get_design(const titop_mission *m, titop_mission_design *d);

/* Stability margins of one phase's law at one spacecraft (titop_mission_margins). */
typedef struct titop_mission_margin {
  size_t phase;        /* the phase */
  size_t sample;       /* 0: the mission's parameter values; k >= 1: titop_lft_sample(seed, k - 1) */
  int stable;          /* the closed loop is stable (else the margins below are 0) */
  double alpha[3];     /* loop-at-a-time disk margins of the body axes x, y, z (balanced, sigma = 0) */
  double gm_db[3], pm_deg[3]; /* their disk-based gain (dB, the smaller side) and phase (deg) margins */
  double w[3];         /* critical frequencies, rad/s */
  double multi_alpha, multi_gm_db, multi_pm_deg; /* all three axes perturbed at once */
  /* classical margins of the same loops, axis i broken and the other two closed (titop_margins_siso) */
  double cgm_up_db[3];   /* gain-increase margin, dB (> 0; INFINITY: no phase crossing above 1) */
  double cgm_down_db[3]; /* gain-reduction margin, dB (< 0; -INFINITY: no phase crossing below 1) */
  double w_gm_up[3], w_gm_down[3]; /* their phase-crossover frequencies, rad/s (NAN: none) */
  double cpm_deg[3];     /* phase margin, deg, the gain crossing's of smallest |PM| (INFINITY: none) */
  double w_pm[3];        /* its gain-crossover frequency, rad/s */
  double dm[3];          /* delay margin, s: the smallest extra loop delay that destabilises */
} titop_mission_margin;

/* titop_mission_margins -- disk and classical margins of the baseline laws on the LFT of the spec.
 * Purpose:   for each phase driven by the wheels (thruster phases are pulse-modulated: not
 *            analysed), at the mission's parameter values and at nsamples sampled spacecraft
 *            (titop_lft_sample(seed, k)): the loop broken at the body torque, plant the LFT
 *            from the wheels (through the allocation) to the phase's attitude and rate sensors,
 *            controller the law in continuous time (PID, roll-off, notches, the hold's delay
 *            e^{-s ts/2} by a Pade approximant); disk margins by titop_margins_disk; per axis
 *            the classical margins of L_i = 1/S_ii - 1 (axis i broken at the plant input, the
 *            other two closed) by titop_margins_siso: gain margins 1/|L_i| at the phase
 *            crossings (the nearest above and below 1), phase margin pi + arg L_i(jw_pm) at
 *            |L_i| = 1, delay margin PM/w_pm. The disk-based gain and phase margins bound the
 *            classical ones from below: cgm_up_db >= gm_db, -cgm_down_db >= gm_db (balanced
 *            disk), |cpm_deg| >= pm_deg (docs/mission.md 5.5).
 * Arguments: m [in]; spec [in] the spec the mission was made from; nsamples [in]; seed [in];
 *            cap [in] capacity of out; out [out] (nphases_analysed x (nsamples + 1) entries,
 *            phase-major; those beyond cap are counted but not written); nout [out] the count.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_SINGULAR (a LOS sensor blind to a rotation); the
 *            errors of titop_spec_build, titop_lft_select_names (a sensor
 *            the LFT has not), titop_margins_disk; TITOP_E_NOMEM.
 * Method:    docs/mission.md section 5.5 (the loop: src/mission/mission_loop.c, shared with
 *            titop_mission_budget). Cost: one titop_spec_build, then per sample one LFT
 *            evaluation, one disk-margin computation and three titop_margins_siso (O(n^3) each).
 * Ownership: caller's array. Thread safe (no shared state).
 * Verified:  tests/mission/test_mission_run.c test_margins (a rigid bus: the disk margins of the
 *            continuous PID loop in closed form; the classical phase margin at the analytic gain
 *            crossover, the gain margins at the phase crossings of the PID and the Pade delay,
 *            the delay margin PM/w; classical >= disk-based on every sample). */
TITOP_API titop_status titop_mission_margins(const titop_mission *m, const titop_spec *spec, size_t nsamples,
                                             uint64_t seed, size_t cap, titop_mission_margin *out, size_t *nout);

/* The frequency-domain budget of one requirement at one spacecraft (titop_mission_budget). */
typedef struct titop_mission_budget_entry {
  size_t req;          /* the requirement (scenario index) */
  size_t phase;        /* its phase */
  size_t sample;       /* 0: the mission's parameter values; k >= 1: titop_lft_sample(seed, k - 1) */
  int stable;          /* the loop from the noise to this requirement's signal (its minimal
                          realisation) is asymptotically stable; 0: unstable or a random walk (the
                          gyro-propagated attitude about the LOS in an FGS phase), not evaluated */
  int evaluated;       /* 1: value computed; 0: not stable, or the model has not the signal (LOS
                          without a telescope) */
  double sigma[4];     /* standard deviation of the index (rad): axes x, y, z (attitude) or x, y (LOS);
                          [3] the 2-axis LOS per-axis equivalent sqrt((var_x + var_y) / 2) */
  double factor;       /* the probability factor applied to the worst axis's sigma */
  double value;        /* factor x sigma of the worst selected axis, rad (NAN when not evaluated) */
  size_t worst_axis;   /* 0 x, 1 y, 2 z, 3 the 2-axis LOS */
  double bound;        /* the requirement's bound, rad */
  double relerr;       /* the largest relative error estimate of the variance integrals */
} titop_mission_budget_entry;

/* titop_mission_budget -- the frequency-domain pointing budget of the baseline laws.
 * Purpose:   for each requirement on the attitude or the LOS of a phase driven by the wheels,
 *            at the mission's parameter values and at nsamples sampled spacecraft
 *            (titop_lft_sample(seed, k)), without simulation: the variance of its index
 *            var_i = (1/pi) int_0^inf W(w) (G Q G^H)_ii dw (simulation.md C.3, the SAMPLED weights
 *            at the controller period: the samples the time domain judges) of the closed loop G
 *            of the phase's law on the LFT (the loop of titop_mission_margins, with the FSM loop
 *            fsm = w_f (s + w_i)/s^2 (-G_fsm^-1 LOS_m) when the law drives it) from the sensors' noise
 *            (docs/mission.md 5.6: star tracker and FGS NEA as white noise of intensity
 *            nea^2 T, T the sample period; gyro ARW sigma_v^2 and white density rho^2/2; gyro
 *            bias instability B as a Gauss-Markov process of 300 s, intensity 2 B^2 / 300) to the
 *            root's attitude and the LOS; the value at the requirement's probability p:
 *            n_P(p) sigma per axis (titop_metrics_gauss_factor), k_R(p) sqrt((var_x + var_y)/2)
 *            for the 2-axis LOS (titop_metrics_rayleigh_factor, equal axes assumed), and for
 *            RPE[pooled], itself a windowed RMS, sqrt(var) (LOS: sqrt(var_x + var_y)). Sensor
 *            biases, the LFE, wheel disturbances and the other deterministic effects are not
 *            included (docs/mission.md 5.6 lists them).
 * Arguments: m [in] a mission (run or not); spec [in] the spec the mission was made from;
 *            nsamples [in]; seed [in]; cap [in] capacity of out; out [out] one entry per
 *            (requirement of an analysed phase, sample), phase-major, then sample, then
 *            requirement in scenario order; those beyond cap are counted, not written; nout [out]
 *            the count.
 * Returns:   TITOP_OK; TITOP_W_REDUCTION_RESIDUAL (the plant's reduction, as for the margins,
 *            discarded more than round-off: the entries are written); TITOP_E_NULL;
 *            TITOP_E_SINGULAR (a LOS sensor blind to a rotation, an FSM that does not steer the LOS); TITOP_E_SPEC (no root angular acceleration output);
 *            the errors of titop_spec_build, titop_lft_select_names (a sensor the LFT has not),
 *            titop_metrics_ss_var (TITOP_E_NOCONV: a variance that diverges, e.g. an APE with a
 *            free mode excited); TITOP_E_NOMEM.
 * Method:    the loop of src/mission/mission_loop.c with the root attitude (<root>.P.al*
 *            integrated twice) and LOS outputs and the FSM inputs; the generalised plant
 *            [0 P_z; N P_y] closed by the law with titop_lft_star; titop_metrics_ss_var with
 *            Q = diag(intensities) (docs/metrics.md).
 * Cost:      one titop_spec_build; per phase and sample one LFT evaluation and minimal
 *            realisation, O(n^3), and per requirement one titop_metrics_ss_var (10^3 to 10^5
 *            frequencies at O(n) each after an O(n^3) transformation).
 * Ownership: caller's array. Thread safe (no shared state).
 * Verified:  tests/mission/test_mission_budget.c (rigid bus with star-tracker NEA: the APE
 *            variance equals the Lyapunov solution of the closed-form PID/Pade loop to 1e-6;
 *            APE, RPE[pooled], PDE against a simulation of that linear loop driven by the held
 *            noise, within 5 batch-means standard errors). */
TITOP_API titop_status titop_mission_budget(const titop_mission *m, const titop_spec *spec, size_t nsamples,
                                            uint64_t seed, size_t cap, titop_mission_budget_entry *out, size_t *nout);

/* titop_mission_nreqs, titop_mission_get_result -- the compliance table after the run.
 * Returns TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (i out of range); TITOP_E_MISUSE (not run). */
TITOP_API size_t titop_mission_nreqs(const titop_mission *m);
TITOP_API titop_status titop_mission_get_result(const titop_mission *m, size_t i, titop_mission_result *r);

/* titop_mission_phase_time -- when phase i started and ended (NaN when not reached).
 * Returns TITOP_OK; TITOP_E_NULL; TITOP_E_ARG. */
TITOP_API titop_status titop_mission_phase_time(const titop_mission *m, size_t i, double *t0, double *t1);

/* titop_mission_science_time -- the science time: the last phase's duration after the latest
 *            start of its requirements' windows when every requirement passes, else 0 (s). NaN for NULL. */
TITOP_API double titop_mission_science_time(const titop_mission *m);

#ifdef __cplusplus
}
#endif
#endif /* TITOP_MISSION_H */
