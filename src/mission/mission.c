/* mission.c -- the mission runner (titop/mission.h, docs/mission.md sections 5-7): the
 * simulation, the guidance, the mode manager and the controllers of each phase, flown over the
 * scenario's timeline, then every requirement judged on the true errors.
 *
 * The mission is the simulator's controller (titop_sim_set_controller at the controllers' rate):
 * at each call it appends its channels to the outputs (guidance, phase), lets the mode manager
 * judge the measured errors, calls the phase's law (or the user's library, which sees the same
 * channels), and records its own history (true and measured errors). */
#define _GNU_SOURCE
#include <fnmatch.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "io/spec_internal.h"
#include "mission_internal.h"
#include "sim/sim_plugin.h"
#include "titop/channels.h"
#include "titop/mission.h"

/* Algorithmic constants */
#define HIST_GROW 4096     /* history samples added at a time */
#define PROGRESS_CHUNKS 100 /* the timeline is flown in about this many pieces (progress reports) */

static const char *const CHAN[TITOP_MISSION_NCHAN] = {
    "mission.qref0", "mission.qref1",  "mission.qref2",  "mission.qref3",  "mission.wref_x", "mission.wref_y",
    "mission.wref_z", "mission.aref_x", "mission.aref_y", "mission.aref_z", "mission.phase", "att.x",
    "att.y",         "att.z",          "los.x",          "los.y",          "att_meas.x",     "att_meas.y",
    "att_meas.z",    "los_meas.x",     "los_meas.y",     "los_meas.valid"};

struct titop_mission {
  const titop_scenario *sc;
  titop_sim *sim;
  titop_mode_manager *mm;
  titop_sim_plugin *plugin;
  size_t nx, nu, ny, nph;
  double ts, step, duration;
  const char **ext;        /* the controllers' output names: the simulator's, then CHAN[0..NREF) */
  const char **inames;
  double *yext;
  ctl_design design;
  ctl_law *laws;
  ctl_baseline base;
  unsigned char *acts;     /* nph x nu: command k is an actuator of phase p */
  unsigned char *used;     /* nu: an actuator of some phase */
  double axis[3], angle, omega, q0[4], qt[4]; /* the slew, the initial and the target attitudes */
  size_t yq_true, ylos_true;   /* truth outputs: the root's quaternion, LOS.thx (SIZE_MAX: none) */
  size_t yq_meas, ylos_meas, ylos_valid; /* the measured errors' sensors */
  double qmount_meas[4];
  double *hist;
  size_t nh, hcap;
  titop_mission_progress_fn progress;
  void *progress_user;
  int ran;
  titop_status run_status;
  size_t nset;                 /* the parameter values the mission was created at (copies) */
  char **pnames;
  double *pvals;
  titop_mission_result *res;
  double *pstart, *pend;
  double science;
};

/* The guidance at t: theta = theta_f (1 - (1 + w t) e^{-w t}) about the slew axis (critically
 * damped second-order reference, docs/mission.md 5.1), its rate and acceleration. */
static void guidance(const titop_mission *m, double t, double *r) {
  double w = m->omega, e = exp(-w * t), th = m->angle, thd = 0.0, thdd = 0.0;
  if (w > 0.0) {
    th = m->angle * (1.0 - (1.0 + w * t) * e);
    thd = m->angle * w * w * t * e;
    thdd = m->angle * w * w * (1.0 - w * t) * e;
  }
  double dq[4] = {cos(0.5 * th), sin(0.5 * th) * m->axis[0], sin(0.5 * th) * m->axis[1], sin(0.5 * th) * m->axis[2]};
  ctl__qmul(m->q0, dq, r + TITOP_MISSION_QREF);
  for (int a = 0; a < 3; a++) {
    r[TITOP_MISSION_WREF + a] = thd * m->axis[a];
    r[TITOP_MISSION_AREF + a] = thdd * m->axis[a];
  }
}

static titop_status hist_push(titop_mission *m, double t, const double *ch) {
  size_t nrow = 1 + TITOP_MISSION_NCHAN;
  if (m->nh == m->hcap) {
    double *p = realloc(m->hist, (m->hcap + HIST_GROW) * nrow * sizeof *p);
    if (!p) return titop__err_set(TITOP_E_NOMEM, "titop_mission_run", "history of %zu samples", m->hcap);
    m->hist = p;
    m->hcap += HIST_GROW;
  }
  double *row = m->hist + nrow * m->nh++;
  row[0] = t;
  memcpy(row + 1, ch, TITOP_MISSION_NCHAN * sizeof *ch);
  return TITOP_OK;
}

