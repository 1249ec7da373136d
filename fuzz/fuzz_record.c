/* crossdyn fuzz target: the axle-box record reader, xd_record_read
 * (src/io/record_io.c, src/measure/record.c; format docs/measurements.md;
 * docs/fuzzing.md).
 *
 * Input: a CSV record as it is (the file's bytes), or, when the first byte
 * is 0x01, bytes that decide the structure of a small HDF5 record that the
 * target writes with the HDF5 API (as fuzz_restart does, never raw bytes
 * to libhdf5): /record as a group or not; for /record/t, acceleration,
 * position and speed their presence, type, rank (0-32), length, values
 * (uniform times, increasing positions, or NaN, +-inf, +-1e300, 0, -1, raw
 * bytes at one element or all) and their units attribute (as crossdyn
 * writes it, another unit, text from the input, or absent, empty, long,
 * fixed-length, an array, an integer); the acceleration's positive
 * attribute; the root attributes crossing, tonnage, date and nose_position
 * (a quantity, a bare number, NaN/inf, text from the input, or absent). A
 * used-up input reads as zero bytes, the well-formed choice: "\x01" alone
 * is a good 8-sample record. A CSV input holding HDF5's signature at an
 * offset HDF5 looks at is skipped, and with the known tag "empty" (see
 * xd_fuzz.h) one without data rows.
 *
 * The target aborts when
 *   - a failure is not XD_ERR_INPUT or XD_ERR_NOMEM, err.code differs, or
 *     err.msg is empty or spans several lines; or a record is left;
 *   - an accepted record fails xd_record_check, has fewer than 2 samples, a
 *     sample rate that is not finite and positive, a tonnage that is neither
 *     finite nor NaN (not given), a speed (xd_record_speed) or position
 *     (xd_record_positions) that is not finite (tag "nonfinite"), or a text
 *     attribute not terminated;
 *   - an HDF5 object is still open afterwards.
 * The udunits2 database is read once per process (xd_fuzz_units.c); HDF5's
 * writes into the reader's memory are checked (xd_fuzz_h5.c). */
#include <hdf5.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crossdyn/measure.h"
#include "xd_fuzz.h"
#include "xd_fuzz_h5.h"

#define TARGET "fuzz_record"

static void fail(const char *tag, const char *what, const char *detail) {
  xd_fuzz_fail(TARGET, tag, what, detail);
}

/* ---- an HDF5 record from the fuzz bytes ---------------------------------- */

typedef enum {
  CH_GOOD,   /* rank 1, n doubles, as docs/measurements.md says */
  CH_ABSENT, /* none */
  CH_RANK,   /* rank 0-32, small extents */
  CH_ROWS,   /* rank 1, another length (0-9) */
  CH_INT,    /* 32-bit integers */
  CH_STRING, /* fixed-length strings */
  CH_GROUP,  /* a group of that name */
  CH_N
} channel_shape;

static double special(unsigned which, double raw) {
  switch (which % 8) {
  case 0:
    return NAN;
  case 1:
    return INFINITY;
  case 2:
    return -INFINITY;
  case 3:
    return 1e300;
  case 4:
    return -1e300;
  case 5:
    return 0.0;
  case 6:
    return -1.0;
  default:
    return raw;
  }
}

static double take_raw(xd_fuzz_bytes *b) {
  uint64_t u = 0;
  for (int i = 0; i < 8; ++i)
    u = u << 8 | xd_fuzz_take(b);
  double v;
  memcpy(&v, &u, sizeof v);
  return v;
}

/* Units other than the SI one, a channel's second byte picks one. */
static const char *const other_units[][4] = {
    {"ms", "min", "m", "1"},          /* t */
    {"g", "mm/s^2", "m/s", "N"},      /* acceleration */
    {"mm", "km", "s", "m^2"},         /* position */
    {"km/h", "mm/s", "m/s^2", "rad"}, /* speed */
};

/* /record/<name>: channel c (0 t, 1 acceleration, 2 position, 3 speed) of
 * n samples. */
