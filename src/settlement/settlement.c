/* crossdyn settlement: the load history, the settlement and the underlay
 * stiffness of the long-term model, eq. (40)-(50), model-notes K1-K8 and
 * L1-L7. The equations as implemented: docs/settlement.md. */
#include "crossdyn/settlement.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "settlement/law_impl.h"

_Static_assert(sizeof(xd_settlement_geometry) == sizeof(int),
               "enums are stored as int by the case reader");
_Static_assert(sizeof(xd_cycle_jump) == sizeof(int),
               "enums are stored as int by the case reader");

enum { XD_SETTLEMENT_FIELDS = 7 };

struct xd_settlement {
  xd_settlement_params sp;
  const xd_settlement_law *law; /* the row of sp.law */
  size_t n;        /* nodes */
  double dx;       /* m: the finest spacing */
  double *x, *r;   /* graded mesh (M6): nodes and weights; NULL: x = p dx */
  size_t i_a, i_b; /* evaluated window, K8 */
  double c;        /* load cycles of the last update */
  double *buf;     /* (XD_SETTLEMENT_FIELDS + law->n_fields) * n */
  double *H, *s_T1, *s_T2, *s, *line, *kappa, *k_T;
  double *lf[XD_LAW_FIELDS_MAX]; /* the law's own fields */
};

/* Point the field arrays into buf. */
static void point(xd_settlement *st) {
  double *f = st->buf;
  size_t n = st->n;
  st->H = f;
  st->s_T1 = f + n;
  st->s_T2 = f + 2 * n;
  st->s = f + 3 * n;
  st->line = f + 4 * n;
  st->kappa = f + 5 * n;
  st->k_T = f + 6 * n;
  for (size_t k = 0; k < XD_LAW_FIELDS_MAX; ++k)
    st->lf[k] = k < st->law->n_fields
                    ? f + (XD_SETTLEMENT_FIELDS + k) * n
                    : NULL;
}

static size_t buf_len(const xd_settlement *st) {
  return (XD_SETTLEMENT_FIELDS + st->law->n_fields) * st->n;
}

/* ---- pure functions --------------------------------------------------- */

/* the law's closed form; the paper's is eq. (43) */
double xd_settlement_closed_form(const xd_settlement_params *sp, double q,
                                 double c) {
  return xd_settlement_law_of(sp)->closed_form(sp, q, c);
}

/* eq. (49) with K4 (k_S = k_P = k_B0, limit kappa_0) and the clamps of K5:
 * 1 - s/s_T0 in [0, 1], 1 - kappa/kappa_0 >= 0, k_T <= k_B0/2 by (35). */
double xd_settlement_stiffness_of(const xd_settlement_params *sp, double s,
                                  double kappa) {
  double k_B0 = sp->ballast_stiffness;
  double a = 1.0 - s / sp->settlement_limit;
  double b = 1.0 - kappa / sp->curvature_limit;
  if (a < 0.0) a = 0.0;
  if (a > 1.0) a = 1.0;
  if (b < 0.0) b = 0.0; /* a void: support lost */
  double k_T = b * k_B0 / (2.0 + a);
  return k_T < 0.5 * k_B0 ? k_T : 0.5 * k_B0;
}

/* L6: one load cycle is one axle passage; Mt = cycles * axle mass / 1e9 kg */
double xd_settlement_tonnage(const xd_settlement_params *sp, double cycles) {
  return cycles * sp->axle_load / 1e9;
}

double xd_settlement_influence_length(const xd_settlement_params *sp,
                                      double EI) {
  double k = sp->ballast_stiffness / 3.0; /* the new track, eq. (50) */
  return pow(4.0 * EI / k, 0.25);
}

/* ---- checks ----------------------------------------------------------- */

static int check_positive(double v, const char *key, const char *unit,
                          xd_error *err) {
  if (isfinite(v) && v > 0.0) return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT,
                      "settlement: [settlement] %s = %.6g%s%s; expected a "
                      "finite value > 0",
                      key, v, unit[0] ? " " : "", unit);
}