/* The simulator's controller: guidance, measured errors, mode manager, the phase's law, history. */
static titop_status on_control(void *user, double t, size_t ny, const double *y, size_t nu, double *u) {
  titop_mission *m = user;
  double *ch = m->yext + ny; /* the mission channels follow the outputs */
  titop_status st;
  memcpy(m->yext, y, ny * sizeof *y);
  guidance(m, t, ch);
  double nanv = NAN;
  for (int i = TITOP_MISSION_NREF; i < TITOP_MISSION_NCHAN; i++) ch[i] = nanv;
  ctl__qerr(ch + TITOP_MISSION_QREF, y + m->yq_true, ch + TITOP_MISSION_ATT);
  if (m->ylos_true != SIZE_MAX) ch[TITOP_MISSION_LOS] = y[m->ylos_true], ch[TITOP_MISSION_LOS + 1] = y[m->ylos_true + 1];
  if (m->yq_meas != SIZE_MAX) {
    double mi[4] = {m->qmount_meas[0], -m->qmount_meas[1], -m->qmount_meas[2], -m->qmount_meas[3]}, qb[4];
    ctl__qmul(y + m->yq_meas, mi, qb);
    ctl__qerr(ch + TITOP_MISSION_QREF, qb, ch + TITOP_MISSION_MATT);
  }
  int los_ok = m->ylos_meas != SIZE_MAX && (m->ylos_valid == SIZE_MAX || y[m->ylos_valid] > 0.5);
  ch[TITOP_MISSION_MLOS] = los_ok ? y[m->ylos_meas] : 0.0;
  ch[TITOP_MISSION_MLOS + 1] = los_ok ? y[m->ylos_meas + 1] : 0.0;
  ch[TITOP_MISSION_MLOSV] = los_ok;
  size_t ph;
  st = titop_mode_manager_step(m->mm, t, m->yq_meas != SIZE_MAX ? ch + TITOP_MISSION_MATT : NULL,
                               los_ok ? ch + TITOP_MISSION_MLOS : NULL, &ph, NULL);
  if (st < 0) return st;
  ch[TITOP_MISSION_PHASE] = (double)ph;
  if (m->laws[ph].ylos != SIZE_MAX) { /* a phase on a LOS sensor points at its star: the target itself */
    memcpy(ch + TITOP_MISSION_QREF, m->qt, sizeof m->qt);
    for (int a = 0; a < 3; a++) ch[TITOP_MISSION_WREF + a] = ch[TITOP_MISSION_AREF + a] = 0.0;
    ctl__qerr(ch + TITOP_MISSION_QREF, y + m->yq_true, ch + TITOP_MISSION_ATT);
  }
  if (m->plugin) {
    st = titop__plugin_call(m->plugin, t, m->yext, u);
  } else {
    for (size_t k = 0; k < nu; k++)
      if (m->used[k] && !m->acts[ph * nu + k]) u[k] = 0.0; /* another phase's actuator: off */
    st = ctl__baseline_step(&m->base, ph, t, m->yext, u);
  }
  if (st < 0) return st;
  return hist_push(m, t, ch);
}

/* ---- construction ------------------------------------------------------------------------- */

static const cJSON *named(const cJSON *arr, const char *name) {
  const cJSON *it;
  cJSON_ArrayForEach(it, arr) {
    const cJSON *n = spec__field(it, "name");
    if (cJSON_IsString(n) && strcmp(n->valuestring, name) == 0) return it;
  }
  return NULL;
}

/* The limits the laws respect: wheel torque_max, thruster thrust_max (0: none). */
static titop_status limits(titop_mission *m, const titop_spec *spec) {
  ctl_design *d = &m->design;
  spec_path p;
  titop_status st;
  for (size_t i = 0; i < d->nw; i++) {
    const char *nm = m->inames[d->wu[i]];
    char body[TITOP_CHANNEL_NAME_MAX];
    snprintf(body, sizeof body, "%.*s", (int)(strlen(nm) - 3), nm);
    const cJSON *b = named(spec__field(spec->root, "bodies"), body);
    spec__path_init(&p, "bodies");
    spec__path_key(&p, body);
    if (b && (st = spec__num_field(spec, b, "torque_max", 0.0, &p, &d->wtmax[i])) < 0) return st;
  }
  for (size_t j = 0; j < d->nt; j++) {
    const cJSON *b = named(spec__field(spec->root, "thrusters"), m->inames[d->tu[j]]);
    spec__path_init(&p, "thrusters");
    spec__path_key(&p, m->inames[d->tu[j]]);
    double mib = 0.0, ton = 0.0;
    if (b && ((st = spec__num_field(spec, b, "thrust_max", 0.0, &p, &d->tmax[j])) < 0 ||
              (st = spec__num_field(spec, b, "min_impulse_bit", 0.0, &p, &mib)) < 0 ||
              (st = spec__num_field(spec, b, "min_on_time", 0.0, &p, &ton)) < 0))
      return st;
    d->tmib[j] = d->tmax[j] > 0.0 ? fmax(mib, d->tmax[j] * ton) : 0.0;
  }
  return TITOP_OK;
}

