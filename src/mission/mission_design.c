/* mission_design.c -- what the baseline laws know of the spacecraft (docs/mission.md section 5.3),
 * measured on the simulator itself at rest with the non-ideal effects off, through its public
 * API only (so the design follows whatever the spec builds):
 *   inertia     titop_sim_mass_properties (composite, about the centre of mass)
 *   wheels      the angular momentum of rotor k spinning at 1 rad/s on a spacecraft at rest:
 *               H = I_w a_k (titop_sim_invariants), so a_k = H / |H|, I_w = |H|; its tachometer
 *               is the output other than the truth channel that reads that 1 rad/s
 *   thrusters   the rates of change of momentum under 1 N of nozzle k from rest: H' = r x F about
 *               the origin and P' = F (titop_sim_deriv, then the invariants of the speeds it
 *               gives: exact, the momenta are linear in the speeds), torque about G = H' - G x P'
 *   LOS         d(LOS)/d(theta) of small rigid rotations of the whole spacecraft (central
 *               differences of the ideal outputs); the FSM's d(LOS)/d(angle) likewise.
 * The limits (torque_max, thrust_max) and the FSM gain are filled by the caller (mission.c). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "mission_internal.h"
#include "titop/channels.h"
#include "titop/sim.h"

#define PROBE_ANGLE 1e-6 /* rad: rigid rotations for d(LOS)/d(theta); truncation O(1e-12) */

/* The state at rest: every speed zero (wheels included), identity attitude, positions kept
 * (x = [r q q_d | V_0 u_d], docs/simulator.md section 1). */
static void rest_state(size_t nx, const double *x0, double *x) {
  memcpy(x, x0, nx * sizeof *x);
  for (size_t i = 7 + (nx - 13) / 2; i < nx; i++) x[i] = 0.0;
  x[3] = 1.0;
  x[4] = x[5] = x[6] = 0.0;
}

