/* test_elements_optics.c -- LOS of the Ritchey-Chretien telescope with its FSM (titop/optics.h;
 * docs/optics.md).
 *
 * Telescope: the SPCM one (spcm-data.md 4.1), the Hubble RC scaled by 0.5: R1 = 5.52 m,
 * R2 = 0.679 m, d = 2.4530355 m, bfd = 0.75 m behind M1, FSM 0.375 m behind M1 folding the
 * beam by 90 deg along +x onto the detector 0.375 m away; K1, K2 the RC conics.
 *
 * Oracles (written here, none computed by titop):
 *  - an EXACT nonlinear ray trace: conic surfaces c (x^2 + y^2) + c (1 + k) z^2 - 2 z = 0 in each
 *    element's local frame (the sag z = c r^2/(1 + sqrt(1 - (1+k) c^2 r^2))), intersected by the
 *    stable quadratic formula, reflected on the exact unit normal, elements moved by exact finite
 *    rigid motions (Rodrigues rotations about their reference points), the chief ray launched
 *    along -z through the displaced M1 vertex and landed on the displaced detector plane;
 *    the LOS is -Q G^-1 (landing point), G the plate-scale matrix by central differences of the
 *    same trace in the field angle;
 *  - What-must-be-shown 1 (issue 6): central differences of that trace at h = 1e-7, 1e-6, 1e-5
 *    (m or rad) agree with every column of the linear sensitivity S to 1e-3 relative (the issue's
 *    figure; zero columns: 1e-9 absolute, the round-off of the trace over 2h), for the SPCM
 *    telescope and for a second one (the full-size Laikin Hubble variant with its own conics, the
 *    detector at its paraxial focus, the FSM at 0.3 bfd, the fold along (0.6, 0.8));
 *  - What-must-be-shown 2: rotating the telescope with its detector by phi about any point
 *    turns the LOS by phi (1e-3 relative, the figure; measured 1.8e-9 at 1e-5 rad);
 *    translating it leaves the LOS at 0 (1e-12 rad, round-off); a flat mirror tilted by a about
 *    the normal of the plane of incidence turns the reflected beam by 2a (1e-9 relative,
 *    exact in a); the linear FRAME block is [0 0 0 1 0 0; 0 0 0 0 1 0] to 1e-12;
 *  - the RC conics: Hubble's R1, R2, d give the published K1 = -1.0022985 (COMSOL, Optiland)
 *    and K2 = -1.49686 (Optiland), to their printed digits; and the exact trace shows the
 *    design is aplanatic: the on-axis transverse aberration at the paraxial focus grows as h^5
 *    (no third-order spherical aberration) and the sine-condition defect h/sin U' - F as h^4
 *    (no third-order coma), while a classical Cassegrain (K1 = -1) has an h^2 sine defect;
 *  - the channel on a free rigid telescope (mass m, inertia J at its centre of mass P, T frame
 *    rotated by R from the body frame): LOS = first two rows of R J^-1 M / s^2 for a torque M,
 *    0 for a force at P, and the FSM feedthrough G, at every frequency (1e-10 relative). */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "testutil.h"
#include "titop/optics.h"

/* The SPCM telescope, as written in spcm-data.md 4.1 */
#define R1 5.52
#define R2 0.679
#define SEP 2.4530355
#define BFD 0.75
#define FSMD 0.375
#define LAUNCH 10.0 /* m above the M1 vertex */

/* ---- the exact ray trace ---------------------------------------------------- */

typedef struct surf {
  double v[3]; /* reference point (vertex) */
  double r[9]; /* local -> world, columns the local axes (local z the conic axis / normal) */
  double c, k; /* vertex curvature and conic constant (c = 0: a plane) */
} surf;

typedef struct scope {
  surf s[4]; /* M1, M2, FSM, detector */
} scope;

static double k1_rc, k2_rc; /* computed in the test from the RC conditions */

static void set_surf(surf *s, double x, double y, double z, const double ex[3], const double ey[3],
                     const double ez[3], double c, double k) {
  s->v[0] = x, s->v[1] = y, s->v[2] = z;
  for (int i = 0; i < 3; i++) s->r[i] = ex[i], s->r[3 + i] = ey[i], s->r[6 + i] = ez[i];
  s->c = c, s->k = k;
}

/* The nominal telescope, built from the prescription numbers (not from titop); fold = (fx, fy, 0). */
static void nominal_fold(scope *t, double r1, double r2, double sep, double bfd, double fsmd, double k1, double k2,
                         const double fold[3]) {
  const double x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1}, h = sqrt(0.5);
  double a1[3] = {-fold[1], fold[0], 0}; /* z x fold */
  double fz[3] = {h * fold[0], h * fold[1], h}, fx[3], mf[3] = {-fold[0], -fold[1], 0};
  fx[0] = a1[1] * fz[2] - a1[2] * fz[1], fx[1] = a1[2] * fz[0] - a1[0] * fz[2], fx[2] = a1[0] * fz[1] - a1[1] * fz[0];
  set_surf(&t->s[0], 0, 0, 0, x, y, z, 1.0 / r1, k1);   /* concave, centre of curvature at +r1 */
  set_surf(&t->s[1], 0, 0, sep, x, y, z, 1.0 / r2, k2); /* convex towards M1: centre at sep + r2 */
  set_surf(&t->s[2], 0, 0, -fsmd, fx, a1, fz, 0.0, 0.0); /* flat, normal (fold + z)/sqrt(2) */
  double l = bfd - fsmd;
  set_surf(&t->s[3], l * fold[0], l * fold[1], -fsmd, z, a1, mf, 0.0, 0.0); /* facing the FSM */
}

