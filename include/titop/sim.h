/* titop/sim.h -- the companion nonlinear time-domain simulator (docs/simulator.md).
 *
 * A simulation is built from the SAME spacecraft spec as the LFT (titop/spec.h) and the
 * same parameter values: every mass, inertia, modal datum, stiffness, wheel speed and joint
 * angle is the quantity the element constructors were given, evaluated at those values.
 * The bodies of the spec's tree become a tree of links joined by joints (docs/simulator.md
 * section 2): the root is free (position, attitude quaternion, body-frame velocity and
 * angular velocity: large motions), a SADM joint is a revolute joint with its real angle, an
 * isolator a chain of 3 prismatic and 3 revolute joints (Euler angles) with the 6 x 6
 * stiffness and damping, a wheel a housing with a rotor on a revolute joint about its spin
 * axis (speed state, motor torque), a flexible body a link with modal coordinates coupled
 * through its participation factors (hybrid coordinates, Likins; first order in the elastic
 * displacement); a body, sensor or thruster on a flexible body's port hangs from the port's mode
 * shapes; a tank's sloshing masses slide on springs. Equations of motion by the recursive Newton-Euler algorithm (Featherstone),
 * the joint-space mass matrix from it, solved by Cholesky; integration by fixed-step RK4 or
 * SUNDIALS CVODE; a discrete controller at its own rate with zero-order hold.
 *
 * Conventions: SI units, radians; 6-vectors translation first; the root's velocity
 * [v; w] is that of its parent point P, in the root's frame; the attitude quaternion
 * q = [q0 q1 q2 q3] (scalar first) rotates root-frame vectors into the inertial frame.
 *
 * Module index
 *   titop_sim_new(spec, n, names, values, &S), titop_sim_free(S)
 *   titop_sim_set_method(S, method, step, rtol, atol)     RK4 (default) or CVODE
 *   titop_sim_set_controller(S, fn, user, rate)          u = fn(t, y), zero-order hold
 *   titop_sim_set_input(S, name, value)                   a held command
 *   titop_sim_set_record_interval(S, dt)                  sampling of the time histories
 *   titop_sim_set_state(S, n, x), titop_sim_get_state(S, n, x), titop_sim_time(S)
 *   titop_sim_dims(S, &nx, &nu, &ny), titop_sim_get_name(S, kind, i), titop_sim_find(S, kind, name, &i)
 *   titop_sim_deriv(S, t, x, u, dx)                       dx = f(t, x, u)
 *   titop_sim_outputs(S, t, x, y)                         y = g(t, x)
 *   titop_sim_invariants(S, t, x, inv)                    kinetic, potential energy, H, P
 *   titop_sim_mass_properties(S, &m, G, J)                composite mass, centre of mass, inertia
 *   titop_sim_run(S, duration)                            integrate, record
 *   titop_sim_history(S, series, &data, &nrow, &nsamp)    recorded time histories
 *   titop_sim_linearize(S, &G)                            central-difference Jacobian at the state
 *   titop_sim_get_method(S, &method, &step, &rtol, &atol) the integrator and time grid in use
 *   titop_sim_plugin_new(S, path, args, &P), titop_sim_plugin_get(P, ...), titop_sim_plugin_free(P)
 *                                                          a controller library (titop/controller.h)
 *
 * Every function returns a titop_status (titop/status.h); titop_errmsg() names the culprit.
 */
#ifndef TITOP_SIM_H
#define TITOP_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "titop/spec.h"
#include "titop/ss.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct titop_sim titop_sim;

/* Integration methods. */
typedef enum titop_sim_method {
  TITOP_SIM_RK4 = 0,   /* classical fixed-step Runge-Kutta, order 4 (default) */
  TITOP_SIM_CVODE = 1, /* SUNDIALS CVODE, variable-order Adams-Moulton, Newton with a dense solver */
  TITOP_SIM_EXPRK4 = 2 /* fixed-step exponential RK4 (ETDRK4): the linearised elastic dynamics exactly */
} titop_sim_method;

