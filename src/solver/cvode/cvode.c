/* crossdyn: the CVODE cross-check. With Hertz contact the residual system of
 * solver/bsys is a plain ODE with a constant diagonal mass matrix,
 * y' = -F(t, y, 0) / M, integrated by CVODE's BDF with KLU, the analytic
 * Jacobian -(dF/dy) / M and stability-limit detection (orders 3-5 stay
 * usable near the imaginary axis). An integrator independent of IDA for the
 * same semi-discrete model. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "core/clock_impl.h"
#include "solver/dense/dense_impl.h"
#include "solver/linsol/linsol_impl.h"
#include "solver/odeform/odeform_impl.h"
#include "solver/solvers_impl.h"

typedef struct {
  xd_bsys sys;
  SUNContext ctx;
  void *mem;
  xd_odeform ode;
  N_Vector y;
  SUNMatrix J;
  SUNLinearSolver LS;
  char msg[XD_SOLVER_MSG_MAX];
  xd_error_weights ew;
  double *z; /* scratch (N + 1): the initial static deflection */
} cv_run;

static int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void *data) {
  return xd_odeform_rhs(&((cv_run *)data)->ode, t, y, ydot);
}

static int jac_fn(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J,
                  void *data, N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)fy, (void)t1, (void)t2, (void)t3;
  xd_odeform_jac(&((cv_run *)data)->ode, t, y, J);
  return 0;
}

static int root_fn(sunrealtype t, N_Vector y, sunrealtype *g, void *data) {
  g[0] = xd_odeform_root(&((cv_run *)data)->ode, t, y);
  return 0;
}

static int ewt_fn(N_Vector y, N_Vector ewt, void *data) {
  cv_run *R = data;
  return xd_error_weights_eval(&R->ew, &R->sys, N_VGetArrayPointer(y),
                               N_VGetArrayPointer(ewt));
}

static int check(cv_run *R, int flag, const char *what, xd_error *err) {
  if (flag >= 0) return XD_OK;
  sunrealtype t = 0.0;
  if (R->mem) CVodeGetCurrentTime(R->mem, &t);
  /* the flag's name is malloc'ed by SUNDIALS: bsys frees it */
  return xd_bsys_fail(&R->sys, what, t, CVodeGetReturnFlagName(flag), R->msg, err);
}

static void cv_free(cv_run *R) {
  if (R->mem) CVodeFree(&R->mem);
  if (R->LS) SUNLinSolFree(R->LS);
  if (R->J) SUNMatDestroy(R->J);
  if (R->y) N_VDestroy(R->y);
  xd_odeform_free(&R->ode);
  if (R->ctx) SUNContext_Free(&R->ctx);
  free(R->z);
  xd_bsys_free(&R->sys);
}

static int setup(cv_run *R, const xd_params *par, xd_error *err) {
  xd_bsys *s = &R->sys;
  const sunindextype nv = s->nv;
  if (SUNContext_Create(NULL, &R->ctx) != 0)
    return xd_error_set(err, XD_ERR_LIB, "SUNContext_Create failed");
  R->y = N_VNew_Serial(nv, R->ctx);
  R->J = SUNSparseMatrix(nv, nv, xd_bsys_nnz(s), CSC_MAT, R->ctx);
  if (R->J) xd_bsys_matrix_fast(R->J);
  R->mem = CVodeCreate(CV_BDF, R->ctx);
  if (!R->y || !R->J || !R->mem)
    return xd_error_set(err, XD_ERR_NOMEM, "CVODE: out of memory");
  /* the library's vector loops are built at -O0 on Debian 12 (bsys_nvec.c) */
  xd_bsys_nvector_fast(R->y);
  XD_TRY(xd_odeform_init(&R->ode, s, par, R->ctx, err));
  XD_TRY(xd_linsol_create(par->solver.linear_solver, s, R->y, R->J, R->ctx,
                          &R->LS, err));
  return XD_OK;
}

static int start(cv_run *R, const xd_params *par, double t0, xd_error *err) {
  void *m = R->mem;
  XD_TRY(check(R, CVodeInit(m, rhs_fn, t0, R->y), "CVodeInit", err));
  XD_TRY(check(R, CVodeSetErrHandlerFn(m, xd_dense_keep_message, R->msg),
               "set-up", err));
  XD_TRY(check(R, CVodeSetUserData(m, R), "CVodeSetUserData", err));
  xd_error_weights_init(&R->ew, &R->sys, par->solver.rtol,
                        N_VGetArrayPointer(R->ode.atol));
  XD_TRY(check(R, CVodeWFtolerances(m, ewt_fn), "CVodeWFtolerances", err));
  XD_TRY(check(R, CVodeSetLinearSolver(m, R->LS, R->J), "linear solver", err));
  XD_TRY(check(R, CVodeSetJacFn(m, jac_fn), "CVodeSetJacFn", err));
  XD_TRY(check(R, CVodeSetMaxOrd(m, (int)par->solver.max_order), "max order",
               err));
  XD_TRY(check(R, CVodeSetStabLimDet(m, SUNTRUE), "CVodeSetStabLimDet", err));
  XD_TRY(check(R, CVodeSetMaxNumSteps(m, 1000000), "max steps", err));
  return check(R, CVodeRootInit(m, 1, root_fn), "CVodeRootInit", err);
}

