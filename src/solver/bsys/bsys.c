/* crossdyn: the residual system of the reference solver (issue #3).
 *
 * Rail, eq. (1) with (3):   z' = u,   m u' + eta u + K z = (B/dx) F_C,
 * the contact force spread over the four B-spline nodes around x_c(t).
 * Rigid contact (S4, convective terms kept): z_U = w(x_c, t) + z_E(x_c),
 *   F_C = F_susp - m_U d2z_U/dt2,
 *   d2z_U/dt2 = sum_k (B_k u'_k + 2 v B'_k u_k + v^2 B''_k z_k) + v^2 z_E'',
 * substituted into the rail rows, so that the system is an implicit ODE
 * (mass matrix M + m_U B B^T / dx) with no algebraic unknown.
 * Hertz contact: the wheel is free, m_U u_U' = F_susp - F_C, with
 *   F_C = C_H max(delta, 0)^(3/2), delta = z_U - w(x_c, t) - z_E(x_c).
 * Sprung mass (S3): m_S u_S' + k_S (z_S - z_U) + c_S (u_S - z_U') = 0 and
 *   F_susp = F_0 + k_S (z_S - z_U) + c_S (u_S - z_U'). */
#include <math.h>
#include <stdlib.h>

#include "beam/bed_impl.h"
#include "core/simd_impl.h"
#include "solver/bsys/bsys_impl.h"

/* the rail rows vectorised (rail_rows_inner; bsys_nvec.c) */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("tree-vectorize")
#endif

int xd_bsys_init(xd_bsys *s, const xd_params *par, const xd_beam *beam,
                 const xd_geometry *geom, xd_error *err) {
  s->N = xd_beam_num_nodes(beam) - 1;
  s->n = s->N - 1;
  s->nv = (sunindextype)(2 * s->n + 4);
  s->dx = xd_beam_dx(beam);
  s->v = par->vehicle.speed;
  s->x0 = par->vehicle.x_start;
  s->beam = beam;
  s->k = xd_beam_stiffness_c(beam);
  /* M3: the rows of node p carry r_p (1 on a uniform grid: m, eta as
   * they are) */
  const size_t np = s->N + 1;
  const double *m = xd_beam_mass_c(beam), *eta = xd_beam_viscosity_c(beam),
               *r = xd_beam_row_weights(beam);
  s->rows = xd_calloc(4 * np, sizeof(double), err);
  if (!s->rows) return XD_ERR_NOMEM;
  for (size_t p = 0; p < np; ++p) {
    s->rows[p] = r[p] * m[p];
    s->rows[np + p] = r[p] * eta[p];
    s->rows[2 * np + p] = r[p] * s->k[p];
  }
  s->m = s->rows;
  s->eta = s->rows + np;
  s->rk = s->rows + 2 * np;
  s->ws = s->rows + 3 * np;
  s->tensionless = xd_beam_is_tensionless(beam);
  s->gap = xd_beam_gap_c(beam);
  s->eps = xd_beam_bed_smoothing(beam);
  if (s->tensionless) XD_TRY(xd_beam_self_weight_line(beam, s->ws, err));
  s->geom = geom;
  s->hertz = par->solver.contact == XD_CONTACT_HERTZ;
  s->C_H = xd_vehicle_hertz_constant(&par->vehicle);
  s->side = -1;
  XD_TRY(xd_vehicle_init(&par->vehicle, &s->veh, err));
  s->K0 = xd_calloc(3 * s->n, sizeof(double), err);
  if (!s->K0) return XD_ERR_NOMEM;
  s->K1 = s->K0 + s->n;
  s->K2 = s->K1 + s->n;
  return xd_beam_stiffness_diagonals(beam, s->K0, s->K1, s->K2, err);
}

void xd_bsys_free(xd_bsys *s) {
  free(s->K0);
  s->K0 = NULL;
  free(s->rows);
  s->rows = NULL;
}