static void nominal(scope *t, double r1, double r2, double sep, double bfd, double fsmd, double k1, double k2) {
  const double fold[3] = {1, 0, 0};
  nominal_fold(t, r1, r2, sep, bfd, fsmd, k1, k2, fold);
}

static void rodrigues(const double phi[3], double r[9]) {
  double a = sqrt(phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2]);
  double k[9] = {0, phi[2], -phi[1], -phi[2], 0, phi[0], phi[1], -phi[0], 0}; /* [phi]x */
  double s = a > 0 ? sin(a) / a : 1.0, c = a > 0 ? (1.0 - cos(a)) / (a * a) : 0.5, k2[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double sum = 0.0;
      for (int q = 0; q < 3; q++) sum += k[i + 3 * q] * k[q + 3 * j];
      k2[i + 3 * j] = sum;
    }
  for (int i = 0; i < 9; i++) r[i] = (i % 4 == 0 ? 1.0 : 0.0) + s * k[i] + c * k2[i];
}

static void matvec(const double r[9], const double v[3], double out[3]) {
  for (int i = 0; i < 3; i++) out[i] = r[i] * v[0] + r[i + 3] * v[1] + r[i + 6] * v[2];
}

/* Move element e (0..3) by x = [t; phi] about its reference point, or (e = 4) the whole telescope
 * about the origin of T. */
static void move(scope *t, int e, const double x[6]) {
  double rot[9];
  rodrigues(x + 3, rot);
  for (int q = (e == 4 ? 0 : e); q < (e == 4 ? 4 : e + 1); q++) {
    surf *s = &t->s[q];
    double nr[9], nv[3];
    for (int j = 0; j < 3; j++) matvec(rot, s->r + 3 * j, nr + 3 * j);
    memcpy(s->r, nr, sizeof nr);
    if (e == 4) {
      matvec(rot, s->v, nv);
      memcpy(s->v, nv, sizeof nv);
    }
    for (int i = 0; i < 3; i++) s->v[i] += x[i];
  }
}

/* Ray p + s u against surface sf: the intersection point and (mirror) the reflected direction,
 * in world coordinates. Returns 0 on success. */
static int hit(const surf *sf, int reflect, double p[3], double u[3]) {
  double d[3] = {p[0] - sf->v[0], p[1] - sf->v[1], p[2] - sf->v[2]}, q[3], w[3];
  for (int i = 0; i < 3; i++) { /* local = R^T world */
    q[i] = sf->r[3 * i] * d[0] + sf->r[3 * i + 1] * d[1] + sf->r[3 * i + 2] * d[2];
    w[i] = sf->r[3 * i] * u[0] + sf->r[3 * i + 1] * u[1] + sf->r[3 * i + 2] * u[2];
  }
  double c = sf->c, e = 1.0 + sf->k, s;
  if (c == 0.0) {
    s = -q[2] / w[2];
  } else {
    double a = c * (w[0] * w[0] + w[1] * w[1] + e * w[2] * w[2]);
    double b = 2.0 * (c * (q[0] * w[0] + q[1] * w[1] + e * q[2] * w[2]) - w[2]);
    double cc = c * (q[0] * q[0] + q[1] * q[1] + e * q[2] * q[2]) - 2.0 * q[2];
    double disc = b * b - 4.0 * a * cc;
    if (disc < 0) return 1;
    double tq = -0.5 * (b + copysign(sqrt(disc), b)), root[2] = {cc / tq, a != 0.0 ? tq / a : INFINITY};
    s = INFINITY;
    for (int i = 0; i < 2; i++) {
      double z = q[2] + root[i] * w[2];
      if (root[i] > 0 && 1.0 - c * e * z > 0 && root[i] < s) s = root[i]; /* the vertex sheet */
    }
    if (!isfinite(s)) return 1;
  }
  double x[3] = {q[0] + s * w[0], q[1] + s * w[1], q[2] + s * w[2]};
  if (reflect) {
    double n[3] = {2 * c * x[0], 2 * c * x[1], 2 * c * e * x[2] - 2.0};
    double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), wn = 0.0;
    for (int i = 0; i < 3; i++) n[i] /= nn, wn += w[i] * n[i];
    for (int i = 0; i < 3; i++) w[i] -= 2.0 * wn * n[i];
  }
  matvec(sf->r, x, p);
  for (int i = 0; i < 3; i++) p[i] += sf->v[i];
  matvec(sf->r, w, u);
  return 0;
}

/* Trace a ray (p, u) through the first n surfaces (n = 4: landed on the detector; land = its
 * local coordinates). */