static void write_channel(hid_t g, int c, size_t n, xd_fuzz_bytes *b) {
  static const char *const names[] = {"t", "acceleration", "position", "speed"};
  static const char *const si[] = {"s", "m/s^2", "m", "m/s"};
  unsigned v = xd_fuzz_take(b);
  channel_shape sh =
      v < 128 ? CH_GOOD : (channel_shape)(1 + (v - 128) % (CH_N - 1));
  if (sh == CH_ABSENT) return;
  if (sh == CH_GROUP) {
    hid_t gg = H5Gcreate2(g, names[c], H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (gg >= 0) H5Gclose(gg);
    return;
  }
  int rank = 1;
  hsize_t dims[H5S_MAX_RANK];
  dims[0] = n;
  if (sh == CH_ROWS) dims[0] = xd_fuzz_take(b) % 10;
  if (sh == CH_RANK) {
    rank = (int)(xd_fuzz_take(b) % (H5S_MAX_RANK + 1));
    for (int i = 0; i < rank; ++i)
      dims[i] = i < 2 ? xd_fuzz_take(b) % 4 : 1;
  }
  size_t count = 1;
  for (int i = 0; i < rank; ++i)
    count *= (size_t)dims[i];
  /* values: plausible, one special element, or all special */
  unsigned kind = xd_fuzz_take(b), which = 0, at = 0;
  double raw = 0.0;
  if (kind >= 160) {
    which = xd_fuzz_take(b), at = xd_fuzz_take(b);
    if (which % 8 == 7) raw = take_raw(b);
  }
  double *x = calloc(count ? count : 1, sizeof *x);
  for (size_t i = 0; x && i < count; ++i) {
    double k = (double)i;
    x[i] = c == 0   ? 5e-4 * k
           : c == 1 ? 0.2 * sin(k)
           : c == 2 ? 5.0 + 0.014 * k
                    : 28.0;
    if (kind >= 224 || (kind >= 160 && i == at % count))
      x[i] = special(which, raw);
  }
  hid_t sp = rank ? H5Screate_simple(rank, dims, NULL) : H5Screate(H5S_SCALAR);
  hid_t type = H5T_NATIVE_DOUBLE;
  if (sh == CH_INT) type = H5Tcopy(H5T_NATIVE_INT);
  if (sh == CH_STRING) type = H5Tcopy(H5T_C_S1), H5Tset_size(type, 8);
  void *buf = x;
  int *xi = NULL;
  if (sh == CH_INT && (xi = calloc(count ? count : 1, sizeof *xi)))
    for (size_t i = 0; i < count; ++i)
      xi[i] = isfinite(x[i]) && fabs(x[i]) < 2e9 ? (int)x[i] : -1;
  if (sh == CH_INT) buf = xi;
  if (sh == CH_STRING && x)
    for (size_t i = 0; i < count; ++i)
      memcpy((char *)x + 8 * i, "1.5e3\0\0\0", 8);
  hid_t ds =
      H5Dcreate2(g, names[c], type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds >= 0 && buf && count)
    H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  if (ds >= 0) {
    /* units: the SI one (a 0 byte), another, or another form */
    unsigned u = xd_fuzz_take(b);
    const char *unit = u < 128 ? si[c] : other_units[c][u % 4];
    xd_fuzz_write_text(ds, "units", 1, xd_fuzz_take_str_kind(b), unit, b, NULL);
    if (c == 1) { /* positive: absent (a 0 byte), "down", "up" or others */
      unsigned p = xd_fuzz_take(b);
      if (p >= 64)
        xd_fuzz_write_text(ds, "positive", 1, xd_fuzz_take_str_kind(b),
                           p < 160 ? "down" : "up", b, NULL);
    }
    H5Dclose(ds);
  }
  free(xi);
  free(x);
  if (type != H5T_NATIVE_DOUBLE) H5Tclose(type);
  H5Sclose(sp);
}

/* A root attribute that is a quantity: text (a 0 byte), a bare number, a
 * special number, or another form. */
static void write_quantity(hid_t f, const char *name, const char *text,
                           xd_fuzz_bytes *b) {
  unsigned v = xd_fuzz_take(b);
  if (v < 128 || v >= 192) {
    xd_fuzz_write_text(f, name, 1,
                       v < 128 ? XD_ST_GOOD : xd_fuzz_take_str_kind(b), text, b,
                       NULL);
    return;
  }
  double x = v < 160 ? 17.0 : special(xd_fuzz_take(b), take_raw(b));
  hid_t sp = H5Screate(H5S_SCALAR);
  xd_fuzz_put(f, name, 1, H5T_NATIVE_DOUBLE, sp, &x);
  H5Sclose(sp);
}

static int write_record(const char *path, const uint8_t *data, size_t size) {
  xd_fuzz_bytes b = {data, size};
  size_t n = xd_fuzz_take(&b) % 16; /* samples: 8 for a 0 byte */
  if (n < 2) n = 8;
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) return -1;
  unsigned gv = xd_fuzz_take(&b);
  if (gv < 224) {
    hid_t g = H5Gcreate2(f, "record", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (int c = 0; c < 4; ++c)
      write_channel(g, c, c == 3 && xd_fuzz_take(&b) >= 128 ? 1 : n, &b);
    H5Gclose(g);
  } else if (gv >= 240) {
    hid_t sp = H5Screate(H5S_SCALAR);
    double z = 0.0;
    xd_fuzz_put(f, "record", 0, H5T_NATIVE_DOUBLE, sp, &z);
    H5Sclose(sp);
  }
  xd_fuzz_write_text(f, "crossing", 1, xd_fuzz_take_str_kind(&b), "W12", &b,
                     NULL);
  write_quantity(f, "tonnage", "12.4 Mt", &b);
  xd_fuzz_write_text(f, "date", 1, xd_fuzz_take_str_kind(&b), "2016-05-04", &b,
                     NULL);
  write_quantity(f, "nose_position", "17 m", &b);
  return H5Fclose(f) < 0 ? -1 : 0;
}

/* ---- a CSV record -------------------------------------------------------- */

/* HDF5 looks for its signature at 0, 512, 1024, 2048, ...: such a text
 * would go to libhdf5's parser, which this target keeps away from. */
static int has_hdf5_signature(const uint8_t *d, size_t n) {
  static const uint8_t sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  for (size_t off = 0; off + 8 <= n; off = off ? 2 * off : 512)
    if (memcmp(d + off, sig, 8) == 0) return 1;
  return 0;
}

/* Lines that are neither blank nor comments (the header and the rows), as
 * the reader counts them (roughly: its lines are at most 1023 bytes). */
static size_t csv_lines(const uint8_t *d, size_t n) {
  size_t count = 0;
  for (size_t i = 0; i < n;) {
    size_t e = i;
    while (e < n && d[e] != '\n')
      ++e;
    size_t k = i;
    while (k < e && (d[k] == ' ' || d[k] == '\t' || d[k] == '\r'))
      ++k;
    if (k < e && d[i] != '#') ++count;
    i = e + 1;
  }
  return count;
}

static int write_csv(const char *path, const uint8_t *data, size_t size) {
  FILE *f = fopen(path, "wb");
  if (!f) return -1;
  size_t w = fwrite(data, 1, size, f);
  return fclose(f) != 0 || w != size ? -1 : 0;
}

/* ---- the checks ---------------------------------------------------------- */

static void check_record(const xd_record *r) {
  xd_error err;
  xd_error_clear(&err);
  if (xd_record_check(r, &err) != XD_OK)
    fail(NULL, "an accepted record fails xd_record_check", err.msg);
  if (r->n < 2) fail(NULL, "an accepted record has fewer than 2 samples", NULL);
  char d[128];
  if (!(isfinite(r->fs) && r->fs > 0.0)) {
    snprintf(d, sizeof d, "fs = %g", r->fs);
    fail("nonfinite", "sample rate not finite and positive", d);
  }
  if (!isfinite(r->tonnage) && !isnan(r->tonnage)) {
    snprintf(d, sizeof d, "tonnage = %g", r->tonnage);
    fail("nonfinite", "tonnage neither finite nor unknown", d);
  }
  if (!memchr(r->crossing, '\0', sizeof r->crossing) ||
      !memchr(r->date, '\0', sizeof r->date) ||
      !memchr(r->source, '\0', sizeof r->source))
    fail(NULL, "a text attribute is not terminated", NULL);
  double *x = malloc(r->n * sizeof *x);
  if (!x) return;
  xd_record_positions(r, x);
  for (size_t k = 0; k < r->n; ++k) {
    double v = xd_record_speed(r, k);
    if (!isfinite(v) || !isfinite(x[k])) {
      snprintf(d, sizeof d, "sample %zu: speed %g, position %g", k, v, x[k]);
      fail("nonfinite", "speed or position not finite", d);
      break;
    }
  }
  free(x);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  xd_fuzz_h5_init();
  const char *path = xd_fuzz_tmp("record");
  unlink(path);
  if (size > 0 && data[0] == 0x01) {
    if (write_record(path, data + 1, size - 1) != 0)
      fail(NULL, "cannot write", path);
    xd_fuzz_h5_check_closed(TARGET, "after writing the file");
  } else {
    if (has_hdf5_signature(data, size)) return 0;
    /* a header without rows: a reported finding (tag "empty") */
    if (xd_fuzz_known("empty") && csv_lines(data, size) < 2) return 0;
    if (write_csv(path, data, size) != 0) fail(NULL, "cannot write", path);
  }
  xd_error err;
  xd_error_clear(&err);
  xd_record *r = NULL;
  int rc = xd_record_read(path, NULL, &r, &err);
  xd_fuzz_trace("record_read", rc, err.msg);
  if (rc != XD_OK) {
    xd_fuzz_check_failure(TARGET, "xd_record_read", rc, &err, 1);
    if (r) fail(NULL, "a failed read left a record", NULL);
  } else if (!r) {
    fail(NULL, "XD_OK without a record", NULL);
  } else {
    check_record(r);
  }
  xd_record_destroy(&r);
  xd_fuzz_h5_check_closed(TARGET, "after xd_record_read");
  return 0;
}
