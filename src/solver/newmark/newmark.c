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
 * H_T and 4/dt), without refactorising anything at every step.
 *
 * On a tensionless bed (model-notes B1-B4) the scheme takes the exact law
 * (e = 0: f = max(0, d), h = 1 for d >= 0, 0 below; B3) by an active set
 * per step. The row of node p is the bilateral row plus r_p c_p, c = k (f(d)
 * - d - g) + eta (h - 1) z_t, d = z + w_s - g (B2, B4), affine in z_{k+1}
 * for a given contact set:
 *   in contact:  c = -k g               (A as bilateral, b + r k g)
 *   off it:      c = -k (z + w_s) - eta z_t
 *                                       (A loses r k and a1 r eta on its
 *                                        diagonal, b loses r eta (a1 z_k +
 *                                        zd_k) and gains r k w_s)
 * (r = 1: the scheme runs on a uniform grid only). Each step solves the
 * set of the last step's end, recomputes every node's d from the new z
 * and repeats until no node changes (at most XD_NM_ACTIVE_SET_MAX
 * solves). A node that flips a third time within a step has no consistent
 * state: the damping in contact only makes the law jump at d = 0 (closing
 * at speed z_t the force jumps from 0 to eta z_t, and the trapezoidal
 * velocity rings), so the set can cycle on it. Such a node is held at
 * the bed's surface for that step, d = 0 (a penalty 1e8 (a0 m + k) on its
 * diagonal, z = g - w_s): the force between 0 and the contact's that the
 * set-valued law allows there, and the step's only solution of it. It
 * returns to the contact set at the next step; each such hold counts in
 * the statistics' nonlin_fails. A is refactorised only when the set differs
 * from that of the factorisation held; with every node in contact the bilateral A is used,
 * and over no gap b is the bilateral b, so that the step is the bilateral
 * step bit for bit (B4). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/clock_impl.h"
#include "beam/band_impl.h"
#include "beam/bed_impl.h"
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
  /* the tensionless bed (B1-B4; NULL/0 on a bilateral one) */
  int tensionless;
  const double *k, *gap; /* N + 1 each: the bed's k, the gap g */
  double *ws;            /* N + 1: the self-weight line (B2) */
  double *zn;            /* N + 1: the trial z_{k+1} of the active set */
  unsigned char *on;     /* N + 1: the contact set being solved (1: d >= 0,
                            0: off, NM_HELD: held at d = 0 this step) */
  unsigned char *flips;  /* N + 1: the step's changes of each node's state */
  unsigned char *on_A;   /* N + 1: the set A_set was factorised for */
  xd_band *A_set;        /* A of on_A (NULL: none yet) */
  long resolves, refactors; /* the active set's repeated solves and the
                               factorisations for a changed set */
  long held;                /* nodes held at d = 0 (a cycling set) */
  int flipped, holding;     /* this step: some node changed; some is held */
} nm_state;

/* At most this many solves per step for the active set. */
#define XD_NM_ACTIVE_SET_MAX 50
/* A node's state when held at the bed's surface, and the flips after
 * which it is; the penalty of the hold, relative to a0 m + k. */
#define NM_HELD 2
#define NM_FLIPS_HOLD 3
#define NM_HOLD_PENALTY 1e8

static void nm_free(nm_state *s) {
  xd_band_destroy(&s->A);
  xd_band_destroy(&s->A_set);
  free(s->z);
  free(s->ws);
  free(s->on);
}

