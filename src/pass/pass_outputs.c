/* crossdyn: what a pass records besides its series: the envelopes over
 * whole integrator steps (exact between samples), probes at fixed x and
 * snapshots of the rail (docs/output.md, "Envelopes", "Probes and
 * fields"). */
#include <math.h>
#include <stdlib.h>

#include "crossdyn/pass.h"

/* fold_ends vectorised: -O2's cost model ("very cheap") refuses a loop
 * whose count needs a scalar epilogue; the same operations per element,
 * so the same results (bsys_nvec.c). */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("tree-vectorize")
#endif
#include "core/simd_impl.h"
#include "pass/pass_bed_impl.h"

/* p(s) = q0 + s (c1 + s (c2 + s c3)), the cubic Hermite form. */
static double cubic(double q0, double c1, double c2, double c3, double s) {
  return q0 + s * (c1 + s * (c2 + s * c3));
}

void xd_hermite_extrema(double q0, double d0, double q1, double d1, double h,
                        double *max, double *min) {
  const double D = q1 - q0, c1 = h * d0, e1 = h * d1;
  const double c2 = 3.0 * D - 2.0 * c1 - e1, c3 = c1 + e1 - 2.0 * D;
  double hi = fmax(q0, q1), lo = fmin(q0, q1);
  /* zeros of p'(s) = c1 + 2 c2 s + 3 c3 s^2 in (0, 1) */
  double s[2];
  int n = 0;
  const double scale = fabs(c1) + fabs(c2) + fabs(c3);
  if (fabs(c3) <= 1e-14 * scale) {
    if (c2 != 0.0) s[n++] = -c1 / (2.0 * c2);
  } else {
    double disc = c2 * c2 - 3.0 * c3 * c1;
    if (disc >= 0.0) {
      double r = -(c2 + copysign(sqrt(disc), c2));
      s[n++] = r / (3.0 * c3);
      if (r != 0.0) s[n++] = c1 / r;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!(s[i] > 0.0 && s[i] < 1.0)) continue;
    double v = cubic(q0, c1, c2, c3, s[i]);
    hi = fmax(hi, v);
    lo = fmin(lo, v);
  }
  *max = hi;
  *min = lo;
}

/* Whether p'(s) = c1 + 2 c2 s + 3 c3 s^2 can change sign inside (0, 1):
 * surely when p'(0) = c1 and p'(1) = e1 differ in sign; when they share
 * one, only if the vertex of p', s_v = -c2 / (3 c3), lies inside and
 * p'(s_v) = c1 - c2^2 / (3 c3) has the other sign (c2^2 > 3 c3 c1 with c3
 * of c1's sign). Written without branches: most spans are monotone. */
static inline __attribute__((always_inline)) double may_turn(double c1,
                                                            double e1,
                                                            double D,
                                                            int matters) {
  const double c2 = 3.0 * D - 2.0 * c1 - e1, c3 = c1 + e1 - 2.0 * D;
  const int opposite = !(c1 * e1 > 0.0);
  const int vertex_in = (c1 * c3 > 0.0) & (c1 * c2 < 0.0) &
                        (fabs(c2) < 3.0 * fabs(c3));
  /* 1.0 or 0.0: a mask of the doubles' own width (SSE2 has no select of
   * 64-bit integers by a comparison of doubles) */
  return (opposite | (vertex_in & (c2 * c2 > 3.0 * c3 * c1))) & matters ? 1.0
                                                                         : 0.0;
}

/* How far the cubic can leave its ends: p(s) = q0 H00 + q1 H01 + c1 H10 +
 * e1 H11 with H00 + H01 = 1, both in [0, 1], and |H10|, |H11| <= 4/27, so
 * that p(s) lies within max(q0, q1) + 4/27 (|c1| + |e1|) and
 * min(q0, q1) - 4/27 (|c1| + |e1|). The margin returned, 0.15 (|c1| +
 * |e1|) + 1e-12 (|q0| + |q1| + |c1| + |e1|), also covers the rounding of
 * xd_hermite_extrema's evaluation (a few ulps of that sum): a span whose
 * ends widened by it stay inside the envelope cannot move it, and its
 * closed form is skipped, with the same envelope, bit for bit (a NaN
 * fails every comparison: its span is refined as before). */
