/** @file
 * @brief crossdyn: the track geometry error z_E(x) along the wheel path
 * (section 2.3; model-notes G1-G4). Positive downward (a dip is > 0). */
#ifndef CROSSDYN_GEOMETRY_H
#define CROSSDYN_GEOMETRY_H

#include "crossdyn/export.h"

#include <stddef.h>

#include "crossdyn/error.h"
#include "crossdyn/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The geometry error z_E(x) of a case: design dip, wear bump, measured
 * table and (L7) a settlement line. Opaque. */
typedef struct xd_geometry xd_geometry;

/** Build from [geometry]; reads and checks the table when one is named
 * (two columns x, z_E; units from a "# units: m mm" header, else m m;
 * strictly increasing x).
 * @param g the resolved [geometry] section
 * @param case_file the case's name for messages
 * @param out the new geometry (xd_geometry_destroy)
 * @param err set on failure
 * @return XD_OK, XD_ERR_INPUT (the table cannot be read or is bad, naming
 *         the case and the table) or XD_ERR_NOMEM */
XD_API int xd_geometry_create(const xd_geometry_params *g,
                              const char *case_file, xd_geometry **out,
                              xd_error *err);
/** The same with the table's content given (table_len bytes of the file
 * g->table names, e.g. embedded in an output file): no file is read.
 * @param g the resolved [geometry] section
 * @param case_file the case's name for messages
 * @param table_text the table file's bytes, or NULL: as xd_geometry_create
 * @param table_len their number
 * @param out the new geometry (xd_geometry_destroy)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_geometry_create_text(const xd_geometry_params *g,
                                   const char *case_file,
                                   const char *table_text, size_t table_len,
                                   xd_geometry **out, xd_error *err);
/** The measured table's bytes as read.
 * @param g the geometry
 * @param len set to their number
 * @return the bytes (owned by g), or NULL when there is no table */
XD_API const char *xd_geometry_table_text(const xd_geometry *g, size_t *len);
/** Free a geometry and set *g to NULL (NULL and *g NULL allowed).
 * @param g the handle (*g is freed) */
XD_API void xd_geometry_destroy(xd_geometry **g);

/** Set the load-cycle count n that sets the wear depth, G3: zhat_EW = f_EW n.
 * @param g the geometry
 * @param n load cycles */
XD_API void xd_geometry_set_cycles(xd_geometry *g, double n);
/** @param g the geometry
 * @return the load-cycle count of the wear depth (xd_geometry_set_cycles) */
XD_API double xd_geometry_cycles(const xd_geometry *g);

/** L7: add a settlement line to the wheel's path, interpolated by a
 * natural cubic spline.
 * @param g the geometry
 * @param n nodal values (0 removes the line)
 * @param x their positions, increasing (m; the beam's nodes,
 *          xd_beam_nodes)
 * @param s the settlement (m, downward)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_geometry_set_settlement(xd_geometry *g, size_t n, const double *x,
                                      const double *s, xd_error *err);

/** z_E(x) = design dip (31, G1) + wear bump (32, G2) + table (G4)
 * (+ the settlement line, L7).
 * @param g the geometry
 * @param x position (m)
 * @return z_E (m, downward) */
XD_API double xd_geometry_eval(const xd_geometry *g, double x);

/** z_E and its x-derivatives at x (one-sided from the right at the kink).
 * @param g the geometry
 * @param x position (m)
 * @param z z_E (m)
 * @param dz dz_E/dx (-)
 * @param d2z d^2 z_E/dx^2 (1/m) */
XD_API void xd_geometry_eval_d(const xd_geometry *g, double x, double *z,
                               double *dz, double *d2z);

/** The same with the side of the nose kink chosen.
 * @param g the geometry
 * @param x position (m)
 * @param side < 0: the left limit of the slope at x = x_ED exactly; >= 0:
 *        the right limit
 * @param z z_E (m)
 * @param dz dz_E/dx (-)
 * @param d2z d^2 z_E/dx^2 (1/m) */
XD_API void xd_geometry_eval_side(const xd_geometry *g, double x, int side,
                                  double *z, double *dz, double *d2z);

/** Whether the geometry has the sharp kink of G1 (dip_depth > 0 and no
 * nose smoothing): a known event for adaptive solvers.
 * @param g the geometry
 * @param x_kink where (m)
 * @param slope_jump the jump of the slope of z_E there (right minus left, -)
 * @return 1 with a kink, else 0 */
XD_API int xd_geometry_kink(const xd_geometry *g, double *x_kink,
                            double *slope_jump);

/** The design dip alone (G1), for tests and output.
 * @param g the [geometry] section
 * @param x position (m)
 * @return its z_E part (m) */
XD_API double xd_geometry_design_dip(const xd_geometry_params *g,
                                     double x);
/** The wear bump alone (G2), for tests and output.
 * @param g the [geometry] section
 * @param zhat_EW the wear depth (m)
 * @param x position (m)
 * @return its z_E part (m) */
XD_API double xd_geometry_wear(const xd_geometry_params *g, double zhat_EW,
                               double x);

#ifdef __cplusplus
}
#endif
#endif
