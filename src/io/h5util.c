/* crossdyn: small HDF5 helpers for io/output. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hdf5.h>
#include <hdf5_hl.h>

#include "crossdyn/version.h"
#include "io/h5util_impl.h"

#define XD_H5_CHUNK_MAX 4096

/* The sentinel XD_H5_TEXT: compared by address. */
const char xd_h5_text_units[] = "";

void xd_h5_quiet_begin(xd_h5_quiet *q) {
  q->saved = H5Eget_auto2(H5E_DEFAULT, &q->func, &q->data) >= 0;
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

void xd_h5_quiet_end(const xd_h5_quiet *q) {
  if (q->saved)
    H5Eset_auto2(H5E_DEFAULT, q->func, q->data);
}

/* H5Ewalk2 callback: keep the innermost description (upward walk, n == 0). */
static herr_t innermost_cb(unsigned n, const H5E_error2_t *e, void *data) {
  char *buf = data;
  if (n == 0 && e && e->desc)
    snprintf(buf, 256, "%s", e->desc);
  return 0;
}

/* HDF5's reason for the last failure; the system's message when HDF5 quotes
 * one ("error message = '...'"). */
static void last_reason(char *buf, size_t n) {
  char raw[256] = "";
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_cb, raw);
  const char *key = "error message = '";
  const char *s = strstr(raw, key);
  if (s) {
    s += strlen(key);
    const char *e = strchr(s, '\'');
    size_t len = e ? (size_t)(e - s) : strlen(s);
    snprintf(buf, n, "%.*s", (int)len, s);
  } else {
    snprintf(buf, n, "%s", raw[0] ? raw : "HDF5 reported an error");
  }
}

void xd_h5_join(char *buf, size_t n, const char *loc, const char *name) {
  if (!loc)
    loc = "";
  size_t len = strlen(loc);
  if (!name || !name[0])
    snprintf(buf, n, "%s", len ? loc : "/");
  else if (len == 0)
    snprintf(buf, n, "/%s", name);
  else
    snprintf(buf, n, "%s%s%s", loc, loc[len - 1] == '/' ? "" : "/", name);
}

int xd_h5_fail(const xd_h5_ctx *c, int code, const char *what, const char *loc,
               const char *name) {
  char reason[256], obj[1024];
  last_reason(reason, sizeof reason);
  if (!loc && !name)
    return xd_error_set(c->err, code, "HDF5 output: cannot %s '%s': %s", what,
                        c->file, reason);
  xd_h5_join(obj, sizeof obj, loc, name);
  return xd_error_set(c->err, code, "HDF5 output: cannot %s '%s' in '%s': %s",
                      what, obj, c->file, reason);
}

hid_t xd_h5_create_partial(const xd_h5_ctx *c, const char *partial,
                           hid_t fcpl, hid_t fapl) {
  hid_t a = fapl == H5P_DEFAULT ? H5Pcreate(H5P_FILE_ACCESS) : H5Pcopy(fapl);
  hid_t f = -1;
  if (a >= 0 && H5Pset_file_locking(a, 0, 1) >= 0)
    f = H5Fcreate(partial, H5F_ACC_TRUNC, fcpl, a);
  if (f < 0) xd_h5_fail(c, XD_ERR_IO, "create the file", NULL, NULL);
  if (a >= 0) H5Pclose(a);
  return f;
}

/* Variable-length UTF-8 string type (caller closes); negative on failure. */
static hid_t vlen_utf8(void) {
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0)
    return t;
  if (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0) {
    H5Tclose(t);
    return -1;
  }
  return t;
}

/* Write one scalar attribute of file type ftype from *buf (memory type mtype).
 */