static inline __attribute__((always_inline)) double reach(double q0, double q1,
                                                         double c1,
                                                         double e1) {
  const double t = fabs(c1) + fabs(e1);
  return 0.15 * t + 1e-12 * (fabs(q0) + fabs(q1) + t);
}

/* The closed form for a span that may turn inside. */
static void refine(double *env_max, double *env_min, double q0, double d0,
                   double q1, double d1, double h) {
  double hi, lo;
  xd_hermite_extrema(q0, d0, q1, d1, h, &hi, &lo);
  if (hi > *env_max) *env_max = hi;
  if (env_min && lo < *env_min) *env_min = lo;
}

/* The span in blocks: first, for every node, the ends into the envelopes
 * and whether either quantity may turn inside (no branches: the loop
 * vectorises), then the closed form for the few nodes that may. */
enum { XD_FOLD_BLOCK = 256 };

/* The ends of m nodes into the envelopes, and turn[i] (0; 1: the support
 * load may turn inside and reach past its envelope, 2: the deflection,
 * 3: both); whether any turn[i] is not 0. Every array a parameter of
 * its own, restrict: the vectoriser then needs no run-time alias check
 * (which -O2's cost model refuses). */
XD_VECTOR_CLONES
static long fold_ends(size_t m, double h, const double *restrict kk,
                      const double *restrict ee, const double *restrict z0,
                      const double *restrict z1, const double *restrict zt0,
                      const double *restrict zt1, const double *restrict u0,
                      const double *restrict u1, const double *restrict ut0,
                      const double *restrict ut1, double *restrict qmax,
                      double *restrict zmax, double *restrict zmin,
                      double *restrict turn) {
  long any = 0;
  for (size_t i = 0; i < m; ++i) {
    const double q0 = kk[i] * z0[i] + ee[i] * u0[i];
    const double q1 = kk[i] * z1[i] + ee[i] * u1[i];
    const double qt0 = kk[i] * zt0[i] + ee[i] * ut0[i];
    const double qt1 = kk[i] * zt1[i] + ee[i] * ut1[i];
    const double qhi = q0 > q1 ? q0 : q1;
    const double zhi = z0[i] > z1[i] ? z0[i] : z1[i];
    const double zlo = z0[i] > z1[i] ? z1[i] : z0[i];
    qmax[i] = qmax[i] > qhi ? qmax[i] : qhi;
    zmax[i] = zmax[i] > zhi ? zmax[i] : zhi;
    zmin[i] = zmin[i] < zlo ? zmin[i] : zlo;
    /* a turn matters only if it may reach past the envelope */
    const double rq = reach(q0, q1, h * qt0, h * qt1);
    const double rz = reach(z0[i], z1[i], h * zt0[i], h * zt1[i]);
    const int mq = !(qhi + rq <= qmax[i]);
    const int mz = !(zhi + rz <= zmax[i]) | !(zlo - rz >= zmin[i]);
    turn[i] = may_turn(h * qt0, h * qt1, q1 - q0, mq) +
              2.0 * may_turn(h * zt0[i], h * zt1[i], z1[i] - z0[i], mz);
    any |= turn[i] != 0.0;
  }
  return any;
}

