/** @file
 * @brief crossdyn: one wheel passage and its results.
 *
 * A pass takes the bed (the beam's per-node fields), the geometry and the
 * parameters, runs the chosen solver (solver.h) and collects, as the
 * solver's sink, the time series at the contact, the per-node envelopes,
 * among them the support load (44) that drives the long-term settlement,
 * the probes and the field snapshots. The container depends on no solver. */
#ifndef CROSSDYN_PASS_H
#define CROSSDYN_PASS_H

#include "crossdyn/export.h"

#include <signal.h>
#include <stddef.h>

#include "crossdyn/beam.h"
#include "crossdyn/error.h"
#include "crossdyn/geometry.h"
#include "crossdyn/params.h"
#include "crossdyn/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The results of one pass: the series at the contact, the envelopes
 * over the nodes, statistics, contact events, probes and fields; also the
 * default sink of the solvers (xd_pass_sink). docs/output.md, /pass. */
typedef struct {
  /** @{ time series: n_t samples (cap_t allocated) */
  size_t n_t, cap_t;
  /** @} */
  double *t;                  /**< time (s) */
  double *x_contact;          /**< contact point x_c (m) */
  double *contact_force;      /**< F_C (N), positive in compression */
  double *wheel_displacement; /**< z_U (m), downward */
  double *rail_displacement;  /**< z_T at the contact (m), downward */
  double *sprung_displacement; /**< z_S (m), downward (0 without suspension) */
  double *wheel_acceleration;  /**< d2 z_U / dt2 (m/s^2), downward, from the
                                * solver's state (what an axle-box sensor
                                * measures) */
  /** per-node envelopes (n_nodes), over the whole pass */
  size_t n_nodes;
  double *support_load_max; /**< max_t (k z + eta z_t) (N/m), eq. (44) */
  double *deflection_max;   /**< max_t z (m) */
  double *deflection_min;   /**< min_t z (m) */
  /** statistics */
  long n_steps;       /**< time steps taken */
  double wall_time;   /**< seconds spent in the solver */
  xd_solver_stats stats; /**< the integrator's counters */
  /** @{ the impulse of the rigid wheel at the nose kink (N s; 0 if none) and
   * where it acted (m) */
  double nose_impulse, nose_x;
  /** @} */
  /** @{ Hertz contact: where contact was lost (kind -1) or regained (+1):
   * n_events events (cap_events allocated) at times event_t (s), places
   * event_x (m) */
  size_t n_events, cap_events;
  double *event_t, *event_x;
  int *event_kind;
  /** @} */
  /** set by the caller: a flag (a signal handler's) that, once non-zero,
   * stops the solver with XD_ERR_INTERRUPTED; NULL = never */
  const volatile sig_atomic_t *stop;
  /** @{ set by xd_pass_sink: the bed (k, eta over the N + 1 nodes) */
  const double *bed_k, *bed_eta;
  /** @} */
  /** probes (xd_pass_set_probes): z, z_t and the support load at fixed x,
   * one row per time sample, row-major (sample, probe) */
  size_t n_probes;
  double *probe_x;     /**< m */
  long *probe_node;    /**< first of the four nodes of each probe */
  double *probe_w;     /**< their weights (4 per probe), cubic Lagrange */
  double *probe_z;     /**< m */
  double *probe_zt;    /**< m/s */
  double *probe_q;     /**< N/m */
  /** fields (xd_pass_set_field_interval): snapshots of z and the support
   * load over all nodes every field_interval, row-major (snapshot, node) */
  double field_interval; /**< s; 0 = none */
  /** @{ snapshots taken, allocated */
  size_t n_fields, cap_fields;
  /** @} */
  double *field_t;     /**< s */
  double *field_z;     /**< m */
  double *field_q;     /**< N/m */
  /** set by the caller: the pass's progress, called from the sink's sample
   * op at most every XD_PASS_PROGRESS_INTERVAL seconds of wall time with
   * the fraction done (the contact's way from x_start to x_end, in
   * [0, 1]); NULL = none (the CLI draws a line on a terminal with it) */
  void (*progress)(void *ctx, double fraction);
  void *progress_ctx; /**< passed to progress */
  /** @{ set by xd_pass_run: the contact's way and the last report's time */
  double progress_x0, progress_x1, progress_last;
  /** @} */
  /** @{ set by xd_pass_run on a tensionless bed (NULL on a bilateral one):
   * the self-weight line w_s, the gap and the law's width (0 for a solver
   * with XD_SOLVER_EXACT_BED, else bed_smoothing), so that the
   * support load is the bed's force less its self-weight share, k (f(z +
   * w_s - g) - w_s) + eta h z_t (docs/model.md, B1-B4) */
  const double *bed_ws, *bed_gap;
  double bed_eps;
  double *bed_buf; /**< owns bed_ws */
  /** @} */
} xd_pass;

/** Seconds of wall time between two calls of xd_pass::progress. */
#define XD_PASS_PROGRESS_INTERVAL 0.25

/** An empty pass for a beam of n_nodes nodes (envelopes reset).
 * @param n_nodes N + 1
 * @param out the new pass (xd_pass_destroy)
 * @param err set on failure
 * @return XD_OK or XD_ERR_NOMEM */
XD_API int xd_pass_create(size_t n_nodes, xd_pass **out, xd_error *err);
/** Free a pass and set *p to NULL (NULL and *p NULL allowed).
 * @param p the handle (*p is freed) */
XD_API void xd_pass_destroy(xd_pass **p);
/** Forget samples and reset envelopes (max = -inf, min = +inf).
 * @param p the pass */
