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

#ifdef __cplusplus
extern "C" {
#endif

/** The state after an accepted pass: what a snapshot writes and what a
 * restart needs (the controller state included). Arrays have n_nodes
 * entries. */
typedef struct {
  size_t n_nodes;
  double cycle;   /**< load cycles so far, N */
  double tonnage; /**< Mt */
  long passes, rejected, jumps; /**< dynamic passes, rejected jumps, log rows */
  double contact_force_max;     /**< of the last pass (N) */
  double N_prev, dN;            /**< controller: previous accepted cycle, next dN */
  const double *settlement, *plastic, *viscoplastic, *curvature, *stiffness,
      *history, *support_load, *geometry_error, *wheel_trajectory;
  const double *q_prev; /**< envelope of the previous accepted pass */
  const xd_settlement_law *law;      /**< the settlement law */
  const double *law_values[XD_LAW_FIELDS_MAX]; /**< its own fields */
} xd_longterm_snapshot;

/** One cycle jump, accepted or rejected. predicted and actual are the changes
 * of the envelope from the last accepted pass (relative to its maximum),
 * error the miss of the prediction. */
typedef struct {
  double cycle, dN;
  int accepted;
  double predicted, actual, error;
} xd_longterm_jump;

/** Where the loop reports. Each callback returns XD_OK or a failure code
 * that stops the loop. */
typedef struct {
  int (*snapshot)(void *ctx, const xd_longterm_snapshot *s, xd_error *err);
  int (*jump)(void *ctx, const xd_longterm_jump *j, xd_error *err);
  void *ctx;
  FILE *progress;                 /**< a terminal line, or NULL */
  const volatile sig_atomic_t *stop; /**< set (by a signal) to stop, or NULL */
} xd_longterm_sink;

/** A state to continue from (a restart), or NULL to start with s = 0. */
typedef struct {
  size_t n_nodes;
  double cycle, N_prev, dN;
  long passes, rejected, jumps;
  double *history, *q_last, *q_prev; /**< owned (free with ..._free) */
  double *settlement; /**< owned: s of the snapshot (laws whose state is s) */
} xd_longterm_restart;
XD_API void xd_longterm_restart_free(xd_longterm_restart *r);

/** The snapshot cycles of [longterm]: log-spaced ones, the extra list and the
 * last; sorted, unique. *out is malloc'ed. */
XD_API int xd_longterm_snapshot_cycles(const xd_longterm_params *lt,
                                       double **out, size_t *n, xd_error *err);

/** Run the loop to params->longterm.cycles. beam and geom are changed (bed
 * stiffness, wear, settlement in the path); pass is scratch. Warns on warn
 * when track.bed_stiffness differs from k_B0/3 (eq. 50), and, with the
 * settlement in the wheel's path (model-notes L7), when a one-node
 * settlement bump comes back larger at the next pass (two extra passes at
 * the start, not counted, the state untouched; docs/longterm.md). */
XD_API int xd_longterm_run(const xd_params *params, xd_beam *beam,
                           xd_geometry *geom, xd_pass *pass,
                           const xd_longterm_restart *restart,
                           const xd_longterm_sink *sink, FILE *warn,
                           xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
