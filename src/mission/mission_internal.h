/* mission_internal.h -- private pieces of the mission runner (docs/mission.md sections 5-7):
 * discrete filters, actuator allocation, the baseline attitude laws, requirement evaluation. */
#ifndef TITOP_SRC_MISSION_MISSION_INTERNAL_H
#define TITOP_SRC_MISSION_MISSION_INTERNAL_H

#include <stddef.h>

#include "titop/lft.h"
#include "titop/mission.h"
#include "titop/sim.h"
#include "titop/status.h"

/* ---- ctl_filter.c: second-order sections --------------------------------------------------- */

/* y = H(z) x, H the Tustin image (prewarped at wn) of (c2 s^2 + c1 s + c0) / (s^2 + d1 s + d0);
 * transposed direct form II. */
typedef struct ctl_biquad {
  double b0, b1, b2, a1, a2;
  double z1, z2;
} ctl_biquad;

/* Low-pass wn^2 / (s^2 + 2 zeta wn s + wn^2) (the roll-off). */
void ctl__biquad_lowpass(ctl_biquad *f, double wn, double zeta, double ts);
/* Notch (s^2 + 2 zz wn s + wn^2) / (s^2 + 2 zp wn s + wn^2): depth zz / zp at wn. */
void ctl__biquad_notch(ctl_biquad *f, double wn, double zz, double zp, double ts);
double ctl__biquad_step(ctl_biquad *f, double x);
/* Set the state to the steady state of a constant input x (bumpless start). */
void ctl__biquad_prime(ctl_biquad *f, double x);
/* H(e^{j w ts}): the frequency response (for the margins). */
void ctl__biquad_freq(const ctl_biquad *f, double w, double ts, double *re, double *im);

/* ---- ctl_quat.c: quaternions (scalar first) ---------------------------------------------------- */

void ctl__qmul(const double a[4], const double b[4], double c[4]); /* c = a (x) b */
void ctl__qnorm(double q[4]);
/* e = 2 sgn(q_e0) vec(q_e), q_e = a^-1 (x) b: the rotation vector of b relative to a (small). */
void ctl__qerr(const double a[4], const double b[4], double e[3]);
/* The rotation matrix of a unit quaternion, column-major. */
void ctl__qdcm(const double q[4], double R[9]);

/* ---- ctl_alloc.c: actuator allocation -------------------------------------------------------- */

/* Non-negative least squares min ||A x - b||, x >= 0 (Lawson and Hanson 1974, ch. 23), A m x n
 * column-major, n <= CTL_NNLS_NMAX; work of (n + 2) m + n (n + 3) doubles, iwork n.
 * Returns TITOP_OK; TITOP_E_NOCONV after 3 n outer iterations (not seen on full-rank problems). */
#define CTL_NNLS_NMAX TITOP_MISSION_MAXTHR
titop_status ctl__nnls(size_t m, size_t n, const double *A, const double *b, double *x, double *work, size_t *iwork);


/* ---- ctl_baseline.c: the baseline attitude laws ---------------------------------------------- */

#define CTL_MAXNOTCH 4
#define CTL_MAXWHEEL TITOP_MISSION_MAXWHEEL
#define CTL_MAXTHR TITOP_MISSION_MAXTHR

/* What a law needs to know of the spacecraft (mission_design.c), body (root) frame. */
typedef struct ctl_design {
  double J[9];                  /* composite inertia about the centre of mass, kg m^2 */
  size_t nw;                    /* wheels: spin axes, rotor inertias, inputs and tachometers */
  double wa[3 * CTL_MAXWHEEL], Iw[CTL_MAXWHEEL];
  size_t wu[CTL_MAXWHEEL], wy[CTL_MAXWHEEL]; /* input index; output index (SIZE_MAX: none) */
  double wtmax[CTL_MAXWHEEL];   /* torque limits (0: none) */
  double wpinv[CTL_MAXWHEEL * 3], wnull[CTL_MAXWHEEL]; /* A^+ (nw x 3), unit null vector of A (nw = 4) */
  double wspeed0[CTL_MAXWHEEL]; /* the initial speeds the null-space loop keeps */
  size_t nt;                    /* thrusters: torque about G (3) and force (3) per N, inputs */
  double tB[6 * CTL_MAXTHR];
  size_t tu[CTL_MAXTHR];
  double tmax[CTL_MAXTHR];
  double tmib[CTL_MAXTHR];      /* the smallest impulse a pulse delivers: max(min_impulse_bit,
                                   thrust_max min_on_time), N s (0: not modulated) */
  size_t nf;                    /* FSM tip/tilt inputs (0 or 2) and the LOS gain d(LOS)/d(fsm) */
  size_t fu[2];
  double Gfsm[4];
  int has_los;                  /* d(LOS)/d(theta) of a rigid rotation of the spacecraft, 2 x 3 */
  double Glos[6];
} ctl_design;

/* One phase's law: PID on the attitude error with roll-off and notches (docs/mission.md 5.1). */
typedef struct ctl_law {
  const char *name;
  double ts;                    /* the controller period, s */
  double wc, zeta, ti;          /* bandwidth (rad/s), damping, integrator time (s, 0: none) */
  double rolloff, wfsm;         /* roll-off frequency (rad/s, 0: none); FSM loop bandwidth (rad/s) */
  double wfsmi;                 /* the FSM loop's PI zero (rad/s, 0: a pure integrator) */
  double wbias;                 /* the wheels' operating speed the null-space loop sets, rad/s (0: keep
                                   the initial speeds' null component) [ctl-bias] */
  size_t nnotch;
  double notch[CTL_MAXNOTCH];
  size_t yq, yw, ylos, ylosv;   /* first output of the attitude sensor (quaternion), rate sensor,
                                   LOS sensor and its valid flag (SIZE_MAX: none) */
  double qmount[4];             /* attitude sensor frame -> body */
  unsigned char use_wheels, use_thr, use_fsm;
  ctl_biquad f[3][1 + CTL_MAXNOTCH];
} ctl_law;

