/* crossdyn: the finite-difference beam on a viscoelastic bed, eq. (1)-(13). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "beam/band_impl.h"
#include "beam/bed_impl.h"
#include "core/math_impl.h"
#include "crossdyn/beam.h"
#include "geometry/table_impl.h"

struct xd_beam {
  size_t n_cells; /* N */
  double dx;      /* the finest spacing (every spacing when uniform) */
  double dx_max;  /* the coarsest */
  int uniform;    /* x_p = p dx exactly, r = 1 */
  xd_boundary bc;
  double *m, *k, *eta, *EI; /* N + 1 each */
  double *x, *r;  /* N + 1 each: nodes, row weights ell_p / dx (M3) */
  xd_table *map;  /* graded: the mesh coordinate xi(x), C2 (M5) */
  int tensionless; /* the bed's law (B1): 0 bilateral, 1 tensionless */
  double q;        /* the hanging weight per length (N/m), B2 */
  double eps;      /* the regularisation width (m), B3 */
  double *gap;     /* N + 1: the gap g under the rail (m), B5 */
  double *gap_table;    /* N + 1: the measured gap at the nodes, B6, or NULL */
  char *gap_text;       /* its file's bytes as read (embedded in outputs) */
  size_t gap_len;
};

/* The node arrays of a beam: x and the row weights r_p = ell_p / dx, ell_p
 * = (h_{p-1} + h_p) / 2 the length a node stands for (M3); exactly 1 on a
 * uniform grid, so that its rows are bit for bit today's. */
static int alloc_nodes(xd_beam *b, xd_error *err) {
  size_t n = b->n_cells + 1;
  b->x = xd_calloc(2 * n, sizeof(double), err);
  if (!b->x) return XD_ERR_NOMEM;
  b->r = b->x + n;
  return XD_OK;
}

int xd_beam_create(size_t n_cells, double dx, xd_boundary bc, xd_beam **out,
                   xd_error *err) {
  *out = NULL;
  if (n_cells < 4)
    return xd_error_set(err, XD_ERR_INPUT,
                        "the beam needs at least 4 cells, got %zu", n_cells);
  if (!(dx > 0.0))
    return xd_error_set(err, XD_ERR_INPUT, "dx must be positive, got %g", dx);
  xd_beam *b = xd_calloc(1, sizeof *b, err);
  if (!b) return XD_ERR_NOMEM;
  b->n_cells = n_cells;
  b->dx = dx;
  b->bc = bc;
  size_t n = n_cells + 1;
  b->m = xd_calloc(4 * n, sizeof(double), err);
  if (!b->m) {
    free(b);
    return XD_ERR_NOMEM;
  }
  b->k = b->m + n;
  b->eta = b->k + n;
  b->EI = b->eta + n;
  b->gap = xd_calloc(n, sizeof(double), err);
  if (!b->gap) {
    free(b->m);
    free(b);
    return XD_ERR_NOMEM;
  }
  b->dx_max = dx;
  b->uniform = 1;
  if (alloc_nodes(b, err) != XD_OK) {
    xd_beam_destroy(&b);
    return XD_ERR_NOMEM;
  }
  for (size_t p = 0; p < n; ++p) {
    b->x[p] = (double)p * dx;
    b->r[p] = 1.0;
  }
  *out = b;
  return XD_OK;
}

int xd_beam_create_mesh(size_t n_cells, const double *x, xd_boundary bc,
                        xd_beam **out, xd_error *err) {
  *out = NULL;
  if (n_cells < 4)
    return xd_error_set(err, XD_ERR_INPUT,
                        "the beam needs at least 4 cells, got %zu", n_cells);
  double hmin = INFINITY, hmax = 0.0;
  for (size_t p = 0; p < n_cells; ++p) {
    double h = x[p + 1] - x[p];
    if (!(h > 0.0) || !isfinite(h))
      return xd_error_set(err, XD_ERR_INPUT,
                          "the beam's nodes must increase: x[%zu] = %g m, "
                          "x[%zu] = %g m",
                          p, x[p], p + 1, x[p + 1]);
    hmin = fmin(hmin, h);
    hmax = fmax(hmax, h);
  }
  XD_TRY(xd_beam_create(n_cells, hmin, bc, out, err));
  xd_beam *b = *out;
  if (hmax - hmin <= 1e-12 * hmin) return XD_OK; /* uniform after all */
  b->uniform = 0;
  b->dx_max = hmax;
  const size_t N = n_cells;
  for (size_t p = 0; p <= N; ++p) {
    double h0 = p > 0 ? x[p] - x[p - 1] : x[1] - x[0];
    double h1 = p < N ? x[p + 1] - x[p] : x[N] - x[N - 1];
    b->x[p] = x[p];
    b->r[p] = 0.5 * (p > 0 ? h0 : 0.0) / hmin + 0.5 * (p < N ? h1 : 0.0) / hmin;
  }
  /* M5: the mesh coordinate xi(x), the natural cubic spline through
   * (x_p, p): C2, and linear wherever the mesh is uniform */
  double *xi = xd_calloc(N + 1, sizeof *xi, err);
  if (!xi) {
    xd_beam_destroy(out);
    return XD_ERR_NOMEM;
  }
  for (size_t p = 0; p <= N; ++p) xi[p] = (double)p;
  int rc = xd_table_create(N + 1, b->x, xi, &b->map, err);
  free(xi);
  if (rc != XD_OK) xd_beam_destroy(out);
  return rc;
}

