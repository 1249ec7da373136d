/* crossdyn fuzz target: the trajectory reader of campaigns,
 * xd_campaign_input_read (src/io/campaign_io.c; layout docs/campaign.md,
 * docs/trajectory.md; docs/fuzzing.md).
 *
 * Structure-aware, as fuzz_restart: the fuzz bytes decide a small,
 * well-formed HDF5 file that the target writes with the HDF5 API (never
 * raw bytes to libhdf5): /trajectory as a group, a dataset or absent; each
 * of its numeric attributes (lambda_min, lambda_max, order, taper, dx,
 * v_mean, x_first_valid, x_last_valid) and the root's tonnage_kg and
 * nose_position as written, absent, a special value (NaN, +-inf, +-1e300,
 * 0, -1, raw bytes), an integer or a string; the text attributes filter,
 * crossing, date and record_sha256 in every form of xd_fuzz_write_text;
 * /trajectory/x and z present or not, of type double, int or string, of
 * rank 0-2, of their own lengths, with values uniform at dx (or jittered,
 * or special at one element or all, or beyond the documented limits). A
 * used-up input reads as zero bytes, the well-formed choice everywhere: the
 * empty input is a good 16-point trajectory.
 *
 * The target aborts when
 *   - a failure is not XD_ERR_INPUT or XD_ERR_NOMEM, err.code differs, or
 *     err.msg is empty or spans several lines;
 *   - an accepted trajectory has fewer than 3 points, x or z not finite or
 *     beyond XD_TRAJECTORY_MAX_X / MAX_Z, x not uniform at its dx, dx not
 *     positive, a non-finite or negative tonnage or one above its limit, a
 *     non-finite nose position or a text attribute not terminated;
 *   - xd_campaign_input_free leaves an array, or an HDF5 object is still
 *     open afterwards. */
#include <hdf5.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/campaign.h"
#include "crossdyn/trajectory.h"
#include "xd_fuzz.h"
#include "xd_fuzz_h5.h"

#define TARGET "fuzz_trajectory"

static void fail(const char *tag, const char *what, const char *detail) {
  xd_fuzz_fail(TARGET, tag, what, detail);
}

/* A special value for one of the choices 0..7. */
static double special(unsigned which, xd_fuzz_bytes *b) {
  static const double v[7] = {NAN, INFINITY, -INFINITY, 1e300, -1e300, 0.0,
                              -1.0};
  if (which < 7) return v[which];
  uint64_t u = 0;
  for (int i = 0; i < 8; ++i) u = u << 8 | xd_fuzz_take(b);
  double d;
  memcpy(&d, &u, sizeof d);
  return d;
}

/* A numeric attribute loc/name = good, or instead something else. */
static void put_number(hid_t loc, const char *name, double good,
                       xd_fuzz_bytes *b) {
  unsigned k = xd_fuzz_take(b);
  if (k < 160) {
    hid_t sp = H5Screate(H5S_SCALAR);
    xd_fuzz_put(loc, name, 1, H5T_NATIVE_DOUBLE, sp, &good);
    H5Sclose(sp);
    return;
  }
  if (k < 176) return; /* absent */
  if (k < 224) {
    double v = special(xd_fuzz_take(b) % 8, b);
    hid_t sp = H5Screate(H5S_SCALAR);
    xd_fuzz_put(loc, name, 1, H5T_NATIVE_DOUBLE, sp, &v);
    H5Sclose(sp);
    return;
  }
  if (k < 240) {
    int v = (int)xd_fuzz_take(b) - 64;
    hid_t sp = H5Screate(H5S_SCALAR);
    xd_fuzz_put(loc, name, 1, H5T_NATIVE_INT, sp, &v);
    H5Sclose(sp);
    return;
  }
  xd_fuzz_write_text(loc, name, 1, xd_fuzz_take_str_kind(b), "1.5", b, NULL);
}

/* /trajectory/x (which 0) or z (1): n values at spacing h from x0, or in
 * another shape, type or with special values. */