/* Phase i's law from simulation.controllers.<controller> and the scenario's sensors/actuators. */
static titop_status make_law(titop_mission *m, const titop_spec *spec, size_t i, double *rate) {
  titop_scenario_phase ph;
  titop_status st = titop_scenario_get_phase(m->sc, i, &ph);
  if (st < 0) return st;
  ctl_law *l = &m->laws[i];
  const char *cname = ph.controller ? ph.controller : ph.name;
  const cJSON *ctls = spec__field(spec__field(spec->root, "simulation"), "controllers");
  const cJSON *c = ctls ? spec__field(ctls, cname) : NULL;
  spec_path p;
  spec__path_init(&p, "simulation.controllers");
  spec__path_key(&p, cname);
  if (!c)
    return titop__err_set(TITOP_E_UNKNOWN_NAME, "titop_mission_new",
                          "phase '%s': controller '%s' is not in the spec's simulation.controllers", ph.name, cname);
  const cJSON *type = spec__field(c, "type");
  if (type && (!cJSON_IsString(type) || strcmp(type->valuestring, "pid") != 0))
    return spec__fail(spec, &p, TITOP_E_SPEC, "type: the baseline laws are \"pid\" (a user law: --controller)");
  l->name = cname;
  if ((st = spec__num_field(spec, c, "rate", 0.0, &p, rate)) < 0 ||
      (st = spec__num_field(spec, c, "bandwidth", 0.0, &p, &l->wc)) < 0 ||
      (st = spec__num_field(spec, c, "damping", 0.7, &p, &l->zeta)) < 0 ||
      (st = spec__num_field(spec, c, "integrator_time", 0.0, &p, &l->ti)) < 0 ||
      (st = spec__num_field(spec, c, "rolloff", 0.0, &p, &l->rolloff)) < 0 ||
      (st = spec__num_field(spec, c, "wheel_speed", 0.0, &p, &l->wbias)) < 0)
    return st;
  if (!(*rate > 0.0) || !(l->wc > 0.0) || !(l->zeta > 0.0) || l->ti < 0.0 || l->rolloff < 0.0 || l->wbias < 0.0)
    return spec__fail(spec, &p, TITOP_E_SPEC, "rate, bandwidth and damping must be > 0, integrator_time, "
                                              "rolloff and wheel_speed >= 0");
  const cJSON *n = spec__field(c, "notches"), *it;
  cJSON_ArrayForEach(it, n) {
    if (l->nnotch == CTL_MAXNOTCH) return spec__fail(spec, &p, TITOP_E_SPEC, "notches: at most %d", CTL_MAXNOTCH);
    spec_path q = p;
    spec__path_key(&q, "notches");
    spec__path_index(&q, l->nnotch);
    if ((st = spec__num(spec, it, &q, &l->notch[l->nnotch])) < 0) return st;
    if (!(l->notch[l->nnotch] > 0.0)) return spec__fail(spec, &q, TITOP_E_SPEC, "a notch frequency must be > 0");
    l->nnotch++;
  }
  const cJSON *g = spec__field(c, "gains");
  l->wfsm = l->wfsmi = 0.0; /* gains[0]: the FSM loop bandwidth, gains[1]: its PI zero (rad/s) */
  for (int k = 0; k < 2 && k < cJSON_GetArraySize(g); k++) {
    spec_path q = p;
    spec__path_key(&q, "gains");
    spec__path_index(&q, (size_t)k);
    if ((st = spec__num(spec, cJSON_GetArrayItem(g, k), &q, k ? &l->wfsmi : &l->wfsm)) < 0) return st;
    if ((k ? l->wfsmi : l->wfsm) < 0.0) return spec__fail(spec, &q, TITOP_E_SPEC, "an FSM gain must be >= 0");
  }
  /* sensors: an attitude quaternion (<s>.q0), a rate (<s>.wx), a line of sight (<s>.thx, <s>.valid) */
  l->yq = l->yw = l->ylos = l->ylosv = SIZE_MAX;
  for (size_t k = 0; k < ph.nsensors; k++) {
    char buf[TITOP_CHANNEL_NAME_MAX];
    size_t idx;
    int found = 0;
    snprintf(buf, sizeof buf, "%s.q0", ph.sensors[k]);
    if (titop_sim_find(m->sim, TITOP_CHAN_OUTPUT, buf, &idx) == TITOP_OK && l->yq == SIZE_MAX) {
      l->yq = idx, found = 1;
      if ((st = mission__mount(m->sim, idx, l->qmount)) < 0) return st;
    }
    snprintf(buf, sizeof buf, "%s.wx", ph.sensors[k]);
    if (titop_sim_find(m->sim, TITOP_CHAN_OUTPUT, buf, &idx) == TITOP_OK && l->yw == SIZE_MAX) l->yw = idx, found = 1;
    snprintf(buf, sizeof buf, "%s.thx", ph.sensors[k]);
    if (titop_sim_find(m->sim, TITOP_CHAN_OUTPUT, buf, &idx) == TITOP_OK && l->ylos == SIZE_MAX) {
      l->ylos = idx, found = 1;
      snprintf(buf, sizeof buf, "%s.valid", ph.sensors[k]);
      if (titop_sim_find(m->sim, TITOP_CHAN_OUTPUT, buf, &idx) == TITOP_OK) l->ylosv = idx;
    }
    if (!found) {
      snprintf(buf, sizeof buf, "%s.", ph.sensors[k]);
      for (size_t j = 0; j < m->ny && !found; j++) found = strncmp(m->ext[j], buf, strlen(buf)) == 0;
      if (!found)
        return titop__err_set(TITOP_E_UNKNOWN_NAME, "titop_mission_new", "phase '%s': sensor '%s' has no output",
                              ph.name, ph.sensors[k]);
    }
  }
  if (l->yw == SIZE_MAX || (l->yq == SIZE_MAX && l->ylos == SIZE_MAX))
    return titop__err_set(TITOP_E_SPEC, "titop_mission_new",
                          "phase '%s': the baseline law needs a rate sensor (gyro) and an attitude sensor (star "
                          "tracker or FGS) among its sensors", ph.name);
  /* actuators: glob patterns over the commands */
  for (size_t k = 0; k < ph.nactuators; k++) {
    int hit = 0;
    for (size_t j = 0; j < m->nu; j++)
      if (fnmatch(ph.actuators[k], m->inames[j], 0) == 0) m->acts[i * m->nu + j] = m->used[j] = 1, hit = 1;
    if (!hit)
      return titop__err_set(TITOP_E_UNKNOWN_NAME, "titop_mission_new", "phase '%s': actuators '%s' match no command",
                            ph.name, ph.actuators[k]);
  }
  const ctl_design *d = &m->design;
  for (size_t j = 0; j < d->nw; j++) l->use_wheels |= m->acts[i * m->nu + d->wu[j]];
  for (size_t j = 0; j < d->nt; j++) l->use_thr |= m->acts[i * m->nu + d->tu[j]];
  for (size_t j = 0; j < d->nf; j++) l->use_fsm |= m->acts[i * m->nu + d->fu[j]];
  if (l->use_wheels && d->nw < 3)
    return titop__err_set(TITOP_E_SPEC, "titop_mission_new", "phase '%s': %zu wheels cannot give 3-axis torques",
                          ph.name, d->nw);
  if (l->use_wheels && l->wbias > 0.0 && d->nw != 4) /* the null vector is the 4-wheel one (mission_design.c) */
    return spec__fail(spec, &p, TITOP_E_SPEC, "wheel_speed: the null-space loop needs 4 wheels, the spacecraft has %zu",
                      d->nw);
  for (size_t j = 0; j < d->nw && l->use_wheels && l->wbias > 0.0; j++)
    if (d->wy[j] == SIZE_MAX)
      return spec__fail(spec, &p, TITOP_E_SPEC, "wheel_speed: the null-space loop reads the wheel speeds, and wheel "
                                                "%zu has no tachometer", j + 1);
  return TITOP_OK;
}

