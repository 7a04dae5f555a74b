/* sim_internal.h -- private structures of the nonlinear simulator (docs/simulator.md).
 *
 * The spacecraft is a tree of links (rigid bodies or modal bodies), each joined to its
 * parent by one joint: free (the root), fixed, revolute, prismatic, or prescribed (a driven
 * revolute joint). A spec body becomes one link (rigid, point mass, massless, flexible,
 * beam), a chain of 7 links (isolator: a massless base, 3 prismatic and 3 revolute joints,
 * the moving mass on the last) or 2 links (wheel: housing, rotor on a revolute joint).
 * A body on (or a sensor or thruster at) a port of a flexible body hangs from a chain of 3
 * prismatic and 3 revolute joints at the port whose coordinates are the port's mode shapes times
 * the modal coordinates (no dof of their own).
 * Degrees of freedom ("dofs"): the root's 6 (speeds only: its attitude is a quaternion),
 * then one per non-fixed joint and one per modal coordinate, in link order.
 */
#ifndef TITOP_SRC_SIM_SIM_INTERNAL_H
#define TITOP_SRC_SIM_SIM_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>

#include "titop/optics.h"
#include "titop/sim.h"

typedef enum sim_jtype { SJ_FREE, SJ_FIXED, SJ_REVOLUTE, SJ_PRISMATIC, SJ_PRESCRIBED } sim_jtype;

typedef struct sim_link {
  size_t parent;  /* link index, SIZE_MAX for the root */
  size_t body;    /* spec body it belongs to */
  sim_jtype jtype;
  double R0[9];   /* child -> parent rotation at zero joint coordinate, column-major */
  double p[3];    /* joint point (the link origin at zero) in the parent link's coordinates */
  double axis[3]; /* joint axis, link coordinates (unit) */
  size_t dof;     /* the joint's dof (index among the dofs), SIZE_MAX when none */
  double q0, rate; /* SJ_PRESCRIBED: angle q0 + rate t */
  double Isp[36]; /* spatial inertia at the link origin, link coordinates, translation first */
  double Isp0[36]; /* the same without the wheel imbalance (sim_wheel.c switches between them) */
  size_t nm;      /* modal coordinates carried by the link */
  size_t mdof;    /* dof of the first one */
  double *L;      /* participation factors at the origin, nm x 6 column-major (ld nm) */
  size_t msrc;    /* a joint of a flexible body's port: driven by the modal coordinates of link msrc
                     (SIZE_MAX: not), its coordinate mphi . eta (the port's mode-shape row) */
  double *mphi;
  /* kinematics at the current evaluation */
  double R[9], pt[3]; /* rotation child -> parent, origin in parent coordinates */
  double A[9], o[3];  /* absolute orientation (link -> inertial), origin (inertial) */
  double V[6], Ac[6], f[6];
  double Ic[36]; /* composite spatial inertia of its subtree, all joints and modes locked (sim_dyn.c) */
} sim_link;

typedef enum sim_dkind { SD_ROOT, SD_JOINT, SD_ISO, SD_ROTOR, SD_MODE, SD_SLOSH } sim_dkind;

typedef struct sim_dof {
  sim_dkind kind;
  size_t link;   /* the link whose joint it is (modal: the link carrying it) */
  double k, c;   /* joint: stiffness and damping about ref; mode: w^2 and 2 xi w; slosh: k_i, c_i */
  double ref;    /* joint: the configuration angle */
  double extra;  /* inertia on the relative motion only (N^2 J_m) */
  size_t iso;    /* SD_ISO: isolator record; */
  size_t icoord; /* ... and coordinate 0..5 */
  size_t wheel1; /* SD_ROTOR: 1 + its record in wheels (0: none) */
} sim_dof;

typedef struct sim_iso {
  size_t dof0;       /* its 6 dofs are dof0 .. dof0 + 5 */
  double K[36], D[36];
} sim_iso;

typedef enum sim_ikind { SI_WRENCH, SI_DOF, SI_THRUST, SI_FSM } sim_ikind; /* SI_FSM: telescope `link`, comp 0 tip, 1 tilt */

