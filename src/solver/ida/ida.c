/* crossdyn: the reference solver. The residual system of solver/bsys is
 * integrated by IDA (variable-order BDF, maximum order 2 by default: the
 * FD beam's grid-scale modes lie next to the imaginary axis, where only
 * BDF1-2 are stable) with the KLU sparse direct solver and the analytic
 * Jacobian of bsys_jac.c. The nose kink of a rigid wheel is a known event:
 * IDA stops there, the impulse that makes the wheel follow the new slope is
 * applied, and the integration restarts consistently (docs/model.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "core/clock_impl.h"
#include "core/finite_impl.h"
#include "solver/dense/dense_impl.h"
#include "solver/linsol/linsol_impl.h"
#include "solver/solvers_impl.h"

typedef struct {
  xd_bsys sys;
  SUNContext ctx;
  void *mem;
  N_Vector y, yp, atol, id;
  SUNMatrix J;
  SUNLinearSolver LS;
  char msg[XD_SOLVER_MSG_MAX]; /* last message of IDA */
  xd_error_weights ew;
  double *z;     /* scratch (N + 1): the initial static deflection */
} ida_run;

static int res_fn(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r,
                  void *data) {
  ida_run *R = data;
  xd_bsys_residual(&R->sys, t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
                   N_VGetArrayPointer(r));
  /* a non-finite residual is not recoverable: stop at once (IDA would
   * otherwise cut the step until it reaches its limits); element-wise, as
   * the norms of IDA would square it */
  return xd_all_squarable(N_VGetArrayPointer(r), (size_t)N_VGetLength(r)) ? 0
                                                                         : -1;
}

static int jac_fn(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp,
                  N_Vector r, SUNMatrix J, void *data, N_Vector t1,
                  N_Vector t2, N_Vector t3) {
  (void)r, (void)t1, (void)t2, (void)t3;
  ida_run *R = data;
  sunindextype *colptr = SUNSparseMatrix_IndexPointers(J);
  sunindextype *rowind = SUNSparseMatrix_IndexValues(J);
  xd_bsys_pattern(&R->sys, colptr, rowind);
  xd_bsys_jacobian(&R->sys, t, cj, N_VGetArrayPointer(y),
                   N_VGetArrayPointer(yp), colptr, rowind,
                   SUNSparseMatrix_Data(J));
  return 0;
}

/* Hertz contact: the penetration delta = z_U - w - z_E; its zeros are the
 * loss and regain of contact. */
static int root_fn(sunrealtype t, N_Vector y, N_Vector yp, sunrealtype *g,
                   void *data) {
  (void)yp;
  ida_run *R = data;
  const double *yy = N_VGetArrayPointer(y);
  xd_contact_state c;
  xd_bsys_contact(&R->sys, t, yy, &c);
  g[0] = xd_bsys_penetration(&R->sys, &c, yy);
  return 0;
}

static int ewt_fn(N_Vector y, N_Vector ewt, void *data) {
  ida_run *R = data;
  return xd_error_weights_eval(&R->ew, &R->sys, N_VGetArrayPointer(y),
                               N_VGetArrayPointer(ewt));
}

static void ida_free(ida_run *R) {
  if (R->mem) IDAFree(&R->mem);
  if (R->LS) SUNLinSolFree(R->LS);
  if (R->J) SUNMatDestroy(R->J);
  if (R->y) N_VDestroy(R->y);
  if (R->yp) N_VDestroy(R->yp);
  if (R->atol) N_VDestroy(R->atol);
  if (R->id) N_VDestroy(R->id);
  if (R->ctx) SUNContext_Free(&R->ctx);
  free(R->z);
  xd_bsys_free(&R->sys);
}

static int check(ida_run *R, int flag, const char *what, xd_error *err) {
  if (flag >= 0) return XD_OK;
  sunrealtype t = 0.0;
  if (R->mem) IDAGetCurrentTime(R->mem, &t);
  /* the flag's name is malloc'ed by SUNDIALS: bsys frees it */
  return xd_bsys_fail(&R->sys, what, t, IDAGetReturnFlagName(flag), R->msg, err);
}

/* Initial state (shared with CVODE): solver/bsys. */
static int initial_state(ida_run *R, const xd_params *par,
                         const xd_beam *beam, xd_error *err) {
  N_VConst(0.0, R->yp);
  return xd_bsys_initial_state(&R->sys, par, beam, N_VGetArrayPointer(R->y),
                               R->z, err);
}

