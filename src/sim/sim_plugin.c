/* sim_plugin.c -- a user controller loaded from a shared library at run time (the C ABI of
 * titop/controller.h, docs/controller.md): dlopen, the three symbols, the name mapping between
 * the controller's sensors/actuators and the simulator's outputs/commands, and the trampoline
 * that titop_sim_set_controller calls (zero-order hold at the controller's rate).
 *
 * The plugin is a client of the simulator: it uses the public API (titop/sim.h) and reads only the
 * time grid (the step) from the private structure.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "titop/controller.h"
#include "sim_internal.h"
#include "titop/sim.h"
#include "sim_plugin.h"

struct titop_sim_plugin {
  void *dl;
  char *path, *label; /* the path given; its base name (messages) */
  char *args;
  titop_controller_step_fn step;
  titop_controller_free_fn fin;
  titop_controller_desc desc;
  int inited;
  size_t ny, nu;
  size_t *yi, *ui;    /* the simulator indices of the sensors and actuators */
  double *yb, *ub;    /* gathered sensors and actuators */
  const char **onames, **inames; /* the simulator's names handed to init */
};

static titop_status trampoline(void *user, double t, size_t ny, const double *y, size_t nu, double *u);

/* Index of each controller name among the host's (n = 0: all, in order). */
static titop_status map_names(size_t n, const char *const *names, size_t total, const char *const *host,
                              const char *what, const char *label, size_t *idx) {
  if (n == 0) {
    for (size_t i = 0; i < total; i++) idx[i] = i;
    return TITOP_OK;
  }
  for (size_t i = 0; i < n; i++) {
    if (!names[i]) return titop__err_set(TITOP_E_NULL, "titop_sim_plugin_new", "%s: %s[%zu] is NULL", label, what, i);
    size_t j = 0;
    while (j < total && strcmp(host[j], names[i]) != 0) j++;
    if (j == total)
      return titop__err_set(TITOP_E_UNKNOWN_NAME, "titop_sim_plugin_new",
                            "%s: %s[%zu] '%s' is not a%s of the simulation", label, what, i, names[i],
                            what[0] == 's' ? "n output" : " command");
    idx[i] = j;
  }
  return TITOP_OK;
}

titop_status titop__plugin_call(titop_sim_plugin *p, double t, const double *y, double *u) {
  for (size_t i = 0; i < p->ny; i++) p->yb[i] = y[p->yi[i]];
  for (size_t i = 0; i < p->nu; i++) p->ub[i] = u[p->ui[i]];
  p->desc.message[0] = '\0';
  int rc = p->step(t, p->ny, p->yb, p->nu, p->ub, p->desc.state);
  p->desc.message[TITOP_CONTROLLER_MESSAGE_CAP - 1] = '\0';
  if (rc != 0)
    return titop__err_set(TITOP_E_ARG, p->label, "titop_controller_step returned %d at t = %.9g%s%s", rc, t,
                          p->desc.message[0] ? ": " : "", p->desc.message);
  for (size_t i = 0; i < p->nu; i++)
    if (!isfinite(p->ub[i]))
      return titop__err_set(TITOP_E_NONFINITE, p->label, "titop_controller_step returned %g for '%s' at t = %.9g",
                            p->ub[i], p->inames[p->ui[i]], t);
  for (size_t i = 0; i < p->nu; i++) u[p->ui[i]] = p->ub[i];
  return TITOP_OK;
}

/* The titop_sim_controller_fn of a plugin installed by titop_sim_plugin_new. */
static titop_status trampoline(void *user, double t, size_t ny, const double *y, size_t nu, double *u) {
  (void)ny;
  (void)nu;
  return titop__plugin_call(user, t, y, u);
}

/* ---- exported ------------------------------------------------------------------------------ */

void titop_sim_plugin_free(titop_sim_plugin *p) {
  if (!p) return;
  if (p->inited && p->fin) p->fin(p->desc.state);
  if (p->dl) dlclose(p->dl);
  free(p->path);
  free(p->label);
  free(p->args);
  free(p->yi);
  free(p->ui);
  free(p->yb);
  free(p->ub);
  free(p->onames);
  free(p->inames);
  free(p);
}

