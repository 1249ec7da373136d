/** @file
 * @brief crossdyn: the model's range of validity (issue #24 item 5).
 *
 * A result can be computed correctly and still lie outside what the model
 * describes: a mesh too coarse for the dip and the bed's influence length,
 * a rail deflection a linear bed does not have, a contact force far above
 * the static load, a tensile force of the rigid contact (a loss of contact
 * the rigid model cannot represent), a settlement deeper than the ballast
 * layer. One pass or a whole lifecycle is checked here, in one place, for
 * `crossdyn run` and the long-term loop alike: each criterion exceeded is
 * recorded with its worst value, printed as a warning and written to the
 * output's root attribute `model_range`. The settlement criterion is a hard
 * stop (XD_ERR_SOLVER, exit 3). Thresholds and reasons: docs/cases.md,
 * "Range of validity". */
#ifndef CROSSDYN_VALIDITY_H
#define CROSSDYN_VALIDITY_H

#include "crossdyn/export.h"

#include <stddef.h>
#include <stdio.h>

#include "crossdyn/beam.h"
#include "crossdyn/error.h"
#include "crossdyn/params.h"
#include "crossdyn/pass.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The criteria of the range of validity (docs/cases.md). */
typedef enum {
  XD_VALIDITY_MESH = 0,   /**< track.dx against 1/(4 beta) and dip_length/10 */
  XD_VALIDITY_DEFLECTION, /**< |z| of the rail beyond XD_VALIDITY_DEFLECTION_MAX
                           */
  XD_VALIDITY_FORCE,      /**< peak F_C beyond XD_VALIDITY_FORCE_RATIO F_0 */
  XD_VALIDITY_TENSILE,    /**< F_C < 0 under solver.contact = rigid */
  XD_VALIDITY_SETTLEMENT, /**< settlement beyond XD_VALIDITY_SETTLEMENT_WARN */
  XD_VALIDITY_N           /**< the number of criteria */
} xd_validity_criterion;

/** @{ thresholds (docs/cases.md, "Range of validity") */
#define XD_VALIDITY_DEFLECTION_MAX 0.025 /**< m: |z| of a linear bed */
#define XD_VALIDITY_FORCE_RATIO 10.0     /**< peak F_C / F_0 */
#define XD_VALIDITY_TENSILE_TOL 1e-6     /**< F_C < -tol F_0 is tensile */
#define XD_VALIDITY_SETTLEMENT_WARN 0.05 /**< m: beyond the laws' data */
#define XD_VALIDITY_BALLAST_DEPTH 0.3    /**< m: the layer; a hard stop */
#define XD_VALIDITY_DIP_CELLS 10.0       /**< cells per dip length */
/** @} */

/** One criterion: exceeded or not, and where it was worst. */
typedef struct {
  int exceeded; /**< 1 once exceeded */
  double value; /**< the worst value (m, N; tensile: the tension, N) */
  double limit; /**< the threshold it is compared with (same unit) */
  double x;     /**< where (m) */
  double t;     /**< when in the pass (s; NaN for mesh and settlement) */
  double cycle; /**< the load cycle (0 for a single pass) */
} xd_validity_item;

/** The criteria of one run (a pass or a lifecycle's passes). */
typedef struct {
  xd_validity_item item[XD_VALIDITY_N]; /**< by xd_validity_criterion */
} xd_validity;

/** Nothing exceeded.
 * @param v the record */
XD_API void xd_validity_init(xd_validity *v);

/** Check one pass (mesh, deflection, contact force, tensile rigid contact)
 * and fold its worst values into v.
 * @param v the record (xd_validity_init first)
 * @param params the resolved case
 * @param beam the beam (the nodes' positions)
 * @param pass the pass (its envelopes, series and bed)
 * @param cycle the load cycle of the pass (0 for a single pass) */
XD_API void xd_validity_check_pass(xd_validity *v, const xd_params *params,
                                   const xd_beam *beam, const xd_pass *pass,
                                   double cycle);

/** Check a settlement field at a cycle and fold it into v.
 * @param v the record
 * @param s the settlement per node (m)
 * @param x the nodes' positions (m)
 * @param n the number of nodes
 * @param cycle the load cycle
 * @param err set on the hard stop
 * @return XD_OK, or XD_ERR_SOLVER when the settlement exceeds the ballast
 *         layer XD_VALIDITY_BALLAST_DEPTH (the message names the cycle, the
 *         place and the value) */
XD_API int xd_validity_check_settlement(xd_validity *v, const double *s,
                                        const double *x, size_t n, double cycle,
                                        xd_error *err);

/** Fold b into a (the worse value of each criterion).
 * @param a the record
 * @param b another */
XD_API void xd_validity_merge(xd_validity *a, const xd_validity *b);

/** The number of criteria exceeded.
 * @param v the record
 * @return 0 when the run is within the range */
XD_API int xd_validity_count(const xd_validity *v);

/** The exceeded criteria as text: "name: sentence; name: sentence" (the
 * root attribute `model_range`); "" when none.
 * @param v the record
 * @param buf the text
 * @param size its size (truncated to fit) */
XD_API void xd_validity_text(const xd_validity *v, char *buf, size_t size);

/** Print one `crossdyn: warning: ...` line per exceeded criterion.
 * @param v the record
 * @param f the stream (NULL: nothing) */
XD_API void xd_validity_warn(const xd_validity *v, FILE *f);

/** The name of a criterion as written in `model_range` (mesh, deflection,
 * contact_force, tensile_contact, settlement).
 * @param c the criterion
 * @return a static string */
XD_API const char *xd_validity_name(xd_validity_criterion c);

#ifdef __cplusplus
}
#endif
#endif