/* B1-B4: the arrays of the active set and the self-weight line. */
static int nm_setup_bed(nm_state *s, xd_error *err) {
  const size_t nn = s->N + 1;
  s->tensionless = 1;
  s->k = xd_beam_stiffness_c(s->beam);
  s->gap = xd_beam_gap_c(s->beam);
  s->ws = xd_calloc(2 * nn, sizeof(double), err);
  if (!s->ws) return XD_ERR_NOMEM;
  s->zn = s->ws + nn;
  s->on = xd_calloc(3 * nn, 1, err);
  if (!s->on) return XD_ERR_NOMEM;
  s->on_A = s->on + nn;
  s->flips = s->on_A + nn;
  return xd_beam_self_weight_line(s->beam, s->ws, err);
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
  if (rc == XD_OK && xd_beam_is_tensionless(s->beam))
    rc = nm_setup_bed(s, err);
  const double *m = xd_beam_mass_c(s->beam), *eta = xd_beam_viscosity_c(s->beam);
  for (size_t i = 0; i < n; ++i) d[i] += s->a0 * m[i + 1] + s->a1 * eta[i + 1];
  if (rc == XD_OK) rc = xd_band_create(n, d, d + n, d + 2 * n, &s->A, err);
  free(d);
  return rc;
}

/* B3 with e = 0: node p is in contact when d = z + w_s - g >= 0 (as
 * xd_bed_f's d >= e). Returns how many of nodes 1..N-1 change in `on`
 * (the first at *first), and sets them; a node changing for the
 * NM_FLIPS_HOLD-th time in the step is held (NM_HELD) instead. */
static size_t nm_contact_set(nm_state *s, const double *z, size_t *first) {
  size_t changed = 0;
  for (size_t p = 1; p < s->N; ++p) {
    if (s->on[p] == NM_HELD) continue;
    const double d = z[p] + s->ws[p] - s->gap[p];
    const unsigned char st = d >= 0.0;
    if (st == s->on[p]) continue;
    if (!changed++) *first = p;
    s->flipped = 1;
    if (++s->flips[p] >= NM_FLIPS_HOLD) {
      s->on[p] = NM_HELD;
      s->holding = 1;
      ++s->held;
    } else {
      s->on[p] = st;
    }
  }
  return changed;
}

/* A held node's penalty stiffness (per node, as A's diagonal). */
static double nm_hold_stiffness(const nm_state *s, const double *m, size_t p) {
  return NM_HOLD_PENALTY * (s->a0 * m[p] + s->k[p]);
}

/* The effective matrix of the set `on`: the bilateral A when every node is
 * in contact, else A_set, refactorised only when `on` differs from the set
 * it holds. Off contact a node's diagonal loses r k and a1 r eta (B1). */
static int nm_matrix(nm_state *s, const xd_band **A, xd_error *err) {
  const size_t N = s->N, n = N - 1;
  size_t off = 0;
  for (size_t p = 1; p < N; ++p) off += s->on[p] != 1;
  if (!off) {
    *A = s->A;
    return XD_OK;
  }
  if (s->A_set && memcmp(s->on + 1, s->on_A + 1, n) == 0) {
    *A = s->A_set;
    return XD_OK;
  }
  xd_band_destroy(&s->A_set);
  double *d = xd_calloc(3 * n, sizeof *d, err);
  if (!d) return XD_ERR_NOMEM;
  int rc = xd_beam_stiffness_diagonals(s->beam, d, d + n, d + 2 * n, err);
  const double *m = xd_beam_mass_c(s->beam), *eta = xd_beam_viscosity_c(s->beam);
  for (size_t i = 0; i < n; ++i) {
    const size_t p = i + 1;
    d[i] = s->on[p] == 1 ? d[i] + (s->a0 * m[p] + s->a1 * eta[p])
                         : (d[i] - s->k[p]) + s->a0 * m[p];
    if (s->on[p] == NM_HELD) d[i] += nm_hold_stiffness(s, m, p);
  }
  if (rc == XD_OK) rc = xd_band_create(n, d, d + n, d + 2 * n, &s->A_set, err);
  free(d);
  if (rc != XD_OK) return rc;
  memcpy(s->on_A, s->on, N + 1);
  ++s->refactors;
  *A = s->A_set;
  return XD_OK;
}

