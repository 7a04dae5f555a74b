/* pd_controller.c -- an example user controller for `titop sim --controller` (the C ABI of
 * titop/controller.h, docs/controller.md): a PD attitude law on a star tracker and a gyro,
 * applied with reaction wheels.
 *
 * Problem: hold the bus at the inertial attitude q_r = [1 0 0 0] (or track the mission's guidance
 * q_r, w_r with reference=mission). With the star tracker's quaternion q_s (sensor frame ->
 * inertial), its mount m (sensor -> bus), the bus attitude q = q_s (x) m^-1 and the gyro's rate
 * w (bus frame), the attitude error is the small rotation th = 2 sign(e0) e_1:3 of
 * e = q_r^-1 (x) q and the commanded bus torque
 *     T_c = -kp th - kd (w - w_r)                                             (N m)
 * A wheel of spin axis a_i (bus frame) driven by motor torque Tm_i puts -a_i Tm_i on the bus,
 * so the wheel commands are the minimum-norm Tm = -A^T (A A^T)^-1 T_c, A = [a_1 .. a_n] (3 x n,
 * rank 3). On a rigid bus of inertia J (about an axis, the rotors' spin inertia excluded) each
 * axis is J th'' = T_c: the second-order response th'' + (kd/J) th' + (kp/J) th = 0
 * (wn = sqrt(kp/J), zeta = kd / (2 sqrt(kp J))), sampled at `rate` with zero-order hold.
 * tests/cli/test_cli_sim.py checks the closed loop against that response computed exactly
 * (the discrete-time double integrator with the same hold).
 *
 * Arguments (--controller-args, blank-separated KEY=VALUE):
 *   kp=KP kd=KD        gains, N m/rad and N m s/rad (default 1, 1)
 *   rate=HZ            call rate (default 10)
 *   str=NAME gyro=NAME the sensors (default STR, GYR): outputs NAME.q0..q3 and NAME.wx..wz
 *   mount=Q0,Q1,Q2,Q3  the star tracker's mount quaternion, sensor -> bus (default identity)
 *   reference=mission  track mission.qref0..3 and mission.wref_x..z (`titop mission
 *                      --controller`, docs/mission.md section 5.4) instead of the identity
 *   wheel=CMD:AX,AY,AZ a wheel command (e.g. rw1.Tm) and its spin axis in the bus frame,
 *                      once per wheel (3 to 8 wheels)
 *   fail_at=T          (testing) return an error at t >= T;  nan_at=T  (testing) command NaN
 *   abort_at=T         (testing) abort() the process at t >= T: a controller that crashes
 *                      (`titop campaign` records the run as failed and goes on)
 *
 * Build: a shared module (CMake add_library(pd_controller MODULE ...)); it does not link with
 * libtitop. Run:
 *   titop sim spec.json --controller build/examples/pd_controller.so \
 *     --controller-args "kp=75 kd=105 wheel=rwx.Tm:1,0,0 wheel=rwy.Tm:0,1,0 wheel=rwz.Tm:0,0,1" -o run.mat
 */
#define TITOP_CONTROLLER_IMPLEMENTATION
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "titop/controller.h"

#define MAXW 8
#define NAMEW 64

typedef struct pd {
  double kp, kd, rate, fail_at, nan_at, abort_at, mount[4];
  int mission;
  size_t nw;
  double axis[MAXW][3];
  double pinv[MAXW][3]; /* -A^T (A A^T)^-1: Tm = pinv T_c */
  char sens[14][NAMEW + 8], act[MAXW][NAMEW];
  const char *sp[14], *ap[MAXW];
  titop_controller_desc *desc;
} pd;

static int fail(titop_controller_desc *d, const char *msg, const char *what) {
  snprintf(d->message, sizeof d->message, "%s%s%s", msg, what ? ": " : "", what ? what : "");
  return 1;
}