static int attr_write(const xd_h5_ctx *c, hid_t obj, const char *obj_path,
                      const char *name, hid_t ftype, hid_t mtype,
                      const void *buf) {
  char what[320];
  snprintf(what, sizeof what, "write attribute '%s' on", name);
  htri_t ex = H5Aexists(obj, name);
  if (ex < 0)
    return xd_h5_fail(c, XD_ERR_IO, what, obj_path, NULL);
  if (ex > 0 && H5Adelete(obj, name) < 0)
    return xd_h5_fail(c, XD_ERR_IO, what, obj_path, NULL);
  hid_t sp = H5Screate(H5S_SCALAR);
  if (sp < 0)
    return xd_h5_fail(c, XD_ERR_LIB, what, obj_path, NULL);
  int rc = XD_OK;
  hid_t a = H5Acreate2(obj, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0 || H5Awrite(a, mtype, buf) < 0)
    rc = xd_h5_fail(c, XD_ERR_IO, what, obj_path, NULL);
  if (a >= 0)
    H5Aclose(a);
  H5Sclose(sp);
  return rc;
}

int xd_h5_read_attr_string(hid_t obj, const char *name, char *buf, size_t n) {
  buf[0] = '\0';
  if (H5Aexists(obj, name) <= 0) return 0;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return -1;
  hid_t ft = H5Aget_type(a), sp = H5Aget_space(a);
  const int one = sp >= 0 && H5Sget_simple_extent_npoints(sp) == 1;
  if (sp >= 0) H5Sclose(sp);
  int rc = -1;
  if (one && ft >= 0 && H5Tget_class(ft) == H5T_STRING) {
    const int vlen = H5Tis_variable_str(ft) > 0;
    const size_t sz = vlen ? sizeof(char *) : H5Tget_size(ft) + 1;
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, vlen ? H5T_VARIABLE : sz);
    H5Tset_cset(mt, H5Tget_cset(ft));
    char *tmp = calloc(sz, 1), *vs = NULL;
    if (tmp && H5Aread(a, mt, vlen ? (void *)&vs : (void *)tmp) >= 0 &&
        (!vlen || vs)) {
      snprintf(buf, n, "%s", vlen ? vs : tmp);
      rc = 1;
    }
    if (vs) H5free_memory(vs);
    free(tmp);
    H5Tclose(mt);
  }
  if (ft >= 0) H5Tclose(ft);
  H5Aclose(a);
  return rc;
}

int xd_h5_attr_string(const xd_h5_ctx *c, hid_t obj, const char *obj_path,
                      const char *name, const char *value) {
  hid_t t = vlen_utf8();
  if (t < 0)
    return xd_h5_fail(c, XD_ERR_LIB, "make a string type for", obj_path, name);
  const char *v = value ? value : "";
  int rc = attr_write(c, obj, obj_path, name, t, t, &v);
  H5Tclose(t);
  return rc;
}

int xd_h5_attr_double(const xd_h5_ctx *c, hid_t obj, const char *obj_path,
                      const char *name, double value) {
  return attr_write(c, obj, obj_path, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                    &value);
}

int xd_h5_attr_int64(const xd_h5_ctx *c, hid_t obj, const char *obj_path,
                     const char *name, long long value) {
  return attr_write(c, obj, obj_path, name, H5T_STD_I64LE, H5T_NATIVE_LLONG,
                    &value);
}

int xd_h5_attr_units(const xd_h5_ctx *c, hid_t obj, const char *obj_path,
                     const char *units, const char *long_name) {
  /* CF: a dimensionless number has the unit "1"; text has no units */
  if (units != XD_H5_TEXT)
    XD_TRY(xd_h5_attr_string(c, obj, obj_path, "units",
                             units && units[0] ? units : "1"));
  return xd_h5_attr_string(c, obj, obj_path, "long_name", long_name);
}

const char *xd_h5_cell_methods_of(const char *name) {
  static const char *const max_names[] = {
      "support_load_max", "deflection_max", "support_load_prev",
      "load_history_max", "contact_force_max", NULL};
  if (!name) return NULL;
  for (size_t i = 0; max_names[i]; ++i)
    if (strcmp(name, max_names[i]) == 0) return "t: maximum";
  return strcmp(name, "deflection_min") == 0 ? "t: minimum" : NULL;
}

int xd_h5_attr_cell_methods(const xd_h5_ctx *c, hid_t ds, const char *path,
                            const char *name) {
  const char *m = xd_h5_cell_methods_of(name);
  return m ? xd_h5_attr_string(c, ds, path, "cell_methods", m) : XD_OK;
}