void xd_bsys_contact(const xd_bsys *s, double t, const double *y,
                     xd_contact_state *c) {
  const double *z = y, *u = y + s->n;
  xd_contact_weights cw;
  c->x_c = s->x0 + s->v * t;
  xd_contact_weights_on(s->beam, c->x_c, &cw);
  c->w = c->wd = 0.0;
  for (int k = 0; k < 4; ++k) {
    long p = cw.i0 + k; /* node; unknown index p - 1 */
    int active = p >= 1 && p <= (long)s->N - 1;
    c->idx[k] = active ? p - 1 : -1;
    c->B[k] = active ? cw.B[k] : 0.0;
    c->dB[k] = active ? cw.dB[k] : 0.0;
    c->d2B[k] = active ? cw.d2B[k] : 0.0;
    if (!active) continue;
    c->w += c->B[k] * z[p - 1];
    c->wd += c->B[k] * u[p - 1] + s->v * c->dB[k] * z[p - 1];
  }
  double dz, d2z;
  xd_geometry_eval_side(s->geom, c->x_c, s->side, &c->zE, &dz, &d2z);
  c->zEd = s->v * dz;
  c->zEdd = s->v * s->v * d2z;
}

/* d2 w / dt2 along the path, from y and y'. */
static double rail_accel(const xd_bsys *s, const xd_contact_state *c,
                         const double *y, const double *yp) {
  const double *z = y, *u = y + s->n, *up = yp + s->n;
  double a = 0.0;
  for (int k = 0; k < 4; ++k) {
    long i = c->idx[k];
    if (i < 0) continue;
    a += c->B[k] * up[i] + 2.0 * s->v * c->dB[k] * u[i] +
         s->v * s->v * c->d2B[k] * z[i];
  }
  return a;
}

static double hertz_force(const xd_bsys *s, double delta, double *dF) {
  if (delta <= 0.0) {
    if (dF) *dF = 0.0;
    return 0.0;
  }
  double r = sqrt(delta);
  if (dF) *dF = 1.5 * s->C_H * r;
  return s->C_H * delta * r;
}

/* Wheel kinematics: displacement and velocity. */
static void wheel(const xd_bsys *s, const xd_contact_state *c, const double *y,
                  double *z_U, double *zd_U) {
  if (s->hertz) {
    *z_U = y[XD_IZU(s)];
    *zd_U = y[XD_IUU(s)];
  } else {
    *z_U = c->w + c->zE;
    *zd_U = c->wd + c->zEd;
  }
}

/* Rail row i without the contact: eta u + K z (line load, N/m). */
static double rail_load(const xd_bsys *s, const double *y, size_t i) {
  const size_t n = s->n;
  const double *z = y, *u = y + n;
  double Kz = s->K0[i] * z[i];
  if (i >= 1) Kz += s->K1[i - 1] * z[i - 1];
  if (i >= 2) Kz += s->K2[i - 2] * z[i - 2];
  if (i + 1 < n) Kz += s->K1[i] * z[i + 1];
  if (i + 2 < n) Kz += s->K2[i] * z[i + 2];
  double c = 0.0;
  if (s->tensionless) {
    const size_t p = i + 1;
    c = xd_bed_correction(s->rk[p], s->eta[p], s->ws[p], s->gap[p], s->eps,
                          z[i], u[i], NULL, NULL);
  }
  return s->eta[i + 1] * u[i] + Kz + c;
}

/* The rigid wheel's equation from the state alone: the rail rows give
 * u'_i = (B_i F_C / dx - eta u - K z)_i / m_i at the four contact nodes, so
 * the wheel's acceleration along the path is a_U = a0 + z_E'' + flex F_C
 * (a0: the rail's acceleration at the contact without the contact force,
 * with the convective terms; flex = sum B_i^2 / (dx m_i)). */
