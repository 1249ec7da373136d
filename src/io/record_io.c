/* crossdyn: axle-box records on disk (docs/measurements.md): HDF5 /record
 * and CSV in, HDF5 out. Every value is converted to SI with the units the
 * file gives (udunits2); a bad record is XD_ERR_INPUT naming the file, the
 * dataset or column and the first bad row, and nothing is written. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hdf5.h>

#include "crossdyn/measure.h"
#include "crossdyn/version.h"
#include "core/partial_impl.h"
#include "io/h5util_impl.h"
#include "io/units_impl.h"

/* "g" is the gram to udunits; an accelerometer's g is standard gravity. */
static int is_gravity(const char *u) {
  return strcmp(u, "g") == 0 || strcmp(u, "g0") == 0 || strcmp(u, "gn") == 0;
}

/* The factor from unit `from` to si (the units here have no offset). */
static int unit_factor(xd_units *u, const char *from, const char *si,
                       const char *where, double *f, xd_error *err) {
  char why[512];
  if (strcmp(si, "m/s^2") == 0 && is_gravity(from)) {
    *f = 9.80665;
    return XD_OK;
  }
  if (xd_units_convert(u, 1.0, from, si, f, why, sizeof why) != XD_OK)
    return xd_error_set(err, XD_ERR_INPUT, "%s: %s", where, why);
  return XD_OK;
}

/* ---- HDF5 ---------------------------------------------------------------- */

static int attr_text(hid_t obj, const char *name, char *buf, size_t n) {
  buf[0] = '\0';
  if (H5Aexists(obj, name) <= 0) return 0;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return -1;
  hid_t sp = H5Aget_space(a); /* one value only, not an array */
  int scalar = sp >= 0 && H5Sget_simple_extent_type(sp) == H5S_SCALAR;
  if (sp >= 0) H5Sclose(sp);
  if (!scalar) {
    H5Aclose(a);
    return -1;
  }
  hid_t ft = H5Aget_type(a);
  int rc = -1;
  if (ft >= 0 && H5Tget_class(ft) == H5T_STRING) {
    if (H5Tis_variable_str(ft) > 0) {
      hid_t mt = H5Tcopy(H5T_C_S1);
      H5Tset_size(mt, H5T_VARIABLE);
      H5Tset_cset(mt, H5Tget_cset(ft));
      char *v = NULL;
      if (H5Aread(a, mt, &v) >= 0 && v) {
        snprintf(buf, n, "%s", v);
        rc = 1;
      }
      if (v) H5free_memory(v);
      H5Tclose(mt);
    } else {
      size_t sz = H5Tget_size(ft);
      char *tmp = calloc(sz + 1, 1);
      hid_t mt = H5Tcopy(H5T_C_S1);
      H5Tset_size(mt, sz);
      H5Tset_cset(mt, H5Tget_cset(ft));
      if (tmp && H5Aread(a, mt, tmp) >= 0) {
        snprintf(buf, n, "%s", tmp);
        rc = 1;
      }
      free(tmp);
      H5Tclose(mt);
    }
  } else if (ft >= 0 && H5Tget_class(ft) == H5T_FLOAT) {
    double v = NAN;
    if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0) {
      snprintf(buf, n, "%.17g", v);
      rc = 2; /* a bare number */
    }
  }
  if (ft >= 0) H5Tclose(ft);
  H5Aclose(a);
  return rc;
}

/* A 1-D double dataset /record/name in SI (its units attribute, or si when
 * it has none is an error unless allow_no_units). n_out: its length. */
