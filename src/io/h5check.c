/* crossdyn: checking what an HDF5 file holds before it is trusted (a
 * --restart copies a file, a sweep adopts a case file): every dataset can
 * be read (a damaged chunk fails to decode), numbers are finite (or the
 * _FillValue) and within a range. Failures are bad input (XD_ERR_INPUT)
 * naming the file and the dataset. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "io/h5util_impl.h"

static int damaged(const xd_h5_ctx *c, const char *dpath, const char *why) {
  return xd_error_set(c->err, XD_ERR_INPUT, "%s: dataset %s%s %s: the file "
                      "is damaged or not one this program wrote",
                      c->file, dpath[0] == '/' ? "" : "/", dpath, why);
}

/* The _FillValue attribute: a scalar double, XD_FILL_VALUE. */
static int has_fill(hid_t ds) {
  if (H5Aexists(ds, "_FillValue") <= 0) return 0;
  hid_t a = H5Aopen(ds, "_FillValue", H5P_DEFAULT);
  hid_t t = a >= 0 ? H5Aget_type(a) : -1, sp = a >= 0 ? H5Aget_space(a) : -1;
  double v = 0.0;
  int ok = t >= 0 && H5Tget_class(t) == H5T_FLOAT && sp >= 0 &&
           H5Sget_simple_extent_npoints(sp) == 1 &&
           H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0 && v == XD_FILL_VALUE;
  if (t >= 0) H5Tclose(t);
  if (sp >= 0) H5Sclose(sp);
  if (a >= 0) H5Aclose(a);
  return ok;
}

/* Rows [0, rows) of a numeric dataset, in blocks; each value finite (or the
 * fill value where allowed) and within [lo, hi]. */
static int check_values(const xd_h5_ctx *c, hid_t ds, const char *dpath,
                        int rank, const hsize_t *dims, hsize_t rows, double lo,
                        double hi) {
  hsize_t per_row = 1;
  for (int k = 1; k < rank; ++k) per_row *= dims[k];
  if (per_row == 0 || rows == 0) return XD_OK;
  hsize_t block = per_row >= (1u << 16) ? 1 : (1u << 16) / per_row;
  double *buf = malloc((size_t)(block * per_row) * sizeof *buf);
  if (!buf) return xd_error_set(c->err, XD_ERR_NOMEM, "out of memory");
  const int fill = has_fill(ds);
  hid_t fs = H5Dget_space(ds);
  int rc = fs < 0 ? damaged(c, dpath, "has no dataspace") : XD_OK;
  for (hsize_t r0 = 0; rc == XD_OK && r0 < rows; r0 += block) {
    hsize_t nr = rows - r0 < block ? rows - r0 : block;
    hsize_t start[H5S_MAX_RANK] = {0}, count[H5S_MAX_RANK];
    for (int k = 0; k < rank; ++k) count[k] = dims[k];
    start[0] = r0, count[0] = nr;
    hsize_t m = nr * per_row;
    hid_t ms = H5Screate_simple(1, &m, NULL);
    if (rank == 0 ? H5Sselect_all(fs) < 0
                  : H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count,
                                        NULL) < 0)
      rc = damaged(c, dpath, "cannot be selected");
    else if (H5Dread(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, buf) < 0)
      rc = damaged(c, dpath, "cannot be read (a chunk does not decode)");
    H5Sclose(ms);
    for (hsize_t k = 0; rc == XD_OK && k < m; ++k) {
      double v = buf[k];
      if (fill && v == XD_FILL_VALUE) continue;
      if (!isfinite(v) || v < lo || v > hi) {
        char why[160];
        snprintf(why, sizeof why, "holds %g at row %llu%s", v,
                 (unsigned long long)(r0 + k / per_row),
                 isfinite(v) ? " (out of range)" : "");
        rc = damaged(c, dpath, why);
      }
    }
  }
  if (fs >= 0) H5Sclose(fs);
  free(buf);
  return rc;
}

