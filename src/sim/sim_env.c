/* sim_env.c -- the environment of the simulator (docs/simulator.md section 10.1): a circular
 * orbit, the gravity-gradient torque on the whole spacecraft and the solar-radiation-pressure
 * force at a centre of pressure offset from the centre of mass.
 *
 *   r_hat(t) = R3(raan) R1(inc) [cos(n t); sin(n t); 0],   n = sqrt(mu / a^3), a = R_E + altitude
 *   L_GG = 3 n^2 r_hat_b x (J_c r_hat_b)                     (simulation.md G.1, [sim-env-gg])
 *   F_SRP = -P C_r A s_hat,  L_SRP = (c + d) x F_SRP          (simulation.md G.2, [sim-env-srp])
 *
 * r_hat is the zenith (Earth centre to spacecraft) in the inertial frame of the attitude
 * quaternion, r_hat_b = A_0^T r_hat in the root frame, J_c the composite inertia about the
 * system's centre of mass at the current configuration (every link's rigid mass properties at
 * its current pose: arrays at their real angle, wheels, slosh masses, isolated payloads where
 * they are; the modal deformation's O(eta) change of the inertia is neglected, as in the mass
 * matrix). The gravity-gradient torque is a couple on the root; the SRP force acts at the root
 * point c + d, c the centre of mass and d the spec's cp_offset (root frame). The Sun is a fixed
 * inertial direction (default +x, titop_sim_set_sun), no eclipse. The orbit only orients
 * r_hat: the translation of the root stays orbit-relative without Hill terms.
 *
 * References: Basilisk GravityGradientEffector and RadiationPressure (cannonball, C_r);
 * NASA 42 42perturb.c; simulation.md G.
 */
#include <math.h>
#include <string.h>

#include "err.h"
#include "io/spec_internal.h"
#include "sim_internal.h"

/* ---- algorithmic and physical constants ----------------------------------------------------
 * MU_EARTH   Earth's gravitational parameter (m^3/s^2, EGM-96/WGS-84).
 * R_EARTH    Earth's equatorial radius (m, WGS-84).
 * P_SUN      solar radiation pressure at 1 AU, Phi / c = 1361 / 299792458 N/m^2 (simulation.md G.2).
 * CR_DEFAULT reflectivity coefficient when the spec gives none (Basilisk's default).          */
#define MU_EARTH 3.986004418e14
#define R_EARTH 6378137.0
#define P_SUN (1361.0 / 299792458.0)
#define CR_DEFAULT 1.2

static void cross3(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

titop_status sim__env_build(titop_sim *s, const titop_spec *spec) {
  const cJSON *sim = spec__field(spec->root, "simulation");
  const cJSON *orb = sim ? spec__field(sim, "orbit") : NULL, *env = sim ? spec__field(sim, "environment") : NULL;
  const cJSON *srp = env ? spec__field(env, "srp") : NULL, *gg = env ? spec__field(env, "gravity_gradient") : NULL;
  spec_path p;
  double alt = -1.0;
  titop_status st = TITOP_OK;
  s->sun[0] = 1.0;
  spec__path_init(&p, "simulation");
  if (orb) {
    size_t l = spec__path_key(&p, "orbit");
    st = spec__num_field(spec, orb, "altitude", -1.0, &p, &alt);
    if (st >= 0) st = spec__num_field(spec, orb, "inclination", 0.0, &p, &s->orb_inc);
    if (st >= 0) st = spec__num_field(spec, orb, "raan", 0.0, &p, &s->orb_raan);
    spec__path_pop(&p, l);
    if (st < 0) return titop__err_wrap(st, "titop_sim_new");
    if (alt > -R_EARTH) s->orb_n = sqrt(MU_EARTH / pow(R_EARTH + alt, 3.0));
  }
  s->gg = gg && cJSON_IsTrue(gg);
  if (s->gg && !(s->orb_n > 0.0))
    TITOP_FAIL(TITOP_E_SPEC, "simulation.environment.gravity_gradient: needs simulation.orbit.altitude (the orbit rate)");
  if (srp) {
    size_t l = spec__path_key(&p, "environment");
    spec__path_key(&p, "srp");
    st = spec__num_field(spec, srp, "area", 0.0, &p, &s->srp_area);
    if (st >= 0) st = spec__num_field(spec, srp, "reflectivity", CR_DEFAULT, &p, &s->srp_cr);
    static const double zero[3] = {0, 0, 0};
    if (st >= 0) st = spec__vec_field(spec, srp, "cp_offset", 3, zero, &p, s->srp_cp);
    spec__path_pop(&p, l);
    if (st < 0) return titop__err_wrap(st, "titop_sim_new");
    s->srp = s->srp_area > 0.0;
  }
  return TITOP_OK;
}

/* Mass, centre of mass and inertia about it of the whole link tree (inertial frame), from each
 * link's spatial inertia at its current pose: m = I(0,0), first moment m c from the block
 * I(0:3, 3:6) = m [-c]x, J_O = I(3:6, 3:6) about the link origin O; moved to the inertial origin
 * by J_Q = J_O + m (|p|^2 1 - p p^T) + 2 (p.s) 1 - p s^T - s p^T (p = O, s = m c, inertial). */
void sim__composite(const titop_sim *s, double *mass, double G[3], double J[9]) {
  double M = 0.0, S[3] = {0, 0, 0}, JN[9] = {0};
  for (size_t i = 0; i < s->nlink; i++) {
    const sim_link *l = &s->links[i];
    const double *d = l->Isp;
    double m = d[0], sl[3] = {-d[2 + 6 * 4], -d[0 + 6 * 5], -d[1 + 6 * 3]}, sN[3], JO[9], AJ[9], JA[9];
    if (m == 0.0 && sl[0] == 0.0 && sl[1] == 0.0 && sl[2] == 0.0 && d[21] == 0.0 && d[28] == 0.0 && d[35] == 0.0) continue;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) JO[a + 3 * b] = d[(a + 3) + 6 * (b + 3)];
    for (int a = 0; a < 3; a++) sN[a] = l->A[a] * sl[0] + l->A[a + 3] * sl[1] + l->A[a + 6] * sl[2];
    for (int a = 0; a < 3; a++) /* A J_O A^T */
      for (int b = 0; b < 3; b++) AJ[a + 3 * b] = l->A[a] * JO[3 * b] + l->A[a + 3] * JO[1 + 3 * b] + l->A[a + 6] * JO[2 + 3 * b];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) JA[a + 3 * b] = AJ[a] * l->A[b] + AJ[a + 3] * l->A[b + 3] + AJ[a + 6] * l->A[b + 6];
    const double *p = l->o;
    double pp = p[0] * p[0] + p[1] * p[1] + p[2] * p[2], ps = p[0] * sN[0] + p[1] * sN[1] + p[2] * sN[2];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        JN[a + 3 * b] += JA[a + 3 * b] + m * (pp * (a == b) - p[a] * p[b]) + 2.0 * ps * (a == b) - p[a] * sN[b] - sN[a] * p[b];
    M += m;
    for (int a = 0; a < 3; a++) S[a] += m * p[a] + sN[a];
  }
  for (int a = 0; a < 3; a++) G[a] = M > 0.0 ? S[a] / M : 0.0;
  double gg = G[0] * G[0] + G[1] * G[1] + G[2] * G[2];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) J[a + 3 * b] = JN[a + 3 * b] - M * (gg * (a == b) - G[a] * G[b]);
  *mass = M;
}

