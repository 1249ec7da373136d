/* crossdyn: the paper's fixed-step scheme, model-notes S5-S7.
 *
 * Trapezoidal Newmark (average acceleration), eq. (25)-(27), applied to the
 * beam (10) with the wheel snapped to the node nearest to x_c, eq. (5)-(7),
 * and rigid contact. The paper adds the wheel mass to that node's mass,
 * M_TM of eq. (24), and solves (28). We solve the same equations with the
 * effective matrix A = 4/dt^2 M + 2/dt H + K, which does not depend on the
 * contact node: A is factorised once (banded Cholesky) and the wheel enters
 * as an unknown contact force F_C at node j (a rank-one change of A):
 *   z_{k+1} = A^{-1} b_k + F_C A^{-1} e_j / dx,
 * with F_C from the wheel and sprung-mass equations at t_{k+1}, which are
 * scalar and linear. This is algebraically the corrected eq. (28) (S7: with
 * H_T and 4/dt), without refactorising anything at every step. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock_impl.h"
#include "beam/band_impl.h"
#include "solver/solvers_impl.h"
#include "crossdyn/vehicle.h"

typedef struct {
  const xd_params *par;
  const xd_beam *beam;
  const xd_geometry *geom;
  xd_vehicle veh;
  size_t N;          /* cells */
  double dx, dt, a0, a1, a2;
  xd_band *A;
  double *z, *zd, *zdd; /* nodal state, N + 1 */
  double *u, *g;        /* interior solves, N - 1 (stored at node offset) */
  double *zE;           /* geometry error at the nodes */
  double z_S, zd_S, zdd_S; /* sprung mass */
} nm_state;

static void nm_free(nm_state *s) {
  xd_band_destroy(&s->A);
  free(s->z);
}

static int nm_setup(nm_state *s, xd_error *err) {
  const size_t N = s->N, n = N - 1, nn = N + 1;
  s->dx = xd_beam_dx(s->beam);
  s->a0 = 4.0 / (s->dt * s->dt), s->a1 = 2.0 / s->dt, s->a2 = 4.0 / s->dt;
  s->z = xd_calloc(6 * nn, sizeof(double), err);
  if (!s->z) return XD_ERR_NOMEM;
  s->zd = s->z + nn, s->zdd = s->zd + nn;
  s->u = s->zdd + nn, s->g = s->u + nn, s->zE = s->g + nn;
  for (size_t p = 0; p <= N; ++p)
    s->zE[p] = xd_geometry_eval(s->geom, xd_beam_x(s->beam, p));
  /* A = a0 M + a1 H + K, eq. (28) corrected */
  double *d = xd_calloc(3 * n, sizeof *d, err);
  if (!d) return XD_ERR_NOMEM;
  int rc = xd_beam_stiffness_diagonals(s->beam, d, d + n, d + 2 * n, err);
  const double *m = xd_beam_mass_c(s->beam), *eta = xd_beam_viscosity_c(s->beam);
  for (size_t i = 0; i < n; ++i) d[i] += s->a0 * m[i + 1] + s->a1 * eta[i + 1];
  if (rc == XD_OK) rc = xd_band_create(n, d, d + n, d + 2 * n, &s->A, err);
  free(d);
  return rc;
}

/* S6: derivatives of the geometry along the wheel path at node j. */
static void nm_geometry(const nm_state *s, size_t j, double *z, double *zd,
                        double *zdd) {
  const double v = s->veh.v, dx = s->dx;
  *z = s->zE[j];
  *zd = v * (s->zE[j + 1] - s->zE[j - 1]) / (2.0 * dx);
  *zdd = v * v * (s->zE[j + 1] - 2.0 * s->zE[j] + s->zE[j - 1]) / (dx * dx);
}

/* Initial state: static deflection under F_0 at x_start, or rest (29). */
static int nm_initial(nm_state *s, size_t j, xd_error *err) {
  const size_t nn = s->N + 1;
  memset(s->z, 0, 3 * nn * sizeof(double));
  s->z_S = s->zd_S = s->zdd_S = 0.0;
  if (s->par->solver.initial_state == XD_INIT_STATIC) {
    const double w = 1.0;
    XD_TRY(xd_beam_static(s->beam, 1, &j, &w, s->veh.F_0, s->z, err));
    s->z_S = s->z[j] + s->zE[j]; /* suspension at rest: z_S = z_U */
  }
  return XD_OK;
}