static int read_channel(hid_t f, xd_units *u, const char *path,
                        const char *name, const char *si, double **out,
                        size_t *n_out, int *present, xd_error *err) {
  char where[XD_PATH_MAX + 64];
  snprintf(where, sizeof where, "%s: /record/%s", path, name);
  *out = NULL, *n_out = 0, *present = 0;
  char dpath[64];
  snprintf(dpath, sizeof dpath, "/record/%s", name);
  if (H5Lexists(f, dpath, H5P_DEFAULT) <= 0) return XD_OK;
  hid_t d = H5Dopen2(f, dpath, H5P_DEFAULT);
  if (d < 0) return xd_error_set(err, XD_ERR_INPUT, "%s: cannot open", where);
  hid_t sp = H5Dget_space(d);
  int rank = H5Sget_simple_extent_ndims(sp);
  hsize_t n = 0;
  int rc = XD_OK;
  if (rank == 0)
    n = 1;
  else if (rank == 1)
    H5Sget_simple_extent_dims(sp, &n, NULL);
  else
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: rank %d; expected 1", where,
                      rank);
  H5Sclose(sp);
  hid_t ft = rc == XD_OK ? H5Dget_type(d) : -1;
  if (rc == XD_OK && (ft < 0 || (H5Tget_class(ft) != H5T_FLOAT &&
                                 H5Tget_class(ft) != H5T_INTEGER)))
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: not numbers", where);
  if (ft >= 0) H5Tclose(ft);
  char units[128];
  if (rc == XD_OK && attr_text(d, "units", units, sizeof units) != 1)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: no units attribute; expected one such as '%s'",
                      where, si);
  double factor = 1.0;
  if (rc == XD_OK)
    rc = unit_factor(u, units, si, where, &factor, err);
  double *v = rc == XD_OK ? xd_calloc((size_t)n, sizeof *v, err) : NULL;
  if (rc == XD_OK && !v) rc = XD_ERR_NOMEM;
  if (rc == XD_OK &&
      H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: cannot read", where);
  char pos[16];
  if (rc == XD_OK && strcmp(name, "acceleration") == 0 &&
      attr_text(d, "positive", pos, sizeof pos) == 1) {
    if (strcmp(pos, "up") == 0)
      factor = -factor;
    else if (strcmp(pos, "down") != 0)
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: attribute positive = '%s'; expected 'down' or "
                        "'up'",
                        where, pos);
  }
  H5Dclose(d);
  if (rc != XD_OK) {
    free(v);
    return rc;
  }
  for (size_t k = 0; k < (size_t)n; ++k) v[k] *= factor;
  *out = v, *n_out = (size_t)n, *present = 1;
  return XD_OK;
}

/* Root attributes: crossing, tonnage (a quantity), date, nose_position. */
static int read_attributes(hid_t f, xd_units *u, xd_record *r,
                           xd_error *err) {
  hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  if (root < 0) return xd_error_set(err, XD_ERR_INPUT, "%s: no root", r->source);
  char buf[256], why[512];
  int rc = XD_OK, k;
  attr_text(root, "crossing", r->crossing, sizeof r->crossing);
  attr_text(root, "date", r->date, sizeof r->date);
  if ((k = attr_text(root, "tonnage", buf, sizeof buf)) == 1 &&
      xd_units_parse_quantity(u, buf, "kg", &r->tonnage, why, sizeof why) !=
          XD_OK)
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: attribute tonnage = '%s': %s",
                      r->source, buf, why);
  else if (k == 2)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: attribute tonnage = %s has no unit; expected a "
                      "quantity such as \"12.4 Mt\"",
                      r->source, buf);
  if (rc == XD_OK && (k = attr_text(root, "nose_position", buf, sizeof buf)) > 0) {
    if (k == 2) {
      r->nose_position = strtod(buf, NULL);
    } else if (xd_units_parse_quantity(u, buf, "m", &r->nose_position, why,
                                       sizeof why) != XD_OK) {
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: attribute nose_position = '%s': %s", r->source,
                        buf, why);
    }
  }
  H5Gclose(root);
  return rc;
}

static int build_record(const char *path, double *t, size_t nt, double *a,
                        size_t na, double *x, size_t nx, int has_x, double *v,
                        size_t nv, int has_v, xd_record **out,
                        xd_error *err) {
  if (nt < 2)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /record/t: %zu samples; expected at least 2",
                        path, nt);
  if (na != nt)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /record/acceleration has %zu rows, /record/t %zu",
                        path, na, nt);
  if (has_x && nx != nt)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /record/position has %zu rows, /record/t %zu",
                        path, nx, nt);
  if (has_v && nv != 1 && nv != nt)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /record/speed has %zu rows; expected 1 or %zu "
                        "(those of /record/t)",
                        path, nv, nt);
  XD_TRY(xd_record_create(nt, has_x, has_v ? nv : 0, out, err));
  xd_record *r = *out;
  memcpy(r->t, t, nt * sizeof *t);
  memcpy(r->a, a, nt * sizeof *a);
  if (has_x) memcpy(r->x, x, nt * sizeof *x);
  if (has_v) memcpy(r->v, v, nv * sizeof *v);
  snprintf(r->source, sizeof r->source, "%s", path);
  return XD_OK;
}

