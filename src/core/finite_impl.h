/* crossdyn (private): whether an array is finite, element by element, in
 * one vectorised sweep: what the solvers check of a state or a residual
 * after every step (issue #26: it replaced the test of a sum, a sequential
 * reduction that cost as much as a weighted norm). */
#ifndef CROSSDYN_CORE_FINITE_IMPL_H
#define CROSSDYN_CORE_FINITE_IMPL_H

#include <stddef.h>

/* 1 when every x[i] is finite, else 0. */
int xd_all_finite(const double *x, size_t n);

/* 1 when every |x[i]| < 2^511 (so no NaN, no infinity): each square is
 * finite, else 0. (What isfinite of the sum of squares checked, element by
 * element: a sum of several squares near 2^1022 may still overflow.) */
int xd_all_squarable(const double *x, size_t n);

#endif