/* One step k -> k+1 with the wheel at node j; returns F_C at t_{k+1}. */
static int nm_step(nm_state *s, size_t j, double *F_out, xd_error *err) {
  const size_t N = s->N;
  const double *m = xd_beam_mass_c(s->beam), *eta = xd_beam_viscosity_c(s->beam);
  const double a0 = s->a0, a1 = s->a1, a2 = s->a2, dx = s->dx;
  /* b_k = M (a0 z + a2 zd + zdd) + H (a1 z + zd), interior nodes */
  for (size_t p = 1; p < N; ++p) {
    s->u[p] = m[p] * (a0 * s->z[p] + a2 * s->zd[p] + s->zdd[p]) +
              eta[p] * (a1 * s->z[p] + s->zd[p]);
    s->g[p] = 0.0;
  }
  s->g[j] = 1.0 / dx; /* the contact force as a line load on node j, (5) */
  XD_TRY(xd_band_solve2(s->A, s->u + 1, s->g + 1, err));
  /* node j: z_j = u_j + g_j F; Newmark velocity and acceleration, (25)-(27) */
  double gj = s->g[j];
  double zdd0 = a0 * (s->u[j] - s->z[j]) - a2 * s->zd[j] - s->zdd[j];
  double zd0 = a1 * (s->u[j] - s->z[j]) - s->zd[j];
  double zE, zEd, zEdd;
  nm_geometry(s, j, &zE, &zEd, &zEdd);
  /* wheel on the rail, S4: z_U = z_j + z_E; F_C = F_susp - m_U zdd_U.
   * Affine in the unknowns (F, S = z_S at k+1): q = q0 + qF F + qS S. */
  const xd_vehicle *veh = &s->veh;
  double F;
  if (!veh->sprung) {
    F = (veh->F_0 - veh->m_U * (zdd0 + zEdd)) / (1.0 + veh->m_U * a0 * gj);
  } else {
    double zU0 = s->u[j] + zE, zU_F = gj;
    double zdU0 = zd0 + zEd, zdU_F = a1 * gj;
    double zddU0 = zdd0 + zEdd, zddU_F = a0 * gj;
    double zdS0 = -a1 * s->z_S - s->zd_S; /* zd_S = a1 S + zdS0 */
    double zddS0 = -a0 * s->z_S - a2 * s->zd_S - s->zdd_S;
    /* sprung mass: m_S zdd_S + k_S (z_S - z_U) + c_S (zd_S - zd_U) = 0 */
    double r1F = -veh->k_S * zU_F - veh->c_S * zdU_F;
    double r1S = veh->m_S * a0 + veh->k_S + veh->c_S * a1;
    double r10 = veh->m_S * zddS0 - veh->k_S * zU0 +
                 veh->c_S * (zdS0 - zdU0);
    /* wheel: F = F_0 - m_S zdd_S - m_U zdd_U (with the sprung equation) */
    double r2F = 1.0 + veh->m_U * zddU_F;
    double r2S = veh->m_S * a0;
    double r20 = -veh->F_0 + veh->m_S * zddS0 + veh->m_U * zddU0;
    double det = r1F * r2S - r1S * r2F;
    F = (-r10 * r2S + r1S * r20) / det;
    double S = (-r1F * r20 + r2F * r10) / det;
    double zdd_S = a0 * (S - s->z_S) - a2 * s->zd_S - s->zdd_S;
    s->zd_S = a1 * (S - s->z_S) - s->zd_S;
    s->zdd_S = zdd_S;
    s->z_S = S;
  }
  /* all nodes: z_{k+1} = u + F g, then (25)-(27) */
  for (size_t p = 1; p < N; ++p) {
    double znew = s->u[p] + F * s->g[p];
    double zdd = a0 * (znew - s->z[p]) - a2 * s->zd[p] - s->zdd[p];
    s->zd[p] = a1 * (znew - s->z[p]) - s->zd[p];
    s->zdd[p] = zdd;
    s->z[p] = znew;
  }
  *F_out = F;
  return XD_OK;
}

/* The wheel follows node j: z_U = z_j + z_E, and its acceleration is the
 * scheme's own, zdd_j + v^2 z_E'' (S4, S6). */