static void trace_n(const scope *t, int n, double p[3], double u[3], double land[2]) {
  for (int q = 0; q < n; q++) assert_int_equal(hit(&t->s[q], q < 3, p, u), 0);
  if (land && n == 4) {
    const surf *d = &t->s[3];
    double r[3] = {p[0] - d->v[0], p[1] - d->v[1], p[2] - d->v[2]};
    land[0] = d->r[0] * r[0] + d->r[1] * r[1] + d->r[2] * r[2];
    land[1] = d->r[3] * r[0] + d->r[4] * r[1] + d->r[5] * r[2];
  }
}

/* The chief ray of star direction s = (sx, sy, 1)/|.|: along -s through the M1 vertex. */
static void chief(const scope *t, double sx, double sy, double land[2]) {
  double n = sqrt(1.0 + sx * sx + sy * sy), s[3] = {sx / n, sy / n, 1.0 / n}, p[3], u[3];
  for (int i = 0; i < 3; i++) p[i] = t->s[0].v[i] + LAUNCH * s[i], u[i] = -s[i];
  trace_n(t, 4, p, u, land);
}

/* Plate scale G (2 x 2, landing point per field angle) of the nominal telescope. */
static void plate_scale(const scope *t, double g[4]) {
  const double h = 1e-6;
  for (int j = 0; j < 2; j++) {
    double lp[2], lm[2];
    chief(t, j == 0 ? h : 0, j == 1 ? h : 0, lp);
    chief(t, j == 0 ? -h : 0, j == 1 ? -h : 0, lm);
    for (int i = 0; i < 2; i++) g[i + 2 * j] = (lp[i] - lm[i]) / (2 * h);
  }
}

/* LOS of the telescope moved by x on element e: theta = Q s*, s* = -G^-1 land. */
static void los_exact(const scope *nom, const double g[4], int e, const double x[6], double th[2]) {
  scope t = *nom;
  double land[2];
  move(&t, e, x);
  chief(&t, 0, 0, land);
  double det = g[0] * g[3] - g[2] * g[1];
  double s0 = -(g[3] * land[0] - g[2] * land[1]) / det, s1 = -(-g[1] * land[0] + g[0] * land[1]) / det;
  th[0] = -s1, th[1] = s0;
}

static titop_optics *spcm(void) {
  titop_optics_spec s;
  assert_int_equal(titop_optics_spec_defaults(&s), TITOP_OK);
  titop_optics *o = NULL;
  assert_int_equal(titop_optics_new(&s, &o), TITOP_OK);
  return o;
}

static double worst_block[3][5]; /* per step size, per element: max relative column error */

/* ---- What-must-be-shown 1 ------------------------------------------------------ */

/* Central differences of the exact trace against every column of S (tolerances in the header);
 * worst[ih][e] collects the worst relative column error. */
static void agreement(const titop_optics *o, const scope *nom, double worst[3][5]) {
  double s[60];
  assert_int_equal(titop_optics_sensitivity(o, s), TITOP_OK);
  double g[4];
  plate_scale(nom, g);
  const double hs[3] = {1e-7, 1e-6, 1e-5};
  for (int ih = 0; ih < 3; ih++)
    for (int e = 0; e < 5; e++)
      for (int c = 0; c < 6; c++) {
        double x[6] = {0}, tp[2], tm[2], fd[2];
        x[c] = hs[ih];
        los_exact(nom, g, e, x, tp);
        x[c] = -hs[ih];
        los_exact(nom, g, e, x, tm);
        const double *lin = s + 2 * (6 * e + c);
        double err = 0.0, nrm = 0.0;
        for (int i = 0; i < 2; i++) {
          fd[i] = (tp[i] - tm[i]) / (2 * hs[ih]);
          err = fmax(err, fabs(fd[i] - lin[i]));
          nrm = fmax(nrm, fabs(lin[i]));
        }
        if (nrm > 1e-6) {
          double rel = err / nrm;
          if (rel > worst[ih][e]) worst[ih][e] = rel;
          if (!(rel <= 1e-3))
            fail_msg("element %d column %d h %g: exact %.10g %.10g linear %.10g %.10g (rel %.3g)", e, c, hs[ih], fd[0],
                     fd[1], lin[0], lin[1], rel);
        } else if (!(err <= 1e-9)) {
          fail_msg("element %d column %d h %g: linear 0, exact %.3g %.3g", e, c, hs[ih], fd[0], fd[1]);
        }
      }
}

