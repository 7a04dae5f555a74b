/* scenario.c -- the mission scenario file (titop/scenario.h, docs/mission.md): read with the
 * spec's machinery (spec__read_doc: JSON, schema spec__schema_scenario, constants, messages
 * with file, line and JSON path), then the names resolved and the timeline checked.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "titop/scenario.h"
#include "err.h"
#include "spec_internal.h"

typedef struct sc_phase {
  titop_scenario_phase pub;
  const char **sensors, **actuators; /* borrowed from the JSON */
  size_t *sw;
  const cJSON *node;
} sc_phase;

struct titop_scenario {
  titop_spec *doc; /* the JSON and its messages; strings are borrowed from it */
  char *spec_path;
  double duration, axis[3], angle, omega;
  size_t nph, nreq;
  sc_phase *ph;
  titop_scenario_req *req;
};

void titop_scenario_free(titop_scenario *sc) {
  if (!sc) return;
  for (size_t i = 0; i < sc->nph; i++) {
    free(sc->ph[i].sensors);
    free(sc->ph[i].actuators);
    free(sc->ph[i].sw);
  }
  free(sc->ph);
  free(sc->req);
  free(sc->spec_path);
  titop_spec_free(sc->doc);
  free(sc);
}

/* ---- reading -------------------------------------------------------------------------- */

/* A number field >= lo (strict: > lo), def when absent. */
static titop_status num_at_least(const titop_spec *s, const cJSON *o, const char *key, double def, double lo, int strict,
                                 spec_path *p, double *v) {
  titop_status st = spec__num_field(s, o, key, def, p, v);
  if (st >= 0 && !(strict ? *v > lo : *v >= lo)) {
    size_t l = spec__path_key(p, key);
    st = spec__fail(s, p, TITOP_E_RANGE, "%g must be %s %g", *v, strict ? ">" : ">=", lo);
    spec__path_pop(p, l);
  }
  return st;
}

/* The strings of an array field, borrowed (n = 0 and NULL when absent). */
static titop_status strings(const titop_spec *s, const cJSON *o, const char *key, spec_path *p, const char ***v,
                            size_t *n) {
  const cJSON *a = spec__field(o, key);
  *n = a ? (size_t)cJSON_GetArraySize(a) : 0;
  *v = NULL;
  if (*n == 0) return TITOP_OK;
  if (titop__calloc(*n, sizeof **v, v) < 0) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  size_t i = 0;
  for (const cJSON *c = a->child; c; c = c->next) (*v)[i++] = c->valuestring;
  return TITOP_OK;
}

static long enum_index(const char *v, const char *const *names, int n) {
  for (int k = 0; k < n; k++)
    if (strcmp(v, names[k]) == 0) return k;
  return -1;
}

