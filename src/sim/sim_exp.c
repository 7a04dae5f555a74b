/* sim_exp.c -- the exponential Runge-Kutta integrator TITOP_SIM_EXPRK4 (docs/simulator.md (S7b)):
 * the state's positions and speeds y = x[7..] obey y' = L y + N(t, x), with L the position and speed
 * block of the model linearised at the state of the run's first step (titop_sim_linearize) and
 * N = f - L y the remainder (the nonlinear coupling, the commands, the effects). ETDRK4 integrates
 * the linear part exactly through e^{hL} and the phi-functions phi_k(hL), and N by four stages,
 * so the step is bounded by the remainder's dynamics, not by the stiff isolator and structural
 * modes of L; it is exact for a linear model under constant commands. The root's position and
 * quaternion (no linear part: phi_k(0) = 1/k!) take the classical RK4 stages.
 *
 * References: S. M. Cox, P. C. Matthews, "Exponential time differencing for stiff systems",
 * J. Comput. Phys. 176, 2002, eqs. (26)-(29) (ETDRK4); M. Hochbruck, A. Ostermann, "Exponential
 * integrators", Acta Numerica 19, 2010, section 2.3 (the coefficients as phi-functions); the
 * phi-functions by scaling and modified squaring, phi_k(2z) = 2^-k (e^z phi_k(z) + sum_{j=1..k}
 * phi_j(z) / (k-j)!), B. Skaflestad, W. M. Wright, "The scaling and modified squaring method for
 * matrix functions related to the exponential", Appl. Numer. Math. 59, 2009, with a Taylor series
 * at the scaled argument.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cblas.h>
#include <lapacke.h>

#include "err.h"
#include "sim_internal.h"

/* ---- algorithmic constants ------------------------------------------------------------------------
 * TAYLOR_NORM  ||hL / 2^s||_inf <= TAYLOR_NORM after scaling: the Taylor series of phi_3 then
 *              converges as TAYLOR_NORM^k / (k + 3)!;
 * TAYLOR_TERMS its terms: TAYLOR_NORM^15 / 18! = 4.8e-21, below round-off.
 * SUB_TOL      relative difference from the run's step below which a step takes the stored matrices:
 *              the grid times t0 + k h differ from multiples of h by round-off only.              */
#define TAYLOR_NORM 0.5
#define TAYLOR_TERMS 15
#define SUB_TOL 1e-9
#define EXP_RELIN 20.0 /* s of simulated time between two linearisations (L) */

/* The stored matrices of one step h, each m x m (sim_internal.h xe), then the pose's row blocks,
 * each 6 x m (ld 6): the root speeds' rows (y index nd..nd+5) of the phi_{k+1} matrices that carry
 * the exact integral of the linear part into the pose (see pose_rows). */
enum { XE_E2, XE_P, XE_E, XE_G1, XE_G2, XE_G3, XE_N };
enum { XR_E2, XR_P, XR_E, XR_G1, XR_G2, XR_G3, XR_N };

/* c = a b (m x m) */
static void mm(size_t m, const double *a, const double *b, double *c) {
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)m, (int)m, (int)m, 1.0, a, (int)m, b, (int)m, 0.0, c,
              (int)m);
}

/* rows nd..nd+5 of alpha a (m x m) into r (6 x m, ld 6) */
static void root_rows(size_t m, size_t nd, double alpha, const double *a, double *r) {
  for (size_t j = 0; j < m; j++)
    for (size_t i = 0; i < 6; i++) r[i + 6 * j] = alpha * a[nd + i + m * j];
}

/* The ETDRK4 matrices of the step h into e (XE_N blocks of m x m, then XR_N blocks of 6 x m):
 * e^{hL/2}, (h/2) phi_1(hL/2), e^{hL}, h (phi_1 - 3 phi_2 + 4 phi_3), 2 h (phi_2 - 2 phi_3),
 * h (4 phi_3 - phi_2) at hL (Cox-Matthews (26)-(29) in the phi form of Hochbruck-Ostermann
 * (2.35)); the pose's blocks are the same with every phi_k replaced by h phi_{k+1} (the top-right
 * block of phi_k(h W), W = [0 C; 0 L]). phi_4 of B = hL / 2^s by Horner's rule on its Taylor
 * series, phi_{k-1} = B phi_k + I / (k-1)!, then s modified squarings (Skaflestad-Wright); the one
 * before last gives the half step. Workspace s->xw: 7 m^2, s->xv + 4 m: the balancing. */
