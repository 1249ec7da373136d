/* crossdyn measure: a measuring campaign, the trajectories of one crossing
 * at growing tonnage, as settlement growth relative to the first campaign
 * (issue #9, docs/campaign.md), and the same for a simulated lifecycle.
 * The files: src/io/campaign_io.c, src/io/campaign_write.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/campaign.h"
#include "crossdyn/trajectory.h"
#include "measure/campaign_impl.h"

#define MT 1e9 /* kg per Mt */

double xd_campaign_interp_uniform(double xs0, double h, const double *ys,
                                  size_t n, double x) {
  double u = (x - xs0) / h;
  if (!(u > 0.0)) return ys[0];
  if (u >= (double)(n - 1)) return ys[n - 1];
  size_t j = (size_t)u;
  double w = u - (double)j;
  return j + 1 < n ? (1.0 - w) * ys[j] + w * ys[j + 1] : ys[j];
}

/* ---- the analysis of one growth curve ------------------------------------ */

/* Where d crosses thr going from node i outward (step -1 or +1), by linear
 * interpolation; the grid's end when it never falls to thr. */
static double crossing_x(const double *x, const double *d, size_t n, size_t i,
                         int step, double thr) {
  size_t j = i;
  while (d[j] > thr) {
    if ((step < 0 && j == 0) || (step > 0 && j + 1 == n)) return x[j];
    j = step < 0 ? j - 1 : j + 1;
  }
  size_t in = step < 0 ? j + 1 : j - 1; /* the last node above thr */
  double w = (thr - d[j]) / (d[in] - d[j]);
  return x[j] + w * (x[in] - x[j]);
}

void xd_campaign_features(const double *x_rel, const double *d, size_t n,
                          size_t i_nose, const xd_campaign_params *p,
                          double *nose_depth, double *trough,
                          double *trough_depth, double *wave) {
  *nose_depth = d[i_nose];
  *trough = *trough_depth = *wave = XD_CAMPAIGN_NONE;
  size_t best = n;
  for (size_t i = 0; i < n; ++i)
    if (fabs(x_rel[i]) <= p->search_half_width && (best == n || d[i] > d[best]))
      best = i;
  if (best == n || !(d[best] > 0.0)) return;
  double delta = 0.0, peak = d[best];
  if (best > 0 && best + 1 < n) { /* parabola through the three nodes */
    double ym = d[best - 1], y0 = d[best], yp = d[best + 1];
    double den = ym - 2.0 * y0 + yp;
    if (den < 0.0) {
      delta = 0.5 * (ym - yp) / den;
      delta = delta > 0.5 ? 0.5 : (delta < -0.5 ? -0.5 : delta);
      peak = y0 - 0.25 * (ym - yp) * delta;
    }
  }
  double h = n > 1 ? x_rel[1] - x_rel[0] : 0.0;
  *trough = x_rel[best] + delta * h;
  *trough_depth = peak;
  double thr = p->wave_fraction * peak;
  *wave = crossing_x(x_rel, d, n, best, +1, thr) -
          crossing_x(x_rel, d, n, best, -1, thr);
}

/* D at tonnage t, linear in T between the campaigns (t within T[0..n-1]). */
static double at_tonnage(const double *T, const double *D, size_t n, double t) {
  size_t k = 0;
  while (k + 2 < n && T[k + 1] < t) ++k;
  return D[k] + (D[k + 1] - D[k]) * (t - T[k]) / (T[k + 1] - T[k]);
}

void xd_campaign_intensities(const double *T, const double *D, size_t n,
                             xd_campaign_intensity *o) {
  memset(o, 0, sizeof *o);
  o->overall = (D[n - 1] - D[0]) / (T[n - 1] - T[0]);
  o->initial = (D[1] - D[0]) / (T[1] - T[0]);
  o->O_b = o->I_c1 = XD_CAMPAIGN_NONE;
  if (T[0] <= MT && T[n - 1] > MT) {
    o->has_O_b = 1;
    o->O_b = (D[n - 1] - at_tonnage(T, D, n, MT)) / (T[n - 1] - MT);
  }
  if (T[n - 1] >= T[0] + MT) {
    o->has_I_c1 = 1;
    o->I_c1 = at_tonnage(T, D, n, T[0] + MT) - D[0];
  }
}