static titop_status read_phases(titop_scenario *sc, spec_path *p) {
  titop_spec *s = sc->doc;
  const cJSON *list = spec__field(s->root, "phases");
  sc->nph = (size_t)cJSON_GetArraySize(list);
  size_t l0 = spec__path_key(p, "phases");
  titop_status st = TITOP_OK;
  if (sc->nph == 0) st = spec__fail(s, p, TITOP_E_SPEC, "a timeline needs at least one phase");
  if (st >= 0 && titop__calloc(sc->nph, sizeof *sc->ph, &sc->ph) < 0) st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  double minima = 0.0;
  size_t i = 0;
  for (const cJSON *o = list->child; o && st >= 0; o = o->next, i++) {
    sc_phase *ph = &sc->ph[i];
    titop_scenario_phase *q = &ph->pub;
    size_t l = spec__path_index(p, i);
    ph->node = o;
    q->name = spec__field(o, "name")->valuestring;
    const cJSON *ctl = spec__field(o, "controller");
    q->controller = ctl ? ctl->valuestring : "";
    for (size_t j = 0; j < i && st >= 0; j++)
      if (strcmp(sc->ph[j].pub.name, q->name) == 0) {
        size_t ln = spec__path_key(p, "name");
        st = spec__fail(s, p, TITOP_E_DUPLICATE, "phase '%s' is defined twice (phases[%zu])", q->name, j);
        spec__path_pop(p, ln);
      }
    if (st >= 0) st = strings(s, o, "sensors", p, &ph->sensors, &q->nsensors);
    if (st >= 0) st = strings(s, o, "actuators", p, &ph->actuators, &q->nactuators);
    q->sensors = ph->sensors;
    q->actuators = ph->actuators;
    if (st >= 0) st = num_at_least(s, o, "min_duration", 0.0, 0.0, 0, p, &q->min_duration);
    if (st >= 0) st = num_at_least(s, o, "max_duration", sc->duration, 0.0, 1, p, &q->max_duration);
    if (st >= 0 && q->min_duration > q->max_duration) {
      size_t lm = spec__path_key(p, "max_duration");
      st = spec__fail(s, p, TITOP_E_SPEC, "%g s is shorter than min_duration %g s", q->max_duration, q->min_duration);
      spec__path_pop(p, lm);
    }
    const cJSON *sw = spec__field(o, "switch");
    if (st >= 0 && sw) {
      size_t ls = spec__path_key(p, "switch");
      st = num_at_least(s, sw, "hold", 0.0, 0.0, 0, p, &q->hold);
      spec__path_pop(p, ls);
    }
    minima += q->min_duration;
    spec__path_pop(p, l);
  }
  if (st >= 0 && minima > sc->duration) {
    st = spec__fail(s, p, TITOP_E_SPEC, "the phases' min_duration add up to %g s, more than the timeline's %g s", minima,
                    sc->duration);
  }
  /* the last phase runs to the end: at most the timeline minus the others' minima */
  if (st >= 0) {
    titop_scenario_phase *last = &sc->ph[sc->nph - 1].pub;
    double room = sc->duration - (minima - last->min_duration);
    if (!spec__field(sc->ph[sc->nph - 1].node, "max_duration") || last->max_duration > room) last->max_duration = room;
  }
  spec__path_pop(p, l0);
  return st;
}

