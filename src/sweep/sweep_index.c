/* crossdyn sweeps: DIR/index.csv and DIR/index.h5, one row per case
 * (docs/sweeps.md, "Index"). Each is written as .partial and renamed, so a
 * reader never sees half an index. */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hdf5.h>
#include <hdf5_hl.h>

#include "crossdyn/version.h"
#include "core/partial_impl.h"
#include "io/h5util_impl.h"
#include "sweep/sweep_impl.h"

#define XD_CSV_SNAPSHOTS_MAX 200

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The union of the snapshot cycles of all cases, sorted. */
static double *snapshot_union(const xd_sweep_result *res, size_t n,
                              size_t *n_u) {
  size_t total = 0;
  for (size_t i = 0; i < n; ++i) total += res[i].n_snapshots;
  double *u = calloc(total ? total : 1, sizeof *u);
  *n_u = 0;
  if (!u) return NULL;
  for (size_t i = 0; i < n; ++i)
    for (size_t s = 0; s < res[i].n_snapshots; ++s)
      u[(*n_u)++] = res[i].snapshot_cycle[s];
  qsort(u, *n_u, sizeof *u, cmp_double);
  size_t m = 0;
  for (size_t k = 0; k < *n_u; ++k)
    if (!m || u[k] != u[m - 1]) u[m++] = u[k];
  *n_u = m;
  return u;
}

static double nose_at(const xd_sweep_result *r, double cycle) {
  for (size_t s = 0; s < r->n_snapshots; ++s)
    if (r->snapshot_cycle[s] == cycle) return r->snapshot_nose_settlement[s];
  return NAN;
}

/* The value of key k in case i as given ("" when the case does not set it). */
static const char *given(const xd_sweep *sw, size_t i, size_t k, char *buf,
                         size_t n) {
  size_t len = strlen(sw->keys[k]);
  buf[0] = '\0';
  for (size_t j = 0; j < sw->cases[i].n; ++j) {
    const char *o = sw->cases[i].ov[j];
    if (strncmp(o, sw->keys[k], len) == 0 && o[len] == '=') {
      snprintf(buf, n, "%s", o + len + 1);
      break;
    }
  }
  return buf;
}

static void overrides_text(const xd_sweep *sw, size_t i, char *buf,
                           size_t n) {
  size_t len = 0;
  buf[0] = '\0';
  for (size_t j = 0; j < sw->cases[i].n && len < n; ++j)
    len += (size_t)snprintf(buf + len, n - len, "%s%s", j ? "; " : "",
                            sw->cases[i].ov[j]);
}

/* ---- CSV ---- */

static void csv_text(FILE *f, const char *s) {
  if (!strpbrk(s, ",\"\n")) {
    fputs(s, f);
    return;
  }
  fputc('"', f);
  for (; *s; ++s) {
    if (*s == '"') fputc('"', f);
    fputc(*s, f);
  }
  fputc('"', f);
}

static void csv_num(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, ",%.17g", v);
  else
    fputs(",nan", f);
}

static void csv_header(FILE *f, const xd_sweep *sw, const double *u,
                       size_t n_u) {
  fputs("index,status", f);
  for (size_t k = 0; k < sw->n_keys; ++k) { /* words and numbers: no unit */
    int no_unit = !sw->units[k][0] ||
                  (sw->n_cases && !isfinite(sw->cases[0].si[k]));
    if (no_unit)
      fprintf(f, ",%s", sw->keys[k]);
    else
      fprintf(f, ",%s [%s]", sw->keys[k], sw->units[k]);
  }
  fputs(",peak_contact_force [N],max_support_load [N/m],"
        "contact_force_first [N],contact_force_last [N],nose_settlement [m],"
        "passes",
        f);
  for (size_t s = 0; s < n_u; ++s) fprintf(f, ",nose_settlement@%.17g [m]", u[s]);
  fputs(",wall_time [s],host,rank,file,overrides,message\n", f);
}

