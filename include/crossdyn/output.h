/** @file
 * @brief crossdyn: HDF5 output (layout: docs/output.md). */
#ifndef CROSSDYN_OUTPUT_H
#define CROSSDYN_OUTPUT_H

#include "crossdyn/export.h"

#include <stddef.h>

#include "crossdyn/beam.h"
#include "crossdyn/error.h"
#include "crossdyn/longterm.h"
#include "crossdyn/params.h"
#include "crossdyn/pass.h"
#include "crossdyn/validity.h"

#ifdef __cplusplus
extern "C" {
#endif

/** An output file being written (PATH.partial until xd_output_close).
 * Opaque. */
typedef struct xd_output xd_output;

/** Create (truncate) PATH.partial, an HDF5 file, and write the provenance
 * (xd_output_close renames it to PATH). PATH.partial is claimed for this
 * process until the close or abort (docs/output.md, "Partial files"):
 * XD_ERR_IO at once when another process is writing it. Root attributes
 * crossdyn_version, git_commit, sundials_version, hdf5_version,
 * command_line, created_utc; /input/case (case_text verbatim) and
 * /input/parameters/SECTION/KEY (resolved SI values with units);
 * /mesh/x (dimension scale). The file is flushed before returning.
 * @param path PATH (PATH.partial is written)
 * @param case_text the resolved case, for /input/case
 * @param params the resolved parameters, for /input/parameters
 * @param beam the grid, for /mesh/x
 * @param command_line the command, for the provenance and history
 * @param out the new output (xd_output_close or xd_output_abort)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (err names the file and the system's
 *         reason) or another XD_ERR_* code */
XD_API int xd_output_create(const char *path, const char *case_text,
                            const xd_params *params, const xd_beam *beam,
                            const char *command_line, xd_output **out,
                            xd_error *err);

/** Write a pass under group (for example "/pass"): t (dimension scale),
 * x_contact, contact_force, wheel_displacement, rail_displacement,
 * sprung_displacement over t; support_load_max, deflection_max,
 * deflection_min over /mesh/x. Flushes.
 * @param o the output
 * @param group e.g. "/pass"
 * @param p the pass
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (err names the file and the system's
 *         reason) or another XD_ERR_* code */
XD_API int xd_output_write_pass(xd_output *o, const char *group,
                                const xd_pass *p, xd_error *err);

/** Write a nodal field over /mesh/x: group/name with units and long_name.
 * @param o the output
 * @param group the group (created when missing)
 * @param name the dataset
 * @param values one per node
 * @param units its units attribute
 * @param long_name its long_name attribute
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (err names the file and the system's
 *         reason) or another XD_ERR_* code */
XD_API int xd_output_write_field(xd_output *o, const char *group,
                                 const char *name, const double *values,
                                 const char *units, const char *long_name,
                                 xd_error *err);

/** Write a scalar double attribute on a group (created when missing),
 * with its unit as the attribute NAME_units.
 * @param o the output
 * @param group the group
 * @param name the attribute
 * @param value its value
 * @param units NAME_units (NULL: "")
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (err names the file and the system's
 *         reason) or another XD_ERR_* code */
XD_API int xd_output_write_scalar(xd_output *o, const char *group,
                                  const char *name, double value,
                                  const char *units, xd_error *err);

/** The root attribute `model_range`: the criteria of the model's range of
 * validity that the run exceeded (xd_validity_text); nothing is written
 * when none was (docs/output.md, docs/cases.md "Range of validity").
 * @param o the output
 * @param v the criteria (NULL: nothing)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (err names the file and the system's
 *         reason) or another XD_ERR_* code */
XD_API int xd_output_write_validity(xd_output *o, const xd_validity *v,
                                    xd_error *err);

/** The long-term loop (/longterm): append one snapshot row to every field
 * (cycle x node) and scalar (cycle), then flush.
 * @param o the output
 * @param s the snapshot
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (err names the file and the system's
 *         reason) or another XD_ERR_* code */
XD_API int xd_output_longterm_snapshot(xd_output *o,
                                       const xd_longterm_snapshot *s,
                                       xd_error *err);
/** Append one row to /longterm/jumps (flushed with the next snapshot).
 * @param o the output
 * @param j the jump
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (err names the file and the system's
 *         reason) or another XD_ERR_* code */
XD_API int xd_output_longterm_jump(xd_output *o, const xd_longterm_jump *j,
                                   xd_error *err);
/** Check that the file system has room for the next snapshot and n_jumps
 * jump rows; xd_output_longterm_snapshot checks it too. Nothing is
 * written.
 * @param o the output
 * @param n_jumps jump rows to make room for
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (ENOSPC) when there is not room */
XD_API int xd_output_longterm_reserve(xd_output *o, size_t n_jumps,
                                      xd_error *err);
/** Open PATH.partial (an interrupted run's file, or a copy of a finished
 * one) for writing, read its last complete snapshot into r (free with
 * xd_longterm_restart_free) and cut everything written after it;
 * xd_output_close renames it to PATH.
 * @param path PATH
 * @param out the output
 * @param r the state to continue from
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_output_open_restart(const char *path, xd_output **out,
                                  xd_longterm_restart *r, xd_error *err);

/** Check a crossdyn output before its content is trusted (a --restart
 * copies it, a sweep adopts it): every dataset reads back (no damaged
 * chunk), every number is finite (or the _FillValue), and /longterm, where
 * present, is whole: each dataset of the layout present with the rows of
 * /longterm/cycle (the first of them checked: a .partial may hold more) and
 * the columns of /mesh/x, cycles from 0 to XD_MAX_CYCLES, counts >= 0.
 * Nothing is written.
 * @param path the file
 * @param label how the file is named in messages (NULL: path)
 * @param need "/pass", "/longterm" (at least one snapshot) or NULL
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT naming label and the dataset */
XD_API int xd_output_check_file(const char *path, const char *label,
                                const char *need, xd_error *err);

/** What a file records of its run (io/input_io.c). */
typedef struct {
  char *case_text;  /**< /input/case: the resolved case (INI) */
  char *case_file;  /**< /input/case_file: the case file as given, or NULL */
  char *table_text; /**< /input/geometry_table, or NULL */
  size_t table_len;      /**< bytes of table_text */
  char table_sha256[65]; /**< its SHA-256 (hexadecimal), "" when none */
  char *gap_text;        /**< /input/gap_table ([track] gap_table), or NULL */
  size_t gap_len;        /**< bytes of gap_text */
  char gap_sha256[65];   /**< its SHA-256 (hexadecimal), "" when none */
  char case_name[XD_NAME_MAX]; /**< root attribute case_name */
  char *history;               /**< root attribute history, or NULL */
  double cycles_reached;       /**< last /longterm/cycle; -1: no snapshot */
} xd_input_record;
/** Read it (the file is opened read-only).
 * @param path a crossdyn output file
 * @param in filled (xd_input_free)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT when the file is not a crossdyn output or
 *         its table does not match its hash; another XD_ERR_* code
 *         otherwise */
XD_API int xd_input_read(const char *path, xd_input_record *in, xd_error *err);
/** Free the strings of in and zero it (in NULL allowed).
 * @param in the struct whose arrays are freed */
XD_API void xd_input_free(xd_input_record *in);

/** /input/case_file (the case as given), /input/geometry_table and
 * /input/gap_table (the tables' bytes, attribute sha256). Flushes.
 * @param o the output
 * @param case_file the case file's text, or NULL
 * @param table_text the [geometry] table's bytes, or NULL
 * @param table_len their number
 * @param gap_text the [track] gap_table's bytes, or NULL
 * @param gap_len their number
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (err names the file and the system's
 *         reason) or another XD_ERR_* code */
XD_API int xd_output_write_sources(xd_output *o, const char *case_file,
                                   const char *table_text, size_t table_len,
                                   const char *gap_text, size_t gap_len,
                                   xd_error *err);
/** Append "UTC: command_line" to the root attribute history. Flushes.
 * @param o the output
 * @param command_line the command
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (err names the file and the system's
 *         reason) or another XD_ERR_* code */
XD_API int xd_output_history(xd_output *o, const char *command_line,
                             xd_error *err);
/** Replace /input/case and /input/parameters (a restart that extends the
 * run to more cycles). Flushes.
 * @param o the output
 * @param case_text the new resolved case
 * @param params its parameters
 * @param err set on failure
 * @return XD_OK, or XD_ERR_IO (err names the file and the system's
 *         reason) or another XD_ERR_* code */
XD_API int xd_output_update_case(xd_output *o, const char *case_text,
                                 const xd_params *params, xd_error *err);

/** The snapshot of a long-term file nearest cycle `wanted`: its cycle and
 * the per-node bed stiffness for the next pass and settlement.
 * @param path a lifecycle file
 * @param wanted the cycle wanted
 * @param n_nodes nodes of the caller's grid (must be the file's)
 * @param cycle the snapshot's cycle
 * @param stiffness n_nodes values k_T (N/m^2)
 * @param settlement n_nodes values s (m)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT (no /longterm, another grid); another
 *         XD_ERR_* code otherwise */
XD_API int xd_output_read_snapshot(const char *path, double wanted,
                                   size_t n_nodes, double *cycle,
                                   double *stiffness, double *settlement,
                                   xd_error *err);

/** Flush, close and rename PATH.partial to PATH (the commit); *o = NULL.
 * After any failed write no rename is made.
 * @param o the output
 * @param err set on failure
 * @return XD_OK or the first error (XD_ERR_IO naming the path and the
 *         system's reason) */
XD_API int xd_output_close(xd_output **o, xd_error *err);
/** Close without the commit; *o = NULL. keep_partial = 0 removes
 * PATH.partial (a failed pass), 1 keeps it (a long-term run's last
 * complete snapshot, to --restart from).
 * @param o the output (NULL and *o NULL allowed)
 * @param keep_partial 1: keep PATH.partial, 0: remove it
 * @return XD_OK */
XD_API int xd_output_abort(xd_output **o, int keep_partial);
/** The file being written.
 * @param o the output
 * @return PATH.partial (owned by o; NULL for o NULL) */
XD_API const char *xd_output_path(const xd_output *o);

#ifdef __cplusplus
}
#endif
#endif