/* ---- the campaign -------------------------------------------------------- */

static int by_tonnage(const void *a, const void *b) {
  const xd_campaign_input *x = a, *y = b;
  return (x->tonnage > y->tonnage) - (x->tonnage < y->tonnage);
}

static int same(double a, double b) {
  return fabs(a - b) <= 1e-9 * fmax(fabs(a), fabs(b));
}

/* One crossing, one band, distinct tonnages. */
static int check_set(const xd_campaign_input *in, size_t n, xd_error *err) {
  const xd_campaign_input *a = &in[0];
  for (size_t k = 1; k < n; ++k) {
    const xd_campaign_input *b = &in[k];
    const char *bad = NULL;
    if (strcmp(a->crossing, b->crossing) != 0)
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: root attribute crossing = '%s' differs from "
                          "'%s' of %s: a campaign is one crossing",
                          b->path, b->crossing, a->crossing, a->path);
    if (!same(a->band.lambda_min, b->band.lambda_min)) bad = "lambda_min";
    else if (!same(a->band.lambda_max, b->band.lambda_max)) bad = "lambda_max";
    else if (a->band.order != b->band.order) bad = "order";
    else if (!same(a->band.taper, b->band.taper)) bad = "taper";
    else if (!same(a->band.dx, b->band.dx)) bad = "dx";
    if (bad)
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: attribute /trajectory/%s differs from that of "
                          "%s: the trajectories of a campaign must share one "
                          "band",
                          b->path, bad, a->path);
  }
  return XD_OK;
}

/* The campaigns: runs of one tonnage (sorted in) are one campaign. */
static int group_runs(xd_campaign *c, xd_error *err) {
  size_t m = 0;
  for (size_t k = 0; k < c->n_in; ++k)
    if (k == 0 || c->in[k].tonnage != c->in[k - 1].tonnage) ++m;
  c->first = xd_calloc(2 * m, sizeof *c->first, err);
  if (!c->first) return XD_ERR_NOMEM;
  c->runs = c->first + m;
  size_t g = 0;
  for (size_t k = 0; k < c->n_in; ++k) {
    if (k > 0 && c->in[k].tonnage != c->in[k - 1].tonnage) ++g;
    if (c->runs[g]++ == 0) c->first[g] = k;
  }
  c->n_camp = m;
  if (m < 2)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: all %zu trajectories are at tonnage %.6g Mt: a "
                        "campaign needs at least 2 tonnages",
                        c->in[0].path, c->n_in, c->in[0].tonnage / MT);
  return XD_OK;
}

/* The overlap of the valid parts, from the nose: [*lo, *hi]. */
static int overlap(const xd_campaign_input *in, size_t n, double *lo,
                   double *hi, xd_error *err) {
  size_t klo = 0, khi = 0;
  *lo = -INFINITY, *hi = INFINITY;
  for (size_t k = 0; k < n; ++k) {
    const xd_campaign_input *t = &in[k];
    double a = fmax(t->x[0], t->x_first_valid) - t->nose_position;
    double b = fmin(t->x[t->n - 1], t->x_last_valid) - t->nose_position;
    if (a > *lo) *lo = a, klo = k;
    if (b < *hi) *hi = b, khi = k;
  }
  if (*hi - *lo < 2.0 * in[0].band.dx)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: the valid part (attributes /trajectory/"
                        "x_first_valid, x_last_valid) starts %.6g m from the "
                        "nose and %s's ends %.6g m from it: the trajectories "
                        "have no common grid",
                        in[klo].path, *lo, in[khi].path, *hi);
  return XD_OK;
}