static int setup(ida_run *R, const xd_params *par, xd_error *err) {
  xd_bsys *s = &R->sys;
  const sunindextype nv = s->nv;
  if (SUNContext_Create(NULL, &R->ctx) != 0)
    return xd_error_set(err, XD_ERR_LIB, "SUNContext_Create failed");
  R->y = N_VNew_Serial(nv, R->ctx);
  R->yp = N_VNew_Serial(nv, R->ctx);
  R->atol = N_VNew_Serial(nv, R->ctx);
  R->id = N_VNew_Serial(nv, R->ctx);
  R->J = SUNSparseMatrix(nv, nv, xd_bsys_nnz(s), CSC_MAT, R->ctx);
  if (R->J) xd_bsys_matrix_fast(R->J);
  R->mem = IDACreate(R->ctx);
  if (!R->y || !R->yp || !R->atol || !R->id || !R->J || !R->mem)
    return xd_error_set(err, XD_ERR_NOMEM, "IDA: out of memory (%ld unknowns)",
                        (long)nv);
  /* the library's vector loops are built at -O0 on Debian 12 (bsys_nvec.c) */
  xd_bsys_nvector_fast(R->y);
  xd_bsys_nvector_fast(R->yp);
  xd_bsys_nvector_fast(R->atol);
  xd_bsys_nvector_fast(R->id);
  XD_TRY(xd_linsol_create(par->solver.linear_solver, s, R->y, R->J, R->ctx,
                          &R->LS, err));
  double *a = N_VGetArrayPointer(R->atol);
  const double az = par->solver.atol, av = par->solver.atol_velocity;
  for (size_t i = 0; i < s->n; ++i) a[i] = az, a[s->n + i] = av;
  a[XD_IZS(s)] = a[XD_IZU(s)] = az;
  a[XD_IUS(s)] = a[XD_IUU(s)] = av;
  N_VConst(1.0, R->id); /* every unknown is differential */
  XD_TRY(check(R, IDASetErrHandlerFn(R->mem, xd_dense_keep_message, R->msg),
               "set-up", err));
  XD_TRY(check(R, IDAInit(R->mem, res_fn, 0.0, R->y, R->yp), "IDAInit", err));
  XD_TRY(check(R, IDASetUserData(R->mem, R), "IDASetUserData", err));
  xd_error_weights_init(&R->ew, s, par->solver.rtol, a);
  XD_TRY(check(R, IDAWFtolerances(R->mem, ewt_fn), "IDAWFtolerances", err));
  XD_TRY(check(R, IDASetLinearSolver(R->mem, R->LS, R->J),
               "IDASetLinearSolver", err));
  XD_TRY(check(R, IDASetJacFn(R->mem, jac_fn), "IDASetJacFn", err));
  XD_TRY(check(R, IDASetMaxOrd(R->mem, (int)par->solver.max_order),
               "IDASetMaxOrd", err));
  XD_TRY(check(R, IDASetMaxNumSteps(R->mem, 1000000), "IDASetMaxNumSteps",
               err));
  XD_TRY(check(R, IDASetId(R->mem, R->id), "IDASetId", err));
  if (s->hertz)
    XD_TRY(check(R, IDARootInit(R->mem, 1, root_fn), "IDARootInit", err));
  return XD_OK;
}

/* (Re)start at t: consistent y' from y (all unknowns differential). */
static int restart(ida_run *R, double t, double t_next, xd_error *err) {
  XD_TRY(check(R, IDAReInit(R->mem, t, R->y, R->yp), "IDAReInit", err));
  XD_TRY(check(R, IDACalcIC(R->mem, IDA_YA_YDP_INIT, t_next), "IDACalcIC",
               err));
  return check(R, IDAGetConsistentIC(R->mem, R->y, R->yp),
               "IDAGetConsistentIC", err);
}

