/* optics.c -- first-order line-of-sight sensitivities of a Ritchey-Chretien telescope with a
 * flat fast steering mirror (titop/optics.h; docs/optics.md sections 2-4).
 *
 * The chief ray enters along -z through the M1 vertex, meets M1, M2, the FSM and the detector
 * at their reference points. Each surface is a rigid body with motion [t; phi] about its
 * reference point V; a rigid motion of the surface is the inverse motion of the ray, so the
 * first-order intersection and reflection at a surface of vertex normal N and vertex curvature c
 * (sag +c r^2/2 along N) are (docs/optics.md eq. (3.2)-(3.4)):
 *     dX  = P (dp + s0 du - t),                P = I - u0 N^T / (N . u0)
 *     du' = H (du - phi x u0) + 2 c [(u0 . dX) N + (u0 . N) dX] + phi x u0',  H = I - 2 N N^T
 *     dp' = dX + t
 * (dp, du: ray point and direction perturbations at the previous surface, s0 the distance to
 * this one, u0 / u0' the nominal incoming / reflected directions). The conic constants enter
 * only at order r^4 of the sag, hence not at all. The detector landing point in the detector
 * plane is J x; two extra columns carry the field angle, whose landing map is the plate-scale
 * matrix G; the LOS is theta = -Q G^-1 J x.
 * References: D. C. Redding and W. G. Breckenridge, "Optical modeling for dynamics and control
 * analysis", J. Guidance, Control, and Dynamics 14(5), 1991, 1021-1032; D. J. Schroeder,
 * Astronomical Optics, 2nd ed., Academic Press, 2000, ch. 5-6. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "titop/optics.h"
#include "err.h"

/* Algorithmic constants */
#define UNIT_TOL 1e-9 /* |fold| = 1 and fold . z = 0 to this (as titop_geom_rot_axis) */
#define NVAR 26       /* ray-trace columns: 6 per element M1, M2, FSM, DET, then 2 field angles */
#define LAUNCH 1.0    /* distance (m) of the chief ray's launch point above the M1 vertex: any
                         value gives the same result, the ray is constrained through the vertex */

struct titop_optics {
  titop_optics_spec spec;
  double efl;                       /* F */
  double pt[TITOP_OPTICS_NELEM][3]; /* reference points in T */
  double nrm[TITOP_OPTICS_NELEM][3];
  double axes[6];                   /* FSM tip axis a1, tilt axis a2 */
  double s[60];                     /* 2 x 30 sensitivity */
  double g[4];                      /* 2 x 2 FSM gain */
};

/* first-order ray state: dp, du as 3 x NVAR (row k, column j at [k][j]) */
typedef struct ray_lin {
  double dp[3][NVAR], du[3][NVAR];
} ray_lin;

static double dot3(const double a[3], const double b[3]);
static void cross3(const double a[3], const double b[3], double c[3]);
static titop_status paraxial(const char *func, const char *pre, double r1, double r2, double d, double *efl,
                             double *mag, double *b);
static void surface_step(ray_lin *r, int elem, const double v_n[3], double c, const double u0[3], const double u1[3],
                         double s0);
static void trace(titop_optics *o);

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Paraxial two-mirror relations (Schroeder sec. 5.2, spcm-data.md 4.1), magnitudes r1, r2:
 * F = f1 f2/(f2 - f1 + d), M = F/f1, B = M (f1 - d); messages name the argument "<pre><name>". */
static titop_status paraxial(const char *func, const char *pre, double r1, double r2, double d, double *efl,
                             double *mag, double *b) {
  const double val[3] = {r1, r2, d};
  const char *const nm[3] = {"r1", "r2", *pre ? "sep" : "d"};
  for (int i = 0; i < 3; i++) {
    if (!isfinite(val[i])) return titop__err_set(TITOP_E_NONFINITE, func, "%s%s is not finite", pre, nm[i]);
    if (!(val[i] > 0.0))
      return titop__err_set(TITOP_E_OUTOFRANGE, func, "%s%s = %.17g must be > 0 (a radius magnitude or a distance)",
                            pre, nm[i], val[i]);
  }
  double f1 = r1 / 2.0, f2 = r2 / 2.0;
  if (!(d < f1))
    return titop__err_set(TITOP_E_OUTOFRANGE, func,
                          "%s%s = %.17g must be < r1/2 = %.17g (M2 inside the prime focus)", pre,
                          nm[2], d, f1);
  double den = f2 - f1 + d;
  if (!(den > 0.0))
    return titop__err_set(TITOP_E_SPEC, func,
                          "%sr2 = %.17g: f2 - f1 + d = %.17g <= 0, the secondary forms no real focus", pre, r2,
                          den);
  *efl = f1 * f2 / den;
  *mag = *efl / f1;
  *b = *mag * (f1 - d);
  if (!(*b > d))
    return titop__err_set(TITOP_E_SPEC, func, "the focus lies %.17g m from M2, not behind M1 (d = %.17g)", *b, d);
  return TITOP_OK;
}