static void etd_matrices(titop_sim *s, double h, double *e) {
  size_t m = s->nx - 7, mm2 = m * m, nd = s->ndof;
  double *b = s->xw, *f[5], *t = s->xw + 6 * mm2, nrm = 0.0, *r = e + XE_N * mm2, *dsc = s->xv + 4 * m;
  for (int k = 0; k < 5; k++) f[k] = s->xw + (size_t)(k + 1) * mm2;
  /* balance: B = D^-1 L D with D the powers of 2 of LAPACK dgebal (exact in binary), so that the
   * positions' and speeds' units do not inflate the norm and the number of squarings; then
   * phi_k(L) = D phi_k(B) D^-1 */
  memcpy(b, s->xl, mm2 * sizeof *b);
  lapack_int ilo, ihi;
  LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'S', (lapack_int)m, b, (lapack_int)m, &ilo, &ihi, dsc);
  for (size_t i = 0; i < m; i++) {
    double rs = 0.0;
    for (size_t j = 0; j < m; j++) rs += fabs(b[i + m * j]);
    nrm = fmax(nrm, h * rs);
  }
  int sq = nrm > TAYLOR_NORM ? (int)ceil(log2(nrm / TAYLOR_NORM)) : 0;
  if (sq < 1) sq = 1; /* the half step is the squaring before last */
  double sc = ldexp(h, -sq), fact = 1.0;
  for (size_t i = 0; i < mm2; i++) b[i] *= sc;
  for (int k = 1; k < TAYLOR_TERMS + 4; k++) fact *= k; /* (TAYLOR_TERMS + 3)! */
  memset(f[4], 0, mm2 * sizeof *t);
  for (size_t i = 0; i < m; i++) f[4][i + m * i] = 1.0 / fact;
  for (int k = TAYLOR_TERMS - 2; k >= 0; k--) { /* phi_4 = sum_k B^k / (k + 4)! */
    fact /= k + 5; /* now 1 / (k + 4)! */
    mm(m, b, f[4], t);
    memcpy(f[4], t, mm2 * sizeof *t);
    for (size_t i = 0; i < m; i++) f[4][i + m * i] += 1.0 / fact;
  }
  for (int k = 3; k >= 0; k--) { /* phi_k = B phi_{k+1} + I / k! */
    mm(m, b, f[k + 1], f[k]);
    for (size_t i = 0; i < m; i++) f[k][i + m * i] += k == 3 ? 1.0 / 6.0 : k == 2 ? 0.5 : 1.0;
  }
  static const double ifact[4] = {1.0, 1.0, 0.5, 1.0 / 6.0}; /* 1 / (k - j)!, k - j = 0..3 */
  for (int q = 0; q < sq; q++) {
    if (q == sq - 1) { /* phi at hL / 2 */
      memcpy(e + XE_E2 * mm2, f[0], mm2 * sizeof *t);
      for (size_t i = 0; i < mm2; i++) e[XE_P * mm2 + i] = 0.5 * h * f[1][i];
      root_rows(m, nd, 0.5 * h, f[1], r + XR_E2 * 6 * m);
      root_rows(m, nd, 0.25 * h * h, f[2], r + XR_P * 6 * m);
    }
    for (int k = 4; k >= 1; k--) { /* phi_k(2z) = 2^-k (e^z phi_k(z) + sum_{j=1..k} phi_j(z) / (k - j)!) */
      mm(m, f[0], f[k], t);
      for (size_t i = 0; i < mm2; i++) {
        double v = t[i];
        for (int j = 1; j <= k; j++) v += ifact[k - j] * f[j][i];
        f[k][i] = ldexp(v, -k);
      }
    }
    mm(m, f[0], f[0], t);
    memcpy(f[0], t, mm2 * sizeof *t);
  }
  memcpy(e + XE_E * mm2, f[0], mm2 * sizeof *t);
  for (size_t i = 0; i < mm2; i++) {
    e[XE_G1 * mm2 + i] = h * (f[1][i] - 3.0 * f[2][i] + 4.0 * f[3][i]);
    e[XE_G2 * mm2 + i] = 2.0 * h * (f[2][i] - 2.0 * f[3][i]);
    e[XE_G3 * mm2 + i] = h * (4.0 * f[3][i] - f[2][i]);
    t[i] = f[2][i] - 3.0 * f[3][i] + 4.0 * f[4][i];
  }
  root_rows(m, nd, h, f[1], r + XR_E * 6 * m);
  root_rows(m, nd, h * h, t, r + XR_G1 * 6 * m);
  for (size_t i = 0; i < mm2; i++) t[i] = f[3][i] - 2.0 * f[4][i];
  root_rows(m, nd, 2.0 * h * h, t, r + XR_G2 * 6 * m);
  for (size_t i = 0; i < mm2; i++) t[i] = 4.0 * f[4][i] - f[3][i];
  root_rows(m, nd, h * h, t, r + XR_G3 * 6 * m);
  for (int k = 0; k < XE_N; k++) /* undo the balancing: entry (i, j) times d_i / d_j */
    for (size_t j = 0; j < m; j++)
      for (size_t i = 0; i < m; i++) e[(size_t)k * mm2 + i + m * j] *= dsc[i] / dsc[j];
  for (int k = 0; k < XR_N; k++)
    for (size_t j = 0; j < m; j++)
      for (size_t i = 0; i < 6; i++) r[(size_t)k * 6 * m + i + 6 * j] *= dsc[nd + i] / dsc[j];
}