static int check_params(const xd_settlement_params *sp, xd_error *err) {
  if (!sp) return xd_error_set(err, XD_ERR_INPUT, "settlement: no parameters");
  XD_TRY(
      check_positive(sp->ballast_stiffness, "ballast_stiffness", "N/m^2", err));
  XD_TRY(check_positive(sp->settlement_limit, "settlement_limit", "m", err));
  XD_TRY(check_positive(sp->curvature_limit, "curvature_limit", "1/m", err));
  XD_TRY(
      check_positive(sp->plastic_constant, "plastic_constant", "m^2/N", err));
  XD_TRY(check_positive(sp->curvature_length, "curvature_length", "m", err));
  XD_TRY(check_positive(sp->axle_load, "axle_load", "kg", err));
  size_t n_laws = xd_settlement_num_laws;
  if (sp->law < 0 || (size_t)sp->law >= n_laws)
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement: [settlement] law = %d; expected one of "
                        "the %zu laws of xd_settlement_laws",
                        sp->law, n_laws);
  XD_TRY(xd_settlement_law_of(sp)->check(sp, err));
  if (!(isfinite(sp->viscoplastic_constant) &&
        sp->viscoplastic_constant <= 0.0))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement: [settlement] viscoplastic_constant = "
                        "%.6g; expected a finite value <= 0 (the "
                        "viscoplastic settlement saturates, eq. (42))",
                        sp->viscoplastic_constant);
  return XD_OK;
}

/* ---- the window (K8) -------------------------------------------------- */

int xd_settlement_window(const xd_params *p, double *x_a, double *x_b,
                         xd_error *err) {
  if (!p || !x_a || !x_b)
    return xd_error_set(err, XD_ERR_INPUT, "settlement window: no case");
  const xd_settlement_params *sp = &p->settlement;
  XD_TRY(check_params(sp, err));
  double L_i = xd_settlement_influence_length(sp, p->track.bending_stiffness);
  double margin = sp->window_margin * L_i;
  double a = p->vehicle.x_start + margin, b = p->vehicle.x_end - margin;
  if (!(b - a >= 2.0 * sp->curvature_length))
    return xd_error_set(
        err, XD_ERR_INPUT,
        "%s: the evaluated settlement window [x_start + m/beta, x_end - "
        "m/beta] = [%.6g m, %.6g m] ([vehicle] x_start = %.6g m, x_end = "
        "%.6g m, [settlement] window_margin m = %.6g, 1/beta = %.6g m) is "
        "shorter than 2 curvature_length = %.6g m; expected a longer wheel "
        "run or a smaller window_margin",
        p->name, a, b, p->vehicle.x_start, p->vehicle.x_end, sp->window_margin,
        L_i, 2.0 * sp->curvature_length);
  *x_a = a;
  *x_b = b;
  return XD_OK;
}

/* ---- the state -------------------------------------------------------- */

static double node_x(const xd_settlement *st, size_t p) {
  return st->x ? st->x[p] : (double)p * st->dx;
}

/* The window [x_a, x_b] snapped inward to nodes: *fa, *fb (node indices as
 * doubles). */
static void snap_window(const double *x, size_t n, double dx, double x_a,
                        double x_b, double *fa, double *fb) {
  if (!x) {
    *fa = ceil(x_a / dx - 1e-9), *fb = floor(x_b / dx + 1e-9);
    return;
  }
  size_t a = 0, b = n - 1;
  while (a < n - 1 && x[a] < x_a - 1e-9 * dx) ++a;
  while (b > 0 && x[b] > x_b + 1e-9 * dx) --b;
  *fa = (double)a, *fb = (double)b;
}