static void fold_block(xd_pass *p, const double *k, const double *eta,
                       const xd_pass_span *sp, size_t i0, size_t m) {
  const double h = sp->h;
  const size_t f = sp->first + i0;
  const double *z0 = sp->z[0] + i0, *z1 = sp->z[1] + i0;
  const double *zt0 = sp->z_t[0] + i0, *zt1 = sp->z_t[1] + i0;
  const double *u0 = sp->u[0] + i0, *u1 = sp->u[1] + i0;
  const double *ut0 = sp->u_t[0] + i0, *ut1 = sp->u_t[1] + i0;
  double *qmax = p->support_load_max + f;
  double *zmax = p->deflection_max + f, *zmin = p->deflection_min + f;
  const double *kk = k + f, *ee = eta + f;
  double turn[XD_FOLD_BLOCK];
  if (!fold_ends(m, h, kk, ee, z0, z1, zt0, zt1, u0, u1, ut0, ut1, qmax,
                 zmax, zmin, turn))
    return; /* no span of the block turns past its envelope */
  for (size_t i = 0; i < m; ++i) {
    if (turn[i] == 0.0) continue;
    if (turn[i] != 2.0) /* 1 or 3 */
      refine(&qmax[i], NULL, kk[i] * z0[i] + ee[i] * u0[i],
             kk[i] * zt0[i] + ee[i] * ut0[i], kk[i] * z1[i] + ee[i] * u1[i],
             kk[i] * zt1[i] + ee[i] * ut1[i], h);
    if (turn[i] >= 2.0)
      refine(&zmax[i], &zmin[i], z0[i], zt0[i], z1[i], zt1[i], h);
  }
}

/* The span on a tensionless bed (B1-B4), node by node: the support load
 * k z + eta u + c(z, u) and its slope k z_t + eta u_t + c_z z_t + c_u u_t
 * at the ends, and the same cubic in t between them (exact where the law
 * is linear over the span; a cubic through the ends' values and slopes
 * where the contact opens or closes inside it). */
static void fold_span_bed(xd_pass *p, const double *k, const double *eta,
                          const xd_pass_span *sp, size_t i0, size_t m) {
  const double h = sp->h, e = p->bed_eps;
  for (size_t i = i0; i < i0 + m; ++i) {
    const size_t f = sp->first + i;
    double q[2], qt[2];
    for (int j = 0; j < 2; ++j) {
      const double z = sp->z[j][i], zt = sp->z_t[j][i], u = sp->u[j][i],
                   ut = sp->u_t[j][i];
      double cz = 0.0, cu = 0.0, c = 0.0;
      if (f > 0 && f + 1 < p->n_nodes) /* the ends are held */
        c = xd_bed_correction(k[f], eta[f], p->bed_ws[f], p->bed_gap[f], e,
                              z, u, &cz, &cu);
      q[j] = k[f] * z + eta[f] * u + c;
      qt[j] = k[f] * zt + eta[f] * ut + cz * zt + cu * ut;
    }
    double *qmax = &p->support_load_max[f];
    const double qhi = q[0] > q[1] ? q[0] : q[1];
    if (qhi > *qmax) *qmax = qhi;
    if (!(qhi + reach(q[0], q[1], h * qt[0], h * qt[1]) <= *qmax))
      refine(qmax, NULL, q[0], qt[0], q[1], qt[1], h);
    const double z0 = sp->z[0][i], z1 = sp->z[1][i];
    double *zmax = &p->deflection_max[f], *zmin = &p->deflection_min[f];
    if (z0 > *zmax) *zmax = z0;
    if (z1 > *zmax) *zmax = z1;
    if (z0 < *zmin) *zmin = z0;
    if (z1 < *zmin) *zmin = z1;
    const double rz = reach(z0, z1, h * sp->z_t[0][i], h * sp->z_t[1][i]);
    if (!((z0 > z1 ? z0 : z1) + rz <= *zmax) ||
        !((z0 > z1 ? z1 : z0) - rz >= *zmin))
      refine(zmax, zmin, z0, sp->z_t[0][i], z1, sp->z_t[1][i], h);
  }
}

/* Whether the law is linear over the span at nodes i0 .. i0 + m - 1 of
 * the span: in contact over no gap at both ends (B4), so that the
 * bilateral fold is exact there (the ends are held: no bed acts). */
static int span_linear(const xd_pass *p, const xd_pass_span *sp, size_t i0,
                       size_t m) {
  for (size_t i = i0; i < i0 + m; ++i) {
    const size_t f = sp->first + i;
    if (f == 0 || f + 1 >= p->n_nodes) continue;
    const double ws = p->bed_ws[f];
    if (p->bed_gap[f] != 0.0 || !(sp->z[0][i] + ws >= p->bed_eps) ||
        !(sp->z[1][i] + ws >= p->bed_eps))
      return 0;
  }
  return 1;
}

