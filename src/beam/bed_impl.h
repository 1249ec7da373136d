/* crossdyn (private): the tensionless bed's law (docs/model.md,
 * "Tensionless bed", B1-B4), shared by the static solver, the reference
 * solvers' residual and the pass's support load.
 *
 * The rail's position w is measured down from its weightless rest, the
 * solvers' unknown z from the bilateral self-weight line w_s, (K_b + diag(r
 * k)) w_s = r q (B2), so that w = z + w_s. With the gap g >= 0 the bed's
 * compression is d = w - g = z + w_s - g and its force per length
 *   k f(d) + eta h(d) z_t,                                   (B1)
 * f the regularised max(0, d) of width e (B3):
 *   f = d (d >= e),  (d + e)^2 / (4 e) (|d| < e),  0 (d <= -e),
 * C1, and h = f' its contact fraction (damping acts in contact only; at
 * lift-off it fades with the contact over the same width). e = 0 is the
 * exact law (the static solver's active set).
 *
 * Written against the bilateral row k z + eta z_t, the law adds
 *   c = k (f(d) - d - g) + eta (h(d) - 1) z_t,                (B4)
 * exactly 0.0 where g = 0 and d >= e: there every result is the bilateral
 * bed's, bit for bit. */
#ifndef CROSSDYN_BED_IMPL_H
#define CROSSDYN_BED_IMPL_H

/* f(d) of B3, its slope h and h's slope (0 outside the smoothing). */
static inline double xd_bed_f(double d, double e, double *h, double *dh) {
  if (d >= e) {
    if (h) *h = 1.0;
    if (dh) *dh = 0.0;
    return d;
  }
  if (d <= -e) {
    if (h) *h = 0.0;
    if (dh) *dh = 0.0;
    return 0.0;
  }
  /* |d| < e, e > 0 here */
  const double s = d + e;
  if (h) *h = s / (2.0 * e);
  if (dh) *dh = 1.0 / (2.0 * e);
  return s * s / (4.0 * e);
}

/* B4: the correction of the bilateral row at one node (k, eta per length,
 * no row weight), with its derivatives in z and z_t (may be NULL). */
static inline double xd_bed_correction(double k, double eta, double ws,
                                       double g, double e, double z,
                                       double zt, double *dz, double *dzt) {
  const double d = z + ws - g;
  double h, dh;
  const double f = xd_bed_f(d, e, &h, &dh);
  if (dz) *dz = k * (h - 1.0) + eta * dh * zt;
  if (dzt) *dzt = eta * (h - 1.0);
  return k * (f - d - g) + eta * (h - 1.0) * zt;
}

/* Its time derivative along a motion with z_t, z_tt (the envelopes' cubic
 * in t needs the support load's slope). */
static inline double xd_bed_correction_rate(double k, double eta, double ws,
                                            double g, double e, double z,
                                            double zt, double ztt) {
  double dz, dzt;
  (void)xd_bed_correction(k, eta, ws, g, e, z, zt, &dz, &dzt);
  return dz * zt + dzt * ztt;
}

#endif