titop_status titop__plugin_open(const char *path, const char *args, double step, size_t nout,
                                const char *const *onames, size_t nin, const char *const *inames,
                                titop_sim_plugin **out) {
  titop_status st = TITOP_OK;
  titop_sim_plugin *p = NULL;
  const char *slash = strrchr(path, '/');
  titop_controller_init_fn init = NULL;
  void *sym = NULL;
  titop_controller_desc *d = NULL;
  int rc = 0;
  *out = NULL;
  TITOP_TRY(titop__calloc(1, sizeof *p, &p));
  TITOP_TRY(titop__strdup(path, &p->path));
  TITOP_TRY(titop__strdup(args ? args : "", &p->args));
  TITOP_TRY(titop__strdup(slash ? slash + 1 : path, &p->label));
  /* a bare name would be searched on the library path: a name with a '/' is the file itself */
  dlerror();
  p->dl = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!p->dl) {
    const char *e = dlerror();
    TITOP_GOTO(TITOP_E_IO, "cannot load the controller '%s': %s", path, e ? e : "unknown dlopen error");
  }
  sym = dlsym(p->dl, "titop_controller_init");
  memcpy(&init, &sym, sizeof init); /* object to function pointer: POSIX guarantees it works */
  sym = dlsym(p->dl, "titop_controller_step");
  memcpy(&p->step, &sym, sizeof p->step);
  sym = dlsym(p->dl, "titop_controller_free");
  memcpy(&p->fin, &sym, sizeof p->fin);
  if (!init || !p->step)
    TITOP_GOTO(TITOP_E_SPEC, "%s: the controller does not export %s (titop/controller.h)", path,
               !init ? "titop_controller_init" : "titop_controller_step");
  /* the host fields (the name arrays are copied: the host's may not outlive the call) */
  TITOP_TRY(titop__calloc(nout ? nout : 1, sizeof *p->onames, &p->onames));
  TITOP_TRY(titop__calloc(nin ? nin : 1, sizeof *p->inames, &p->inames));
  for (size_t i = 0; i < nout; i++) p->onames[i] = onames[i];
  for (size_t i = 0; i < nin; i++) p->inames[i] = inames[i];
  d = &p->desc;
  d->size = sizeof *d;
  d->abi_version = TITOP_CONTROLLER_ABI_VERSION;
  d->args = p->args;
  d->step = step;
  d->n_outputs = nout;
  d->output_names = p->onames;
  d->n_inputs = nin;
  d->input_names = p->inames;
  rc = init(d);
  p->inited = 1;
  d->message[TITOP_CONTROLLER_MESSAGE_CAP - 1] = '\0';
  if (rc != 0)
    TITOP_GOTO(TITOP_E_SPEC, "%s: titop_controller_init returned %d%s%s", p->label, rc, d->message[0] ? ": " : "",
               d->message);
  if (!isfinite(d->rate) || !(d->rate > 0.0))
    TITOP_GOTO(TITOP_E_SPEC, "%s: titop_controller_init set rate = %g Hz, must be > 0", p->label, d->rate);
  if ((d->ny && !d->sensors) || (d->nu && !d->actuators))
    TITOP_GOTO(TITOP_E_SPEC, "%s: titop_controller_init set %s = %zu with %s NULL", p->label,
               d->ny && !d->sensors ? "ny" : "nu", d->ny && !d->sensors ? d->ny : d->nu,
               d->ny && !d->sensors ? "sensors" : "actuators");
  p->ny = d->ny ? d->ny : nout;
  p->nu = d->nu ? d->nu : nin;
  TITOP_TRY(titop__calloc(p->ny ? p->ny : 1, sizeof *p->yi, &p->yi));
  TITOP_TRY(titop__calloc(p->nu ? p->nu : 1, sizeof *p->ui, &p->ui));
  TITOP_TRY(titop__calloc(p->ny ? p->ny : 1, sizeof *p->yb, &p->yb));
  TITOP_TRY(titop__calloc(p->nu ? p->nu : 1, sizeof *p->ub, &p->ub));
  TITOP_TRY(map_names(d->ny, d->sensors, nout, p->onames, "sensors", p->label, p->yi));
  TITOP_TRY(map_names(d->nu, d->actuators, nin, p->inames, "actuators", p->label, p->ui));
  *out = p;
  p = NULL;
done:
  titop_sim_plugin_free(p);
  return st;
}

titop_status titop_sim_plugin_new(titop_sim *sim, const char *path, const char *args, titop_sim_plugin **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!sim || !path) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", sim ? "path" : "sim");
  if (!path[0]) TITOP_FAIL(TITOP_E_ARG, "path is empty");
  titop_status st = TITOP_OK;
  titop_sim_plugin *p = NULL;
  size_t nx, nin, nout;
  const char **on = NULL, **in = NULL;
  TITOP_TRY(titop_sim_dims(sim, &nx, &nin, &nout));
  TITOP_TRY(titop__calloc(nout ? nout : 1, sizeof *on, &on));
  TITOP_TRY(titop__calloc(nin ? nin : 1, sizeof *in, &in));
  for (size_t i = 0; i < nout; i++) on[i] = titop_sim_get_name(sim, TITOP_CHAN_OUTPUT, i);
  for (size_t i = 0; i < nin; i++) in[i] = titop_sim_get_name(sim, TITOP_CHAN_INPUT, i);
  TITOP_TRY(titop__plugin_open(path, args, sim->step, nout, on, nin, in, &p));
  TITOP_TRY(titop_sim_set_controller(sim, trampoline, p, p->desc.rate));
  *out = p;
  p = NULL;
done:
  free(on);
  free(in);
  titop_sim_plugin_free(p);
  return st;
}

titop_status titop_sim_plugin_get(const titop_sim_plugin *p, double *rate, size_t *ny, size_t *nu) {
  TITOP_ENTER();
  if (!p) TITOP_FAIL(TITOP_E_NULL, "plugin is NULL");
  if (rate) *rate = p->desc.rate;
  if (ny) *ny = p->ny;
  if (nu) *nu = p->nu;
  return TITOP_OK;
}