typedef struct sim_input {
  sim_ikind kind;
  size_t link, comp, dof; /* SI_DOF: comp 1 for a joint's disturbance torque */
  double pt[3], dir[3]; /* thruster: point and direction in link coordinates */
} sim_input;

typedef enum sim_okind { SO_ROOTQ, SO_ROOTW, SO_ROOTR, SO_ROOTV, SO_SPEED, SO_POS, SO_GYRO, SO_QUAT, SO_LOS, SO_FGS } sim_okind;
/* SO_LOS, SO_FGS: the telescope is `link` (its index in the spec's optics); comp 0 thx, 1 thy, 2 (FGS) valid */

typedef struct sim_output {
  sim_okind kind;
  size_t link, comp, dof, mount;
  double rot[9]; /* sensor frame -> link frame */
} sim_output;

/* A harmonic of a wheel's empirical disturbance, or a friction spike (sim_wheel.c). */
typedef struct sim_harm {
  double h, cf, ct, ph; /* order, force and torque coefficients (amplitude c Omega^2), phase */
} sim_harm;
typedef struct sim_spike {
  double amp, width, a0; /* torque (N m), fraction of a revolution, start angle (rad) */
} sim_spike;

/* A reaction wheel's simulator data (sim_wheel.c): limits, friction, imbalance. */
typedef struct sim_wheel {
  size_t dof, rotor;   /* the rotor dof and link */
  size_t input;        /* its motor-torque command, SIZE_MAX when none */
  double tmax, smax;   /* torque and speed limits (N m, rad/s); 0: none */
  double tc, cv, beta, tst; /* Coulomb, viscous, Stribeck speed, breakaway (0: none) */
  double us, ud;       /* static (kg m) and dynamic (kg m^2) imbalance */
  double e1[3];        /* the rotor-fixed transverse axis of the imbalance at phi = 0 */
  double dI[36];       /* the imbalance's increment of the rotor's spatial inertia */
  size_t nh, nsp;      /* harmonics and friction spikes */
  sim_harm *harm;
  sim_spike *spk;
  double fh[6];        /* the harmonics' wrench on the housing (its coordinates, at its origin), sim__wheel_disturbance */
} sim_wheel;

/* A thruster's pulse-width modulation (sim_thr.c): the valve opens at ta with the thrust
 * factor at ka and closes at tb; first-order rise and fall with time constant tau. */
typedef struct sim_cmd {
  double t, u; /* a step's time and held command */
  int start;   /* a modulation period started there */
} sim_cmd;
typedef struct sim_thr {
  size_t input;
  double fmax, tmin, mib; /* maximum thrust (N), minimum on-time (s), minimum impulse bit (N s) */
  double ta, tb, ka;
  int pwm;                /* the spec gives thrust_max: modulated */
  double dir0[3], dirm[3]; /* the direction as specified and misaligned (link coordinates) */
  double delay, ud;       /* command-to-valve delay (s); the command of t - delay */
  sim_cmd *ring;          /* delay > 0: the commands of the last delay / step steps */
  size_t rcap, rn, r0;
} sim_thr;

/* A solar-array drive: a stepper commanded at a rate profile behind the joint's spring (sim_sadm.c). */
typedef struct sim_sadm {
  size_t dof;          /* the joint's dof (SD_JOINT) */
  double r0;           /* the rate before the first profile time (rad/s) */
  size_t nseg;         /* profile: rate rs[i] from time ts[i] on */
  double *ts, *rs;
  double delta, amp;   /* microstep angle (rad, 0: no ripple), ripple amplitude (N m) */
  size_t nh;           /* ripple orders h[k] of the microstep frequency */
  double *h;
} sim_sadm;

