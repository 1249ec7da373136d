/* crossdyn: cubic B-spline contact weights (C2 moving contact point). */
#include <math.h>

#include "crossdyn/contact.h"

void xd_contact_weights_eval(double dx, double x_c, xd_contact_weights *w) {
  double s = x_c / dx, cell = floor(s), xi = s - cell;
  double m = 1.0 - xi;
  w->i0 = (long)cell - 1;
  /* uniform cubic B-spline basis on the nodes i0 .. i0+3 */
  w->B[0] = m * m * m / 6.0;
  w->B[1] = (3.0 * xi * xi * xi - 6.0 * xi * xi + 4.0) / 6.0;
  w->B[2] = (-3.0 * xi * xi * xi + 3.0 * xi * xi + 3.0 * xi + 1.0) / 6.0;
  w->B[3] = xi * xi * xi / 6.0;
  double d[4] = {-0.5 * m * m, (9.0 * xi * xi - 12.0 * xi) / 6.0,
                 (-9.0 * xi * xi + 6.0 * xi + 3.0) / 6.0, 0.5 * xi * xi};
  double d2[4] = {m, 3.0 * xi - 2.0, -3.0 * xi + 1.0, xi};
  for (int k = 0; k < 4; ++k) {
    w->dB[k] = d[k] / dx;
    w->d2B[k] = d2[k] / (dx * dx);
  }
}

/* M5: on a graded mesh the uniform B-spline in the mesh coordinate xi(x),
 * C2 in x because xi is; the chain rule gives the x derivatives. */
void xd_contact_weights_on(const xd_beam *b, double x_c,
                           xd_contact_weights *w) {
  if (xd_beam_is_uniform(b)) {
    xd_contact_weights_eval(xd_beam_dx(b), x_c, w);
    return;
  }
  double xi, d1, d2;
  xd_beam_coordinate(b, x_c, &xi, &d1, &d2);
  xd_contact_weights_eval(1.0, xi, w);
  for (int k = 0; k < 4; ++k) {
    double db = w->dB[k];
    w->dB[k] = db * d1;
    w->d2B[k] = w->d2B[k] * d1 * d1 + db * d2;
  }
}

size_t xd_contact_load_nodes(const xd_beam *b, double x_c, size_t nodes[4],
                             double w[4]) {
  xd_contact_weights cw;
  xd_contact_weights_on(b, x_c, &cw);
  const long N = (long)xd_beam_num_nodes(b) - 1;
  size_t n = 0;
  for (int k = 0; k < 4; ++k) {
    long p = cw.i0 + k;
    if (p < 1 || p > N - 1) continue;
    nodes[n] = (size_t)p;
    w[n] = cw.B[k];
    ++n;
  }
  return n;
}