/* The recorded time histories. */
typedef enum titop_sim_series {
  TITOP_SIM_TIME = 0,    /* 1 row: t, s */
  TITOP_SIM_STATES = 1,  /* nx rows: the state (titop_sim_get_name(S, TITOP_CHAN_STATE, i)) */
  TITOP_SIM_OUTPUTS = 2, /* ny rows: the outputs */
  TITOP_SIM_INPUTS = 3   /* nu rows: the commands held over the sample */
} titop_sim_series;

/* A controller: reads the outputs y (ny) at time t, writes the commands u (nu; on entry the
 * commands held until now). A negative return ends the run with that status (the message the
 * controller recorded with titop's error mechanism, or a generic one, is kept). */
typedef titop_status (*titop_sim_controller_fn)(void *user, double t, size_t ny, const double *y, size_t nu,
                                                double *u);

/* ---- life cycle ------------------------------------------------------------------------ */

/* titop_sim_new -- a simulation of the spacecraft of a spec at parameter values.
 * Purpose:   the multibody model of docs/simulator.md section 2 from the bodies of the spec
 *            (their element descriptions, the same data as titop_spec_build), every quantity
 *            evaluated at the given values (the parameters not named at their nominal), at
 *            rest: root at the origin with the identity attitude, joints at their
 *            configuration angle (angle, or theta = 4 atan(sigma)), wheels at their speed,
 *            elastic coordinates zero; commands zero; t = 0.
 * Arguments: spec   [in]  a read spec (titop_spec_read_file); not kept after the call;
 *            n      [in]  number of parameter values (0: all nominal);
 *            names  [in]  n parameter names; values [in] n values (SI units);
 *            out    [out] the simulation, NULL on failure.
 * Returns:   TITOP_OK; TITOP_W_OUTOFRANGE (a value outside its declared range: simulated
 *            anyway); TITOP_E_NULL; TITOP_E_UNKNOWN_NAME (a name that is not a parameter of
 *            the spec); TITOP_E_NONFINITE (a value); TITOP_E_MISUSE (a body the simulator does
 *            not model yet: a proof-mass actuator; the message names the body); TITOP_E_NOTSPD (the mass matrix at rest is not
 *            positive definite, e.g. a massless free root); TITOP_E_NOMEM.
 * Method:    docs/simulator.md sections 2-3.
 * Cost:      O(N) in the number of links and degrees of freedom.
 * Ownership: caller frees *out with titop_sim_free. A simulation is not thread-safe; distinct
 *            simulations are independent.
 * Verified:  tests/sim/test_sim_errors.c (every condition), tests/sim/test_sim_lft.c. */
TITOP_API titop_status titop_sim_new(const titop_spec *spec, size_t n, const char *const *names,
                                     const double *values, titop_sim **out);

/* titop_sim_free -- release the simulation, its histories and its CVODE state; NULL is a no-op.
 * Verified:  tests/sim/test_sim_errors.c (NULL), every sim test under AddressSanitizer (no leak). */
TITOP_API void titop_sim_free(titop_sim *sim);

/* ---- configuration --------------------------------------------------------------------- */