/* One surface: the first-order step of the header comment; elem < 0 for a fixed surface. */
static void surface_step(ray_lin *r, int elem, const double v_n[3], double c, const double u0[3], const double u1[3],
                         double s0) {
  double nu0 = dot3(v_n, u0);
  for (int j = 0; j < NVAR; j++) {
    double t[3] = {0, 0, 0}, phi[3] = {0, 0, 0}, w[3], dx[3], v[3], pu0[3], pu1[3];
    if (elem >= 0 && j >= 6 * elem && j < 6 * elem + 6) {
      if (j < 6 * elem + 3)
        t[j - 6 * elem] = 1.0;
      else
        phi[j - 6 * elem - 3] = 1.0;
    }
    for (int k = 0; k < 3; k++) w[k] = r->dp[k][j] + s0 * r->du[k][j] - t[k];
    double nw = dot3(v_n, w) / nu0;
    for (int k = 0; k < 3; k++) dx[k] = w[k] - u0[k] * nw; /* eq. (3.2): onto the tangent plane along u0 */
    cross3(phi, u0, pu0);
    cross3(phi, u1, pu1);
    for (int k = 0; k < 3; k++) v[k] = r->du[k][j] - pu0[k];
    double nv = dot3(v_n, v), ux = dot3(u0, dx);
    for (int k = 0; k < 3; k++) {
      /* eq. (3.3): reflection on the tilted normal N - c dX, then back to the moved surface */
      r->du[k][j] = v[k] - 2.0 * v_n[k] * nv + 2.0 * c * (ux * v_n[k] + nu0 * dx[k]) + pu1[k];
      r->dp[k][j] = dx[k] + t[k];
    }
  }
}

/* The chief-ray trace and the sensitivities (docs/optics.md section 3). */
static void trace(titop_optics *o) {
  const titop_optics_spec *sp = &o->spec;
  const double ez[3] = {0, 0, 1}, mz[3] = {0, 0, -1};
  ray_lin r;
  memset(&r, 0, sizeof r);
  /* field angle s = e_z + (sx, sy, 0): the ray direction is -s, launched through the M1 vertex:
   * dp = t_M1 - LAUNCH du (the ray follows the displaced vertex, the M1 centroid) */
  r.du[0][24] = -1.0;
  r.du[1][25] = -1.0;
  for (int j = 0; j < NVAR; j++)
    for (int k = 0; k < 3; k++) r.dp[k][j] = (j == k ? 1.0 : 0.0) - LAUNCH * r.du[k][j];
  surface_step(&r, TITOP_OPTICS_M1, o->nrm[TITOP_OPTICS_M1], 1.0 / sp->r1, mz, ez, LAUNCH);
  surface_step(&r, TITOP_OPTICS_M2, o->nrm[TITOP_OPTICS_M2], 1.0 / sp->r2, ez, mz, sp->sep);
  surface_step(&r, TITOP_OPTICS_FSM, o->nrm[TITOP_OPTICS_FSM], 0.0, mz, sp->fold, sp->sep + sp->fsm_dist);
  /* detector landing: dX = P (dp + s0 du - t), in the detector axes (a1, e_z) */
  const double *nd = o->nrm[TITOP_OPTICS_DET], *a1 = o->axes;
  double s0 = sp->bfd - sp->fsm_dist, nu0 = dot3(nd, sp->fold), jl[2 * NVAR];
  for (int j = 0; j < NVAR; j++) {
    double w[3], dx[3];
    for (int k = 0; k < 3; k++) w[k] = r.dp[k][j] + s0 * r.du[k][j] - (j == 6 * TITOP_OPTICS_DET + k ? 1.0 : 0.0);
    double nw = dot3(nd, w) / nu0;
    for (int k = 0; k < 3; k++) dx[k] = w[k] - sp->fold[k] * nw;
    jl[2 * j] = dot3(a1, dx);
    jl[2 * j + 1] = dot3(ez, dx);
  }
  /* theta = Q s*, s* = -G^-1 J x, Q = [0 -1; 1 0] (eq. (2.2)): S = -Q G^-1 J */
  const double *g = jl + 2 * 24;
  double det = g[0] * g[3] - g[2] * g[1];
  double gi[4] = {g[3] / det, -g[1] / det, -g[2] / det, g[0] / det};
  double qgi[4] = {-gi[1], gi[0], -gi[3], gi[2]}; /* Q G^-1: row 0 = -(row 1 of G^-1), row 1 = row 0 */
  for (int j = 0; j < 24; j++)
    for (int i = 0; i < 2; i++) o->s[i + 2 * j] = -(qgi[i] * jl[2 * j] + qgi[i + 2] * jl[2 * j + 1]);
  /* FRAME: sum_e S_e tau_{V_e O}, O the origin (eq. (3.7)): rotation columns pick up S_t [O - V]x */
  for (int i = 0; i < 2; i++)
    for (int c = 0; c < 6; c++) o->s[i + 2 * (24 + c)] = 0.0;
  for (int e = 0; e < 4; e++) {
    const double *v = o->pt[e];
    for (int i = 0; i < 2; i++) {
      double st[3] = {o->s[i + 2 * (6 * e)], o->s[i + 2 * (6 * e + 1)], o->s[i + 2 * (6 * e + 2)]}, m[3];
      double ov[3] = {-v[0], -v[1], -v[2]};
      cross3(st, ov, m); /* the row st^T [r]x, r = O - V: st . (r x w) = (st x r) . w */
      for (int c = 0; c < 3; c++) {
        o->s[i + 2 * (24 + c)] += st[c];
        o->s[i + 2 * (27 + c)] += m[c] + o->s[i + 2 * (6 * e + 3 + c)];
      }
    }
  }
  /* FSM gain: rotation columns of the FSM times [a1 a2] */
  for (int i = 0; i < 2; i++)
    for (int a = 0; a < 2; a++) {
      double sum = 0.0;
      for (int c = 0; c < 3; c++) sum += o->s[i + 2 * (6 * TITOP_OPTICS_FSM + 3 + c)] * o->axes[3 * a + c];
      o->g[i + 2 * a] = sum;
    }
}

