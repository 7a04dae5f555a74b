/* spec_build.c -- from a read spec to the uncertain LFT of the spacecraft (docs/spec.md
 * "From spec to model"): the tree of constructed bodies assembled once (titop_tree_build),
 * thrusters as wrench inputs at their ports, sensors as filtered port motions, the
 * selection of the channels the spec asks for, and the exact reduction.
 *
 * Thrusters and sensors are the channel maps of titop/channels.h on their ports.
 */
#include <fnmatch.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "spec_internal.h"

void titop_spec_build_opts_default(titop_spec_build_opts *o) {
  if (!o) return;
  o->root = TITOP_ROOT_FREE;
  o->reduce = 1;
  o->tol = 0.0;
}

/* *l <- *next once the call that produced it succeeded (next is read after the call). */
static titop_status replace(titop_lft **l, titop_status st, titop_lft **next) {
  if (st < 0) return st;
  titop_lft_free(*l);
  *l = *next;
  *next = NULL;
  return st;
}

/* The "<body>.<port>" prefix of a mount's channels (the wheel's name for a tachometer). */
static void mount_prefix(const titop_spec *s, const spec_mount *m, char *buf, size_t cap) {
  if (!m->thruster && m->kind == TITOP_SENSOR_TACHOMETER)
    snprintf(buf, cap, "%s", s->bodies[m->body].name);
  else
    snprintf(buf, cap, "%s.%s", s->bodies[m->body].name, m->port);
}

static titop_status sensor_names(const titop_spec *s, const spec_mount *m, char outs[3][TITOP_CHANNEL_NAME_MAX],
                                 size_t *nout, char srcs[3][TITOP_CHANNEL_NAME_MAX], size_t *nsrc) {
  if (m->optics >= 0) { /* an FGS on a telescope: the line of sight, no port motion of its own */
    snprintf(outs[0], TITOP_CHANNEL_NAME_MAX, "%s.thx", m->name);
    snprintf(outs[1], TITOP_CHANNEL_NAME_MAX, "%s.thy", m->name);
    *nout = 2;
    if (nsrc) *nsrc = 0;
    return TITOP_OK;
  }
  char pre[TITOP_CHANNEL_NAME_MAX];
  mount_prefix(s, m, pre, sizeof pre);
  return titop_channels_sensor_names(m->kind, m->name, pre, outs, nout, srcs, nsrc);
}

/* Channels a spec user sees: not those of ports created for sensors, thrusters and optical
 * elements. */
static int hidden(const titop_spec *s, const char *name) {
  if (spec__optics_hidden(s, name)) return 1;
  for (size_t k = 0; k < s->nmount; k++) {
    const spec_mount *m = &s->mounts[k];
    if (!m->created) continue;
    char pre[256];
    int np = snprintf(pre, sizeof pre, "%s.%s.", s->bodies[m->body].name, m->port);
    if (np > 0 && strncmp(name, pre, (size_t)np) == 0) return 1;
  }
  return 0;
}

/* A list of channel names (borrowed or owned strings). */
typedef struct names {
  size_t n, cap;
  char **v;
} names;

static void names_free(names *l) {
  for (size_t i = 0; i < l->n; i++) free(l->v[i]);
  free(l->v);
  l->v = NULL;
  l->n = l->cap = 0;
}

static long names_find(const names *l, const char *x) {
  for (size_t i = 0; i < l->n; i++)
    if (strcmp(l->v[i], x) == 0) return (long)i;
  return -1;
}

static titop_status names_add(names *l, const char *x) {
  if (names_find(l, x) >= 0) return TITOP_OK;
  if (l->n == l->cap) {
    size_t cap = l->cap ? 2 * l->cap : 64;
    char **nv = realloc(l->v, cap * sizeof *nv);
    if (!nv) return TITOP_RAISE(TITOP_E_NOMEM, "out of memory");
    l->v = nv;
    l->cap = cap;
  }
  titop_status st = titop__strdup(x, &l->v[l->n]);
  if (st == TITOP_OK) l->n++;
  return st;
}

/* The channels kept: the spec's patterns (key "inputs" or "outputs") in order over the
 * candidates, or every candidate when the spec lists none. */