/* titop_sim_set_method -- integrator and its settings.
 * Arguments: method [in] TITOP_SIM_RK4, TITOP_SIM_EXPRK4 or TITOP_SIM_CVODE;
 *            step   [in] the time grid (s, > 0; default the spec's simulation.step, else 1e-3 s): RK4's
 *                   and EXPRK4's fixed step; with CVODE the grid on which the controller and the records
 *                   fall (the solver chooses its own steps in between);
 *            rtol, atol [in] CVODE relative and absolute tolerances (> 0; not referenced for RK4).
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (unknown method, step <= 0, tolerances <= 0 for CVODE);
 *            TITOP_E_NONFINITE.
 * Method:    RK4: classical Runge-Kutta (Basilisk's and 42's default, simulation.md A.5, B.1); EXPRK4:
 *            exponential RK4 (Cox-Matthews ETDRK4, docs/simulator.md (S7b) [sim-exprk4]): the positions'
 *            and speeds' block L of the model linearised at the first step's state is integrated
 *            exactly by e^{hL} and phi_k(hL), the remainder f - L y by four stages, so no stiff mode
 *            limits the step (the phi-functions cost O(m^3), m = nx - 7, once per setting and per
 *            thruster-cut sub-step; each step 4 evaluations and 13 m x m products); CVODE:
 *            Adams-Moulton orders 1-12 with Newton iterations on a dense difference-quotient
 *            Jacobian (SUNDIALS 6.4), restarted when the commands jump.
 * Verified:  tests/sim/test_sim_conservation.c (RK4 order, CVODE run), tests/sim/test_sim_exprk4.c (EXPRK4:
 *            a stiff closed form at 7 times RK4's limit, a nonlinear case against RK4),
 *            tests/sim/test_sim_errors.c. */
TITOP_API titop_status titop_sim_set_method(titop_sim *sim, titop_sim_method method, double step, double rtol,
                                            double atol);

/* titop_sim_set_controller -- a discrete controller called every 1/rate s (first call at the
 *            current time), its commands held in between (zero-order hold); fn NULL removes it.
 * Arguments: rate [in] Hz, > 0; with RK4 the period must be a whole number of steps (1e-9).
 * Returns:   TITOP_OK; TITOP_E_NULL (sim); TITOP_E_ARG (rate <= 0, period not a multiple of the step);
 *            TITOP_E_NONFINITE.
 * Ownership: user is passed back, never dereferenced.
 * Verified:  tests/sim/test_sim_closedform.c (a constant-torque controller), tests/sim/test_sim_errors.c (NaN). */
TITOP_API titop_status titop_sim_set_controller(titop_sim *sim, titop_sim_controller_fn fn, void *user, double rate);

/* titop_sim_set_input -- hold command `name` (titop_sim_get_name(S, TITOP_CHAN_INPUT, i)) at value
 *            until changed (a controller overwrites it at its next call).
 * Arguments: name [in] a command name; value [in] SI units (N, N m).
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_UNKNOWN_NAME; TITOP_E_NONFINITE.
 * Verified:  tests/sim/test_sim_step.c (a torque step), tests/sim/test_sim_errors.c. */
TITOP_API titop_status titop_sim_set_input(titop_sim *sim, const char *name, double value);

/* titop_sim_set_record_interval -- record the histories every dt s (default: every step, or every
 *            controller period with CVODE); dt must be a whole number of steps (the time grid).
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (dt <= 0 or not a multiple of the step); TITOP_E_NONFINITE.
 * Verified:  tests/sim/test_sim_closedform.c (101 samples in 10 s at 0.1 s), tests/sim/test_sim_errors.c. */
TITOP_API titop_status titop_sim_set_record_interval(titop_sim *sim, double dt);

/* titop_sim_set_state / titop_sim_get_state -- the full state x (n = nx), names by titop_sim_get_name
 *            (docs/simulator.md section 1). The quaternion is normalised when set. Setting the state
 *            clears the histories and restarts the time grid at the current time.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_DIM (n != nx); TITOP_E_NONFINITE (naming the state);
 *            TITOP_E_ARG (zero quaternion).
 * Verified:  tests/sim/test_sim_conservation.c (initial motions), tests/sim/test_sim_errors.c. */
TITOP_API titop_status titop_sim_set_state(titop_sim *sim, size_t n, const double *x);
TITOP_API titop_status titop_sim_get_state(const titop_sim *sim, size_t n, double *x);

/* ---- operations ------------------------------------------------------------------------- */

