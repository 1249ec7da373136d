/* crossdyn (private): the residual system of solver/bsys in its ODE form,
 * for Hertz contact with a wheel mass (the mass matrix is then constant and
 * diagonal): y' = -F(t, y, 0) / M, Jacobian -(dF/dy) / M, and the
 * penetration as the root of contact loss and regain. Shared by the ODE
 * integrators (CVODE, ARKODE). */
#ifndef CROSSDYN_SOLVER_ODEFORM_IMPL_H
#define CROSSDYN_SOLVER_ODEFORM_IMPL_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "solver/bsys/bsys_impl.h"

typedef struct {
  const xd_bsys *sys;
  N_Vector zero; /* y' = 0 for the residual */
  N_Vector minv; /* 1 / mass diagonal */
  N_Vector atol; /* absolute tolerances: displacements, velocities */
} xd_odeform;

/* Vectors (with the compiled vector operations) and their values. */
int xd_odeform_init(xd_odeform *o, const xd_bsys *s, const xd_params *par,
                    SUNContext ctx, xd_error *err);
void xd_odeform_free(xd_odeform *o);

/* ydot = f(t, y); 0, or -1 (unrecoverable) when it is not finite. */
int xd_odeform_rhs(const xd_odeform *o, double t, N_Vector y, N_Vector ydot);
/* J = df/dy (CSC, the pattern of bsys). */
void xd_odeform_jac(const xd_odeform *o, double t, N_Vector y, SUNMatrix J);
/* The penetration delta = z_U - w - z_E (its zeros: loss and regain). */
double xd_odeform_root(const xd_odeform *o, double t, N_Vector y);

#endif
