/* Tests of the HDF5 output (docs/output.md): a file written by io/output is
 * read back with the plain HDF5 C API and checked against the values put in:
 * exact round trip, dimension scales, units/long_name on every dataset,
 * provenance, flushing (a copy taken before close is readable), and the
 * error paths. The round-trip file is left in XD_TEST_TMPDIR as
 * test_output.h5 for tests/check_output.py. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>
#include <hdf5_hl.h>

#include "xd_test_util.h"

#define N_CELLS 10
#define N_NODES (N_CELLS + 1)
#define N_T 5000 /* more than one 4096-sample chunk */
#define FIXTURE XD_TEST_TMPDIR "/test_output.h5"
#define INTERRUPTED XD_TEST_TMPDIR "/test_output_interrupted.h5"

static const char case_text[] =
    "; unit test case, UTF-8: \xc3\xa9t\xc3\xa9 \xe2\x9c\x93\n"
    "[track]\nlength = 1 m\ndx = 10 cm\n\n[geometry]\nnose_position = 55 cm\n";

/* Known values, independent of the code under test. */
static double t_k(size_t k) { return (double)k * 0.001; }
static double xc_k(size_t k) { return 0.05 + 0.00018 * (double)k; }
static double fc_k(size_t k) { return 1.0e5 + 2.5e3 * sin(0.01 * (double)k); }
static double zu_k(size_t k) { return 1.0e-3 + 1.0e-5 * cos(0.02 * (double)k); }
static double zr_k(size_t k) { return 0.9e-3 + 1.0e-6 * (double)(k % 7); }
static double zs_k(size_t k) { return -2.0e-4 * (double)k / N_T; }
static double au_k(size_t k) { return 3.5 * sin(0.03 * (double)k); }

static xd_beam *make_beam(void) {
  xd_beam *b = NULL;
  assert_int_equal(
      xd_beam_create(N_CELLS, 0.1, XD_BOUNDARY_SIMPLY_SUPPORTED, &b, NULL),
      XD_OK);
  return b;
}

static xd_pass *make_pass(size_t n_t) {
  xd_pass *p = NULL;
  xd_error err;
  xd_error_clear(&err);
  assert_int_equal(xd_pass_create(N_NODES, &p, &err), XD_OK);
  for (size_t k = 0; k < n_t; ++k)
    assert_int_equal(xd_pass_append(p, t_k(k), xc_k(k), fc_k(k), zu_k(k),
                                    zr_k(k), zs_k(k), au_k(k), &err),
                     XD_OK);
  for (size_t i = 0; i < N_NODES; ++i) {
    p->support_load_max[i] = 1.0e4 * (double)i;
    p->deflection_max[i] = 1.0e-4 * (double)i;
    p->deflection_min[i] = -1.0e-5 * (double)i;
  }
  p->n_steps = 4999;
  p->wall_time = 0.125;
  return p;
}

static void make_params(xd_params *prm) {
  memset(prm, 0, sizeof *prm);
  snprintf(prm->name, sizeof prm->name, "unit-output");
  prm->track.length = 1.0;
  prm->track.dx = 0.1;
  prm->geometry.nose_position = 0.55;
}

/* ---- reading helpers ---------------------------------------------------- */

/* A scalar variable-length string attribute (h5py reads these as str). */
static void read_str_attr(hid_t obj, const char *name, char *buf, size_t n) {
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0)
    fail_msg("attribute '%s' is missing", name);
  hid_t ft = H5Aget_type(a);
  assert_int_equal(H5Tget_class(ft), H5T_STRING);
  assert_true(H5Tis_variable_str(ft) > 0);
  hid_t mt = H5Tcopy(H5T_C_S1);
  H5Tset_size(mt, H5T_VARIABLE);
  H5Tset_cset(mt, H5T_CSET_UTF8);
  char *s = NULL;
  assert_true(H5Aread(a, mt, &s) >= 0);
  snprintf(buf, n, "%s", s ? s : "");
  H5free_memory(s);
  H5Tclose(mt);
  H5Tclose(ft);
  H5Aclose(a);
}

static double read_double_attr(hid_t obj, const char *name) {
  double v = NAN;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0)
    fail_msg("attribute '%s' is missing", name);
  assert_true(H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0);
  H5Aclose(a);
  return v;
}

