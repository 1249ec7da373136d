/* crossdyn sweeps: one case's record. The status file DIR/case-NNNN.status
 * (text, written as .tmp and renamed) is what the process that ran the case
 * knew: done or failed with its message, wall time, host, rank; the
 * headline metrics are read back from the case's HDF5 file. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <hdf5.h>

#include "sweep/sweep_impl.h"
#include "core/number_impl.h"

#define STATUS_MAGIC "crossdyn-sweep-status 1"

double xd_sweep_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void xd_sweep_case_path(const char *dir, size_t i, const char *suffix,
                        char *buf, size_t n) {
  snprintf(buf, n, "%s/case-%04zu%s", dir, i, suffix);
}

int xd_sweep_make_dir(const char *dir, xd_error *err) {
  struct stat st;
  if (stat(dir, &st) == 0) {
    if (S_ISDIR(st.st_mode)) return XD_OK;
    return xd_error_set(err, XD_ERR_INPUT,
                        "-o %s: exists and is not a directory", dir);
  }
  if (mkdir(dir, 0777) == 0 || errno == EEXIST) return XD_OK;
  return xd_error_set(err, XD_ERR_IO, "cannot create directory '%s': %s", dir,
                      strerror(errno));
}

const char *xd_sweep_status_name(xd_sweep_status s) {
  switch (s) {
  case XD_SWEEP_DONE: return "done";
  case XD_SWEEP_FAILED: return "failed";
  case XD_SWEEP_INTERRUPTED: return "interrupted";
  default: return "not run";
  }
}

static void clear_metrics(xd_sweep_result *r) {
  r->peak_contact_force = r->max_support_load = NAN;
  r->contact_force_first = r->contact_force_last = NAN;
  r->nose_settlement = NAN;
  r->passes = -1;
  free(r->snapshot_cycle);
  free(r->snapshot_nose_settlement);
  r->snapshot_cycle = r->snapshot_nose_settlement = NULL;
  r->n_snapshots = 0;
}

void xd_sweep_result_reset(xd_sweep_result *r) {
  clear_metrics(r);
  r->status = XD_SWEEP_NOT_RUN;
  r->code = 0;
  r->message[0] = r->host[0] = '\0';
  r->wall_time = NAN;
  r->rank = -1;
}

xd_sweep_result *xd_sweep_results_create(size_t n, xd_error *err) {
  xd_sweep_result *r = xd_calloc(n ? n : 1, sizeof *r, err);
  for (size_t i = 0; r && i < n; ++i) xd_sweep_result_reset(&r[i]);
  return r;
}

void xd_sweep_results_free(xd_sweep_result **r, size_t n) {
  if (!r || !*r) return;
  for (size_t i = 0; i < n; ++i) clear_metrics(&(*r)[i]);
  free(*r);
  *r = NULL;
}

/* ---- metrics from the case file ---- */

/* A dataset of doubles (any rank), *n values, rows = dims[0]; 0 when
 * absent, 1 read, -1 on failure. */
static int read_doubles(hid_t f, const char *path, double **v, size_t *n,
                        size_t *rows) {
  *v = NULL;
  *n = *rows = 0;
  if (H5Lexists(f, path, H5P_DEFAULT) <= 0) return 0;
  hid_t ds = H5Dopen2(f, path, H5P_DEFAULT);
  if (ds < 0) return -1;
  hid_t sp = H5Dget_space(ds);
  hsize_t dims[4] = {1, 1, 1, 1};
  int rank = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
  int rc = -1;
  if (rank >= 0 && rank <= 4) {
    H5Sget_simple_extent_dims(sp, dims, NULL);
    size_t total = 1;
    for (int k = 0; k < rank; ++k) total *= (size_t)dims[k];
    *v = calloc(total ? total : 1, sizeof **v);
    if (*v && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                      *v) >= 0) {
      *n = total;
      *rows = rank ? (size_t)dims[0] : 1;
      rc = 1;
    }
  }
  if (sp >= 0) H5Sclose(sp);
  H5Dclose(ds);
  if (rc < 0) free(*v), *v = NULL;
  return rc;
}

static double max_finite(const double *v, size_t n) {
  double m = NAN;
  for (size_t i = 0; i < n; ++i)
    if (isfinite(v[i]) && !(v[i] <= m)) m = v[i];
  return m;
}