static titop_status select_patterns(const titop_spec *s, const names *cand, const char *key, const char *what,
                                    names *out) {
  const cJSON *pats = cJSON_GetObjectItemCaseSensitive(s->root, key);
  titop_status st = TITOP_OK;
  if (!pats) {
    for (size_t i = 0; i < cand->n && st >= 0; i++) st = names_add(out, cand->v[i]);
    return st;
  }
  size_t j = 0;
  for (const cJSON *pt = pats->child; pt && st >= 0; pt = pt->next, j++) {
    size_t hits = 0;
    for (size_t i = 0; i < cand->n && st >= 0; i++)
      if (fnmatch(pt->valuestring, cand->v[i], 0) == 0) {
        hits++;
        st = names_add(out, cand->v[i]);
      }
    if (st >= 0 && hits == 0) {
      spec_path p;
      spec__path_init(&p, key);
      spec__path_index(&p, j);
      st = spec__fail(s, &p, TITOP_E_UNKNOWN_NAME, "'%s' matches no %s channel of the model", pt->valuestring, what);
    }
  }
  return st;
}

static titop_status assemble(const titop_spec *s, const titop_spec_build_opts *o, titop_lft **out) {
  titop_tree *t = NULL;
  titop_lft *l = NULL;
  titop_status st = TITOP_OK;
  TITOP_TRY(titop_tree_new(&t));
  for (size_t i = 0; i < s->nbody; i++) TITOP_TRY(titop_tree_add(t, s->bodies[i].body));
  for (size_t i = 0; i < s->nbody; i++) {
    const spec_body *b = &s->bodies[i];
    if (b->parent == SIZE_MAX) continue;
    /* a joint body carries its mounting rotation itself (its P channel is in the parent frame) */
    int joint = cJSON_GetObjectItemCaseSensitive(b->node, "joint") != NULL;
    TITOP_TRY(titop_tree_attach(t, b->name, s->bodies[b->parent].name, b->port, joint ? NULL : b->rot));
  }
  TITOP_TRY(titop_tree_build(t, o->root, &l));
  for (size_t k = 0; k < s->nmount; k++) {
    if (!s->mounts[k].thruster) continue;
    char pre[TITOP_CHANNEL_NAME_MAX];
    titop_lft *r = NULL;
    mount_prefix(s, &s->mounts[k], pre, sizeof pre);
    TITOP_TRY(replace(&l, titop_channels_thruster(l, pre, s->mounts[k].dir, s->mounts[k].name, &r), &r));
  }
  *out = l;
  l = NULL;
done:
  titop_tree_free(t);
  titop_lft_free(l);
  return st;
}

/* The channel lists of the model: inputs, final outputs, the raw outputs to keep through the
 * reduction (the selected ones and the sources of the selected sensors), and which sensors
 * are used. */