void xd_pass_fold_span(xd_pass *p, const double *k, const double *eta,
                       const xd_pass_span *sp) {
  if (p->bed_ws) { /* block by block: the bilateral fold where linear */
    for (size_t i0 = 0; i0 < sp->count; i0 += XD_FOLD_BLOCK) {
      size_t m = sp->count - i0;
      if (m > XD_FOLD_BLOCK) m = XD_FOLD_BLOCK;
      if (span_linear(p, sp, i0, m)) fold_block(p, k, eta, sp, i0, m);
      else fold_span_bed(p, k, eta, sp, i0, m);
    }
    return;
  }
  for (size_t i0 = 0; i0 < sp->count; i0 += XD_FOLD_BLOCK) {
    size_t m = sp->count - i0;
    fold_block(p, k, eta, sp, i0, m < XD_FOLD_BLOCK ? m : XD_FOLD_BLOCK);
  }
}

/* Cubic Lagrange weights through nodes j0 .. j0 + 3 at xi = x / dx - j0. */
static void lagrange4(double xi, double w[4]) {
  for (int k = 0; k < 4; ++k) {
    double l = 1.0;
    for (int m = 0; m < 4; ++m)
      if (m != k) l *= (xi - m) / (double)(k - m);
    w[k] = l;
  }
}

/* The same through the nodes xs[0..3] of a graded mesh at x. */
static void lagrange4_at(const double *xs, double x, double w[4]) {
  for (int k = 0; k < 4; ++k) {
    double l = 1.0;
    for (int m = 0; m < 4; ++m)
      if (m != k) l *= (x - xs[m]) / (xs[k] - xs[m]);
    w[k] = l;
  }
}

/* Probe j's four nodes from j0 and its weights: a node's own value on it,
 * else cubic Lagrange (on the graded mesh's own nodes, M1). */
static long probe_weights(const xd_beam *beam, double x, double w[4]) {
  const size_t N = xd_beam_num_nodes(beam) - 1;
  const double *xs = xd_beam_nodes(beam);
  size_t i = xd_beam_cell(beam, x);
  long j0 = (long)i - 1;
  if (j0 < 0) j0 = 0;
  if (j0 > (long)N - 3) j0 = (long)N - 3;
  size_t on = x - xs[i] <= xs[i + 1] - x ? i : i + 1;
  w[0] = w[1] = w[2] = w[3] = 0.0;
  if (fabs(x - xs[on]) <= 1e-9 * fmax(1.0, fabs(x)) && (long)on >= j0 &&
      (long)on <= j0 + 3)
    w[(long)on - j0] = 1.0;
  else
    lagrange4_at(xs + j0, x, w);
  return j0;
}

int xd_pass_set_probes(xd_pass *p, const xd_beam *beam, const double *x,
                       size_t n, xd_error *err) {
  if (p->n_t)
    return xd_error_set(err, XD_ERR_INPUT,
                        "xd_pass_set_probes: the pass already has samples");
  free(p->probe_x);
  p->probe_x = NULL;
  p->n_probes = 0;
  if (n == 0) return XD_OK;
  const size_t N = xd_beam_num_nodes(beam) - 1;
  const double dx = xd_beam_dx(beam), L = xd_beam_x(beam, N);
  if (N < 3)
    return xd_error_set(err, XD_ERR_INPUT, "probes need at least 3 cells");
  double *buf = xd_calloc(6 * n, sizeof *buf, err);
  if (!buf) return XD_ERR_NOMEM;
  long *node = (long *)xd_calloc(n, sizeof *node, err);
  if (!node) {
    free(buf);
    return XD_ERR_NOMEM;
  }
  for (size_t j = 0; j < n; ++j) {
    if (!(x[j] >= 0.0 && x[j] <= L)) {
      free(buf);
      free(node);
      return xd_error_set(err, XD_ERR_INPUT,
                          "probe at x = %.6g m: outside the beam [0, %.6g] m",
                          x[j], L);
    }
    buf[j] = x[j];
    double *w = buf + n + 4 * j;
    if (!xd_beam_is_uniform(beam)) {
      node[j] = probe_weights(beam, x[j], w);
      continue;
    }
    double r = x[j] / dx, nr = round(r);
    long j0 = (long)floor(r) - 1;
    if (j0 < 0) j0 = 0;
    if (j0 > (long)N - 3) j0 = (long)N - 3;
    if (fabs(r - nr) <= 1e-9 * fmax(1.0, r)) { /* on a node: its value */
      w[0] = w[1] = w[2] = w[3] = 0.0;
      w[(long)nr - j0] = 1.0;
    } else {
      lagrange4(r - (double)j0, w);
    }
    node[j] = j0;
  }
  p->probe_x = buf;
  p->probe_w = buf + n;
  p->probe_node = node;
  p->n_probes = n;
  /* the sample buffers grow with the series: start them afresh */
  free(p->t);
  p->t = NULL;
  p->cap_t = 0;
  free(p->probe_z);
  p->probe_z = NULL;
  return XD_OK;
}