titop_status titop_optics_spec_defaults(titop_optics_spec *s) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "s is NULL");
  memset(s, 0, sizeof *s);
  s->r1 = 5.52;
  s->r2 = 0.679;
  s->sep = 2.4530355;
  s->bfd = 0.75;
  s->fsm_dist = 0.375;
  s->fold[0] = 1.0;
  titop_status st = titop_optics_rc_conics(s->r1, s->r2, s->sep, &s->k1, &s->k2);
  return st < 0 ? titop__err_wrap(st, __func__) : st;
}

titop_status titop_optics_rc_conics(double r1, double r2, double d, double *k1, double *k2) {
  TITOP_ENTER();
  if (!k1 || !k2) TITOP_FAIL(TITOP_E_NULL, "k1 or k2 is NULL");
  double efl = 0.0, m = 0.0, b = 0.0;
  titop_status st = paraxial(__func__, "", r1, r2, d, &efl, &m, &b);
  if (st < 0) return st;
  double bd = b / d;
  *k1 = -1.0 - 2.0 / (m * m * m) * bd;
  *k2 = -1.0 - 2.0 / ((m - 1.0) * (m - 1.0) * (m - 1.0)) * (m * (2.0 * m - 1.0) + bd);
  return TITOP_OK;
}

titop_status titop_optics_new(const titop_optics_spec *spec, titop_optics **out) {
  TITOP_ENTER();
  if (!out) TITOP_FAIL(TITOP_E_NULL, "out is NULL");
  *out = NULL;
  if (!spec) TITOP_FAIL(TITOP_E_NULL, "spec is NULL");
  const double val[6] = {spec->k1, spec->k2, spec->bfd, spec->fsm_dist, spec->fold[0], spec->fold[1]};
  const char *const nm[6] = {"k1", "k2", "bfd", "fsm_dist", "fold[0]", "fold[1]"};
  for (int i = 0; i < 6; i++)
    if (!isfinite(val[i])) TITOP_FAIL(TITOP_E_NONFINITE, "spec.%s is not finite", nm[i]);
  if (!isfinite(spec->fold[2])) TITOP_FAIL(TITOP_E_NONFINITE, "spec.fold[2] is not finite");
  double efl = 0.0, mag = 0.0, b = 0.0;
  titop_status st = paraxial(__func__, "spec.", spec->r1, spec->r2, spec->sep, &efl, &mag, &b);
  if (st < 0) return st;
  if (!(spec->bfd > 0.0)) TITOP_FAIL(TITOP_E_OUTOFRANGE, "spec.bfd = %.17g must be > 0 (focus behind M1)", spec->bfd);
  double bfd_par = b - spec->sep;
  if (!(fabs(spec->bfd - bfd_par) <= TITOP_OPTICS_FOCUS_TOL * b))
    TITOP_FAIL(TITOP_E_SPEC,
               "focal plane inconsistent: spec.bfd = %.17g m but r1, r2, sep put the paraxial focus %.17g m behind "
               "M1 (tolerance %.3g m)",
               spec->bfd, bfd_par, TITOP_OPTICS_FOCUS_TOL * b);
  if (!(spec->fsm_dist > 0.0 && spec->fsm_dist < spec->bfd))
    TITOP_FAIL(TITOP_E_OUTOFRANGE, "spec.fsm_dist = %.17g must lie in (0, bfd = %.17g)", spec->fsm_dist, spec->bfd);
  double nf = sqrt(dot3(spec->fold, spec->fold));
  if (!(fabs(nf - 1.0) <= UNIT_TOL)) TITOP_FAIL(TITOP_E_ARG, "spec.fold: |fold| = %.17g is not 1", nf);
  if (!(fabs(spec->fold[2]) <= UNIT_TOL))
    TITOP_FAIL(TITOP_E_ARG, "spec.fold = (%g, %g, %g) is not perpendicular to the optical axis z", spec->fold[0],
               spec->fold[1], spec->fold[2]);
  titop_optics *o = NULL;
  st = titop__calloc(1, sizeof *o, &o);
  if (st < 0) return titop__err_wrap(st, __func__);
  o->spec = *spec;
  o->efl = efl;
  const double *f = spec->fold, r2h = sqrt(0.5);
  double zf = -spec->fsm_dist, l = spec->bfd - spec->fsm_dist;
  const double pts[5][3] = {{0, 0, 0}, {0, 0, spec->sep}, {0, 0, zf}, {l * f[0], l * f[1], zf + l * f[2]}, {0, 0, 0}};
  const double nrm[5][3] = {
      {0, 0, 1}, {0, 0, 1}, {r2h * f[0], r2h * f[1], r2h * (f[2] + 1.0)}, {-f[0], -f[1], -f[2]}, {0, 0, 1}};
  memcpy(o->pt, pts, sizeof pts);
  memcpy(o->nrm, nrm, sizeof nrm);
  const double ez[3] = {0, 0, 1};
  cross3(ez, f, o->axes);                          /* a1 = z x fold: normal to the fold plane */
  cross3(o->nrm[TITOP_OPTICS_FSM], o->axes, o->axes + 3); /* a2 = n_FSM x a1: in the mirror plane */
  trace(o);
  *out = o;
  return TITOP_OK;
}