static int alloc_arrays(xd_campaign *c, xd_error *err) {
  size_t nc = c->n_camp, nx = c->n_x;
  c->x = xd_calloc(2 * nx + 2 * nc * nx + 7 * nc, sizeof *c->x, err);
  if (!c->x) return XD_ERR_NOMEM;
  c->x_rel = c->x + nx;
  c->z = c->x_rel + nx;
  c->growth = c->z + nc * nx;
  c->tonnage = c->growth + nc * nx;
  c->offset = c->tonnage + nc;
  c->nose_depth = c->offset + nc;
  c->trough_position = c->nose_depth + nc;
  c->trough_depth = c->trough_position + nc;
  c->wave_length = c->trough_depth + nc;
  c->growth_rate = c->wave_length + nc;
  return XD_OK;
}

/* The common grid: the first's nodes within the overlap. */
static int common_grid(xd_campaign *c, xd_error *err) {
  const xd_campaign_input *f = &c->in[0];
  double lo, hi;
  XD_TRY(overlap(c->in, c->n_in, &lo, &hi, err));
  c->dx = f->band.dx;
  c->nose = f->nose_position;
  const double eps = 1e-6 * c->dx;
  size_t j0 = f->n, j1 = 0;
  for (size_t j = 0; j < f->n; ++j) {
    double r = f->x[j] - c->nose;
    if (r >= lo - eps && r <= hi + eps) {
      if (j0 == f->n) j0 = j;
      j1 = j;
    }
  }
  if (j0 == f->n || j1 < j0 + 2)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: fewer than 3 nodes of its grid lie in the "
                        "trajectories' common valid part",
                        f->path);
  c->n_x = j1 - j0 + 1;
  XD_TRY(alloc_arrays(c, err));
  for (size_t j = 0; j < c->n_x; ++j) {
    c->x[j] = f->x[j0 + j];
    c->x_rel[j] = c->x[j] - c->nose;
  }
  return XD_OK;
}

/* Nodes of the nose and of the reference zone. */
static int zones(xd_campaign *c, xd_error *err) {
  const double *r = c->x_rel, eps = 1e-6 * c->dx;
  const size_t n = c->n_x;
  double rs = c->p.reference_start, re = c->p.reference_end;
  const char *file = c->in[0].path;
  c->i_nose = (size_t)fmax(0.0, fmin((double)(n - 1), round(-r[0] / c->dx)));
  if (fabs(r[c->i_nose]) > 0.5 * c->dx + eps)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: the nose (root attribute nose_position = %.6g m) "
                        "is outside the common grid, %.6g..%.6g m from it",
                        file, c->nose, r[0], r[n - 1]);
  const char *key = NULL;
  if (!(rs < re)) key = "reference_start < campaign.reference_end";
  else if (rs < r[0] - eps || rs > r[n - 1] + eps) key = "reference_start";
  else if (re > r[n - 1] + eps || re < r[0] - eps) key = "reference_end";
  c->ref_lo = n, c->ref_hi = 0;
  for (size_t j = 0; !key && j < n; ++j)
    if (r[j] >= rs - eps && r[j] <= re + eps) {
      if (c->ref_lo == n) c->ref_lo = j;
      c->ref_hi = j;
    }
  if (!key && c->ref_lo == n) key = "reference_start";
  if (key)
    return xd_error_set(err, XD_ERR_INPUT,
                        "[campaign] reference zone %.6g..%.6g m from the nose "
                        "(campaign.%s): it must lie inside the trajectories' "
                        "common grid, %.6g..%.6g m from the nose (%s and the "
                        "others), and hold a node",
                        rs, re, key, r[0], r[n - 1], file);
  return XD_OK;
}

/* Level each row of z (n_camp x n_x) on the reference zone, the growth
 * relative to row 0 and the features; for the measured and the simulated. */