static size_t nose_node(hid_t f) {
  double *x = NULL, *xn = NULL;
  size_t n = 0, nn = 0, rows = 0, best = 0;
  read_doubles(f, "/mesh/x", &x, &n, &rows);
  read_doubles(f, "/input/parameters/geometry/nose_position", &xn, &nn,
               &rows);
  for (size_t i = 1; x && xn && nn == 1 && i < n; ++i)
    if (fabs(x[i] - xn[0]) < fabs(x[best] - xn[0])) best = i;
  free(x);
  free(xn);
  return best;
}

static int longterm_metrics(hid_t f, xd_sweep_result *r, const double *cyc,
                            size_t n_s) {
  double *v = NULL;
  size_t n = 0, rows = 0;
  int ok = 1;
  if (read_doubles(f, "/longterm/contact_force_max", &v, &n, &rows) == 1 &&
      n == n_s && n) {
    r->peak_contact_force = max_finite(v, n);
    r->contact_force_first = v[0], r->contact_force_last = v[n - 1];
  }
  free(v);
  if (read_doubles(f, "/longterm/passes", &v, &n, &rows) == 1 && n)
    r->passes = (long)v[n - 1];
  free(v);
  if (read_doubles(f, "/longterm/support_load_max", &v, &n, &rows) == 1)
    r->max_support_load = max_finite(v, n);
  free(v);
  size_t p = nose_node(f);
  r->snapshot_cycle = calloc(n_s, sizeof *r->snapshot_cycle);
  r->snapshot_nose_settlement = calloc(n_s, sizeof *r->snapshot_cycle);
  if (!r->snapshot_cycle || !r->snapshot_nose_settlement) return -1;
  ok = read_doubles(f, "/longterm/settlement", &v, &n, &rows) == 1 &&
       rows == n_s && n_s && n % n_s == 0 && p < n / n_s;
  for (size_t s = 0; ok && s < n_s; ++s) {
    r->snapshot_cycle[s] = cyc[s];
    r->snapshot_nose_settlement[s] = v[s * (n / n_s) + p];
  }
  free(v);
  if (!ok) return -1;
  r->n_snapshots = n_s;
  r->nose_settlement = r->snapshot_nose_settlement[n_s - 1];
  return 0;
}

static void pass_metrics(hid_t f, xd_sweep_result *r) {
  double *v = NULL;
  size_t n = 0, rows = 0;
  if (read_doubles(f, "/pass/contact_force", &v, &n, &rows) == 1)
    r->peak_contact_force = max_finite(v, n);
  free(v);
  if (read_doubles(f, "/pass/support_load_max", &v, &n, &rows) == 1)
    r->max_support_load = max_finite(v, n);
  free(v);
}

int xd_sweep_read_metrics(const char *path, xd_sweep_result *r,
                          xd_error *err) {
  clear_metrics(r);
  H5E_auto2_t func;
  void *data;
  H5Eget_auto2(H5E_DEFAULT, &func, &data);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  int rc = f < 0 ? -1 : 0;
  double *cyc = NULL;
  size_t n_s = 0, rows = 0;
  if (rc == 0 && read_doubles(f, "/longterm/cycle", &cyc, &n_s, &rows) == 1 &&
      n_s)
    rc = longterm_metrics(f, r, cyc, n_s);
  else if (rc == 0)
    pass_metrics(f, r);
  free(cyc);
  if (f >= 0) H5Fclose(f);
  H5Eset_auto2(H5E_DEFAULT, func, data);
  if (rc != 0)
    return xd_error_set(err, XD_ERR_IO,
                        "cannot read the metrics of '%s' (not a complete "
                        "crossdyn output)",
                        path);
  return XD_OK;
}

/* ---- the status file ---- */

static void put(FILE *f, const char *key, double v) {
  fprintf(f, "%s %.17g\n", key, v);
}