int xd_h5_attr_feature_type(const xd_h5_ctx *c, hid_t obj,
                            const char *obj_path, const char *type) {
  return xd_h5_attr_string(c, obj, obj_path, "featureType", type);
}

int xd_h5_attr_cf(const xd_h5_ctx *c, hid_t root, const char *title,
                  const char *command_line) {
  char source[256];
  snprintf(source, sizeof source, "crossdyn %s (git %s)", xd_version(),
           xd_git_commit());
  XD_TRY(xd_h5_attr_string(c, root, "/", "Conventions", "CF-1.8"));
  XD_TRY(xd_h5_attr_string(c, root, "/", "title", title ? title : "crossdyn"));
  XD_TRY(xd_h5_attr_string(c, root, "/", "source", source));
  htri_t has = H5Aexists(root, "history");
  if (has > 0) return XD_OK;
  char utc[32], *line = NULL;
  time_t now = time(NULL);
  struct tm tm;
  if (now == (time_t)-1 || !gmtime_r(&now, &tm) ||
      !strftime(utc, sizeof utc, "%Y-%m-%dT%H:%M:%SZ", &tm))
    snprintf(utc, sizeof utc, "unknown");
  const char *cmd = command_line ? command_line : "";
  size_t n = strlen(utc) + strlen(cmd) + 4;
  line = xd_calloc(n, 1, c->err);
  if (!line) return XD_ERR_NOMEM;
  snprintf(line, n, "%s: %s", utc, cmd);
  int rc = xd_h5_attr_string(c, root, "/", "history", line);
  free(line);
  return rc;
}

hid_t xd_h5_group(const xd_h5_ctx *c, hid_t file, const char *path) {
  hid_t g = H5Gopen2(file, path, H5P_DEFAULT);
  if (g >= 0)
    return g;
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  if (lcpl < 0 || H5Pset_create_intermediate_group(lcpl, 1) < 0) {
    xd_h5_fail(c, XD_ERR_LIB, "make a link property list for", path, NULL);
    if (lcpl >= 0)
      H5Pclose(lcpl);
    return -1;
  }
  g = H5Gcreate2(file, path, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0)
    xd_h5_fail(c, XD_ERR_IO, "create group", path, NULL);
  H5Pclose(lcpl);
  return g;
}

enum { XD_H5_CONV_BUFFER = 64 * 1024 };

/* Create a scalar dataset of ftype, write *buf, add units and long_name. */
static int scalar_dataset(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                          const char *name, hid_t ftype, hid_t mtype,
                          const void *buf, const char *units,
                          const char *long_name) {
  char path[1024];
  xd_h5_join(path, sizeof path, loc_path, name);
  hid_t sp = H5Screate(H5S_SCALAR);
  if (sp < 0)
    return xd_h5_fail(c, XD_ERR_LIB, "make a dataspace for", path, NULL);
  int rc = XD_OK;
  hid_t d =
      H5Dcreate2(loc, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  /* HDF5's type-conversion buffer (a string is converted) is 1 MiB by
   * default, zeroed on every write: 64 KiB is plenty for one element */
  hid_t xfer = H5Pcreate(H5P_DATASET_XFER);
  if (xfer < 0 || H5Pset_buffer(xfer, XD_H5_CONV_BUFFER, NULL, NULL) < 0)
    rc = xd_h5_fail(c, XD_ERR_LIB, "make a transfer property list for", path,
                    NULL);
  if (rc == XD_OK &&
      (d < 0 || H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, xfer, buf) < 0))
    rc = xd_h5_fail(c, XD_ERR_IO, "write dataset", path, NULL);
  if (xfer >= 0)
    H5Pclose(xfer);
  if (rc == XD_OK)
    rc = xd_h5_attr_units(c, d, path, units, long_name);
  if (d >= 0)
    H5Dclose(d);
  H5Sclose(sp);
  return rc;
}