static int create_on(const xd_settlement_params *sp, size_t n_nodes,
                     double dx, const double *xs, const double *rs,
                     double x_a, double x_b, xd_settlement **out,
                     xd_error *err) {
  if (!out) return xd_error_set(err, XD_ERR_INPUT, "settlement: no output");
  *out = NULL;
  XD_TRY(check_params(sp, err));
  if (n_nodes < 3 || !(dx > 0.0) || !isfinite(dx))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement: grid of %zu nodes, dx = %.6g m; expected "
                        "at least 3 nodes and dx > 0",
                        n_nodes, dx);
  double last = (double)(n_nodes - 1), fa, fb;
  snap_window(xs, n_nodes, dx, x_a, x_b, &fa, &fb);
  if (!(fa >= 0.0)) fa = 0.0; /* also NaN */
  if (!(fb <= last)) fb = last;
  double ell = sp->curvature_length;
  const double len = xs ? (fb > fa ? xs[(size_t)fb] - xs[(size_t)fa] : 0.0)
                       : (fb - fa) * dx;
  const double end = xs ? xs[n_nodes - 1] : last * dx;
  double dx_max = dx;
  for (size_t p = 0; xs && p + 1 < n_nodes; ++p)
    dx_max = fmax(dx_max, xs[p + 1] - xs[p]);
  if (!(fb > fa) || len < 2.0 * ell * (1.0 - 1e-12))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement: the evaluated window [%.6g m, %.6g m] "
                        "on the beam [0, %.6g m] is shorter than 2 "
                        "curvature_length = %.6g m",
                        x_a, x_b, end, 2.0 * ell);
  if (ell < 2.0 * dx_max * (1.0 - 1e-12))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement: [settlement] curvature_length = %.6g m "
                        "is shorter than 2 dx = %.6g m; expected a fit over "
                        "at least 4 cells",
                        ell, 2.0 * dx_max);
  xd_settlement *st = xd_calloc(1, sizeof *st, err);
  if (!st) return XD_ERR_NOMEM;
  st->sp = *sp;
  st->law = xd_settlement_law_of(sp);
  st->n = n_nodes;
  st->buf = xd_calloc(buf_len(st), sizeof(double), err);
  if (!st->buf) {
    free(st);
    return XD_ERR_NOMEM;
  }
  st->dx = dx;
  if (xs) {
    st->x = xd_calloc(2 * n_nodes, sizeof(double), err);
    if (!st->x) {
      xd_settlement_destroy(&st);
      return XD_ERR_NOMEM;
    }
    st->r = st->x + n_nodes;
    memcpy(st->x, xs, n_nodes * sizeof(double));
    memcpy(st->r, rs, n_nodes * sizeof(double));
  }
  st->i_a = (size_t)fa;
  st->i_b = (size_t)fb;
  point(st);
  /* (48): s = s'' = 0; (50): k_T = k_B0/3 */
  for (size_t p = 0; p < n_nodes; ++p)
    st->k_T[p] = xd_settlement_stiffness_of(sp, 0.0, 0.0);
  *out = st;
  return XD_OK;
}

int xd_settlement_create(const xd_settlement_params *sp, size_t n_nodes,
                         double dx, double x_a, double x_b, xd_settlement **out,
                         xd_error *err) {
  return create_on(sp, n_nodes, dx, NULL, NULL, x_a, x_b, out, err);
}

int xd_settlement_create_on(const xd_settlement_params *sp, const xd_beam *beam,
                            double x_a, double x_b, xd_settlement **out,
                            xd_error *err) {
  const size_t n = xd_beam_num_nodes(beam);
  if (xd_beam_is_uniform(beam))
    return create_on(sp, n, xd_beam_dx(beam), NULL, NULL, x_a, x_b, out, err);
  return create_on(sp, n, xd_beam_dx(beam), xd_beam_nodes(beam),
                   xd_beam_row_weights(beam), x_a, x_b, out, err);
}

int xd_settlement_create_from_params(const xd_params *p, xd_settlement **out,
                                     xd_error *err) {
  if (!p) return xd_error_set(err, XD_ERR_INPUT, "settlement: no case");
  double x_a, x_b, dx = p->track.dx;
  XD_TRY(xd_settlement_window(p, &x_a, &x_b, err));
  if (!xd_track_mesh_is_uniform(&p->track)) {
    xd_beam *b = NULL;
    XD_TRY(xd_beam_create_from_params(&p->track, &b, err));
    int rc = xd_settlement_create_on(&p->settlement, b, x_a, x_b, out, err);
    xd_beam_destroy(&b);
    return rc;
  }
  double cells = round(p->track.length / dx);
  if (!(cells >= 2.0))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement: [track] length = %.6g m, dx = %.6g m "
                        "give no grid",
                        p->track.length, dx);
  return xd_settlement_create(&p->settlement, (size_t)cells + 1, dx, x_a, x_b,
                              out, err);
}

void xd_settlement_destroy(xd_settlement **st) {
  if (!st || !*st) return;
  free((*st)->buf);
  free((*st)->x);
  free(*st);
  *st = NULL;
}

int xd_settlement_copy(xd_settlement *dst, const xd_settlement *src,
                       xd_error *err) {
  if (!dst || !src || dst->n != src->n || dst->law != src->law)
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement copy: states of different sizes or laws");
  double *buf = dst->buf, *x = dst->x, *r = dst->r;
  memcpy(buf, src->buf, buf_len(src) * sizeof(double));
  *dst = *src;
  dst->buf = buf;
  dst->x = x, dst->r = r; /* the same mesh (n and law checked above) */
  point(dst);
  return XD_OK;
}

/* The per-node arrays the law works on. */
static xd_settlement_nodes nodes_of(const xd_settlement *st) {
  xd_settlement_nodes nd = {st->n, st->H, st->s_T1, st->s_T2, st->s, {NULL}};
  for (size_t k = 0; k < XD_LAW_FIELDS_MAX; ++k) nd.field[k] = st->lf[k];
  return nd;
}