static void rigid_terms(const xd_bsys *s, const xd_contact_state *c,
                        const double *y, double *a0, double *flex) {
  const double *z = y, *u = y + s->n, v = s->v;
  *a0 = *flex = 0.0;
  for (int k = 0; k < 4; ++k) {
    long i = c->idx[k];
    if (i < 0) continue;
    double m = s->m[i + 1];
    *flex += c->B[k] * c->B[k] / (s->dx * m);
    *a0 += -c->B[k] * rail_load(s, y, (size_t)i) / m +
           2.0 * v * c->dB[k] * u[i] + v * v * c->d2B[k] * z[i];
  }
}

/* The wheel acceleration of that equation for a given F_C. */
static double rigid_accel(const xd_bsys *s, const xd_contact_state *c,
                          const double *y, double F_C) {
  double a0, flex;
  rigid_terms(s, c, y, &a0, &flex);
  return a0 + c->zEdd + flex * F_C;
}

/* The rigid contact force from the state alone: F_C = F_susp - m_U a_U, a
 * scalar equation in F_C (the Sherman-Morrison form of M + m_U B B^T / dx).
 * This avoids the interpolated y' of the integrator, which is one order
 * less accurate than y. */
static double rigid_force(const xd_bsys *s, const xd_contact_state *c,
                          const double *y, double Fs) {
  double a0, flex;
  rigid_terms(s, c, y, &a0, &flex);
  const double mU = s->veh.m_U;
  return (Fs - mU * (a0 + c->zEdd)) / (1.0 + mU * flex);
}

double xd_bsys_contact_force(const xd_bsys *s, double t, const double *y,
                             const double *yp, double *z_U) {
  (void)yp;
  xd_contact_state c;
  xd_bsys_contact(s, t, y, &c);
  double zU, zdU;
  wheel(s, &c, y, &zU, &zdU);
  if (z_U) *z_U = zU;
  if (s->hertz) return hertz_force(s, xd_bsys_penetration(s, &c, y), NULL);
  double Fs = xd_vehicle_suspension_force(&s->veh, y[XD_IZS(s)],
                                          y[XD_IUS(s)], zU, zdU);
  return rigid_force(s, &c, y, Fs);
}

/* The rail rows i of [i0, i1), 2 <= i0, i1 <= n - 2, where the stencil
 * has all five entries: no branch, so that the loop vectorises (the sums
 * in the order of rail_row). */
XD_VECTOR_CLONES
static void rail_rows_inner(size_t i0, size_t i1, const double *restrict K0,
                            const double *restrict K1,
                            const double *restrict K2,
                            const double *restrict m,
                            const double *restrict eta,
                            const double *restrict z, const double *restrict u,
                            const double *restrict zp,
                            const double *restrict up, double *restrict rz,
                            double *restrict ru) {
  for (size_t i = i0; i < i1; ++i) {
    double Kz = K0[i] * z[i];
    Kz += K1[i - 1] * z[i - 1];
    Kz += K2[i - 2] * z[i - 2];
    Kz += K1[i] * z[i + 1];
    Kz += K2[i] * z[i + 2];
    rz[i] = zp[i] - u[i];
    ru[i] = m[i + 1] * up[i] + eta[i + 1] * u[i] + Kz;
  }
}

/* B4: the tensionless bed's correction of the rail rows (0.0 where the
 * rail is in contact over no gap). */
void xd_bsys_bed_rows(const xd_bsys *s, const double *z, const double *u,
                      double *ru) {
  for (size_t i = 0; i < s->n; ++i) {
    const size_t p = i + 1;
    const double g = s->gap[p];
    if (g == 0.0 && z[i] + s->ws[p] >= s->eps) continue;
    ru[i] += xd_bed_correction(s->rk[p], s->eta[p], s->ws[p], g, s->eps, z[i],
                               u[i], NULL, NULL);
  }
}