void titop_mission_free(titop_mission *m) {
  if (!m) return;
  titop_sim_plugin_free(m->plugin);
  titop_sim_free(m->sim);
  titop_mode_manager_free(m->mm);
  free(m->ext);
  free(m->inames);
  free(m->yext);
  free(m->laws);
  free(m->acts);
  free(m->used);
  free(m->hist);
  free(m->res);
  free(m->pstart);
  free(m->pend);
  for (size_t i = 0; i < m->nset; i++) free(m->pnames[i]);
  free(m->pnames);
  free(m->pvals);
  free(m);
}

/* The spacecraft the baseline laws are designed for (docs/mission.md 5.3): the given values of the
 * varying parameters (wheel speeds, array angles: known at run time), the uncertain ones at
 * their nominal (a controller is designed once, then flies every dispersed spacecraft). *out
 * NULL when no uncertain parameter is given: the flown spacecraft is the design's. */
static titop_status design_sim(const titop_spec *spec, size_t n, const char *const *names, const double *values,
                               titop_sim **out) {
  titop_status st = TITOP_OK;
  const char **dn = NULL;
  double *dv = NULL;
  size_t nd = 0, np = titop_spec_nparams(spec);
  *out = NULL;
  TITOP_TRY(titop__calloc(n + 1, sizeof *dn, &dn));
  TITOP_TRY(titop__calloc(n + 1, sizeof *dv, &dv));
  for (size_t i = 0; i < n; i++) {
    int varying = 0;
    for (size_t j = 0; j < np; j++) {
      titop_param p;
      if (titop_spec_get_param(spec, j, &p) == TITOP_OK && strcmp(p.name, names[i]) == 0)
        varying = p.kind == TITOP_PARAM_VARYING;
    }
    if (varying) dn[nd] = names[i], dv[nd++] = values[i];
  }
  if (nd < n) TITOP_TRY(titop_sim_new(spec, nd, dn, dv, out));
done:
  free(dn);
  free(dv);
  return st;
}

