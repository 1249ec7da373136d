/* crossdyn: vehicle-based measurements (the seed paper's section 4,
 * ESAH-F): an axle-box acceleration record, the wheel trajectory from it,
 * and the campaign of trajectories over a crossing's lifecycle.
 *
 * Data flow: record (measured, or made by the virtual sensor from a pass)
 * -> trajectory z_W(x) (band-limited double integration) -> campaign
 * (settlement growth over tonnage, beside the simulation). Record format:
 * docs/measurements.md. All values in SI inside. */
#ifndef CROSSDYN_MEASURE_H
#define CROSSDYN_MEASURE_H

#include <stddef.h>

#include "crossdyn/error.h"
#include "crossdyn/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One passage of a measuring wheel over the crossing. */
typedef struct {
  size_t n;    /* samples */
  double *t;   /* s, strictly increasing and uniform */
  double *a;   /* vertical axle-box acceleration (m/s^2), positive downward */
  double *x;   /* position along the crossing's x (m), n values, or NULL */
  double *v;   /* speed (m/s): n values (n_v = n), one (n_v = 1), or NULL */
  size_t n_v;
  double fs;   /* sample rate 1/(t[1] - t[0]) (Hz) */
  /* attributes */
  char crossing[XD_NAME_MAX]; /* a name for the crossing ("" if none) */
  double tonnage;             /* traffic load carried so far (kg; Mt = 1e9 kg) */
  char date[64];              /* ISO 8601 ("" if unknown) */
  double nose_position;       /* m in the record's x, or NAN when unknown */
  char source[XD_PATH_MAX];   /* file it came from, for messages */
} xd_record;

/* An empty record with n samples (t, a allocated; x and v as asked:
 * with_x != 0 allocates x, n_v = 0, 1 or n allocates v). */
int xd_record_create(size_t n, int with_x, size_t n_v, xd_record **out,
                     xd_error *err);
void xd_record_destroy(xd_record **r);

/* Check a record as a reader would (t strictly increasing and uniform to
 * 1e-6 of its step, every value finite, position or speed present, speeds
 * > 0, positions increasing); XD_ERR_INPUT naming r->source, the dataset
 * and the first bad row. */
int xd_record_check(const xd_record *r, xd_error *err);

/* The speed at sample k (m/s): the speed channel, else the position's
 * derivative (central differences). */
double xd_record_speed(const xd_record *r, size_t k);

/* The positions of all n samples into x (m): the position channel, else
 * the integral of the speed from x = 0 at the first sample (trapezoid). */
void xd_record_positions(const xd_record *r, double *x);

#ifdef __cplusplus
}
#endif
#endif