/* The environment's wrench on the root at (t, x), root coordinates at the root's origin; the
 * kinematics must be current. Zero when the effects are off or absent. */
void sim__env_wrench(titop_sim *s, double t, const double *x, double f[6]) {
  memset(f, 0, 6 * sizeof *f);
  int gg = s->gg && (s->effects & TITOP_SIM_EFFECT_GRAVITY_GRADIENT);
  int srp = s->srp && (s->effects & TITOP_SIM_EFFECT_SRP);
  (void)x; /* the poses are in the links (kinematics at x) */
  if (!gg && !srp) return;
  const double *A = s->links[0].A, *o = s->links[0].o;
  double M, G[3], J[9];
  sim__composite(s, &M, G, J);
  if (gg) {
    double u = s->orb_n * t, ci = cos(s->orb_inc), si = sin(s->orb_inc), cr = cos(s->orb_raan), sr = sin(s->orb_raan);
    double rN[3] = {cr * cos(u) - sr * ci * sin(u), sr * cos(u) + cr * ci * sin(u), si * sin(u)};
    double Jr[3], tN[3];
    for (int a = 0; a < 3; a++) Jr[a] = J[a] * rN[0] + J[a + 3] * rN[1] + J[a + 6] * rN[2];
    cross3(rN, Jr, tN); /* in the inertial frame, then to the root's: a couple */
    for (int a = 0; a < 3; a++)
      f[3 + a] += 3.0 * s->orb_n * s->orb_n * (A[3 * a] * tN[0] + A[3 * a + 1] * tN[1] + A[3 * a + 2] * tN[2]);
  }
  if (srp) {
    double sn = sqrt(s->sun[0] * s->sun[0] + s->sun[1] * s->sun[1] + s->sun[2] * s->sun[2]), F[3], c[3], d[3], m[3];
    for (int a = 0; a < 3; a++) F[a] = -P_SUN * s->srp_cr * s->srp_area * s->sun[a] / sn; /* inertial frame */
    double Fb[3], g[3] = {G[0] - o[0], G[1] - o[1], G[2] - o[2]}; /* to the root frame; c about P */
    for (int a = 0; a < 3; a++) {
      Fb[a] = A[3 * a] * F[0] + A[3 * a + 1] * F[1] + A[3 * a + 2] * F[2];
      c[a] = A[3 * a] * g[0] + A[3 * a + 1] * g[1] + A[3 * a + 2] * g[2];
    }
    for (int a = 0; a < 3; a++) d[a] = c[a] + s->srp_cp[a];
    cross3(d, Fb, m);
    for (int a = 0; a < 3; a++) {
      f[a] += Fb[a];
      f[3 + a] += m[a];
    }
  }
}
