/** @file
 * @brief crossdyn: vehicle-based measurements (the seed paper's section 4,
 * ESAH-F): an axle-box acceleration record, the wheel trajectory from it,
 * and the campaign of trajectories over a crossing's lifecycle.
 *
 * Data flow: record (measured, or made by the virtual sensor from a pass)
 * -> trajectory z_W(x) (band-limited double integration) -> campaign
 * (settlement growth over tonnage, beside the simulation). Record format:
 * docs/measurements.md. All values in SI inside. */
#ifndef CROSSDYN_MEASURE_H
#define CROSSDYN_MEASURE_H

#include "crossdyn/export.h"

#include <stddef.h>

#include "crossdyn/error.h"
#include "crossdyn/params.h"
#include "crossdyn/pass.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One passage of a measuring wheel over the crossing. */
typedef struct {
  size_t n;    /**< samples */
  double *t;   /**< s, strictly increasing and uniform */
  double *a;   /**< vertical axle-box acceleration (m/s^2), positive downward */
  double *x;   /**< position along the crossing's x (m), n values, or NULL */
  double *v;   /**< speed (m/s): n values (n_v = n), one (n_v = 1), or NULL */
  size_t n_v;  /**< entries of v: n, 1 or 0 */
  double fs;   /**< sample rate 1/(t[1] - t[0]) (Hz) */
  /** attributes */
  char crossing[XD_NAME_MAX]; /**< a name for the crossing ("" if none) */
  double tonnage;             /**< traffic load carried so far (kg; Mt = 1e9 kg) */
  char date[64];              /**< ISO 8601 ("" if unknown) */
  double nose_position;       /**< m in the record's x, or NAN when unknown */
  char source[XD_PATH_MAX];   /**< file it came from, for messages */
} xd_record;

/** An empty record with n samples (t, a allocated; x and v as asked).
 * @param n samples
 * @param with_x non-zero: allocate the position channel x
 * @param n_v 0, 1 or n: entries of the speed channel v
 * @param out the new record (xd_record_destroy)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_record_create(size_t n, int with_x, size_t n_v, xd_record **out,
                            xd_error *err);
/** Free a record and set *r to NULL (NULL and *r NULL allowed).
 * @param r the handle (*r is freed) */
XD_API void xd_record_destroy(xd_record **r);

/** Check a record as a reader would (t strictly increasing and uniform to
 * 1e-6 of its step, every value finite, position or speed present, speeds
 * > 0, positions increasing).
 * @param r the record
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT naming r->source, the dataset and the
 *         first bad row */
XD_API int xd_record_check(const xd_record *r, xd_error *err);

/** Physical magnitude limits of a record read from a file
 * (docs/measurements.md, "Bad records"): |acceleration| <= 1e4 m/s^2
 * (about 1000 g, beyond any axle-box accelerometer's range), |position| <=
 * 1e5 m, speed <= 200 m/s (720 km/h). */
#define XD_RECORD_MAX_ACCELERATION 1e4
#define XD_RECORD_MAX_POSITION 1e5
#define XD_RECORD_MAX_SPEED 200.0

/** Check a record's values against the XD_RECORD_MAX_* limits (a reader
 * does, after xd_record_check).
 * @param r the record
 * @param err set on failure
 * @return XD_OK, or XD_ERR_INPUT naming r->source, the dataset, the first
 *         row beyond its limit and the limit */
XD_API int xd_record_check_limits(const xd_record *r, xd_error *err);

/** The speed at sample k: the speed channel, else the position's
 * derivative (central differences).
 * @param r the record (checked)
 * @param k sample index (< r->n)
 * @return the speed (m/s) */
XD_API double xd_record_speed(const xd_record *r, size_t k);

/** The positions of all n samples: the position channel, else the
 * integral of the speed from x = 0 at the first sample (trapezoid).
 * @param r the record (checked)
 * @param x r->n positions (m) */
XD_API void xd_record_positions(const xd_record *r, double *x);

/** Where and when the pass that a sensor records ran. */
typedef struct {
  double dt;            /**< the pass's regular output interval (s) */
  double x_start;       /**< contact point at t = 0 (m) */
  double speed;         /**< m/s */
  double nose_position; /**< m, in the pass's x */
  double tonnage;       /**< kg carried before this pass */
  char crossing[XD_NAME_MAX]; /**< the crossing's name for the record */
} xd_sensor_frame;

/** The virtual sensor: the pass's wheel_acceleration (its samples on the
 * regular grid of interval fr->dt) at [sensor] sample_rate (taken as it is
 * when dt is 1/sample_rate, else resampled band-limited by liquid-dsp's
 * polyphase resampler), low-passed (anti_alias, causal Butterworth of
 * order 4), with gain (1 + scale_error), bias and seeded white noise; the
 * position channel is the odometer's x_start + (1 + speed_error) v t, and
 * the record's nose_position the nose in that channel.
 * @param p the pass (its series on a regular grid)
 * @param sp the [sensor] section
 * @param fr where and when the pass ran
 * @param out the new record (xd_record_destroy)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_sensor_record(const xd_pass *p, const xd_sensor_params *sp,
                            const xd_sensor_frame *fr, xd_record **out,
                            xd_error *err);

/** Read a record: HDF5 (/record/t, /record/acceleration, /record/position
 * or /record/speed, each with a units attribute; root attributes crossing,
 * tonnage, date, nose_position) or CSV (header "t [s], acceleration
 * [m/s^2], position [m]" or "..., speed [m/s]"), docs/measurements.md.
 * Values are converted to SI (udunits2; "g" is standard gravity), an
 * acceleration with the attribute positive = "up" is flipped; the given
 * attributes of overrides (may be NULL: [record] keys, NAN / "" = not
 * given) replace the file's. Then xd_record_check and
 * xd_record_check_limits.
 * @param path HDF5 or CSV file
 * @param overrides [record] attributes to use instead of the file's, or NULL
 * @param out the new record (xd_record_destroy)
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code: XD_ERR_INPUT for a bad or unreadable
 *         record, naming the file, the dataset or column and the first bad
 *         row */
XD_API int xd_record_read(const char *path, const xd_record_params *overrides,
                          xd_record **out, xd_error *err);

/** Write a record as HDF5 (PATH.partial, renamed on success), SI units,
 * positive downward.
 * @param path the file
 * @param r the record
 * @param command_line the command, for the history attribute
 * @param err set on failure
 * @return XD_OK or an XD_ERR_* code (err says why) */
XD_API int xd_record_write(const char *path, const xd_record *r,
                           const char *command_line, xd_error *err);

#ifdef __cplusplus
}
#endif
#endif