/* A sensor's measurement model (sim_sensor.c). */
typedef struct sim_sensor {
  size_t mount, out0, nout; /* its outputs out0 .. out0 + nout - 1 */
  sim_okind kind;           /* SO_GYRO, SO_QUAT or SO_SPEED */
  double rate;              /* Hz, 0: sampled at every step */
  double nea[3], arw[3], rrw[3], bias[3], binst[3], sf[3], lfe[3], dens[3], quant[3];
  int model;                /* 1: a rate or a noise source is given (else ideal, continuous) */
  double delay;             /* latency, s: the sample at t measures the ideal reading at t - delay */
  /* state */
  long k;                   /* index of the last sample taken, -1: none */
  double beta[3], gm[3], lph[3]; /* random-walk bias, Gauss-Markov bias, LFE phase */
  double held[4];           /* the measurement held (zero-order hold) */
  double *rbt, *rby;        /* delay > 0: ring of the ideal readings (rby: rbcap x nout) at the steps' times rbt */
  size_t rbcap, rbn, rb0;   /* its capacity, count and oldest entry */
} sim_sensor;

/* A telescope's line of sight and its fast steering mirror (sim_optics.c, docs/simulator.md
 * section 11). The element mounts are the distinct ports of titop_optics_los_gain, in its
 * column order. */
typedef struct sim_optics {
  size_t nport, frame;        /* mounting ports; the slot of the frame's (T's) port */
  size_t link[TITOP_OPTICS_NELEM];
  double pt[3 * TITOP_OPTICS_NELEM];  /* each port's point in its link's coordinates */
  double *phi[TITOP_OPTICS_NELEM];    /* a port on a modal link: its mode shapes, 6 x nm (NULL: none) */
  double rot[9 * TITOP_OPTICS_NELEM]; /* port frame -> T at the nominal geometry (spec_optics) */
  double cpt[3 * TITOP_OPTICS_NELEM]; /* the port's point in T */
  double K[60], G[4];         /* LOS per port motion (2 x 6 nport) and per FSM angle (2 x 2) */
  double A0[9];               /* the pointing reference: T -> inertial (titop_sim_set_pointing) */
  double A0r[9];              /* T -> root at rest (the reference with the root at the identity) */
  size_t in0, y0;             /* the inputs <name>.fsm_tip, fsm_tilt; the outputs <name>.thx, thy */
  size_t x0;                  /* the FSM states [tip tilt dtip dtilt] (SIZE_MAX: a static FSM) */
  double wn, zeta, range[2];  /* FSM natural frequency (rad/s), damping, angle limits (rad) */
} sim_optics;

/* A fine guidance sensor on a telescope (sim_optics.c): exposure and field of view, and the
 * exposure in progress (the trapezoidal integral of the LOS over the step grid). */
typedef struct sim_fgs {
  size_t sens, tel;           /* its record in sens; the telescope */
  double texp, fov;           /* exposure (s; 0: the sample period), half-width of the field (rad; 0: unlimited) */
  double acc[2], span, tprev, lprev[2];
  int have, inval;            /* a previous grid value exists; the LOS left the field */
  double last[2];             /* the last valid measurement (held while invalid) */
} sim_fgs;