static void put_series(hid_t g, int which, size_t n, double x0, double h,
                       xd_fuzz_bytes *b) {
  const char *name = which ? "z" : "x";
  unsigned shape = xd_fuzz_take(b);
  if (shape >= 240) return; /* absent */
  if (shape >= 232) {
    hid_t s = H5Gcreate2(g, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (s >= 0) H5Gclose(s);
    return;
  }
  hsize_t dims[2] = {n, 1};
  int rank = 1;
  if (shape >= 200) rank = (int)(xd_fuzz_take(b) % 3);
  if (shape >= 216 && shape < 224) dims[0] = xd_fuzz_take(b) % 8;
  size_t count = rank == 0 ? 1 : rank == 1 ? (size_t)dims[0]
                                           : (size_t)(dims[0] * dims[1]);
  double *v = calloc(count ? count : 1, sizeof *v);
  if (!v) return;
  unsigned kind = xd_fuzz_take(b), at = xd_fuzz_take(b);
  double sv = kind >= 160 ? special(xd_fuzz_take(b) % 8, b) : 0.0;
  for (size_t i = 0; i < count; ++i) {
    v[i] = which ? 1e-4 * sin(0.3 * (double)i) : x0 + (double)i * h;
    if (kind >= 128 && kind < 160 && i == at % (count ? count : 1))
      v[i] += which ? 2.0 : 0.37 * h; /* beyond |z| <= 1 m, or x jittered */
    if ((kind >= 160 && kind < 224 && i == at % (count ? count : 1)) ||
        kind >= 224)
      v[i] = sv;
  }
  hid_t sp = rank ? H5Screate_simple(rank, dims, NULL) : H5Screate(H5S_SCALAR);
  if (shape >= 224 && shape < 228) { /* integers */
    int *iv = calloc(count ? count : 1, sizeof *iv);
    for (size_t i = 0; iv && i < count; ++i)
      iv[i] = isfinite(v[i]) && fabs(v[i]) < 2e9 ? (int)v[i] : -1;
    if (iv) xd_fuzz_put(g, name, 0, H5T_NATIVE_INT, sp, iv);
    free(iv);
  } else if (shape >= 228 && shape < 232) { /* fixed-length strings */
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 8);
    char *s = calloc(count ? count : 1, 8);
    for (size_t i = 0; s && i < count; ++i) memcpy(s + 8 * i, "1.5e-3\0", 8);
    if (s) xd_fuzz_put(g, name, 0, t, sp, s);
    free(s);
    H5Tclose(t);
  } else {
    xd_fuzz_put(g, name, 0, H5T_NATIVE_DOUBLE, sp, v);
  }
  H5Sclose(sp);
  free(v);
}

static int write_file(const char *path, const uint8_t *data, size_t size) {
  xd_fuzz_bytes b = {data, size};
  const size_t n = 16 + xd_fuzz_take(&b) % 48;
  const double h = 0.01 * (1.0 + xd_fuzz_take(&b) % 4), x0 = 10.0;
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) return -1;
  unsigned gk = xd_fuzz_take(&b);
  hid_t g = -1;
  if (gk < 232) {
    g = H5Gcreate2(f, "trajectory", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  } else if (gk < 244) { /* a dataset of that name */
    double z = 0.0;
    hid_t sp = H5Screate(H5S_SCALAR);
    xd_fuzz_put(f, "trajectory", 0, H5T_NATIVE_DOUBLE, sp, &z);
    H5Sclose(sp);
  }
  if (g >= 0) {
    const char *names[8] = {"lambda_min", "lambda_max",    "order",
                            "taper",      "dx",            "v_mean",
                            "x_first_valid", "x_last_valid"};
    const double good[8] = {0.2, 3.0, 4.0, 0.05, h, 27.7,
                            x0, x0 + (double)(n - 1) * h};
    for (int i = 0; i < 8; ++i) put_number(g, names[i], good[i], &b);
    xd_fuzz_write_text(g, "filter", 1, xd_fuzz_take_str_kind(&b),
                       "Butterworth band-pass", &b, NULL);
    put_series(g, 0, n, x0, h, &b);
    put_series(g, 1, n, x0, h, &b);
    H5Gclose(g);
  }
  put_number(f, "tonnage_kg", 1.5e8, &b);
  put_number(f, "nose_position", x0 + 0.5 * (double)n * h, &b);
  const char *text[3] = {"crossing", "date", "record_sha256"};
  const char *good_text[3] = {"paper-consistent", "2016-01-01",
                              "0123456789abcdef0123456789abcdef0123456789ab"
                              "cdef0123456789abcdef"};
  for (int i = 0; i < 3; ++i)
    xd_fuzz_write_text(f, text[i], 1, xd_fuzz_take_str_kind(&b), good_text[i],
                       &b, NULL);
  return H5Fclose(f) < 0 ? -1 : 0;
}