titop_status titop_mission_new(const titop_spec *spec, const titop_scenario *sc, size_t n, const char *const *names,
                               const double *values, titop_mission **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!spec || !sc) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", spec ? "sc" : "spec");
  titop_status st = TITOP_OK;
  titop_mission *m = NULL;
  unsigned char *is_thr = NULL;
  titop_sim *dsim = NULL;
  double rate = 0.0;
  TITOP_TRY(titop__calloc(1, sizeof *m, &m));
  m->sc = sc;
  m->nph = titop_scenario_nphases(sc);
  m->duration = titop_scenario_duration(sc);
  TITOP_TRY(titop_scenario_slew(sc, m->axis, &m->angle, &m->omega));
  TITOP_TRY(titop_sim_new(spec, n, names, values, &m->sim));
  TITOP_TRY(titop__calloc(n + 1, sizeof *m->pnames, &m->pnames));
  TITOP_TRY(titop__calloc(n + 1, sizeof *m->pvals, &m->pvals));
  for (; m->nset < n; m->nset++) {
    TITOP_TRY(titop__strdup(names[m->nset], &m->pnames[m->nset]));
    m->pvals[m->nset] = values[m->nset];
  }
  TITOP_TRY(titop_sim_dims(m->sim, &m->nx, &m->nu, &m->ny));
  TITOP_TRY(titop_sim_get_method(m->sim, NULL, &m->step, NULL, NULL));
  TITOP_TRY(titop__calloc(m->ny + TITOP_MISSION_NREF, sizeof *m->ext, &m->ext));
  TITOP_TRY(titop__calloc(m->nu + 1, sizeof *m->inames, &m->inames));
  TITOP_TRY(titop__calloc(m->ny + TITOP_MISSION_NCHAN, sizeof *m->yext, &m->yext));
  for (size_t i = 0; i < m->ny; i++) m->ext[i] = titop_sim_get_name(m->sim, TITOP_CHAN_OUTPUT, i);
  for (size_t i = 0; i < TITOP_MISSION_NREF; i++) m->ext[m->ny + i] = CHAN[i];
  for (size_t i = 0; i < m->nu; i++) m->inames[i] = titop_sim_get_name(m->sim, TITOP_CHAN_INPUT, i);
  /* the initial attitude and the truth channels */
  {
    double *x = NULL;
    TITOP_TRY(titop__calloc(m->nx, sizeof *x, &x));
    st = titop_sim_get_state(m->sim, m->nx, x);
    memcpy(m->q0, x + 3, sizeof m->q0);
    free(x);
    double h = 0.5 * m->angle, dq[4] = {cos(h), sin(h) * m->axis[0], sin(h) * m->axis[1], sin(h) * m->axis[2]};
    ctl__qmul(m->q0, dq, m->qt);
    if (st < 0) goto done;
    const char *s0 = titop_sim_get_name(m->sim, TITOP_CHAN_STATE, 0); /* "<root>.x" */
    char buf[TITOP_CHANNEL_NAME_MAX];
    snprintf(buf, sizeof buf, "%.*s.q0", (int)(strlen(s0) - 2), s0);
    TITOP_TRY(titop_sim_find(m->sim, TITOP_CHAN_OUTPUT, buf, &m->yq_true));
    if (titop_sim_find(m->sim, TITOP_CHAN_OUTPUT, "LOS.thx", &m->ylos_true) < 0) m->ylos_true = SIZE_MAX;
    TITOP_TRY(titop_sim_set_pointing(m->sim, m->qt)); /* the LOS and the FGS against the target */
  }
  /* the design */
  TITOP_TRY(titop__calloc(m->nu + 1, sizeof *is_thr, &is_thr));
  {
    const cJSON *it;
    cJSON_ArrayForEach(it, spec__field(spec->root, "thrusters")) {
      const cJSON *nm = spec__field(it, "name");
      size_t k;
      if (cJSON_IsString(nm) && titop_sim_find(m->sim, TITOP_CHAN_INPUT, nm->valuestring, &k) == TITOP_OK) is_thr[k] = 1;
    }
  }
  titop__err_reset();
  TITOP_TRY(design_sim(spec, n, names, values, &dsim));
  TITOP_TRY(mission__design(dsim ? dsim : m->sim, is_thr, &m->design));
  TITOP_TRY(limits(m, spec));
  /* the laws, one rate */
  TITOP_TRY(titop__calloc(m->nph, sizeof *m->laws, &m->laws));
  TITOP_TRY(titop__calloc(m->nph * m->nu + 1, 1, &m->acts));
  TITOP_TRY(titop__calloc(m->nu + 1, 1, &m->used));
  m->yq_meas = m->ylos_meas = m->ylos_valid = SIZE_MAX;
  for (size_t i = 0; i < m->nph; i++) {
    double r;
    TITOP_TRY(make_law(m, spec, i, &r));
    if (i > 0 && fabs(r - rate) > 1e-12 * rate)
      TITOP_GOTO(TITOP_E_SPEC, "phase %zu: controller '%s' runs at %g Hz, the first phase's at %g Hz (one rate)", i,
                 m->laws[i].name, r, rate);
    rate = r;
    if (m->yq_meas == SIZE_MAX && m->laws[i].yq != SIZE_MAX) {
      m->yq_meas = m->laws[i].yq;
      memcpy(m->qmount_meas, m->laws[i].qmount, sizeof m->qmount_meas);
    }
    if (m->ylos_meas == SIZE_MAX && m->laws[i].ylos != SIZE_MAX) m->ylos_meas = m->laws[i].ylos, m->ylos_valid = m->laws[i].ylosv;
  }
  m->ts = 1.0 / rate;
  for (size_t i = 0; i < m->nph; i++) {
    m->laws[i].ts = m->ts;
    ctl__law_init(&m->laws[i]);
  }
  m->base.d = &m->design;
  m->base.nlaw = m->nph;
  m->base.law = m->laws;
  m->base.yref = m->ny;
  TITOP_TRY(titop_mode_manager_new(sc, m->ts, &m->mm));
  TITOP_TRY(titop_sim_set_record_interval(m->sim, m->ts));
  TITOP_TRY(titop_sim_set_controller(m->sim, on_control, m, rate));
  *out = m;
  m = NULL;