static titop_status probe_wheels(titop_sim *sim, size_t nx, size_t nu, size_t ny, const double *x0, double *x,
                                 double *y, ctl_design *d) {
  double inv[8];
  for (size_t k = 0; k < nu; k++) {
    const char *nm = titop_sim_get_name(sim, TITOP_CHAN_INPUT, k);
    size_t len = strlen(nm), is, it;
    char buf[TITOP_CHANNEL_NAME_MAX];
    if (len < 4 || strcmp(nm + len - 3, ".Tm") != 0) continue;
    snprintf(buf, sizeof buf, "%.*s.Omega", (int)(len - 3), nm);
    if (titop_sim_find(sim, TITOP_CHAN_STATE, buf, &is) < 0) continue;
    if (d->nw == CTL_MAXWHEEL)
      return titop__err_set(TITOP_E_DIM, "titop_mission_new", "more than %d wheels", CTL_MAXWHEEL);
    size_t i = d->nw++;
    rest_state(nx, x0, x);
    x[is] = 1.0;
    titop_status st = titop_sim_invariants(sim, 0.0, x, inv);
    if (st < 0) return st;
    double h = sqrt(inv[2] * inv[2] + inv[3] * inv[3] + inv[4] * inv[4]);
    if (!(h > 0.0)) return titop__err_set(TITOP_E_SPEC, "titop_mission_new", "wheel '%s' has no axial inertia", buf);
    for (int a = 0; a < 3; a++) d->wa[3 * i + a] = inv[2 + a] / h;
    d->Iw[i] = h;
    d->wu[i] = k;
    d->wspeed0[i] = x0[is];
    d->wy[i] = SIZE_MAX;
    if ((st = titop_sim_outputs(sim, 0.0, x, y)) < 0) return st;
    if (titop_sim_find(sim, TITOP_CHAN_OUTPUT, buf, &it) < 0) it = SIZE_MAX;
    for (size_t j = 0; j < ny && d->wy[i] == SIZE_MAX; j++) {
      const char *on = titop_sim_get_name(sim, TITOP_CHAN_OUTPUT, j);
      size_t ol = strlen(on);
      if (j != it && ol > 6 && strcmp(on + ol - 6, ".Omega") == 0 && fabs(y[j] - 1.0) < 1e-12) d->wy[i] = j;
    }
  }
  /* A^+ = A^T (A A^T)^-1 and, for 4 wheels, the unit null vector of A (cofactors of A's rows) */
  if (d->nw >= 3) {
    double M[9] = {0}, Mi[9];
    for (size_t i = 0; i < d->nw; i++)
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) M[a + 3 * b] += d->wa[3 * i + a] * d->wa[3 * i + b];
    double det = M[0] * (M[4] * M[8] - M[7] * M[5]) - M[3] * (M[1] * M[8] - M[7] * M[2]) +
                 M[6] * (M[1] * M[5] - M[4] * M[2]);
    if (!(fabs(det) > 1e-12))
      return titop__err_set(TITOP_E_SINGULAR, "titop_mission_new", "the %zu wheel axes do not span 3 axes", d->nw);
    Mi[0] = (M[4] * M[8] - M[7] * M[5]) / det, Mi[3] = -(M[3] * M[8] - M[6] * M[5]) / det;
    Mi[6] = (M[3] * M[7] - M[6] * M[4]) / det, Mi[1] = -(M[1] * M[8] - M[7] * M[2]) / det;
    Mi[4] = (M[0] * M[8] - M[6] * M[2]) / det, Mi[7] = -(M[0] * M[7] - M[6] * M[1]) / det;
    Mi[2] = (M[1] * M[5] - M[4] * M[2]) / det, Mi[5] = -(M[0] * M[5] - M[3] * M[2]) / det;
    Mi[8] = (M[0] * M[4] - M[3] * M[1]) / det;
    for (size_t i = 0; i < d->nw; i++)
      for (int b = 0; b < 3; b++) {
        double v = 0.0;
        for (int a = 0; a < 3; a++) v += d->wa[3 * i + a] * Mi[a + 3 * b];
        d->wpinv[i + d->nw * b] = v;
      }
    if (d->nw == 4) { /* n_i = (-1)^i det(A without column i) */
      double nn = 0.0;
      for (size_t i = 0; i < 4; i++) {
        const double *c[3];
        size_t m = 0;
        for (size_t j = 0; j < 4; j++)
          if (j != i) c[m++] = d->wa + 3 * j;
        double v = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) - c[1][0] * (c[0][1] * c[2][2] - c[0][2] * c[2][1]) +
                   c[2][0] * (c[0][1] * c[1][2] - c[0][2] * c[1][1]);
        d->wnull[i] = (i % 2 ? -1.0 : 1.0) * v;
        nn += v * v;
      }
      for (size_t i = 0; i < 4; i++) d->wnull[i] /= sqrt(nn);
    }
  }
  return TITOP_OK;
}