static void analyse(const xd_campaign *c, double *z, double *offset,
                    double *growth, double *depth, double *trough,
                    double *trough_depth, double *wave) {
  const size_t nx = c->n_x, m = c->ref_hi - c->ref_lo + 1;
  for (size_t k = 0; k < c->n_camp; ++k) {
    double *zk = z + k * nx, s = 0.0;
    for (size_t j = c->ref_lo; j <= c->ref_hi; ++j) s += zk[j];
    s /= (double)m;
    if (offset) offset[k] = s;
    for (size_t j = 0; j < nx; ++j) zk[j] -= s;
  }
  for (size_t k = 0; k < c->n_camp; ++k) {
    double *dk = growth + k * nx;
    for (size_t j = 0; j < nx; ++j) dk[j] = z[k * nx + j] - z[j];
    xd_campaign_features(c->x_rel, dk, nx, c->i_nose, &c->p, &depth[k],
                         &trough[k], &trough_depth[k], &wave[k]);
  }
}

static int build(xd_campaign *c, xd_error *err) {
  qsort(c->in, c->n_in, sizeof *c->in, by_tonnage);
  XD_TRY(check_set(c->in, c->n_in, err));
  XD_TRY(group_runs(c, err));
  XD_TRY(common_grid(c, err));
  XD_TRY(zones(c, err));
  /* each campaign's z: the mean of its runs on the common grid (the noise
   * of independent runs falls as 1/sqrt(runs)) */
  for (size_t k = 0; k < c->n_camp; ++k) {
    double *zk = c->z + k * c->n_x;
    c->tonnage[k] = c->in[c->first[k]].tonnage;
    for (size_t r = 0; r < c->runs[k]; ++r) {
      const xd_campaign_input *t = &c->in[c->first[k] + r];
      for (size_t j = 0; j < c->n_x; ++j)
        zk[j] += xd_campaign_interp_uniform(t->x[0], t->band.dx, t->z, t->n,
                                            t->nose_position + c->x_rel[j]);
    }
    for (size_t j = 0; j < c->n_x; ++j) zk[j] /= (double)c->runs[k];
  }
  analyse(c, c->z, c->offset, c->growth, c->nose_depth, c->trough_position,
          c->trough_depth, c->wave_length);
  c->growth_rate[0] = XD_CAMPAIGN_NONE;
  for (size_t k = 1; k < c->n_camp; ++k)
    c->growth_rate[k] = (c->nose_depth[k] - c->nose_depth[k - 1]) /
                        (c->tonnage[k] - c->tonnage[k - 1]);
  xd_campaign_intensities(c->tonnage, c->nose_depth, c->n_camp, &c->intensity);
  return XD_OK;
}

int xd_campaign_build(const char *const *paths, size_t n,
                      const xd_campaign_params *p, xd_campaign **out,
                      xd_error *err) {
  *out = NULL;
  if (n < 2)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: a campaign needs at least 2 trajectories of one "
                        "crossing; %zu given",
                        n ? paths[0] : "campaign", n);
  xd_campaign *c = xd_calloc(1, sizeof *c, err);
  if (!c) return XD_ERR_NOMEM;
  c->p = *p;
  c->in = xd_calloc(n, sizeof *c->in, err);
  int rc = c->in ? XD_OK : XD_ERR_NOMEM;
  for (size_t k = 0; rc == XD_OK && k < n; ++k, c->n_in = k)
    rc = xd_campaign_input_read(paths[k], &c->in[k], err);
  if (rc == XD_OK) c->n_in = n, rc = build(c, err);
  if (rc != XD_OK) xd_campaign_destroy(&c);
  *out = c;
  return rc;
}

static void sim_free(xd_campaign_sim **s) {
  if (!*s) return;
  free((*s)->cycle);
  free(*s);
  *s = NULL;
}

void xd_campaign_destroy(xd_campaign **c) {
  if (!c || !*c) return;
  for (size_t k = 0; (*c)->in && k < (*c)->n_in; ++k)
    xd_campaign_input_free(&(*c)->in[k]);
  free((*c)->in);
  free((*c)->first);
  free((*c)->x);
  sim_free(&(*c)->sim);
  free(*c);
  *c = NULL;
}

/* ---- the simulated campaigns (--compare) --------------------------------- */

