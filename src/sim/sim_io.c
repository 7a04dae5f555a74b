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