static void test_exact_trace_agreement(void **state) {
  (void)state;
  titop_optics *o = spcm();
  scope nom;
  nominal(&nom, R1, R2, SEP, BFD, FSMD, k1_rc, k2_rc);
  agreement(o, &nom, worst_block);
  titop_optics_free(o);
  /* a second telescope: the full-size Laikin Hubble variant of Optiland (its own, non-RC-exact
   * conics), the detector at its paraxial focus, the FSM at 0.3 bfd and a fold along (0.6, 0.8) */
  const double r1 = 11.04002, r2 = 1.34931, d = 4.91001, k1 = -1.001152, k2 = -1.483014;
  double f1 = r1 / 2, f2 = r2 / 2, f = f1 * f2 / (f2 - f1 + d), bp = f / f1 * (f1 - d) - d;
  titop_optics_spec sp = {r1, r2, k1, k2, d, bp, 0.3 * bp, {0.6, 0.8, 0.0}};
  assert_int_equal(titop_optics_new(&sp, &o), TITOP_OK);
  nominal_fold(&nom, r1, r2, d, bp, 0.3 * bp, k1, k2, sp.fold);
  double worst[3][5] = {{0}};
  agreement(o, &nom, worst);
  print_message("Laikin Hubble, folded along (0.6, 0.8): worst column error %.2e (h 1e-7) %.2e (1e-6) %.2e (1e-5)\n",
                fmax(fmax(worst[0][0], worst[0][1]), fmax(fmax(worst[0][2], worst[0][3]), worst[0][4])),
                fmax(fmax(worst[1][0], worst[1][1]), fmax(fmax(worst[1][2], worst[1][3]), worst[1][4])),
                fmax(fmax(worst[2][0], worst[2][1]), fmax(fmax(worst[2][2], worst[2][3]), worst[2][4])));
  double s[60];
  titop_optics_sensitivity(o, s);
  const double sel[12] = {0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0};
  for (int q = 0; q < 12; q++) assert_true(fabs(s[48 + q] - sel[q]) <= 1e-12);
  titop_optics_free(o);
}

/* ---- What-must-be-shown 2 ------------------------------------------------------ */

static void test_invariances(void **state) {
  (void)state;
  titop_optics *o = spcm();
  double s[60];
  assert_int_equal(titop_optics_sensitivity(o, s), TITOP_OK);
  /* linear: the FRAME block is a pure rotation selector */
  const double sel[12] = {0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0};
  for (int q = 0; q < 12; q++) assert_true(fabs(s[48 + q] - sel[q]) <= 1e-12);
  /* exact: rotations of the whole telescope about a point P0 = rotation phi about the origin
   * plus the translation phi x (O - P0) */
  scope nom;
  nominal(&nom, R1, R2, SEP, BFD, FSMD, k1_rc, k2_rc);
  double g[4];
  plate_scale(&nom, g);
  const double p0[3] = {0.3, -0.2, 1.0}, angles[2] = {1e-6, 1e-5};
  for (int ia = 0; ia < 2; ia++)
    for (int ax = 0; ax < 2; ax++) {
      double phi[3] = {0, 0, 0}, th[2], x[6];
      phi[ax] = angles[ia];
      double op[3] = {-p0[0], -p0[1], -p0[2]};
      x[0] = phi[1] * op[2] - phi[2] * op[1], x[1] = phi[2] * op[0] - phi[0] * op[2];
      x[2] = phi[0] * op[1] - phi[1] * op[0];
      x[3] = phi[0], x[4] = phi[1], x[5] = phi[2];
      los_exact(&nom, g, 4, x, th);
      assert_true(fabs(th[ax] - angles[ia]) <= 1e-3 * angles[ia]);
      assert_true(fabs(th[1 - ax]) <= 1e-3 * angles[ia]);
      print_message("telescope turned %.0e rad about %c (about a point off the axis): LOS %.12e %.12e\n",
                    angles[ia], "xy"[ax], th[0], th[1]);
    }
  /* exact: a translation leaves the LOS of a star unchanged */
  for (int ax = 0; ax < 3; ax++) {
    double x[6] = {0}, th[2];
    x[ax] = 1e-5;
    los_exact(&nom, g, 4, x, th);
    assert_true(fabs(th[0]) <= 1e-12 && fabs(th[1]) <= 1e-12);
  }
  /* exact: a flat mirror tilted by a about the normal of its plane of incidence turns the
   * reflected beam by 2a (the FSM, chief ray, tip axis y) */
  double ax6[6];
  assert_int_equal(titop_optics_fsm_axes(o, ax6), TITOP_OK);
  for (int i = 0; i < 3; i++) assert_true(fabs(ax6[i] - (i == 1 ? 1.0 : 0.0)) <= 1e-15);
  const double h = sqrt(0.5), a2[3] = {-h, 0, h};
  for (int i = 0; i < 3; i++) assert_true(fabs(ax6[3 + i] - a2[i]) <= 1e-15);
  const double as[3] = {1e-7, 1e-5, 1e-3};
  for (int ia = 0; ia < 3; ia++) {
    scope t = nom;
    double x[6] = {0, 0, 0, 0, as[ia], 0}, p[3] = {0, 0, LAUNCH}, u[3] = {0, 0, -1};
    move(&t, 2, x);
    trace_n(&t, 3, p, u, NULL);
    double ang = atan2(sqrt(u[1] * u[1] + u[2] * u[2]), u[0]); /* from the nominal +x */
    assert_true(fabs(ang - 2 * as[ia]) <= 1e-9 * 2 * as[ia]);
  }
  titop_optics_free(o);
}

