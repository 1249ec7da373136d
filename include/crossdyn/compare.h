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
  /** @{ the common axis range */
  double lo, hi;
  /** @} */
  double ref_max;           /**< max |REF| over the common samples */
  /** @{ l2, max and their *_rel (see the file's description) */
  double l2, l2_rel, max, max_rel;
  /** @} */
  /** @{ the peak value of REF, of OTHER, and peak_rel */
  double peak_ref, peak_other, peak_rel;
  /** @} */
  /** @{ the peak position of REF, of OTHER (s or m), and peak_pos */
  double peak_pos_ref, peak_pos_other, peak_pos;
  /** @} */
  double lag;               /**< NaN when not computable (flat series) */
  int resampled;            /**< the lag needed a uniform resampling */
} xd_compare_norms;

/** Norms of other against ref, both given on the common axis a (n >= 2,
 * strictly increasing); the peaks are taken on the native samples
 * (peak_* of ref: a_ref/v_ref, of other: a_oth/v_oth, each n_* samples,
 * only those within [a[0], a[n-1]]).
 * @param a the common axis (n values)
 * @param ref REF on a
 * @param other OTHER on a
 * @param n common samples (>= 2)
 * @param a_ref REF's native axis
 * @param v_ref REF's native values
 * @param n_ref their number
 * @param a_oth OTHER's native axis
 * @param v_oth OTHER's native values
 * @param n_oth their number
 * @param out the norms
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT when n < 2; XD_ERR_NOMEM */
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
 * by a parabola through its neighbours.
 * @param a the axis (n values, strictly increasing)
 * @param ref REF on a
 * @param other OTHER on a
 * @param n samples
 * @param lag the lag (units of a); NaN when both are flat
 * @param resampled set to 1 when a was not uniform, else 0
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_compare_lag(const double *a, const double *ref,
                          const double *other, size_t n, double *lag,
                          int *resampled, xd_error *err);

/** Linear interpolation of (xs, ys) (ns points, xs strictly increasing) at
 * the nq points xq, which must lie within [xs[0], xs[ns-1]].
 * @param xs abscissae (strictly increasing)
 * @param ys values
 * @param ns their number
 * @param xq query points
 * @param nq their number
 * @param out nq values; NaN where a neighbour is NaN */
XD_API void xd_compare_interp(const double *xs, const double *ys, size_t ns,
                              const double *xq, size_t nq, double *out);

/* ---- the whole comparison of two files ---------------------------------- */

/** A comparison of two files: its rows, notes and tolerances. Opaque. */
typedef struct xd_compare xd_compare;

/** Options of xd_compare_create. */
typedef struct {
  /** @{ envelopes: the x range (m); NaN: REF's [vehicle] x_start and
   * x_end */
  double window_lo, window_hi;
  /** @} */
} xd_compare_options;

/** One compared quantity. */
typedef struct {
  char quantity[64];    /**< contact_force, contact_force_vs_x, z@15m, ... */
  char axis[16];        /**< t, x_contact or x */
  char units[16];       /**< SI unit of the quantity */
  char axis_units[8];   /**< s or m */
  char interp[160];     /**< the axis and the interpolation, in words */
  xd_compare_norms norms; /**< the norms */
  /** @{ the n common samples: axis, REF, OTHER */
  const double *a, *ref, *other;
  /** @} */
} xd_compare_row;

/** Read REF (a crossdyn HDF5 file) and OTHER (HDF5 or CSV) and compare
 * every quantity both hold.
 * @param ref_path REF
 * @param other_path OTHER
 * @param opt options (NULL: the defaults)
 * @param out the new comparison (xd_compare_destroy)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT naming the file and the dataset or column
 *         (and the line of a CSV); another XD_ERR_* code otherwise */
XD_API int xd_compare_create(const char *ref_path, const char *other_path,
                             const xd_compare_options *opt, xd_compare **out,
                             xd_error *err);
/** Free a comparison and set *c to NULL (NULL and *c NULL allowed).
 * @param c the handle (*c is freed) */
XD_API void xd_compare_destroy(xd_compare **c);

/** @param c the comparison @return the number of compared quantities */
XD_API size_t xd_compare_num_rows(const xd_compare *c);
/** @param c the comparison @param i row index (< xd_compare_num_rows)
 * @return the row (owned by c) */
XD_API const xd_compare_row *xd_compare_get_row(const xd_compare *c, size_t i);
/** Notes on what was not compared and why.
 * @param c the comparison
 * @return one note per line; "" when none (owned by c) */
XD_API const char *xd_compare_notes(const xd_compare *c);

/** A tolerance "QUANTITY.NORM=VALUE" (NORM: l2, l2_rel, max, max_rel, peak,
 * peak_rel, peak_pos, lag; VALUE a number in SI or a quantity with a unit;
 * QUANTITY a compared row, or a probe's base name z, z_t, support_load for
 * all its probes).
 * @param c the comparison
 * @param key_value "QUANTITY.NORM=VALUE"
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT for an unknown quantity or norm or a bad
 *         value */
XD_API int xd_compare_add_tolerance(xd_compare *c, const char *key_value,
                                    xd_error *err);
/** Check the tolerances.
 * @param c the comparison
 * @param f each exceeded tolerance is printed as one line here (may be
 *        NULL)
 * @return how many were exceeded (a NaN norm counts as exceeded) */
XD_API size_t xd_compare_check(const xd_compare *c, FILE *f);

/** Print the text table (what `crossdyn compare` shows on stdout).
 * @param c the comparison
 * @param f the stream */
XD_API void xd_compare_print(const xd_compare *c, FILE *f);
/** Write the Markdown report (PATH.partial, renamed on success).
 * @param c the comparison
 * @param path the file
 * @param command_line the command, quoted in the report
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_compare_write_markdown(const xd_compare *c, const char *path,
                                     const char *command_line, xd_error *err);
/** Write the HDF5 file /compare (PATH.partial, renamed on success;
 * docs/compare.md).
 * @param c the comparison
 * @param path the file
 * @param command_line the command, for the history attribute
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_compare_write_h5(const xd_compare *c, const char *path,
                               const char *command_line, xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