struct titop_sim {
  /* model */
  size_t nlink, nlcap;
  sim_link *links;
  size_t ndof, ndcap; /* non-root dofs */
  sim_dof *dofs;
  size_t niso, nicap;
  sim_iso *isos;
  size_t nin, nincap;
  sim_input *inputs;
  size_t nout, noutcap;
  sim_output *outputs;
  char **xnames, **unames, **ynames;
  size_t nx, n; /* states; generalised speeds (6 + ndof) */
  char *root_name;
  /* state */
  double t, *x, *u;
  size_t kstep; /* steps since the last set_state */
  double t0;
  long last_ctl, last_rec;
  /* settings */
  titop_sim_method method;
  double step, rtol, atol, rec_dt;
  double wmax; /* the fastest mode of the linearised model at the first RK4 run (rad/s), < 0: not yet */
  titop_sim_controller_fn ctl;
  void *ctl_user;
  double ctl_period;
  /* non-ideal effects (sim_env.c, sim_wheel.c, sim_thr.c, sim_sensor.c) */
  unsigned effects;          /* TITOP_SIM_EFFECT_* enabled */
  size_t nwheel, nthr, nsens, nsens_out; /* nsens_out: the sensor outputs come first */
  sim_wheel *wheels;
  sim_thr *thrs;
  sim_sensor *sens;
  size_t nsadm;
  sim_sadm *sadms;
  size_t nopt, nfgs, nfsm;   /* telescopes (spec order), FGS on them, telescopes with FSM states */
  sim_optics *opt;
  sim_fgs *fgs;
  double pwm_period, pwm_quantum, pwm_tau; /* s; 0: the controller period / none / ideal edges */
  long last_pwm;
  int thr_jump;              /* a delayed thruster's command or schedule changed at this step (CVODE restarts) */
  uint64_t seed;
  int gg, srp;               /* the spec's environment */
  double orb_n, orb_inc, orb_raan, srp_area, srp_cr, srp_cp[3], sun[3];
  double fenv[6];            /* the environment's wrench on the root (root coordinates, at its origin) */
  int wheel_dist;            /* the wheels' harmonic wrenches fh act (sim__wheel_disturbance) */
  double *ueff;              /* the commands as applied (saturated, modulated) */
  double *xs;                /* the state at the start of a step split by events (restored on failure) */
  int linearizing;           /* titop_sim_linearize: a modulated thruster acts by its mean thrust u */
  double seg_mid;            /* midpoint of the run's current sub-step (NaN outside a run: sim_thr.c) */
  /* workspaces */
  double *M, *rhs, *tau, *acc, *k1, *k2, *k3, *k4, *xt, *y;
  size_t *lend;   /* per link: one past the last index of its subtree (links are in depth-first order) */
  unsigned char *desc; /* workspace: link in the subtree of the current mass-matrix column */
  size_t *lam;    /* per dof: its parent in the mass matrix's dof tree (sim__dof_tree), SIZE_MAX: none */
  /* histories */
  size_t nsamp, scap;
  double *ht, *hx, *hu, *hy;
  void *cv; /* CVODE state (sim_cvode.c) */
  /* TITOP_SIM_EXPRK4 (sim_exp.c): L (m x m, m = nx - 7), the 6 ETDRK4 matrices (m x m) and the pose's 6
   * row blocks (6 x m) for the step xh (0: to compute), the same for a shorter sub-step, workspaces;
   * xt0 the time L was taken at */
  double *xl, *xe, *xe1, *xw, *xv, xh, xt0;
};

/* sim_model.c */
titop_status sim__build(titop_sim *s, const titop_spec *spec, size_t n, const char *const *names,
                        const double *values);

/* sim_dyn.c */
titop_status sim__deriv(titop_sim *s, double t, const double *x, const double *u, double *dx);
void sim__kinematics(titop_sim *s, double t, const double *x);
void sim__invariants(titop_sim *s, double t, const double *x, double inv[8]);
void sim__outputs(titop_sim *s, double t, const double *x, double *y);
void sim__quat_dcm(const double q[4], double a[9]);
int sim__dof_tree(const titop_sim *s, size_t *lam, size_t *lastd);

/* sim_env.c */
titop_status sim__env_build(titop_sim *s, const titop_spec *spec);
void sim__composite(const titop_sim *s, double *mass, double G[3], double J[9]); /* inertial, kinematics current */
void sim__env_wrench(titop_sim *s, double t, const double *x, double f[6]);

/* sim_wheel.c */
titop_status sim__wheel_add(titop_sim *s, const titop_spec *spec, size_t body, size_t rotor, size_t dof, double mass);
void sim__wheel_effects(titop_sim *s);
double sim__wheel_torque(const titop_sim *s, const sim_wheel *w, double u, double phi, double omega);
int sim__wheel_disturbance(titop_sim *s, const double *x);
void sim__wheel_free(titop_sim *s);

/* sim_thr.c */
titop_status sim__thr_build(titop_sim *s, const titop_spec *spec);
void sim__thr_schedule(titop_sim *s, double t, double period);
double sim__thr_force(const titop_sim *s, const sim_thr *th, double t, double u);
double sim__thr_next_edge(const titop_sim *s, double t0, double t1);
void sim__thr_effects(titop_sim *s);
titop_status sim__thr_prepare(titop_sim *s);
int sim__thr_delay_step(titop_sim *s, double t, double period, int start);
void sim__thr_free(titop_sim *s);