/* titop_sim_deriv -- dx = f(t, x, u), the equations of motion (docs/simulator.md eq. (S1)-(S6)), with the
 *            non-ideal effects in force (section 10: environment, wheel limits, friction and spikes,
 *            imbalance and harmonics, the thrusters' modulated thrust at t, a delayed thruster's command
 *            in flight, the array drives' commanded angle and ripple at t).
 * Arguments: t [in] s; x [in] nx; u [in] nu commands (NULL: the held commands); dx [out] nx.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_NOTSPD (mass matrix not positive definite at x);
 *            TITOP_E_NONFINITE (x or u).
 * Method:    recursive Newton-Euler (Featherstone 2008, Table 5.1) for the bias forces, the mass
 *            matrix column by column from it (unit accelerations), Cholesky.
 * Cost:      O(n N) for n degrees of freedom and N links, plus n^3/3 for the factorisation.
 * Verified:  tests/sim/test_sim_conservation.c, tests/sim/test_sim_lft.c. */
TITOP_API titop_status titop_sim_deriv(titop_sim *sim, double t, const double *x, const double *u, double *dx);

/* titop_sim_outputs -- y = g(t, x): ideal (noise-free) sensor readings and truth channels
 *            (docs/simulator.md section 4): what the controller receives. The lines of sight
 *            <tel>.thx, thy and an FGS on a telescope follow (11.1)-(11.2) of section 11; a static
 *            FSM enters through the held commands (titop_sim_set_input), the only output that
 *            depends on u.
 * Arguments: t [in] s; x [in] nx; y [out] ny.
 * Returns:   TITOP_OK; TITOP_E_NULL.
 * Verified:  tests/sim/test_sim_closedform.c (gyro, star tracker, tachometer, attitude),
 *            tests/sim/test_sim_optics.c (LOS at large angles, static FSM, FGS valid flag). */
TITOP_API titop_status titop_sim_outputs(titop_sim *sim, double t, const double *x, double *y);

/* titop_sim_invariants -- conserved quantities at (t, x) (docs/simulator.md section 3).
 * Arguments: t [in] the time (the angle of a driven joint); x [in] nx; inv [out] 8 values: kinetic energy T, potential energy U (J), total angular
 *            momentum about the inertial origin, inertial frame (3, N m s), total linear
 *            momentum, inertial frame (3, N s).
 * Method:    summed over the links from their velocities (not from the mass matrix): an
 *            independent check of the equations of motion.
 * Returns:   TITOP_OK; TITOP_E_NULL.
 * Verified:  tests/sim/test_sim_conservation.c. */
TITOP_API titop_status titop_sim_invariants(titop_sim *sim, double t, const double *x, double inv[8]);

/* titop_sim_set_pointing -- the attitude the line of sight is measured against.
 * Purpose:   the LOS outputs (docs/simulator.md section 11) are the boresight of each telescope
 *            frame T relative to T's orientation when the root has the attitude q (root ->
 *            inertial): A0 = A(q) A0_rest. Default q = [1 0 0 0] (the rest attitude). A mission sets
 *            its target attitude (docs/mission.md section 5).
 * Arguments: q [in] 4, scalar first, normalised here.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_NONFINITE; TITOP_E_ARG (zero quaternion).
 * Cost:      O(number of telescopes).
 * Verified:  tests/sim/test_sim_optics.c (a rigid rotation by the pointing attitude gives LOS 0). */
TITOP_API titop_status titop_sim_set_pointing(titop_sim *sim, const double q[4]);

/* titop_sim_mass_properties -- the spacecraft's composite mass properties at the current state.
 * Purpose:   m = sum m_i, the centre of mass G and the inertia J_G = sum (J_i + m_i [d_i x]^T [d_i x])
 *            about it, in the root frame (G from the root's origin P): what an attitude controller is
 *            designed with (the mission's baseline controllers, docs/mission.md section 5).
 * Arguments: mass [out] kg; G [out] 3, m; J [out] 9 column-major, kg m^2 (NULL outputs skipped).
 * Method:    the links' spatial inertias at the current configuration (joints, modal and rotor
 *            coordinates), moved to the inertial frame and summed (Huygens-Steiner), then rotated by
 *            the root's attitude A: G = A^T (G_N - r), J = A^T J_N A.
 * Returns:   TITOP_OK; TITOP_E_NULL (sim).
 * Cost:      O(N) in the number of links.
 * Verified:  tests/mission/test_mission_run.c (a bus with four wheels: the closed-form Huygens-Steiner sums). */