int xd_beam_create_from_params(const xd_track_params *t, xd_beam **out,
                               xd_error *err) {
  *out = NULL;
  double *x = NULL;
  size_t n = 0;
  XD_TRY(xd_track_mesh(t, &x, &n, err));
  int rc = xd_track_mesh_is_uniform(t)
               ? xd_beam_create(n, t->length / (double)n, t->boundary, out, err)
               : xd_beam_create_mesh(n, x, t->boundary, out, err);
  free(x);
  if (rc != XD_OK) return rc;
  xd_beam_set_uniform(*out, t->mass_per_length, t->bed_stiffness,
                      t->bed_viscosity, t->bending_stiffness);
  if (t->bed != XD_BED_TENSIONLESS) return XD_OK;
  xd_beam_set_bed(*out, 1, t->hanging_load, t->bed_smoothing);
  xd_beam_void_gap(*out, t, xd_beam_gap(*out));
  return XD_OK;
}

/* B5: a prescribed void, g = D (1 - cos 2 pi s) / 2 with s = (x - x0) /
 * (x1 - x0) over [x0, x1] (C1), or D at the nodes strictly inside. */
void xd_beam_void_gap(const xd_beam *b, const xd_track_params *t, double *g) {
  const double D = t->void_depth, x0 = t->void_start, x1 = t->void_end;
  for (size_t p = 0; p <= b->n_cells; ++p) {
    const double x = b->x[p];
    double v = 0.0;
    if (D > 0.0 && x > x0 && x < x1)
      v = t->void_shape == XD_VOID_RECTANGULAR
              ? D
              : 0.5 * D * (1.0 - cos(2.0 * XD_PI * (x - x0) / (x1 - x0)));
    g[p] = v + (b->gap_table ? b->gap_table[p] : 0.0);
  }
}

/* B6: the measured gap, linear between the table's points (a spline could
 * undershoot zero between two points of a void's edge). */
int xd_beam_load_gap_table(xd_beam *b, const xd_track_params *t,
                           const char *case_file, const char *text,
                           size_t len, xd_error *err) {
  if (!t->gap_table[0]) return XD_OK;
  xd_table *tab = NULL;
  char *bytes = NULL;
  int rc = xd_table_load_kind(&XD_TABLE_GAP, t->gap_table, case_file, text,
                              len, &tab, &bytes, &len, err);
  const size_t n = b->n_cells + 1;
  double *g = rc == XD_OK ? xd_calloc(n, sizeof *g, err) : NULL;
  if (rc == XD_OK && !g) rc = XD_ERR_NOMEM;
  for (size_t p = 0; rc == XD_OK && p < n; ++p) {
    double dz, d2z;
    xd_table_eval(tab, b->x[p], &g[p], &dz, &d2z);
  }
  xd_table_destroy(&tab);
  if (rc != XD_OK) {
    free(g);
    free(bytes);
    return rc;
  }
  free(b->gap_table);
  free(b->gap_text);
  b->gap_table = g, b->gap_text = bytes, b->gap_len = len;
  xd_beam_void_gap(b, t, b->gap);
  return XD_OK;
}

const char *xd_beam_gap_table_text(const xd_beam *b, size_t *len) {
  if (len) *len = b && b->gap_text ? b->gap_len : 0;
  return b ? b->gap_text : NULL;
}