static int sim_alloc(xd_campaign *c, xd_error *err) {
  const size_t nc = c->n_camp, nx = c->n_x;
  c->sim = xd_calloc(1, sizeof *c->sim, err);
  if (!c->sim) return XD_ERR_NOMEM;
  xd_campaign_sim *s = c->sim;
  s->cycle = xd_calloc(4 * nc * nx + 11 * nc, sizeof *s->cycle, err);
  if (!s->cycle) return XD_ERR_NOMEM;
  s->z = s->cycle + nc;
  s->growth = s->z + nc * nx;
  s->nose_depth = s->growth + nc * nx;
  s->trough_position = s->nose_depth + nc;
  s->wave_length = s->trough_position + nc;
  s->rms = s->wave_length + nc;
  s->nose_depth_diff = s->rms + nc;
  s->trough_diff = s->nose_depth_diff + nc;
  s->trough_depth = s->trough_diff + nc;
  s->wear_z = s->trough_depth + nc;
  s->wear_growth = s->wear_z + nc * nx;
  s->wear_nose_depth = s->wear_growth + nc * nx;
  s->settlement_nose_depth = s->wear_nose_depth + nc;
  s->settlement_nose_depth_sim = s->settlement_nose_depth + nc;
  return XD_OK;
}

/* The wheel trajectory at cycle n into row (linear in log n between the
 * snapshots around it; NAN where either is outside the wheel's run). */
static int row_at(const xd_campaign_life *L, const char *path, double T,
                  double *row, xd_error *err) {
  const double n = T / L->axle_load, *cy = L->cycle;
  const size_t ns = L->n_snap, nn = L->n_nodes;
  const double tol = 1e-9 * cy[ns - 1];
  if (!(n >= cy[0] - tol && n <= cy[ns - 1] + tol))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: a campaign at tonnage %.6g Mt is %.6g load "
                        "cycles at the run's axle load of %.6g kg, outside "
                        "its snapshots (/longterm/cycle %.6g..%.6g)",
                        path, T / MT, n, L->axle_load, cy[0], cy[ns - 1]);
  for (size_t s = 0; s < ns; ++s) /* a snapshot's own row, alone */
    if (fabs(cy[s] - n) <= tol) {
      memcpy(row, L->wheel + s * nn, nn * sizeof *row);
      return XD_OK;
    }
  size_t i = 0;
  while (i + 2 < ns && cy[i + 1] < n) ++i;
  double w = 0.0;
  if (ns > 1) w = log(fmax(n, cy[0]) / cy[i]) / log(cy[i + 1] / cy[i]);
  w = fmin(1.0, fmax(0.0, w));
  const double *a = L->wheel + i * nn, *b = ns > 1 ? a + nn : a;
  for (size_t j = 0; j < nn; ++j) row[j] = (1.0 - w) * a[j] + w * b[j];
  return XD_OK;
}

/* The longest run of finite values of row: [*a, *b]. */
static void finite_run(const double *row, size_t n, size_t *a, size_t *b) {
  size_t best = 0, start = 0;
  *a = *b = 0;
  for (size_t j = 0; j <= n; ++j) {
    if (j < n && isfinite(row[j])) continue;
    if (j > start && j - start > best) best = j - start, *a = start, *b = j - 1;
    start = j + 1;
  }
}

/* The row's finite run [a, b] on a uniform grid: itself where the mesh is
 * uniform; on a graded mesh (model-notes M1) linearly interpolated at the
 * finest spacing, after checking that the coarsest cell of the run resolves
 * the band (lambda_min >= 2.5 h, as the band-pass asks of its samples).
 * *u (malloc'ed, or NULL: use row + a), *n_u, *x0, *h. */