TITOP_API titop_status titop_sim_mass_properties(titop_sim *sim, double *mass, double G[3], double J[9]);

/* titop_sim_run -- integrate for `duration` s from the current state, calling the controller at
 *            its rate and recording the histories; the state and time advance.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (duration < 0; with RK4 not a multiple of the step, or a
 *            step too large for RK4's stability, w_max dt > 2.8, w_max the fastest mode of the model
 *            linearised at the state of the first run: the message gives the largest stable step;
 *            a controller period or record interval no longer a multiple of a changed step);
 *            TITOP_E_NONFINITE (a controller command, or the state, not finite: names the channel and
 *            the time); the controller's negative status; TITOP_E_NOCONV (CVODE failed, with its flag);
 *            TITOP_E_NOTSPD; TITOP_E_NOMEM. On failure the histories recorded so far are kept and the
 *            state is that of the last good sample.
 * Method:    at each grid time: the sensors due are sampled (section 10.4), the controller is called, the
 *            thrusters' on-times are set (10.2), the sample is recorded; a step is split at every valve
 *            closing inside it (event).
 * Cost:      4 evaluations of titop_sim_deriv per RK4 step (and sub-step).
 * Verified:  tests/sim/test_sim_conservation.c, tests/sim/test_sim_closedform.c, tests/sim/test_sim_errors.c
 *            (determinism: bit-identical reruns). */
TITOP_API titop_status titop_sim_run(titop_sim *sim, double duration);

/* ---- queries ---------------------------------------------------------------------------- */

/* titop_sim_dims -- nx states, nu commands, ny outputs. NULL outputs skipped. Returns TITOP_OK; TITOP_E_NULL.
 * Verified: tests/sim/test_sim_errors.c. */
TITOP_API titop_status titop_sim_dims(const titop_sim *sim, size_t *nx, size_t *nu, size_t *ny);
/* titop_sim_time -- the current time (s); NaN for NULL. */
TITOP_API double titop_sim_time(const titop_sim *sim);
/* titop_sim_get_name -- name of state, input or output i (borrowed, valid until titop_sim_free); NULL when out of range. */
TITOP_API const char *titop_sim_get_name(const titop_sim *sim, titop_chan kind, size_t i);
/* titop_sim_find -- index of a named state, input or output.
 * Returns TITOP_OK; TITOP_E_NULL; TITOP_E_UNKNOWN_NAME. */
TITOP_API titop_status titop_sim_find(const titop_sim *sim, titop_chan kind, const char *name, size_t *index);

/* titop_sim_history -- a recorded series: value of row j at sample k is data[j + nrow * k]; the
 *            inputs of sample k are the commands held from it to the next.
 * Ownership: borrowed, valid until the next titop_sim_run, titop_sim_set_state or titop_sim_free.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (unknown series).
 * Verified:  tests/sim/test_sim_closedform.c, tests/sim/test_sim_errors.c (kept after a failed run). */
TITOP_API titop_status titop_sim_history(const titop_sim *sim, titop_sim_series series, const double **data,
                                         size_t *nrow, size_t *nsamples);