static titop_status probe_thrusters(titop_sim *sim, size_t nx, size_t nu, const unsigned char *is_thr,
                                    const double *x0, double *x, double *dx, double *u, const double G[3],
                                    ctl_design *d) {
  double inv[8], ref[6] = {0};
  size_t v0 = 7 + (nx - 13) / 2;
  titop_status st;
  for (size_t k = 0; k <= nu; k++) { /* k = nu: no command, the reference subtracted */
    size_t kk = k == nu ? SIZE_MAX : k;
    if (kk != SIZE_MAX && !is_thr[kk]) continue;
    memset(u, 0, nu * sizeof *u);
    if (kk != SIZE_MAX) u[kk] = 1.0;
    rest_state(nx, x0, x);
    if ((st = titop_sim_deriv(sim, 0.0, x, u, dx)) < 0) return st;
    rest_state(nx, x0, x);
    for (size_t i = v0; i < nx; i++) x[i] = dx[i]; /* the momenta of the accelerations = their rates */
    if ((st = titop_sim_invariants(sim, 0.0, x, inv)) < 0) return st;
    if (kk == SIZE_MAX) {
      memcpy(ref, inv + 2, sizeof ref);
      break;
    }
    if (d->nt == CTL_MAXTHR)
      return titop__err_set(TITOP_E_DIM, "titop_mission_new", "more than %d thrusters", CTL_MAXTHR);
    size_t j = d->nt++;
    d->tu[j] = kk;
    memcpy(d->tB + 6 * j, inv + 2, 6 * sizeof *inv);
  }
  for (size_t j = 0; j < d->nt; j++) {
    double *b = d->tB + 6 * j;
    for (int r = 0; r < 6; r++) b[r] -= ref[r];
    double T[3] = {b[0] - (G[1] * b[5] - G[2] * b[4]), b[1] - (G[2] * b[3] - G[0] * b[5]),
                   b[2] - (G[0] * b[4] - G[1] * b[3])}; /* about G: H' - G x P' */
    memcpy(b, T, sizeof T);
  }
  return TITOP_OK;
}

static titop_status probe_los(titop_sim *sim, size_t nx, size_t ny, const double *x0, double *x, double *y,
                              double *yp, ctl_design *d) {
  size_t ix, iy;
  if (titop_sim_find(sim, TITOP_CHAN_OUTPUT, "LOS.thx", &ix) < 0 ||
      titop_sim_find(sim, TITOP_CHAN_OUTPUT, "LOS.thy", &iy) < 0)
    return TITOP_OK;
  (void)ny;
  titop_status st;
  for (int a = 0; a < 3; a++) {
    double sgn[2] = {1.0, -1.0};
    for (int s = 0; s < 2; s++) {
      rest_state(nx, x0, x);
      double h = 0.5 * sgn[s] * PROBE_ANGLE, n = sqrt(1.0 + h * h);
      x[3] = 1.0 / n;
      x[4 + a] = h / n;
      if ((st = titop_sim_outputs(sim, 0.0, x, s == 0 ? y : yp)) < 0) return st;
    }
    d->Glos[2 * a] = (y[ix] - yp[ix]) / (2.0 * PROBE_ANGLE);
    d->Glos[2 * a + 1] = (y[iy] - yp[iy]) / (2.0 * PROBE_ANGLE);
  }
  d->has_los = 1;
  return TITOP_OK;
}

/* The FSM of the telescope whose LOS is LOS.thx/y: its commands "LOS.fsm_tip", "LOS.fsm_tilt" and the
 * static gain d(LOS)/d(mirror angle): the mirror's state displaced when the FSM has dynamics (its DC
 * gain from the command is 1), else the held command (a static FSM, the LFT's). */
static titop_status probe_fsm(titop_sim *sim, size_t nx, const double *x0, double *x, double *y, double *yp,
                              ctl_design *d) {
  static const char *const nm[2] = {"LOS.fsm_tip", "LOS.fsm_tilt"};
  size_t ix, iy, iu[2], is[2];
  titop_status st;
  if (!d->has_los || titop_sim_find(sim, TITOP_CHAN_OUTPUT, "LOS.thx", &ix) < 0 ||
      titop_sim_find(sim, TITOP_CHAN_OUTPUT, "LOS.thy", &iy) < 0 ||
      titop_sim_find(sim, TITOP_CHAN_INPUT, nm[0], &iu[0]) < 0 || titop_sim_find(sim, TITOP_CHAN_INPUT, nm[1], &iu[1]) < 0) {
    titop__err_reset();
    return TITOP_OK;
  }
  int dyn = titop_sim_find(sim, TITOP_CHAN_STATE, nm[0], &is[0]) == TITOP_OK &&
            titop_sim_find(sim, TITOP_CHAN_STATE, nm[1], &is[1]) == TITOP_OK;
  titop__err_reset();
  for (int k = 0; k < 2; k++) {
    for (int sgn = 0; sgn < 2; sgn++) {
      double h = sgn ? -PROBE_ANGLE : PROBE_ANGLE;
      rest_state(nx, x0, x);
      if (dyn) x[is[k]] = h;
      else if ((st = titop_sim_set_input(sim, nm[k], h)) < 0) return st;
      if ((st = titop_sim_outputs(sim, 0.0, x, sgn ? yp : y)) < 0) return st;
    }
    if (!dyn && (st = titop_sim_set_input(sim, nm[k], 0.0)) < 0) return st;
    d->Gfsm[2 * k] = (y[ix] - yp[ix]) / (2.0 * PROBE_ANGLE);
    d->Gfsm[2 * k + 1] = (y[iy] - yp[iy]) / (2.0 * PROBE_ANGLE);
    d->fu[k] = iu[k];
  }
  d->nf = 2;
  return TITOP_OK;
}