static void csv_row(FILE *f, const xd_sweep *sw, size_t i,
                    const xd_sweep_result *r, const double *u, size_t n_u) {
  char buf[2048];
  fprintf(f, "%zu,%s", i, xd_sweep_status_name(r->status));
  for (size_t k = 0; k < sw->n_keys; ++k) {
    double v = sw->cases[i].si[k];
    if (isfinite(v))
      fprintf(f, ",%.17g", v);
    else {
      fputc(',', f);
      csv_text(f, given(sw, i, k, buf, sizeof buf));
    }
  }
  csv_num(f, r->peak_contact_force);
  csv_num(f, r->max_support_load);
  csv_num(f, r->contact_force_first);
  csv_num(f, r->contact_force_last);
  csv_num(f, r->nose_settlement);
  fprintf(f, ",%ld", r->passes);
  for (size_t s = 0; s < n_u; ++s) csv_num(f, nose_at(r, u[s]));
  csv_num(f, r->wall_time);
  fprintf(f, ",%s,%d,case-%04zu.h5,", r->host, r->rank, i);
  overrides_text(sw, i, buf, sizeof buf);
  csv_text(f, buf);
  fputc(',', f);
  csv_text(f, r->message);
  fputc('\n', f);
}

/* Close f and commit w (two sweeps on one DIR write the index in turn:
 * XD_PARTIAL_WAIT). */
static int commit(xd_partial *w, FILE *f, xd_error *err) {
  int bad = ferror(f);
  if (fclose(f) != 0) bad = 1;
  int rc = bad ? xd_error_set(err, XD_ERR_IO, "cannot write '%s': %s",
                              w->path, strerror(errno))
               : XD_OK;
  return xd_partial_end(w, rc, err);
}

int xd_sweep_write_index_csv(const xd_sweep *sw, const char *dir,
                             const xd_sweep_result *res, xd_error *err) {
  char path[XD_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/index.csv", dir);
  size_t n_u = 0;
  double *u = snapshot_union(res, sw->n_cases, &n_u);
  if (!u) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (index)");
  if (n_u > XD_CSV_SNAPSHOTS_MAX) n_u = 0; /* in index.h5 only */
  xd_partial w;
  int rc = xd_partial_begin(&w, path, XD_PARTIAL_WAIT, err);
  FILE *f = rc == XD_OK ? fopen(w.path, "w") : NULL;
  if (!f) {
    free(u);
    return rc != XD_OK ? rc
                       : xd_partial_end(&w, xd_error_set(err, XD_ERR_IO,
                                                         "cannot write '%s': %s",
                                                         w.path, strerror(errno)),
                                        err);
  }
  csv_header(f, sw, u, n_u);
  for (size_t i = 0; i < sw->n_cases; ++i) csv_row(f, sw, i, &res[i], u, n_u);
  free(u);
  return commit(&w, f, err);
}

/* ---- HDF5 ---- */

typedef struct {
  hid_t file;
  int failed;
} h5w;

static void attr_string(h5w *w, hid_t obj, const char *name, const char *v) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0 || H5Awrite(a, t, &v) < 0) w->failed = 1;
  if (a >= 0) H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
}

