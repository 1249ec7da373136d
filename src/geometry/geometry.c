/* crossdyn: the track geometry error along the crossing, eq. (30)-(33),
 * model-notes G1-G4. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/math_impl.h"
#include "crossdyn/geometry.h"
#include "geometry/table_impl.h"

struct xd_geometry {
  xd_geometry_params p;
  double n;          /* load cycles, G3 */
  xd_table *table;   /* measured part, G4, or NULL */
  char *table_text;  /* the table's bytes as read (embedded in outputs) */
  size_t table_len;
  xd_table *settle;  /* settlement line in the path, L7, or NULL */
};

int xd_geometry_create_text(const xd_geometry_params *g, const char *case_file,
                            const char *table_text, size_t table_len,
                            xd_geometry **out, xd_error *err) {
  *out = NULL;
  xd_geometry *geo = xd_calloc(1, sizeof *geo, err);
  if (!geo) return XD_ERR_NOMEM;
  geo->p = *g;
  geo->n = g->wear_cycles;
  int rc = XD_OK;
  if (table_text || g->table[0] != '\0')
    rc = xd_table_load_kind(&XD_TABLE_GEOMETRY, g->table, case_file,
                            table_text, table_len, &geo->table,
                            &geo->table_text, &geo->table_len, err);
  if (rc != XD_OK) {
    xd_geometry_destroy(&geo);
    return rc;
  }
  *out = geo;
  return XD_OK;
}

int xd_geometry_create(const xd_geometry_params *g, const char *case_file,
                       xd_geometry **out, xd_error *err) {
  return xd_geometry_create_text(g, case_file, NULL, 0, out, err);
}

const char *xd_geometry_table_text(const xd_geometry *g, size_t *len) {
  if (len) *len = g && g->table_text ? g->table_len : 0;
  return g ? g->table_text : NULL;
}

void xd_geometry_destroy(xd_geometry **g) {
  if (!g || !*g) return;
  xd_table_destroy(&(*g)->table);
  xd_table_destroy(&(*g)->settle);
  free((*g)->table_text);
  free(*g);
  *g = NULL;
}

void xd_geometry_set_cycles(xd_geometry *g, double n) { g->n = n; }

int xd_geometry_set_settlement(xd_geometry *g, size_t n, const double *x,
                               const double *s, xd_error *err) {
  xd_table_destroy(&g->settle);
  if (n == 0) return XD_OK;
  return xd_table_create(n, x, s, &g->settle, err);
}
double xd_geometry_cycles(const xd_geometry *g) { return g->n; }

/* eq. (31), G1: parabolic design dip of depth zhat_ED and length lambda_ED
 * with its kink (slope jump 8 zhat/lambda) at the nose x_ED. */
double xd_geometry_design_dip(const xd_geometry_params *g, double x) {
  double h = 0.5 * g->dip_length, d = fabs(x - g->nose_position);
  if (!(g->dip_length > 0.0) || d > h) return 0.0;
  return 4.0 * g->dip_depth / xd_sq(g->dip_length) * xd_sq(h - d);
}

/* eq. (32) corrected, G2: raised-cosine wear bump of height zhat_EW and width
 * lambda_EW centred at x_EW = x_ED + dx_EW. */
double xd_geometry_wear(const xd_geometry_params *g, double zhat_EW,
                        double x) {
  double u = x - (g->nose_position + g->wear_offset);
  if (!(g->wear_length > 0.0) || fabs(u) > 0.5 * g->wear_length) return 0.0;
  return 0.5 * zhat_EW * (1.0 + cos(2.0 * XD_PI * u / g->wear_length));
}

/* |u| rounded over |u| < a: the even quartic 3a/8 + 3u^2/(4a) - u^4/(8a^3)
 * meets |u| at u = +-a with equal value, slope and curvature (C2). */
static void rounded_abs(double u, double a, int side, double *s, double *ds,
                        double *d2s) {
  if (a > 0.0 && fabs(u) < a) {
    *s = 3.0 * a / 8.0 + 3.0 * u * u / (4.0 * a) - pow(u, 4) / (8.0 * a * a * a);
    *ds = 3.0 * u / (2.0 * a) - u * u * u / (2.0 * a * a * a);
    *d2s = 3.0 / (2.0 * a) - 3.0 * u * u / (2.0 * a * a * a);
    return;
  }
  *s = fabs(u);
  *ds = u > 0.0 ? 1.0 : (u < 0.0 ? -1.0 : (side < 0 ? -1.0 : 1.0));
  *d2s = 0.0;
}

void xd_geometry_eval_side(const xd_geometry *g, double x, int side,
                           double *z, double *dz, double *d2z) {
  const xd_geometry_params *p = &g->p;
  double zz = 0.0, d1 = 0.0, d2 = 0.0;
  /* G1, with |x - x_ED| rounded over nose_smoothing_length when asked */
  double h = 0.5 * p->dip_length, u = x - p->nose_position;
  if (p->dip_length > 0.0 && fabs(u) <= h) {
    double c = 4.0 * p->dip_depth / xd_sq(p->dip_length), s, ds, d2s;
    rounded_abs(u, 0.5 * p->nose_smoothing_length, side, &s, &ds, &d2s);
    zz += c * xd_sq(h - s);
    d1 += -2.0 * c * (h - s) * ds;
    d2 += 2.0 * c * (ds * ds - (h - s) * d2s);
  }
  /* G2 with G3: zhat_EW = f_EW n, eq. (33) */
  double zhat = p->wear_rate * g->n, w = p->wear_length;
  double uw = x - (p->nose_position + p->wear_offset);
  if (w > 0.0 && fabs(uw) <= 0.5 * w) {
    double a = 2.0 * XD_PI / w;
    zz += 0.5 * zhat * (1.0 + cos(a * uw));
    d1 += -0.5 * zhat * a * sin(a * uw);
    d2 += -0.5 * zhat * a * a * cos(a * uw);
  }
  /* G4 */
  if (g->table) {
    double tz, t1, t2;
    xd_table_eval(g->table, x, &tz, &t1, &t2);
    zz += tz, d1 += t1, d2 += t2;
  }
  if (g->settle) { /* L7 */
    double tz, t1, t2;
    xd_table_eval(g->settle, x, &tz, &t1, &t2);
    zz += tz, d1 += t1, d2 += t2;
  }
  if (z) *z = zz;
  if (dz) *dz = d1;
  if (d2z) *d2z = d2;
}

void xd_geometry_eval_d(const xd_geometry *g, double x, double *z, double *dz,
                        double *d2z) {
  xd_geometry_eval_side(g, x, +1, z, dz, d2z);
}

int xd_geometry_kink(const xd_geometry *g, double *x_kink,
                     double *slope_jump) {
  const xd_geometry_params *p = &g->p;
  if (!(p->dip_depth != 0.0 && p->dip_length > 0.0 &&
        p->nose_smoothing_length <= 0.0))
    return 0;
  *x_kink = p->nose_position;
  *slope_jump = -8.0 * p->dip_depth / p->dip_length;
  return 1;
}

double xd_geometry_eval(const xd_geometry *g, double x) {
  double z;
  xd_geometry_eval_d(g, x, &z, NULL, NULL);
  return z;
}