/* titop_sim_linearize -- the linear model at the current state and commands.
 * Purpose:   d(dx)/dx, d(dx)/du by central differences (simulation.md H.2) in minimal coordinates:
 *            the attitude is the small rotation th of q = q_0 (x) [1; th/2] (body frame), the other
 *            positions and speeds are those of the state. States "<root>.x y z", "<root>.thx thy thz",
 *            the joint, isolator, rotor and modal coordinates, then the speeds; inputs the commands;
 *            outputs the states (C = I), then the root's acceleration "<root>.P.ax ay az alx aly alz"
 *            (derivative of its body-frame velocity), the channels of the LFT's free root, then each
 *            telescope's line of sight "<tel>.thx thy" (docs/simulator.md (11.2); with FSM
 *            dynamics its 4 states are among the states).
 * Arguments: out [out] the model (caller frees with titop_ss_free).
 * Returns:   TITOP_OK; TITOP_E_NULL; the errors of titop_sim_deriv; TITOP_E_NOMEM.
 * Method:    perturbation 1e-5 max(1, |x_j|) of a position (O(h^2) = 1e-10 truncation), 1e-3 max(1, |x_j|)
 *            of a speed or command (exact: the equations are quadratic in the speeds, linear in the
 *            commands; the large step keeps the round-off of the spinning rotors' terms small).
 * Cost:      2 (nx + nu) evaluations of titop_sim_deriv.
 * Verified:  tests/sim/test_sim_lft.c (frequencies and frequency responses equal the LFT's, the
 *            SPCM's line of sight included, with a static and a second-order FSM). */
TITOP_API titop_status titop_sim_linearize(titop_sim *sim, titop_ss **out);

/* titop_sim_get_method -- the integrator, its time grid (s) and CVODE tolerances in use (the spec's
 *            simulation.step or the default until titop_sim_set_method); NULL outputs skipped.
 * Returns:   TITOP_OK; TITOP_E_NULL. Verified: tests/python/test_sim.py. */
TITOP_API titop_status titop_sim_get_method(const titop_sim *sim, titop_sim_method *method, double *step,
                                            double *rtol, double *atol);

/* ---- user controllers in shared libraries (titop/controller.h, docs/controller.md) ----- */

typedef struct titop_sim_plugin titop_sim_plugin;

/* titop_sim_plugin_new -- load a controller library and install it as the controller of sim.
 * Purpose:   dlopen(path), look up titop_controller_init and titop_controller_step (and the
 *            optional titop_controller_free), call init with the simulator's output and command
 *            names, map the controller's sensors and actuators to them, and call
 *            titop_sim_set_controller(sim, ..., rate): every 1/rate s the named outputs are passed
 *            to titop_controller_step and the named commands it writes are held (the others keep
 *            their held values).
 * Arguments: sim  [in,out] the simulation the controller drives;
 *            path [in] the library (a name without '/' is searched as dlopen does);
 *            args [in] a string handed to init as desc->args (NULL: "");
 *            out  [out] the loaded controller, NULL on failure.
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (empty path; the period not a multiple of the step,
 *            from titop_sim_set_controller); TITOP_E_IO (the library does not load: dlerror's text);
 *            TITOP_E_SPEC (a required symbol missing, init failed (its message), rate <= 0);
 *            TITOP_E_UNKNOWN_NAME (a sensor or actuator the simulation does not have); TITOP_E_NOMEM.
 *            During titop_sim_run: a non-zero return of step gives TITOP_E_ARG, a NaN or infinite
 *            command TITOP_E_NONFINITE, each naming the library, the time (and the channel).
 * Ownership: caller frees with titop_sim_plugin_free after the last titop_sim_run of sim (or after
 *            titop_sim_set_controller(sim, NULL, NULL, 0), or titop_sim_free(sim)). Not thread-safe.
 * Verified:  tests/cli/test_cli_sim.py (examples/c/pd_controller.c, errors), tests/python/test_sim.py. */
TITOP_API titop_status titop_sim_plugin_new(titop_sim *sim, const char *path, const char *args,
                                            titop_sim_plugin **out);
/* titop_sim_plugin_get -- the controller's rate (Hz) and numbers of sensors and actuators; NULL outputs skipped.
 * Returns TITOP_OK; TITOP_E_NULL. */