void xd_beam_set_bed(xd_beam *b, int tensionless, double q, double eps) {
  b->tensionless = tensionless != 0;
  b->q = q;
  b->eps = eps;
}
int xd_beam_is_tensionless(const xd_beam *b) { return b->tensionless; }
double xd_beam_hanging_load(const xd_beam *b) { return b->q; }
double xd_beam_bed_smoothing(const xd_beam *b) { return b->eps; }
double *xd_beam_gap(xd_beam *b) { return b->gap; }
const double *xd_beam_gap_c(const xd_beam *b) { return b->gap; }

void xd_beam_destroy(xd_beam **b) {
  if (!b || !*b) return;
  free((*b)->m);
  free((*b)->gap);
  free((*b)->gap_table);
  free((*b)->gap_text);
  free((*b)->x);
  xd_table_destroy(&(*b)->map);
  free(*b);
  *b = NULL;
}

size_t xd_beam_num_nodes(const xd_beam *b) { return b->n_cells + 1; }
double xd_beam_dx(const xd_beam *b) { return b->dx; }
xd_boundary xd_beam_boundary(const xd_beam *b) { return b->bc; }
double xd_beam_x(const xd_beam *b, size_t p) { return b->x[p]; }
double xd_beam_dx_max(const xd_beam *b) { return b->dx_max; }
int xd_beam_is_uniform(const xd_beam *b) { return b->uniform; }
const double *xd_beam_nodes(const xd_beam *b) { return b->x; }
const double *xd_beam_row_weights(const xd_beam *b) { return b->r; }

void xd_beam_coordinate(const xd_beam *b, double x, double *xi, double *dxi,
                        double *d2xi) {
  if (b->uniform) {
    *xi = x / b->dx, *dxi = 1.0 / b->dx, *d2xi = 0.0;
    return;
  }
  xd_table_eval(b->map, x, xi, dxi, d2xi);
}
double *xd_beam_mass(xd_beam *b) { return b->m; }
double *xd_beam_stiffness(xd_beam *b) { return b->k; }
double *xd_beam_viscosity(xd_beam *b) { return b->eta; }
double *xd_beam_ei(xd_beam *b) { return b->EI; }
const double *xd_beam_mass_c(const xd_beam *b) { return b->m; }
const double *xd_beam_stiffness_c(const xd_beam *b) { return b->k; }
const double *xd_beam_viscosity_c(const xd_beam *b) { return b->eta; }
const double *xd_beam_ei_c(const xd_beam *b) { return b->EI; }

void xd_beam_set_uniform(xd_beam *b, double m, double k, double eta,
                         double EI) {
  for (size_t p = 0; p <= b->n_cells; ++p) {
    b->m[p] = m;
    b->k[p] = k;
    b->eta[p] = eta;
    b->EI[p] = EI;
  }
}

/* Ghost-node sign at the ends (S2): z_{-1} = g z_1. */
static double ghost_sign(const xd_beam *b) {
  return b->bc == XD_BOUNDARY_CLAMPED ? 1.0 : -1.0;
}

/* M3 on a graded mesh: curvature q's stencil kappa_q = G_q z / ell~_q,
 * G_q z = (z_{q+1} - z_q)/h_q - (z_q - z_{q-1})/h_{q-1}, over the nodes
 * p0..p0+2 (a[]), and its weight c_q = EI_q w_q / (ell~_q^2 dx) in the
 * bending energy sum_q c_q (G_q z)^2 / 2 (times dx): interior w_q = ell~_q
 * = (h_{q-1} + h_q)/2; at an end the ghost node mirrors the first cell,
 * ell~ = h, w = h/2 (S2). With the rows scaled by r_p = ell_p/dx this is
 * (K_b/dx) = G^T diag(c) G, symmetric, and on a uniform grid exactly the
 * 5-point stencil (3). */
static void graded_stencil(const xd_beam *b, size_t q, double a[3], long *p0,
                           double *c) {
  const size_t N = b->n_cells;
  const double g = ghost_sign(b);
  if (q == 0 || q == N) {
    double h = q == 0 ? b->x[1] - b->x[0] : b->x[N] - b->x[N - 1];
    a[0] = (1.0 + g) / h, a[1] = a[2] = 0.0;
    *p0 = q == 0 ? 1 : (long)N - 1;
    *c = b->EI[q] / (2.0 * h * b->dx);
    return;
  }
  double h0 = b->x[q] - b->x[q - 1], h1 = b->x[q + 1] - b->x[q];
  a[0] = 1.0 / h0, a[1] = -(1.0 / h0 + 1.0 / h1), a[2] = 1.0 / h1;
  *p0 = (long)q - 1;
  *c = b->EI[q] / (0.5 * (h0 + h1) * b->dx);
}

