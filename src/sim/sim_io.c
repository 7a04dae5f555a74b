/* sim_io.c -- small queries of the simulation's settings used by its interfaces (the titop
 * command, the Python binding, the benchmark): the integrator and its time grid. */
#include <math.h>

#include "err.h"
#include "sim_internal.h"

titop_status titop_sim_get_method(const titop_sim *s, titop_sim_method *method, double *step, double *rtol,
                                  double *atol) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  if (method) *method = s->method;
  if (step) *step = s->step;
  if (rtol) *rtol = s->rtol;
  if (atol) *atol = s->atol;
  return TITOP_OK;
}

titop_status titop_sim_mass_properties(titop_sim *s, double *mass, double G[3], double J[9]) {
  TITOP_ENTER();
  if (!s) TITOP_FAIL(TITOP_E_NULL, "sim is NULL");
  double M, Gn[3], Jn[9], A[9];
  sim__kinematics(s, s->t, s->x);
  sim__composite(s, &M, Gn, Jn);
  sim__quat_dcm(s->x + 3, A); /* root -> inertial; the root's origin is r = x[0..2] */
  double d[3] = {Gn[0] - s->x[0], Gn[1] - s->x[1], Gn[2] - s->x[2]};
  if (mass) *mass = M;
  if (G)
    for (int a = 0; a < 3; a++) G[a] = A[3 * a] * d[0] + A[3 * a + 1] * d[1] + A[3 * a + 2] * d[2]; /* A^T d */
  if (J)
    for (int a = 0; a < 3; a++) /* A^T J_N A */
      for (int b = 0; b < 3; b++) {
        double v = 0.0;
        for (int i = 0; i < 3; i++)
          for (int k = 0; k < 3; k++) v += A[i + 3 * a] * Jn[i + 3 * k] * A[k + 3 * b];
        J[a + 3 * b] = v;
      }
  return TITOP_OK;
}
