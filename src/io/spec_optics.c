/* spec_optics.c -- telescopes of a spec ("optics", docs/spec.md section 5b): the prescription
 * (titop_optics_new), where the telescope frame T and each optical element are mounted, and
 * the geometry titop_optics_los_channel needs: each mounting port's point in T and the
 * rotation from its body frame to T, from the nominal geometry of the body tree.
 *
 * Pose of a body (frame b -> spacecraft frame, the root body's): R_b = R_a rot_b and
 * o_b = o_a + R_a (q - rot_b P_b) for a child b of a at a's port point q, P_b its parent
 * point (the "parent_point" field, origin by default); a point x of b is then o_b + R_b x.
 * A joint's rotation is a motion, not geometry: optical elements must not be carried across
 * a joint (the LOS map is built at the nominal configuration).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "spec_internal.h"

static const char *const ELEM_KEY[TITOP_OPTICS_NELEM] = {"m1", "m2", "fsm", "detector", "frame"};

void spec__optics_free(titop_spec *s) {
  for (size_t k = 0; k < s->noptics; k++) {
    spec_optics *t = &s->optics[k];
    free(t->name);
    titop_optics_free(t->optics);
    for (int e = 0; e < TITOP_OPTICS_NELEM; e++) {
      free(t->port[e]);
      free(t->channel[e]);
    }
  }
  free(s->optics);
  s->optics = NULL;
  s->noptics = 0;
}

int spec__optics_hidden(const titop_spec *s, const char *name) {
  for (size_t k = 0; k < s->noptics; k++)
    for (int e = 0; e < TITOP_OPTICS_NELEM; e++) {
      const spec_optics *t = &s->optics[k];
      if (!t->created[e]) continue;
      size_t n = strlen(t->channel[e]);
      if (strncmp(name, t->channel[e], n) == 0 && name[n] == '.') return 1;
    }
  return 0;
}

/* ---- geometry ------------------------------------------------------------------------- */

/* c = a b for 3 x 3 column-major matrices; y = a x. */
static void mul3(const double *a, const double *b, double *c) {
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) c[i + 3 * j] = a[i] * b[3 * j] + a[i + 3] * b[1 + 3 * j] + a[i + 6] * b[2 + 3 * j];
}
static void mulv3(const double *a, const double *x, double *y) {
  for (int i = 0; i < 3; i++) y[i] = a[i] * x[0] + a[i + 3] * x[1] + a[i + 6] * x[2];
}
static void transpose3(const double *a, double *t) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) t[j + 3 * i] = a[i + 3 * j];
}

/* Pose (R, o) of body i in the frame of its ancestor `anc` (the identity for i == anc); fails
 * when a body on the way has a joint. */
static titop_status pose(titop_spec *s, size_t i, size_t anc, const char *elem, spec_path *p, double r[9], double o[3]) {
  const spec_body *b = &s->bodies[i];
  if (i == anc) {
    static const double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    memcpy(r, eye, sizeof eye);
    o[0] = o[1] = o[2] = 0.0;
    return TITOP_OK;
  }
  if (spec__field(b->node, "joint"))
    return spec__fail(s, p, TITOP_E_SPEC, "%s: body '%s' between it and the telescope frame has a joint; optical "
                                          "elements are placed at the nominal geometry and cannot be carried across a joint",
                      elem, b->name);
  double ra[9], oa[3], pb[3], q[3] = {0, 0, 0}, d[3];
  titop_status st = pose(s, b->parent, anc, elem, p, ra, oa);
  if (st < 0) return st;
  if ((st = spec__vec_field(s, b->node, "parent_point", 3, (const double[3]){0, 0, 0}, p, pb)) < 0) return st;
  const spec_body *a = &s->bodies[b->parent];
  for (size_t k = 0; k < a->nports; k++)
    if (strcmp(a->port_names[k], b->port) == 0) memcpy(q, a->port_points + 3 * k, sizeof q);
  mul3(ra, b->rot, r);
  mulv3(b->rot, pb, d);
  for (int c = 0; c < 3; c++) d[c] = q[c] - d[c];
  mulv3(ra, d, o);
  for (int c = 0; c < 3; c++) o[c] += oa[c];
  return TITOP_OK;
}

/* The nearest common ancestor of bodies i and j in the tree. */
static size_t common_ancestor(const titop_spec *s, size_t i, size_t j) {
  for (size_t a = i; a != SIZE_MAX; a = s->bodies[a].parent)
    for (size_t c = j; c != SIZE_MAX; c = s->bodies[c].parent)
      if (a == c) return a;
  return s->root_body;
}

/* The point in T and the rotation body -> T of element e's port: both poses are taken in the
 * frame of the nearest common ancestor of the element's and the frame's bodies (exact for the
 * usual case of a telescope structure carried by its bench). */
