/* crossdyn: what every solver checks of a new state (solver.h). */
#include <math.h>

#include "crossdyn/solver.h"
#include "core/finite_impl.h"

int xd_sink_check_state(const xd_sink *sink, const double *z,
                        const double *zd, size_t n, double t, double x_c,
                        const char *solver, xd_error *err) {
  if (!xd_all_finite(z, n) || !xd_all_finite(zd, n)) {
    size_t i = 0;
    while (i + 1 < n && isfinite(z[i]) && isfinite(zd[i])) ++i;
    return xd_error_set(err, XD_ERR_SOLVER,
                        "%s: the state turned non-finite at t = %.9g s, "
                        "contact at x = %.6g m (first at node %zu: z = %g m, "
                        "z_t = %g m/s); the dynamics blew up, check the "
                        "case's magnitudes and the time step",
                        solver, t, x_c, i, z[i], zd[i]);
  }
  if (sink->stop && *sink->stop)
    return xd_error_set(err, XD_ERR_INTERRUPTED,
                        "%s: interrupted at t = %.9g s (contact at x = %.6g "
                        "m)",
                        solver, t, x_c);
  return XD_OK;
}