static titop_status plan(const titop_spec *s, const titop_lft *l0, names *in, names *out, names *raw,
                         unsigned char *used, unsigned char *used_opt) {
  names cin = {0, 0, NULL}, cout = {0, 0, NULL};
  size_t nu, ny;
  titop_lft_dims(l0, NULL, NULL, &nu, &ny);
  titop_status st = TITOP_OK;
  for (size_t i = 0; i < nu && st >= 0; i++)
    if (!hidden(s, titop_lft_get_name(l0, TITOP_CHAN_INPUT, i))) st = names_add(&cin, titop_lft_get_name(l0, TITOP_CHAN_INPUT, i));
  for (size_t i = 0; i < ny && st >= 0; i++)
    if (!hidden(s, titop_lft_get_name(l0, TITOP_CHAN_OUTPUT, i))) st = names_add(&cout, titop_lft_get_name(l0, TITOP_CHAN_OUTPUT, i));
  for (size_t k = 0; k < s->nmount && st >= 0; k++) {
    if (s->mounts[k].thruster) continue;
    char nm[3][TITOP_CHANNEL_NAME_MAX];
    size_t n = 0;
    st = sensor_names(s, &s->mounts[k], nm, &n, NULL, NULL);
    for (size_t j = 0; j < n && st >= 0; j++) {
      if (names_find(&cout, nm[j]) >= 0)
        st = TITOP_RAISE(TITOP_E_DUPLICATE, "sensor output '%s' is also the name of a body channel", nm[j]);
      else
        st = names_add(&cout, nm[j]);
    }
  }
  for (size_t k = 0; k < s->noptics && st >= 0; k++) { /* the LOS outputs and FSM inputs */
    char o2[2][TITOP_CHANNEL_NAME_MAX], i2[2][TITOP_CHANNEL_NAME_MAX], src[30][TITOP_CHANNEL_NAME_MAX];
    size_t ns;
    spec__optics_names(s, k, o2, i2, src, &ns);
    for (int j = 0; j < 2 && st >= 0; j++) {
      if (names_find(&cout, o2[j]) >= 0 || names_find(&cin, i2[j]) >= 0)
        st = TITOP_RAISE(TITOP_E_DUPLICATE, "telescope channel '%s' is also the name of another channel",
                         names_find(&cout, o2[j]) >= 0 ? o2[j] : i2[j]);
      if (st >= 0) st = names_add(&cout, o2[j]);
      if (st >= 0) st = names_add(&cin, i2[j]);
    }
  }
  if (st >= 0) st = select_patterns(s, &cin, "inputs", "input", in);
  if (st >= 0) st = select_patterns(s, &cout, "outputs", "output", out);
  for (size_t i = 0; i < out->n && st >= 0; i++) {
    int body_channel = 0;
    for (size_t j = 0; j < ny && !body_channel; j++) body_channel = strcmp(titop_lft_get_name(l0, TITOP_CHAN_OUTPUT, j), out->v[i]) == 0;
    if (body_channel) {
      st = names_add(raw, out->v[i]);
      continue;
    }
    int los = 0;
    for (size_t k = 0; k < s->noptics; k++) {
      size_t n = strlen(s->optics[k].name);
      los = los || (strncmp(out->v[i], s->optics[k].name, n) == 0 && out->v[i][n] == '.');
    }
    if (los) continue;
    for (size_t k = 0; k < s->nmount && st >= 0; k++) { /* a sensor output: keep the sensor's sources */
      char nm[3][TITOP_CHANNEL_NAME_MAX];
      size_t n = 0;
      if (!s->mounts[k].thruster) st = sensor_names(s, &s->mounts[k], nm, &n, NULL, NULL);
      for (size_t j = 0; j < n; j++)
        if (strcmp(nm[j], out->v[i]) == 0) used[k] = 1;
    }
  }
  for (size_t k = 0; k < s->nmount && st >= 0; k++) {
    if (!used[k]) continue;
    char nm[3][TITOP_CHANNEL_NAME_MAX], src[3][TITOP_CHANNEL_NAME_MAX];
    size_t n = 0, ns = 0;
    st = sensor_names(s, &s->mounts[k], nm, &n, src, &ns);
    for (size_t j = 0; j < ns && st >= 0; j++) st = names_add(raw, src[j]);
  }
  for (size_t k = 0; k < s->nmount; k++) /* an FGS on a telescope needs the telescope */
    if (used[k] && s->mounts[k].optics >= 0) used_opt[s->mounts[k].optics] = 1;
  for (size_t k = 0; k < s->noptics && st >= 0; k++) { /* a telescope used: keep its sources */
    char o2[2][TITOP_CHANNEL_NAME_MAX], i2[2][TITOP_CHANNEL_NAME_MAX], src[30][TITOP_CHANNEL_NAME_MAX];
    size_t ns;
    spec__optics_names(s, k, o2, i2, src, &ns);
    for (int j = 0; j < 2; j++)
      if (names_find(out, o2[j]) >= 0 || names_find(in, i2[j]) >= 0) used_opt[k] = 1;
    for (size_t j = 0; j < ns && st >= 0 && used_opt[k]; j++) st = names_add(raw, src[j]);
  }
  names_free(&cin);
  names_free(&cout);
  return st;
}

/* An FGS on a telescope: outputs <fgs>.thx, thy appended, copies of the line of sight. */
static titop_status fgs_on_telescope(const titop_spec *s, const spec_mount *m, const titop_lft *l, titop_lft **out) {
  char los[2][TITOP_CHANNEL_NAME_MAX], fsm[2][TITOP_CHANNEL_NAME_MAX], src[30][TITOP_CHANNEL_NAME_MAX];
  char nm[3][TITOP_CHANNEL_NAME_MAX];
  size_t ns, n, ny = 0, nu = 0, at[2] = {0, 0};
  spec__optics_names(s, (size_t)m->optics, los, fsm, src, &ns);
  sensor_names(s, m, nm, &n, NULL, NULL);
  titop_lft_dims(l, NULL, NULL, &nu, &ny);
  titop_lft *a = NULL;
  size_t *rows = NULL, *cols = NULL;
  titop_status st = TITOP_OK;
  for (int j = 0; j < 2; j++) TITOP_TRY(titop_lft_find_channel(l, TITOP_CHAN_OUTPUT, los[j], &at[j]));
  /* [y; y_thx; y_thy]: every output, then the two LOS outputs again */
  TITOP_TRY(titop__calloc(ny + 2, sizeof *rows, &rows));
  TITOP_TRY(titop__calloc(nu + 1, sizeof *cols, &cols));
  for (size_t i = 0; i < ny; i++) rows[i] = i;
  rows[ny] = at[0];
  rows[ny + 1] = at[1];
  for (size_t i = 0; i < nu; i++) cols[i] = i;
  TITOP_TRY(titop_lft_select(l, ny + 2, rows, nu, cols, &a));
  for (int j = 0; j < 2; j++) TITOP_TRY(titop_lft_set_name(a, TITOP_CHAN_OUTPUT, ny + (size_t)j, nm[j]));
  *out = a;
  a = NULL;
done:
  free(rows);
  free(cols);
  titop_lft_free(a);
  return st;
}

