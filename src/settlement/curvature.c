/* crossdyn settlement: the curvature of the settlement line, smoothed over a
 * physical length (model-notes K7), evaluated from the window only (K8).
 *
 * At each node a parabola a + b u + c u^2, u = (x - x_c)/ell, is fitted by
 * weighted least squares to the nodal settlement with the triweight
 * w(u) = (1 - u^2)^3 on |u| < 1; the curvature is kappa = -2 c / ell^2
 * (sign of K3). The weighted sums are trapezoid-like quadratures of smooth
 * integrals that vanish with two derivatives at |u| = 1, so the estimate
 * converges to the continuous local fit as dx -> 0 at fixed ell (it does
 * not depend on how many nodes fall in the window), it is exact for any
 * parabola, and grid-scale ripple (-1)^p is annihilated to high order.
 * Near an edge of the window the fit window is shifted inward so that it
 * never reads settlement outside [x_a, x_b]. docs/settlement.md.
 * On a graded mesh (model-notes M6) each node's weight carries its length
 * r_j = ell_j / dx, so that the sums stay quadratures of the same integrals
 * and the fit does not depend on the grid. */
#include <math.h>
#include <stddef.h>

#include "crossdyn/settlement.h"

/* The grid: node positions x_j = j dx (x == NULL) or x[j], weights 1 or
 * r[j]. */
typedef struct {
  const double *x, *r;
  double dx, dx_max;
} grid;

static double pos(const grid *g, size_t j) {
  return g->x ? g->x[j] : (double)j * g->dx;
}

/* The first node at or after x, and the last at or before it. */
static size_t first_at(const grid *g, double x, size_t lo, size_t hi) {
  if (!g->x) {
    double f = ceil(x / g->dx);
    return f > (double)lo ? (f < (double)hi ? (size_t)f : hi) : lo;
  }
  const double t = x - 1e-12 * g->dx; /* bisection: x[lo..hi] increase */
  if (g->x[lo] >= t) return lo;
  if (g->x[hi] < t) return hi;
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (g->x[mid] >= t) hi = mid;
    else lo = mid;
  }
  return hi;
}
static size_t last_at(const grid *g, double x, size_t lo, size_t hi) {
  if (!g->x) {
    double f = floor(x / g->dx);
    return f < (double)hi ? (f > (double)lo ? (size_t)f : lo) : hi;
  }
  const double t = x + 1e-12 * g->dx;
  if (g->x[hi] <= t) return hi;
  if (g->x[lo] > t) return lo;
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (g->x[mid] <= t) lo = mid;
    else hi = mid;
  }
  return lo;
}

/* The fitted second-order coefficient c (in u) of the window centred at
 * x_c (m from node 0), half-width ell, nodes j_lo..j_hi. */
static int fit_parabola(const grid *g, const double *s, size_t j_lo,
                        size_t j_hi, double x_c, double ell, double *c2,
                        xd_error *err) {
  size_t j_ref = j_lo;
  if (!g->x) {
    j_ref = (size_t)lround(x_c / g->dx);
  } else {
    j_ref = first_at(g, x_c, j_lo, j_hi);
    if (j_ref > j_lo && x_c - g->x[j_ref - 1] < g->x[j_ref] - x_c) --j_ref;
  }
  if (j_ref < j_lo) j_ref = j_lo;
  if (j_ref > j_hi) j_ref = j_hi;
  double ref = s[j_ref]; /* subtracted: a uniform line gives exactly 0 */
  double M[5] = {0.0, 0.0, 0.0, 0.0, 0.0}, R[3] = {0.0, 0.0, 0.0};
  for (size_t j = j_lo; j <= j_hi; ++j) {
    double u = (pos(g, j) - x_c) / ell;
    if (fabs(u) >= 1.0) continue;
    double v = 1.0 - u * u, w = v * v * v, y = s[j] - ref;
    if (g->r) w *= g->r[j];
    double wu = w * u, wu2 = wu * u;
    M[0] += w;
    M[1] += wu;
    M[2] += wu2;
    M[3] += wu2 * u;
    M[4] += wu2 * u * u;
    R[0] += w * y;
    R[1] += wu * y;
    R[2] += wu2 * y;
  }
  /* normal equations [M[0] M[1] M[2]; M[1] M[2] M[3]; M[2] M[3] M[4]]
   * (a b c) = R, Cramer */
  double m00 = M[0], m01 = M[1], m02 = M[2], m11 = M[2], m12 = M[3], m22 = M[4];
  double det = m00 * (m11 * m22 - m12 * m12) - m01 * (m01 * m22 - m12 * m02) +
               m02 * (m01 * m12 - m11 * m02);
  if (!(det > 1e-12 * m00 * m11 * m22))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement curvature: the fit window at x = %.6g m "
                        "holds too few nodes (dx = %.6g m, curvature_length "
                        "= %.6g m); expected curvature_length >= 2 dx",
                        x_c, g->dx_max, ell);
  double detc = m00 * (m11 * R[2] - R[1] * m12) -
                m01 * (m01 * R[2] - R[1] * m02) +
                R[0] * (m01 * m12 - m11 * m02);
  *c2 = detc / det;
  return XD_OK;
}