/* S6: derivatives of the geometry along the wheel path at node j. */
static void nm_geometry(const nm_state *s, size_t j, double *z, double *zd,
                        double *zdd) {
  const double v = s->veh.v, dx = s->dx;
  *z = s->zE[j];
  *zd = v * (s->zE[j + 1] - s->zE[j - 1]) / (2.0 * dx);
  *zdd = v * v * (s->zE[j + 1] - 2.0 * s->zE[j] + s->zE[j - 1]) / (dx * dx);
}

/* Initial state: static deflection under F_0 at x_start, or rest (29). On
 * a tensionless bed the static state takes the scheme's exact law (B3, e =
 * 0), and the contact set starts as that state's. */
static int nm_initial(nm_state *s, size_t j, xd_error *err) {
  const size_t nn = s->N + 1;
  memset(s->z, 0, 3 * nn * sizeof(double));
  s->z_S = s->zd_S = s->zdd_S = 0.0;
  if (s->par->solver.initial_state == XD_INIT_STATIC) {
    const double w = 1.0;
    if (s->tensionless)
      XD_TRY(xd_beam_static_bed(s->beam, 1, &j, &w, s->veh.F_0, 0.0, s->z,
                                NULL, err));
    else
      XD_TRY(xd_beam_static(s->beam, 1, &j, &w, s->veh.F_0, s->z, err));
    s->z_S = s->z[j] + s->zE[j]; /* suspension at rest: z_S = z_U */
  }
  if (s->tensionless) {
    size_t first = 0;
    for (size_t p = 1; p < s->N; ++p) s->on[p] = 1;
    (void)nm_contact_set(s, s->z, &first);
  }
  return XD_OK;
}

/* The step k -> k+1 with the wheel at node j, for the matrix A of the
 * contact set `on` (on a bilateral bed: every node in contact): the
 * interior solves u, g and the contact force F_C and sprung mass z_S at
 * t_{k+1}, so that z_{k+1} = u + F g. Nothing of the state is changed. */
static int nm_solve(nm_state *s, const xd_band *A, size_t j, double *F_out,
                    double *S_out, xd_error *err) {
  const size_t N = s->N;
  const double *m = xd_beam_mass_c(s->beam), *eta = xd_beam_viscosity_c(s->beam);
  const double a0 = s->a0, a1 = s->a1, a2 = s->a2, dx = s->dx;
  /* b_k = M (a0 z + a2 zd + zdd) + H (a1 z + zd), interior nodes; on a
   * tensionless bed less r c's constant part (B4): + r k g in contact
   * (nothing over no gap), and off it without the bed's damping, + r k w_s */
  for (size_t p = 1; p < N; ++p) {
    if (!s->tensionless || s->on[p] == 1) {
      s->u[p] = m[p] * (a0 * s->z[p] + a2 * s->zd[p] + s->zdd[p]) +
                eta[p] * (a1 * s->z[p] + s->zd[p]);
      if (s->tensionless && s->gap[p] != 0.0) s->u[p] += s->k[p] * s->gap[p];
    } else {
      s->u[p] = m[p] * (a0 * s->z[p] + a2 * s->zd[p] + s->zdd[p]) +
                s->k[p] * s->ws[p];
      if (s->on[p] == NM_HELD) /* z_p = g - w_s: d = 0 */
        s->u[p] += nm_hold_stiffness(s, m, p) * (s->gap[p] - s->ws[p]);
    }
    s->g[p] = 0.0;
  }
  s->g[j] = 1.0 / dx; /* the contact force as a line load on node j, (5) */
  XD_TRY(xd_band_solve2(A, s->u + 1, s->g + 1, err));
  /* node j: z_j = u_j + g_j F; Newmark velocity and acceleration, (25)-(27) */
  double gj = s->g[j];
  double zdd0 = a0 * (s->u[j] - s->z[j]) - a2 * s->zd[j] - s->zdd[j];
  double zd0 = a1 * (s->u[j] - s->z[j]) - s->zd[j];
  double zE, zEd, zEdd;
  nm_geometry(s, j, &zE, &zEd, &zEdd);
  /* wheel on the rail, S4: z_U = z_j + z_E; F_C = F_susp - m_U zdd_U.
   * Affine in the unknowns (F, S = z_S at k+1): q = q0 + qF F + qS S. */
  const xd_vehicle *veh = &s->veh;
  double F, S = 0.0;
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
    S = (-r1F * r20 + r2F * r10) / det;
  }
  *F_out = F;
  *S_out = S;
  return XD_OK;
}