static void test_fsm(void **state) {
  (void)state;
  titop_optics *o = spcm();
  double g[4], f;
  assert_int_equal(titop_optics_fsm_gain(o, g), TITOP_OK);
  assert_int_equal(titop_optics_efl(o, &f), TITOP_OK);
  /* tip (about a1 = y): the beam turns 2a in the fold plane, the image moves 2 a L on the
   * detector along x: thy = +2 L/F a; tilt (about a2 = (z - x)/sqrt(2)): the beam leaves the fold
   * plane by sqrt(2) a: thx = -sqrt(2) L/F a (spcm-data.md 4.1: 2 L/F = 0.0260). To 1e-4: the
   * detector sits 6.4e-5 m short of the paraxial focus, which changes the chief ray's plate
   * scale by about that over B = 3.2 m (2e-5); the exact trace below has the same detector. */
  const double l = BFD - FSMD;
  print_message("FSM gain G = [%.10g %.10g; %.10g %.10g] rad/rad\n", g[0], g[2], g[1], g[3]);
  assert_true(fabs(g[0]) <= 1e-15 && fabs(g[3]) <= 1e-15);
  assert_true(fabs(g[1] - 2 * l / f) <= 1e-4 * 2 * l / f);
  assert_true(fabs(g[2] + sqrt(2.0) * l / f) <= 1e-4 * sqrt(2.0) * l / f);
  assert_true(fabs(g[1] - 0.0260) <= 5e-5);
  /* against the exact trace: FSM rotations a about a1, a2 */
  scope nom;
  nominal(&nom, R1, R2, SEP, BFD, FSMD, k1_rc, k2_rc);
  double gs[4], ax6[6];
  plate_scale(&nom, gs);
  titop_optics_fsm_axes(o, ax6);
  for (int a = 0; a < 2; a++) {
    double x[6] = {0}, tp[2], tm[2];
    const double h = 1e-6;
    for (int i = 0; i < 3; i++) x[3 + i] = h * ax6[3 * a + i];
    los_exact(&nom, gs, 2, x, tp);
    for (int i = 0; i < 3; i++) x[3 + i] = -h * ax6[3 * a + i];
    los_exact(&nom, gs, 2, x, tm);
    for (int i = 0; i < 2; i++) assert_true(fabs((tp[i] - tm[i]) / (2 * h) - g[i + 2 * a]) <= 1e-3 * fabs(g[1]));
  }
  titop_optics_free(o);
}

/* ---- the Ritchey-Chretien prescription ---------------------------------------- */

/* On-axis ray at height h: the landing offset at the paraxial focus (unfolded system, M1 + M2,
 * then a plane z = -bfd_par) and the sine-condition defect h / sin U' - F. */
static void marginal(double k1, double k2, double h, double bfd_par, double f, double *ta, double *osc) {
  scope t;
  nominal(&t, R1, R2, SEP, BFD, FSMD, k1, k2);
  double p[3] = {h, 0, LAUNCH}, u[3] = {0, 0, -1};
  trace_n(&t, 2, p, u, NULL);
  double s = (-bfd_par - p[2]) / u[2];
  *ta = p[0] + s * u[0];
  *osc = h / sqrt(u[0] * u[0] + u[1] * u[1]) - f;
}

static void test_rc_conics(void **state) {
  (void)state;
  double k1, k2;
  /* Hubble: COMSOL / Optiland R1 = 11.04, R2 = 1.358, d = 4.906071 -> K1 = -1.0022985, K2 = -1.49686 */
  assert_int_equal(titop_optics_rc_conics(11.04, 1.358, 4.906071, &k1, &k2), TITOP_OK);
  assert_true(fabs(k1 - -1.0022985) <= 5e-8);
  assert_true(fabs(k2 - -1.49686) <= 5e-6);
  /* scaling all lengths leaves the conics unchanged */
  double k1s, k2s;
  assert_int_equal(titop_optics_rc_conics(R1, R2, SEP, &k1s, &k2s), TITOP_OK);
  assert_true(fabs(k1s - k1) <= 1e-14 && fabs(k2s - k2) <= 1e-14);
  titop_optics_spec sp;
  assert_int_equal(titop_optics_spec_defaults(&sp), TITOP_OK);
  assert_true(sp.k1 == k1s && sp.k2 == k2s);
  /* aplanatism seen by the exact trace (paraxial quantities computed here) */
  double f1 = R1 / 2, f2 = R2 / 2, f = f1 * f2 / (f2 - f1 + SEP), b = f / f1 * (f1 - SEP), bp = b - SEP;
  double ta1, ta2, os1, os2;
  marginal(k1s, k2s, 0.15, bp, f, &ta1, &os1);
  marginal(k1s, k2s, 0.30, bp, f, &ta2, &os2);
  print_message("RC: TA(0.15) = %.3e, TA(0.30) = %.3e (ratio %.1f, h^5: 32); sine defect %.3e, %.3e (ratio %.1f, "
                "h^4: 16)\n", ta1, ta2, ta2 / ta1, os1, os2, os2 / os1);
  assert_true(ta2 / ta1 > 24 && ta2 / ta1 < 40);
  assert_true(os2 / os1 > 12 && os2 / os1 < 20);
  /* the classical Cassegrain (paraboloid, K2 correcting the spherical aberration) has coma */
  double m = f / f1, k2c = -pow((m + 1) / (m - 1), 2);
  marginal(-1.0, k2c, 0.15, bp, f, &ta1, &os1);
  marginal(-1.0, k2c, 0.30, bp, f, &ta2, &os2);
  print_message("Cassegrain: sine defect %.3e, %.3e (ratio %.1f, h^2: 4)\n", os1, os2, os2 / os1);
  assert_true(os2 / os1 > 3 && os2 / os1 < 5);
  k1_rc = k1s, k2_rc = k2s;
}