static int read_h5(const char *path, xd_units *u, xd_record **out,
                   xd_error *err) {
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    return xd_error_set(err, XD_ERR_INPUT, "%s: cannot open as HDF5", path);
  int rc = XD_OK;
  if (H5Lexists(f, "record", H5P_DEFAULT) <= 0)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: no group /record: not an axle-box record "
                      "(docs/measurements.md)",
                      path);
  double *t = NULL, *a = NULL, *x = NULL, *v = NULL;
  size_t nt = 0, na = 0, nx = 0, nv = 0;
  int ht = 0, ha = 0, hx = 0, hv = 0;
  if (rc == XD_OK) rc = read_channel(f, u, path, "t", "s", &t, &nt, &ht, err);
  if (rc == XD_OK && !ht)
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: no /record/t", path);
  if (rc == XD_OK)
    rc = read_channel(f, u, path, "acceleration", "m/s^2", &a, &na, &ha, err);
  if (rc == XD_OK && !ha)
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: no /record/acceleration", path);
  if (rc == XD_OK)
    rc = read_channel(f, u, path, "position", "m", &x, &nx, &hx, err);
  if (rc == XD_OK)
    rc = read_channel(f, u, path, "speed", "m/s", &v, &nv, &hv, err);
  if (rc == XD_OK)
    rc = build_record(path, t, nt, a, na, x, nx, hx, v, nv, hv, out, err);
  if (rc == XD_OK) rc = read_attributes(f, u, *out, err);
  free(t), free(a), free(x), free(v);
  H5Fclose(f);
  return rc;
}

/* ---- CSV ----------------------------------------------------------------- */

typedef struct {
  char name[64], unit[64];
} csv_col;

/* "name [unit]" */
static int parse_header_cell(const char *cell, csv_col *c) {
  while (isspace((unsigned char)*cell)) ++cell;
  const char *lb = strchr(cell, '['), *rb = lb ? strchr(lb, ']') : NULL;
  if (!lb || !rb) return 0;
  size_t nn = (size_t)(lb - cell);
  while (nn && isspace((unsigned char)cell[nn - 1])) --nn;
  if (nn == 0 || nn >= sizeof c->name || (size_t)(rb - lb - 1) >= sizeof c->unit)
    return 0;
  memcpy(c->name, cell, nn);
  c->name[nn] = '\0';
  memcpy(c->unit, lb + 1, (size_t)(rb - lb - 1));
  c->unit[rb - lb - 1] = '\0';
  return 1;
}

typedef struct {
  double *col[3];
  size_t n, cap;
  int idx_t, idx_a, idx_p; /* column of t, acceleration, position/speed */
  int is_speed;
  double factor[3];
} csv_data;

static int csv_header(const char *path, char *line, xd_units *u, csv_data *d,
                      xd_error *err) {
  csv_col cols[8];
  int nc = 0;
  d->idx_t = d->idx_a = d->idx_p = -1;
  for (char *cell = strtok(line, ",\r\n"); cell; cell = strtok(NULL, ",\r\n")) {
    if (nc == 8 || !parse_header_cell(cell, &cols[nc]))
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: line 1: header cell '%.40s': expected 'name "
                          "[unit]', e.g. 't [s], acceleration [m/s^2], "
                          "position [m]'",
                          path, cell);
    ++nc;
  }
  for (int i = 0; i < nc; ++i) {
    const char *nm = cols[i].name;
    if (strcmp(nm, "t") == 0) d->idx_t = i;
    else if (strcmp(nm, "acceleration") == 0) d->idx_a = i;
    else if (strcmp(nm, "position") == 0 || strcmp(nm, "speed") == 0) {
      d->idx_p = i;
      d->is_speed = strcmp(nm, "speed") == 0;
    } else
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: line 1: unknown column '%s'; expected t, "
                          "acceleration and position or speed",
                          path, nm);
  }
  if (d->idx_t < 0 || d->idx_a < 0 || d->idx_p < 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: line 1: expected the columns t, acceleration and "
                        "position (or speed)",
                        path);
  const int idx[3] = {d->idx_t, d->idx_a, d->idx_p};
  const char *si[3] = {"s", "m/s^2", d->is_speed ? "m/s" : "m"};
  for (int k = 0; k < 3; ++k) {
    char where[XD_PATH_MAX + 96];
    snprintf(where, sizeof where, "%s: line 1: column '%s [%s]'", path,
             cols[idx[k]].name, cols[idx[k]].unit);
    XD_TRY(unit_factor(u, cols[idx[k]].unit, si[k], where, &d->factor[k],
                       err));
  }
  return nc == 3 ? XD_OK
                 : xd_error_set(err, XD_ERR_INPUT,
                                "%s: line 1: %d columns; expected 3", path, nc);
}