/* Rail row i anywhere (the stencil cut at the ends). */
static void rail_row(const xd_bsys *s, size_t i, const double *z,
                     const double *u, const double *zp, const double *up,
                     double *rz, double *ru) {
  const size_t n = s->n, p = i + 1;
  double Kz = s->K0[i] * z[i];
  if (i >= 1) Kz += s->K1[i - 1] * z[i - 1];
  if (i >= 2) Kz += s->K2[i - 2] * z[i - 2];
  if (i + 1 < n) Kz += s->K1[i] * z[i + 1];
  if (i + 2 < n) Kz += s->K2[i] * z[i + 2];
  rz[i] = zp[i] - u[i];
  ru[i] = s->m[p] * up[i] + s->eta[p] * u[i] + Kz;
}

void xd_bsys_residual(const xd_bsys *s, double t, const double *y,
                      const double *yp, double *r) {
  const size_t n = s->n;
  const double *z = y, *u = y + n, *zp = yp, *up = yp + n;
  double *rz = r, *ru = r + n;
  const size_t i0 = n < 2 ? n : 2, i1 = n < 4 ? i0 : n - 2;
  for (size_t i = 0; i < i0; ++i) rail_row(s, i, z, u, zp, up, rz, ru);
  rail_rows_inner(i0, i1, s->K0, s->K1, s->K2, s->m, s->eta, z, u, zp, up,
                  rz, ru);
  for (size_t i = i1; i < n; ++i) rail_row(s, i, z, u, zp, up, rz, ru);
  if (s->tensionless) xd_bsys_bed_rows(s, z, u, ru);
  xd_contact_state c;
  xd_bsys_contact(s, t, y, &c);
  double zU, zdU, F_C;
  wheel(s, &c, y, &zU, &zdU);
  const xd_vehicle *veh = &s->veh;
  double zS = y[XD_IZS(s)], uS = y[XD_IUS(s)];
  double Fs = xd_vehicle_suspension_force(veh, zS, uS, zU, zdU);
  if (s->hertz) {
    F_C = hertz_force(s, xd_bsys_penetration(s, &c, y), NULL);
    r[XD_IZU(s)] = yp[XD_IZU(s)] - y[XD_IUU(s)];
    r[XD_IUU(s)] = veh->m_U * yp[XD_IUU(s)] - Fs + F_C;
  } else {
    F_C = Fs - veh->m_U * (rail_accel(s, &c, y, yp) + c.zEdd);
    r[XD_IZU(s)] = yp[XD_IZU(s)];
    r[XD_IUU(s)] = yp[XD_IUU(s)];
  }
  for (int k = 0; k < 4; ++k)
    if (c.idx[k] >= 0) ru[c.idx[k]] -= c.B[k] / s->dx * F_C;
  r[XD_IZS(s)] = yp[XD_IZS(s)] - uS;
  r[XD_IUS(s)] = veh->sprung ? veh->m_S * yp[XD_IUS(s)] + (Fs - veh->F_0)
                             : yp[XD_IUS(s)];
}

int xd_bsys_initial_state(const xd_bsys *s, const xd_params *par,
                          const xd_beam *beam, double *y, double *zbuf,
                          xd_error *err) {
  for (sunindextype i = 0; i < s->nv; ++i) y[i] = 0.0;
  xd_contact_state c;
  if (par->solver.initial_state == XD_INIT_STATIC) {
    size_t nodes[4];
    double w[4];
    size_t nl = xd_contact_load_nodes(beam, s->x0, nodes, w);
    XD_TRY(xd_beam_static_bed(beam, nl, nodes, w, s->veh.F_0, s->eps, zbuf,
                              NULL, err));
    for (size_t i = 0; i < s->n; ++i) y[i] = zbuf[i + 1];
    xd_bsys_contact(s, 0.0, y, &c);
    double zU = c.w + c.zE;
    if (s->hertz) zU += pow(s->veh.F_0 / s->C_H, 2.0 / 3.0);
    y[XD_IZU(s)] = s->hertz ? zU : 0.0;
    y[XD_IZS(s)] = s->veh.sprung ? zU : 0.0;
  } else if (s->hertz) { /* rest: the wheel just touches the rail */
    xd_contact_state c0;
    xd_bsys_contact(s, 0.0, y, &c0);
    y[XD_IZU(s)] = c0.zE;
    y[XD_IZS(s)] = s->veh.sprung ? c0.zE : 0.0;
  }
  return XD_OK;
}