done:
  free(is_thr);
  titop_sim_free(dsim);
  titop_mission_free(m);
  return st;
}

/* ---- configuration and run ----------------------------------------------------------------- */

titop_status titop_mission_set_controller(titop_mission *m, const char *path, const char *args) {
  TITOP_ENTER();
  if (!m || !path) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", m ? "path" : "m");
  if (m->ran) TITOP_FAIL(TITOP_E_MISUSE, "the mission has run");
  titop_sim_plugin *p = NULL;
  titop_status st = titop__plugin_open(path, args, m->step, m->ny + TITOP_MISSION_NREF, m->ext, m->nu, m->inames, &p);
  if (st < 0) return st;
  double rate;
  titop_sim_plugin_get(p, &rate, NULL, NULL);
  titop_mode_manager *mm = NULL;
  if ((st = titop_mode_manager_new(m->sc, 1.0 / rate, &mm)) < 0 ||
      (st = titop_sim_set_record_interval(m->sim, 1.0 / rate)) < 0 ||
      (st = titop_sim_set_controller(m->sim, on_control, m, rate)) < 0) {
    titop_mode_manager_free(mm);
    titop_sim_plugin_free(p);
    titop_sim_set_record_interval(m->sim, m->ts);
    titop_sim_set_controller(m->sim, on_control, m, 1.0 / m->ts);
    return st;
  }
  titop_mode_manager_free(m->mm);
  titop_sim_plugin_free(m->plugin);
  m->mm = mm;
  m->plugin = p;
  m->ts = 1.0 / rate;
  return TITOP_OK;
}