/* sim_sadm.c */
titop_status sim__sadm_add(titop_sim *s, const titop_spec *spec, size_t body, size_t dof);
double sim__sadm_torque(const titop_sim *s, const sim_sadm *a, double t);
void sim__sadm_free(titop_sim *s);

/* sim_sensor.c */
titop_status sim__sensor_build(titop_sim *s, const titop_spec *spec);
void sim__sensor_reset(titop_sim *s);
titop_status sim__sensor_prepare(titop_sim *s);
void sim__sensor_free(titop_sim *s);
int sim__sensor_due(const titop_sim *s, double t);
void sim__sensor_sample(titop_sim *s, double t, const double *yideal);
void sim__sensor_apply(const titop_sim *s, double *y);
/* Correlation time of the gyros' bias-instability Gauss-Markov process, s (the spec gives its
 * level only; a flicker floor over the usual 100-1000 s Allan plateau). */
#define SIM_TAU_BIAS 300.0
/* The measurement model of the sensor that produces output `out` and its sample period (1/rate,
 * or the step) in *period, for the mission's frequency-domain budget (mission_budget.c); NULL
 * when out is no modelled sensor's output or the sensor effects are off. */
const sim_sensor *sim__sensor_at(const titop_sim *s, size_t out, double *period);

/* sim_optics.c (docs/simulator.md section 11) */
/* Telescope k of the spec, its mounting ports at (link, pt) with their mode shapes (taken over,
 * also on failure) in titop_optics_los_gain's order: K, G, the FSM's fsm_dynamics (the states
 * are placed by make_names). */
titop_status sim__optics_add(titop_sim *s, const titop_spec *spec, size_t k, const size_t *link, const double *pt,
                             double *const *phi);
void sim__optics_free(titop_sim *s);
/* The pointing reference A0 of every telescope, from the state at creation. */
void sim__optics_reference(titop_sim *s);
/* th (2 per telescope) = (11.2) at (t, x, u): the kinematics, then every LOS. */
void sim__optics_eval(titop_sim *s, double t, const double *x, const double *u, double *th);
/* The LOS and ideal FGS outputs of y, the kinematics at x current, the held commands. */
void sim__optics_outputs(titop_sim *s, const double *x, double *y);
/* The FSM states' derivatives (11.3) with the stops. */
void sim__optics_deriv(const titop_sim *s, const double *x, const double *u, double *dx);
/* Puts an FSM angle past its stop on it, its outward rate removed; 1 when the state changed. */
int sim__optics_stop(const titop_sim *s, double *x);
/* The FGS records (fov, exposure) of the sensors on telescopes; their exposures reset. */
titop_status sim__fgs_build(titop_sim *s, const titop_spec *spec);
void sim__fgs_reset(titop_sim *s);
/* At every grid time of a run: the exposures in progress integrate the LOS. */
void sim__fgs_expose(titop_sim *s);
/* The FGS sample of sensor se: the exposure mean (yi, the LOS now, before any exposure), bias and
 * NEA (ne: the standard normal deviates of its stream), validity; into held[0..2]. */
void sim__fgs_sample(titop_sim *s, const sim_sensor *se, const double *yi, const double ne[2], double held[3]);
/* sim_run.c: the state x (nx) at t is finite, else TITOP_E_NONFINITE naming the state */
titop_status sim__check_state(const titop_sim *s, const double *x, double t);

/* sim_exp.c: one ETDRK4 step of length h from (t, s->x), commands held; forget L (the next step
 * linearises again); release the matrices */
titop_status sim__exp_step(titop_sim *s, double t, double h);
void sim__exp_reset(titop_sim *s);
void sim__exp_free(titop_sim *s);

/* sim_cvode.c */
titop_status sim__cvode_advance(titop_sim *s, double tout, int reinit);
void sim__cvode_free(titop_sim *s);

/* Rodrigues: the rotation about the unit axis e by the angle a (column-major) (sim_dyn.c). */
void sim__rot_axis(const double e[3], double a, double r[9]);
/* The JSON object named `name` in the spec's array `list` ("sensors", "thrusters") and its
 * index, NULL when absent (sim_sensor.c). */
const cJSON *sim__spec_item(const titop_spec *spec, const char *list, const char *name, size_t *index);

#endif
