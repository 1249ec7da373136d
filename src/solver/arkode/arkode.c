/* crossdyn: a third integrator of the reference model, SUNDIALS ARKODE's
 * ARKStep with a diagonally implicit Runge-Kutta method (ESDIRK by
 * default, L-stable: the FD beam's grid modes near the imaginary axis are
 * damped, not amplified) on the ODE form of solver/odeform (Hertz contact
 * with a wheel mass), with the Newton matrix I - gamma J solved by the
 * linear solver of [solver] linear_solver (band or KLU, solver/linsol).
 * One-step methods need no order control and restart cheaply at the kink.
 * It runs through the adaptive solvers' loop (solver/dense) like IDA and
 * CVODE; its interpolant (Lagrange, for stiff problems) is the dense
 * output. Added as the registry's example (docs/model.md, "Adding a
 * solver"). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <arkode/arkode_arkstep.h>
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
  xd_odeform ode;
  SUNContext ctx;
  void *mem;
  N_Vector y;
  SUNMatrix J;
  SUNLinearSolver LS;
  char msg[XD_SOLVER_MSG_MAX];
  xd_error_weights ew;
  double *z; /* scratch (N + 1): the initial static deflection */
} ark_run;

/* [solver] arkode_method: the DIRK tables offered (params.h). */
static const ARKODE_DIRKTableID tables[] = {
    ARKODE_ESDIRK324L2SA_4_2_3, /* esdirk3: 4 stages, order 3, L-stable */
    ARKODE_ESDIRK436L2SA_6_3_4, /* esdirk4: 6 stages, order 4, L-stable */
    ARKODE_SDIRK_5_3_4          /* sdirk4: 5 stages, order 4, L-stable */
};
static const int table_order[] = {3, 4, 4};

static int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void *data) {
  return xd_odeform_rhs(&((ark_run *)data)->ode, t, y, ydot);
}

static int jac_fn(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J,
                  void *data, N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)fy, (void)t1, (void)t2, (void)t3;
  xd_odeform_jac(&((ark_run *)data)->ode, t, y, J);
  return 0;
}

static int root_fn(sunrealtype t, N_Vector y, sunrealtype *g, void *data) {
  g[0] = xd_odeform_root(&((ark_run *)data)->ode, t, y);
  return 0;
}

static int ewt_fn(N_Vector y, N_Vector ewt, void *data) {
  ark_run *R = data;
  return xd_error_weights_eval(&R->ew, &R->sys, N_VGetArrayPointer(y),
                               N_VGetArrayPointer(ewt));
}

static int check(ark_run *R, int flag, const char *what, xd_error *err) {
  if (flag >= 0) return XD_OK;
  sunrealtype t = 0.0;
  if (R->mem) ARKStepGetCurrentTime(R->mem, &t);
  return xd_bsys_fail(&R->sys, what, t, ARKStepGetReturnFlagName(flag),
                      R->msg, err);
}

static void ark_free(ark_run *R) {
  if (R->mem) ARKStepFree(&R->mem);
  if (R->LS) SUNLinSolFree(R->LS);
  if (R->J) SUNMatDestroy(R->J);
  if (R->y) N_VDestroy(R->y);
  xd_odeform_free(&R->ode);
  if (R->ctx) SUNContext_Free(&R->ctx);
  free(R->z);
  xd_bsys_free(&R->sys);
}

static int setup(ark_run *R, const xd_params *par, xd_error *err) {
  xd_bsys *s = &R->sys;
  if (SUNContext_Create(NULL, &R->ctx) != 0)
    return xd_error_set(err, XD_ERR_LIB, "SUNContext_Create failed");
  R->y = N_VNew_Serial(s->nv, R->ctx);
  R->J = SUNSparseMatrix(s->nv, s->nv, xd_bsys_nnz(s), CSC_MAT, R->ctx);
  if (R->J) xd_bsys_matrix_fast(R->J);
  if (!R->y || !R->J)
    return xd_error_set(err, XD_ERR_NOMEM, "ARKODE: out of memory");
  xd_bsys_nvector_fast(R->y);
  XD_TRY(xd_odeform_init(&R->ode, s, par, R->ctx, err));
  return xd_linsol_create(par->solver.linear_solver, s, R->y, R->J, R->ctx,
                          &R->LS, err);
}

/* After the initial state is in y: the integrator and its options. */
static int start(ark_run *R, const xd_params *par, xd_error *err) {
  R->mem = ARKStepCreate(NULL, rhs_fn, 0.0, R->y, R->ctx);
  if (!R->mem) return xd_error_set(err, XD_ERR_NOMEM, "ARKStepCreate failed");
  void *m = R->mem;
  XD_TRY(check(R, ARKStepSetErrHandlerFn(m, xd_dense_keep_message, R->msg),
               "set-up", err));
  XD_TRY(check(R, ARKStepSetUserData(m, R), "ARKStepSetUserData", err));
  xd_error_weights_init(&R->ew, &R->sys, par->solver.rtol,
                        N_VGetArrayPointer(R->ode.atol));
  XD_TRY(check(R, ARKStepWFtolerances(m, ewt_fn), "ARKStepWFtolerances",
               err));
  XD_TRY(check(R, ARKStepSetTableNum(m, tables[par->solver.arkode_method],
                                     ARKODE_ERK_NONE),
               "ARKStepSetTableNum", err));
  XD_TRY(check(R, ARKStepSetInterpolantType(m, ARK_INTERP_LAGRANGE),
               "ARKStepSetInterpolantType", err));
  XD_TRY(check(R, ARKStepSetLinearSolver(m, R->LS, R->J), "linear solver",
               err));
  XD_TRY(check(R, ARKStepSetJacFn(m, jac_fn), "ARKStepSetJacFn", err));
  XD_TRY(check(R, ARKStepSetMaxNumSteps(m, 1000000), "max steps", err));
  return check(R, ARKStepRootInit(m, 1, root_fn), "ARKStepRootInit", err);
}