static int nm_record(nm_state *s, xd_sink *sink, double t, double x_c,
                     size_t j, double F, xd_error *err) {
  double zE, zEd, zEdd;
  nm_geometry(s, j, &zE, &zEd, &zEdd);
  const xd_sample smp = {t,      x_c, F, s->z[j] + zE, s->z[j],
                         s->veh.sprung ? s->z_S : 0.0, s->zdd[j] + zEdd};
  return sink->ops->sample(sink->ctx, &smp, s->z, s->zd, err);
}

/* A fixed-step scheme has no dense output: the snapshot of each multiple
 * of field_interval is the step nearest to it (at most one per step), at
 * that step's own time. */
static int nm_field(nm_state *s, xd_sink *sink, double t, long *next,
                    xd_error *err) {
  const double df = sink->field_interval;
  if (!(df > 0.0) || (double)*next * df > t + 0.5 * s->dt) return XD_OK;
  while ((double)*next * df <= t + 0.5 * s->dt) ++*next;
  return sink->ops->field(sink->ctx, t, s->z, s->zd, err);
}

/* The new state into the envelopes, then its checks. */
static int nm_fold(nm_state *s, xd_sink *sink, double t, double x_c,
                   xd_error *err) {
  sink->ops->fold_state(sink->ctx, s->z, s->zd);
  return xd_sink_check_state(sink, s->z, s->zd, s->N + 1, t, x_c,
                             "newmark-paper", err);
}

int xd_newmark_run(const xd_params *par, const xd_beam *beam,
                   const xd_geometry *geom, xd_sink *sink, xd_error *err) {
  if (!xd_beam_is_uniform(beam))
    return xd_error_set(err, XD_ERR_INPUT,
                        "newmark-paper: the wheel is snapped to the nodes at "
                        "dt = dx/v, which needs a uniform grid ([track] "
                        "dx_max = dx)");
  double t0 = xd_wall_seconds();
  nm_state s;
  memset(&s, 0, sizeof s);
  s.par = par, s.beam = beam, s.geom = geom;
  s.N = xd_beam_num_nodes(beam) - 1;
  s.dt = par->solver.dt > 0.0 ? par->solver.dt
                              : xd_beam_dx(beam) / par->vehicle.speed;
  XD_TRY(xd_vehicle_init(&par->vehicle, &s.veh, err));
  int rc = nm_setup(&s, err);
  const double v = par->vehicle.speed, x0 = par->vehicle.x_start;
  const long n_steps =
      (long)floor((par->vehicle.x_end - x0) / (v * s.dt) + 1e-9);
  const long every = par->output.every > 0 ? par->output.every : 1;
  size_t j = xd_beam_nearest_node(beam, x0);
  long next_field = 0;
  if (rc == XD_OK) rc = nm_initial(&s, j, err);
  if (rc == XD_OK) rc = nm_fold(&s, sink, 0.0, x0, err);
  if (rc == XD_OK) rc = nm_record(&s, sink, 0.0, x0, j, s.veh.F_0, err);
  if (rc == XD_OK) rc = nm_field(&s, sink, 0.0, &next_field, err);
  long step = 1;
  for (; rc == XD_OK && step <= n_steps; ++step) {
    double t = (double)step * s.dt, x_c = x0 + v * t, F = 0.0;
    j = xd_beam_nearest_node(beam, x_c);
    rc = nm_step(&s, j, &F, err);
    if (rc == XD_OK) rc = nm_fold(&s, sink, t, x_c, err);
    if (rc == XD_OK && !isfinite(F + s.z_S))
      rc = xd_error_set(err, XD_ERR_SOLVER,
                        "newmark-paper: the contact force turned non-finite "
                        "at t = %.9g s, contact at x = %.6g m",
                        t, x_c);
    if (rc == XD_OK && (step % every == 0 || step == n_steps))
      rc = nm_record(&s, sink, t, x_c, j, F, err);
    if (rc == XD_OK) rc = nm_field(&s, sink, t, &next_field, err);
  }
  xd_solver_stats st;
  memset(&st, 0, sizeof st);
  st.steps = n_steps;
  st.last_step = s.dt;
  nm_free(&s);
  sink->ops->finish(sink->ctx, &st, xd_wall_seconds() - t0);
  return rc;
}