/* The settlement after c cycles from the load history: the law's
 * settlement of the cycles since the last update (the paper's: eq. (45)
 * ratchet, (41) plastic, (46) viscoplastic, (47) total). */
static void settle(xd_settlement *st, const double *q_0, double c) {
  xd_settlement_nodes nd = nodes_of(st);
  double c_prev = st->c < c ? st->c : c;
  st->law->settle(&st->sp, &nd, q_0, c_prev, c);
}

/* K8: s held at its window-edge values outside [i_a, i_b]. */
static void hold(size_t n, size_t i_a, size_t i_b, const double *s,
                 double *line) {
  for (size_t p = 0; p < n; ++p)
    line[p] = s[p < i_a ? i_a : (p > i_b ? i_b : p)];
}

/* K8: the line the model uses, held at the window edges outside; K7: the
 * smoothed curvature from the window; (49): k_T for the next pass. */
static int finish(xd_settlement *st, xd_error *err) {
  size_t n = st->n;
  hold(n, st->i_a, st->i_b, st->s, st->line);
  if (st->x)
    XD_TRY(xd_settlement_curvature_on(n, st->x, st->r, st->s, st->i_a, st->i_b,
                                      st->sp.curvature_length, st->kappa,
                                      err));
  else XD_TRY(xd_settlement_curvature_of(n, st->dx, st->s, st->i_a, st->i_b,
                                    st->sp.curvature_length, st->kappa, err));
  for (size_t p = 0; p < n; ++p)
    st->k_T[p] = xd_settlement_stiffness_of(&st->sp, st->line[p], st->kappa[p]);
  return XD_OK;
}

int xd_settlement_update(xd_settlement *st, const double *q_0, size_t n,
                         double c, xd_error *err) {
  if (!st || !q_0)
    return xd_error_set(err, XD_ERR_INPUT, "settlement update: no state");
  if (n != st->n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement update: %zu support loads for %zu nodes", n,
                        st->n);
  if (!(isfinite(c) && c >= 0.0))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement update: cycle count %.6g; expected a "
                        "finite value >= 0",
                        c);
  for (size_t p = 0; p < n; ++p)
    if (!isfinite(q_0[p]))
      return xd_error_set(err, XD_ERR_INPUT,
                          "settlement update: support load q_0 at node %zu "
                          "(x = %.6g m) is %g; expected a finite value",
                          p, node_x(st, p), q_0[p]);
  settle(st, q_0, c);
  st->c = c;
  return finish(st, err);
}

int xd_settlement_restore(xd_settlement *st, const double *H, const double *s,
                          size_t n, double c, xd_error *err) {
  if (!st || !H || n != st->n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement restore: no state, or %zu values for %zu "
                        "nodes",
                        n, st ? st->n : 0);
  if (st->law->history_state) return xd_settlement_update(st, H, n, c, err);
  if (!s)
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement restore: law %s needs the settlement of "
                        "the snapshot",
                        st->law->name);
  if (!(isfinite(c) && c >= 0.0))
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement restore: cycle count %.6g", c);
  for (size_t p = 0; p < n; ++p) {
    if (!isfinite(H[p]) || !isfinite(s[p]) || s[p] < 0.0)
      return xd_error_set(err, XD_ERR_INPUT,
                          "settlement restore: load history %g or settlement "
                          "%g at node %zu; expected finite values, s >= 0",
                          H[p], s[p], p);
    st->H[p] = H[p];
    st->s[p] = st->s_T1[p] = s[p];
    st->s_T2[p] = 0.0;
  }
  st->c = c;
  return finish(st, err);
}

double xd_settlement_jump_miss(const xd_settlement *st, size_t i, double dN,
                               double q_pred, double q_act) {
  xd_settlement_nodes nd = nodes_of(st);
  return st->law->miss(&st->sp, &nd, i, dN, q_pred, q_act);
}

const xd_settlement_law *xd_settlement_law_of_state(const xd_settlement *st) {
  return st->law;
}

const double *xd_settlement_law_field(const xd_settlement *st, size_t k) {
  return k < st->law->n_fields ? st->lf[k] : NULL;
}

int xd_settlement_apply(const xd_settlement *st, xd_beam *beam, xd_error *err) {
  if (!st || !beam)
    return xd_error_set(err, XD_ERR_INPUT, "settlement apply: no state/beam");
  size_t n = xd_beam_num_nodes(beam);
  double dx = xd_beam_dx(beam);
  if (n != st->n || fabs(dx - st->dx) > 1e-12 * st->dx)
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement apply: the beam has %zu nodes of %.6g m, "
                        "the settlement state %zu of %.6g m",
                        n, dx, st->n, st->dx);
  memcpy(xd_beam_stiffness(beam), st->k_T, n * sizeof(double));
  return XD_OK;
}