static int csv_row(const char *path, size_t line_no, char *line, csv_data *d,
                   xd_error *err) {
  double v[3];
  char *s = line;
  for (int k = 0; k < 3; ++k) {
    char *end = NULL;
    v[k] = strtod(s, &end);
    const char *dg = s + strspn(s, " \t+-");
    if (end == s || (dg[0] == '0' && (dg[1] == 'x' || dg[1] == 'X')) ||
        !isfinite(v[k]))
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: line %zu (data row %zu), column %d: '%.*s' is "
                          "not a finite decimal number",
                          path, line_no, d->n + 1, k + 1,
                          (int)(strcspn(s, ",\r\n") < 30 ? strcspn(s, ",\r\n") : 30),
                          s);
    s = end + strspn(end, " \t");
    if (k < 2 && *s++ != ',')
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: line %zu: expected 3 comma-separated numbers",
                          path, line_no);
  }
  if (*s && *s != '\r' && *s != '\n')
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: line %zu: more than 3 values", path, line_no);
  if (d->n == d->cap) {
    size_t cap = d->cap ? 2 * d->cap : 4096;
    for (int k = 0; k < 3; ++k) {
      double *nb = realloc(d->col[k], cap * sizeof *nb);
      if (!nb) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (CSV)");
      d->col[k] = nb;
    }
    d->cap = cap;
  }
  const int idx[3] = {d->idx_t, d->idx_a, d->idx_p};
  for (int k = 0; k < 3; ++k) d->col[k][d->n] = v[idx[k]] * d->factor[k];
  d->n++;
  return XD_OK;
}

static int read_csv(const char *path, xd_units *u, xd_record **out,
                    xd_error *err) {
  FILE *f = fopen(path, "r");
  if (!f)
    return xd_error_set(err, XD_ERR_INPUT, "%s: cannot read (%s)", path,
                        strerror(errno));
  csv_data d;
  memset(&d, 0, sizeof d);
  char line[1024];
  size_t line_no = 0;
  int rc = XD_OK, have_header = 0;
  while (rc == XD_OK && fgets(line, sizeof line, f)) {
    ++line_no;
    if (line[0] == '#' || line[strspn(line, " \t\r\n")] == '\0') continue;
    if (!have_header) {
      rc = csv_header(path, line, u, &d, err);
      have_header = 1;
    } else {
      rc = csv_row(path, line_no, line, &d, err);
    }
  }
  fclose(f);
  if (rc == XD_OK && !have_header)
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: empty: no header line", path);
  if (rc == XD_OK)
    rc = build_record(path, d.col[0], d.n, d.col[1], d.n,
                      d.is_speed ? NULL : d.col[2], d.n, !d.is_speed,
                      d.is_speed ? d.col[2] : NULL, d.n, d.is_speed, out,
                      err);
  for (int k = 0; k < 3; ++k) free(d.col[k]);
  return rc;
}

/* ---- the reader ---------------------------------------------------------- */

static void apply_overrides(xd_record *r, const xd_record_params *o) {
  if (!o) return;
  if (o->crossing[0]) snprintf(r->crossing, sizeof r->crossing, "%s", o->crossing);
  if (o->date[0]) snprintf(r->date, sizeof r->date, "%s", o->date);
  if (isfinite(o->tonnage)) r->tonnage = o->tonnage;
  if (isfinite(o->nose_position)) r->nose_position = o->nose_position;
}

int xd_record_read(const char *path, const xd_record_params *overrides,
                   xd_record **out, xd_error *err) {
  *out = NULL;
  xd_units *u = NULL;
  XD_TRY(xd_units_create(&u, err));
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  int rc;
  if (H5Fis_hdf5(path) > 0) rc = read_h5(path, u, out, err);
  else rc = read_csv(path, u, out, err);
  xd_h5_quiet_end(&q);
  xd_units_destroy(&u);
  if (rc == XD_OK) {
    apply_overrides(*out, overrides);
    rc = xd_record_check(*out, err); /* at least 2 samples, t increasing */
    if (rc == XD_OK) rc = xd_record_check_limits(*out, err);
    if (rc == XD_OK) (*out)->fs = 1.0 / ((*out)->t[1] - (*out)->t[0]);
  }
  if (rc != XD_OK) xd_record_destroy(out);
  return rc;
}

/* ---- the writer ---------------------------------------------------------- */

