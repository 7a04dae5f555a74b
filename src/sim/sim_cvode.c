/* sim_cvode.c -- integration by SUNDIALS CVODE (Hindmarsh et al., "SUNDIALS: Suite of
 * nonlinear and differential/algebraic equation solvers", ACM TOMS 31(3), 2005; CVODE user
 * guide v6.4): variable-order Adams-Moulton with Newton iterations on a dense difference-
 * quotient Jacobian. The solver is restarted (CVodeReInit) whenever the held commands jump,
 * and stopped exactly at each grid time (CVodeSetStopTime) so that it never evaluates the
 * right-hand side beyond a command change. Its error handler is silenced: the library never
 * prints (STYLE C4); failures come back as TITOP_E_NOCONV with CVODE's flag name.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "err.h"
#include "sim_internal.h"

/* Algorithmic constants: at most CV_MAX_STEPS internal steps per grid interval. */
#define CV_MAX_STEPS 100000L

typedef struct sim_cv {
  SUNContext ctx;
  void *mem;
  N_Vector y;
  SUNMatrix a;
  SUNLinearSolver ls;
  titop_status rhs_status; /* a failure inside the right-hand side */
} sim_cv;

static void silent(int code, const char *module, const char *function, char *msg, void *data) {
  (void)code;
  (void)module;
  (void)function;
  (void)msg;
  (void)data;
}

static int rhs(realtype t, N_Vector y, N_Vector yd, void *user) {
  titop_sim *s = user;
  sim_cv *cv = s->cv;
  const double *x = N_VGetArrayPointer(y);
  for (size_t i = 0; i < s->nx; i++)
    if (!isfinite(x[i])) return 1; /* recoverable: CVODE retries with a smaller step */
  titop_status st = sim__deriv(s, t, x, s->u, N_VGetArrayPointer(yd));
  if (st < 0) {
    cv->rhs_status = st;
    return -1;
  }
  return 0;
}

void sim__cvode_free(titop_sim *s) {
  sim_cv *cv = s->cv;
  if (!cv) return;
  if (cv->mem) CVodeFree(&cv->mem);
  if (cv->ls) SUNLinSolFree(cv->ls);
  if (cv->a) SUNMatDestroy(cv->a);
  if (cv->y) N_VDestroy(cv->y);
  if (cv->ctx) SUNContext_Free(&cv->ctx);
  free(cv);
  s->cv = NULL;
}

static titop_status setup(titop_sim *s) {
  sim_cv *cv = calloc(1, sizeof *cv);
  if (!cv) TITOP_FAIL(TITOP_E_NOMEM, "out of memory");
  s->cv = cv;
  int f = SUNContext_Create(NULL, &cv->ctx);
  if (f == 0) cv->y = N_VNew_Serial((sunindextype)s->nx, cv->ctx);
  if (cv->y) {
    memcpy(N_VGetArrayPointer(cv->y), s->x, s->nx * sizeof *s->x);
    cv->mem = CVodeCreate(CV_ADAMS, cv->ctx);
  }
  if (cv->mem) cv->a = SUNDenseMatrix((sunindextype)s->nx, (sunindextype)s->nx, cv->ctx);
  if (cv->a) cv->ls = SUNLinSol_Dense(cv->y, cv->a, cv->ctx);
  if (!cv->ls) {
    sim__cvode_free(s);
    TITOP_FAIL(TITOP_E_NOMEM, "CVODE: cannot create the solver");
  }
  f = CVodeSetErrHandlerFn(cv->mem, silent, NULL);
  if (f == CV_SUCCESS) f = CVodeInit(cv->mem, rhs, s->t, cv->y);
  if (f == CV_SUCCESS) f = CVodeSStolerances(cv->mem, s->rtol, s->atol);
  if (f == CV_SUCCESS) f = CVodeSetUserData(cv->mem, s);
  if (f == CV_SUCCESS) f = CVodeSetLinearSolver(cv->mem, cv->ls, cv->a);
  if (f == CV_SUCCESS) f = CVodeSetMaxNumSteps(cv->mem, CV_MAX_STEPS);
  if (f != CV_SUCCESS) {
    char name[64], *fn = CVodeGetReturnFlagName(f);
    snprintf(name, sizeof name, "%s", fn ? fn : "?");
    free(fn);
    sim__cvode_free(s);
    TITOP_FAIL(TITOP_E_NOCONV, "CVODE set-up failed: %s", name);
  }
  return TITOP_OK;
}

titop_status sim__cvode_advance(titop_sim *s, double tout, int reinit) {
  titop_status st;
  if (!s->cv) {
    if ((st = setup(s)) < 0) return st;
  } else if (reinit) {
    memcpy(N_VGetArrayPointer(((sim_cv *)s->cv)->y), s->x, s->nx * sizeof *s->x);
    if (CVodeReInit(((sim_cv *)s->cv)->mem, s->t, ((sim_cv *)s->cv)->y) != CV_SUCCESS)
      TITOP_FAIL(TITOP_E_NOCONV, "CVODE: restart at t = %.17g failed", s->t);
  }
  sim_cv *cv = s->cv;
  cv->rhs_status = TITOP_OK;
  realtype tret = s->t;
  int f = CVodeSetStopTime(cv->mem, tout);
  if (f == CV_SUCCESS) f = CVode(cv->mem, tout, cv->y, &tret, CV_NORMAL);
  if (f < 0) {
    if (cv->rhs_status < 0) return titop__err_wrap(cv->rhs_status, "titop_sim_run");
    char name[64], *fn = CVodeGetReturnFlagName(f);
    snprintf(name, sizeof name, "%s", fn ? fn : "?");
    free(fn);
    TITOP_FAIL(TITOP_E_NOCONV, "CVODE failed at t = %.17g: %s", (double)tret, name);
  }
  memcpy(s->x, N_VGetArrayPointer(cv->y), s->nx * sizeof *s->x);
  return TITOP_OK;
}