static void read_str_dataset(hid_t f, const char *path, char **out) {
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  if (d < 0)
    fail_msg("dataset '%s' is missing", path);
  hid_t mt = H5Tcopy(H5T_C_S1);
  H5Tset_size(mt, H5T_VARIABLE);
  H5Tset_cset(mt, H5T_CSET_UTF8);
  char *s = NULL;
  assert_true(H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, &s) >= 0);
  *out = strdup(s ? s : "");
  H5free_memory(s);
  H5Tclose(mt);
  H5Dclose(d);
}

/* Read a 1-D double dataset; returns its length, *v malloc'ed. */
static size_t read_1d(hid_t f, const char *path, double **v) {
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  if (d < 0)
    fail_msg("dataset '%s' is missing", path);
  hid_t sp = H5Dget_space(d);
  assert_int_equal(H5Sget_simple_extent_ndims(sp), 1);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(sp, &n, NULL);
  *v = calloc(n ? (size_t)n : 1, sizeof **v);
  assert_non_null(*v);
  if (n)
    assert_true(
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, *v) >= 0);
  H5Sclose(sp);
  H5Dclose(d);
  return (size_t)n;
}

static void assert_attached(hid_t f, const char *ds_path, const char *scale) {
  hid_t d = H5Dopen2(f, ds_path, H5P_DEFAULT);
  hid_t s = H5Dopen2(f, scale, H5P_DEFAULT);
  assert_true(d >= 0 && s >= 0);
  if (H5DSis_attached(d, s, 0) <= 0)
    fail_msg("%s has no scale %s on dim 0", ds_path, scale);
  H5Dclose(s);
  H5Dclose(d);
}

static void assert_is_scale(hid_t f, const char *path) {
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  assert_true(d >= 0);
  if (H5DSis_scale(d) <= 0)
    fail_msg("%s is not a dimension scale", path);
  H5Dclose(d);
}

/* H5Lvisit callback: every dataset carries a string long_name, and a
 * string units unless it holds text (CF: no units on strings). */
static herr_t check_units_cb(hid_t g, const char *name, const H5L_info_t *info,
                             void *data) {
  (void)info;
  size_t *count = data;
  hid_t o = H5Oopen(g, name, H5P_DEFAULT);
  if (o < 0)
    return -1;
  if (H5Iget_type(o) == H5I_DATASET) {
    char buf[512];
    hid_t t = H5Dget_type(o);
    const int text = H5Tget_class(t) == H5T_STRING;
    H5Tclose(t);
    if (text && H5Aexists(o, "units") > 0)
      fail_msg("%s holds text but has a units attribute", name);
    if (!text) read_str_attr(o, "units", buf, sizeof buf);
    read_str_attr(o, "long_name", buf, sizeof buf);
    if (!buf[0])
      fail_msg("%s has an empty long_name", name);
    ++*count;
  }
  H5Oclose(o);
  return 0;
}

/* ---- the tests ---------------------------------------------------------- */

static void write_fixture(const char *path, int copy_before_close) {
  xd_error err;
  xd_error_clear(&err);
  xd_params prm;
  make_params(&prm);
  xd_beam *b = make_beam();
  xd_pass *p = make_pass(N_T);
  xd_output *o = NULL;
  int rc =
      xd_output_create(path, case_text, &prm, b,
                       "crossdyn run unit.ini -o test_output.h5", &o, &err);
  if (rc != XD_OK)
    fail_msg("create: %s", err.msg);
  assert_non_null(o);
  rc = xd_output_write_pass(o, "/pass", p, &err);
  if (rc != XD_OK)
    fail_msg("write_pass: %s", err.msg);
  double field[N_NODES];
  for (size_t i = 0; i < N_NODES; ++i)
    field[i] = 1.6e7 + 1.0e5 * (double)i;
  rc = xd_output_write_field(o, "/fields", "bed_stiffness", field, "N/m^2",
                             "bed stiffness k_T", &err);
  if (rc != XD_OK)
    fail_msg("write_field: %s", err.msg);
  rc = xd_output_write_scalar(o, "/longterm/summary", "settlement_max", 3.25e-3,
                              "m", &err);
  if (rc != XD_OK)
    fail_msg("write_scalar: %s", err.msg);
  /* a second write replaces the attribute */
  rc = xd_output_write_scalar(o, "/longterm/summary", "settlement_max", 4.5e-3,
                              "m", &err);
  if (rc != XD_OK)
    fail_msg("write_scalar again: %s", err.msg);
  if (copy_before_close) {
    /* what an interrupted run would leave on disk */
    char partial[1024];
    snprintf(partial, sizeof partial, "%s.partial", path);
    FILE *in = fopen(partial, "rb"), *out = fopen(INTERRUPTED, "wb");
    assert_non_null(in);
    assert_non_null(out);
    char buf[8192];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
      assert_int_equal(fwrite(buf, 1, n, out), n);
    fclose(in);
    fclose(out);
  }
  rc = xd_output_close(&o, &err);
  if (rc != XD_OK)
    fail_msg("close: %s", err.msg);
  assert_null(o);
  xd_pass_destroy(&p);
  xd_beam_destroy(&b);
}