static int write_channel(const xd_h5_ctx *c, hid_t g, const char *name,
                         const double *v, size_t n, const char *units,
                         const char *long_name, hid_t scale) {
  xd_h5_var var = {name, v, units, long_name, 0};
  hid_t d = xd_h5_dataset_1d(c, g, "/record", &var, n, 0);
  if (d < 0) return c->err && c->err->code ? c->err->code : XD_ERR_IO;
  int rc = XD_OK;
  char dpath[64];
  snprintf(dpath, sizeof dpath, "/record/%s", name);
  if (scale == -1) /* the time axis itself */
    rc = xd_h5_set_scale(c, d, dpath, name);
  else if (scale >= 0 && n > 1)
    rc = xd_h5_attach(c, d, dpath, scale);
  if (rc == XD_OK && strcmp(name, "acceleration") == 0)
    rc = xd_h5_attr_string(c, d, dpath, "positive", "down");
  H5Dclose(d);
  return rc;
}

static int write_root(const xd_h5_ctx *c, hid_t f, const xd_record *r,
                      const char *command_line) {
  hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  if (root < 0) return xd_h5_fail(c, XD_ERR_IO, "open group", "/", NULL);
  char ton[64], utc[32];
  time_t now = time(NULL);
  struct tm tm;
  if (now == (time_t)-1 || !gmtime_r(&now, &tm) ||
      !strftime(utc, sizeof utc, "%Y-%m-%dT%H:%M:%SZ", &tm))
    snprintf(utc, sizeof utc, "unknown");
  int rc = xd_h5_attr_string(c, root, "/", "crossing", r->crossing);
  if (rc == XD_OK && isfinite(r->tonnage)) {
    snprintf(ton, sizeof ton, "%.10g Mt", r->tonnage / 1e9);
    rc = xd_h5_attr_string(c, root, "/", "tonnage", ton);
  }
  if (rc == XD_OK) rc = xd_h5_attr_string(c, root, "/", "date", r->date);
  if (rc == XD_OK && isfinite(r->nose_position))
    rc = xd_h5_attr_double(c, root, "/", "nose_position", r->nose_position);
  if (rc == XD_OK)
    rc = xd_h5_attr_string(c, root, "/", "crossdyn_version", xd_version());
  if (rc == XD_OK)
    rc = xd_h5_attr_string(c, root, "/", "command_line",
                           command_line ? command_line : "");
  if (rc == XD_OK) rc = xd_h5_attr_string(c, root, "/", "created_utc", utc);
  if (rc == XD_OK)
    rc = xd_h5_attr_cf(c, root, "crossdyn record: axle-box acceleration",
                       command_line);
  if (rc == XD_OK) /* CF: one moving wheel's record */
    rc = xd_h5_attr_feature_type(c, root, "/", "trajectory");
  H5Gclose(root);
  return rc;
}

int xd_record_write(const char *path, const xd_record *r,
                    const char *command_line, xd_error *err) {
  XD_TRY(xd_record_check(r, err));
  xd_partial w;
  XD_TRY(xd_partial_begin(&w, path, 0, err));
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = {w.path, err};
  int rc = XD_OK;
  hid_t f = xd_h5_create_partial(&c, w.path, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) rc = XD_ERR_IO;
  hid_t g = rc == XD_OK ? xd_h5_group(&c, f, "/record") : -1;
  if (rc == XD_OK && g < 0) rc = XD_ERR_IO;
  hid_t ts = -1;
  if (rc == XD_OK) rc = write_channel(&c, g, "t", r->t, r->n, "s", "time", -1);
  if (rc == XD_OK && (ts = H5Dopen2(g, "t", H5P_DEFAULT)) < 0)
    rc = xd_h5_fail(&c, XD_ERR_IO, "open", "/record", "t");
  if (rc == XD_OK)
    rc = write_channel(&c, g, "acceleration", r->a, r->n, "m/s^2",
                       "vertical axle-box acceleration (positive downward)",
                       ts);
  if (rc == XD_OK && r->x)
    rc = write_channel(&c, g, "position", r->x, r->n, "m",
                       "position of the wheel along the crossing's x", ts);
  if (rc == XD_OK && r->v)
    rc = write_channel(&c, g, "speed", r->v, r->n_v, "m/s",
                       "speed of the wheel", r->n_v == r->n ? ts : -2);
  if (ts >= 0) H5Dclose(ts);
  if (g >= 0) H5Gclose(g);
  if (rc == XD_OK) rc = write_root(&c, f, r, command_line);
  if (f >= 0 && H5Fclose(f) < 0 && rc == XD_OK)
    rc = xd_h5_fail(&c, XD_ERR_IO, "close", NULL, NULL);
  xd_h5_quiet_end(&q);
  return xd_partial_end(&w, rc, err);
}