static titop_status place(titop_spec *s, spec_optics *t, int e, const double rtf[9], const double org[3],
                          spec_path *p) {
  size_t ib = t->body[e], fb = t->body[TITOP_OPTICS_FRAME], anc = common_ancestor(s, ib, fb);
  const spec_body *b = &s->bodies[ib];
  double rb[9], ob[3], rf[9], of[3], rft[9], tt[9], x[3], xo[3], pt[3] = {0, 0, 0};
  titop_status st = pose(s, ib, anc, ELEM_KEY[e], p, rb, ob);
  if (st >= 0) st = pose(s, fb, anc, "frame", p, rf, of);
  if (st < 0) return st;
  for (size_t k = 0; k < b->nports; k++)
    if (strcmp(b->port_names[k], t->port[e]) == 0) memcpy(pt, b->port_points + 3 * k, sizeof pt);
  mul3(rf, rtf, rft); /* T -> ancestor frame */
  transpose3(rft, tt);
  mulv3(rf, org, xo); /* T's origin in the ancestor frame */
  mulv3(rb, pt, x);
  for (int c = 0; c < 3; c++) x[c] = (x[c] + ob[c]) - (xo[c] + of[c]);
  mulv3(tt, x, t->point + 3 * e);
  mul3(tt, rb, t->rot + 9 * e);
  return TITOP_OK;
}

static void mounts_of(const spec_optics *t, titop_optics_mount m[TITOP_OPTICS_NELEM]) {
  for (int e = 0; e < TITOP_OPTICS_NELEM; e++) {
    m[e].port = t->channel[e];
    m[e].point = t->channel[e] ? t->point + 3 * e : NULL;
    m[e].rot = t->channel[e] ? t->rot + 9 * e : NULL;
  }
}

/* ---- reading -------------------------------------------------------------------------- */

static titop_status prescription(titop_spec *s, const cJSON *o, spec_path *p, titop_optics_spec *ts) {
  titop_status st = spec__num_field(s, o, "r1", 0.0, p, &ts->r1);
  if (st >= 0) st = spec__num_field(s, o, "r2", 0.0, p, &ts->r2);
  if (st >= 0) st = spec__num_field(s, o, "separation", 0.0, p, &ts->sep);
  if (st >= 0) st = spec__num_field(s, o, "back_focal_distance", 0.0, p, &ts->bfd);
  if (st >= 0) st = spec__num_field(s, o, "fsm_distance", ts->bfd / 2.0, p, &ts->fsm_dist);
  if (st >= 0) st = spec__vec_field(s, o, "fold", 3, (const double[3]){1, 0, 0}, p, ts->fold);
  if (st < 0) return st;
  if (!spec__field(o, "k1") || !spec__field(o, "k2")) {
    double k1 = 0.0, k2 = 0.0;
    if ((st = titop_optics_rc_conics(ts->r1, ts->r2, ts->sep, &k1, &k2)) < 0) return spec__wrap(s, p, st);
    ts->k1 = k1;
    ts->k2 = k2;
  }
  if (spec__field(o, "k1")) st = spec__num_field(s, o, "k1", 0.0, p, &ts->k1);
  if (st >= 0 && spec__field(o, "k2")) st = spec__num_field(s, o, "k2", 0.0, p, &ts->k2);
  return st;
}

static titop_status read_one(titop_spec *s, const cJSON *o, spec_path *p, spec_optics *t) {
  const char *name = spec__field(o, "name")->valuestring;
  titop_status st = TITOP_OK;
  for (size_t k = 0; k < s->noptics; k++)
    if (strcmp(s->optics[k].name, name) == 0) {
      size_t l = spec__path_key(p, "name");
      st = spec__fail(s, p, TITOP_E_DUPLICATE, "'%s' names another telescope already", name);
      spec__path_pop(p, l);
      return st;
    }
  if (titop__strdup(name, &t->name) < 0) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  /* the prescription */
  titop_optics_spec ts;
  memset(&ts, 0, sizeof ts);
  size_t l = spec__path_key(p, "telescope");
  st = prescription(s, spec__field(o, "telescope"), p, &ts);
  if (st >= 0 && (st = titop_optics_new(&ts, &t->optics)) < 0) st = spec__wrap(s, p, st);
  spec__path_pop(p, l);
  if (st < 0) return st;
  /* the frame: T in its body, a port at the origin unless one is named */
  const cJSON *fr = spec__field(o, "frame");
  double org[3], rtf[9];
  l = spec__path_key(p, "frame");
  st = spec__vec_field(s, fr, "origin", 3, NULL, p, org);
  if (st >= 0) {
    size_t lo = spec__path_key(p, "orientation");
    st = spec__rotation(s, spec__field(fr, "orientation"), p, rtf);
    spec__path_pop(p, lo);
  }
  int fe = TITOP_OPTICS_FRAME;
  if (st >= 0)
    st = spec__mount_port(s, fr, name, "an optical element", org, "origin", p, &t->body[fe], &t->port[fe], &t->created[fe]);
  spec__path_pop(p, l);
  /* the elements: mounted where the spec says, else riding on the frame */
  for (int e = 0; e < TITOP_OPTICS_FRAME && st >= 0; e++) {
    const cJSON *m = spec__field(o, ELEM_KEY[e]);
    if (!m) continue;
    char create[TITOP_CHANNEL_NAME_MAX];
    snprintf(create, sizeof create, "%s_%s", name, ELEM_KEY[e]);
    l = spec__path_key(p, ELEM_KEY[e]);
    st = spec__mount_port(s, m, create, "an optical element", NULL, NULL, p, &t->body[e], &t->port[e], &t->created[e]);
    spec__path_pop(p, l);
  }
  /* geometry: each port's point in T and its rotation to T */
  for (int e = 0; e < TITOP_OPTICS_NELEM && st >= 0; e++) {
    if (!t->port[e]) continue;
    l = spec__path_key(p, ELEM_KEY[e]);
    st = place(s, t, e, rtf, org, p);
    spec__path_pop(p, l);
    char ch[2 * TITOP_CHANNEL_NAME_MAX];
    snprintf(ch, sizeof ch, "%s.%s", s->bodies[t->body[e]].name, t->port[e]);
    if (st >= 0 && titop__strdup(ch, &t->channel[e]) < 0) st = spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  }
  /* the mounts as titop_optics_los_gain sees them (rotations, distinct ports) */
  titop_optics_mount m[TITOP_OPTICS_NELEM];
  double gain[60];
  char src[30][TITOP_CHANNEL_NAME_MAX];
  size_t n = 0;
  mounts_of(t, m);
  if (st >= 0 && (st = titop_optics_los_gain(t->optics, m, gain, src, &n)) < 0) st = spec__wrap(s, p, st);
  return st;
}