/* -A^T (A A^T)^-1 by the adjugate of the 3 x 3 A A^T; 0 if singular. */
static int allocation(pd *c) {
  double m[3][3] = {{0}}, inv[3][3];
  for (size_t i = 0; i < c->nw; i++)
    for (int r = 0; r < 3; r++)
      for (int s = 0; s < 3; s++) m[r][s] += c->axis[i][r] * c->axis[i][s];
  double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  if (!(fabs(det) > 1e-12)) return 0;
  for (int r = 0; r < 3; r++)
    for (int s = 0; s < 3; s++) {
      int r1 = (s + 1) % 3, r2 = (s + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
      inv[r][s] = (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) / det;
    }
  for (size_t i = 0; i < c->nw; i++)
    for (int s = 0; s < 3; s++) {
      double v = 0.0;
      for (int r = 0; r < 3; r++) v += c->axis[i][r] * inv[r][s];
      c->pinv[i][s] = -v;
    }
  return 1;
}

int titop_controller_init(titop_controller_desc *d) {
  if (d->abi_version != TITOP_CONTROLLER_ABI_VERSION) return fail(d, "unsupported controller ABI version", NULL);
  pd *c = calloc(1, sizeof *c);
  if (!c) return fail(d, "out of memory", NULL);
  d->state = c; /* freed by titop_controller_free, also after a failed init */
  c->kp = 1.0, c->kd = 1.0, c->rate = 10.0, c->fail_at = INFINITY, c->nan_at = INFINITY, c->abort_at = INFINITY;
  c->mount[0] = 1.0;
  c->desc = d;
  char str[NAMEW] = "STR", gyro[NAMEW] = "GYR";
  char *args = malloc(strlen(d->args) + 1);
  if (!args) return fail(d, "out of memory", NULL);
  strcpy(args, d->args);
  int bad = 0;
  for (char *tok = strtok(args, " \t\n"); tok && !bad; tok = strtok(NULL, " \t\n")) {
    char *eq = strchr(tok, '='), *end = NULL;
    if (!eq) {
      bad = fail(d, "expected KEY=VALUE", tok);
      break;
    }
    *eq = '\0';
    const char *key = tok, *val = eq + 1;
    double *num = strcmp(key, "kp") == 0 ? &c->kp : strcmp(key, "kd") == 0 ? &c->kd : strcmp(key, "rate") == 0 ? &c->rate
                  : strcmp(key, "fail_at") == 0 ? &c->fail_at : strcmp(key, "nan_at") == 0 ? &c->nan_at
                  : strcmp(key, "abort_at") == 0 ? &c->abort_at : NULL;
    if (num) {
      *num = strtod(val, &end);
      if (end == val || *end) bad = fail(d, "not a number", key);
    } else if (strcmp(key, "str") == 0 || strcmp(key, "gyro") == 0) {
      if (strlen(val) + 4 > NAMEW) bad = fail(d, "name too long", val);
      else strcpy(key[0] == 's' ? str : gyro, val);
    } else if (strcmp(key, "mount") == 0) {
      double *q = c->mount, n;
      if (sscanf(val, "%lf,%lf,%lf,%lf", &q[0], &q[1], &q[2], &q[3]) != 4 ||
          !((n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])) > 0.0))
        bad = fail(d, "mount: expected Q0,Q1,Q2,Q3 (non-zero)", val);
      else
        for (int k = 0; k < 4; k++) q[k] /= n;
    } else if (strcmp(key, "reference") == 0) {
      if (strcmp(val, "mission") != 0) bad = fail(d, "reference: expected mission", val);
      c->mission = 1;
    } else if (strcmp(key, "wheel") == 0) {
      const char *colon = strchr(val, ':');
      double *a = c->axis[c->nw];
      if (c->nw == MAXW) bad = fail(d, "more than 8 wheels", val);
      else if (!colon || (size_t)(colon - val) >= NAMEW || sscanf(colon + 1, "%lf,%lf,%lf", &a[0], &a[1], &a[2]) != 3)
        bad = fail(d, "wheel: expected CMD:AX,AY,AZ", val);
      else {
        double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        if (!(n > 0.0)) bad = fail(d, "wheel: zero axis", val);
        for (int k = 0; k < 3 && !bad; k++) a[k] /= n;
        memcpy(c->act[c->nw], val, (size_t)(colon - val));
        c->act[c->nw][colon - val] = '\0';
        c->ap[c->nw] = c->act[c->nw];
        c->nw++;
      }
    } else {
      bad = fail(d, "unknown argument", key);
    }
  }
  free(args);
  if (bad) return 1;
  if (c->nw < 3 || !allocation(c)) return fail(d, "need 3 or more wheels whose axes span 3-D (wheel=CMD:AX,AY,AZ)", NULL);
  static const char *const qs[4] = {"q0", "q1", "q2", "q3"}, *const ws[3] = {"wx", "wy", "wz"};
  for (int k = 0; k < 4; k++) snprintf(c->sens[k], sizeof c->sens[k], "%s.%s", str, qs[k]);
  for (int k = 0; k < 3; k++) snprintf(c->sens[4 + k], sizeof c->sens[4 + k], "%s.%s", gyro, ws[k]);
  static const char *const ref[7] = {"mission.qref0",  "mission.qref1",  "mission.qref2", "mission.qref3",
                                     "mission.wref_x", "mission.wref_y", "mission.wref_z"};
  for (int k = 0; k < 7 && c->mission; k++) snprintf(c->sens[7 + k], sizeof c->sens[7 + k], "%s", ref[k]);
  for (int k = 0; k < 14; k++) c->sp[k] = c->sens[k];
  d->rate = c->rate;
  d->ny = c->mission ? 14 : 7;
  d->sensors = c->sp;
  d->nu = c->nw;
  d->actuators = c->ap;
  return 0;
}

/* c = a (x) b, quaternions scalar first */
static void qmul(const double a[4], const double b[4], double c[4]) {
  c[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  c[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  c[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  c[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

int titop_controller_step(double t, size_t ny, const double *y, size_t nu, double *u, void *state) {
  pd *c = state;
  if (ny != (c->mission ? 14u : 7u) || nu != c->nw) return fail(c->desc, "unexpected sizes", NULL);
  if (t >= c->fail_at) return fail(c->desc, "fail_at reached (test)", NULL) + 1;
  double mi[4] = {c->mount[0], -c->mount[1], -c->mount[2], -c->mount[3]}, q[4], e[4], tc[3];
  double rc[4] = {1, 0, 0, 0}, wr[3] = {0, 0, 0};
  if (c->mission) {
    rc[0] = y[7], rc[1] = -y[8], rc[2] = -y[9], rc[3] = -y[10];
    wr[0] = y[11], wr[1] = y[12], wr[2] = y[13];
  }
  qmul(y, mi, q);  /* bus -> inertial */
  qmul(rc, q, e);  /* the bus relative to the reference */
  double sg = e[0] < 0.0 ? -1.0 : 1.0;
  for (int k = 0; k < 3; k++) tc[k] = -c->kp * 2.0 * sg * e[1 + k] - c->kd * (y[4 + k] - wr[k]);
  for (size_t i = 0; i < c->nw; i++) u[i] = c->pinv[i][0] * tc[0] + c->pinv[i][1] * tc[1] + c->pinv[i][2] * tc[2];
  if (t >= c->nan_at) u[0] = NAN;
  if (t >= c->abort_at) abort();
  return 0;
}

void titop_controller_free(void *state) { free(state); }