static titop_status read_req(titop_scenario *sc, const cJSON *o, size_t i, spec_path *p) {
  static const char *const idx[] = {"APE", "MPE", "RPE", "PDE", "PRE"};
  static const char *const rpe[] = {"pooled", "end", "centre"};
  static const char *const interp[] = {"temporal", "ensemble", "mixed"};
  titop_spec *s = sc->doc;
  titop_scenario_req *r = &sc->req[i];
  titop_status st = titop_metrics_spec_defaults(&r->metric);
  r->name = spec__field(o, "name")->valuestring;
  for (size_t j = 0; j < i && st >= 0; j++)
    if (strcmp(sc->req[j].name, r->name) == 0) {
      size_t l = spec__path_key(p, "name");
      st = spec__fail(s, p, TITOP_E_DUPLICATE, "requirement '%s' is defined twice (requirements[%zu])", r->name, j);
      spec__path_pop(p, l);
    }
  const char *ph = spec__field(o, "phase")->valuestring;
  r->phase = sc->nph;
  for (size_t j = 0; j < sc->nph; j++)
    if (strcmp(sc->ph[j].pub.name, ph) == 0) r->phase = j;
  if (st >= 0 && r->phase == sc->nph) {
    size_t l = spec__path_key(p, "phase");
    st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "unknown phase '%s'", ph);
    spec__path_pop(p, l);
  }
  if (st < 0) return st;
  r->metric.index = (titop_metrics_index)enum_index(spec__field(o, "index")->valuestring, idx, 5);
  const cJSON *rc = spec__field(o, "rpe");
  r->metric.rpe = rc ? (titop_metrics_rpe)enum_index(rc->valuestring, rpe, 3) : TITOP_METRICS_RPE_POOLED;
  const cJSON *ic = spec__field(o, "interpretation");
  r->interp = ic ? (titop_metrics_interp)enum_index(ic->valuestring, interp, 3) : TITOP_METRICS_TEMPORAL;
  r->signal = strcmp(spec__field(o, "signal")->valuestring, "los") == 0 ? TITOP_SIGNAL_LOS : TITOP_SIGNAL_ATTITUDE;
  /* windows: dt for every index but APE, dts (>= dt) for the drift indices */
  int needs_dt = r->metric.index != TITOP_METRICS_APE;
  int needs_dts = r->metric.index == TITOP_METRICS_PDE || r->metric.index == TITOP_METRICS_PRE;
  if (needs_dt && !spec__field(o, "dt"))
    return spec__fail(s, p, TITOP_E_SPEC, "missing required field 'dt' (the averaging window of %s)", idx[r->metric.index]);
  if (needs_dts && !spec__field(o, "dts"))
    return spec__fail(s, p, TITOP_E_SPEC, "missing required field 'dts' (the separation of the %s windows)",
                      idx[r->metric.index]);
  if (needs_dt) st = num_at_least(s, o, "dt", 0.0, 0.0, 1, p, &r->metric.dt);
  if (st >= 0 && needs_dts) st = num_at_least(s, o, "dts", 0.0, r->metric.dt, 0, p, &r->metric.dts);
  if (st >= 0) st = num_at_least(s, o, "bound", 0.0, 0.0, 1, p, &r->bound);
  if (st >= 0) st = spec__num_field(s, o, "probability", 0.95, p, &r->probability);
  if (st >= 0 && !(r->probability > 0.0 && r->probability < 1.0)) {
    size_t l = spec__path_key(p, "probability");
    st = spec__fail(s, p, TITOP_E_RANGE, "%g must lie in (0, 1)", r->probability);
    spec__path_pop(p, l);
  }
  if (st >= 0) st = num_at_least(s, o, "start", 0.0, 0.0, 0, p, &r->start);
  if (st >= 0) st = num_at_least(s, o, "length", 0.0, 0.0, 0, p, &r->length);
  /* axes: x, y, z of the attitude; x, y or the 2-axis angle of the LOS */
  size_t l = spec__path_key(p, "axes"), k = 0;
  r->axes = 0;
  for (const cJSON *a = spec__field(o, "axes")->child; a && st >= 0; a = a->next, k++) {
    static const char *const ax[] = {"x", "y", "z", "los"};
    long b = enum_index(a->valuestring, ax, 4);
    size_t li = spec__path_index(p, k);
    if (b < 0)
      st = spec__fail(s, p, TITOP_E_SPEC, "'%s': an axis is x, y, z or los", a->valuestring);
    else if (r->signal == TITOP_SIGNAL_LOS && b == 2)
      st = spec__fail(s, p, TITOP_E_SPEC, "the line of sight has no z axis (x, y or los)");
    else if (r->signal == TITOP_SIGNAL_ATTITUDE && b == 3)
      st = spec__fail(s, p, TITOP_E_SPEC, "'los' is the 2-axis angle of the los signal; the attitude has x, y, z");
    else
      r->axes |= 1u << b;
    spec__path_pop(p, li);
  }
  spec__path_pop(p, l);
  if (st >= 0 && r->axes == 0) st = spec__fail(s, p, TITOP_E_SPEC, "axes lists no axis");
  /* the evaluation window inside the phase, longer than the index's own windows */
  const titop_scenario_phase *q = &sc->ph[r->phase].pub;
  double end = r->length > 0.0 ? r->start + r->length : q->max_duration, span = end - r->start;
  double need = needs_dts ? r->metric.dts + r->metric.dt : needs_dt ? r->metric.dt : 0.0;
  if (st >= 0 && end > q->max_duration * (1.0 + 1e-12)) {
    size_t lw = spec__path_key(p, r->length > 0.0 ? "length" : "start");
    st = spec__fail(s, p, TITOP_E_SPEC, "the window ends %g s into phase '%s', after the phase's latest end (%g s)", end,
                    q->name, q->max_duration);
    spec__path_pop(p, lw);
  }
  if (st >= 0 && !(span > 0.0)) {
    size_t lw = spec__path_key(p, "start");
    st = spec__fail(s, p, TITOP_E_SPEC, "the window starts %g s into phase '%s', at or after its latest end (%g s)",
                    r->start, q->name, q->max_duration);
    spec__path_pop(p, lw);
  }
  if (st >= 0 && span < need) {
    size_t lw = spec__path_key(p, needs_dts ? "dts" : "dt");
    st = spec__fail(s, p, TITOP_E_SPEC, "the %s windows need %g s, longer than the %g s evaluation window", idx[r->metric.index],
                    need, span);
    spec__path_pop(p, lw);
  }
  return st;
}

