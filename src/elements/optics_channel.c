/* optics_channel.c -- the LOS of titop/optics.h as channels of an assembled model: the static
 * map from port displacements (docs/optics.md section 5, eq. (5.1)),
 *     K_k = sum_{e on port k} S_e tau_{V_e C_k} diag(R_k, R_k),  tau_{VC} = [I [C - V]x; 0 I]
 * (titop.md 1.3: x_V = tau_VC x_C), applied to the double integrals of the port accelerations,
 * plus the FSM tip/tilt inputs as a direct feedthrough. LTI maps only: no Delta channel. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "titop/geom.h"
#include "titop/optics.h"
#include "err.h"

/* Algorithmic constants */
#define ROT_TOL 1e-9 /* a mount rotation must be orthonormal to this (as titop_channels_sensor) */

static const char *const ELEM[TITOP_OPTICS_NELEM] = {"M1", "M2", "FSM", "DET", "FRAME"};
static const char *const MOTION[6] = {"ax", "ay", "az", "alx", "aly", "alz"};

static int put(char *dst, const char *a, const char *b);
static titop_status check_mount(const char *func, int e, const titop_optics_mount *m);
static titop_status replace(titop_lft **l, titop_status st, titop_lft **next);

static int put(char *dst, const char *a, const char *b) {
  int n = snprintf(dst, TITOP_CHANNEL_NAME_MAX, "%s.%s", a, b);
  return n > 0 && n < TITOP_CHANNEL_NAME_MAX;
}

/* A mount that names a port: name, point and rotation (messages "mounts[<elem>].<field>"). */
static titop_status check_mount(const char *func, int e, const titop_optics_mount *m) {
  char buf[TITOP_CHANNEL_NAME_MAX];
  if (!m->port[0]) return titop__err_set(TITOP_E_ARG, func, "mounts[%s].port is empty", ELEM[e]);
  if (!put(buf, m->port, MOTION[3]))
    return titop__err_set(TITOP_E_ARG, func, "mounts[%s].port: '%s' is too long for a channel name", ELEM[e], m->port);
  for (int k = 0; m->point && k < 3; k++)
    if (!isfinite(m->point[k])) return titop__err_set(TITOP_E_NONFINITE, func, "mounts[%s].point is not finite", ELEM[e]);
  if (m->rot) {
    for (int k = 0; k < 9; k++)
      if (!isfinite(m->rot[k])) return titop__err_set(TITOP_E_NONFINITE, func, "mounts[%s].rot is not finite", ELEM[e]);
    if (titop_geom_check_dcm(m->rot, ROT_TOL) < 0)
      return titop__err_set(TITOP_E_ARG, func, "mounts[%s].rot is not a rotation matrix", ELEM[e]);
  }
  return TITOP_OK;
}

/* *l <- *next after the call that produced it succeeded (as in channels.c). */
static titop_status replace(titop_lft **l, titop_status st, titop_lft **next) {
  if (st < 0) return st;
  titop_lft_free(*l);
  *l = *next;
  *next = NULL;
  return st;
}

titop_status titop_optics_los_gain(const titop_optics *o, const titop_optics_mount mounts[TITOP_OPTICS_NELEM],
                                   double k[60], char sources[30][TITOP_CHANNEL_NAME_MAX], size_t *n) {
  TITOP_ENTER();
  if (!o || !mounts || !k || !n) TITOP_FAIL(TITOP_E_NULL, "o, mounts, k or n is NULL");
  const titop_optics_mount *fr = &mounts[TITOP_OPTICS_FRAME];
  int slot[TITOP_OPTICS_NELEM];
  size_t np = 0;
  for (int e = 0; e < TITOP_OPTICS_NELEM; e++) {
    slot[e] = -1;
    if (!mounts[e].port) {
      if (e == TITOP_OPTICS_FRAME || !fr->port)
        TITOP_FAIL(TITOP_E_ARG, "mounts[%s].port is NULL and no FRAME port carries it", ELEM[e]);
      continue;
    }
    titop_status st = check_mount(__func__, e, &mounts[e]);
    if (st < 0) return st;
    for (int f = 0; f < e; f++)
      if (mounts[f].port && strcmp(mounts[f].port, mounts[e].port) == 0)
        TITOP_FAIL(TITOP_E_DUPLICATE, "mounts[%s] and mounts[%s] both name port '%s' (leave one NULL to share the FRAME "
                   "port)", ELEM[f], ELEM[e], mounts[e].port);
    slot[e] = (int)np++;
  }
  double s[60], kk[60];
  titop_optics_sensitivity(o, s);
  memset(kk, 0, sizeof kk);
  for (int e = 0; e < TITOP_OPTICS_FRAME; e++) {
    int m = slot[e] >= 0 ? e : TITOP_OPTICS_FRAME;
    double v[3], c[3], r[3];
    titop_optics_geometry(o, (titop_optics_elem)e, v, NULL);
    if (mounts[m].point)
      memcpy(c, mounts[m].point, sizeof c);
    else
      titop_optics_geometry(o, (titop_optics_elem)m, c, NULL);
    for (int q = 0; q < 3; q++) r[q] = c[q] - v[q];
    static const double eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double *rot = mounts[m].rot ? mounts[m].rot : eye;
    for (int i = 0; i < 2; i++) {
      const double *st = s + i + 2 * 6 * e; /* stride 2 */
      double row[6]; /* S_e tau_{V C}: [s_t, s_t [r]x + s_phi], s_t [r]x = (s_t x r)^T */
      for (int q = 0; q < 3; q++) row[q] = st[2 * q];
      row[3] = st[2 * 1] * r[2] - st[2 * 2] * r[1] + st[2 * 3];
      row[4] = st[2 * 2] * r[0] - st[2 * 0] * r[2] + st[2 * 4];
      row[5] = st[2 * 0] * r[1] - st[2 * 1] * r[0] + st[2 * 5];
      for (int b = 0; b < 2; b++)   /* times diag(R, R) */
        for (int col = 0; col < 3; col++) {
          double sum = 0.0;
          for (int q = 0; q < 3; q++) sum += row[3 * b + q] * rot[q + 3 * col];
          kk[i + 2 * (6 * slot[m] + 3 * b + col)] += sum;
        }
    }
  }
  if (sources)
    for (int e = 0; e < TITOP_OPTICS_NELEM; e++)
      for (int q = 0; slot[e] >= 0 && q < 6; q++) put(sources[6 * slot[e] + q], mounts[e].port, MOTION[q]);
  memcpy(k, kk, sizeof(double) * 12 * np);
  *n = np;
  return TITOP_OK;
}