titop_status titop_mission_set_progress(titop_mission *m, titop_mission_progress_fn fn, void *user) {
  TITOP_ENTER();
  if (!m) TITOP_FAIL(TITOP_E_NULL, "m is NULL");
  m->progress = fn;
  m->progress_user = user;
  return TITOP_OK;
}

titop_status titop_mission_set_method(titop_mission *m, titop_sim_method method, double step) {
  TITOP_ENTER();
  if (!m) TITOP_FAIL(TITOP_E_NULL, "m is NULL");
  if (m->ran) TITOP_FAIL(TITOP_E_MISUSE, "the mission has run");
  double old;
  titop_sim_method om;
  titop_status st = titop_sim_get_method(m->sim, &om, &old, NULL, NULL);
  if (st >= 0) st = titop_sim_set_method(m->sim, method, step, 1e-8, 1e-10);
  if (st >= 0) st = titop_sim_set_controller(m->sim, on_control, m, 1.0 / m->ts);
  if (st >= 0) st = titop_sim_set_record_interval(m->sim, m->ts);
  if (st < 0) { /* back to the previous grid, the error kept */
    titop_sim_set_method(m->sim, om, old, 1e-8, 1e-10);
    titop_sim_set_controller(m->sim, on_control, m, 1.0 / m->ts);
    titop_sim_set_record_interval(m->sim, m->ts);
    return st;
  }
  m->step = step;
  return TITOP_OK;
}

titop_status titop_mission_set_seed(titop_mission *m, uint64_t seed) {
  TITOP_ENTER();
  if (!m) TITOP_FAIL(TITOP_E_NULL, "m is NULL");
  return titop_sim_set_seed(m->sim, seed);
}

titop_status titop_mission_run(titop_mission *m) {
  TITOP_ENTER();
  if (!m) TITOP_FAIL(TITOP_E_NULL, "m is NULL");
  if (m->ran) TITOP_FAIL(TITOP_E_MISUSE, "the mission has run (create a new one)");
  m->ran = 1;
  titop_status st = TITOP_OK;
  /* the timeline ends on the controller grid: its last sample is t = duration */
  double nsteps = floor(m->duration / m->step + 0.5), per = floor(m->ts / m->step + 0.5);
  double chunk = fmax(per, ceil(nsteps / PROGRESS_CHUNKS / per) * per), done = 0.0;
  m->run_status = TITOP_OK;
  while (done < nsteps && m->run_status >= 0) { /* in whole controller periods, for the progress */
    double k = fmin(chunk, nsteps - done);
    m->run_status = titop_sim_run(m->sim, k * m->step);
    done += k;
    if (m->progress) m->progress(m->progress_user, titop_sim_time(m->sim), nsteps * m->step);
  }
  char why[1024] = ""; /* the failure's message: the evaluation below resets it */
  if (m->run_status < 0) snprintf(why, sizeof why, "%s", titop_errmsg());
  size_t np = m->nph, nr = titop_scenario_nreqs(m->sc);
  double tend;
  TITOP_TRY(titop__calloc(np, sizeof *m->pstart, &m->pstart));
  TITOP_TRY(titop__calloc(np, sizeof *m->pend, &m->pend));
  TITOP_TRY(titop__calloc(nr + 1, sizeof *m->res, &m->res));
  tend = m->nh ? m->hist[(1 + TITOP_MISSION_NCHAN) * (m->nh - 1)] : 0.0;
  for (size_t i = 0; i < np; i++) titop_mode_manager_phase_start(m->mm, i, &m->pstart[i]);
  for (size_t i = 0; i < np; i++) {
    m->pend[i] = NAN;
    if (isnan(m->pstart[i])) continue;
    m->pend[i] = i + 1 < np && !isnan(m->pstart[i + 1]) ? m->pstart[i + 1] : tend + m->ts;
  }
  for (size_t k = 0; k < nr; k++)
    TITOP_TRY(mission__eval_req(m->sc, k, m->hist, m->nh, 1 + TITOP_MISSION_NCHAN, m->ts, m->pstart, m->pend,
                                &m->res[k]));
  /* science time: the last phase after its requirements' latest start, if everything passes */
  m->science = 0.0;
  {
    size_t last = np - 1;
    int ok = !isnan(m->pstart[last]);
    double lat = 0.0;
    for (size_t k = 0; k < nr && ok; k++) {
      titop_scenario_req r;
      titop_scenario_get_req(m->sc, k, &r);
      ok = m->res[k].evaluated && m->res[k].pass;
      if (r.phase == last) lat = fmax(lat, r.start);
    }
    if (ok) m->science = fmax(0.0, m->pend[last] - m->pstart[last] - lat);
  }
  if (m->run_status < 0) return titop__err_set(m->run_status, "titop_mission_run", "%s", why);
done:
  return st;
}