int xd_pass_set_field_interval(xd_pass *p, double dt, xd_error *err) {
  if (!(dt >= 0.0) || !isfinite(dt))
    return xd_error_set(err, XD_ERR_INPUT,
                        "field interval %g s: expected >= 0", dt);
  p->field_interval = dt;
  return XD_OK;
}

void xd_pass_sample_probes(xd_pass *p, const double *k, const double *eta,
                           const double *z, const double *zd) {
  if (!p->n_probes || !p->n_t) return;
  const size_t row = (p->n_t - 1) * p->n_probes;
  for (size_t j = 0; j < p->n_probes; ++j) {
    const double *w = p->probe_w + 4 * j;
    const long j0 = p->probe_node[j];
    double a = 0.0, b = 0.0, q = 0.0;
    for (int m = 0; m < 4; ++m) {
      size_t i = (size_t)(j0 + m);
      a += w[m] * z[i];
      b += w[m] * zd[i];
      q += w[m] * (k[i] * z[i] + eta[i] * zd[i] +
                   xd_pass_bed(p, k, eta, i, z, zd));
    }
    p->probe_z[row + j] = a;
    p->probe_zt[row + j] = b;
    p->probe_q[row + j] = q;
  }
}

static int grow_fields(xd_pass *p, xd_error *err) {
  size_t cap = p->cap_fields ? 2 * p->cap_fields : 64;
  const size_t n = p->n_nodes;
  double *buf = realloc(p->field_t, cap * (1 + 2 * n) * sizeof *buf);
  if (!buf)
    return xd_error_set(err, XD_ERR_NOMEM,
                        "out of memory for %zu field snapshots of %zu nodes",
                        cap, n);
  const size_t old = p->cap_fields;
  /* layout [t: cap][z: cap n][q: cap n]; move q, then z, last first */
  for (size_t i = p->n_fields * n; i-- > 0;)
    buf[cap + cap * n + i] = buf[old + old * n + i];
  for (size_t i = p->n_fields * n; i-- > 0;) buf[cap + i] = buf[old + i];
  p->field_t = buf;
  p->field_z = buf + cap;
  p->field_q = buf + cap + cap * n;
  p->cap_fields = cap;
  return XD_OK;
}

int xd_pass_add_field(xd_pass *p, double t, const double *k,
                      const double *eta, const double *z, const double *zd,
                      xd_error *err) {
  if (p->n_fields == p->cap_fields) XD_TRY(grow_fields(p, err));
  const size_t n = p->n_nodes, row = p->n_fields * n;
  p->field_t[p->n_fields] = t;
  for (size_t i = 0; i < n; ++i) {
    p->field_z[row + i] = z[i];
    p->field_q[row + i] =
        k[i] * z[i] + eta[i] * zd[i] + xd_pass_bed(p, k, eta, i, z, zd);
  }
  p->n_fields++;
  return XD_OK;
}
