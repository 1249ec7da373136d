/* crossdyn: HDF5 output (layout: docs/output.md). */
#ifndef CROSSDYN_OUTPUT_H
#define CROSSDYN_OUTPUT_H

#include <stddef.h>

#include "crossdyn/beam.h"
#include "crossdyn/error.h"
#include "crossdyn/longterm.h"
#include "crossdyn/params.h"
#include "crossdyn/pass.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct xd_output xd_output;

/* Create (truncate) an HDF5 file and write the provenance: root attributes
 * crossdyn_version, git_commit, sundials_version, hdf5_version,
 * command_line, created_utc; /input/case (case_text verbatim) and
 * /input/parameters/<section>/<key> (resolved SI values with units);
 * /mesh/x (dimension scale). The file is flushed before returning. */
int xd_output_create(const char *path, const char *case_text,
                     const xd_params *params, const xd_beam *beam,
                     const char *command_line, xd_output **out,
                     xd_error *err);

/* Write a pass under group (for example "/pass"): t (dimension scale),
 * x_contact, contact_force, wheel_displacement, rail_displacement,
 * sprung_displacement over t; support_load_max, deflection_max,
 * deflection_min over /mesh/x. Flushes. */
int xd_output_write_pass(xd_output *o, const char *group, const xd_pass *p,
                         xd_error *err);

/* Write a nodal field over /mesh/x: group/name with units and long_name. */
int xd_output_write_field(xd_output *o, const char *group, const char *name,
                          const double *values, const char *units,
                          const char *long_name, xd_error *err);

/* Write a scalar double attribute on a group (created when missing). */
int xd_output_write_scalar(xd_output *o, const char *group, const char *name,
                           double value, const char *units, xd_error *err);

/* The long-term loop (/longterm): append one snapshot row to every field
 * (cycle x node) and scalar (cycle), then flush. */
int xd_output_longterm_snapshot(xd_output *o, const xd_longterm_snapshot *s,
                                xd_error *err);
/* Append one row to /longterm/jumps (flushed with the next snapshot). */
int xd_output_longterm_jump(xd_output *o, const xd_longterm_jump *j,
                            xd_error *err);
/* Open an interrupted run's file for writing, read its last complete
 * snapshot into r (free with xd_longterm_restart_free) and cut everything
 * written after it. */
int xd_output_open_restart(const char *path, xd_output **out,
                           xd_longterm_restart *r, xd_error *err);

/* Flush and close; *o = NULL. Returns the first error of the close. */
int xd_output_close(xd_output **o, xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
