/* Tests of the record format (io/record_io.c, docs/measurements.md): a
 * written record reads back bit for bit; units (mm/s^2, g, ms, mm, km/h)
 * and positive = "up" convert to SI by hand-computed factors; every class
 * of bad record is refused naming the file, the dataset or column and the
 * first bad row. The sensor's noise, bias, gain and odometer error against
 * their definitions. */
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/measure.h"
#include "xd_test_util.h"

#define TMP XD_TEST_TMPDIR

static xd_record *make(size_t n, int with_x, size_t n_v) {
  xd_record *r = NULL;
  assert_int_equal(xd_record_create(n, with_x, n_v, &r, NULL), XD_OK);
  for (size_t k = 0; k < n; ++k) {
    r->t[k] = 0.25 + 5e-5 * (double)k;
    r->a[k] = 3.0 * sin(0.01 * (double)k);
    if (with_x) r->x[k] = 5.0 + 27.5 * r->t[k];
  }
  for (size_t k = 0; k < n_v; ++k) r->v[k] = 27.5;
  r->tonnage = 12.4e9;
  /* the nose on the record (x from 11.875 m; 0 m by the speed alone) */
  r->nose_position = with_x ? 12.0 : 0.5;
  snprintf(r->crossing, sizeof r->crossing, "W12");
  snprintf(r->date, sizeof r->date, "2016-05-04");
  snprintf(r->source, sizeof r->source, "test");
  return r;
}

static void test_roundtrip(void **state) {
  (void)state;
  xd_record *r = make(500, 1, 0), *b = NULL;
  xd_error err;
  xd_error_clear(&err);
  const char *path = TMP "/rec-roundtrip.h5";
  assert_int_equal(xd_record_write(path, r, "test", &err), XD_OK);
  if (xd_record_read(path, NULL, &b, &err) != XD_OK) fail_msg("%s", err.msg);
  assert_int_equal(b->n, r->n);
  for (size_t k = 0; k < r->n; ++k) {
    assert_true(b->t[k] == r->t[k]);
    assert_true(b->a[k] == r->a[k]);
    assert_true(b->x[k] == r->x[k]);
  }
  assert_null(b->v);
  XD_ASSERT_REL(b->tonnage, 12.4e9, 1e-12);
  XD_ASSERT_REL(b->nose_position, 12.0, 1e-15);
  assert_string_equal(b->crossing, "W12");
  assert_string_equal(b->date, "2016-05-04");
  XD_ASSERT_REL(b->fs, 2e4, 1e-9);
  /* [record] keys given on the command line replace the file's */
  xd_record_params o = {"", NAN, "", NAN};
  snprintf(o.date, sizeof o.date, "2017-01-01");
  o.tonnage = 27.2e9;
  xd_record_destroy(&b);
  assert_int_equal(xd_record_read(path, &o, &b, &err), XD_OK);
  assert_string_equal(b->date, "2017-01-01");
  XD_ASSERT_REL(b->tonnage, 27.2e9, 1e-12);
  xd_record_destroy(&b);
  xd_record_destroy(&r);
}

