/* crossdyn compare: a crossdyn HDF5 file's /pass (time series, envelopes,
 * probes) in SI, each dataset converted by its units attribute; the
 * envelopes' _FillValue (a node never reached) becomes NaN. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "compare/compare_impl.h"
#include "io/h5util_impl.h"
#include "io/units_impl.h"

typedef struct {
  hid_t f;
  const char *path;
  xd_units *u;
  xd_error *err;
} h5in;

/* A scalar string attribute into buf: 1 read, 0 absent, -1 not a string. */
static int attr_string(hid_t obj, const char *name, char *buf, size_t n) {
  return xd_h5_read_attr_string(obj, name, buf, n);
}

/* The factor from the dataset's units attribute to si. */
static int unit_factor(const h5in *h, hid_t d, const char *dpath,
                       const char *si, double *factor) {
  char units[128], why[512];
  if (attr_string(d, "units", units, sizeof units) != 1)
    return xd_error_set(h->err, XD_ERR_INPUT,
                        "%s: %s: no units attribute; expected one such as "
                        "'%s'",
                        h->path, dpath, si);
  if (xd_units_convert(h->u, 1.0, units[0] ? units : "1", si, factor, why,
                       sizeof why) != XD_OK)
    return xd_error_set(h->err, XD_ERR_INPUT, "%s: %s: %s", h->path, dpath,
                        why);
  return XD_OK;
}

/* dpath (rank 0, 1 or 2, numbers) in SI into *out (NULL when absent);
 * dims gets its extents (1 for missing dimensions). */
static int read_ds(const h5in *h, const char *dpath, const char *si, int rank,
                   hsize_t dims[2], double **out) {
  *out = NULL;
  dims[0] = dims[1] = 1;
  if (H5Lexists(h->f, dpath, H5P_DEFAULT) <= 0) return XD_OK;
  hid_t d = H5Dopen2(h->f, dpath, H5P_DEFAULT);
  if (d < 0)
    return xd_error_set(h->err, XD_ERR_INPUT, "%s: %s is not a dataset",
                        h->path, dpath);
  hid_t sp = H5Dget_space(d), t = H5Dget_type(d);
  int r = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
  H5T_class_t cl = t >= 0 ? H5Tget_class(t) : H5T_NO_CLASS;
  int rc = XD_OK;
  if (r != rank || (cl != H5T_FLOAT && cl != H5T_INTEGER))
    rc = xd_error_set(h->err, XD_ERR_INPUT,
                      "%s: %s: rank %d %s; expected rank %d numbers", h->path,
                      dpath, r, cl == H5T_FLOAT ? "floats" : "of other data",
                      rank);
  else if (rank > 0)
    H5Sget_simple_extent_dims(sp, dims, NULL);
  double factor = 1.0;
  if (rc == XD_OK) rc = unit_factor(h, d, dpath, si, &factor);
  size_t n = (size_t)(dims[0] * dims[1]);
  double *v = rc == XD_OK ? xd_calloc(n ? n : 1, sizeof *v, h->err) : NULL;
  if (rc == XD_OK && !v) rc = XD_ERR_NOMEM;
  if (rc == XD_OK && n &&
      H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
    rc = xd_error_set(h->err, XD_ERR_INPUT, "%s: cannot read %s", h->path,
                      dpath);
  if (t >= 0) H5Tclose(t);
  if (sp >= 0) H5Sclose(sp);
  H5Dclose(d);
  if (rc != XD_OK) {
    free(v);
    return rc;
  }
  for (size_t i = 0; i < n; ++i) /* the fill value is a missing value */
    v[i] = fabs(v[i]) >= 1e36 ? NAN : v[i] * factor;
  *out = v;
  return XD_OK;
}

/* An axis: at least 2 finite values, strictly increasing. */
static int check_axis(const h5in *h, const char *dpath, const double *a,
                      size_t n) {
  if (n < 2)
    return xd_error_set(h->err, XD_ERR_INPUT,
                        "%s: %s: %zu values; expected at least 2", h->path,
                        dpath, n);
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(a[i]) || (i && !(a[i] > a[i - 1])))
      return xd_error_set(h->err, XD_ERR_INPUT,
                          "%s: %s: value %zu (%.17g) is not finite and "
                          "greater than the one before",
                          h->path, dpath, i, a[i]);
  return XD_OK;
}

/* A 1-D series of quantity q of length n (the axis's), when present. */
static int series_1d(const h5in *h, xd_cmp_file *f, size_t q, size_t n) {
  char dpath[96];
  snprintf(dpath, sizeof dpath, "/pass/%s", xd_cmp_quantities[q].name);
  hsize_t dims[2];
  double *v = NULL;
  XD_TRY(read_ds(h, dpath, xd_cmp_quantities[q].si, 1, dims, &v));
  if (!v) return XD_OK;
  if ((size_t)dims[0] != n) {
    free(v);
    return xd_error_set(h->err, XD_ERR_INPUT,
                        "%s: %s has %zu values; its axis has %zu", h->path,
                        dpath, (size_t)dims[0], n);
  }
  return xd_cmp_file_add(f, q, NAN, v, "dataset", h->err);
}