int xd_sweep_write_status(xd_partial *claim, const xd_sweep_result *r,
                          xd_error *err) {
  FILE *f = fopen(claim->path, "w");
  if (!f)
    return xd_partial_end(claim, xd_error_set(err, XD_ERR_IO,
                                              "cannot write '%s': %s",
                                              claim->path, strerror(errno)),
                          err);
  fprintf(f, "%s\nstatus %d\ncode %d\n", STATUS_MAGIC, (int)r->status,
          r->code);
  put(f, "wall_time", r->wall_time);
  fprintf(f, "host %s\nrank %d\n", r->host, r->rank);
  put(f, "peak_contact_force", r->peak_contact_force);
  put(f, "max_support_load", r->max_support_load);
  put(f, "contact_force_first", r->contact_force_first);
  put(f, "contact_force_last", r->contact_force_last);
  put(f, "nose_settlement", r->nose_settlement);
  fprintf(f, "passes %ld\nsnapshots %zu\n", r->passes, r->n_snapshots);
  for (size_t s = 0; s < r->n_snapshots; ++s)
    fprintf(f, "%.17g %.17g\n", r->snapshot_cycle[s],
            r->snapshot_nose_settlement[s]);
  fprintf(f, "message %s\n", r->message);
  int bad = ferror(f);
  if (fclose(f) != 0 || bad)
    return xd_partial_end(claim, xd_error_set(err, XD_ERR_IO,
                                              "cannot write '%s': %s",
                                              claim->path, strerror(errno)),
                          err);
  return xd_partial_end(claim, XD_OK, err);
}

/* A number as xd_sweep_write_status writes it (%.17g, or "nan" for a
 * metric the file lacks): 0, or -1 when it does not parse whole. */
static int parse_number(const char *num, double *v) {
  if (strcmp(num, "nan") == 0 || strcmp(num, "-nan") == 0) {
    *v = NAN;
    return 0;
  }
  return xd_number_parse(num, v);
}

static int get_double(FILE *f, const char *key, double *v) {
  char k[64];
  char num[64];
  if (fscanf(f, "%63s %63s", k, num) != 2 || strcmp(k, key) != 0) return -1;
  return parse_number(num, v);
}

static int read_snapshots(FILE *f, xd_sweep_result *r) {
  size_t n = 0;
  if (fscanf(f, " snapshots %zu", &n) != 1 || n > 100000) return -1;
  if (!n) return 0;
  r->snapshot_cycle = calloc(n, sizeof *r->snapshot_cycle);
  r->snapshot_nose_settlement = calloc(n, sizeof *r->snapshot_cycle);
  if (!r->snapshot_cycle || !r->snapshot_nose_settlement) return -1;
  for (size_t s = 0; s < n; ++s) {
    char a[64], b[64];
    if (fscanf(f, "%63s %63s", a, b) != 2 ||
        parse_number(a, &r->snapshot_cycle[s]) ||
        parse_number(b, &r->snapshot_nose_settlement[s]))
      return -1;
  }
  r->n_snapshots = n;
  return 0;
}

static int parse_status(FILE *f, xd_sweep_result *r) {
  char line[128];
  int st = 0;
  if (!fgets(line, sizeof line, f) || strncmp(line, STATUS_MAGIC,
                                              strlen(STATUS_MAGIC)) != 0)
    return -1;
  if (fscanf(f, " status %d code %d", &st, &r->code) != 2 || st < 0 ||
      st > 3)
    return -1;
  r->status = (xd_sweep_status)st;
  if (get_double(f, "wall_time", &r->wall_time) ||
      fscanf(f, " host %63s rank %d", r->host, &r->rank) != 2)
    return -1;
  if (strcmp(r->host, "rank") == 0) return -1;
  if (get_double(f, "peak_contact_force", &r->peak_contact_force) ||
      get_double(f, "max_support_load", &r->max_support_load) ||
      get_double(f, "contact_force_first", &r->contact_force_first) ||
      get_double(f, "contact_force_last", &r->contact_force_last) ||
      get_double(f, "nose_settlement", &r->nose_settlement) ||
      fscanf(f, " passes %ld", &r->passes) != 1 || read_snapshots(f, r))
    return -1;
  if (fscanf(f, " message") != 0) return -1;
  if (!fgets(r->message, sizeof r->message, f)) r->message[0] = '\0';
  size_t n = strlen(r->message);
  if (n && r->message[n - 1] == '\n') r->message[--n] = '\0';
  memmove(r->message, r->message + (n && r->message[0] == ' '),
          n + 1 - (n && r->message[0] == ' '));
  return 0;
}

int xd_sweep_read_status(const xd_sweep *sw, const char *dir, size_t i,
                         xd_sweep_result *res, xd_error *err) {
  (void)sw;
  xd_sweep_result_reset(res);
  char path[XD_PATH_MAX + 32];
  xd_sweep_case_path(dir, i, ".status", path, sizeof path);
  FILE *f = fopen(path, "r");
  if (!f) return XD_OK;
  int bad = parse_status(f, res);
  fclose(f);
  if (!bad) return XD_OK;
  xd_sweep_result_reset(res);
  return xd_error_set(err, XD_ERR_IO, "'%s': not a sweep status file", path);
}