static void test_defaults(void **state) {
  (void)state;
  titop_optics *o = spcm();
  double f, g[4], pt[3], nr[3], gs[4];
  assert_int_equal(titop_optics_efl(o, &f), TITOP_OK);
  assert_true(fabs(f - 28.8) <= 1e-3); /* f/24 at D = 1.2 m (spcm-data.md 4.1) */
  scope nom;
  nominal(&nom, R1, R2, SEP, BFD, FSMD, k1_rc, k2_rc);
  plate_scale(&nom, gs);
  /* the exact plate scale: |det G| = F^2 (detector at the focus within 6.4e-5 m) */
  assert_true(fabs(fabs(gs[0] * gs[3] - gs[1] * gs[2]) - f * f) <= 1e-4 * f * f);
  const double h = sqrt(0.5);
  const double want[5][6] = {{0, 0, 0, 0, 0, 1},      {0, 0, SEP, 0, 0, 1}, {0, 0, -FSMD, h, 0, h},
                             {BFD - FSMD, 0, -FSMD, -1, 0, 0}, {0, 0, 0, 0, 0, 1}};
  for (int e = 0; e < 5; e++) {
    assert_int_equal(titop_optics_geometry(o, (titop_optics_elem)e, pt, nr), TITOP_OK);
    for (int i = 0; i < 3; i++) assert_true(fabs(pt[i] - want[e][i]) <= 1e-15 && fabs(nr[i] - want[e][3 + i]) <= 1e-15);
  }
  assert_int_equal(titop_optics_fsm_gain(o, g), TITOP_OK);
  double s[60];
  titop_optics_sensitivity(o, s);
  print_message("S (2 x 30: M1, M2, FSM, DET, FRAME; columns tx ty tz rx ry rz):\n");
  for (int i = 0; i < 2; i++) {
    char line[1024];
    int n = 0;
    for (int c = 0; c < 30; c++) n += snprintf(line + n, sizeof line - (size_t)n, " %.9g", s[i + 2 * c] + 0.0);
    print_message("  %s\n", line);
  }
  titop_optics_free(o);
}

/* ---- the LOS channel of an assembled model -------------------------------------- */

#define MASS 450.0
static const double JD[3] = {553.8, 553.8, 174.6};