XD_API void xd_pass_reset(xd_pass *p);
/** Append one series sample (the arrays grow as needed).
 * @param p the pass
 * @param t time (s)
 * @param x_c contact point (m)
 * @param F_C contact force (N, compression > 0)
 * @param z_U wheel displacement (m, downward)
 * @param z_R rail displacement at the contact (m, downward)
 * @param z_S sprung mass displacement (m, downward)
 * @param a_U wheel acceleration (m/s^2, downward)
 * @param err set on failure
 * @return XD_OK or XD_ERR_NOMEM */
XD_API int xd_pass_append(xd_pass *p, double t, double x_c, double F_C,
                          double z_U, double z_R, double z_S, double a_U,
                          xd_error *err);
/** Record a loss or regain of contact.
 * @param p the pass
 * @param t time (s)
 * @param x place (m)
 * @param kind -1 lost, +1 regained
 * @param err set on failure
 * @return XD_OK or XD_ERR_NOMEM */
XD_API int xd_pass_add_event(xd_pass *p, double t, double x, int kind,
                             xd_error *err);
/** Fold one state into the envelopes.
 * @param p the pass
 * @param k bed stiffness per node (N/m^2)
 * @param eta bed viscosity per node (N s/m^2)
 * @param z displacements (N + 1 nodes, m)
 * @param zd velocities (N + 1 nodes, m/s) */
XD_API void xd_pass_update_envelopes(xd_pass *p, const double *k,
                                     const double *eta, const double *z,
                                     const double *zd);

/** Fold the whole span into the envelopes: each quantity is the cubic
 * Hermite interpolant of its end values and slopes in t, whose maximum and
 * minimum over the span are found in closed form (the zeros of its
 * derivative, a quadratic). Exact for an integrator's interpolant of
 * degree <= 3 (IDA and CVODE at BDF order <= 3); docs/output.md,
 * "Envelopes".
 * @param p the pass
 * @param k bed stiffness per node (N/m^2)
 * @param eta bed viscosity per node (N s/m^2)
 * @param sp the integrator step */
XD_API void xd_pass_fold_span(xd_pass *p, const double *k, const double *eta,
                              const xd_pass_span *sp);

/** The largest and smallest value over s in [0, 1] of the cubic Hermite
 * polynomial with p(0) = q0, p(1) = q1, p'(0) = h d0, p'(1) = h d1.
 * @param q0 value at s = 0
 * @param d0 time derivative at s = 0
 * @param q1 value at s = 1
 * @param d1 time derivative at s = 1
 * @param h the step (time per unit s)
 * @param max the largest value
 * @param min the smallest value */
XD_API void xd_hermite_extrema(double q0, double d0, double q1, double d1,
                               double h, double *max, double *min);

/** Probes at fixed positions: each reads the cubic Lagrange interpolant
 * through the four nearest nodes (exact at a node).
 * @param p the pass
 * @param beam the beam
 * @param x n positions within the beam (m)
 * @param n their number (0: no probes)
 * @param err set on failure
 * @return XD_OK, XD_ERR_INPUT (a position outside the beam, a beam of
 *         fewer than 3 cells, a pass that already has samples) or
 *         XD_ERR_NOMEM */
XD_API int xd_pass_set_probes(xd_pass *p, const xd_beam *beam, const double *x,
                              size_t n, xd_error *err);
/** Snapshots of the whole rail at a fixed interval.
 * @param p the pass
 * @param dt the interval (s); 0 = none
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT when dt is negative or not finite */
XD_API int xd_pass_set_field_interval(xd_pass *p, double dt, xd_error *err);
/** The probes of the last sample appended, from the nodal state; a no-op
 * without probes.
 * @param p the pass
 * @param k bed stiffness per node (N/m^2)
 * @param eta bed viscosity per node (N s/m^2)
 * @param z displacements (N + 1 nodes, m)
 * @param zd velocities (N + 1 nodes, m/s) */
XD_API void xd_pass_sample_probes(xd_pass *p, const double *k,
                                  const double *eta, const double *z,
                                  const double *zd);
/** Append one field snapshot from the nodal state.
 * @param p the pass
 * @param t time (s)
 * @param k bed stiffness per node (N/m^2)
 * @param eta bed viscosity per node (N s/m^2)
 * @param z displacements (N + 1 nodes, m)
 * @param zd velocities (N + 1 nodes, m/s)
 * @param err set on failure
 * @return XD_OK or XD_ERR_NOMEM */
XD_API int xd_pass_add_field(xd_pass *p, double t, const double *k,
                             const double *eta, const double *z,
                             const double *zd, xd_error *err);

/** Run one pass with the solver of params->solver.method (the registry of
 * solver.h; its capability rules are checked first) on the given bed, the
 * pass as the solver's sink.
 * @param params the resolved case
 * @param beam the beam and its bed
 * @param geom the geometry error
 * @param out the pass (reset first; probes and fields as set on it)
 * @param err set on failure; it names the time t and the contact x of a
 *        solver failure
 * @return XD_OK, XD_ERR_INPUT (a capability rule), XD_ERR_SOLVER,
 *         XD_ERR_INTERRUPTED or another XD_ERR_* code */
XD_API int xd_pass_run(const xd_params *params, const xd_beam *beam,
                       const xd_geometry *geom, xd_pass *out, xd_error *err);

/** The pass as a sink of a solver's results (what xd_pass_run uses).
 * @param p the pass
 * @param k the bed's stiffness per node (N + 1, N/m^2), for the support load
 * @param eta the bed's viscosity per node (N + 1, N s/m^2)
 * @param sink filled */
XD_API void xd_pass_sink(xd_pass *p, const double *k, const double *eta,
                         xd_sink *sink);

#ifdef __cplusplus
}
#endif
#endif