/* out_p += sign a_{q,p} c_q G_q z at the interior nodes, for curvatures
 * q = q0..q1: the nodal forces G^T diag(c) G z (over dx) of M3; G_q z takes
 * z_0 and z_N as given and the ghost node's g z_1 (g z_{N-1}) at an end. */
static void graded_moments(const xd_beam *b, size_t q0, size_t q1,
                           const double *z, double sign, double *out) {
  const size_t N = b->n_cells;
  for (size_t q = q0; q <= q1; ++q) {
    double a[3], c;
    long p0;
    graded_stencil(b, q, a, &p0, &c);
    double G = q == 0   ? a[0] * z[1] - 2.0 * z[0] / (b->x[1] - b->x[0])
               : q == N ? a[0] * z[N - 1] - 2.0 * z[N] / (b->x[N] - b->x[N - 1])
                        : a[0] * z[q - 1] + a[1] * z[q] + a[2] * z[q + 1];
    const double M = c * G; /* the moment */
    for (int r = 0; r < 3; ++r) {
      long p = p0 + r;
      if (p >= 1 && p <= (long)N - 1) out[p] += sign * a[r] * M;
    }
  }
}

static void graded_bending(const xd_beam *b, const double *z, double *out) {
  const size_t N = b->n_cells;
  for (size_t p = 0; p <= N; ++p) out[p] = 0.0;
  graded_moments(b, 0, N, z, 1.0, out);
  for (size_t p = 1; p < N; ++p) out[p] /= b->r[p]; /* line load */
}

static void graded_diagonals(const xd_beam *b, double *d0, double *d1,
                             double *d2) {
  const size_t N = b->n_cells;
  for (size_t q = 0; q <= N; ++q) {
    double a[3], c;
    long p0;
    graded_stencil(b, q, a, &p0, &c);
    for (int r = 0; r < 3; ++r) {
      long pr = p0 + r;
      if (pr < 1 || pr > (long)N - 1 || a[r] == 0.0) continue;
      for (int k = r; k < 3; ++k) {
        long pc = p0 + k;
        if (pc < 1 || pc > (long)N - 1 || a[k] == 0.0) continue;
        double v = c * a[r] * a[k];
        size_t i = (size_t)(pr - 1);
        if (k == r) d0[i] += v;
        else if (k == r + 1) d1[i] += v;
        else d2[i] += v;
      }
    }
  }
}

/* The bending operator as moments at the nodes, S1 and eq. (3):
 * kappa_q = z_{q-1} - 2 z_q + z_{q+1} (ghosts at the ends), weight w_q = 1
 * inside and 1/2 at the two end nodes (trapezoidal bending energy), and
 * row p = sum_q w_q EI_q kappa_q d(kappa_q)/d(z_p) / dx^4. Constant EI gives
 * exactly the 5-point stencil (3); the ends give 5 (simply supported) or 7
 * (clamped) on the first diagonal. The operator is symmetric. */
void xd_beam_apply_bending(const xd_beam *b, const double *z, double *out) {
  const size_t N = b->n_cells;
  const double g = ghost_sign(b), s = 1.0 / pow(b->dx, 4);
  /* moments w_q EI_q kappa_q, recomputed per row to avoid scratch memory */
#define XD_KAPPA(q)                                                          \
  ((q) == 0    ? 0.5 * b->EI[0] * (g * z[1] - 2.0 * z[0] + z[1])             \
   : (q) == N  ? 0.5 * b->EI[N] * (z[N - 1] - 2.0 * z[N] + g * z[N - 1])     \
               : b->EI[q] * (z[(q)-1] - 2.0 * z[q] + z[(q) + 1]))
  if (!b->uniform) {
    graded_bending(b, z, out);
    return;
  }
  out[0] = out[N] = 0.0;
  for (size_t p = 1; p < N; ++p) {
    double left = p == 1 ? (1.0 + g) : 1.0; /* d kappa_{p-1} / d z_p */
    double right = p == N - 1 ? (1.0 + g) : 1.0;
    out[p] = s * (left * XD_KAPPA(p - 1) - 2.0 * XD_KAPPA(p) +
                  right * XD_KAPPA(p + 1));
  }
#undef XD_KAPPA
}