static void stats(cv_run *R, xd_solver_stats *st) {
  long v[7] = {0};
  CVodeGetNumSteps(R->mem, &v[0]);
  CVodeGetNumRhsEvals(R->mem, &v[1]);
  CVodeGetNumJacEvals(R->mem, &v[2]);
  CVodeGetNumLinSolvSetups(R->mem, &v[3]);
  CVodeGetNumNonlinSolvIters(R->mem, &v[4]);
  CVodeGetNumNonlinSolvConvFails(R->mem, &v[5]);
  CVodeGetNumErrTestFails(R->mem, &v[6]);
  st->steps += v[0], st->res_evals += v[1], st->jac_evals += v[2];
  st->lin_setups += v[3], st->nonlin_iters += v[4], st->nonlin_fails += v[5];
  st->err_test_fails += v[6];
  CVodeGetLastStep(R->mem, &st->last_step);
  CVodeGetLastOrder(R->mem, &st->last_order);
}

/* The ops of the shared loop (solver/dense). */
static int op_step(void *ctx, double t_out, double *t_ret, xd_step_result *what,
                   xd_error *err) {
  cv_run *R = ctx;
  int flag = CVode(R->mem, t_out, R->y, t_ret, CV_ONE_STEP);
  XD_TRY(check(R, flag, "CVode", err));
  *what = flag == CV_ROOT_RETURN   ? XD_STEP_ROOT
          : flag == CV_TSTOP_RETURN ? XD_STEP_STOP
                                    : XD_STEP_DONE;
  return XD_OK;
}

static int op_dky(void *ctx, double t, int k, N_Vector v, xd_error *err) {
  cv_run *R = ctx;
  return check(R, CVodeGetDky(R->mem, t, k, v), "CVodeGetDky", err);
}

static double op_time(void *ctx) {
  sunrealtype t = 0.0;
  CVodeGetCurrentTime(((cv_run *)ctx)->mem, &t);
  return t;
}

static int op_stop(void *ctx, double t, xd_error *err) {
  cv_run *R = ctx;
  return check(R, CVodeSetStopTime(R->mem, t), "CVodeSetStopTime", err);
}

static int op_root_dir(void *ctx) {
  int dir = 0;
  CVodeGetRootInfo(((cv_run *)ctx)->mem, &dir);
  return dir;
}

static int op_restart(void *ctx, double t, double t_next, xd_error *err) {
  (void)t_next;
  cv_run *R = ctx;
  return check(R, CVodeReInit(R->mem, t, R->y), "CVodeReInit", err);
}

static void op_stats(void *ctx, xd_solver_stats *st) { stats(ctx, st); }

static N_Vector op_state(void *ctx) { return ((cv_run *)ctx)->y; }

/* Hertz contact only: no impulse at the kink */
static const xd_adaptive_ops cvode_ops = {
    op_step, op_dky,     op_time,  op_stop, op_root_dir,
    NULL,    op_restart, op_stats, op_state, 0};

int xd_cvode_run(const xd_params *par, const xd_beam *beam,
                 const xd_geometry *geom, xd_sink *sink, xd_error *err) {
  double t_wall = xd_wall_seconds();
  /* Hertz contact and a wheel mass: the registry's row (solver.h) */
  cv_run R;
  memset(&R, 0, sizeof R);
  xd_solver_stats st;
  memset(&st, 0, sizeof st);
  xd_bsys *s = &R.sys;
  int rc = xd_bsys_init(s, par, beam, geom, err);
  R.sys.name = "CVODE";
  if (rc == XD_OK && !(s->C_H > 0.0))
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "[vehicle] hertz_stiffness or wheel_radius: must be > 0");
  if (rc == XD_OK) {
    R.z = xd_calloc(s->N + 1, sizeof(double), err);
    rc = R.z ? XD_OK : XD_ERR_NOMEM;
  }
  if (rc == XD_OK) rc = setup(&R, par, err);
  s->side = -1;
  if (rc == XD_OK)
    rc = xd_bsys_initial_state(s, par, beam, N_VGetArrayPointer(R.y), R.z, err);
  if (rc == XD_OK) rc = start(&R, par, 0.0, err);
  if (rc == XD_OK)
    rc = xd_dense_integrate(&cvode_ops, &R, s, par, beam, geom, NULL, sink,
                            &st, err);
  if (R.mem) stats(&R, &st);
  cv_free(&R);
  sink->ops->finish(sink->ctx, &st, xd_wall_seconds() - t_wall);
  return rc;
}