static void check_series(hid_t f) {
  const char *names[] = {"t",
                         "x_contact",
                         "contact_force",
                         "wheel_displacement",
                         "rail_displacement",
                         "sprung_displacement",
                         "wheel_acceleration"};
  double (*truth[])(size_t) = {t_k, xc_k, fc_k, zu_k, zr_k, zs_k, au_k};
  for (size_t s = 0; s < 7; ++s) {
    char path[128];
    snprintf(path, sizeof path, "/pass/%s", names[s]);
    double *v = NULL;
    assert_int_equal(read_1d(f, path, &v), N_T);
    for (size_t k = 0; k < N_T; ++k)
      if (v[k] != truth[s](k))
        fail_msg("%s[%zu] = %.17g, wrote %.17g", path, k, v[k], truth[s](k));
    free(v);
    if (s > 0)
      assert_attached(f, path, "/pass/t");
    /* extendible, chunked, shuffle + deflate */
    hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
    hid_t sp = H5Dget_space(d), dcpl = H5Dget_create_plist(d);
    hsize_t dims, maxdims, chunk = 0;
    H5Sget_simple_extent_dims(sp, &dims, &maxdims);
    assert_true(maxdims == H5S_UNLIMITED);
    assert_int_equal(H5Pget_layout(dcpl), H5D_CHUNKED);
    H5Pget_chunk(dcpl, 1, &chunk);
    assert_true(chunk >= 1 && chunk <= 4096);
    assert_int_equal(H5Pget_nfilters(dcpl), 2);
    H5Pclose(dcpl);
    H5Sclose(sp);
    H5Dclose(d);
  }
  assert_is_scale(f, "/pass/t");
}

static void check_mesh_and_envelopes(hid_t f) {
  xd_beam *b = make_beam();
  double *x = NULL;
  assert_int_equal(read_1d(f, "/mesh/x", &x), N_NODES);
  for (size_t i = 0; i < N_NODES; ++i)
    assert_true(x[i] == xd_beam_x(b, i));
  free(x);
  xd_beam_destroy(&b);
  assert_is_scale(f, "/mesh/x");
  const char *names[] = {"/pass/support_load_max", "/pass/deflection_max",
                         "/pass/deflection_min"};
  const double scale[] = {1.0e4, 1.0e-4, -1.0e-5};
  for (size_t s = 0; s < 3; ++s) {
    double *v = NULL;
    assert_int_equal(read_1d(f, names[s], &v), N_NODES);
    for (size_t i = 0; i < N_NODES; ++i)
      assert_true(v[i] == scale[s] * (double)i);
    free(v);
    assert_attached(f, names[s], "/mesh/x");
  }
  double *k = NULL;
  assert_int_equal(read_1d(f, "/fields/bed_stiffness", &k), N_NODES);
  for (size_t i = 0; i < N_NODES; ++i)
    assert_true(k[i] == 1.6e7 + 1.0e5 * (double)i);
  free(k);
  assert_attached(f, "/fields/bed_stiffness", "/mesh/x");
}