static hid_t dataset(h5w *w, hid_t loc, const char *name, hid_t type,
                     int rank, const hsize_t *dims) {
  hid_t sp = rank ? H5Screate_simple(rank, dims, NULL) : H5Screate(H5S_SCALAR);
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t ds = H5Dcreate2(loc, name, type, sp, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  H5Sclose(sp);
  if (ds < 0) w->failed = 1;
  return ds;
}

/* A value not known (a single pass has no first or last snapshot, a case
 * not run no metrics) is written as XD_FILL_VALUE, and the dataset carries
 * the _FillValue attribute (docs/output.md, "Missing values"): never NaN. */
static void put_doubles(h5w *w, const char *name, const double *v, int rank,
                        const hsize_t *dims, const char *units,
                        const char *long_name) {
  hid_t ds = dataset(w, w->file, name, H5T_NATIVE_DOUBLE, rank, dims);
  if (ds < 0) return;
  size_t n = rank ? (size_t)dims[0] * (rank > 1 ? (size_t)dims[1] : 1) : 1;
  xd_h5_ctx c = {name, NULL};
  const double *out = v;
  double *buf = NULL;
  int filled = 0;
  if (xd_h5_finite(&c, name, v, n, 1, &out, &buf, &filled) != XD_OK ||
      H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
    w->failed = 1;
  free(buf);
  if (filled && xd_h5_attr_fill(&c, ds, name) != XD_OK) w->failed = 1;
  attr_string(w, ds, "units", units && units[0] ? units : "1"); /* CF */
  attr_string(w, ds, "long_name", long_name);
  H5Dclose(ds);
}

static void put_longs(h5w *w, const char *name, const long long *v, size_t n,
                      const char *long_name) {
  hsize_t dims[1] = {n};
  hid_t ds = dataset(w, w->file, name, H5T_STD_I64LE, 1, dims);
  if (ds < 0) return;
  if (H5Dwrite(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
    w->failed = 1;
  attr_string(w, ds, "units", "1");
  attr_string(w, ds, "long_name", long_name);
  H5Dclose(ds);
}

/* n strings over the cases, or one scalar string when rank is 0 */
static void put_strings_rank(h5w *w, const char *name, const char **v,
                             int rank, size_t n, const char *long_name) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  hsize_t dims[1] = {n};
  hid_t ds = dataset(w, w->file, name, t, rank, dims);
  if (ds >= 0) {
    if (n && H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
      w->failed = 1;
    /* text: long_name only (CF gives strings no units) */
    attr_string(w, ds, "long_name", long_name);
    H5Dclose(ds);
  }
  H5Tclose(t);
}

static void put_strings(h5w *w, const char *name, const char **v, size_t n,
                        const char *long_name) {
  put_strings_rank(w, name, v, 1, n, long_name);
}

typedef struct {
  size_t n;
  double *d;
  long long *l;
  const char **s;
  char **own; /* owned strings */
} columns;

static int columns_alloc(columns *c, size_t n, xd_error *err) {
  memset(c, 0, sizeof *c);
  c->n = n;
  c->d = xd_calloc(n + 1, sizeof *c->d, err);
  c->l = xd_calloc(n + 1, sizeof *c->l, err);
  c->s = xd_calloc(n + 1, sizeof *c->s, err);
  c->own = xd_calloc(n + 1, sizeof *c->own, err);
  return c->d && c->l && c->s && c->own ? XD_OK : XD_ERR_NOMEM;
}

static void columns_free(columns *c) {
  for (size_t i = 0; c->own && i < c->n; ++i) free(c->own[i]);
  free(c->d);
  free(c->l);
  free(c->s);
  free(c->own);
}

static void put_metric(h5w *w, columns *c, const xd_sweep_result *res,
                       size_t off, const char *name, const char *units,
                       const char *long_name) {
  for (size_t i = 0; i < c->n; ++i)
    c->d[i] = *(const double *)((const char *)&res[i] + off);
  hsize_t dims[1] = {c->n};
  put_doubles(w, name, c->d, 1, dims, units, long_name);
}

static void write_case_columns(h5w *w, const xd_sweep *sw,
                               const xd_sweep_result *res, columns *c) {
  size_t n = c->n;
  char buf[2048];
  for (size_t i = 0; i < n; ++i) c->l[i] = (long long)i;
  /* at the root, so that every group's datasets reach it as their
   * dimension (netCDF looks for dimensions in the group and its parents) */
  put_longs(w, "/case", c->l, n, "case index (file case-NNNN.h5)");
  for (size_t i = 0; i < n; ++i) c->s[i] = xd_sweep_status_name(res[i].status);
  put_strings(w, "/cases/status", c->s, n, "done, failed, interrupted, not run");
  for (size_t i = 0; i < n; ++i) c->s[i] = res[i].message;
  put_strings(w, "/cases/message", c->s, n, "the failure's message");
  for (size_t i = 0; i < n; ++i) c->s[i] = res[i].host;
  put_strings(w, "/cases/host", c->s, n, "host that ran the case");
  for (size_t i = 0; i < n; ++i) c->l[i] = res[i].rank;
  put_longs(w, "/cases/rank", c->l, n, "MPI rank that ran the case");
  for (size_t i = 0; i < n; ++i) {
    overrides_text(sw, i, buf, sizeof buf);
    free(c->own[i]);
    c->own[i] = xd_sweep_strdup(buf, NULL);
    c->s[i] = c->own[i] ? c->own[i] : "";
  }
  put_strings(w, "/cases/overrides", c->s, n, "the case's overrides");
  put_metric(w, c, res, offsetof(xd_sweep_result, wall_time),
             "/cases/wall_time", "s", "wall time of the case's run");
}

static void write_axes(h5w *w, const xd_sweep *sw, columns *c) {
  char name[XD_NAME_MAX + 16], buf[2048];
  for (size_t k = 0; k < sw->n_keys; ++k) {
    int numeric = 1;
    for (size_t i = 0; i < c->n; ++i) {
      c->d[i] = sw->cases[i].si[k];
      numeric &= isfinite(c->d[i]);
    }
    snprintf(name, sizeof name, "/axes/%s", sw->keys[k]);
    if (numeric) {
      hsize_t dims[1] = {c->n};
      put_doubles(w, name, c->d, 1, dims, sw->units[k], "resolved value, SI");
      continue;
    }
    for (size_t i = 0; i < c->n; ++i) {
      free(c->own[i]);
      c->own[i] = xd_sweep_strdup(given(sw, i, k, buf, sizeof buf), NULL);
      c->s[i] = c->own[i] ? c->own[i] : "";
    }
    put_strings(w, name, c->s, c->n, "value as given");
  }
}

static void write_metrics(h5w *w, const xd_sweep_result *res, columns *c) {
  const struct {
    size_t off;
    const char *name, *units, *long_name;
  } m[] = {
      {offsetof(xd_sweep_result, peak_contact_force),
       "/metrics/peak_contact_force", "N", "peak contact force F_C"},
      {offsetof(xd_sweep_result, max_support_load),
       "/metrics/max_support_load", "N/m", "max support load, eq. (44)"},
      {offsetof(xd_sweep_result, contact_force_first),
       "/metrics/contact_force_first", "N",
       "peak contact force of the first snapshot's pass"},
      {offsetof(xd_sweep_result, contact_force_last),
       "/metrics/contact_force_last", "N",
       "peak contact force of the last snapshot's pass"},
      {offsetof(xd_sweep_result, nose_settlement), "/metrics/nose_settlement",
       "m", "settlement at the node nearest the nose, last cycle"},
  };
  for (size_t k = 0; k < sizeof m / sizeof m[0]; ++k) {
    put_metric(w, c, res, m[k].off, m[k].name, m[k].units, m[k].long_name);
    /* CF: the maxima over a pass's time t (and x, for the support load) */
    const char *cm = k == 1 ? "t: maximum x: maximum" : k < 4 ? "t: maximum"
                                                              : NULL;
    hid_t ds = cm ? H5Dopen2(w->file, m[k].name, H5P_DEFAULT) : -1;
    if (ds >= 0) {
      attr_string(w, ds, "cell_methods", cm);
      H5Dclose(ds);
    } else if (cm) {
      w->failed = 1;
    }
  }
  for (size_t i = 0; i < c->n; ++i) c->l[i] = res[i].passes;
  put_longs(w, "/metrics/passes", c->l, c->n,
            "dynamic passes of the lifecycle (-1: none)");
}

static void write_snapshots(h5w *w, const xd_sweep_result *res, size_t n,
                            const double *u, size_t n_u, double *grid) {
  hsize_t d1[1] = {n_u}, d2[2] = {n, n_u};
  put_doubles(w, "/metrics/snapshot_cycle", u, 1, d1, "1",
              "snapshot cycles of any case");
  for (size_t i = 0; i < n; ++i)
    for (size_t s = 0; s < n_u; ++s) grid[i * n_u + s] = nose_at(&res[i], u[s]);
  put_doubles(w, "/metrics/nose_settlement_at", grid, 2, d2, "m",
              "settlement at the nose at each snapshot cycle (_FillValue: none)");
}

/* Dimension scales, so that netCDF readers (xarray with netcdf4 or
 * h5netcdf) see one dimension over the cases and one over the snapshot
 * cycles: /case the scale of the first dimension of every
 * dataset of /cases, /axes and /metrics over the cases,
 * /metrics/snapshot_cycle of the second of /metrics/nose_settlement_at. */
typedef struct {
  h5w *w;
  hid_t scale;
  hsize_t n;
} attach_ctx;

static herr_t attach_case(hid_t g, const char *name, const H5L_info_t *info,
                          void *op) {
  attach_ctx *a = op;
  (void)info;
  hid_t ds = H5Dopen2(g, name, H5P_DEFAULT);
  if (ds < 0) return 0;
  hid_t sp = H5Dget_space(ds);
  hsize_t dims[H5S_MAX_RANK] = {0};
  int rank = sp >= 0 ? H5Sget_simple_extent_dims(sp, dims, NULL) : -1;
  if (rank >= 1 && dims[0] == a->n && H5DSis_scale(ds) <= 0 &&
      H5DSattach_scale(ds, a->scale, 0) < 0)
    a->w->failed = 1;
  if (sp >= 0) H5Sclose(sp);
  H5Dclose(ds);
  return 0;
}

static void write_scales(h5w *w, size_t n) {
  hid_t cs = H5Dopen2(w->file, "/case", H5P_DEFAULT);
  hid_t ss = H5Dopen2(w->file, "/metrics/snapshot_cycle", H5P_DEFAULT);
  hid_t at = H5Dopen2(w->file, "/metrics/nose_settlement_at", H5P_DEFAULT);
  if (cs < 0 || ss < 0 || at < 0 || H5DSset_scale(cs, "case") < 0 ||
      H5DSset_scale(ss, "snapshot_cycle") < 0 ||
      H5DSattach_scale(at, ss, 1) < 0)
    w->failed = 1;
  attach_ctx a = {w, cs, (hsize_t)n};
  const char *groups[] = {"/cases", "/axes", "/metrics"};
  for (size_t k = 0; cs >= 0 && !w->failed && k < 3; ++k) {
    if (H5Lexists(w->file, groups[k], H5P_DEFAULT) <= 0) continue;
    hid_t g = H5Gopen2(w->file, groups[k], H5P_DEFAULT);
    if (g < 0 || H5Literate(g, H5_INDEX_NAME, H5_ITER_NATIVE, NULL,
                            attach_case, &a) < 0)
      w->failed = 1;
    if (g >= 0) H5Gclose(g);
  }
  if (at >= 0) H5Dclose(at);
  if (ss >= 0) H5Dclose(ss);
  if (cs >= 0) H5Dclose(cs);
}

static void write_root(h5w *w, const xd_sweep *sw) {
  char utc[32];
  time_t now = time(NULL);
  struct tm tm;
  if (!gmtime_r(&now, &tm) ||
      !strftime(utc, sizeof utc, "%Y-%m-%dT%H:%M:%SZ", &tm))
    snprintf(utc, sizeof utc, "unknown");
  attr_string(w, w->file, "crossdyn_version", xd_version());
  attr_string(w, w->file, "git_commit", xd_git_commit());
  attr_string(w, w->file, "created_utc", utc);
  attr_string(w, w->file, "sweep_name", sw->name);
  char text[1024];
  attr_string(w, w->file, "Conventions", "CF-1.8");
  snprintf(text, sizeof text, "crossdyn sweep %s: index of its cases",
           sw->name);
  attr_string(w, w->file, "title", text);
  snprintf(text, sizeof text, "crossdyn %s (git %s)", xd_version(),
           xd_git_commit());
  attr_string(w, w->file, "source", text);
  snprintf(text, sizeof text, "%s: crossdyn sweep (index of %s)", utc,
           sw->name);
  attr_string(w, w->file, "history", text);
  const char *t = sw->text; /* a scalar: no dimension */
  put_strings_rank(w, "/sweep_file", &t, 0, 1, "the sweep file verbatim");
}

static int write_h5(const xd_sweep *sw, const char *tmp,
                    const xd_sweep_result *res, xd_error *err) {
  size_t n_u = 0;
  double *u = snapshot_union(res, sw->n_cases, &n_u);
  double *grid = u ? calloc(sw->n_cases * n_u + 1, sizeof *grid) : NULL;
  columns c;
  int rc = columns_alloc(&c, sw->n_cases, err);
  if (rc == XD_OK && !grid) rc = xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  h5w w = {-1, 0};
  if (rc == XD_OK) {
    xd_h5_ctx hc = {tmp, err};
    w.file = xd_h5_create_partial(&hc, tmp, H5P_DEFAULT, H5P_DEFAULT);
    w.failed = w.file < 0;
  }
  if (rc == XD_OK && !w.failed) {
    write_root(&w, sw);
    write_case_columns(&w, sw, res, &c);
    write_axes(&w, sw, &c);
    write_metrics(&w, res, &c);
    write_snapshots(&w, res, sw->n_cases, u, n_u, grid);
    write_scales(&w, sw->n_cases);
  }
  if (w.file >= 0 && H5Fclose(w.file) < 0) w.failed = 1;
  if (rc == XD_OK && w.failed)
    rc = xd_error_set(err, XD_ERR_IO, "cannot write '%s'", tmp);
  columns_free(&c);
  free(u);
  free(grid);
  return rc;
}

int xd_sweep_write_index(const xd_sweep *sw, const char *dir,
                         const xd_sweep_result *res, xd_error *err) {
  XD_TRY(xd_sweep_write_index_csv(sw, dir, res, err));
  char path[XD_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/index.h5", dir);
  xd_partial part;
  XD_TRY(xd_partial_begin(&part, path, XD_PARTIAL_WAIT, err));
  H5E_auto2_t func;
  void *data;
  H5Eget_auto2(H5E_DEFAULT, &func, &data);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  int rc = write_h5(sw, part.path, res, err);
  H5Eset_auto2(H5E_DEFAULT, func, data);
  return xd_partial_end(&part, rc, err);
}
