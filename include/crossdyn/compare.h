/** @file
 * @brief crossdyn: comparing a pass with a reference (docs/compare.md).
 *
 * REF is a crossdyn output file (its /pass group); OTHER is another one or
 * a CSV table from another program (columns "name [unit]", read through
 * udunits2). Every quantity that both hold is compared on REF's axis (its
 * samples t, its contact positions x_contact or its nodes x) within the
 * overlap of the two axes, OTHER interpolated linearly onto it:
 *
 *   l2        sqrt(mean over the common samples of (OTHER - REF)^2)
 *   max       max over the common samples of |OTHER - REF|
 *   *_rel     the same divided by max |REF| over the common samples
 *   peak_rel  |peak OTHER - peak REF| / |peak REF|, a peak being the sample
 *             of largest |value| of each series on its own samples
 *   peak_pos  peak position of OTHER minus that of REF (s or m)
 *   lag       the shift s that maximises the cross-correlation of the two
 *             series, OTHER(a) ~ REF(a - s): positive when OTHER is late
 *             (s or m; sub-sample by a parabola through the peak)
 *
 * All values SI. */
#ifndef CROSSDYN_COMPARE_H
#define CROSSDYN_COMPARE_H

#include "crossdyn/export.h"

#include <stddef.h>
#include <stdio.h>

#include "crossdyn/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The norms of one quantity on its common axis. */
typedef struct {
  size_t n;                 /**< common samples */
  double lo, hi;            /**< the common axis range */
  double ref_max;           /**< max |REF| over the common samples */
  double l2, l2_rel, max, max_rel;
  double peak_ref, peak_other, peak_rel;
  double peak_pos_ref, peak_pos_other, peak_pos;
  double lag;               /**< NaN when not computable (flat series) */
  int resampled;            /**< the lag needed a uniform resampling */
} xd_compare_norms;

/** Norms of other against ref, both given on the common axis a (n >= 2,
 * strictly increasing); the peaks are taken on the native samples
 * (peak_* of ref: a_ref/v_ref, of other: a_oth/v_oth, each n_* samples,
 * only those within [a[0], a[n-1]]). XD_ERR_INPUT when n < 2. */
XD_API int xd_compare_norms_compute(const double *a, const double *ref,
                                    const double *other, size_t n,
                                    const double *a_ref, const double *v_ref,
                                    size_t n_ref, const double *a_oth,
                                    const double *v_oth, size_t n_oth,
                                    xd_compare_norms *out, xd_error *err);

/** The lag (in units of a) of other against ref on the axis a (n samples):
 * both minus the chord between their end values, resampled onto a uniform
 * grid of n points when a is not uniform (*resampled = 1), the
 * cross-correlation sum over |k| <= n/2 samples by FFT, the peak refined
 * by a parabola through its neighbours. NaN when both are flat. */
XD_API int xd_compare_lag(const double *a, const double *ref,
                          const double *other, size_t n, double *lag,
                          int *resampled, xd_error *err);

/** Linear interpolation of (xs, ys) (ns points, xs strictly increasing) at
 * the nq points xq, which must lie within [xs[0], xs[ns-1]]; NaN where a
 * neighbour is NaN. */
XD_API void xd_compare_interp(const double *xs, const double *ys, size_t ns,
                              const double *xq, size_t nq, double *out);

/* ---- the whole comparison of two files ---------------------------------- */

typedef struct xd_compare xd_compare;

typedef struct {
  double window_lo, window_hi; /**< envelopes: the x range (m); NaN: REF's
                                * [vehicle] x_start and x_end */
} xd_compare_options;

/** One compared quantity. */
typedef struct {
  char quantity[64];    /**< contact_force, contact_force_vs_x, z@15m, ... */
  char axis[16];        /**< t, x_contact or x */
  char units[16];       /**< SI unit of the quantity */
  char axis_units[8];   /**< s or m */
  char interp[160];     /**< the axis and the interpolation, in words */
  xd_compare_norms norms;
  const double *a, *ref, *other; /**< the n common samples */
} xd_compare_row;

/** Read REF (a crossdyn HDF5 file) and OTHER (HDF5 or CSV) and compare
 * every quantity both hold. Bad input: XD_ERR_INPUT naming the file and
 * the dataset or column (and the line of a CSV). */
XD_API int xd_compare_create(const char *ref_path, const char *other_path,
                             const xd_compare_options *opt, xd_compare **out,
                             xd_error *err);
XD_API void xd_compare_destroy(xd_compare **c);

XD_API size_t xd_compare_num_rows(const xd_compare *c);
XD_API const xd_compare_row *xd_compare_get_row(const xd_compare *c, size_t i);
/** Notes on what was not compared and why (one per line; "" when none). */
XD_API const char *xd_compare_notes(const xd_compare *c);

/** A tolerance "QUANTITY.NORM=VALUE" (NORM: l2, l2_rel, max, max_rel, peak,
 * peak_rel, peak_pos, lag; VALUE a number in SI or a quantity with a unit;
 * QUANTITY a compared row, or a probe's base name z, z_t, support_load for
 * all its probes). XD_ERR_INPUT for an unknown quantity or norm. */
XD_API int xd_compare_add_tolerance(xd_compare *c, const char *key_value,
                                    xd_error *err);
/** Print each exceeded tolerance as one line to f (may be NULL); returns
 * how many were exceeded (a NaN norm counts as exceeded). */
XD_API size_t xd_compare_check(const xd_compare *c, FILE *f);

/** The text table (stdout), the Markdown report and the HDF5 file (written
 * as PATH.partial and renamed on success). */
XD_API void xd_compare_print(const xd_compare *c, FILE *f);
XD_API int xd_compare_write_markdown(const xd_compare *c, const char *path,
                                     const char *command_line, xd_error *err);
XD_API int xd_compare_write_h5(const xd_compare *c, const char *path,
                               const char *command_line, xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