/* L from the linearisation at the current state (the rows and columns of z = [r; th; y] past the
 * root's pose, titop_sim_linearize) and the matrices of the run's step; once per method setting. */
static titop_status setup(titop_sim *s) {
  size_t m = s->nx - 7, mm2 = m * m;
  titop_status st = TITOP_OK;
  titop_ss *g = NULL;
  titop_mat a;
  if (!s->xl && (st = titop__calloc(mm2, sizeof *s->xl, &s->xl)) >= 0 &&
      (st = titop__calloc(XE_N * mm2 + XR_N * 6 * m, sizeof *s->xe, &s->xe)) >= 0 &&
      (st = titop__calloc(XE_N * mm2 + XR_N * 6 * m, sizeof *s->xe1, &s->xe1)) >= 0 &&
      (st = titop__calloc(7 * mm2, sizeof *s->xw, &s->xw)) >= 0)
    st = titop__calloc(5 * m, sizeof *s->xv, &s->xv);
  if (st < 0) return titop__err_wrap(st, "titop_sim_run");
  if ((st = titop_sim_linearize(s, &g)) < 0 || (st = titop_ss_get_abcd(g, &a, NULL, NULL, NULL)) < 0) {
    titop_ss_free(g);
    return titop__err_wrap(st, "titop_sim_run");
  }
  for (size_t j = 0; j < m; j++)
    for (size_t i = 0; i < m; i++) s->xl[i + m * j] = TITOP_MAT(&a, 6 + i, 6 + j);
  titop_ss_free(g);
  etd_matrices(s, s->step, s->xe);
  s->xh = s->step;
  s->xt0 = s->t;
  return TITOP_OK;
}

/* ---- exported ------------------------------------------------------------------------------------ */

void sim__exp_reset(titop_sim *s) { s->xh = 0.0; }

void sim__exp_free(titop_sim *s) {
  free(s->xl);
  free(s->xe);
  free(s->xe1);
  free(s->xw);
  free(s->xv);
  s->xl = s->xe = s->xe1 = s->xw = s->xv = NULL;
  s->xh = 0.0;
}

/* o = alpha a v + beta o (a m x m) */
static void gemv(size_t m, double alpha, const double *a, const double *v, double beta, double *o) {
  cblas_dgemv(CblasColMajor, CblasNoTrans, (int)m, (int)m, alpha, a, (int)m, v, 1, beta, o, 1);
}

/* The stage: f at (t, xt) with the remainder N = f_y - L y in place of its y part and, in its pose
 * part, N_p = f_p - C y (C: pose_lin). */
static titop_status stage(titop_sim *s, const double c[42], double t, const double *xt, double *k) {
  titop_status st;
  if ((st = sim__check_state(s, xt, t)) < 0 || (st = sim__deriv(s, t, xt, s->u, k)) < 0) return st;
  gemv(s->nx - 7, -1.0, s->xl, xt + 7, 1.0, k + 7);
  cblas_dgemv(CblasColMajor, CblasNoTrans, 7, 6, -1.0, c, 7, xt + 7 + s->ndof, 1, 1.0, k, 1);
  return TITOP_OK;
}

/* The pose's linear part at the step's start: r' = A(q_n) v, q' = G(q_n) w / 2 (the rows of (S1)
 * with q frozen), C (7 x 6) on the root's speeds. */
static void pose_lin(const double *q, double c[42]) {
  double a[9];
  sim__quat_dcm(q, a);
  memset(c, 0, 42 * sizeof *c);
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) c[i + 7 * j] = a[i + 3 * j];
  const double g[12] = {-q[1], q[0], q[3], -q[2], -q[2], -q[3], q[0], q[1], -q[3], q[2], -q[1], q[0]};
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 4; i++) c[3 + i + 7 * (3 + j)] = 0.5 * g[i + 4 * j];
}

/* p += C (sum_i R_i v_i): the exact integral of the linear part carried into the pose by the row
 * blocks R_i (6 x m) of the stored matrices. */