titop_status titop_spec_build(const titop_spec *s, const titop_spec_build_opts *opts, titop_lft **out,
                              titop_spec_build_info *info) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!s) TITOP_FAIL(TITOP_E_NULL, "s is NULL");
  titop_spec_build_opts def;
  titop_spec_build_opts_default(&def);
  const titop_spec_build_opts *o = opts ? opts : &def;
  titop_lft *l0 = NULL, *l = NULL, *r = NULL;
  names in = {0, 0, NULL}, outs = {0, 0, NULL}, raw = {0, 0, NULL};
  unsigned char *used = NULL, *used_opt = NULL;
  names in0 = {0, 0, NULL};
  titop_reduce_info ri;
  memset(&ri, 0, sizeof ri);
  size_t nx0 = 0, nw0 = 0, nxl = 0, nxs = 0;
  titop_status st = TITOP_OK;
  TITOP_TRY(titop__calloc(s->nmount + 1, 1, &used));
  TITOP_TRY(titop__calloc(s->noptics + 1, 1, &used_opt));
  TITOP_TRY(assemble(s, o, &l0));
  TITOP_TRY(plan(s, l0, &in, &outs, &raw, used, used_opt));
  for (size_t i = 0; i < in.n; i++) { /* the inputs the assembled model has (not the FSM's yet) */
    size_t at;
    if (titop_lft_find_channel(l0, TITOP_CHAN_INPUT, in.v[i], &at) >= 0) TITOP_TRY(names_add(&in0, in.v[i]));
  }
  /* 1. the body channels asked for, and the sensors' sources; 2. the exact reduction, before
   * the sensor filters: their integrators then stay structurally decoupled from every other
   * output (a reduction mixing them in would leave round-off couplings that 1/s^2 amplifies
   * at low frequency); 3. the filters; 4. the final order; 5. the exact structural pass
   * removes what only unselected sensor axes needed. */
  TITOP_TRY(titop_lft_select_names(l0, raw.n, (const char *const *)raw.v, in0.n, (const char *const *)in0.v, &l));
  titop_lft_dims(l0, &nx0, &nw0, NULL, NULL);
  titop_lft_dims(l, &nxl, NULL, NULL, NULL);
  if (o->reduce) {
    TITOP_TRY(titop_lft_reduce(l, o->tol, &r, &ri));
    TITOP_TRY(replace(&l, TITOP_OK, &r));
  }
  {
    size_t before, after;
    titop_lft_dims(l, &before, NULL, NULL, NULL);
    for (size_t k = 0; k < s->nmount; k++) {
      if (!used[k] || s->mounts[k].optics >= 0) continue;
      char pre[TITOP_CHANNEL_NAME_MAX];
      mount_prefix(s, &s->mounts[k], pre, sizeof pre);
      TITOP_TRY(replace(&l, titop_channels_sensor(l, s->mounts[k].kind, pre, s->mounts[k].rot, s->mounts[k].name, &r), &r));
    }
    for (size_t k = 0; k < s->noptics; k++)
      if (used_opt[k]) TITOP_TRY(replace(&l, spec__optics_apply(s, k, l, &r), &r));
    for (size_t k = 0; k < s->nmount; k++)
      if (used[k] && s->mounts[k].optics >= 0) TITOP_TRY(replace(&l, fgs_on_telescope(s, &s->mounts[k], l, &r), &r));
    titop_lft_dims(l, &after, NULL, NULL, NULL);
    nxs = after - before;
  }
  TITOP_TRY(titop_lft_select_names(l, outs.n, (const char *const *)outs.v, in.n, (const char *const *)in.v, &r));
  TITOP_TRY(replace(&l, TITOP_OK, &r));
  if (o->reduce) {
    TITOP_TRY(titop_lft_sminreal(l, &r, NULL));
    TITOP_TRY(replace(&l, TITOP_OK, &r));
  }
  if (info) {
    memset(info, 0, sizeof *info);
    info->nbodies = s->nbody;
    info->nx_assembled = nxl + nxs;
    info->nw_assembled = nw0;
    titop_lft_dims(l, &info->nx, &info->nw, &info->nu, &info->ny);
    info->tol = ri.tol;
    info->residual = ri.residual;
  }
  *out = l;
  l = NULL;
done:
  if (st < 0 && strncmp(titop_errmsg(), "titop_spec:", 11) != 0) st = titop__err_wrap(st, __func__);
  titop_lft_free(l0);
  titop_lft_free(l);
  titop_lft_free(r);
  names_free(&in);
  names_free(&outs);
  names_free(&raw);
  names_free(&in0);
  free(used);
  free(used_opt);
  return st;
}