int xd_h5_dataset_string(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                         const char *name, const char *text,
                         const char *long_name) {
  hid_t t = vlen_utf8();
  if (t < 0)
    return xd_h5_fail(c, XD_ERR_LIB, "make a string type for", loc_path, name);
  const char *v = text ? text : "";
  int rc = scalar_dataset(c, loc, loc_path, name, t, t, &v, XD_H5_TEXT,
                          long_name);
  H5Tclose(t);
  return rc;
}

int xd_h5_dataset_scalar(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                         const char *name, double value, const char *units,
                         const char *long_name) {
  return scalar_dataset(c, loc, loc_path, name, H5T_IEEE_F64LE,
                        H5T_NATIVE_DOUBLE, &value, units, long_name);
}

int xd_h5_dataset_int64(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                        const char *name, long long value,
                        const char *long_name) {
  return scalar_dataset(c, loc, loc_path, name, H5T_STD_I64LE,
                        H5T_NATIVE_LLONG, &value, "1", long_name);
}

/* Dataset creation properties: chunked + shuffle + deflate when extendible. */
static hid_t dcpl_1d(size_t n, int extendible) {
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (dcpl < 0 || !extendible)
    return dcpl;
  hsize_t chunk = n < 1 ? 1 : (n > XD_H5_CHUNK_MAX ? XD_H5_CHUNK_MAX : n);
  if (H5Pset_chunk(dcpl, 1, &chunk) < 0 || H5Pset_shuffle(dcpl) < 0 ||
      H5Pset_deflate(dcpl, 4) < 0) {
    H5Pclose(dcpl);
    return -1;
  }
  return dcpl;
}

int xd_h5_finite(const xd_h5_ctx *c, const char *path, const double *values,
                 size_t n, int fill, const double **out, double **buf,
                 int *filled) {
  *out = values, *buf = NULL, *filled = 0;
  size_t i = 0;
  while (i < n && isfinite(values[i])) ++i;
  if (i == n) return XD_OK;
  if (!fill)
    return xd_error_set(c->err, XD_ERR_SOLVER,
                        "%s: value %zu of %s is %g: not written (no output "
                        "holds NaN or inf)",
                        c->file, i, path, values[i]);
  *buf = malloc(n * sizeof **buf);
  if (!*buf) return xd_error_set(c->err, XD_ERR_NOMEM, "out of memory");
  for (size_t k = 0; k < n; ++k)
    (*buf)[k] = isfinite(values[k]) ? values[k] : XD_FILL_VALUE;
  *out = *buf, *filled = 1;
  return XD_OK;
}

int xd_h5_attr_fill(const xd_h5_ctx *c, hid_t ds, const char *ds_path) {
  return xd_h5_attr_double(c, ds, ds_path, "_FillValue", XD_FILL_VALUE);
}

hid_t xd_h5_dataset_1d(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                       const xd_h5_var *v, size_t n, int extendible) {
  char path[1024];
  xd_h5_join(path, sizeof path, loc_path, v->name);
  const double *values = NULL;
  double *buf = NULL;
  int filled = 0;
  if (xd_h5_finite(c, path, v->values, n, v->fill, &values, &buf, &filled) !=
      XD_OK)
    return -1;
  hsize_t dims = n, maxdims = extendible ? H5S_UNLIMITED : n;
  hid_t sp = H5Screate_simple(1, &dims, &maxdims);
  hid_t dcpl = dcpl_1d(n, extendible);
  hid_t d = -1;
  if (sp < 0 || dcpl < 0) {
    xd_h5_fail(c, XD_ERR_LIB, "make the dataspace of", path, NULL);
    goto done;
  }
  d = H5Dcreate2(loc, v->name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl,
                 H5P_DEFAULT);
  if (d < 0) {
    xd_h5_fail(c, XD_ERR_IO, "create dataset", path, NULL);
    goto done;
  }
  if ((filled || v->fill) && xd_h5_attr_fill(c, d, path) != XD_OK) {
    H5Dclose(d);
    d = -1;
    goto done;
  }
  if (n > 0 && H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                        values) < 0) {
    xd_h5_fail(c, XD_ERR_IO, "write dataset", path, NULL);
    H5Dclose(d);
    d = -1;
    goto done;
  }
  if (xd_h5_attr_units(c, d, path, v->units, v->long_name) != XD_OK) {
    H5Dclose(d);
    d = -1;
  }
