/* ctl_alloc.c -- actuator allocation of the baseline controllers (docs/mission.md section 5.3):
 * the thrusters' on-times by non-negative least squares (a nozzle only pushes).
 *
 * Lawson and Hanson, Solving Least Squares Problems (1974), chapter 23, algorithm NNLS: an
 * active-set method whose passive set P grows by the column of largest dual w = A^T (b - A x)
 * and shrinks when the unconstrained solution on P leaves the feasible set. The subproblems are
 * tiny (|P| <= m = 6 for a torque + force allocation) and solved by the normal equations with
 * Cholesky: the allocation matrices are well conditioned geometry, not data fits. */
#include <math.h>
#include <string.h>

#include "err.h"
#include "mission_internal.h"

#define NNLS_TOL 1e-12 /* dual and feasibility tolerance, relative to ||A^T b|| */

/* z_P = argmin ||A_P z - b|| by the normal equations (Cholesky); returns 0 when singular. */
static int solve_passive(size_t m, const double *A, const double *b, size_t k, const size_t *P, double *G,
                         double *r, double *z) {
  for (size_t i = 0; i < k; i++) {
    const double *ai = A + m * P[i];
    double s = 0.0;
    for (size_t l = 0; l < m; l++) s += ai[l] * b[l];
    r[i] = s;
    for (size_t j = 0; j <= i; j++) {
      const double *aj = A + m * P[j];
      double g = 0.0;
      for (size_t l = 0; l < m; l++) g += ai[l] * aj[l];
      G[i + k * j] = g;
    }
  }
  for (size_t j = 0; j < k; j++) { /* G = L L^T, lower triangle */
    double d = G[j + k * j];
    for (size_t l = 0; l < j; l++) d -= G[j + k * l] * G[j + k * l];
    if (!(d > 1e-14 * (G[j + k * j] + 1e-300))) return 0;
    d = sqrt(d);
    G[j + k * j] = d;
    for (size_t i = j + 1; i < k; i++) {
      double v = G[i + k * j];
      for (size_t l = 0; l < j; l++) v -= G[i + k * l] * G[j + k * l];
      G[i + k * j] = v / d;
    }
  }
  for (size_t i = 0; i < k; i++) { /* L y = r */
    double v = r[i];
    for (size_t l = 0; l < i; l++) v -= G[i + k * l] * z[l];
    z[i] = v / G[i + k * i];
  }
  for (size_t i = k; i-- > 0;) { /* L^T z = y */
    double v = z[i];
    for (size_t l = i + 1; l < k; l++) v -= G[l + k * i] * z[l];
    z[i] = v / G[i + k * i];
  }
  return 1;
}

titop_status ctl__nnls(size_t m, size_t n, const double *A, const double *b, double *x, double *work, size_t *iwork) {
  double *w = work, *res = w + n, *G = res + m, *r = G + n * n, *z = r + n, *zf = z + n;
  size_t *P = iwork, k = 0;
  unsigned char in[CTL_NNLS_NMAX] = {0};
  if (n > CTL_NNLS_NMAX) return titop__err_set(TITOP_E_DIM, "ctl__nnls", "n = %zu > %d", n, CTL_NNLS_NMAX);
  memset(x, 0, n * sizeof *x);
  double scale = 0.0;
  for (size_t j = 0; j < n; j++) {
    double s = 0.0;
    for (size_t l = 0; l < m; l++) s += A[l + m * j] * b[l];
    scale = fmax(scale, fabs(s));
  }
  double tol = NNLS_TOL * (scale + 1e-300);
  for (size_t iter = 0; iter < 3 * n; iter++) {
    for (size_t l = 0; l < m; l++) { /* res = b - A x */
      double v = b[l];
      for (size_t j = 0; j < n; j++) v -= A[l + m * j] * x[j];
      res[l] = v;
    }
    size_t t = n;
    double wmax = tol;
    for (size_t j = 0; j < n; j++) {
      double s = 0.0;
      for (size_t l = 0; l < m; l++) s += A[l + m * j] * res[l];
      w[j] = s;
      if (!in[j] && s > wmax) wmax = s, t = j;
    }
    if (t == n) return TITOP_OK; /* Kuhn-Tucker conditions hold */
    in[t] = 1;
    P[k++] = t;
    for (;;) {
      if (!solve_passive(m, A, b, k, P, G, r, z)) { /* the new column is dependent: drop it */
        in[t] = 0;
        k--;
        return TITOP_OK;
      }
      double alpha = 2.0;
      for (size_t i = 0; i < k; i++)
        if (z[i] <= 0.0) alpha = fmin(alpha, x[P[i]] / (x[P[i]] - z[i]));
      if (alpha > 1.0) break; /* z feasible */
      memset(zf, 0, n * sizeof *zf);
      for (size_t i = 0; i < k; i++) zf[P[i]] = z[i];
      size_t kk = 0;
      double xmax = 0.0;
      for (size_t i = 0; i < k; i++) {
        size_t j = P[i];
        x[j] += alpha * (zf[j] - x[j]);
        xmax = fmax(xmax, fabs(x[j]));
      }
      for (size_t i = 0; i < k; i++) { /* the columns that reached the bound leave P */
        size_t j = P[i];
        if (x[j] > 1e-14 * xmax) P[kk++] = j;
        else in[j] = 0, x[j] = 0.0;
      }
      k = kk;
      if (k == 0) break;
    }
    for (size_t i = 0; i < k; i++) x[P[i]] = z[i];
  }
  return titop__err_set(TITOP_E_NOCONV, "ctl__nnls", "no convergence in %zu iterations", 3 * n);
}
