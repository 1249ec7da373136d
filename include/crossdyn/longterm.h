/** @file
 * @brief crossdyn: the long-term coupling loop (issue #4; eq. (44)-(50), L5).
 *
 * Pass c runs with the stiffness left by pass c-1; its support-load envelope
 * (44) updates the settlement (45)-(47), the curvature and the stiffness
 * (49) for the next pass; the wear depth grows with the cycle count (G3).
 * With cycle jumping, the state is advanced over dN cycles between two
 * dynamic passes: the explicit N-dependence of the viscoplastic part (46)
 * and of the wear (33) exactly, the envelope extrapolated linearly from the
 * last two accepted passes; the pass after the jump checks the prediction
 * and the jump is rejected (and retried with a smaller dN) when it misses by
 * more than the tolerance. See docs/longterm.md. */
#ifndef CROSSDYN_LONGTERM_H
#define CROSSDYN_LONGTERM_H

#include "crossdyn/export.h"

#include <signal.h>
#include <stdio.h>

#include "crossdyn/beam.h"
#include "crossdyn/error.h"
#include "crossdyn/geometry.h"
#include "crossdyn/params.h"
#include "crossdyn/pass.h"
#include "crossdyn/settlement.h"
#include "crossdyn/validity.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The state after an accepted pass: what a snapshot writes and what a
 * restart needs (the controller state included). Arrays have n_nodes
 * entries. */
typedef struct {
  size_t n_nodes; /**< entries of each array (the beam's nodes) */
  double cycle;   /**< load cycles so far, N */
  double tonnage; /**< kg: cycle x axle load (SI, as every file's tonnage;
                   * xd_settlement_tonnage gives Mt for display) */
  /** @{ dynamic passes, rejected jumps, log rows */
  long passes, rejected, jumps;
  /** @} */
  double contact_force_max;     /**< of the last pass (N) */
  /** @{ controller: previous accepted cycle, next dN */
  double N_prev, dN;
  /** @} */
  /** @{ the nodal fields of /longterm (docs/output.md): s, s_T1, s_T2 (m),
   * curvature (1/m), k_T (N/m^2), load history H and support load (N/m),
   * geometry error and wheel trajectory (m) */
  const double *settlement, *plastic, *viscoplastic, *curvature, *stiffness,
      *history, *support_load, *geometry_error, *wheel_trajectory;
  /** @} */
  const double *q_prev; /**< envelope of the previous accepted pass */
  const xd_settlement_law *law;      /**< the settlement law */
  const double *law_values[XD_LAW_FIELDS_MAX]; /**< its own fields */
} xd_longterm_snapshot;

/** One cycle jump, accepted or rejected. predicted and actual are the changes
 * of the envelope from the last accepted pass (relative to its maximum),
 * error the miss of the prediction. */
typedef struct {
  /** @{ the cycle the jump starts from, its size */
  double cycle, dN;
  /** @} */
  int accepted; /**< 1 accepted, 0 rejected */
  /** @{ predicted and actual change, the prediction's miss (-) */
  double predicted, actual, error;
  /** @} */
} xd_longterm_jump;

/** Where the loop reports. Each callback returns XD_OK or a failure code
 * that stops the loop. */
typedef struct {
  /** a snapshot cycle reached (or NULL) */
  int (*snapshot)(void *ctx, const xd_longterm_snapshot *s, xd_error *err);
  /** a jump tried (or NULL) */
  int (*jump)(void *ctx, const xd_longterm_jump *j, xd_error *err);
  void *ctx; /**< passed to the callbacks */
  FILE *progress;                 /**< a terminal line, or NULL */
  const volatile sig_atomic_t *stop; /**< set (by a signal) to stop, or NULL */
  /** filled (or NULL) with the range-of-validity criteria that the accepted
   * passes and their settlement exceeded (crossdyn/validity.h), also when
   * the loop fails */
  xd_validity *validity;
} xd_longterm_sink;

/** A state to continue from (a restart), or NULL to start with s = 0. */
typedef struct {
  size_t n_nodes; /**< entries of each array */
  /** @{ as in xd_longterm_snapshot */
  double cycle, N_prev, dN;
  long passes, rejected, jumps;
  /** @} */
  /** @{ owned (free with ..._free): load history H, envelopes of the last
   * and the previous accepted pass (N/m) */
  double *history, *q_last, *q_prev;
  /** @} */
  double *settlement; /**< owned: s of the snapshot (laws whose state is s) */
} xd_longterm_restart;
/** Free the arrays of r (not r itself) and set them to NULL.
 * @param r the restart state (NULL allowed) */
XD_API void xd_longterm_restart_free(xd_longterm_restart *r);

/** The snapshot cycles of [longterm]: log-spaced ones, the extra list and the
 * last; sorted, unique.
 * @param lt the [longterm] section
 * @param out the cycles (free() them)
 * @param n their number
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_longterm_snapshot_cycles(const xd_longterm_params *lt,
                                       double **out, size_t *n, xd_error *err);

/** Run the loop to params->longterm.cycles.
 * @param params the resolved case
 * @param beam changed: the bed stiffness
 * @param geom changed: wear, settlement in the path
 * @param pass scratch for each dynamic pass
 * @param restart a state to continue from, or NULL
 * @param sink where snapshots and jumps go, or NULL
 * @param warn warnings, or NULL: track.bed_stiffness not k_B0/3 (eq. 50);
 *        a loop gain above the stability limit; with the settlement in the
 *        wheel's path (model-notes L7), a one-node settlement bump that
 *        comes back larger at the next pass (two extra passes at the start,
 *        not counted, the state untouched; docs/longterm.md)
 * @param err set on failure; it names the cycle and the pass
 * @return XD_OK or an XD_ERR_* code (a failing pass's, a sink's,
 *         XD_ERR_SOLVER when the settlement passes the ballast layer
 *         (xd_validity_check_settlement), or XD_ERR_INTERRUPTED when the
 *         stop flag was set) */
XD_API int xd_longterm_run(const xd_params *params, xd_beam *beam,
                           xd_geometry *geom, xd_pass *pass,
                           const xd_longterm_restart *restart,
                           const xd_longterm_sink *sink, FILE *warn,
                           xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