titop_status mission__design(titop_sim *sim, const unsigned char *is_thr, ctl_design *d) {
  titop_status st = TITOP_OK;
  size_t nx, nu, ny;
  double *x0 = NULL, *x = NULL, *dx = NULL, *u = NULL, *y = NULL, *yp = NULL, mass, G[3];
  unsigned mask = 0;
  memset(d, 0, sizeof *d);
  TITOP_TRY(titop_sim_dims(sim, &nx, &nu, &ny));
  TITOP_TRY(titop_sim_get_effects(sim, &mask));
  TITOP_TRY(titop__calloc(nx, sizeof *x0, &x0));
  TITOP_TRY(titop__calloc(nx, sizeof *x, &x));
  TITOP_TRY(titop__calloc(nx, sizeof *dx, &dx));
  TITOP_TRY(titop__calloc(nu + 1, sizeof *u, &u));
  TITOP_TRY(titop__calloc(ny + 1, sizeof *y, &y));
  TITOP_TRY(titop__calloc(ny + 1, sizeof *yp, &yp));
  TITOP_TRY(titop_sim_get_state(sim, nx, x0));
  TITOP_TRY(titop_sim_set_effects(sim, 0));
  TITOP_TRY(titop_sim_mass_properties(sim, &mass, G, d->J));
  TITOP_TRY(probe_wheels(sim, nx, nu, ny, x0, x, y, d));
  TITOP_TRY(probe_thrusters(sim, nx, nu, is_thr, x0, x, dx, u, G, d));
  TITOP_TRY(probe_los(sim, nx, ny, x0, x, y, yp, d));
  TITOP_TRY(probe_fsm(sim, nx, x0, x, y, yp, d));
done:
  if (x0) titop_sim_set_effects(sim, mask);
  free(x0);
  free(x);
  free(dx);
  free(u);
  free(y);
  free(yp);
  return st;
}

titop_status mission__mount(titop_sim *sim, size_t yq, double q[4]) {
  titop_status st = TITOP_OK;
  size_t nx, nu, ny;
  double *x0 = NULL, *x = NULL, *y = NULL;
  unsigned mask = 0;
  TITOP_TRY(titop_sim_dims(sim, &nx, &nu, &ny));
  TITOP_TRY(titop_sim_get_effects(sim, &mask));
  TITOP_TRY(titop__calloc(nx, sizeof *x0, &x0));
  TITOP_TRY(titop__calloc(nx, sizeof *x, &x));
  TITOP_TRY(titop__calloc(ny + 1, sizeof *y, &y));
  TITOP_TRY(titop_sim_get_state(sim, nx, x0));
  TITOP_TRY(titop_sim_set_effects(sim, 0));
  rest_state(nx, x0, x);
  TITOP_TRY(titop_sim_outputs(sim, 0.0, x, y));
  memcpy(q, y + yq, 4 * sizeof *q); /* sensor -> inertial with the body at the identity: the mount */
done:
  if (x0) titop_sim_set_effects(sim, mask);
  free(x0);
  free(x);
  free(y);
  return st;
}