titop_status titop_optics_los_channel(const titop_lft *a, const titop_optics *o,
                                      const titop_optics_mount mounts[TITOP_OPTICS_NELEM], const char *name,
                                      titop_lft **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!a || !o || !mounts || !name) TITOP_FAIL(TITOP_E_NULL, "a, o, mounts or name is NULL");
  if (!name[0]) TITOP_FAIL(TITOP_E_ARG, "empty LOS name");
  char outs[2][TITOP_CHANNEL_NAME_MAX], ins[2][TITOP_CHANNEL_NAME_MAX], src[30][TITOP_CHANNEL_NAME_MAX];
  if (!put(outs[0], name, "thx") || !put(outs[1], name, "thy") || !put(ins[0], name, "fsm_tip") ||
      !put(ins[1], name, "fsm_tilt"))
    TITOP_FAIL(TITOP_E_ARG, "LOS name '%s' is too long for a channel name", name);
  double k[60], g[4], *d = NULL;
  size_t np = 0, idx[30], i, ny0, nu0, *oi = NULL, *ii = NULL;
  titop_lft *l = NULL, *r = NULL, *c = NULL;
  titop_status st = TITOP_OK;
  TITOP_TRY(titop_optics_los_gain(o, mounts, k, src, &np));
  titop_optics_fsm_gain(o, g);
  for (int q = 0; q < 2; q++) {
    if (titop_lft_find_channel(a, TITOP_CHAN_OUTPUT, outs[q], &i) == TITOP_OK)
      TITOP_GOTO(TITOP_E_DUPLICATE, "the model already has an output '%s'", outs[q]);
    if (titop_lft_find_channel(a, TITOP_CHAN_INPUT, ins[q], &i) == TITOP_OK)
      TITOP_GOTO(TITOP_E_DUPLICATE, "the model already has an input '%s'", ins[q]);
  }
  titop__err_reset(); /* the failed look-ups above were the expected outcome */
  for (size_t q = 0; q < 6 * np; q++) TITOP_TRY(titop_lft_find_channel(a, TITOP_CHAN_OUTPUT, src[q], &idx[q]));
  TITOP_TRY(titop_lft_copy(a, &l));
  titop_lft_dims(l, NULL, NULL, &nu0, &ny0);
  /* outputs [y; int1 (6n); int2 (6n)] -> [y; int1; K int2] -> [y; K int2] */
  TITOP_TRY(replace(&l, titop_lft_integrate(l, 6 * np, idx, 2, &r), &r));
  TITOP_TRY(replace(&l, titop_lft_gain_out(l, ny0 + 6 * np, 6 * np, 2, k, &r), &r));
  TITOP_TRY(titop__calloc(ny0 + 2, sizeof *oi, &oi));
  TITOP_TRY(titop__calloc(nu0, sizeof *ii, &ii));
  for (size_t q = 0; q < ny0; q++) oi[q] = q;
  oi[ny0] = ny0 + 6 * np, oi[ny0 + 1] = ny0 + 6 * np + 1;
  for (size_t q = 0; q < nu0; q++) ii[q] = q;
  TITOP_TRY(replace(&l, titop_lft_select(l, ny0 + 2, oi, nu0, ii, &r), &r));
  /* the FSM: [l, D] with D = [0; G], a direct feedthrough to the two LOS outputs */
  TITOP_TRY(titop__calloc(2 * (ny0 + 2), sizeof *d, &d));
  for (size_t q = 0; q < 2; q++)
    for (size_t p = 0; p < 2; p++) d[ny0 + p + (ny0 + 2) * q] = g[p + 2 * q];
  TITOP_TRY(titop_lft_new_const(ny0 + 2, 2, d, &c));
  TITOP_TRY(replace(&l, titop_lft_hcat(l, c, &r), &r));
  for (size_t q = 0; q < 2; q++) {
    TITOP_TRY(titop_lft_set_name(l, TITOP_CHAN_OUTPUT, ny0 + q, outs[q]));
    TITOP_TRY(titop_lft_set_name(l, TITOP_CHAN_INPUT, nu0 + q, ins[q]));
  }
  *out = l;
  l = NULL;
done:
  free(oi);
  free(ii);
  free(d);
  titop_lft_free(c);
  titop_lft_free(l);
  titop_lft_free(r);
  return st;
}