/* B5 (`gap`): the straight line through the settlement at the window's
 * edge nodes, held outside: the part of the settlement the whole track
 * follows (the rail's rest moves with it), the rest opening the gap. */
static void gap_baseline(const xd_beam *beam, size_t i_a, size_t i_b,
                         const double *s, double *base) {
  const size_t n = xd_beam_num_nodes(beam);
  const double xa = xd_beam_x(beam, i_a), xb = xd_beam_x(beam, i_b);
  for (size_t p = 0; p < n; ++p) {
    const double x = xd_beam_x(beam, p);
    if (p <= i_a || !(xb > xa)) base[p] = s[i_a];
    else if (p >= i_b) base[p] = s[i_b];
    else base[p] = s[i_a] + (s[i_b] - s[i_a]) * (x - xa) / (xb - xa);
  }
}

int xd_settlement_gap(const xd_settlement_params *sp,
                      const xd_track_params *t, xd_beam *beam, size_t i_a,
                      size_t i_b, const double *s, xd_error *err) {
  const size_t n = xd_beam_num_nodes(beam);
  if (i_a > i_b || i_b >= n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement gap: window nodes %zu..%zu outside the "
                        "beam's %zu nodes",
                        i_a, i_b, n);
  double *g = xd_beam_gap(beam);
  xd_beam_void_gap(beam, t, g);
  if (sp->settlement_in_geometry != XD_SETTLEMENT_GEOMETRY_GAP) return XD_OK;
  double *base = xd_calloc(n, sizeof *base, err);
  if (!base) return XD_ERR_NOMEM;
  gap_baseline(beam, i_a, i_b, s, base);
  for (size_t p = 0; p < n; ++p)
    g[p] += s[p < i_a ? i_a : (p > i_b ? i_b : p)] - base[p];
  free(base);
  return XD_OK;
}

/* L7: the wheel's path from a settlement: s held at the window's edge
 * values outside [i_a, i_b] (the line of K8), then that line (`on`) or the
 * rail's unloaded line over the bed settled by it (`rail`,
 * xd_beam_rest_line with the beam's current k_T). */
int xd_settlement_path(const xd_settlement_params *sp, const xd_beam *beam,
                       size_t i_a, size_t i_b, const double *s, double *path,
                       xd_error *err) {
  const size_t n = xd_beam_num_nodes(beam);
  if (i_a > i_b || i_b >= n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "settlement path: window nodes %zu..%zu outside the "
                        "beam's %zu nodes",
                        i_a, i_b, n);
  if (sp->settlement_in_geometry == XD_SETTLEMENT_GEOMETRY_OFF) {
    memset(path, 0, n * sizeof *path);
    return XD_OK;
  }
  if (sp->settlement_in_geometry == XD_SETTLEMENT_GEOMETRY_ON) {
    hold(n, i_a, i_b, s, path);
    return XD_OK;
  }
  if (sp->settlement_in_geometry == XD_SETTLEMENT_GEOMETRY_GAP) {
    gap_baseline(beam, i_a, i_b, s, path);
    return XD_OK;
  }
  double *line = xd_calloc(n, sizeof *line, err);
  if (!line) return XD_ERR_NOMEM;
  hold(n, i_a, i_b, s, line);
  int rc = xd_beam_rest_line(beam, line, path, err);
  free(line);
  return rc;
}

/* ---- accessors -------------------------------------------------------- */

size_t xd_settlement_num_nodes(const xd_settlement *st) { return st->n; }
double xd_settlement_dx(const xd_settlement *st) { return st->dx; }
double xd_settlement_cycles(const xd_settlement *st) { return st->c; }
void xd_settlement_window_nodes(const xd_settlement *st, size_t *i_a,
                                size_t *i_b) {
  if (i_a) *i_a = st->i_a;
  if (i_b) *i_b = st->i_b;
}
const double *xd_settlement_history(const xd_settlement *st) { return st->H; }
const double *xd_settlement_plastic(const xd_settlement *st) {
  return st->s_T1;
}
const double *xd_settlement_viscoplastic(const xd_settlement *st) {
  return st->s_T2;
}
const double *xd_settlement_total(const xd_settlement *st) { return st->s; }
const double *xd_settlement_line(const xd_settlement *st) { return st->line; }
const double *xd_settlement_curvature(const xd_settlement *st) {
  return st->kappa;
}
const double *xd_settlement_stiffness(const xd_settlement *st) {
  return st->k_T;
}