int xd_beam_stiffness_diagonals(const xd_beam *b, double *d0, double *d1,
                                double *d2, xd_error *err) {
  (void)err;
  const size_t N = b->n_cells, n = N - 1;
  const double g = ghost_sign(b), s = 1.0 / pow(b->dx, 4);
  for (size_t i = 0; i < n; ++i) d0[i] = d1[i] = d2[i] = 0.0;
  if (!b->uniform) {
    graded_diagonals(b, d0, d1, d2);
    for (size_t i = 0; i < n; ++i) d0[i] += b->r[i + 1] * b->k[i + 1];
    return XD_OK;
  }
  /* add w_q EI_q a_q a_q^T for each curvature stencil a_q over the unknowns */
  for (size_t q = 0; q <= N; ++q) {
    double a[3];
    long p0; /* node of a[0] */
    double w = (q == 0 || q == N) ? 0.5 : 1.0;
    if (q == 0) {
      a[0] = 1.0 + g, a[1] = a[2] = 0.0, p0 = 1;
    } else if (q == N) {
      a[0] = 1.0 + g, a[1] = a[2] = 0.0, p0 = (long)N - 1;
    } else {
      a[0] = 1.0, a[1] = -2.0, a[2] = 1.0, p0 = (long)q - 1;
    }
    for (int r = 0; r < 3; ++r) {
      long pr = p0 + r;
      if (pr < 1 || pr > (long)N - 1 || a[r] == 0.0) continue;
      for (int c = r; c < 3; ++c) {
        long pc = p0 + c;
        if (pc < 1 || pc > (long)N - 1 || a[c] == 0.0) continue;
        double v = s * w * b->EI[q] * a[r] * a[c];
        size_t i = (size_t)(pr - 1);
        if (c == r) d0[i] += v;
        else if (c == r + 1) d1[i] += v;
        else d2[i] += v;
      }
    }
  }
  for (size_t i = 0; i < n; ++i) d0[i] += b->k[i + 1];
  return XD_OK;
}

/* The cell [x_i, x_{i+1}] that holds x (clamped to 0..N-1), by bisection
 * on a graded mesh. */
size_t xd_beam_cell(const xd_beam *b, double x) {
  const size_t N = b->n_cells;
  if (b->uniform) {
    double c = floor(x / b->dx);
    return c < 0.0 ? 0 : c > (double)(N - 1) ? N - 1 : (size_t)c;
  }
  if (!(x > b->x[0])) return 0;
  if (x >= b->x[N]) return N - 1;
  size_t lo = 0, hi = N;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (b->x[mid] <= x) lo = mid;
    else hi = mid;
  }
  return lo;
}

size_t xd_beam_nearest_node(const xd_beam *b, double x) {
  if (!b->uniform) {
    size_t i = xd_beam_cell(b, x);
    if (x - b->x[i] > b->x[i + 1] - x) ++i;
    if (i < 1) i = 1;
    if (i > b->n_cells - 1) i = b->n_cells - 1;
    return i;
  }
  double r = floor(x / b->dx + 0.5);
  if (r < 1.0) r = 1.0;
  if (r > (double)(b->n_cells - 1)) r = (double)(b->n_cells - 1);
  return (size_t)r;
}

int xd_beam_static(const xd_beam *b, size_t n_load, const size_t *nodes,
                   const double *w, double P, double *z, xd_error *err) {
  const size_t N = b->n_cells, n = N - 1;
  double *d = xd_calloc(3 * n, sizeof *d, err);
  if (!d) return XD_ERR_NOMEM;
  xd_band *band = NULL;
  int rc = xd_beam_stiffness_diagonals(b, d, d + n, d + 2 * n, err);
  if (rc == XD_OK) rc = xd_band_create(n, d, d + n, d + 2 * n, &band, err);
  if (rc == XD_OK) {
    for (size_t p = 0; p <= N; ++p) z[p] = 0.0;
    for (size_t l = 0; l < n_load; ++l) {
      if (nodes[l] < 1 || nodes[l] > N - 1) continue; /* ends carry no load */
      z[nodes[l]] += P * w[l] / b->dx;                /* line load, eq. (5) */
    }
    rc = xd_band_solve(band, z + 1, err);
    z[0] = z[N] = 0.0;
  }
  xd_band_destroy(&band);
  free(d);
  return rc;
}