int xd_h5_check_numbers(const xd_h5_ctx *c, hid_t loc, const char *dpath,
                        int rank, hsize_t rows, hsize_t ncols, double lo,
                        double hi) {
  if (H5Lexists(loc, dpath, H5P_DEFAULT) <= 0)
    return xd_error_set(c->err, XD_ERR_INPUT,
                        "%s: dataset %s%s is missing: the file is damaged or "
                        "not one this program wrote",
                        c->file, dpath[0] == '/' ? "" : "/", dpath);
  hid_t ds = H5Dopen2(loc, dpath, H5P_DEFAULT);
  if (ds < 0) return damaged(c, dpath, "cannot be opened");
  hid_t t = H5Dget_type(ds), sp = H5Dget_space(ds);
  H5T_class_t cl = t >= 0 ? H5Tget_class(t) : H5T_NO_CLASS;
  int r = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
  hsize_t dims[H5S_MAX_RANK] = {0};
  if (r > 0) H5Sget_simple_extent_dims(sp, dims, NULL);
  int rc = XD_OK;
  char why[160];
  if (cl != H5T_FLOAT && cl != H5T_INTEGER)
    rc = damaged(c, dpath, "is not numeric");
  else if (r < 0 || (rank >= 0 && r != rank)) {
    snprintf(why, sizeof why, "has rank %d, not %d", r, rank);
    rc = damaged(c, dpath, why);
  } else if (r > 0 && rows && dims[0] < rows) {
    snprintf(why, sizeof why, "has %llu rows, fewer than the %llu of its "
             "cycles", (unsigned long long)dims[0], (unsigned long long)rows);
    rc = damaged(c, dpath, why);
  } else if (r == 2 && ncols && dims[1] != ncols) {
    snprintf(why, sizeof why, "has %llu columns, not the %llu of /mesh/x",
             (unsigned long long)dims[1], (unsigned long long)ncols);
    rc = damaged(c, dpath, why);
  } else if (H5Aexists(ds, "_FillValue") > 0 && !has_fill(ds)) {
    rc = damaged(c, dpath, "has a _FillValue attribute other than the one "
                 "this program writes (9.9692099683868690e+36)");
  } else {
    hsize_t nrows = r == 0 ? 1 : (rows ? rows : dims[0]);
    if (r == 0) dims[0] = 1;
    rc = check_values(c, ds, dpath, r, dims, nrows, lo, hi);
  }
  if (t >= 0) H5Tclose(t);
  if (sp >= 0) H5Sclose(sp);
  H5Dclose(ds);
  return rc;
}

