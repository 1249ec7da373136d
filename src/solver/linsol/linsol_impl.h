/* crossdyn (private): the linear solvers of the adaptive integrators (IDA,
 * CVODE) on the Newton matrix of the beam system (solver/bsys): KLU, or the
 * structured direct solver of linsol_band.c (docs/model.md, "Linear
 * solver").
 *
 * The band solver takes the CSC matrix the integrator passes to setup (IDA:
 * J = dF/dy + c_j dF/dy'; CVODE: I - gamma df/dy), ordered as bsys_impl.h:
 * n displacements z, n velocities u, then nb border unknowns (the vehicle).
 * It needs
 *  - z rows of the form  a_j dz_j + b_j du_j  (b_j != 0): du is eliminated,
 *    du = (r_z - a dz) / b;
 *  - the rail block of the u rows, A = J_uz - J_uu diag(a / b), within the
 *    band kl, ku (the entries of J_uu off its diagonal, too);
 * and takes the border columns C (u rows) and rows (z and u columns) as
 * they come: the bordered band system
 *    [A  C] [dz]   [r_u - J_uu diag(1/b) r_z]
 *    [R  D] [dv] = [r_v - J_vu diag(1/b) r_z],   R = J_vz - J_vu diag(a/b),
 * is solved by a band LU of A (unpivoted where its growth shows that to be
 * safe, else LAPACK dgbtrf with partial pivoting) and the nb x nb Schur
 * complement S = D - R A^{-1} C (dgetrf). Exact elimination:
 * the solution is KLU's to rounding (tests/test_linsol.c). */
#ifndef CROSSDYN_LINSOL_IMPL_H
#define CROSSDYN_LINSOL_IMPL_H

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "crossdyn/error.h"
#include "crossdyn/params.h"
#include "solver/bsys/bsys_impl.h"

/* The band solver for a matrix like A (a CSC SUNSparseMatrix of size
 * 2 n + nb) with n rail nodes and the band kl, ku of the rail block; the
 * border is the rest (1 <= nb <= 64). Type SUNLINEARSOLVER_DIRECT; setup
 * returns SUNLS_LUFACT_FAIL (recoverable) for a singular matrix and
 * SUNLS_PACKAGE_FAIL_UNREC for a matrix outside the structure above (the
 * sentence in xd_linsol_band_message). Free with SUNLinSolFree. */
int xd_linsol_band_create(N_Vector y, SUNMatrix A, sunindextype n, int kl,
                          int ku, SUNContext ctx, SUNLinearSolver *out,
                          xd_error *err);

/* The last failure of setup or solve ("" if none). */
const char *xd_linsol_band_message(SUNLinearSolver LS);

/* Counters of the band solver: setups, those that fell back to partial
 * pivoting, and the growth max |U| / max |A| of the last unpivoted LU. */
typedef struct {
  long setups, pivoted_setups;
  double growth;
} xd_linsol_band_info;
void xd_linsol_band_stats(SUNLinearSolver LS, xd_linsol_band_info *info);

/* always != 0: factorise with partial pivoting every time (the check of
 * the unpivoted LU in tests/test_linsol.c). */
void xd_linsol_band_set_pivoting(SUNLinearSolver LS, int always);

/* The linear solver of [solver] linear_solver for the system s and its
 * Newton matrix J (the pattern of xd_bsys_pattern): band (its band read
 * off the pattern) or KLU. */
int xd_linsol_create(xd_linear_solver kind, const xd_bsys *s, N_Vector y,
                     SUNMatrix J, SUNContext ctx, SUNLinearSolver *out,
                     xd_error *err);

#endif
