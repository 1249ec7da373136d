/** @file
 * @brief crossdyn: the trajectory file and the alignment of a trajectory to the
 * crossing (docs/measurements.md). */
#ifndef CROSSDYN_TRAJECTORY_IO_H
#define CROSSDYN_TRAJECTORY_IO_H

#include "crossdyn/export.h"

#include "crossdyn/measure.h"
#include "crossdyn/trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What a trajectory file records besides the trajectory and the record. */
typedef struct {
  double shift;          /**< m added to the trajectory's x (alignment) */
  double nose_position;  /**< m, the nose in the file's x (NAN: unknown) */
  char alignment[128];   /**< "record nose_position", "correlation with the
                            design dip of CASE", "none" */
  const char *command_line; /**< the command that made the file (history) */
} xd_trajectory_meta;

/** SHA-256 of the record's data (t, acceleration, position or speed, as SI
 * doubles).
 * @param r the record
 * @param out the digest as 64 hexadecimal digits and a NUL */
XD_API void xd_record_hash(const xd_record *r, char out[65]);

/** TRAJ.h5: /trajectory/x (+ shift), /trajectory/z, the band as attributes
 * of /trajectory, the record's attributes and hash at the root (written as
 * PATH.partial, renamed on success).
 * @param path the file to write
 * @param t the trajectory
 * @param r the record it was made from
 * @param m alignment and command line
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (XD_ERR_IO: the file could not be
 *         written; err says why) */
XD_API int xd_trajectory_write(const char *path, const xd_trajectory *t,
                               const xd_record *r, const xd_trajectory_meta *m,
                               xd_error *err);

/** The shift s (m) that best aligns t with the design dip of the geometry
 * g (eq. (31), G1; put through the same band at speed t->v_mean): the
 * maximum of the cross-correlation of z(x) and dip(x + s) over |s| <=
 * max_shift, refined to a fraction of dx by a parabola.
 * @param t the trajectory
 * @param g the crossing's [geometry]
 * @param p the band-pass of [trajectory]
 * @param max_shift largest |s| tried (m)
 * @param shift the best s (m)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_trajectory_align(const xd_trajectory *t,
                               const xd_geometry_params *g,
                               const xd_trajectory_params *p, double max_shift,
                               double *shift, xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