/* Each phase's switch requirements: defined, and of that phase. */
static titop_status read_switches(titop_scenario *sc, spec_path *p) {
  titop_spec *s = sc->doc;
  titop_status st = TITOP_OK;
  for (size_t i = 0; i < sc->nph && st >= 0; i++) {
    sc_phase *ph = &sc->ph[i];
    const cJSON *sw = spec__field(ph->node, "switch");
    if (!sw) continue;
    const cJSON *rq = spec__field(sw, "requirements");
    size_t n = (size_t)cJSON_GetArraySize(rq), k = 0;
    size_t l0 = spec__path_key(p, "phases");
    spec__path_index(p, i);
    spec__path_key(p, "switch");
    spec__path_key(p, "requirements");
    if (n == 0) st = spec__fail(s, p, TITOP_E_SPEC, "lists no requirement: drop switch to hand over at max_duration");
    if (st >= 0 && titop__calloc(n, sizeof *ph->sw, &ph->sw) < 0) st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
    for (const cJSON *c = rq->child; c && st >= 0; c = c->next, k++) {
      size_t li = spec__path_index(p, k), j = 0;
      while (j < sc->nreq && strcmp(sc->req[j].name, c->valuestring) != 0) j++;
      if (j == sc->nreq)
        st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "no requirement '%s' in requirements", c->valuestring);
      else if (sc->req[j].phase != i)
        st = spec__fail(s, p, TITOP_E_SPEC, "requirement '%s' is for phase '%s', not '%s'", c->valuestring,
                        sc->ph[sc->req[j].phase].pub.name, ph->pub.name);
      ph->sw[k] = j;
      spec__path_pop(p, li);
    }
    ph->pub.nswitch = n;
    ph->pub.switch_reqs = ph->sw;
    spec__path_pop(p, l0);
  }
  return st;
}

static titop_status read_scenario(titop_scenario *sc) {
  titop_spec *s = sc->doc;
  spec_path p;
  spec__path_init(&p, NULL);
  const cJSON *ver = spec__field(s->root, "titop_scenario");
  if (ver->valuedouble != 1.0) {
    spec__path_key(&p, "titop_scenario");
    return spec__fail(s, &p, TITOP_E_SPEC, "format version %g: this reader knows version 1", ver->valuedouble);
  }
  titop_status st = num_at_least(s, s->root, "duration", 0.0, 0.0, 1, &p, &sc->duration);
  const cJSON *sl = spec__field(s->root, "slew");
  if (st >= 0 && sl) {
    size_t l = spec__path_key(&p, "slew");
    st = spec__unit_field(s, sl, "axis", &p, sc->axis);
    if (st >= 0) st = spec__num_field(s, sl, "angle", 0.0, &p, &sc->angle);
    if (st >= 0) st = num_at_least(s, sl, "omega", 0.0, 0.0, 0, &p, &sc->omega);
    spec__path_pop(&p, l);
  }
  const cJSON *sp = spec__field(s->root, "spec");
  if (st >= 0 && sp) {
    char buf[4096];
    spec__data_path(s, sp->valuestring, buf, sizeof buf);
    if (titop__strdup(buf, &sc->spec_path) < 0) st = spec__fail(s, &p, TITOP_E_NOMEM, "out of memory");
  }
  if (st >= 0) st = read_phases(sc, &p);
  const cJSON *rq = spec__field(s->root, "requirements");
  sc->nreq = (size_t)cJSON_GetArraySize(rq);
  if (st >= 0 && sc->nreq && titop__calloc(sc->nreq, sizeof *sc->req, &sc->req) < 0)
    st = spec__fail(s, &p, TITOP_E_NOMEM, "out of memory");
  size_t l0 = spec__path_key(&p, "requirements"), i = 0;
  for (const cJSON *o = rq->child; o && st >= 0; o = o->next, i++) {
    size_t l = spec__path_index(&p, i);
    st = read_req(sc, o, i, &p);
    spec__path_pop(&p, l);
  }
  spec__path_pop(&p, l0);
  if (st >= 0) st = read_switches(sc, &p);
  return st;
}