/* A /record written by "another system": its own units and sign. */
static void write_foreign(const char *path, const char *a_units,
                          const char *positive, const char *t_units,
                          const char *x_units, double a_scale, double t_scale,
                          double x_scale) {
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t g = H5Gcreate2(f, "record", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const char *names[3] = {"t", "acceleration", "position"};
  const char *units[3] = {t_units, a_units, x_units};
  double v[3][100];
  for (int k = 0; k < 100; ++k) {
    v[0][k] = (0.001 * k) * t_scale;
    v[1][k] = (1.0 + 0.1 * k) * a_scale;
    v[2][k] = (3.0 + 0.02 * k) * x_scale;
  }
  hsize_t n = 100;
  hid_t sp = H5Screate_simple(1, &n, NULL);
  hid_t st = H5Tcopy(H5T_C_S1);
  H5Tset_size(st, H5T_VARIABLE);
  hid_t s1 = H5Screate(H5S_SCALAR);
  for (int c = 0; c < 3; ++c) {
    hid_t d = H5Dcreate2(g, names[c], H5T_IEEE_F64LE, sp, H5P_DEFAULT,
                         H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v[c]);
    hid_t a = H5Acreate2(d, "units", st, s1, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, st, &units[c]);
    H5Aclose(a);
    if (c == 1 && positive) {
      a = H5Acreate2(d, "positive", st, s1, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(a, st, &positive);
      H5Aclose(a);
    }
    H5Dclose(d);
  }
  const char *ton = "3.5 Mt";
  hid_t a = H5Acreate2(f, "tonnage", st, s1, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, st, &ton);
  H5Aclose(a);
  H5Sclose(s1), H5Tclose(st), H5Sclose(sp), H5Gclose(g), H5Fclose(f);
}

static void test_units_and_sign(void **state) {
  (void)state;
  xd_error err;
  xd_error_clear(&err);
  xd_record *r = NULL;
  const char *path = TMP "/rec-foreign.h5";
  /* g (standard gravity 9.80665 m/s^2), positive up, ms, mm */
  write_foreign(path, "g", "up", "ms", "mm", 1.0 / 9.80665, 1e3, 1e3);
  if (xd_record_read(path, NULL, &r, &err) != XD_OK) fail_msg("%s", err.msg);
  for (size_t k = 0; k < 100; ++k) {
    XD_ASSERT_REL(r->a[k], -(1.0 + 0.1 * (double)k), 1e-12);
    XD_ASSERT_CLOSE(r->t[k], 0.001 * (double)k, 1e-15);
    XD_ASSERT_REL(r->x[k], 3.0 + 0.02 * (double)k, 1e-12);
  }
  XD_ASSERT_REL(r->tonnage, 3.5e9, 1e-12);
  xd_record_destroy(&r);
  write_foreign(path, "mm/s^2", NULL, "s", "m", 1e3, 1.0, 1.0);
  assert_int_equal(xd_record_read(path, NULL, &r, &err), XD_OK);
  XD_ASSERT_REL(r->a[7], 1.7, 1e-12);
  xd_record_destroy(&r);
  /* CSV with units in brackets, a speed column in km/h */
  const char *csv = TMP "/rec.csv";
  FILE *f = fopen(csv, "w");
  assert_non_null(f);
  fprintf(f, "# exported\nt [ms], acceleration [mm/s^2], speed [km/h]\n");
  for (int k = 0; k < 50; ++k) fprintf(f, "%d, %d, 99\n", k, 2 * k);
  fclose(f);
  assert_int_equal(xd_record_read(csv, NULL, &r, &err), XD_OK);
  XD_ASSERT_REL(r->a[10], 0.02, 1e-12);
  XD_ASSERT_REL(r->v[10], 27.5, 1e-12);
  XD_ASSERT_REL(r->fs, 1000.0, 1e-9);
  double x[50];
  xd_record_positions(r, x);
  XD_ASSERT_REL(x[49], 27.5 * 0.049, 1e-12);
  xd_record_destroy(&r);
}

typedef struct {
  const char *label, *csv, *want[3];
} bad_csv;

static void test_bad_records(void **state) {
  (void)state;
  static const bad_csv rows[] = {
      {"t not increasing", "t [s], acceleration [m/s^2], position [m]\n"
       "0, 1, 1\n0.001, 1, 2\n0.001, 1, 3\n0.003, 1, 4\n",
       {"/record/t", "row 2", "does not increase"}},
      {"not uniform", "t [s], acceleration [m/s^2], position [m]\n"
       "0, 1, 1\n0.001, 1, 2\n0.0025, 1, 3\n0.0035, 1, 4\n",
       {"/record/t", "row 2", "not uniform"}},
      {"a gap", "t [s], acceleration [m/s^2], position [m]\n"
       "0, 1, 1\n0.001, 1, 2\n0.002, 1, 3\n0.005, 1, 4\n",
       {"/record/t", "row 3", "gap"}},
      {"NaN", "t [s], acceleration [m/s^2], position [m]\n"
       "0, 1, 1\n0.001, nan, 2\n",
       {"line 3", "column 2", "not a finite"}},
      {"hexadecimal", "t [s], acceleration [m/s^2], position [m]\n"
       "0, 0x10, 1\n",
       {"line 2", "column 2", "decimal"}},
      {"wrong dimension", "t [s], acceleration [m/s], position [m]\n"
       "0, 1, 1\n",
       {"line 1", "acceleration [m/s]", "dimension"}},
      {"no position nor speed", "t [s], acceleration [m/s^2]\n0, 1\n",
       {"line 1", "position (or speed)", 0}},
      {"position decreases", "t [s], acceleration [m/s^2], position [m]\n"
       "0, 1, 2\n0.001, 1, 1\n",
       {"/record/position", "row 1", "does not increase"}},
      {"speed <= 0", "t [s], acceleration [m/s^2], speed [m/s]\n"
       "0, 1, 2\n0.001, 1, 0\n",
       {"/record/speed", "row 1", "> 0"}},
      {"no unit", "t, acceleration, position\n0, 1, 2\n",
       {"line 1", "name [unit]", 0}},
      {"unknown column", "t [s], accel [m/s^2], position [m]\n0, 1, 2\n",
       {"line 1", "unknown column 'accel'", 0}},
      /* the physical limits (issue #24 item 4): 1e300 m/s^2 gave a
       * trajectory of 2e293 m */
      {"acceleration 1e300", "t [s], acceleration [m/s^2], position [m]\n"
       "0, 1, 1\n0.001, 1e300, 2\n0.002, 1, 3\n",
       {"/record/acceleration", "row 1", "limit of 10000 m/s^2"}},
      {"acceleration just past 1e4 m/s^2 (in g)",
       "t [s], acceleration [g], position [m]\n"
       "0, 1, 1\n0.001, 1, 2\n0.002, -1020, 3\n",
       {"/record/acceleration", "row 2", "limit of 10000 m/s^2"}},
      {"position 1e300", "t [s], acceleration [m/s^2], position [m]\n"
       "0, 1, 1\n0.001, 1, 1e300\n",
       {"/record/position", "row 1", "limit of 100000 m"}},
      {"speed 1000 km/h", "t [s], acceleration [m/s^2], speed [km/h]\n"
       "0, 1, 100\n0.001, 1, 1000\n",
       {"/record/speed", "row 1", "limit of 200 m/s"}},
  };
  const char *csv = TMP "/rec-bad.csv";
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
    FILE *f = fopen(csv, "w");
    assert_non_null(f);
    fputs(rows[i].csv, f);
    fclose(f);
    xd_record *r = NULL;
    xd_error err;
    xd_error_clear(&err);
    int rc = xd_record_read(csv, NULL, &r, &err);
    if (rc != XD_ERR_INPUT) fail_msg("%s: rc %d", rows[i].label, rc);
    assert_null(r);
    if (!strstr(err.msg, "rec-bad.csv")) fail_msg("%s: %s", rows[i].label, err.msg);
    for (int k = 0; k < 3 && rows[i].want[k]; ++k)
      if (!strstr(err.msg, rows[i].want[k]))
        fail_msg("%s: lacks '%s': %s", rows[i].label, rows[i].want[k], err.msg);
  }
  /* HDF5 without /record, and a channel without units */
  xd_record *r = NULL;
  xd_error err;
  xd_error_clear(&err);
  const char *h5 = TMP "/rec-bad.h5";
  hid_t f = H5Fcreate(h5, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  H5Fclose(f);
  assert_int_equal(xd_record_read(h5, NULL, &r, &err), XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "no group /record"));
}

/* Within the limits: 1000 g (9806.65 m/s^2) and 199 m/s are read. */
static void test_record_within_limits(void **state) {
  (void)state;
  const char *csv = TMP "/rec-limits.csv";
  FILE *f = fopen(csv, "w");
  assert_non_null(f);
  fputs("t [s], acceleration [g], speed [m/s]\n0, 1, 199\n0.001, -1000, 199\n",
        f);
  fclose(f);
  xd_record *r = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_record_read(csv, NULL, &r, &err), XD_OK);
  XD_ASSERT_REL(r->a[1], -1000.0 * 9.80665, 1e-12);
  xd_record_destroy(&r);
}

