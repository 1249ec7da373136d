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

typedef struct {
  /** time series (n_t samples) */
  size_t n_t, cap_t;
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
  xd_solver_stats stats;
  /** the impulse of the rigid wheel at the nose kink (N s; 0 if none) and
   * where it acted (m) */
  double nose_impulse, nose_x;
  /** Hertz contact: where contact was lost (kind -1) or regained (+1) */
  size_t n_events, cap_events;
  double *event_t, *event_x;
  int *event_kind;
  /** set by the caller: a flag (a signal handler's) that, once non-zero,
   * stops the solver with XD_ERR_INTERRUPTED; NULL = never */
  const volatile sig_atomic_t *stop;
  /** set by xd_pass_sink: the bed (k, eta over the N + 1 nodes) */
  const double *bed_k, *bed_eta;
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
  size_t n_fields, cap_fields;
  double *field_t;     /**< s */
  double *field_z;     /**< m */
  double *field_q;     /**< N/m */
  /** set by the caller: the pass's progress, called from the sink's sample
   * op at most every XD_PASS_PROGRESS_INTERVAL seconds of wall time with
   * the fraction done (the contact's way from x_start to x_end, in
   * [0, 1]); NULL = none (the CLI draws a line on a terminal with it) */
  void (*progress)(void *ctx, double fraction);
  void *progress_ctx;
  /** set by xd_pass_run: the contact's way and the last report's time */
  double progress_x0, progress_x1, progress_last;
} xd_pass;

/** Seconds of wall time between two calls of xd_pass::progress. */
#define XD_PASS_PROGRESS_INTERVAL 0.25

XD_API int xd_pass_create(size_t n_nodes, xd_pass **out, xd_error *err);
XD_API void xd_pass_destroy(xd_pass **p);
/** Forget samples and reset envelopes (max = -inf, min = +inf). */
XD_API void xd_pass_reset(xd_pass *p);
XD_API int xd_pass_append(xd_pass *p, double t, double x_c, double F_C,
                          double z_U, double z_R, double z_S, double a_U,
                          xd_error *err);
/** Record a loss (kind -1) or regain (+1) of contact at time t, place x. */
XD_API int xd_pass_add_event(xd_pass *p, double t, double x, int kind,
                             xd_error *err);
/** Fold one state z, zd (N + 1 nodes) into the envelopes. */
XD_API void xd_pass_update_envelopes(xd_pass *p, const double *k,
                                     const double *eta, const double *z,
                                     const double *zd);

/** Fold the whole span into the envelopes: each quantity is the cubic
 * Hermite interpolant of its end values and slopes in t, whose maximum and
 * minimum over the span are found in closed form (the zeros of its
 * derivative, a quadratic). Exact for an integrator's interpolant of
 * degree <= 3 (IDA and CVODE at BDF order <= 3); docs/output.md,
 * "Envelopes". */
XD_API void xd_pass_fold_span(xd_pass *p, const double *k, const double *eta,
                              const xd_pass_span *sp);

/** The largest and smallest value over s in [0, 1] of the cubic Hermite
 * polynomial with p(0) = q0, p(1) = q1, p'(0) = h d0, p'(1) = h d1. */
XD_API void xd_hermite_extrema(double q0, double d0, double q1, double d1,
                               double h, double *max, double *min);

/** Probes at x[0..n-1] (within the beam): each reads the cubic Lagrange
 * interpolant through the four nearest nodes (exact at a node). */
XD_API int xd_pass_set_probes(xd_pass *p, const xd_beam *beam, const double *x,
                              size_t n, xd_error *err);
/** Snapshots of the whole rail every dt seconds (0 = none). */
XD_API int xd_pass_set_field_interval(xd_pass *p, double dt, xd_error *err);
/** The probes of the last sample appended, from the nodal state z, zd
 * (N + 1 nodes); a no-op without probes. */
XD_API void xd_pass_sample_probes(xd_pass *p, const double *k,
                                  const double *eta, const double *z,
                                  const double *zd);
/** Append one field snapshot at t from the nodal state. */
XD_API int xd_pass_add_field(xd_pass *p, double t, const double *k,
                             const double *eta, const double *z,
                             const double *zd, xd_error *err);

/** Run one pass with the solver of params->solver.method (the registry of
 * solver.h; its capability rules are checked first) on the given bed, the
 * pass as the solver's sink. */
XD_API int xd_pass_run(const xd_params *params, const xd_beam *beam,
                       const xd_geometry *geom, xd_pass *out, xd_error *err);

/** The pass as a sink of a solver's results (what xd_pass_run uses), with
 * the bed's k and eta (N + 1 nodes) for the support load. */
XD_API void xd_pass_sink(xd_pass *p, const double *k, const double *eta,
                         xd_sink *sink);

#ifdef __cplusplus
}
#endif
#endif
