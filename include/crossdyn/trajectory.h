/** @file
 * @brief crossdyn: the wheel trajectory z_W(x) from an axle-box acceleration
 * record by band-limited double integration (issue #9; the published
 * axle-box methods, docs/trajectory.md):
 *
 *   linear detrend, Tukey taper, decimation to a working rate fs_work of
 *   16..32 f_hi (zero-phase anti-alias FIR), zero-phase Butterworth
 *   band-pass, integrate, band-pass, integrate, band-pass, cubic spline
 *   onto a uniform x grid over the part of the record away from its ends.
 *
 * The band is given in wavelengths and converted with the record's mean
 * speed v_mean = (x_last - x_first) / (t_last - t_first):
 * f_lo = v_mean / lambda_max, f_hi = v_mean / lambda_min. */
#ifndef CROSSDYN_TRAJECTORY_H
#define CROSSDYN_TRAJECTORY_H

#include "crossdyn/export.h"

#include <stddef.h>

#include "crossdyn/error.h"
#include "crossdyn/measure.h"
#include "crossdyn/params.h"

#ifdef __cplusplus
extern "C" {
#endif

struct xd_trajectory_filters; /**< the designed filters (private) */

/** Physical magnitude limits of a trajectory (docs/campaign.md): |z| <= 1
 * m (a wheel's vertical path over a crossing, dips and settlement included,
 * is of millimetres to centimetres), |x| <= 1e5 m, tonnage <= 1e13 kg
 * (10 000 Mt, centuries of the heaviest traffic). xd_trajectory_compute
 * refuses to make a z beyond its limit (XD_ERR_SOLVER), a campaign to read
 * one (XD_ERR_INPUT). */
#define XD_TRAJECTORY_MAX_Z 1.0
#define XD_TRAJECTORY_MAX_X 1e5
#define XD_TRAJECTORY_MAX_TONNAGE 1e13

/** A trajectory and the band it was made with (its attributes). */
typedef struct {
  size_t n; /**< points of x and z */
  /** @{ m, x = k dx (integer k); z positive downward like z_U */
  double *x, *z;
  /** @} */
  /** @{ Hz, m/s: the band as used (f_lo, f_hi), the mean speed and the
   * working sample rate after decimation */
  double f_lo, f_hi, v_mean, fs_work;
  /** @} */
  /** @{ m: the band as wavelengths */
  double lambda_min, lambda_max;
  /** @} */
  long order;                         /**< Butterworth order of each half */
  double taper;                       /**< Tukey fraction at each end */
  /** @{ m: the part of the record kept */
  double x_first_valid, x_last_valid;
  /** @} */
  /** further attributes */
  double dx;            /**< m, the grid spacing */
  double fs;            /**< Hz, the record's rate */
  size_t decimation;    /**< M: fs_work = fs / M */
  double settle_length; /**< m dropped beyond each taper (2 lambda_max) */
  double deviation;     /**< max | |H| - |H_ideal| | of one band-pass (-) */
  double antialias_ripple; /**< max | |H_aa| - 1 | for f <= f_hi (-) */
  char kept[XD_NAME_MAX];  /**< one sentence: which part of the record is kept */
  struct xd_trajectory_filters *filters; /**< for xd_trajectory_response */
} xd_trajectory;

/** The trajectory of record r with the band and grid of p.
 * @param r the record (checked)
 * @param p the [trajectory] section
 * @param out the new trajectory (xd_trajectory_destroy)
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT (naming r->source and the [trajectory]
 * key) when lambda_min >= lambda_max, when f_hi reaches the Nyquist
 * frequency of the record, or when the record is too short: shorter than
 * 2 lambda_max (2 periods of f_lo), or nothing left beyond its tapers and a
 * settling length of 2 lambda_max at each end (so it must cover more than
 * 4 lambda_max / (1 - 2 taper)); another XD_ERR_* code otherwise */
XD_API int xd_trajectory_compute(const xd_record *r,
                                 const xd_trajectory_params *p,
                                 xd_trajectory **out, xd_error *err);
/** Free a trajectory and set *t to NULL (NULL and *t NULL allowed).
 * @param t the handle (*t is freed) */
XD_API void xd_trajectory_destroy(xd_trajectory **t);

/** The same band-pass as the chain applied to z[0..n-1] given on a uniform
 * x grid of spacing dx, treating x as time at speed v: for putting a
 * simulated trajectory through the band of a measured one. As in the
 * chain: decimation to 16..32 samples per lambda_min (zero-phase
 * anti-alias FIR), the band-pass three times forward and backward, then
 * the cubic spline back onto the n samples; no detrend, no taper. The
 * first and last 2 lambda_max carry the filters' edge transients (drop
 * them as xd_trajectory_compute does).
 * @param z n values on the grid
 * @param n their number
 * @param dx grid spacing (m)
 * @param p the band ([trajectory])
 * @param v speed (m/s) that turns x into time
 * @param out n filtered values; may equal z
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT when the band does not fit the grid
 *         (lambda_min < 2.5 dx, n dx < 2 lambda_max) or the
 *         single-precision design deviates from the ideal Butterworth by
 *         more than 1e-3 */
XD_API int xd_trajectory_bandpass_x(const double *z, size_t n, double dx,
                                    const xd_trajectory_params *p, double v,
                                    double *out, xd_error *err);

/** The designed magnitude response of the whole chain's band-pass:
 * |H_aa(f)| |H_bp(f)|^6 (the anti-alias FIR once, the band-pass three times
 * forward and backward), from the coefficients actually used.
 * @param t a trajectory of xd_trajectory_compute
 * @param f frequency (Hz)
 * @return the magnitude (-) */
XD_API double xd_trajectory_response(const xd_trajectory *t, double f);

#ifdef __cplusplus
}
#endif
#endif