TITOP_API titop_status titop_sim_plugin_get(const titop_sim_plugin *p, double *rate, size_t *ny, size_t *nu);
/* titop_sim_plugin_free -- call titop_controller_free (if exported) and unload; NULL is a no-op. */
TITOP_API void titop_sim_plugin_free(titop_sim_plugin *p);

/* ==== non-ideal effects: environment, wheels, thrusters, sensors (docs/simulator.md section 10) ====
 *   titop_sim_set_effects(S, mask), titop_sim_get_effects(S, &mask)   which effects act
 *   titop_sim_set_seed(S, seed)                                        the noise streams' seed
 *   titop_sim_set_pwm(S, period, quantum, tau)                         thruster modulation
 *   titop_sim_set_sun(S, dir)                                          Sun direction (inertial)
 *   titop_sim_env_wrench(S, t, x, f)                                   environment wrench on the root
 * Every effect comes from the spec (simulation.orbit and environment; a wheel's torque_max,
 * speed_max, friction (and its spikes), imbalance (and its harmonics); a thruster's thrust_max, min_on_time, min_impulse_bit, misalignment, delay; a joint's rate, profile,
 * step_angle, microsteps, disturbance_amplitude, harmonics; a
 * sensor's rate, delay and noise) and is on by default where the spec gives it; the mask switches whole
 * families off, e.g. for the linearisation against the LFT (which has none of them). */

/* The effect families (bits of the mask). */
#define TITOP_SIM_EFFECT_GRAVITY_GRADIENT 0x01u /* 3 n^2 r x (J_c r) on the whole spacecraft */
#define TITOP_SIM_EFFECT_SRP 0x02u              /* solar radiation pressure at the centre of pressure */
#define TITOP_SIM_EFFECT_WHEEL_LIMITS 0x04u     /* motor torque and speed saturation */
#define TITOP_SIM_EFFECT_WHEEL_FRICTION 0x08u   /* Coulomb, viscous and Stribeck friction */
#define TITOP_SIM_EFFECT_WHEEL_IMBALANCE 0x10u  /* static and dynamic imbalance (rotor mass properties) */
#define TITOP_SIM_EFFECT_THRUSTER_PWM 0x20u     /* pulse-width modulation, minimum impulse bit, lag */
#define TITOP_SIM_EFFECT_SENSORS 0x40u          /* sampling, zero-order hold, latency, noise, quantisation */
#define TITOP_SIM_EFFECT_WHEEL_HARMONICS 0x80u  /* empirical harmonic forces and torques C_i Omega^2 at h_i Omega */
#define TITOP_SIM_EFFECT_THRUSTER_ERRORS 0x100u /* nozzle misalignment, command-to-valve delay */
#define TITOP_SIM_EFFECT_SADM 0x200u            /* array drive: commanded rate profile, microstep torque ripple */
#define TITOP_SIM_EFFECT_ALL 0x3ffu

/* titop_sim_set_effects -- switch the non-ideal effect families on or off.
 * Purpose:   the model of docs/simulator.md section 10: with mask 0 the simulator is the ideal model
 *            of sections 2-5 (the LFT's physics); each bit adds its family where the spec gives it.
 * Arguments: mask [in] an OR of TITOP_SIM_EFFECT_* (default TITOP_SIM_EFFECT_ALL).
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_ARG (a bit outside TITOP_SIM_EFFECT_ALL).
 * Method:    the imbalance changes the rotors' spatial inertia at once, the thruster errors their
 *            directions; the others act in titop_sim_deriv and the run loop (docs/simulator.md 10.1-10.5).
 *            The RK4 stability limit found at the first run is kept.
 * Cost:      O(number of wheels and thrusters).
 * Verified:  tests/sim/test_sim_lft.c (mask 0 on the SPCM), tests/sim/test_sim_wheel.c (harmonics, spikes),
 *            test_sim_env.c, test_sim_thruster.c (delay, misalignment), test_sim_sensor.c (latency),
 *            test_sim_sadm.c. */
