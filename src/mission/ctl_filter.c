/* ctl_filter.c -- discrete second-order sections of the baseline controllers (roll-off and notch
 * filters, docs/mission.md section 5.2): Tustin's bilinear map with prewarping at the filter's
 * own frequency, so the notch sits exactly on the structural mode it targets (Franklin, Powell
 * and Workman, Digital Control of Dynamic Systems, 3rd ed., section 6.3.2). */
#include <math.h>

#include "mission_internal.h"

/* s = K (z - 1) / (z + 1), K = wn / tan(wn ts / 2): the numerator c2 s^2 + c1 s + c0 times
 * (z + 1)^2 / K^0 becomes (c2 K^2 + c1 K + c0) z^2 + 2 (c0 - c2 K^2) z + (c2 K^2 - c1 K + c0). */
static void tustin(ctl_biquad *f, double c2, double c1, double c0, double d1, double d0, double wn, double ts) {
  double K = wn / tan(0.5 * wn * ts), K2 = K * K;
  double a0 = K2 + d1 * K + d0;
  f->b0 = (c2 * K2 + c1 * K + c0) / a0;
  f->b1 = 2.0 * (c0 - c2 * K2) / a0;
  f->b2 = (c2 * K2 - c1 * K + c0) / a0;
  f->a1 = 2.0 * (d0 - K2) / a0;
  f->a2 = (K2 - d1 * K + d0) / a0;
  f->z1 = f->z2 = 0.0;
}

void ctl__biquad_lowpass(ctl_biquad *f, double wn, double zeta, double ts) {
  tustin(f, 0.0, 0.0, wn * wn, 2.0 * zeta * wn, wn * wn, wn, ts);
}

void ctl__biquad_notch(ctl_biquad *f, double wn, double zz, double zp, double ts) {
  tustin(f, 1.0, 2.0 * zz * wn, wn * wn, 2.0 * zp * wn, wn * wn, wn, ts);
}

double ctl__biquad_step(ctl_biquad *f, double x) {
  double y = f->b0 * x + f->z1;
  f->z1 = f->b1 * x - f->a1 * y + f->z2;
  f->z2 = f->b2 * x - f->a2 * y;
  return y;
}

void ctl__biquad_prime(ctl_biquad *f, double x) {
  double y = x * (f->b0 + f->b1 + f->b2) / (1.0 + f->a1 + f->a2); /* H(1) x */
  f->z2 = f->b2 * x - f->a2 * y;
  f->z1 = y - f->b0 * x;
}

void ctl__biquad_freq(const ctl_biquad *f, double w, double ts, double *re, double *im) {
  /* H = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2), z^-1 = e^{-j w ts} */
  double c1 = cos(w * ts), s1 = -sin(w * ts), c2 = cos(2.0 * w * ts), s2 = -sin(2.0 * w * ts);
  double nr = f->b0 + f->b1 * c1 + f->b2 * c2, ni = f->b1 * s1 + f->b2 * s2;
  double dr = 1.0 + f->a1 * c1 + f->a2 * c2, di = f->a1 * s1 + f->a2 * s2;
  double dd = dr * dr + di * di;
  *re = (nr * dr + ni * di) / dd;
  *im = (ni * dr - nr * di) / dd;
}
