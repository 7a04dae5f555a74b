/* ctl_quat.c -- the quaternion algebra of the mission and its laws (scalar first, Hamilton
 * product; q maps the body frame to the inertial one, as the simulator's, docs/simulator.md 1). */
#include <math.h>

#include "mission_internal.h"

void ctl__qmul(const double a[4], const double b[4], double c[4]) {
  c[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  c[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  c[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  c[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

void ctl__qnorm(double q[4]) {
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; i++) q[i] /= n;
}

void ctl__qerr(const double a[4], const double b[4], double e[3]) {
  double ac[4] = {a[0], -a[1], -a[2], -a[3]}, qe[4];
  ctl__qmul(ac, b, qe);
  double n = sqrt(qe[0] * qe[0] + qe[1] * qe[1] + qe[2] * qe[2] + qe[3] * qe[3]);
  double s = (qe[0] < 0.0 ? -2.0 : 2.0) / n;
  for (int i = 0; i < 3; i++) e[i] = s * qe[1 + i];
}

void ctl__qdcm(const double q[4], double R[9]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  R[0] = 1 - 2 * (y * y + z * z), R[3] = 2 * (x * y - w * z), R[6] = 2 * (x * z + w * y);
  R[1] = 2 * (x * y + w * z), R[4] = 1 - 2 * (x * x + z * z), R[7] = 2 * (y * z - w * x);
  R[2] = 2 * (x * z - w * y), R[5] = 2 * (y * z + w * x), R[8] = 1 - 2 * (x * x + y * y);
}