static int uniform_run(const xd_campaign_life *L, const double *row, size_t a,
                       size_t b, const xd_trajectory_params *band,
                       const char *path, double T, double **u, size_t *n_u,
                       double *x0, double *h, xd_error *err) {
  double hmin = INFINITY, hmax = 0.0;
  for (size_t j = a; j < b; ++j) {
    hmin = fmin(hmin, L->x[j + 1] - L->x[j]);
    hmax = fmax(hmax, L->x[j + 1] - L->x[j]);
  }
  *u = NULL, *x0 = L->x[a], *n_u = b - a + 1, *h = L->x[a + 1] - L->x[a];
  if (hmax - hmin <= 1e-9 * hmax) return XD_OK;
  if (band->lambda_min < 2.5 * hmax * (1.0 - 1e-9))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /longterm/wheel_trajectory at %.6g Mt: the "
                        "lifecycle's graded mesh has cells of up to %.6g m "
                        "in the wheel's run, which cannot hold [trajectory] "
                        "lambda_min = %.6g m (it needs cells <= lambda_min / "
                        "2.5); compare in a band of longer waves (a larger "
                        "[trajectory] lambda_min) or run the lifecycle with "
                        "a smaller [track] dx_max",
                        path, T / MT, hmax, band->lambda_min);
  const size_t n = (size_t)floor((L->x[b] - L->x[a]) / hmin + 1e-9) + 1;
  double *v = xd_calloc(n, sizeof *v, err);
  if (!v) return XD_ERR_NOMEM;
  size_t j = a;
  for (size_t i = 0; i < n; ++i) {
    double x = L->x[a] + (double)i * hmin;
    while (j + 1 < b && L->x[j + 1] < x) ++j;
    double w = (x - L->x[j]) / (L->x[j + 1] - L->x[j]);
    w = fmin(1.0, fmax(0.0, w));
    v[i] = (1.0 - w) * row[j] + w * row[j + 1];
  }
  *u = v, *n_u = n, *h = hmin;
  return XD_OK;
}

/* Campaign k's simulated z on the campaign's grid: the row band-passed over
 * the wheel's run, 2 lambda_max dropped at each end, resampled. */
static int sim_row(xd_campaign *c, const xd_campaign_life *L,
                   const char *path, size_t k, double *row, xd_error *err) {
  XD_TRY(row_at(L, path, c->tonnage[k], row, err));
  size_t a, b;
  finite_run(row, L->n_nodes, &a, &b);
  const xd_trajectory_params *band = &c->in[0].band;
  if (b <= a + 2)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /longterm/wheel_trajectory at %.6g Mt: no run of "
                        "the wheel", path, c->tonnage[k] / MT);
  double *u = NULL, x0, h;
  size_t nu;
  XD_TRY(uniform_run(L, row, a, b, band, path, c->tonnage[k], &u, &nu, &x0, &h,
                     err));
  double *y = u ? u : row + a;
  /* the case's wear bump alone at this cycle on the same grid (G2, G3) */
  double *wr = xd_calloc(nu, sizeof *wr, err);
  if (!wr) {
    free(u);
    return XD_ERR_NOMEM;
  }
  const double zhat = L->wear.wear_rate * c->tonnage[k] / L->axle_load;
  for (size_t i = 0; i < nu; ++i)
    wr[i] = xd_geometry_wear(&L->wear, zhat, x0 + (double)i * h);
  xd_error e2;
  xd_error_clear(&e2);
  if (xd_trajectory_bandpass_x(y, nu, h, band, L->speed, y, &e2) != XD_OK ||
      xd_trajectory_bandpass_x(wr, nu, h, band, L->speed, wr, &e2) != XD_OK) {
    free(u);
    free(wr);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /longterm/wheel_trajectory at %.6g Mt: %s", path,
                        c->tonnage[k] / MT, e2.msg);
  }
  const double lo = L->x[a] + 2.0 * band->lambda_max - L->nose_position;
  const double hi = L->x[b] - 2.0 * band->lambda_max - L->nose_position;
  const double eps = 1e-6 * c->dx;
  if (c->x_rel[0] < lo - eps || c->x_rel[c->n_x - 1] > hi + eps) {
    free(u);
    free(wr);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /longterm/wheel_trajectory band-passed is valid "
                        "%.6g..%.6g m from the nose (the wheel's run less 2 "
                        "lambda_max = %.6g m at each end); the campaign's grid "
                        "spans %.6g..%.6g m",
                        path, lo, hi, 2.0 * band->lambda_max, c->x_rel[0],
                        c->x_rel[c->n_x - 1]);
  }
  double *zk = c->sim->z + k * c->n_x, *wk = c->sim->wear_z + k * c->n_x;
  for (size_t j = 0; j < c->n_x; ++j) {
    zk[j] = xd_campaign_interp_uniform(x0, h, y, nu,
                                       L->nose_position + c->x_rel[j]);
    wk[j] = xd_campaign_interp_uniform(x0, h, wr, nu,
                                       L->nose_position + c->x_rel[j]);
  }
  c->sim->cycle[k] = c->tonnage[k] / L->axle_load;
  free(u);
  free(wr);
  return XD_OK;
}