double xd_bsys_kink_impulse(const xd_bsys *s, double t, double jump,
                            double *y) {
  if (s->hertz || !(s->veh.m_U > 0.0)) return 0.0;
  xd_contact_state c;
  xd_bsys_contact(s, t, y, &c);
  double flex = 1.0 / s->veh.m_U;
  for (int k = 0; k < 4; ++k)
    if (c.idx[k] >= 0) flex += c.B[k] * c.B[k] / (s->dx * s->m[c.idx[k] + 1]);
  double J = -s->v * jump / flex;
  for (int k = 0; k < 4; ++k)
    if (c.idx[k] >= 0)
      y[s->n + (size_t)c.idx[k]] += J * c.B[k] / (s->dx * s->m[c.idx[k] + 1]);
  return J;
}

/* The wheel's acceleration from the state (Newton for the wheel, m_U a_U =
 * F_susp - F_C, S4), not from the integrator's interpolated y': the same
 * order as the state. A massless Hertz wheel has no such equation: y'. */
double xd_bsys_wheel_accel(const xd_bsys *s, double t, const double *y,
                           const double *yp) {
  xd_contact_state c;
  xd_bsys_contact(s, t, y, &c);
  double zU, zdU;
  wheel(s, &c, y, &zU, &zdU);
  double Fs = xd_vehicle_suspension_force(&s->veh, y[XD_IZS(s)],
                                          y[XD_IUS(s)], zU, zdU);
  if (!s->hertz) return rigid_accel(s, &c, y, rigid_force(s, &c, y, Fs));
  double F_C = hertz_force(s, xd_bsys_penetration(s, &c, y), NULL);
  if (s->veh.m_U > 0.0) return (Fs - F_C) / s->veh.m_U;
  return yp ? yp[XD_IUU(s)] : 0.0;
}

int xd_bsys_fail(const xd_bsys *s, const char *what, double t,
                 char *flag_name, const char *msg, xd_error *err) {
  int rc = xd_error_set(err, XD_ERR_SOLVER,
                        "%s: %s failed at t = %.9g s, contact at x = %.6g m "
                        "(%s)%s%s",
                        s->name ? s->name : "solver", what, t, s->x0 + s->v * t,
                        flag_name ? flag_name : "?", msg && msg[0] ? ": " : "",
                        msg ? msg : "");
  free(flag_name);
  return rc;
}

double xd_bsys_mass(const xd_bsys *s, sunindextype i) {
  const sunindextype n = (sunindextype)s->n;
  if (i >= n && i < 2 * n) return s->m[(size_t)(i - n) + 1];
  if (i == XD_IUS(s)) return s->veh.sprung ? s->veh.m_S : 1.0;
  if (i == XD_IUU(s)) return s->hertz ? s->veh.m_U : 1.0;
  return 1.0;
}

void xd_bsys_schedule_of(const xd_bsys *s, const xd_params *par,
                         const xd_beam *beam, const xd_geometry *geom,
                         xd_bsys_schedule *out) {
  const double v = s->v;
  out->t_end = (par->vehicle.x_end - par->vehicle.x_start) / v;
  out->dt_out = par->solver.output_interval > 0.0 ? par->solver.output_interval
                                                  : xd_beam_dx(beam) / v;
  out->n_out = (long)floor(out->t_end / out->dt_out + 1e-9);
  double x_k = 0.0;
  out->jump = 0.0;
  out->t_kink = -1.0;
  if (xd_geometry_kink(geom, &x_k, &out->jump)) out->t_kink = (x_k - s->x0) / v;
  if (!(out->t_kink > 0.0 && out->t_kink < out->t_end)) out->t_kink = -1.0;
}