static void stats(ark_run *R, xd_solver_stats *st) {
  long v[8] = {0};
  ARKStepGetNumSteps(R->mem, &v[0]);
  ARKStepGetNumRhsEvals(R->mem, &v[1], &v[2]);
  ARKStepGetNumJacEvals(R->mem, &v[3]);
  ARKStepGetNumLinSolvSetups(R->mem, &v[4]);
  ARKStepGetNumNonlinSolvIters(R->mem, &v[5]);
  ARKStepGetNumNonlinSolvConvFails(R->mem, &v[6]);
  ARKStepGetNumErrTestFails(R->mem, &v[7]);
  st->steps += v[0], st->res_evals += v[1] + v[2], st->jac_evals += v[3];
  st->lin_setups += v[4], st->nonlin_iters += v[5], st->nonlin_fails += v[6];
  st->err_test_fails += v[7];
  ARKStepGetLastStep(R->mem, &st->last_step);
}

/* The ops of the shared loop (solver/dense). */
static int op_step(void *ctx, double t_out, double *t_ret, xd_step_result *what,
                   xd_error *err) {
  ark_run *R = ctx;
  int flag = ARKStepEvolve(R->mem, t_out, R->y, t_ret, ARK_ONE_STEP);
  XD_TRY(check(R, flag, "ARKStepEvolve", err));
  *what = flag == ARK_ROOT_RETURN   ? XD_STEP_ROOT
          : flag == ARK_TSTOP_RETURN ? XD_STEP_STOP
                                     : XD_STEP_DONE;
  return XD_OK;
}

static int op_dky(void *ctx, double t, int k, N_Vector v, xd_error *err) {
  ark_run *R = ctx;
  return check(R, ARKStepGetDky(R->mem, t, k, v), "ARKStepGetDky", err);
}

static double op_time(void *ctx) {
  sunrealtype t = 0.0;
  ARKStepGetCurrentTime(((ark_run *)ctx)->mem, &t);
  return t;
}

static int op_stop(void *ctx, double t, xd_error *err) {
  ark_run *R = ctx;
  return check(R, ARKStepSetStopTime(R->mem, t), "ARKStepSetStopTime", err);
}

static int op_root_dir(void *ctx) {
  int dir = 0;
  ARKStepGetRootInfo(((ark_run *)ctx)->mem, &dir);
  return dir;
}

static int op_restart(void *ctx, double t, double t_next, xd_error *err) {
  (void)t_next;
  ark_run *R = ctx;
  return check(R, ARKStepReInit(R->mem, NULL, rhs_fn, t, R->y),
               "ARKStepReInit", err);
}

static void op_stats(void *ctx, xd_solver_stats *st) { stats(ctx, st); }

static N_Vector op_state(void *ctx) { return ((ark_run *)ctx)->y; }

/* Hertz contact only: no impulse at the kink */
static const xd_adaptive_ops ark_ops = {
    op_step, op_dky,     op_time,  op_stop, op_root_dir,
    NULL,    op_restart, op_stats, op_state, 0};

int xd_arkode_run(const xd_params *par, const xd_beam *beam,
                  const xd_geometry *geom, xd_sink *sink, xd_error *err) {
  double t_wall = xd_wall_seconds();
  ark_run R;
  memset(&R, 0, sizeof R);
  xd_solver_stats st;
  memset(&st, 0, sizeof st);
  xd_bsys *s = &R.sys;
  int rc = xd_bsys_init(s, par, beam, geom, err);
  R.sys.name = "ARKODE";
  if (rc == XD_OK && !(s->C_H > 0.0))
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "[vehicle] hertz_stiffness or wheel_radius: must be > 0");
  if (rc == XD_OK && (par->solver.arkode_method < 0 ||
                      par->solver.arkode_method >= (int)(sizeof tables /
                                                          sizeof tables[0])))
    rc = xd_error_set(err, XD_ERR_INPUT, "[solver] arkode_method = %d: no such "
                      "method", par->solver.arkode_method);
  if (rc == XD_OK) {
    R.z = xd_calloc(s->N + 1, sizeof(double), err);
    rc = R.z ? XD_OK : XD_ERR_NOMEM;
  }
  if (rc == XD_OK) rc = setup(&R, par, err);
  s->side = -1;
  if (rc == XD_OK)
    rc = xd_bsys_initial_state(s, par, beam, N_VGetArrayPointer(R.y), R.z, err);
  if (rc == XD_OK) rc = start(&R, par, err);
  if (rc == XD_OK)
    rc = xd_dense_integrate(&ark_ops, &R, s, par, beam, geom, NULL, sink, &st,
                            err);
  if (R.mem) stats(&R, &st);
  st.last_order = table_order[par->solver.arkode_method >= 0 &&
                                      par->solver.arkode_method < 3
                                  ? par->solver.arkode_method
                                  : 0];
  ark_free(&R);
  sink->ops->finish(sink->ctx, &st, xd_wall_seconds() - t_wall);
  return rc;
}