/* B2: the bilateral self-weight line, (K_b + diag(r k)) w_s = r q. */
int xd_beam_self_weight_line(const xd_beam *b, double *ws, xd_error *err) {
  const size_t N = b->n_cells, n = N - 1;
  for (size_t p = 0; p <= N; ++p) ws[p] = 0.0;
  if (!(b->q > 0.0)) return XD_OK;
  double *d = xd_calloc(3 * n, sizeof *d, err);
  if (!d) return XD_ERR_NOMEM;
  xd_band *band = NULL;
  int rc = xd_beam_stiffness_diagonals(b, d, d + n, d + 2 * n, err);
  if (rc == XD_OK) rc = xd_band_create(n, d, d + n, d + 2 * n, &band, err);
  for (size_t p = 1; rc == XD_OK && p < N; ++p) ws[p] = b->r[p] * b->q;
  if (rc == XD_OK) rc = xd_band_solve(band, ws + 1, err);
  ws[0] = ws[N] = 0.0;
  xd_band_destroy(&band);
  free(d);
  return rc;
}

/* The static rail on the tensionless bed (B1-B4): Newton on
 *   R(z) = F - K_b z - r k z - r c(z) = 0,  J = K_b + diag(r k h),
 * from the bilateral solution z (xd_beam_static's, given). The residual
 * takes the bending from the
 * moments (xd_beam_apply_bending) and the bed apart: in the band matrix the
 * bending entries EI/dx^4 swamp k (at dx = 5 mm, k keeps 3 digits), so the
 * matrix only preconditions and the iteration refines to the accuracy of
 * the moments. Each node's state is lifted (d <= -e), in the smoothing
 * (|d| < e) or in contact (d >= e); with e = 0 it is the active-set method.
 * Done when no state changed and the step is below 1e-12 of the
 * deflection or 1e-3 e (or, where no state changed in 200 steps and the
 * step stays at the rounding's level, 1e-9 of the deflection). */
static int static_tensionless(const xd_beam *b, const double *F, double eps,
                              double *z, const double *ws, double *d,
                              unsigned char *state, double *bend,
                              xd_error *err) {
  const size_t N = b->n_cells, n = N - 1;
  double *J = d + 3 * n, *R = J + n;
  xd_band *band = NULL;
  int rc = XD_OK;
  double scale = 0.0, step = INFINITY, size = 0.0;
  for (size_t p = 0; p <= N; ++p) scale = fmax(scale, fabs(ws[p]));
  for (int it = 0; rc == XD_OK; ++it) {
    size_t changed = 0, acting = 0;
    xd_beam_apply_bending(b, z, bend);
    for (size_t i = 0; i < n; ++i) {
      const size_t p = i + 1;
      double dz;
      double c = xd_bed_correction(b->k[p], 0.0, ws[p], b->gap[p], eps, z[p],
                                   0.0, &dz, NULL);
      const double dd = z[p] + ws[p] - b->gap[p];
      const unsigned char st = dd <= -eps ? 0 : (dd >= eps ? 2 : 1);
      changed += it == 0 || st != state[i];
      acting += c != 0.0;
      state[i] = st;
      /* every row carries r_p (M3): the band's bending row is r_p times
       * xd_beam_apply_bending's (EI z_xx)_xx */
      R[i] = F[i] - (b->r[p] * bend[p] + b->r[p] * b->k[p] * z[p] +
                     b->r[p] * c);
      J[i] = d[i] + b->r[p] * dz;
    }
    if (!acting) break; /* the bilateral solution holds (B4): in contact
                           over no gap everywhere */
    /* with e > 0 Newton may circle in the smoothing, where h has kinks
     * (its second derivative jumps at |d| = e): a step below 1e-3 e is
     * below the law's own resolution */
    if (!changed && (step <= 1e-12 * size || step <= 1e-3 * eps)) break;
    if (it == 200) {
      if (!changed && step <= 1e-9 * size) break;
      return xd_error_set(err, XD_ERR_SOLVER,
                          "static: the tensionless bed's contact did not "
                          "settle in 200 Newton steps (last step %.3g m of "
                          "%.3g m, %zu nodes changed contact)",
                          step, size, changed);
    }
    rc = xd_band_create(n, J, d + n, d + 2 * n, &band, err);
    if (rc == XD_OK) rc = xd_band_solve(band, R, err);
    xd_band_destroy(&band);
    step = 0.0, size = scale;
    for (size_t i = 0; rc == XD_OK && i < n; ++i) {
      z[i + 1] += R[i];
      step = fmax(step, fabs(R[i]));
      size = fmax(size, fabs(z[i + 1]));
    }
  }
  return rc;
}