void titop_optics_free(titop_optics *o) { free(o); }

titop_status titop_optics_sensitivity(const titop_optics *o, double s[60]) {
  TITOP_ENTER();
  if (!o || !s) TITOP_FAIL(TITOP_E_NULL, "o or s is NULL");
  memcpy(s, o->s, sizeof o->s);
  return TITOP_OK;
}

titop_status titop_optics_fsm_gain(const titop_optics *o, double g[4]) {
  TITOP_ENTER();
  if (!o || !g) TITOP_FAIL(TITOP_E_NULL, "o or g is NULL");
  memcpy(g, o->g, sizeof o->g);
  return TITOP_OK;
}

titop_status titop_optics_fsm_axes(const titop_optics *o, double axes[6]) {
  TITOP_ENTER();
  if (!o || !axes) TITOP_FAIL(TITOP_E_NULL, "o or axes is NULL");
  memcpy(axes, o->axes, sizeof o->axes);
  return TITOP_OK;
}

titop_status titop_optics_efl(const titop_optics *o, double *f) {
  TITOP_ENTER();
  if (!o || !f) TITOP_FAIL(TITOP_E_NULL, "o or f is NULL");
  *f = o->efl;
  return TITOP_OK;
}

titop_status titop_optics_geometry(const titop_optics *o, titop_optics_elem e, double point[3], double normal[3]) {
  TITOP_ENTER();
  if (!o) TITOP_FAIL(TITOP_E_NULL, "o is NULL");
  if ((int)e < 0 || (int)e >= TITOP_OPTICS_NELEM) TITOP_FAIL(TITOP_E_ARG, "e = %d is not an element", (int)e);
  if (point) memcpy(point, o->pt[e], sizeof o->pt[e]);
  if (normal) memcpy(normal, o->nrm[e], sizeof o->nrm[e]);
  return TITOP_OK;
}