static void pose_rows(const titop_sim *s, const double c[42], const double *e, int n, const int *blk,
                      const double *const *v, double *p) {
  size_t m = s->nx - 7;
  double w[6] = {0};
  for (int i = 0; i < n; i++)
    cblas_dgemv(CblasColMajor, CblasNoTrans, 6, (int)m, 1.0, e + XE_N * m * m + (size_t)blk[i] * 6 * m, 6, v[i], 1, 1.0, w, 1);
  cblas_dgemv(CblasColMajor, CblasNoTrans, 7, 6, 1.0, c, 7, w, 1, 1.0, p, 1);
}

titop_status sim__exp_step(titop_sim *s, double t, double h) {
  titop_status st;
  /* L again every EXP_RELIN s: the configuration drifts (the arrays turn, the wheels change speed,
   * the attitude slews), and the remainder f - L x treated explicitly must stay non-stiff */
  if ((s->xh != s->step || t - s->xt0 >= EXP_RELIN) && (st = setup(s)) < 0) return st;
  size_t nx = s->nx, m = nx - 7, mm2 = m * m;
  const double *e = s->xe;
  if (fabs(h - s->step) > SUB_TOL * s->step) { /* a sub-step ended by a thruster's valve edge (sim_thr.c) */
    etd_matrices(s, h, s->xe1);
    e = s->xe1;
  }
  const double *E2 = e + XE_E2 * mm2, *P = e + XE_P * mm2;
  double *x = s->x, *xt = s->xt, *y = x + 7, *yt = xt + 7, *ey = s->xv, *ya = ey + m, *w = ya + m, *w2 = w + m;
  double *k1 = s->k1, *k2 = s->k2, *k3 = s->k3, *k4 = s->k4, *n1 = k1 + 7, *n2 = k2 + 7, *n3 = k3 + 7, *n4 = k4 + 7;
  double c[42], pa[7];
  pose_lin(x + 3, c);
  if ((st = stage(s, c, t, x, k1)) < 0) return st;
  /* a = E2 y + P N1 */
  gemv(m, 1.0, E2, y, 0.0, ey);
  memcpy(ya, ey, m * sizeof *ya);
  gemv(m, 1.0, P, n1, 1.0, ya);
  for (size_t i = 0; i < 7; i++) pa[i] = x[i] + 0.5 * h * k1[i];
  pose_rows(s, c, e, 2, (const int[]){XR_E2, XR_P}, (const double *const[]){y, n1}, pa);
  memcpy(xt, pa, sizeof pa);
  memcpy(yt, ya, m * sizeof *yt);
  if ((st = stage(s, c, t + 0.5 * h, xt, k2)) < 0) return st;
  /* b = E2 y + P N(a) */
  for (size_t i = 0; i < 7; i++) xt[i] = x[i] + 0.5 * h * k2[i];
  pose_rows(s, c, e, 2, (const int[]){XR_E2, XR_P}, (const double *const[]){y, n2}, xt);
  memcpy(yt, ey, m * sizeof *yt);
  gemv(m, 1.0, P, n2, 1.0, yt);
  if ((st = stage(s, c, t + 0.5 * h, xt, k3)) < 0) return st;
  /* c = E2 a + P (2 N(b) - N1) */
  for (size_t i = 0; i < 7; i++) xt[i] = pa[i] + 0.5 * h * (2.0 * k3[i] - k1[i]);
  for (size_t i = 0; i < m; i++) w[i] = 2.0 * n3[i] - n1[i];
  pose_rows(s, c, e, 2, (const int[]){XR_E2, XR_P}, (const double *const[]){ya, w}, xt);
  gemv(m, 1.0, E2, ya, 0.0, yt);
  gemv(m, 1.0, P, w, 1.0, yt);
  if ((st = stage(s, c, t + h, xt, k4)) < 0) return st;
  /* y+ = E y + G1 N1 + G2 (N(a) + N(b)) + G3 N(c) */
  for (size_t i = 0; i < 7; i++) xt[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  for (size_t i = 0; i < m; i++) w2[i] = n2[i] + n3[i];
  pose_rows(s, c, e, 4, (const int[]){XR_E, XR_G1, XR_G2, XR_G3}, (const double *const[]){y, n1, w2, n4}, xt);
  gemv(m, 1.0, e + XE_E * mm2, y, 0.0, yt);
  gemv(m, 1.0, e + XE_G1 * mm2, n1, 1.0, yt);
  gemv(m, 1.0, e + XE_G2 * mm2, w2, 1.0, yt);
  gemv(m, 1.0, e + XE_G3 * mm2, n4, 1.0, yt);
  if ((st = sim__check_state(s, xt, t + h)) < 0) return st;
  memcpy(x, xt, nx * sizeof *x);
  return TITOP_OK;
}