static void test_los_channel_rigid(void **state) {
  (void)state;
  titop_optics *o = spcm();
  /* T frame: origin (M1 vertex) at OB in the body frame, v_T = R v_B */
  const double ob[3] = {0.1, -0.05, -0.6}, axis[3] = {0.6, 0.0, 0.8};
  double rot[9];
  assert_int_equal(titop_geom_rot_axis(axis, 0.4, rot), TITOP_OK);
  /* ports: M1 at its vertex, M2 on a spider 0.3 m off axis, the bench B (FRAME) at 0.5 m */
  double pt_t[3][3] = {{0, 0, 0}, {0.3, 0, SEP}, {0.2, 0.5, -0.3}}, pts[9];
  for (int p = 0; p < 3; p++) { /* v_B = OB + R^T v_T */
    for (int i = 0; i < 3; i++)
      pts[3 * p + i] = ob[i] + rot[3 * i] * pt_t[p][0] + rot[3 * i + 1] * pt_t[p][1] + rot[3 * i + 2] * pt_t[p][2];
  }
  static const char *names[3] = {"M1", "M2", "B"};
  titop_rigid_spec sp;
  memset(&sp, 0, sizeof sp);
  titop_param pm; /* an uncertain mass: the model carries Delta channels through the LOS channel */
  assert_int_equal(titop_param_init_percent(&pm, "m_pl", MASS, 5.0), TITOP_OK);
  sp.mass = titop_qty_par(&pm);
  for (int k = 0; k < 3; k++) {
    sp.inertia[k] = titop_qty_num(JD[k]);
    sp.inertia[3 + k] = titop_qty_num(0.0);
    sp.cog[k] = titop_qty_num(0.0);
  }
  sp.ports.n = 3, sp.ports.names = names, sp.ports.points = pts;
  titop_body *b = NULL;
  assert_int_equal(titop_body_new_rigid("pl", &sp, &b), TITOP_OK);
  titop_tree *t = NULL;
  titop_tree_new(&t);
  titop_tree_add(t, b);
  titop_lft *m = NULL, *l = NULL, *sel = NULL;
  assert_int_equal(titop_tree_build(t, TITOP_ROOT_FREE, &m), TITOP_OK);
  titop_tree_free(t);
  titop_body_free(b);
  size_t nw0 = 0;
  titop_lft_dims(m, NULL, &nw0, NULL, NULL);
  assert_true(nw0 > 0);
  /* v_T = R v_port: the port frame is the body frame */
  titop_optics_mount mt[TITOP_OPTICS_NELEM] = {
      {"pl.M1", NULL, rot}, {"pl.M2", pt_t[1], rot}, {NULL, NULL, NULL}, {NULL, NULL, NULL}, {"pl.B", pt_t[2], rot}};
  double k[60];
  char src[30][TITOP_CHANNEL_NAME_MAX];
  size_t np = 0;
  assert_int_equal(titop_optics_los_gain(o, mt, k, src, &np), TITOP_OK);
  assert_int_equal(np, 3);
  assert_string_equal(src[6], "pl.M2.ax");
  assert_string_equal(src[17], "pl.B.alz");
  assert_int_equal(titop_optics_los_channel(m, o, mt, "LOS", &l), TITOP_OK);
  size_t nw1 = 0;
  titop_lft_dims(l, NULL, &nw1, NULL, NULL);
  assert_int_equal(nw1, nw0); /* LTI maps only: no occurrence added */
  const char *outs[2] = {"LOS.thx", "LOS.thy"};
  const char *ins[8] = {"pl.P.Fx", "pl.P.Fy", "pl.P.Fz", "pl.P.Mx", "pl.P.My", "pl.P.Mz", "LOS.fsm_tip", "LOS.fsm_tilt"};
  assert_int_equal(titop_lft_select_names(l, 2, outs, 8, ins, &sel), TITOP_OK);
  titop_ss *g = NULL;
  assert_int_equal(titop_lft_nominal(sel, &g), TITOP_OK);
  double gf[4];
  titop_optics_fsm_gain(o, gf);
  const double ws[3] = {0.05, 2.0, 300.0};
  double worst = 0.0;
  for (int iw = 0; iw < 3; iw++) {
    double complex h[16];
    assert_int_equal(tu_freqresp(g, ws[iw], h), 0);
    for (int j = 0; j < 8; j++)
      for (int i = 0; i < 2; i++) {
        /* oracle: LOS = (R J^-1 M)_i / s^2, s^2 = -w^2; forces: 0; FSM: G */
        double complex ref = 0.0;
        if (j >= 3 && j < 6) ref = rot[i + 3 * (j - 3)] / JD[j - 3] / (-ws[iw] * ws[iw]);
        if (j >= 6) ref = gf[i + 2 * (j - 6)];
        double scale = j < 6 ? 1.0 / (JD[2] * ws[iw] * ws[iw]) : fabs(gf[1]);
        double e = cabs(h[i + 2 * j] - ref) / scale;
        worst = fmax(worst, e);
        assert_true(e <= 1e-10);
      }
  }
  print_message("rigid telescope: LOS vs R J^-1 M / s^2, FSM feedthrough: max rel err %.3g\n", worst);
  titop_ss_free(g);
  titop_lft_free(sel);
  /* the same LOS name twice */
  titop_lft *l2 = NULL;
  assert_int_equal(titop_optics_los_channel(l, o, mt, "LOS", &l2), TITOP_E_DUPLICATE);
  assert_non_null(strstr(titop_errmsg(), "LOS.thx"));
  assert_null(l2);
  /* a missing source port */
  titop_optics_mount bad[TITOP_OPTICS_NELEM] = {
      {"pl.M9", NULL, NULL}, {NULL, NULL, NULL}, {NULL, NULL, NULL}, {NULL, NULL, NULL}, {"pl.B", NULL, NULL}};
  assert_int_equal(titop_optics_los_channel(m, o, bad, "L2", &l2), TITOP_E_UNKNOWN_NAME);
  assert_non_null(strstr(titop_errmsg(), "pl.M9"));
  titop_lft_free(l);
  titop_lft_free(m);
  titop_optics_free(o);
}

/* ---- input validation ------------------------------------------------------------ */

static void expect_spec(titop_optics_spec s, titop_status code, const char *culprit) {
  titop_optics *o = (titop_optics *)&s; /* any non-NULL value: must be reset to NULL */
  assert_int_equal(titop_optics_new(&s, &o), code);
  assert_null(o);
  if (!strstr(titop_errmsg(), culprit)) fail_msg("message '%s' lacks '%s'", titop_errmsg(), culprit);
}

