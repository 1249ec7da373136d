/* crossdyn (private): the integration loop that the adaptive solvers (IDA,
 * CVODE) share. The integrator takes its own steps (one-step mode); after
 * each, its interpolant over the step (IDAGetDky / CVodeGetDky) gives
 *  - the envelopes over the whole step, exactly (xd_pass_fold_span),
 *  - the series samples every output interval, with the probes,
 *  - the field snapshots every field interval,
 * so that no step is forced by an output time. The nose kink is a stop
 * time at which the solver restarts on the right-hand geometry; the loss
 * and regain of Hertz contact are roots (events). docs/output.md. */
#ifndef CROSSDYN_SOLVER_DENSE_IMPL_H
#define CROSSDYN_SOLVER_DENSE_IMPL_H

#include <nvector/nvector_serial.h>

#include "solver/bsys/bsys_impl.h"

/* What one call of the integrator's one-step solve returned. */
typedef enum {
  XD_STEP_DONE = 0, /* a step was taken (or the last one re-reported) */
  XD_STEP_ROOT = 1, /* a root (event) at *t_ret, inside the last step */
  XD_STEP_STOP = 2  /* the stop time reached: *t_ret is it */
} xd_step_result;

/* An adaptive integrator as the loop sees it (a SUNDIALS-like ops table;
 * ctx is the solver's own run state). Every function returns XD_OK or an
 * error set in err. */
typedef struct {
  /* one step towards t_out (one-step mode); the kind of return */
  int (*step)(void *ctx, double t_out, double *t_ret, xd_step_result *what,
              xd_error *err);
  /* the k-th derivative of the interpolant at t (last step) into v */
  int (*dky)(void *ctx, double t, int k, N_Vector v, xd_error *err);
  /* the integrator's internal time (end of its last step) */
  double (*current_time)(void *ctx);
  int (*set_stop_time)(void *ctx, double t, xd_error *err);
  /* +1 / -1: direction of the root just returned */
  int (*root_direction)(void *ctx);
  /* at the kink (state at t in the solver's y): what the solver does to
   * its state (the rigid wheel's impulse; may be NULL), then a restart */
  double (*kink_impulse)(void *ctx, double t, double jump);
  int (*restart)(void *ctx, double t, double t_next, xd_error *err);
  /* add the integrator's counters to st (they restart with every
   * re-initialisation) */
  void (*stats)(void *ctx, xd_solver_stats *st);
  /* the state vector y of the solver (at t_ret after a step) */
  N_Vector (*state)(void *ctx);
  /* 1 when dky is one N_VLinearCombination into v and nothing else, so
   * that the loop may batch the four of a span (xd_bsys_lc_batch_begin):
   * IDAGetDky; not CVodeGetDky nor ARKStepGetDky, which scale the result
   * after (by h^-k) */
  int dky_batch;
} xd_adaptive_ops;

/* Run the pass: the schedule of sys, from the state y0 (y0' = yp0, may be
 * NULL) at t = 0 with the integrator already initialised there; results
 * into the sink, counters of the integrator before each restart into st
 * (the solver adds the last ones and calls the sink's finish). */
int xd_dense_integrate(const xd_adaptive_ops *ops, void *ctx, xd_bsys *sys,
                       const xd_params *par, const xd_beam *beam,
                       const xd_geometry *geom, const double *yp0,
                       xd_sink *sink, xd_solver_stats *st, xd_error *err);

/* SUNDIALS' error handler for every adaptive solver (IDASetErrHandlerFn,
 * CVodeSetErrHandlerFn, ARKStepSetErrHandlerFn with the solver's message
 * buffer of XD_SOLVER_MSG_MAX characters as its data): keeps the last
 * message, which the solver's failure reports. */
enum { XD_SOLVER_MSG_MAX = 512 };
void xd_dense_keep_message(int code, const char *module, const char *function,
                           char *msg, void *buffer);

/* The error weights of the adaptive solvers (IDAWFtolerances,
 * CVodeWFtolerances): w_i = s_i / (rtol |y_i| + atol_i). The WRMS norm of
 * SUNDIALS averages over all unknowns, which suits the rail's grid values
 * (it is then a discrete L2 norm over x, independent of dx) but dilutes the
 * four lumped unknowns of the vehicle (z_S, u_S, z_U, u_U) by sqrt(nv):
 * their error alone would be tolerated sqrt(nv) times larger than their
 * tolerance, and the contact force, C_H (z_U - w - z_E)^(3/2), with it.
 * They get s_i = sqrt(nv), so that each is held to its own tolerance;
 * the rail keeps s_i = 1 (docs/model.md, "Error weights"). */
typedef struct {
  double rtol;
  const double *atol; /* nv absolute tolerances */
  double lumped;      /* s_i of the vehicle unknowns */
} xd_error_weights;

void xd_error_weights_init(xd_error_weights *w, const xd_bsys *s, double rtol,
                           const double *atol);
/* ewt from y; 0, or -1 when a weight is not finite and positive. */
int xd_error_weights_eval(const xd_error_weights *w, const xd_bsys *s,
                          const double *y, double *ewt);

#endif