int xd_beam_static_bed(const xd_beam *b, size_t n_load, const size_t *nodes,
                       const double *w, double P, double eps, double *z,
                       double *ws, xd_error *err) {
  const size_t N = b->n_cells, n = N - 1;
  if (!b->tensionless) {
    if (ws)
      for (size_t p = 0; p <= N; ++p) ws[p] = 0.0;
    return xd_beam_static(b, n_load, nodes, w, P, z, err);
  }
  double *d = xd_calloc(6 * n + 2 * (N + 1), sizeof *d, err);
  unsigned char *state = d ? xd_calloc(n, 1, err) : NULL;
  if (!state) {
    free(d);
    return XD_ERR_NOMEM;
  }
  double *F = d + 5 * n, *line = F + n, *bend = line + N + 1;
  for (size_t l = 0; l < n_load; ++l)
    if (nodes[l] >= 1 && nodes[l] <= N - 1)
      F[nodes[l] - 1] += P * w[l] / b->dx; /* line load, eq. (5) */
  int rc = xd_beam_self_weight_line(b, line, err);
  if (rc == XD_OK) rc = xd_beam_stiffness_diagonals(b, d, d + n, d + 2 * n, err);
  /* the start: the bilateral solution, which holds as it is in contact
   * over no gap (B4) */
  if (rc == XD_OK) rc = xd_beam_static(b, n_load, nodes, w, P, z, err);
  if (rc == XD_OK) rc = static_tensionless(b, F, eps, z, line, d, state, bend,
                                            err);
  z[0] = z[N] = 0.0;
  if (rc == XD_OK && ws)
    for (size_t p = 0; p <= N; ++p) ws[p] = line[p];
  free(state);
  free(d);
  return rc;
}

/* L7 (`settlement_in_geometry = rail`): the unloaded beam over a bed whose
 * rest position is s, (K_b + diag k) w = diag(k) s, solved as w = s + d,
 * (K_b + diag k) d = -K_b s with d = 0 at the end nodes, so that the rail
 * follows a settlement that is flat at the ends exactly. K_b s takes the
 * moments M_q = EI_q (s_{q-1} - 2 s_q + s_{q+1}) inside and M_0 = M_N = 0
 * (no ghost nodes: the settlement is not pinned), S1 and eq. (3). For a
 * uniform beam this is the beam-on-elastic-foundation low pass
 * k / (k + EI xi^4) of the continuum, to O(dx^2). */
int xd_beam_rest_line(const xd_beam *b, const double *s, double *w,
                      xd_error *err) {
  const size_t N = b->n_cells, n = N - 1;
  const double r = 1.0 / pow(b->dx, 4);
  double *d = xd_calloc(4 * n + 2, sizeof *d, err);
  if (!d) return XD_ERR_NOMEM;
  double *M = d + 3 * n; /* N + 1 moments over nodes 0..N */
  xd_band *band = NULL;
  int rc = xd_beam_stiffness_diagonals(b, d, d + n, d + 2 * n, err);
  if (rc == XD_OK) rc = xd_band_create(n, d, d + n, d + 2 * n, &band, err);
  if (rc == XD_OK && !b->uniform) { /* M3: the same without ghost nodes */
    for (size_t p = 0; p <= N; ++p) w[p] = 0.0;
    graded_moments(b, 1, N - 1, s, -1.0, w);
  } else if (rc == XD_OK) {
    M[0] = M[N] = 0.0;
    for (size_t q = 1; q < N; ++q)
      M[q] = b->EI[q] * (s[q - 1] - 2.0 * s[q] + s[q + 1]);
    for (size_t p = 1; p < N; ++p)
      w[p] = -r * (M[p - 1] - 2.0 * M[p] + M[p + 1]);
  }
  if (rc == XD_OK) {
    rc = xd_band_solve(band, w + 1, err);
    w[0] = s[0];
    w[N] = s[N];
    for (size_t p = 1; rc == XD_OK && p < N; ++p) w[p] += s[p];
  }
  xd_band_destroy(&band);
  free(d);
  return rc;
}