/* K7, K8: smoothed curvature from the window i_a..i_b, held outside. */
static int curvature(const grid *g, size_t n, const double *s, size_t i_a,
                     size_t i_b, double ell, double *kappa, xd_error *err) {
  const double dx = g->dx_max;
  if (!s || !kappa || n < 3 || !(dx > 0.0) || !(ell > 0.0))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement curvature: no line (n = %zu, dx = %.6g m, "
                        "curvature_length = %.6g m); expected n >= 3, dx > 0, "
                        "curvature_length > 0",
                        n, dx, ell);
  if (ell < 2.0 * dx * (1.0 - 1e-12))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement curvature: curvature_length = %.6g m is "
                        "shorter than 2 dx = %.6g m; expected a fit over at "
                        "least 4 cells",
                        ell, 2.0 * dx);
  if (i_a >= i_b || i_b >= n ||
      pos(g, i_b) - pos(g, i_a) < 2.0 * ell * (1.0 - 1e-12))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement curvature: the window nodes %zu..%zu "
                        "(%.6g m) of %zu are shorter than 2 curvature_length "
                        "= %.6g m",
                        i_a, i_b,
                        i_b > i_a && i_b < n ? pos(g, i_b) - pos(g, i_a) : 0.0, n,
                        2.0 * ell);
  double x_a = pos(g, i_a), x_b = pos(g, i_b);
  double xc_lo = x_a + ell, xc_hi = x_b - ell;
  if (xc_lo > xc_hi) xc_lo = xc_hi = 0.5 * (x_a + x_b);
  double c_lo = NAN, c_hi = NAN; /* the two shifted fits, computed once */
  for (size_t p = i_a; p <= i_b; ++p) {
    double x_c = pos(g, p), c2 = 0.0;
    double *cache = NULL;
    if (x_c <= xc_lo) {
      x_c = xc_lo;
      cache = &c_lo;
    } else if (x_c >= xc_hi) {
      x_c = xc_hi;
      cache = &c_hi;
    }
    if (cache && !isnan(*cache)) {
      c2 = *cache;
    } else {
      size_t j_lo = first_at(g, x_c - ell, i_a, i_b);
      size_t j_hi = last_at(g, x_c + ell, j_lo, i_b);
      XD_TRY(fit_parabola(g, s, j_lo, j_hi, x_c, ell, &c2, err));
      if (cache) *cache = c2;
    }
    kappa[p] = -2.0 * c2 / (ell * ell);
  }
  for (size_t p = 0; p < i_a; ++p)
    kappa[p] = kappa[i_a];
  for (size_t p = i_b + 1; p < n; ++p)
    kappa[p] = kappa[i_b];
  return XD_OK;
}

int xd_settlement_curvature_of(size_t n, double dx, const double *s, size_t i_a,
                               size_t i_b, double ell, double *kappa,
                               xd_error *err) {
  grid g = {NULL, NULL, dx, dx};
  return curvature(&g, n, s, i_a, i_b, ell, kappa, err);
}

int xd_settlement_curvature_on(size_t n, const double *x, const double *r,
                               const double *s, size_t i_a, size_t i_b,
                               double ell, double *kappa, xd_error *err) {
  double hmin = INFINITY, hmax = 0.0;
  for (size_t j = 0; x && j + 1 < n; ++j) {
    hmin = fmin(hmin, x[j + 1] - x[j]);
    hmax = fmax(hmax, x[j + 1] - x[j]);
  }
  grid g = {x, r, hmin, hmax};
  return curvature(&g, n, s, i_a, i_b, ell, kappa, err);
}