/* The solved step into the state: z_{k+1} = u + F g, then (25)-(27). */
static void nm_commit(nm_state *s, double F, double S) {
  const double a0 = s->a0, a1 = s->a1, a2 = s->a2;
  if (s->veh.sprung) {
    double zdd_S = a0 * (S - s->z_S) - a2 * s->zd_S - s->zdd_S;
    s->zd_S = a1 * (S - s->z_S) - s->zd_S;
    s->zdd_S = zdd_S;
    s->z_S = S;
  }
  for (size_t p = 1; p < s->N; ++p) {
    double znew = s->u[p] + F * s->g[p];
    double zdd = a0 * (znew - s->z[p]) - a2 * s->zd[p] - s->zdd[p];
    s->zd[p] = a1 * (znew - s->z[p]) - s->zd[p];
    s->zdd[p] = zdd;
    s->z[p] = znew;
  }
}

/* One step k -> k+1 with the wheel at node j (t, x_c: t_{k+1} and the
 * contact point, for the message); returns F_C at t_{k+1}. On a
 * tensionless bed, the active set (B1, B3 with e = 0): from the set of
 * z_k, solve, take each node's contact from the new z, and repeat until
 * no node changes. */
static int nm_step(nm_state *s, size_t j, double t, double x_c,
                   double *F_out, xd_error *err) {
  double F = 0.0, S = 0.0;
  if (!s->tensionless) {
    XD_TRY(nm_solve(s, s->A, j, &F, &S, err));
    nm_commit(s, F, S);
    *F_out = F;
    return XD_OK;
  }
  size_t changed = 0, first = 0;
  /* a node held in the last step starts this one in contact (d = 0); the
   * flips restart (both sweeps only after a step that needs them) */
  if (s->holding)
    for (size_t p = 1; p < s->N; ++p)
      if (s->on[p] == NM_HELD) s->on[p] = 1;
  if (s->flipped) memset(s->flips, 0, s->N + 1);
  s->holding = s->flipped = 0;
  for (int it = 0; it < XD_NM_ACTIVE_SET_MAX; ++it) {
    const xd_band *A = NULL;
    if (it > 0) ++s->resolves; /* counted beyond the step's first solve */
    XD_TRY(nm_matrix(s, &A, err));
    XD_TRY(nm_solve(s, A, j, &F, &S, err));
    s->zn[0] = s->zn[s->N] = 0.0;
    for (size_t p = 1; p < s->N; ++p) s->zn[p] = s->u[p] + F * s->g[p];
    changed = nm_contact_set(s, s->zn, &first);
    if (!changed) {
      nm_commit(s, F, S);
      *F_out = F;
      return XD_OK;
    }
  }
  return xd_error_set(err, XD_ERR_SOLVER,
                      "newmark-paper: the tensionless bed's contact set did "
                      "not settle in %d solves at t = %.9g s, contact at x = "
                      "%.6g m (%zu nodes still changing, the first at x = "
                      "%.6g m)",
                      XD_NM_ACTIVE_SET_MAX, t, x_c, changed,
                      xd_beam_x(s->beam, first));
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
    rc = nm_step(&s, j, t, x_c, &F, err);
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
  /* the active set (tensionless bed): its repeated solves and the
   * factorisations of A for a changed set (0 on a bilateral bed) */
  st.nonlin_iters = s.resolves;
  st.lin_setups = s.refactors;
  st.nonlin_fails = s.held; /* nodes held at d = 0 for a step */
  nm_free(&s);
  sink->ops->finish(sink->ctx, &st, xd_wall_seconds() - t0);
  return rc;
}
