/* crossdyn: the linear solver of [solver] linear_solver for IDA and CVODE
 * (linsol_impl.h): KLU on the CSC matrix, or the band solver with the band
 * of the rail block read off the system's pattern (bsys_jac.c: 3, the
 * contact's four nodes). */
#include <stdlib.h>

#include <sunlinsol/sunlinsol_klu.h>

#include "solver/linsol/linsol_impl.h"

/* Half-bandwidths of the u rows over the rail columns of the pattern. */
static int rail_band(const xd_bsys *s, int *kl, int *ku, xd_error *err) {
  const sunindextype n = (sunindextype)s->n, nnz = xd_bsys_nnz(s);
  sunindextype *cp = xd_calloc((size_t)s->nv + 1, sizeof *cp, err);
  sunindextype *ri = cp ? xd_calloc((size_t)nnz, sizeof *ri, err) : NULL;
  if (!ri) {
    free(cp);
    return XD_ERR_NOMEM;
  }
  xd_bsys_pattern(s, cp, ri);
  sunindextype lo = 0, hi = 0;
  for (sunindextype c = 0; c < 2 * n; ++c)
    for (sunindextype q = cp[c]; q < cp[c + 1]; ++q) {
      sunindextype i = ri[q] - n, j = c % n;
      if (i < 0 || i >= n) continue;
      if (i - j > lo) lo = i - j;
      if (j - i > hi) hi = j - i;
    }
  free(cp);
  free(ri);
  *kl = (int)lo, *ku = (int)hi;
  return XD_OK;
}

int xd_linsol_create(xd_linear_solver kind, const xd_bsys *s, N_Vector y,
                     SUNMatrix J, SUNContext ctx, SUNLinearSolver *out,
                     xd_error *err) {
  *out = NULL;
  if (kind == XD_LINEAR_SOLVER_KLU) {
    *out = SUNLinSol_KLU(y, J, ctx);
    return *out ? XD_OK
                : xd_error_set(err, XD_ERR_LIB, "%s: SUNLinSol_KLU failed",
                               s->name ? s->name : "solver");
  }
  int kl = 0, ku = 0;
  XD_TRY(rail_band(s, &kl, &ku, err));
  return xd_linsol_band_create(y, J, (sunindextype)s->n, kl, ku, ctx, out,
                               err);
}
