/* crossdyn (private): a symmetric positive definite pentadiagonal matrix,
 * factorised once by LAPACK's banded Cholesky (dpbtrf) and solved many times
 * (dpbtrs). Used for the static solve and the Newmark effective matrix. */
#ifndef CROSSDYN_BAND_IMPL_H
#define CROSSDYN_BAND_IMPL_H

#include <stddef.h>

#include "crossdyn/error.h"

typedef struct xd_band xd_band;

/* Build from the three diagonals (n entries each, see
 * xd_beam_stiffness_diagonals) and factorise. */
int xd_band_create(size_t n, const double *d0, const double *d1,
                   const double *d2, xd_band **out, xd_error *err);
void xd_band_destroy(xd_band **b);
/* Solve A x = rhs in place (rhs has n entries). */
int xd_band_solve(const xd_band *b, double *rhs, xd_error *err);
/* The same for two right-hand sides in one sweep. */
int xd_band_solve2(const xd_band *b, double *r0, double *r1, xd_error *err);
/* The same as xd_band_solve by LAPACK's dpbtrs (the tests' reference). */
int xd_band_solve_lapack(const xd_band *b, double *rhs, xd_error *err);

#endif