static void stats(ida_run *R, xd_solver_stats *st) {
  long nli = 0, nst = 0, nre = 0, nje = 0, nls = 0, ncf = 0, net = 0;
  IDAGetNumSteps(R->mem, &nst);
  IDAGetNumResEvals(R->mem, &nre);
  IDAGetNumJacEvals(R->mem, &nje);
  IDAGetNumLinSolvSetups(R->mem, &nls);
  IDAGetNumNonlinSolvIters(R->mem, &nli);
  IDAGetNumNonlinSolvConvFails(R->mem, &ncf);
  IDAGetNumErrTestFails(R->mem, &net);
  /* counters restart with IDAReInit: accumulate */
  st->steps += nst, st->res_evals += nre, st->jac_evals += nje;
  st->lin_setups += nls, st->nonlin_iters += nli, st->nonlin_fails += ncf;
  st->err_test_fails += net;
  IDAGetLastStep(R->mem, &st->last_step);
  IDAGetLastOrder(R->mem, &st->last_order);
}

/* The ops of the shared loop (solver/dense). */
static int op_step(void *ctx, double t_out, double *t_ret, xd_step_result *what,
                   xd_error *err) {
  ida_run *R = ctx;
  int flag = IDASolve(R->mem, t_out, t_ret, R->y, R->yp, IDA_ONE_STEP);
  XD_TRY(check(R, flag, "IDASolve", err));
  *what = flag == IDA_ROOT_RETURN   ? XD_STEP_ROOT
          : flag == IDA_TSTOP_RETURN ? XD_STEP_STOP
                                     : XD_STEP_DONE;
  return XD_OK;
}

static int op_dky(void *ctx, double t, int k, N_Vector v, xd_error *err) {
  ida_run *R = ctx;
  return check(R, IDAGetDky(R->mem, t, k, v), "IDAGetDky", err);
}

static double op_time(void *ctx) {
  sunrealtype t = 0.0;
  IDAGetCurrentTime(((ida_run *)ctx)->mem, &t);
  return t;
}

static int op_stop(void *ctx, double t, xd_error *err) {
  ida_run *R = ctx;
  return check(R, IDASetStopTime(R->mem, t), "IDASetStopTime", err);
}

static int op_root_dir(void *ctx) {
  int dir = 0;
  IDAGetRootInfo(((ida_run *)ctx)->mem, &dir);
  return dir;
}

static double op_impulse(void *ctx, double t, double jump) {
  ida_run *R = ctx;
  return xd_bsys_kink_impulse(&R->sys, t, jump, N_VGetArrayPointer(R->y));
}

static int op_restart(void *ctx, double t, double t_next, xd_error *err) {
  return restart(ctx, t, t_next, err);
}

static void op_stats(void *ctx, xd_solver_stats *st) { stats(ctx, st); }

static N_Vector op_state(void *ctx) { return ((ida_run *)ctx)->y; }

static const xd_adaptive_ops ida_ops = {
    op_step,    op_dky,     op_time,  op_stop, op_root_dir,
    op_impulse, op_restart, op_stats, op_state, 1};

int xd_ida_run(const xd_params *par, const xd_beam *beam,
               const xd_geometry *geom, xd_sink *sink, xd_error *err) {
  double t_wall = xd_wall_seconds();
  ida_run R;
  memset(&R, 0, sizeof R);
  xd_solver_stats st;
  memset(&st, 0, sizeof st);
  int rc = xd_bsys_init(&R.sys, par, beam, geom, err);
  R.sys.name = "IDA";
  xd_bsys *s = &R.sys;
  if (rc == XD_OK && s->hertz && !(s->C_H > 0.0))
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "[vehicle] hertz_stiffness or wheel_radius: must be "
                      "> 0 for hertz contact");
  if (rc == XD_OK) {
    R.z = xd_calloc(s->N + 1, sizeof(double), err);
    rc = R.z ? XD_OK : XD_ERR_NOMEM;
  }
  if (rc == XD_OK) rc = setup(&R, par, err);
  xd_bsys_schedule sch;
  xd_bsys_schedule_of(s, par, beam, geom, &sch);
  s->side = -1;
  if (rc == XD_OK) rc = initial_state(&R, par, beam, err);
  if (rc == XD_OK) rc = restart(&R, 0.0, fmin(sch.dt_out, sch.t_end), err);
  if (rc == XD_OK)
    rc = xd_dense_integrate(&ida_ops, &R, s, par, beam, geom,
                            N_VGetArrayPointer(R.yp), sink, &st, err);
  if (R.mem) stats(&R, &st);
  ida_free(&R);
  sink->ops->finish(sink->ctx, &st, xd_wall_seconds() - t_wall);
  return rc;
}