/* ---- queries ---------------------------------------------------------------------------------- */

titop_sim *titop_mission_sim(const titop_mission *m) { return m ? m->sim : NULL; }

const char *titop_mission_channel(size_t i) { return i < TITOP_MISSION_NCHAN ? CHAN[i] : NULL; }

titop_status titop_mission_history(const titop_mission *m, const double **data, size_t *nrow, size_t *nsamples) {
  TITOP_ENTER();
  if (!m || !data || !nrow || !nsamples) TITOP_FAIL(TITOP_E_NULL, "an argument is NULL");
  *data = m->hist;
  *nrow = 1 + TITOP_MISSION_NCHAN;
  *nsamples = m->nh;
  return TITOP_OK;
}

titop_status titop_mission_get_design(const titop_mission *m, titop_mission_design *d) {
  TITOP_ENTER();
  if (!m || !d) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", m ? "d" : "m");
  const ctl_design *c = &m->design;
  memset(d, 0, sizeof *d);
  memcpy(d->J, c->J, sizeof d->J);
  d->nwheels = c->nw;
  memcpy(d->wheel_axis, c->wa, sizeof d->wheel_axis);
  memcpy(d->wheel_inertia, c->Iw, sizeof d->wheel_inertia);
  d->nthrusters = c->nt;
  for (size_t j = 0; j < c->nt; j++)
    for (int a = 0; a < 3; a++) d->thr_torque[3 * j + a] = c->tB[6 * j + a], d->thr_force[3 * j + a] = c->tB[6 * j + 3 + a];
  d->has_los = c->has_los;
  memcpy(d->los_gain, c->Glos, sizeof d->los_gain);
  d->has_fsm = c->nf == 2;
  memcpy(d->fsm_gain, c->Gfsm, sizeof d->fsm_gain);
  return TITOP_OK;
}

size_t titop_mission_nreqs(const titop_mission *m) { return m ? titop_scenario_nreqs(m->sc) : 0; }

titop_status titop_mission_get_result(const titop_mission *m, size_t i, titop_mission_result *r) {
  TITOP_ENTER();
  if (!m || !r) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", m ? "r" : "m");
  if (!m->res) TITOP_FAIL(TITOP_E_MISUSE, "the mission has not run");
  if (i >= titop_scenario_nreqs(m->sc)) TITOP_FAIL(TITOP_E_ARG, "requirement %zu of %zu", i, titop_scenario_nreqs(m->sc));
  *r = m->res[i];
  return TITOP_OK;
}

titop_status titop_mission_phase_time(const titop_mission *m, size_t i, double *t0, double *t1) {
  TITOP_ENTER();
  if (!m || !t0 || !t1) TITOP_FAIL(TITOP_E_NULL, "an argument is NULL");
  if (i >= m->nph) TITOP_FAIL(TITOP_E_ARG, "phase %zu of %zu", i, m->nph);
  *t0 = m->pstart ? m->pstart[i] : NAN;
  *t1 = m->pend ? m->pend[i] : NAN;
  return TITOP_OK;
}

double titop_mission_science_time(const titop_mission *m) { return m ? m->science : NAN; }

/* ---- for mission_margins.c ----------------------------------------------------------------- */

const ctl_design *mission__design_of(const titop_mission *m) { return &m->design; }
const titop_scenario *mission__scenario_of(const titop_mission *m) { return m->sc; }
const ctl_law *mission__law_of(const titop_mission *m, size_t phase) { return &m->laws[phase]; }
const char *mission__output_name(const titop_mission *m, size_t i) { return m->ext[i]; }
const char *mission__input_name(const titop_mission *m, size_t i) { return m->inames[i]; }
void mission__params_of(const titop_mission *m, size_t *n, const char *const **names, const double **values) {
  *n = m->nset;
  *names = (const char *const *)m->pnames;
  *values = m->pvals;
}
