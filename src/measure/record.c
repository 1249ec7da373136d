/* crossdyn: an axle-box acceleration record in memory, and its checks
 * (docs/measurements.md). Files: io/record_io.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/measure.h"

int xd_record_create(size_t n, int with_x, size_t n_v, xd_record **out,
                     xd_error *err) {
  *out = NULL;
  if (n_v != 0 && n_v != 1 && n_v != n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "record: %zu speed values for %zu samples; expected "
                        "0, 1 or %zu",
                        n_v, n, n);
  xd_record *r = xd_calloc(1, sizeof *r, err);
  if (!r) return XD_ERR_NOMEM;
  size_t total = 2 * n + (with_x ? n : 0) + n_v;
  r->t = xd_calloc(total, sizeof(double), err);
  if (!r->t) {
    free(r);
    return XD_ERR_NOMEM;
  }
  r->n = n;
  r->a = r->t + n;
  r->x = with_x ? r->a + n : NULL;
  r->v = n_v ? r->a + n + (with_x ? n : 0) : NULL;
  r->n_v = n_v;
  r->tonnage = NAN;
  r->nose_position = NAN;
  *out = r;
  return XD_OK;
}

void xd_record_destroy(xd_record **r) {
  if (!r || !*r) return;
  free((*r)->t);
  free(*r);
  *r = NULL;
}

static int bad_row(const xd_record *r, const char *dataset, size_t row,
                   const char *what, double value, xd_error *err) {
  return xd_error_set(err, XD_ERR_INPUT, "%s: %s, row %zu: %s (value %.9g)",
                      r->source[0] ? r->source : "record", dataset, row, what,
                      value);
}

static int check_time(const xd_record *r, xd_error *err) {
  if (r->n < 2)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /record/t: %zu samples; expected at least 2",
                        r->source, r->n);
  const double h = r->t[1] - r->t[0];
  for (size_t k = 0; k < r->n; ++k) {
    if (!isfinite(r->t[k]))
      return bad_row(r, "/record/t", k, "not a finite time", r->t[k], err);
    if (k > 0 && !(r->t[k] > r->t[k - 1]))
      return bad_row(r, "/record/t", k, "time does not increase", r->t[k],
                     err);
    if (k > 0 && fabs(r->t[k] - r->t[k - 1] - h) > 1e-6 * h)
      return bad_row(r, "/record/t", k,
                     "the step differs from the first step (a gap, or not "
                     "uniform)",
                     r->t[k] - r->t[k - 1], err);
  }
  return XD_OK;
}

/* The nose (root attribute nose_position, or [record] nose_position) lies
 * on the record: within its positions (from 0 by the speed without them). */
static int check_nose(const xd_record *r, xd_error *err) {
  if (isnan(r->nose_position)) return XD_OK; /* not given */
  double x0 = r->x ? r->x[0] : 0.0, x1 = r->x ? r->x[r->n - 1] : 0.0;
  for (size_t k = 1; !r->x && k < r->n; ++k)
    x1 += 0.5 * (xd_record_speed(r, k) + xd_record_speed(r, k - 1)) *
          (r->t[k] - r->t[k - 1]);
  if (isfinite(r->nose_position) && r->nose_position >= x0 &&
      r->nose_position <= x1)
    return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: nose_position = %g m ([record] nose_position or "
                      "the root attribute) is outside the record's positions "
                      "[%g m, %g m]",
                      r->source, r->nose_position, x0, x1);
}

int xd_record_check(const xd_record *r, xd_error *err) {
  XD_TRY(check_time(r, err));
  for (size_t k = 0; k < r->n; ++k)
    if (!isfinite(r->a[k]))
      return bad_row(r, "/record/acceleration", k, "not a finite value",
                     r->a[k], err);
  if (!r->x && !r->v)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: neither /record/position nor /record/speed: "
                        "expected one of them to place the samples along x",
                        r->source);
  for (size_t k = 0; r->x && k < r->n; ++k) {
    if (!isfinite(r->x[k]))
      return bad_row(r, "/record/position", k, "not a finite position",
                     r->x[k], err);
    if (k > 0 && !(r->x[k] > r->x[k - 1]))
      return bad_row(r, "/record/position", k,
                     "position does not increase (the wheel must move in "
                     "+x)",
                     r->x[k], err);
  }
  for (size_t k = 0; r->v && k < r->n_v; ++k)
    if (!isfinite(r->v[k]) || !(r->v[k] > 0.0))
      return bad_row(r, "/record/speed", k, "expected a finite speed > 0",
                     r->v[k], err);
  return check_nose(r, err);
}

static int beyond(const xd_record *r, const char *dataset, const double *v,
                  size_t n, double limit, const char *unit, xd_error *err) {
  char what[96];
  for (size_t k = 0; v && k < n; ++k)
    if (fabs(v[k]) > limit) {
      snprintf(what, sizeof what, "|value| above the limit of %g %s "
               "(docs/measurements.md)", limit, unit);
      return bad_row(r, dataset, k, what, v[k], err);
    }
  return XD_OK;
}

int xd_record_check_limits(const xd_record *r, xd_error *err) {
  XD_TRY(beyond(r, "/record/acceleration", r->a, r->n,
                XD_RECORD_MAX_ACCELERATION, "m/s^2", err));
  XD_TRY(beyond(r, "/record/position", r->x, r->n, XD_RECORD_MAX_POSITION,
                "m", err));
  return beyond(r, "/record/speed", r->v, r->n_v, XD_RECORD_MAX_SPEED, "m/s",
                err);
}

double xd_record_speed(const xd_record *r, size_t k) {
  if (r->v) return r->n_v == 1 ? r->v[0] : r->v[k];
  size_t lo = k > 0 ? k - 1 : 0, hi = k + 1 < r->n ? k + 1 : r->n - 1;
  return (r->x[hi] - r->x[lo]) / (r->t[hi] - r->t[lo]);
}

void xd_record_positions(const xd_record *r, double *x) {
  if (r->x) {
    memcpy(x, r->x, r->n * sizeof *x);
    return;
  }
  x[0] = 0.0;
  for (size_t k = 1; k < r->n; ++k)
    x[k] = x[k - 1] + 0.5 * (xd_record_speed(r, k) + xd_record_speed(r, k - 1)) *
                          (r->t[k] - r->t[k - 1]);
}