static void test_errors(void **state) {
  (void)state;
  titop_optics_spec s0, s;
  assert_int_equal(titop_optics_spec_defaults(&s0), TITOP_OK);
  titop_optics *o = NULL;
  assert_int_equal(titop_optics_new(NULL, &o), TITOP_E_NULL);
  assert_int_equal(titop_optics_new(&s0, NULL), TITOP_E_NULL);
  assert_int_equal(titop_optics_spec_defaults(NULL), TITOP_E_NULL);
  s = s0, s.r1 = NAN;
  expect_spec(s, TITOP_E_NONFINITE, "spec.r1");
  s = s0, s.k2 = INFINITY;
  expect_spec(s, TITOP_E_NONFINITE, "spec.k2");
  s = s0, s.fold[2] = NAN;
  expect_spec(s, TITOP_E_NONFINITE, "spec.fold[2]");
  s = s0, s.r2 = -0.679;
  expect_spec(s, TITOP_E_OUTOFRANGE, "spec.r2");
  s = s0, s.sep = 0.0;
  expect_spec(s, TITOP_E_OUTOFRANGE, "spec.sep");
  s = s0, s.sep = 2.8;
  expect_spec(s, TITOP_E_OUTOFRANGE, "spec.sep");
  s = s0, s.r2 = 0.5; /* f2 - f1 + d < 0: no real focus */
  expect_spec(s, TITOP_E_SPEC, "spec.r2");
  s = s0, s.r2 = 2.0; /* a weak secondary: the focus lands in front of M1 */
  expect_spec(s, TITOP_E_SPEC, "not behind M1");
  s = s0, s.bfd = 0.76;
  expect_spec(s, TITOP_E_SPEC, "focal plane inconsistent");
  s = s0, s.bfd = -0.75;
  expect_spec(s, TITOP_E_OUTOFRANGE, "spec.bfd");
  s = s0, s.fsm_dist = 0.75;
  expect_spec(s, TITOP_E_OUTOFRANGE, "spec.fsm_dist");
  s = s0, s.fsm_dist = 0.0;
  expect_spec(s, TITOP_E_OUTOFRANGE, "spec.fsm_dist");
  s = s0, s.fold[0] = 0.9;
  expect_spec(s, TITOP_E_ARG, "spec.fold");
  s = s0, s.fold[0] = 0.0, s.fold[2] = 1.0;
  expect_spec(s, TITOP_E_ARG, "perpendicular");
  double k1, k2;
  assert_int_equal(titop_optics_rc_conics(5.52, 0.679, -1.0, &k1, &k2), TITOP_E_OUTOFRANGE);
  assert_non_null(strstr(titop_errmsg(), "d = "));
  assert_int_equal(titop_optics_rc_conics(5.52, 0.679, 2.45, NULL, &k2), TITOP_E_NULL);
  o = spcm();
  double v[60];
  assert_int_equal(titop_optics_geometry(o, (titop_optics_elem)7, v, v + 3), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "e = 7"));
  assert_int_equal(titop_optics_sensitivity(o, NULL), TITOP_E_NULL);
  assert_int_equal(titop_optics_sensitivity(NULL, v), TITOP_E_NULL);
  assert_int_equal(titop_optics_fsm_gain(NULL, v), TITOP_E_NULL);
  assert_int_equal(titop_optics_fsm_axes(NULL, v), TITOP_E_NULL);
  assert_int_equal(titop_optics_efl(o, NULL), TITOP_E_NULL);
  /* mounts */
  size_t n;
  titop_optics_mount mt[TITOP_OPTICS_NELEM] = {
      {NULL, NULL, NULL}, {"pl.M2", NULL, NULL}, {NULL, NULL, NULL}, {NULL, NULL, NULL}, {NULL, NULL, NULL}};
  assert_int_equal(titop_optics_los_gain(o, mt, v, NULL, &n), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "mounts[M1].port"));
  mt[4].port = "pl.M2";
  assert_int_equal(titop_optics_los_gain(o, mt, v, NULL, &n), TITOP_E_DUPLICATE);
  assert_non_null(strstr(titop_errmsg(), "pl.M2"));
  mt[4].port = "pl.B";
  const double notrot[9] = {1, 0, 0, 0, 2, 0, 0, 0, 1}, nanpt[3] = {0, NAN, 0};
  mt[1].rot = notrot;
  assert_int_equal(titop_optics_los_gain(o, mt, v, NULL, &n), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "mounts[M2].rot"));
  mt[1].rot = NULL, mt[1].point = nanpt;
  assert_int_equal(titop_optics_los_gain(o, mt, v, NULL, &n), TITOP_E_NONFINITE);
  assert_non_null(strstr(titop_errmsg(), "mounts[M2].point"));
  mt[1].point = NULL, mt[1].port = "";
  assert_int_equal(titop_optics_los_gain(o, mt, v, NULL, &n), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "mounts[M2].port"));
  mt[1].port = "pl.M2";
  assert_int_equal(titop_optics_los_gain(o, mt, v, NULL, &n), TITOP_OK);
  assert_int_equal(n, 2);
  titop_lft *l = NULL, *m = NULL;
  assert_int_equal(titop_lft_new_const(1, 1, v, &m), TITOP_OK);
  assert_int_equal(titop_optics_los_channel(m, o, mt, "", &l), TITOP_E_ARG);
  assert_non_null(strstr(titop_errmsg(), "empty LOS name"));
  assert_int_equal(titop_optics_los_channel(m, o, mt, "LOS", NULL), TITOP_E_NULL);
  titop_lft_free(m);
  titop_optics_free(o);
  titop_optics_free(NULL);
}

static int report(void **state) {
  (void)state;
  static const char *const el[5] = {"M1", "M2", "FSM", "DET", "FRAME"};
  const double hs[3] = {1e-7, 1e-6, 1e-5};
  for (int ih = 0; ih < 3; ih++) {
    printf("measured exact vs linear, h = %.0e:", hs[ih]);
    for (int e = 0; e < 5; e++) printf(" %s %.2e", el[e], worst_block[ih][e]);
    printf("\n");
  }
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rc_conics), /* first: sets the RC conics of the exact trace */
      cmocka_unit_test(test_defaults),
      cmocka_unit_test(test_exact_trace_agreement),
      cmocka_unit_test(test_invariances),
      cmocka_unit_test(test_fsm),
      cmocka_unit_test(test_los_channel_rigid),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, report);
}
