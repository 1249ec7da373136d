/* crossdyn: the error weights of the adaptive solvers (dense_impl.h). */
#include <math.h>

#include "solver/dense/dense_impl.h"

void xd_error_weights_init(xd_error_weights *w, const xd_bsys *s, double rtol,
                           const double *atol) {
  w->rtol = rtol;
  w->atol = atol;
  w->lumped = sqrt((double)s->nv);
}

int xd_error_weights_eval(const xd_error_weights *w, const xd_bsys *s,
                          const double *y, double *ewt) {
  const sunindextype nv = s->nv, grid = 2 * (sunindextype)s->n;
  for (sunindextype i = 0; i < nv; ++i) {
    double d = w->rtol * fabs(y[i]) + w->atol[i];
    if (!(d > 0.0) || !isfinite(d)) return -1;
    ewt[i] = (i < grid ? 1.0 : w->lumped) / d;
  }
  return 0;
}