/* The sensor against its definitions: with dt = 1/fs no resampling, so the
 * record is (1 + e) a + bias + noise exactly; the noise has the asked rms
 * (within 3 %, 2e4 samples) and is the same for the same seed; the
 * odometer runs at (1 + speed_error) v. */
static void test_sensor(void **state) {
  (void)state;
  xd_pass *p = NULL;
  const size_t n = 20000;
  assert_int_equal(xd_pass_create(4, &p, NULL), XD_OK);
  for (size_t k = 0; k < n; ++k)
    assert_int_equal(xd_pass_append(p, 5e-5 * (double)k, 5.0 + 1.375e-3 * (double)k,
                                    1e5, 0.0, 0.0, 0.0,
                                    10.0 * sin(0.002 * (double)k), NULL),
                     XD_OK);
  xd_sensor_params sp = {2e4, 0.5, 0.2, 0.01, 0.0, 0.005, 7, 0.0, 0.0, 1};
  xd_sensor_frame fr = {5e-5, 5.0, 27.5, 17.0, 1e9, "x"};
  xd_record *a = NULL, *b = NULL;
  assert_int_equal(xd_sensor_record(p, &sp, &fr, &a, NULL), XD_OK);
  assert_int_equal(xd_sensor_record(p, &sp, &fr, &b, NULL), XD_OK);
  assert_int_equal(a->n, n);
  double s2 = 0.0;
  for (size_t k = 0; k < n; ++k) {
    double clean = 1.01 * p->wheel_acceleration[k] + 0.2;
    s2 += (a->a[k] - clean) * (a->a[k] - clean);
    assert_true(a->a[k] == b->a[k]); /* same seed, same noise */
    XD_ASSERT_REL(a->x[k], 5.0 + 1.005 * 27.5 * 5e-5 * (double)k, 1e-12);
  }
  XD_ASSERT_REL(sqrt(s2 / (double)n), 0.5, 0.03);
  XD_ASSERT_REL(a->nose_position, 5.0 + 1.005 * 12.0, 1e-12);
  xd_record_destroy(&a);
  xd_record_destroy(&b);
  xd_pass_destroy(&p);
}