static void check_accepted(const xd_campaign_input *in) {
  char d[160];
  if (in->n < 3 || !in->x || !in->z) {
    snprintf(d, sizeof d, "n = %zu", in->n);
    fail(NULL, "accepted a trajectory of fewer than 3 points", d);
  }
  if (!(in->band.dx > 0.0) || !isfinite(in->band.dx))
    fail(NULL, "accepted a dx that is not positive and finite", NULL);
  for (size_t i = 0; i < in->n; ++i) {
    if (!isfinite(in->x[i]) || !isfinite(in->z[i]) ||
        fabs(in->x[i]) > XD_TRAJECTORY_MAX_X ||
        fabs(in->z[i]) > XD_TRAJECTORY_MAX_Z) {
      snprintf(d, sizeof d, "row %zu: x %g, z %g", i, in->x[i], in->z[i]);
      fail("nonfinite", "accepted x or z not finite or beyond its limit", d);
    }
    if (i && fabs(in->x[i] - in->x[i - 1] - in->band.dx) > 1e-6 * in->band.dx) {
      snprintf(d, sizeof d, "row %zu: step %g, dx %g", i,
               in->x[i] - in->x[i - 1], in->band.dx);
      fail(NULL, "accepted x not uniform at its dx", d);
    }
  }
  if (!(in->tonnage >= 0.0 && in->tonnage <= XD_TRAJECTORY_MAX_TONNAGE)) {
    snprintf(d, sizeof d, "tonnage %g kg", in->tonnage);
    fail("nonfinite", "accepted a tonnage outside [0, its limit]", d);
  }
  if (!isfinite(in->nose_position))
    fail("nonfinite", "accepted a non-finite nose position", NULL);
  if (!memchr(in->crossing, '\0', sizeof in->crossing) ||
      !memchr(in->date, '\0', sizeof in->date) ||
      !memchr(in->record_sha256, '\0', sizeof in->record_sha256) ||
      !memchr(in->filter, '\0', sizeof in->filter))
    fail(NULL, "a text attribute is not terminated", NULL);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  xd_fuzz_h5_init();
  const char *path = xd_fuzz_tmp("trajectory.h5");
  if (write_file(path, data, size) != 0) fail(NULL, "cannot write", path);
  xd_fuzz_h5_check_closed(TARGET, "after writing the file");
  xd_campaign_input in;
  memset(&in, 0xa5, sizeof in); /* the reader must set every member */
  xd_error err;
  xd_error_clear(&err);
  int rc = xd_campaign_input_read(path, &in, &err);
  xd_fuzz_trace("campaign_input_read", rc, err.msg);
  if (rc != XD_OK)
    xd_fuzz_check_failure(TARGET, "xd_campaign_input_read", rc, &err, 1);
  else
    check_accepted(&in);
  xd_campaign_input_free(&in);
  if (in.x || in.z) fail(NULL, "xd_campaign_input_free left arrays", NULL);
  xd_fuzz_h5_check_closed(TARGET, "after xd_campaign_input_read");
  return 0;
}