static void check_provenance(hid_t f) {
  char buf[1024];
  hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  read_str_attr(root, "crossdyn_version", buf, sizeof buf);
  assert_string_equal(buf, xd_version());
  read_str_attr(root, "git_commit", buf, sizeof buf);
  assert_string_equal(buf, xd_git_commit());
  read_str_attr(root, "sundials_version", buf, sizeof buf);
  assert_true(buf[0] >= '0' && buf[0] <= '9' && strchr(buf, '.'));
  unsigned maj, min, rel;
  H5get_libversion(&maj, &min, &rel);
  char h5v[64];
  snprintf(h5v, sizeof h5v, "%u.%u.%u", maj, min, rel);
  read_str_attr(root, "hdf5_version", buf, sizeof buf);
  assert_string_equal(buf, h5v);
  read_str_attr(root, "command_line", buf, sizeof buf);
  assert_string_equal(buf, "crossdyn run unit.ini -o test_output.h5");
  read_str_attr(root, "case_name", buf, sizeof buf);
  assert_string_equal(buf, "unit-output");
  read_str_attr(root, "created_utc", buf, sizeof buf);
  /* 2026-12-13T14:00:00Z */
  assert_int_equal(strlen(buf), 20);
  assert_true(buf[4] == '-' && buf[10] == 'T' && buf[19] == 'Z');
  H5Gclose(root);

  char *text = NULL;
  read_str_dataset(f, "/input/case", &text);
  assert_string_equal(text, case_text);
  free(text);
  /* resolved parameters: SI value and units */
  hid_t d =
      H5Dopen2(f, "/input/parameters/geometry/nose_position", H5P_DEFAULT);
  assert_true(d >= 0);
  double v = 0.0;
  assert_true(
      H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) >= 0);
  assert_true(v == 0.55);
  read_str_attr(d, "units", buf, sizeof buf);
  assert_string_equal(buf, "m");
  H5Dclose(d);
  d = H5Dopen2(f, "/input/parameters/solver/method", H5P_DEFAULT);
  assert_true(d >= 0);
  hid_t t = H5Dget_type(d);
  assert_int_equal(H5Tget_class(t), H5T_STRING);
  H5Tclose(t);
  H5Dclose(d);
}

static void check_attrs(hid_t f) {
  hid_t g = H5Gopen2(f, "/pass", H5P_DEFAULT);
  assert_true(g >= 0);
  long long n_steps = 0;
  hid_t a = H5Aopen(g, "n_steps", H5P_DEFAULT);
  assert_true(H5Aread(a, H5T_NATIVE_LLONG, &n_steps) >= 0);
  H5Aclose(a);
  assert_int_equal(n_steps, 4999);
  assert_true(read_double_attr(g, "wall_time") == 0.125);
  H5Gclose(g);
  g = H5Gopen2(f, "/longterm/summary", H5P_DEFAULT);
  assert_true(g >= 0);
  assert_true(read_double_attr(g, "settlement_max") == 4.5e-3);
  char buf[64];
  read_str_attr(g, "settlement_max_units", buf, sizeof buf);
  assert_string_equal(buf, "m");
  H5Gclose(g);
  size_t count = 0;
  assert_true(
      H5Lvisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, check_units_cb, &count) >= 0);
  assert_true(count >= 12); /* mesh, input, pass, fields (and parameters) */
}

static void test_roundtrip(void **state) {
  (void)state;
  write_fixture(FIXTURE, 0);
  hid_t f = H5Fopen(FIXTURE, H5F_ACC_RDONLY, H5P_DEFAULT);
  assert_true(f >= 0);
  check_series(f);
  check_mesh_and_envelopes(f);
  check_provenance(f);
  check_attrs(f);
  H5Fclose(f);
}

/* Flushing: the bytes on disk before close already make a complete file. */
static void test_flushed_before_close(void **state) {
  (void)state;
  write_fixture(XD_TEST_TMPDIR "/test_output_flush.h5", 1);
  hid_t f = H5Fopen(INTERRUPTED, H5F_ACC_RDONLY, H5P_DEFAULT);
  assert_true(f >= 0);
  check_series(f);
  check_mesh_and_envelopes(f);
  check_attrs(f);
  H5Fclose(f);
  remove(INTERRUPTED);
  remove(XD_TEST_TMPDIR "/test_output_flush.h5");
}