titop_status spec__read_optics(titop_spec *s, spec_path *p) {
  const cJSON *list = cJSON_GetObjectItemCaseSensitive(s->root, "optics");
  size_t n = list ? (size_t)cJSON_GetArraySize(list) : 0;
  if (n && !(s->optics = calloc(n, sizeof *s->optics))) return spec__fail(s, p, TITOP_E_NOMEM, "out of memory");
  titop_status st = TITOP_OK;
  size_t l0 = spec__path_key(p, "optics"), i = 0;
  for (const cJSON *o = list ? list->child : NULL; o && st >= 0; o = o->next, i++) {
    size_t l = spec__path_index(p, i);
    st = read_one(s, o, p, &s->optics[s->noptics]);
    s->noptics++; /* freed with the spec even when incomplete */
    spec__path_pop(p, l);
  }
  spec__path_pop(p, l0);
  /* fine guidance sensors that measure a telescope (sensors come first among the mounts) */
  for (size_t k = 0; k < s->nmount && st >= 0; k++) {
    spec_mount *m = &s->mounts[k];
    if (m->optics != -2) continue;
    const cJSON *sen = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(s->root, "sensors"), (int)k);
    const char *tel = cJSON_GetObjectItemCaseSensitive(sen, "telescope")->valuestring;
    for (size_t j = 0; j < s->noptics; j++)
      if (strcmp(s->optics[j].name, tel) == 0) m->optics = (long)j;
    if (m->optics < 0) {
      size_t l = spec__path_key(p, "sensors");
      spec__path_index(p, k);
      spec__path_key(p, "telescope");
      st = spec__fail(s, p, TITOP_E_UNKNOWN_NAME, "no telescope '%s' in optics", tel);
      spec__path_pop(p, l);
    }
  }
  return st;
}

/* ---- channels ------------------------------------------------------------------------- */

void spec__optics_names(const titop_spec *s, size_t k, char out[2][TITOP_CHANNEL_NAME_MAX],
                        char in[2][TITOP_CHANNEL_NAME_MAX], char src[30][TITOP_CHANNEL_NAME_MAX], size_t *nsrc) {
  const spec_optics *t = &s->optics[k];
  snprintf(out[0], TITOP_CHANNEL_NAME_MAX, "%s.thx", t->name);
  snprintf(out[1], TITOP_CHANNEL_NAME_MAX, "%s.thy", t->name);
  snprintf(in[0], TITOP_CHANNEL_NAME_MAX, "%s.fsm_tip", t->name);
  snprintf(in[1], TITOP_CHANNEL_NAME_MAX, "%s.fsm_tilt", t->name);
  titop_optics_mount m[TITOP_OPTICS_NELEM];
  mounts_of(t, m);
  double gain[60];
  size_t n = 0;
  titop_optics_los_gain(t->optics, m, gain, src, &n); /* succeeded when the spec was read */
  *nsrc = 6 * n;
}

titop_status spec__optics_apply(const titop_spec *s, size_t k, const titop_lft *l, titop_lft **out) {
  titop_optics_mount m[TITOP_OPTICS_NELEM];
  mounts_of(&s->optics[k], m);
  return titop_optics_los_channel(l, s->optics[k].optics, m, s->optics[k].name, out);
}