done:
  free(buf);
  if (dcpl >= 0)
    H5Pclose(dcpl);
  if (sp >= 0)
    H5Sclose(sp);
  return d;
}

/* Chunks of whole rows, about 256 KiB each, shuffled and deflated. */
static hid_t dcpl_2d(size_t n0, size_t n1) {
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (dcpl < 0) return dcpl;
  size_t rows = (256u * 1024u / sizeof(double)) / (n1 ? n1 : 1);
  hsize_t chunk[2] = {rows < 1 ? 1 : (rows > n0 ? (n0 ? n0 : 1) : rows),
                      n1 ? n1 : 1};
  if (H5Pset_chunk(dcpl, 2, chunk) < 0 || H5Pset_shuffle(dcpl) < 0 ||
      H5Pset_deflate(dcpl, 4) < 0) {
    H5Pclose(dcpl);
    return -1;
  }
  return dcpl;
}

int xd_h5_dataset_2d(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                     const xd_h5_var *v, size_t n0, size_t n1, int compress,
                     hid_t scale0, hid_t scale1) {
  char p[1024];
  xd_h5_join(p, sizeof p, loc_path, v->name);
  const double *vals;
  double *buf = NULL;
  int filled = 0;
  XD_TRY(xd_h5_finite(c, p, v->values, n0 * n1, v->fill, &vals, &buf,
                      &filled));
  hsize_t dims[2] = {n0, n1};
  hid_t sp = H5Screate_simple(2, dims, NULL);
  hid_t dcpl = compress && n0 * n1 > 0 ? dcpl_2d(n0, n1)
                                   : H5Pcreate(H5P_DATASET_CREATE);
  hid_t d = sp >= 0 && dcpl >= 0
                ? H5Dcreate2(loc, v->name, H5T_IEEE_F64LE, sp, H5P_DEFAULT,
                             dcpl, H5P_DEFAULT)
                : -1;
  int rc = XD_OK;
  if (d < 0 || (n0 * n1 > 0 && H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
                                    H5P_DEFAULT, vals) < 0))
    rc = xd_h5_fail(c, XD_ERR_IO, "write dataset", p, NULL);
  if (rc == XD_OK) rc = xd_h5_attr_units(c, d, p, v->units, v->long_name);
  if (rc == XD_OK && (filled || v->fill)) rc = xd_h5_attr_fill(c, d, p);
  if (rc == XD_OK && (H5DSattach_scale(d, scale0, 0) < 0 ||
                      H5DSattach_scale(d, scale1, 1) < 0))
    rc = xd_h5_fail(c, XD_ERR_LIB, "attach the dimension scales to", p, NULL);
  if (d >= 0) H5Dclose(d);
  if (dcpl >= 0) H5Pclose(dcpl);
  if (sp >= 0) H5Sclose(sp);
  free(buf);
  return rc;
}

int xd_h5_set_scale(const xd_h5_ctx *c, hid_t ds, const char *ds_path,
                    const char *name) {
  if (H5DSset_scale(ds, name) < 0)
    return xd_h5_fail(c, XD_ERR_LIB, "make a dimension scale of", ds_path,
                      NULL);
  return XD_OK;
}

int xd_h5_attach(const xd_h5_ctx *c, hid_t ds, const char *ds_path,
                 hid_t scale) {
  if (H5DSattach_scale(ds, scale, 0) < 0)
    return xd_h5_fail(c, XD_ERR_LIB, "attach a dimension scale to", ds_path,
                      NULL);
  return XD_OK;
}

int xd_h5_dims(hid_t ds, int rank, hsize_t *dims) {
  hid_t sp = H5Dget_space(ds);
  if (sp < 0) return -1;
  int ok = H5Sget_simple_extent_ndims(sp) == rank &&
           H5Sget_simple_extent_dims(sp, dims, NULL) == rank;
  H5Sclose(sp);
  return ok ? 0 : -1;
}
