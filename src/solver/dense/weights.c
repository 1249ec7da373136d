/* crossdyn: the error weights of the adaptive solvers (dense_impl.h). */
#include <math.h>

#include "core/simd_impl.h"
#include "solver/dense/dense_impl.h"

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("tree-vectorize")
#endif

void xd_error_weights_init(xd_error_weights *w, const xd_bsys *s, double rtol,
                           const double *atol) {
  w->rtol = rtol;
  w->atol = atol;
  w->lumped = sqrt((double)s->nv);
}

/* w_i = s / (rtol |y_i| + atol_i) over [i0, i1), and whether a
 * denominator is not finite and positive; no early exit, so that the loop
 * vectorises (the same operations per element: the same weights). */
XD_VECTOR_CLONES
static long weights(sunindextype i0, sunindextype i1, double rtol, double s,
                    const double *restrict atol, const double *restrict y,
                    double *restrict ewt) {
  long bad = 0;
  for (sunindextype i = i0; i < i1; ++i) {
    const double d = rtol * fabs(y[i]) + atol[i];
    bad |= !((d > 0.0) & (d < INFINITY));
    ewt[i] = s / d;
  }
  return bad;
}

int xd_error_weights_eval(const xd_error_weights *w, const xd_bsys *s,
                          const double *y, double *ewt) {
  const sunindextype nv = s->nv, grid = 2 * (sunindextype)s->n;
  const long bad = weights(0, grid, w->rtol, 1.0, w->atol, y, ewt) |
                   weights(grid, nv, w->rtol, w->lumped, w->atol, y, ewt);
  return bad ? -1 : 0;
}