TITOP_API titop_status titop_sim_set_effects(titop_sim *sim, unsigned mask);
/* titop_sim_get_effects -- the mask in force. Returns TITOP_OK; TITOP_E_NULL. Verified: tests/sim/test_sim_sensor.c. */
TITOP_API titop_status titop_sim_get_effects(const titop_sim *sim, unsigned *mask);

/* titop_sim_set_seed -- the seed of every noise stream, and restart the sensor models.
 * Purpose:   noise source j of sensor m draws sample k from Philox4x64-10 stream (seed, 16 m + j),
 *            sub-stream k (titop/rng.h): histories are a pure function of (spec, values, seed).
 * Arguments: seed [in] any value (default the spec's simulation.seed, else 0).
 * Returns:   TITOP_OK; TITOP_E_NULL.
 * Method:    the random-walk and Gauss-Markov biases restart from their initial draws, the held
 *            measurements and the delay lines of the sensors' latency are dropped (the next sample is
 *            taken at the next sampling instant).
 * Verified:  tests/sim/test_sim_sensor.c (same seed bit-identical; another seed changes the noisy
 *            outputs only). */
TITOP_API titop_status titop_sim_set_seed(titop_sim *sim, uint64_t seed);

/* titop_sim_set_pwm -- the thrusters' pulse-width modulation (docs/simulator.md eq. [sim-thr-pwm]).
 * Purpose:   every `period` s the command u of a thruster with a thrust_max F becomes the on-time
 *            T_on = clip(u / F, 0, 1) period, rounded to whole quanta, suppressed (0) below the
 *            spec's min_on_time or min_impulse_bit; the thrust F kappa(t) lags the valve by a
 *            first-order rise and fall of time constant tau.
 * Arguments: period  [in] s, > 0 and a whole number of steps; 0: the controller period (else the step);
 *            quantum [in] on-time quantum, s, >= 0 (0: none);
 *            tau     [in] rise and fall time constant, s, >= 0 (0: ideal edges).
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_NONFINITE; TITOP_E_ARG (negative value; period not a
 *            whole number of steps).
 * Method:    closed-form kappa on each phase; the run ends an integration step at every valve
 *            closing inside it (event), so RK4 integrates a smooth thrust on each sub-step (exact
 *            for ideal edges; O((h / tau)^4) relative for the lag).
 * Verified:  tests/sim/test_sim_thruster.c (impulse of a pulse train, suppressed pulses). */
TITOP_API titop_status titop_sim_set_pwm(titop_sim *sim, double period, double quantum, double tau);

/* titop_sim_set_sun -- the Sun direction (inertial frame, any non-zero length; default [1 0 0]).
 * Returns:   TITOP_OK; TITOP_E_NULL; TITOP_E_NONFINITE; TITOP_E_ARG (zero vector).
 * Verified:  tests/sim/test_sim_env.c. */
TITOP_API titop_status titop_sim_set_sun(titop_sim *sim, const double dir[3]);

/* titop_sim_env_wrench -- the environment's wrench on the spacecraft at (t, x).
 * Purpose:   f = [F; M] in the root frame, M about the root's origin P: the gravity-gradient couple
 *            3 n^2 r_b x (J_c r_b) (simulation.md G.1; r_b the zenith in the root frame on the
 *            circular orbit, J_c the composite inertia about the centre of mass c at the current
 *            configuration) plus the SRP force F = -P C_r A s_hat at c + d (G.2), i.e.
 *            M += (c + d) x F. Zero for the families switched off or absent from the spec.
 * Arguments: t [in] s (the orbit phase n t); x [in] nx; f [out] 6.
 * Returns:   TITOP_OK; TITOP_E_NULL.
 * Cost:      O(N) in the links (the composite inertia).
 * Verified:  tests/sim/test_sim_env.c (the formula with J computed independently, several attitudes). */
TITOP_API titop_status titop_sim_env_wrench(titop_sim *sim, double t, const double *x, double f[6]);

#ifdef __cplusplus
}
#endif
#endif /* TITOP_SIM_H */
