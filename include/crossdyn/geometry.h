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

typedef struct xd_geometry xd_geometry;

/** Build from [geometry]; reads and checks the table when one is named
 * (two columns x, z_E; units from a "# units: m mm" header, else m m;
 * strictly increasing x). case_file and section name the origin in
 * messages. */
XD_API int xd_geometry_create(const xd_geometry_params *g,
                              const char *case_file, xd_geometry **out,
                              xd_error *err);
/** The same with the table's content given (table_len bytes of the file
 * g->table names, e.g. embedded in an output file): no file is read.
 * table_text NULL: as xd_geometry_create. */
XD_API int xd_geometry_create_text(const xd_geometry_params *g,
                                   const char *case_file,
                                   const char *table_text, size_t table_len,
                                   xd_geometry **out, xd_error *err);
/** The measured table's bytes as read (NULL when there is none); owned by g. */
XD_API const char *xd_geometry_table_text(const xd_geometry *g, size_t *len);
XD_API void xd_geometry_destroy(xd_geometry **g);

/** Set the load-cycle count n that sets the wear depth, G3: zhat_EW = f_EW n. */
XD_API void xd_geometry_set_cycles(xd_geometry *g, double n);
XD_API double xd_geometry_cycles(const xd_geometry *g);

/** L7: add a settlement line (n nodal values at x = p dx, m, downward) to the
 * wheel's path, interpolated by a natural cubic spline; n = 0 removes it. */
XD_API int xd_geometry_set_settlement(xd_geometry *g, size_t n, double dx,
                                      const double *s, xd_error *err);

/** z_E(x) (m) = design dip (31, G1) + wear bump (32, G2) + table (G4). */
XD_API double xd_geometry_eval(const xd_geometry *g, double x);

/** z_E and its x-derivatives at x (one-sided from the right at the kink). */
XD_API void xd_geometry_eval_d(const xd_geometry *g, double x, double *z,
                               double *dz, double *d2z);

/** The same with the side of the nose kink chosen: side < 0 gives the left
 * limit of the slope at x = x_ED exactly, side >= 0 the right limit. */
XD_API void xd_geometry_eval_side(const xd_geometry *g, double x, int side,
                                  double *z, double *dz, double *d2z);

/** 1 when the geometry has the sharp kink of G1 (dip_depth > 0 and no nose
 * smoothing): a known event for adaptive solvers at x = *x_kink, where the
 * slope of z_E jumps by *slope_jump (right minus left, 1/1). */
XD_API int xd_geometry_kink(const xd_geometry *g, double *x_kink,
                            double *slope_jump);

/** Parts, for tests and output. */
XD_API double xd_geometry_design_dip(const xd_geometry_params *g,
                                     double x); /**< G1 */
XD_API double xd_geometry_wear(const xd_geometry_params *g, double zhat_EW,
                               double x); /**< G2 */

#ifdef __cplusplus
}
#endif
#endif