/* The controller of a mission: its laws by phase and the estimator state. */
typedef struct ctl_baseline {
  const ctl_design *d;
  size_t nlaw, cur;
  ctl_law *law;
  size_t yref;                  /* first of the mission channels: qref0..3, wref xyz, aref xyz */
  int started;
  double qest[4];               /* attitude estimate (body -> inertial) */
  double integ[3], tfb[3];      /* error integral; the filtered feedback torque (hand-over) */
  double fsm[2], fsmi[2];       /* the FSM command; the integral of its error (PI zero) */
  double thr_acc[CTL_MAXTHR];   /* impulse asked for and not yet delivered, N s (the modulator) */
  double work[(CTL_MAXTHR + 2) * 6 + CTL_MAXTHR * (CTL_MAXTHR + 3)];
  size_t iwork[CTL_MAXTHR];
} ctl_baseline;

/* Set law l's filters for its period (after its fields are filled). */
void ctl__law_init(ctl_law *l);
/* One controller call of phase `phase` at t: y the mission's extended outputs, u the commands
 * (only the law's actuators are written; the others set to 0 by the caller). */
titop_status ctl__baseline_step(ctl_baseline *c, size_t phase, double t, const double *y, double *u);

/* mission_design.c: fill d from the simulator at rest (the caller adds the limits and the FSM);
 * is_thr[k] marks the commands that are thrusters. */
titop_status mission__design(titop_sim *sim, const unsigned char *is_thr, ctl_design *d);
/* The mount (sensor frame -> body) of the attitude sensor whose quaternion is output yq.. yq+3. */
titop_status mission__mount(titop_sim *sim, size_t yq, double q[4]);
/* mission_eval.c: requirement k of the scenario on the mission history (nh samples of nrow rows:
 * t, then the TITOP_MISSION_* channels), phases' start and end times. */
titop_status mission__eval_req(const titop_scenario *sc, size_t k, const double *hist, size_t nh, size_t nrow,
                               double ts, const double *pstart, const double *pend, titop_mission_result *r);
/* mission.c: what mission_margins.c reads of a mission. */
const ctl_design *mission__design_of(const titop_mission *m);
const titop_scenario *mission__scenario_of(const titop_mission *m);
const ctl_law *mission__law_of(const titop_mission *m, size_t phase);
const char *mission__output_name(const titop_mission *m, size_t i);
const char *mission__input_name(const titop_mission *m, size_t i);
void mission__params_of(const titop_mission *m, size_t *n, const char *const **names, const double **values);

/* ---- mission_loop.c: one wheel phase's loop on the LFT (docs/mission.md 5.5, 5.6) ----------- */

#define TITOP_LOOP_MAXOUT 11 /* plant outputs: 3 attitude, 3 rate, 3 root attitude, 2 LOS */

typedef struct mission_loop {
  size_t phase;
  int los;            /* the law's x, y errors come from the LOS sensor (else the star tracker) */
  size_t na;          /* measured attitude channels: 2 (LOS sensor) or 3 (star tracker) */
  size_t meas, rate;  /* the simulator outputs of the attitude (or LOS) sensor and the rate sensor */
  size_t nfsm;        /* FSM command inputs after the 3 body torques: 2 for a budget loop whose
                         law drives the FSM, else 0 */
  size_t natt, nlos;  /* performance outputs after the na + 3 sensor outputs: the root's attitude
                         (3, rad, root axes) and the LOS (2, rad); 0 for the margins */
  titop_lft *plant;   /* inputs [T (3, body torque, N m); fsm (nfsm)], outputs [meas (na); rate (3);
                         root attitude (natt); LOS (nlos)] */
  titop_ss *K;        /* the law in continuous time: inputs [meas (na); rate (3)], outputs -T (3) */
} mission_loop;

/* 1 when phase law l is analysed on the LFT (driven by the wheels, not the thrusters). */
int mission__loop_analysed(const ctl_law *l);
/* The loop of `phase` on the spec's LFT full (borrowed); perf: add the budget's FSM inputs and
 * performance outputs. Errors are reported under func's name. lp freed by mission__loop_free. */
titop_status mission__loop_new(const char *func, const titop_mission *m, const titop_lft *full, size_t phase,
                               int perf, mission_loop *lp);
/* The minimal plant at sample k (0: the mission's values; k >= 1: titop_lft_sample(full, seed,
 * k - 1), vals: titop_lft_nblocks(full) doubles of workspace). */
titop_status mission__loop_plant(const mission_loop *lp, const titop_mission *m, const titop_lft *full, size_t k,
                                 uint64_t seed, double *vals, titop_ss **P);
void mission__loop_free(mission_loop *lp);
/* Below this natural frequency (rad/s) a mode is quasi-static: the rigid body, the drifts (no
 * physical mode of the loops is that slow; the slowest closed-loop pole is an integrator's 1/T_i). */
#define MISSION_SLOW_W 1e-5
/* *out = P minimal at round-off, then its modes with |s| <= MISSION_SLOW_W (titop_modred_modal's
 * block-diagonal split, P = P_slow + P_fast) made minimal on their own scale at 1e-6. */
titop_status mission__loop_reduce(const titop_ss *P, titop_ss **out);

#endif