/* Band-limited resampling against the analytic sine at the record's times:
 * a sine of frequency f sampled at fin for T seconds, resampled to fout.
 * Returns the largest error over the record (the first and last 10 % left
 * out: the ends see the constant extension); checks the record's times lie
 * on the output grid inside the pass and that it has the pass's length at
 * the new rate (to 3 samples: the cascade's stages may each drop one). */
static double resampled_sine_error(double fin, double fout, double f, double T) {
  xd_pass *p = NULL;
  assert_int_equal(xd_pass_create(4, &p, NULL), XD_OK);
  const double h = 1.0 / fin, w = 2.0 * 3.14159265358979 * f;
  const size_t n = (size_t)(T * fin) + 1;
  for (size_t k = 0; k < n; ++k)
    assert_int_equal(xd_pass_append(p, h * (double)k, 5.0 + 0.011 * (double)k, 0, 0,
                                    0, 0, sin(w * h * (double)k), NULL),
                     XD_OK);
  xd_sensor_params sp = {fout, 0.0, 0.0, 0.0, 0.0, 0.0, 1, 0.0, 0.0, 1};
  xd_sensor_frame fr = {h, 5.0, 27.5, 17.0, 0.0, "x"};
  xd_record *r = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_sensor_record(p, &sp, &fr, &r, &err), XD_OK);
  const double span = (double)(n - 1) * h;
  assert_true(fabs((double)r->n - (span * fout + 1.0)) <= 3.0);
  assert_true(r->t[0] >= 0.0 && r->t[r->n - 1] <= span + 1e-9);
  XD_ASSERT_REL(r->t[r->n - 1] - r->t[0], (double)(r->n - 1) / fout, 1e-9);
  double e = 0.0;
  for (size_t k = 0; k < r->n; ++k)
    if (r->t[k] > 0.1 * span && r->t[k] < 0.9 * span)
      e = fmax(e, fabs(r->a[k] - sin(w * r->t[k])));
  print_message("resampled %g -> %g Hz (ratio %g), %g Hz sine: max error %.3g\n",
                fin, fout, fout / fin, f, e);
  xd_record_destroy(&r);
  xd_pass_destroy(&p);
  return e;
}

/* Every ratio, in one stage and cascaded, matches the sine it samples
 * (liquid-dsp's resampler takes ratios in [0.004, 250] and writes up to
 * ceil(r) + 1 samples per input; issue #24 item 1): interpolation by 8
 * (one stage), by 400 and 1e4 (cascaded), decimation by 2 (one stage), by
 * 10 and 1e4 (cascaded). The sine sits at a fiftieth of the lower rate or
 * less: there liquid-dsp 1.5's nearest of 256 filter phases (a timing error
 * of up to 1/512 of an input sample) stays below 2e-3 of the amplitude. */
static void test_sensor_resampling(void **state) {
  (void)state;
  assert_true(resampled_sine_error(2.5e3, 2e4, 50.0, 1.0) < 2e-3);
  assert_true(resampled_sine_error(50.0, 2e4, 1.0, 4.0) < 2e-3);
  assert_true(resampled_sine_error(10.0, 1e5, 0.2, 10.0) < 2e-3);
  assert_true(resampled_sine_error(2e4, 1e4, 100.0, 0.2) < 2e-3);
  assert_true(resampled_sine_error(2e4, 2e3, 20.0, 0.5) < 2e-3);
  assert_true(resampled_sine_error(2e4, 2.0, 0.02, 100.0) < 2e-3);
}

/* A rate that leaves fewer than 4 samples of the pass is bad input that
 * names the key. */
static void test_sensor_rate_too_low(void **state) {
  (void)state;
  xd_pass *p = NULL;
  assert_int_equal(xd_pass_create(4, &p, NULL), XD_OK);
  for (size_t k = 0; k < 1000; ++k)
    assert_int_equal(xd_pass_append(p, 1e-3 * (double)k, 5.0, 0, 0, 0, 0, 1.0, NULL),
                     XD_OK);
  xd_sensor_params sp = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1, 0.0, 0.0, 1};
  xd_sensor_frame fr = {1e-3, 5.0, 27.5, 17.0, 0.0, "x"};
  xd_record *r = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_sensor_record(p, &sp, &fr, &r, &err), XD_ERR_INPUT);
  assert_null(r);
  assert_non_null(strstr(err.msg, "[sensor] sample_rate"));
  xd_pass_destroy(&p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_roundtrip),
      cmocka_unit_test(test_units_and_sign),
      cmocka_unit_test(test_bad_records),
      cmocka_unit_test(test_record_within_limits),
      cmocka_unit_test(test_sensor),
      cmocka_unit_test(test_sensor_resampling),
      cmocka_unit_test(test_sensor_rate_too_low),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