static void test_empty_pass(void **state) {
  (void)state;
  const char *path = XD_TEST_TMPDIR "/test_output_empty.h5";
  xd_error err;
  xd_error_clear(&err);
  xd_params prm;
  make_params(&prm);
  xd_beam *b = make_beam();
  xd_pass *p = make_pass(0);
  xd_output *o = NULL;
  assert_int_equal(xd_output_create(path, NULL, &prm, b, NULL, &o, &err),
                   XD_OK);
  int rc = xd_output_write_pass(o, "/pass", p, &err);
  if (rc != XD_OK)
    fail_msg("write_pass: %s", err.msg);
  assert_int_equal(xd_output_close(&o, &err), XD_OK);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  assert_true(f >= 0);
  double *v = NULL;
  assert_int_equal(read_1d(f, "/pass/t", &v), 0);
  free(v);
  assert_int_equal(read_1d(f, "/pass/contact_force", &v), 0);
  free(v);
  assert_attached(f, "/pass/contact_force", "/pass/t");
  H5Fclose(f);
  remove(path);
  xd_pass_destroy(&p);
  xd_beam_destroy(&b);
}

static void test_errors(void **state) {
  (void)state;
  xd_error err;
  xd_error_clear(&err);
  xd_params prm;
  make_params(&prm);
  xd_beam *b = make_beam();
  H5E_auto2_t f0 = NULL, f1 = NULL;
  void *d0 = NULL, *d1 = NULL;
  H5Eget_auto2(H5E_DEFAULT, &f0, &d0);

  xd_output *o = (xd_output *)&err; /* must be reset to NULL */
  assert_int_equal(xd_output_create("/nonexistent-dir/x.h5", case_text, &prm, b,
                                    "cmd", &o, &err),
                   XD_ERR_IO);
  assert_null(o);
  assert_int_equal(err.code, XD_ERR_IO);
  assert_non_null(strstr(err.msg, "/nonexistent-dir/x.h5"));
  /* the automatic error printer is restored */
  H5Eget_auto2(H5E_DEFAULT, &f1, &d1);
  assert_true(f0 == f1 && d0 == d1);

  /* a pass whose node count does not match the mesh */
  const char *path = XD_TEST_TMPDIR "/test_output_err.h5";
  xd_error_clear(&err);
  assert_int_equal(xd_output_create(path, case_text, &prm, b, NULL, &o, &err),
                   XD_OK);
  /* made as PATH.partial, renamed by the close (the commit) */
  remove(path);
  FILE *made = fopen(XD_TEST_TMPDIR "/test_output_err.h5.partial", "rb");
  assert_non_null(made);
  fclose(made);
  assert_null(fopen(path, "rb"));
  xd_pass *p = NULL;
  assert_int_equal(xd_pass_create(N_NODES + 1, &p, &err), XD_OK);
  assert_int_equal(xd_output_write_pass(o, "/pass", p, &err), XD_ERR_INPUT);
  assert_non_null(strstr(err.msg, "/pass"));
  xd_pass_destroy(&p);

  /* writing the same pass group twice names the object that exists */
  p = make_pass(3);
  xd_error_clear(&err);
  assert_int_equal(xd_output_write_pass(o, "/pass", p, &err), XD_OK);
  assert_int_equal(xd_output_write_pass(o, "/pass", p, &err), XD_ERR_IO);
  assert_non_null(strstr(err.msg, "/pass/t"));
  assert_non_null(strstr(err.msg, path));
  xd_error_clear(&err);
  assert_int_equal(xd_output_close(&o, &err), XD_OK);
  assert_null(o);
  made = fopen(path, "rb");
  assert_non_null(made);
  fclose(made);
  assert_null(fopen(XD_TEST_TMPDIR "/test_output_err.h5.partial", "rb"));
  assert_int_equal(xd_output_close(&o, &err), XD_OK); /* NULL is fine */

  /* an aborted file is removed, and an older result at PATH survives */
  xd_error_clear(&err);
  assert_int_equal(xd_output_create(path, case_text, &prm, b, NULL, &o, &err),
                   XD_OK);
  assert_int_equal(xd_output_abort(&o, 0), XD_OK);
  assert_null(o);
  assert_null(fopen(XD_TEST_TMPDIR "/test_output_err.h5.partial", "rb"));
  made = fopen(path, "rb");
  assert_non_null(made);
  fclose(made);
  H5Eget_auto2(H5E_DEFAULT, &f1, &d1);
  assert_true(f0 == f1 && d0 == d1);
  remove(path);
  xd_pass_destroy(&p);
  xd_beam_destroy(&b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_roundtrip),
      cmocka_unit_test(test_flushed_before_close),
      cmocka_unit_test(test_empty_pass),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