/* /pass/probes/<name> (n_t, n_p): one series per probe. */
static int probe_series(const h5in *h, xd_cmp_file *f, size_t q,
                        const double *xp, size_t np) {
  char dpath[96];
  snprintf(dpath, sizeof dpath, "/pass/probes/%s", xd_cmp_quantities[q].name);
  hsize_t dims[2];
  double *v = NULL;
  XD_TRY(read_ds(h, dpath, xd_cmp_quantities[q].si, 2, dims, &v));
  if (!v) return XD_OK;
  int rc = XD_OK;
  if ((size_t)dims[0] != f->n_t || (size_t)dims[1] != np)
    rc = xd_error_set(h->err, XD_ERR_INPUT,
                      "%s: %s is (%zu, %zu); expected (%zu, %zu) over "
                      "(/pass/t, /pass/probes/x_probe)",
                      h->path, dpath, (size_t)dims[0], (size_t)dims[1],
                      f->n_t, np);
  for (size_t p = 0; rc == XD_OK && p < np; ++p) {
    double *col = xd_calloc(f->n_t, sizeof *col, h->err);
    if (!col) rc = XD_ERR_NOMEM;
    for (size_t i = 0; col && i < f->n_t; ++i) col[i] = v[i * np + p];
    if (col) rc = xd_cmp_file_add(f, q, xp[p], col, dpath, h->err);
  }
  free(v);
  return rc;
}

static int read_probes(const h5in *h, xd_cmp_file *f) {
  hsize_t dims[2];
  double *xp = NULL;
  XD_TRY(read_ds(h, "/pass/probes/x_probe", "m", 1, dims, &xp));
  if (!xp) return XD_OK;
  int rc = f->t ? XD_OK
                : xd_error_set(h->err, XD_ERR_INPUT,
                               "%s: /pass/probes without /pass/t", h->path);
  for (size_t q = 0; rc == XD_OK && q < xd_cmp_n_quantities; ++q)
    if (xd_cmp_quantities[q].axis == XD_CMP_AXIS_PROBE)
      rc = probe_series(h, f, q, xp, (size_t)dims[0]);
  free(xp);
  return rc;
}

/* [vehicle] x_start and x_end, when the file records them. */
static int read_window(const h5in *h, xd_cmp_file *f) {
  const char *p[2] = {"/input/parameters/vehicle/x_start",
                      "/input/parameters/vehicle/x_end"};
  double *v[2] = {NULL, NULL};
  hsize_t dims[2];
  if (H5Lexists(h->f, "/input", H5P_DEFAULT) <= 0 ||
      H5Lexists(h->f, "/input/parameters", H5P_DEFAULT) <= 0 ||
      H5Lexists(h->f, "/input/parameters/vehicle", H5P_DEFAULT) <= 0)
    return XD_OK;
  int rc = read_ds(h, p[0], "m", 0, dims, &v[0]);
  if (rc == XD_OK) rc = read_ds(h, p[1], "m", 0, dims, &v[1]);
  if (rc == XD_OK && v[0] && v[1]) f->x_start = v[0][0], f->x_end = v[1][0];
  free(v[0]);
  free(v[1]);
  return rc;
}

static int read_axes(const h5in *h, xd_cmp_file *f) {
  hsize_t dims[2];
  XD_TRY(read_ds(h, "/pass/t", "s", 1, dims, &f->t));
  if (f->t) {
    f->n_t = (size_t)dims[0];
    XD_TRY(check_axis(h, "/pass/t", f->t, f->n_t));
  }
  const char *xp = H5Lexists(h->f, "/mesh", H5P_DEFAULT) > 0 &&
                           H5Lexists(h->f, "/mesh/x", H5P_DEFAULT) > 0
                       ? "/mesh/x"
                       : "/pass/x";
  XD_TRY(read_ds(h, xp, "m", 1, dims, &f->x));
  if (f->x) {
    f->n_x = (size_t)dims[0];
    XD_TRY(check_axis(h, xp, f->x, f->n_x));
  }
  return XD_OK;
}

static int read_pass(const h5in *h, xd_cmp_file *f) {
  if (H5Lexists(h->f, "/pass", H5P_DEFAULT) <= 0)
    return xd_error_set(h->err, XD_ERR_INPUT,
                        "%s: no group /pass: not the output of a crossdyn "
                        "pass (docs/output.md)",
                        h->path);
  XD_TRY(read_axes(h, f));
  for (size_t q = 0; q < xd_cmp_n_quantities; ++q) {
    int ax = xd_cmp_quantities[q].axis;
    if (ax == XD_CMP_AXIS_T && f->t) XD_TRY(series_1d(h, f, q, f->n_t));
    if (ax == XD_CMP_AXIS_X && f->x) XD_TRY(series_1d(h, f, q, f->n_x));
  }
  if (H5Lexists(h->f, "/pass/probes", H5P_DEFAULT) > 0)
    XD_TRY(read_probes(h, f));
  XD_TRY(read_window(h, f));
  hid_t root = H5Gopen2(h->f, "/", H5P_DEFAULT);
  if (root >= 0) {
    attr_string(root, "case_name", f->case_name, sizeof f->case_name);
    H5Gclose(root);
  }
  return XD_OK;
}

int xd_cmp_read_h5(const char *path, xd_cmp_file *f, xd_error *err) {
  xd_units *u = NULL;
  XD_TRY(xd_units_create(&u, err));
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  h5in h = {H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT), path, u, err};
  int rc = h.f >= 0 ? read_pass(&h, f)
                    : xd_error_set(err, XD_ERR_INPUT,
                                   "%s: cannot open as HDF5", path);
  if (h.f >= 0) H5Fclose(h.f);
  xd_h5_quiet_end(&q);
  xd_units_destroy(&u);
  return rc;
}