/* Measured minus simulated, per campaign. */
static void differences(xd_campaign *c) {
  xd_campaign_sim *s = c->sim;
  for (size_t k = 0; k < c->n_camp; ++k) {
    double q = 0.0;
    for (size_t j = 0; j < c->n_x; ++j) {
      double e = c->growth[k * c->n_x + j] - s->growth[k * c->n_x + j];
      q += e * e;
    }
    s->rms[k] = sqrt(q / (double)c->n_x);
    s->nose_depth_diff[k] = c->nose_depth[k] - s->nose_depth[k];
    int none = c->trough_position[k] == XD_CAMPAIGN_NONE ||
               s->trough_position[k] == XD_CAMPAIGN_NONE;
    s->trough_diff[k] = none ? XD_CAMPAIGN_NONE
                             : c->trough_position[k] - s->trough_position[k];
  }
}

static int compare(xd_campaign *c, const xd_campaign_life *L,
                   const char *path, xd_error *err) {
  if (L->n_nodes < 3 || !(L->x[1] > L->x[0]))
    return xd_error_set(err, XD_ERR_INPUT, "%s: /mesh/x is not a grid", path);
  XD_TRY(sim_alloc(c, err));
  xd_campaign_sim *s = c->sim;
  snprintf(s->path, sizeof s->path, "%s", path);
  snprintf(s->case_name, sizeof s->case_name, "%s", L->case_name);
  s->axle_load = L->axle_load, s->speed = L->speed;
  s->nose_position = L->nose_position;
  double *row = xd_calloc(L->n_nodes, sizeof *row, err);
  if (!row) return XD_ERR_NOMEM;
  int rc = XD_OK;
  for (size_t k = 0; rc == XD_OK && k < c->n_camp; ++k)
    rc = sim_row(c, L, path, k, row, err);
  free(row);
  XD_TRY(rc);
  analyse(c, s->z, NULL, s->growth, s->nose_depth, s->trough_position,
          s->trough_depth, s->wave_length);
  differences(c);
  xd_campaign_intensities(c->tonnage, s->nose_depth, c->n_camp, &s->intensity);
  /* the wear apart: its band-passed growth at the nose, and the settlement's
   * part of the measured and the simulated growth (docs/campaign.md) */
  const size_t nc = c->n_camp;
  double *wd = xd_calloc(3 * nc, sizeof *wd, err);
  if (!wd) return XD_ERR_NOMEM;
  analyse(c, s->wear_z, NULL, s->wear_growth, s->wear_nose_depth, wd, wd + nc,
          wd + 2 * nc);
  free(wd);
  for (size_t k = 0; k < nc; ++k) {
    s->settlement_nose_depth[k] = c->nose_depth[k] - s->wear_nose_depth[k];
    s->settlement_nose_depth_sim[k] = s->nose_depth[k] - s->wear_nose_depth[k];
  }
  xd_campaign_intensities(c->tonnage, s->settlement_nose_depth, nc,
                          &s->settlement_intensity);
  xd_campaign_intensities(c->tonnage, s->settlement_nose_depth_sim, nc,
                          &s->settlement_intensity_sim);
  return XD_OK;
}

int xd_campaign_compare(xd_campaign *c, const char *life_path,
                        xd_error *err) {
  sim_free(&c->sim);
  xd_campaign_life L;
  XD_TRY(xd_campaign_life_read(life_path, &L, err));
  int rc = compare(c, &L, life_path, err);
  xd_campaign_life_free(&L);
  if (rc != XD_OK) sim_free(&c->sim);
  return rc;
}
