/* crossdyn: the nodes of the rail's mesh, uniform or graded (model-notes M1,
 * M2; docs/model.md, "Graded mesh").
 *
 * The fine zone [X0, X1] (snapped outward to multiples of dx) keeps the
 * uniform nodes x_p = p dx. On each side the spacing is a C1 function of the
 * distance d from the fine zone (M1),
 *   sigma(d) = dx + (h - dx) S(d / D),  S(t) = 3 t^2 - 2 t^3 (t <= 1),
 *   sigma(d) = h beyond D,
 * whose slope is at most 1.5 (h - dx) / D = 0.8 (grading - 1): the ratio of
 * neighbouring cells, about exp(sigma'), stays below `grading` for every
 * grading in (1, 1.5] (0.8 <= ln(r)/(r - 1) there; M2), and the slope is
 * proportional to grading - 1. The nodes are d_j = phi^{-1}(j), phi(d) = int_0^d ds / sigma(s) the
 * mesh coordinate, with h <= dx_max chosen so that phi of the side's length
 * is a whole number: no cell is cut short at the track's end. Scaling dx,
 * dx_max and grading - 1 together by one factor scales sigma: that is the
 * mapped refinement x = X(xi) of a convergence study (docs/convergence.md). */
#include <math.h>
#include <stdlib.h>

#include "crossdyn/beam.h"

/* One side of the fine zone: the spacing ramp and its mesh coordinate. */
typedef struct {
  double dx, h, D; /* finest, coarsest spacing, ramp length */
  double slope;    /* largest sigma' */
  double cum[65];  /* phi at the panel ends k D / 64 */
} ramp;

enum { PANELS = 64 };

static double sigma(const ramp *r, double d) {
  if (d >= r->D) return r->h;
  double t = d / r->D;
  return r->dx + (r->h - r->dx) * t * t * (3.0 - 2.0 * t);
}

/* Five-point Gauss-Legendre of 1/sigma over [a, b] (within one panel, where
 * 1/sigma is a smooth rational function: exact to rounding). */
static double gl5(const ramp *r, double a, double b) {
  static const double xg[5] = {0.0, 0.5384693101056831, -0.5384693101056831,
                               0.9061798459386640, -0.9061798459386640};
  static const double wg[5] = {0.5688888888888889, 0.4786286704993665,
                               0.4786286704993665, 0.2369268850561891,
                               0.2369268850561891};
  double c = 0.5 * (a + b), hw = 0.5 * (b - a), s = 0.0;
  for (int k = 0; k < 5; ++k) s += wg[k] / sigma(r, c + hw * xg[k]);
  return hw * s;
}

static void ramp_init(ramp *r, double dx, double h, double grading) {
  r->dx = dx;
  r->h = h;
  r->slope = 0.8 * (grading - 1.0);
  r->D = 1.5 * (h - dx) / r->slope;
  r->cum[0] = 0.0;
  for (int k = 0; k < PANELS; ++k)
    r->cum[k + 1] = r->cum[k] + gl5(r, r->D * k / PANELS,
                                    r->D * (k + 1) / PANELS);
}

/* The mesh coordinate phi(d), in cells. */
static double phi(const ramp *r, double d) {
  if (!(r->D > 0.0)) return d / r->dx;
  if (d >= r->D) return r->cum[PANELS] + (d - r->D) / r->h;
  double p = d / r->D * PANELS;
  int k = (int)p;
  if (k >= PANELS) k = PANELS - 1;
  return r->cum[k] + gl5(r, r->D * k / PANELS, d);
}

/* d with phi(d) = j, Newton from the guess d0 (phi' = 1/sigma > 0 and
 * bounded: it converges from any guess within a cell). */
static double phi_inv(const ramp *r, double j, double d0) {
  double d = d0;
  for (int it = 0; it < 60; ++it) {
    double f = phi(r, d) - j, step = f * sigma(r, d);
    d -= step;
    if (d < 0.0) d = 0.0;
    if (fabs(step) <= 1e-15 * (1.0 + d)) break;
  }
  return d;
}

/* The cells of a side of length S = m dx: their count, and the ramp whose
 * coordinate ends on a whole number there (bisection in h). */
static size_t side_cells(double dx, double dx_max, double grading, size_t m,
                         ramp *r) {
  const double S = (double)m * dx;
  ramp_init(r, dx, dx_max, grading);
  double want = ceil(phi(r, S) - 1e-9);
  if (want >= (double)m) { /* the side is too short to grade */
    ramp_init(r, dx, dx, grading);
    return m;
  }
  double lo = dx, hi = dx_max; /* phi(S) falls as h grows */
  for (int it = 0; it < 200 && hi - lo > 1e-15 * dx_max; ++it) {
    double mid = 0.5 * (lo + hi);
    ramp_init(r, dx, mid, grading);
    if (phi(r, S) > want) lo = mid;
    else hi = mid;
  }
  ramp_init(r, dx, 0.5 * (lo + hi), grading);
  return (size_t)want;
}