/* A string dataset: its values can be read. */
static int check_strings(const xd_h5_ctx *c, hid_t ds, const char *dpath,
                         hid_t t) {
  hid_t sp = H5Dget_space(ds);
  hssize_t n = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
  int rc = n < 0 ? damaged(c, dpath, "has no dataspace") : XD_OK;
  if (rc == XD_OK && n > 0 && H5Tis_variable_str(t) > 0) {
    char **v = calloc((size_t)n, sizeof *v);
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5Tget_cset(t));
    if (!v) rc = xd_error_set(c->err, XD_ERR_NOMEM, "out of memory");
    else if (H5Dread(ds, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
      rc = damaged(c, dpath, "cannot be read");
    else
      H5Dvlen_reclaim(mt, sp, H5P_DEFAULT, v);
    H5Tclose(mt);
    free(v);
  } else if (rc == XD_OK && n > 0) {
    size_t sz = H5Tget_size(t);
    char *v = sz ? malloc((size_t)n * sz) : NULL;
    if (!v) rc = xd_error_set(c->err, XD_ERR_NOMEM, "out of memory");
    else if (H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
      rc = damaged(c, dpath, "cannot be read");
    free(v);
  }
  if (sp >= 0) H5Sclose(sp);
  return rc;
}

typedef struct {
  const xd_h5_ctx *c;
  const char *skip; /* a group left to the caller, or NULL */
  int rc;
} tree_ctx;

typedef struct {
  const xd_h5_ctx *c;
  const char *obj; /* the object's path, for messages */
  int rc;
} attr_ctx;

/* A numeric attribute: every value finite (a _FillValue is checked with
 * its dataset). */
static herr_t visit_attr(hid_t loc, const char *name, const H5A_info_t *info,
                         void *data) {
  (void)info;
  attr_ctx *A = data;
  if (strcmp(name, "_FillValue") == 0) return 0;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  hid_t t = a >= 0 ? H5Aget_type(a) : -1, sp = a >= 0 ? H5Aget_space(a) : -1;
  H5T_class_t cl = t >= 0 ? H5Tget_class(t) : H5T_NO_CLASS;
  hssize_t n = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
  if (a < 0 || n < 0) {
    A->rc = xd_error_set(A->c->err, XD_ERR_INPUT, "%s: attribute %s of %s "
                         "cannot be opened: the file is damaged",
                         A->c->file, name, A->obj);
  } else if ((cl == H5T_FLOAT || cl == H5T_INTEGER) && n > 0 && n <= 65536) {
    double *v = malloc((size_t)n * sizeof *v);
    if (!v)
      A->rc = xd_error_set(A->c->err, XD_ERR_NOMEM, "out of memory");
    else if (H5Aread(a, H5T_NATIVE_DOUBLE, v) < 0)
      A->rc = xd_error_set(A->c->err, XD_ERR_INPUT, "%s: attribute %s of %s "
                           "cannot be read: the file is damaged",
                           A->c->file, name, A->obj);
    for (hssize_t k = 0; v && A->rc == XD_OK && k < n; ++k)
      if (!isfinite(v[k]))
        A->rc = xd_error_set(A->c->err, XD_ERR_INPUT,
                             "%s: attribute %s of %s holds %g: the file is "
                             "damaged or not one this program wrote",
                             A->c->file, name, A->obj, v[k]);
    free(v);
  }
  if (t >= 0) H5Tclose(t);
  if (sp >= 0) H5Sclose(sp);
  if (a >= 0) H5Aclose(a);
  return A->rc == XD_OK ? 0 : 1;
}

static herr_t visit(hid_t obj, const char *name, const H5O_info_t *info,
                    void *data) {
  tree_ctx *T = data;
  char opath[1024];
  snprintf(opath, sizeof opath, "%s%s", name[0] == '.' ? "" : "/",
           name[0] == '.' ? "/" : name);
  attr_ctx A = {T->c, opath, XD_OK};
  hsize_t idx = 0;
  if (H5Aiterate_by_name(obj, name, H5_INDEX_NAME, H5_ITER_NATIVE, &idx,
                         visit_attr, &A, H5P_DEFAULT) < 0 &&
      A.rc == XD_OK)
    A.rc = xd_error_set(T->c->err, XD_ERR_INPUT, "%s: the attributes of %s "
                        "cannot be listed: the file is damaged",
                        T->c->file, opath);
  if ((T->rc = A.rc) != XD_OK) return 1;
  if (info->type != H5O_TYPE_DATASET) return 0;
  size_t ns = T->skip ? strlen(T->skip) : 0;
  if (ns && strncmp(name, T->skip, ns) == 0 &&
      (name[ns] == '/' || name[ns] == '\0'))
    return 0;
  char dpath[1024];
  snprintf(dpath, sizeof dpath, "/%s", name);
  hid_t ds = H5Dopen2(obj, name, H5P_DEFAULT);
  if (ds < 0) {
    T->rc = damaged(T->c, dpath, "cannot be opened");
    return 1;
  }
  hid_t t = H5Dget_type(ds);
  H5T_class_t cl = t >= 0 ? H5Tget_class(t) : H5T_NO_CLASS;
  if (cl == H5T_FLOAT || cl == H5T_INTEGER)
    T->rc = xd_h5_check_numbers(T->c, obj, name, -1, 0, 0, -HUGE_VAL,
                                HUGE_VAL);
  else if (cl == H5T_STRING)
    T->rc = check_strings(T->c, ds, dpath, t);
  else
    T->rc = damaged(T->c, dpath, "is of a type this program does not write");
  if (t >= 0) H5Tclose(t);
  H5Dclose(ds);
  return T->rc == XD_OK ? 0 : 1;
}

int xd_h5_check_tree(const xd_h5_ctx *c, hid_t file, const char *skip) {
  tree_ctx T = {c, skip, XD_OK};
  herr_t r = H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &T,
                       H5O_INFO_BASIC);
  if (T.rc != XD_OK) return T.rc;
  if (r < 0)
    return xd_error_set(c->err, XD_ERR_INPUT,
                        "%s: its objects cannot be listed: the file is "
                        "damaged",
                        c->file);
  return XD_OK;
}