static titop_status read_any(const char *path, const char *text, size_t len, const char *origin, titop_scenario **out) {
  titop_scenario *sc = NULL;
  if (titop__calloc(1, sizeof *sc, &sc) < 0) return TITOP_RAISE(TITOP_E_NOMEM, "out of memory");
  titop_status st = spec__read_doc(path, text, len, origin, &spec__schema_scenario, &sc->doc);
  if (st >= 0) st = read_scenario(sc);
  if (st < 0) {
    titop_scenario_free(sc);
    return st;
  }
  *out = sc;
  return st;
}

titop_status titop_scenario_read_file(const char *path, titop_scenario **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!path) TITOP_FAIL(TITOP_E_NULL, "path is NULL");
  return read_any(path, NULL, 0, NULL, out);
}

titop_status titop_scenario_read_string(const char *text, size_t len, const char *origin, titop_scenario **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!text) TITOP_FAIL(TITOP_E_NULL, "text is NULL");
  return read_any(NULL, text, len, origin, out);
}

/* ---- queries -------------------------------------------------------------------------- */

const char *titop_scenario_name(const titop_scenario *sc) {
  const cJSON *n = sc ? spec__field(sc->doc->root, "name") : NULL;
  return n ? n->valuestring : "";
}

const char *titop_scenario_spec_path(const titop_scenario *sc) { return sc ? sc->spec_path : NULL; }

double titop_scenario_duration(const titop_scenario *sc) { return sc ? sc->duration : 0.0; }

titop_status titop_scenario_slew(const titop_scenario *sc, double axis[3], double *angle, double *omega) {
  TITOP_ENTER();
  if (!sc || !axis || !angle || !omega) TITOP_FAIL(TITOP_E_NULL, "an argument is NULL");
  memcpy(axis, sc->axis, 3 * sizeof *axis);
  *angle = sc->angle;
  *omega = sc->omega;
  return TITOP_OK;
}

size_t titop_scenario_nphases(const titop_scenario *sc) { return sc ? sc->nph : 0; }

titop_status titop_scenario_get_phase(const titop_scenario *sc, size_t i, titop_scenario_phase *ph) {
  TITOP_ENTER();
  if (!sc || !ph) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !sc ? "sc" : "ph");
  if (i >= sc->nph) TITOP_FAIL(TITOP_E_ARG, "phase %zu: the scenario has %zu", i, sc->nph);
  *ph = sc->ph[i].pub;
  return TITOP_OK;
}

size_t titop_scenario_nreqs(const titop_scenario *sc) { return sc ? sc->nreq : 0; }

titop_status titop_scenario_get_req(const titop_scenario *sc, size_t i, titop_scenario_req *r) {
  TITOP_ENTER();
  if (!sc || !r) TITOP_FAIL(TITOP_E_NULL, "%s is NULL", !sc ? "sc" : "r");
  if (i >= sc->nreq) TITOP_FAIL(TITOP_E_ARG, "requirement %zu: the scenario has %zu", i, sc->nreq);
  *r = sc->req[i];
  return TITOP_OK;
}

titop_status titop_scenario_find_req(const titop_scenario *sc, const char *name, size_t *index) {
  TITOP_ENTER();
  if (!sc || !name || !index) TITOP_FAIL(TITOP_E_NULL, "an argument is NULL");
  for (size_t i = 0; i < sc->nreq; i++)
    if (strcmp(sc->req[i].name, name) == 0) {
      *index = i;
      return TITOP_OK;
    }
  TITOP_FAIL(TITOP_E_UNKNOWN_NAME, "no requirement '%s' in scenario '%s'", name, titop_scenario_name(sc));
}
