/* crossdyn: aligning a measured trajectory to the crossing by
 * cross-correlation with the design dip (docs/measurements.md). */
#include <math.h>
#include <stdlib.h>

#include "crossdyn/geometry.h"
#include "crossdyn/trajectory_io.h"

/* The design dip (G1) on a grid of spacing dx over [x0, x0 + (n-1) dx],
 * through the trajectory's band. */
static int dip_in_band(const xd_trajectory *t, const xd_geometry_params *g,
                       const xd_trajectory_params *p, double x0, size_t n,
                       double *d, xd_error *err) {
  for (size_t k = 0; k < n; ++k)
    d[k] = xd_geometry_design_dip(g, x0 + (double)k * t->dx);
  return xd_trajectory_bandpass_x(d, n, t->dx, p, t->v_mean, d, err);
}

int xd_trajectory_align(const xd_trajectory *t, const xd_geometry_params *g,
                        const xd_trajectory_params *p, double max_shift,
                        double *shift, xd_error *err) {
  *shift = 0.0;
  if (t->n < 3)
    return xd_error_set(err, XD_ERR_INPUT, "align: the trajectory is empty");
  const long m = (long)ceil(max_shift / t->dx);
  /* the dip on the trajectory's grid extended by the search range and by
   * the band's settling length at each end */
  const long pad = m + (long)ceil(2.0 * p->lambda_max / t->dx);
  const size_t n = t->n + 2 * (size_t)pad;
  double *d = xd_calloc(n, sizeof *d, err);
  if (!d) return XD_ERR_NOMEM;
  int rc = dip_in_band(t, g, p, t->x[0] - (double)pad * t->dx, n, d, err);
  double best = -INFINITY, c_prev = 0.0, c_best_prev = 0.0, c_best_next = 0.0;
  long s_best = 0;
  for (long s = -m; rc == XD_OK && s <= m; ++s) {
    double c = 0.0; /* z(x_k) against dip(x_k + s dx) */
    for (size_t k = 0; k < t->n; ++k) c += t->z[k] * d[(size_t)((long)k + pad + s)];
    if (c > best) best = c, s_best = s, c_best_prev = c_prev;
    if (s == s_best + 1) c_best_next = c;
    c_prev = c;
  }
  free(d);
  if (rc != XD_OK) return rc;
  if (!(best > 0.0))
    return xd_error_set(err, XD_ERR_INPUT,
                        "align: the trajectory does not correlate with the "
                        "design dip within +-%g m; give the record's "
                        "nose_position instead",
                        max_shift);
  double frac = 0.0; /* a parabola through the three around the maximum */
  if (s_best > -m && s_best < m) {
    double den = c_best_prev - 2.0 * best + c_best_next;
    if (den < 0.0) frac = 0.5 * (c_best_prev - c_best_next) / den;
  }
  /* dip(x + s) matches z(x): the record's x + s is the crossing's x */
  *shift = ((double)s_best + frac) * t->dx;
  return XD_OK;
}