/* The distances d_1..d_n of a side's nodes from the fine zone (d_n = S). */
static void side_nodes(const ramp *r, size_t n, double S, double *d) {
  double prev = 0.0;
  for (size_t j = 1; j <= n; ++j) {
    prev = j == n ? S : phi_inv(r, (double)j, prev + sigma(r, prev));
    d[j - 1] = prev;
  }
}

int xd_track_mesh_is_uniform(const xd_track_params *t) {
  return !(t->dx_max > t->dx) ||
         (t->fine_start <= 0.0 && t->fine_end >= t->length);
}

int xd_track_mesh(const xd_track_params *t, double **x, size_t *n_cells,
                  xd_error *err) {
  *x = NULL;
  *n_cells = 0;
  const double dx = t->dx, cells = t->length / dx, whole = floor(cells + 0.5);
  if (!(dx > 0.0) || fabs(cells - whole) > 1e-9 * cells || whole < 4.0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "[track] dx = %g m does not divide length = %g m into "
                        "whole cells (%.6f cells)",
                        dx, t->length, cells);
  const size_t M = (size_t)whole; /* the uniform grid's cells */
  if (xd_track_mesh_is_uniform(t)) {
    double *u = xd_calloc(M + 1, sizeof *u, err);
    if (!u) return XD_ERR_NOMEM;
    const double h = t->length / whole;
    for (size_t p = 0; p <= M; ++p) u[p] = (double)p * h;
    *x = u;
    *n_cells = M;
    return XD_OK;
  }
  if (!(t->grading > 1.0 && t->grading <= 1.5))
    return xd_error_set(err, XD_ERR_INPUT,
                        "[track] grading = %g; expected a ratio in (1, 1.5]",
                        t->grading);
  /* the fine zone on the uniform grid's nodes, snapped outward */
  double a = floor(fmax(0.0, t->fine_start) / dx + 1e-9);
  double b = ceil(fmin(t->length, t->fine_end) / dx - 1e-9);
  if (a < 0.0) a = 0.0;
  if (b > whole) b = whole;
  const size_t i0 = (size_t)a, i1 = (size_t)b;
  ramp left, right;
  size_t nl = side_cells(dx, t->dx_max, t->grading, i0, &left);
  size_t nr = side_cells(dx, t->dx_max, t->grading, M - i1, &right);
  size_t N = nl + (i1 - i0) + nr;
  double *u = xd_calloc(N + 1, sizeof *u, err);
  if (!u) return XD_ERR_NOMEM;
  const double X0 = (double)i0 * dx, X1 = (double)i1 * dx;
  /* left side: distances from X0 into u[0..nl-1], reversed */
  side_nodes(&left, nl, X0, u);
  for (size_t j = 0; j < nl / 2; ++j) {
    double s = u[j];
    u[j] = u[nl - 1 - j];
    u[nl - 1 - j] = s;
  }
  for (size_t j = 0; j < nl; ++j) u[j] = X0 - u[j];
  if (nl) u[0] = 0.0;
  for (size_t p = i0; p <= i1; ++p) u[nl + (p - i0)] = (double)p * dx;
  side_nodes(&right, nr, t->length - X1, u + nl + (i1 - i0) + 1);
  for (size_t j = 0; j < nr; ++j) u[nl + (i1 - i0) + 1 + j] += X1;
  if (nr) u[N] = t->length;
  /* M2: the spacing never grows by more than `grading` between neighbours */
  for (size_t p = 0; p < N; ++p) { /* cell p against cell p - 1 */
    double h1 = u[p + 1] - u[p], h0 = p ? u[p] - u[p - 1] : h1;
    if (!(h1 > 0.0) || fmax(h0 / h1, h1 / h0) > t->grading * (1.0 + 1e-9)) {
      free(u);
      return xd_error_set(err, XD_ERR_LIB,
                          "[track] graded mesh: cells %zu and %zu are %.6g m "
                          "and %.6g m: not increasing, or a ratio above "
                          "grading = %g",
                          p ? p - 1 : p, p, h0, h1, t->grading);
    }
  }
  *x = u;
  *n_cells = N;
  return XD_OK;
}

size_t xd_track_mesh_cells(const xd_track_params *t) {
  const double uniform = floor(t->length / t->dx + 0.5);
  if (xd_track_mesh_is_uniform(t) || !(uniform <= XD_MAX_CELLS))
    return uniform >= 0.0 && uniform <= XD_MAX_CELLS ? (size_t)uniform : 0;
  double *x = NULL;
  size_t n = 0;
  xd_error err;
  xd_error_clear(&err);
  if (xd_track_mesh(t, &x, &n, &err) != XD_OK) n = (size_t)uniform;
  free(x);
  return n;
}
