/* crossdyn predict: the cycles and tonnage at which a crossing reaches a
 * maintenance limit, with a band from the fit's covariance (calibrate.h,
 * docs/calibration.md, "Prediction").
 *
 * One sweep: case 0 is the fitted case, cases 1..S the parameter samples
 * u_s = u + L z (L L^T = cov_u, the covariance in the fit's internal
 * coordinates u, z standard normal), each a lifecycle to max_cycles with
 * log-spaced snapshots. The crossing of the limit is interpolated linearly
 * in log(cycles) between snapshots (xd_calib_crossing). */
#include <errno.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "calibrate/calib_impl.h"
#include "crossdyn/case.h"
#include "crossdyn/params.h"
#include "core/partial_impl.h"
#include "io/h5util_impl.h"

#define NMAX XD_CALIB_MAX_PARAMS
#define SAMPLES_MAX 1000
/* log-spaced snapshots: 1.075 between two at 2e6 cycles. With 60 (1.28)
 * the validation's truth crossed its limit in the interval where its
 * settlement turns from flat to a wear-driven linear rise (1.56e6-2e6),
 * and the interpolated crossing was 3 % early against snapshots every 5e4
 * cycles: as wide as the band of four campaigns (docs/calibration.md) */
#define SNAPSHOTS 200
/* the band's nominal probability (the "5 %" and "95 %" ends) */
#define BAND_LEVEL 0.9

struct xd_prediction {
  xd_predict_options o;
  int has_fit;
  size_t n;                          /* fitted keys */
  char keys[NMAX][128], units[NMAX][64];
  double value[NMAX], cov[NMAX * NMAX], lo[NMAX], hi[NMAX];
  char *case_text;                   /* the fitted case (FIT.h5) */
  char case_file[XD_PATH_MAX + 16];  /* its copy in work_dir */
  int made_work;                     /* work_dir made by this prediction */
  double axle_load, max_cycles;
  size_t n_camp;                     /* campaigns of the fit (figure) */
  double *camp_tonnage, *camp_measured, *camp_fitted;
  size_t samples;
  double *theta;                     /* (1 + samples) x n */
  char **fixed;
  size_t n_fixed;
  /* results */
  size_t n_snap;
  double *cycle, *nose;              /* n_snap; (1 + samples) x n_snap */
  double *at;                        /* 1 + samples: cycles at the limit */
  double band_lo, band_hi, q_lo, q_hi; /* cycles; q: 5 % and 95 % nose */
  size_t n_reached;
  int ran;
};

/* ---- reading FIT.h5 ---- */

static int fit_error(const char *file, const char *what, xd_error *err) {
  return xd_error_set(err, XD_ERR_INPUT, "%s: %s", file, what);
}

static char *read_string(hid_t f, const char *path, int attr,
                         const char *name) {
  hid_t obj = attr ? H5Aopen_by_name(f, path, name, H5P_DEFAULT, H5P_DEFAULT)
                   : H5Dopen2(f, path, H5P_DEFAULT);
  if (obj < 0) return NULL;
  hid_t t = attr ? H5Aget_type(obj) : H5Dget_type(obj);
  hid_t sp = attr ? H5Aget_space(obj) : H5Dget_space(obj);
  /* one string: an array of them would be read past the buffer */
  const int one = sp >= 0 && H5Sget_simple_extent_npoints(sp) == 1;
  if (sp >= 0) H5Sclose(sp);
  char *s = NULL;
  if (one && t >= 0 && H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t)) {
    size_t len = H5Tget_size(t);
    hid_t mt = H5Tcopy(t);
    H5Tset_size(mt, len + 1);
    H5Tset_strpad(mt, H5T_STR_NULLTERM);
    s = calloc(len + 2, 1);
    if (s && (attr ? H5Aread(obj, mt, s)
                   : H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, s)) < 0) {
      free(s);
      s = NULL;
    }
    H5Tclose(mt);
  }
  if (t >= 0) H5Tclose(t);
  if (attr) H5Aclose(obj);
  else H5Dclose(obj);
  return s;
}

/* "a,b,c" into at most NMAX fields of width w; the count, or 0. */
static size_t split_list(const char *s, char *out, size_t w) {
  size_t n = 0;
  while (s && n < NMAX) {
    const char *c = strchr(s, ',');
    size_t len = c ? (size_t)(c - s) : strlen(s);
    if (len >= w) return 0;
    memcpy(out + n * w, s, len);
    out[n * w + len] = 0;
    n++;
    s = c ? c + 1 : NULL;
  }
  return s ? 0 : n;
}

static size_t dataset_len(hid_t f, const char *path) {
  int rank = 0;
  hsize_t d[2] = {0, 0};
  if (H5Lexists(f, path, H5P_DEFAULT) <= 0 ||
      H5LTget_dataset_ndims(f, path, &rank) < 0 || rank != 1 ||
      H5LTget_dataset_info(f, path, d, NULL, NULL) < 0)
    return 0;
  return (size_t)d[0];
}

/* Bad input unless every row of dataset path is a finite number (the fill
 * value included: these datasets have no missing values). */
static int finite_rows(const char *file, const char *path, const double *v,
                       size_t n, xd_error *err) {
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(v[i]) || fabs(v[i]) >= 0.5 * XD_FILL_VALUE)
      return xd_error_set(err, XD_ERR_INPUT, "%s: dataset %s, row %zu: %g is "
                          "not a finite number", file, path, i, v[i]);
  return XD_OK;
}

static int read_campaigns(xd_prediction *p, hid_t f, xd_error *err) {
  const char *file = p->o.fit_path;
  size_t nc = dataset_len(f, "/fit/tonnage");
  if (nc < 2) return fit_error(file, "dataset /fit/tonnage missing", err);
  p->n_camp = nc;
  p->camp_tonnage = calloc(3 * nc, sizeof *p->camp_tonnage);
  if (!p->camp_tonnage) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  p->camp_measured = p->camp_tonnage + nc, p->camp_fitted = p->camp_measured + nc;
  XD_TRY(xd_calib_h5_read_vec(f, file, "/fit/tonnage", p->camp_tonnage, nc, err));
  XD_TRY(xd_calib_h5_read_vec(f, file, "/fit/nose_depth_measured",
                              p->camp_measured, nc, err));
  XD_TRY(xd_calib_h5_read_vec(f, file, "/fit/nose_depth_fitted",
                              p->camp_fitted, nc, err));
  XD_TRY(finite_rows(file, "/fit/tonnage", p->camp_tonnage, nc, err));
  XD_TRY(finite_rows(file, "/fit/nose_depth_measured", p->camp_measured, nc,
                     err));
  return finite_rows(file, "/fit/nose_depth_fitted", p->camp_fitted, nc, err);
}

static int read_fit(xd_prediction *p, hid_t f, xd_error *err) {
  const char *file = p->o.fit_path;
  if (H5Lexists(f, "/fit", H5P_DEFAULT) <= 0)
    return fit_error(file, "no group /fit: not a FIT.h5 of crossdyn calibrate",
                     err);
  char *status = H5Aexists_by_name(f, "/fit", "status", H5P_DEFAULT) > 0
                     ? read_string(f, "/fit", 1, "status") : NULL;
  if (status && strcmp(status, "fit") != 0) {
    char *why = read_string(f, "/fit", 1, "refusal");
    int rc = xd_error_set(err, XD_ERR_INPUT,
                          "%s: attribute status of /fit is '%s': calibrate "
                          "found no fit (%s); expected a FIT.h5 of a fit",
                          file, status, why ? why : "no reason recorded");
    free(why), free(status);
    return rc;
  }
  free(status);
  char *keys = read_string(f, "/fit", 1, "keys");
  char *units = read_string(f, "/fit", 1, "units");
  size_t nk = keys ? split_list(keys, &p->keys[0][0], sizeof p->keys[0]) : 0;
  size_t nu = units ? split_list(units, &p->units[0][0], sizeof p->units[0]) : 0;
  if (units && !units[0]) nu = nk; /* all dimensionless */
  free(keys), free(units);
  if (!nk || nu != nk)
    return fit_error(file, "attributes keys and units of /fit missing or not "
                     "one per fitted key", err);
  p->n = nk;
  XD_TRY(xd_calib_h5_read_vec(f, file, "/fit/value", p->value, nk, err));
  XD_TRY(xd_calib_h5_read_vec(f, file, "/fit/covariance", p->cov, nk * nk, err));
  XD_TRY(xd_calib_h5_read_vec(f, file, "/fit/min", p->lo, nk, err));
  XD_TRY(xd_calib_h5_read_vec(f, file, "/fit/max", p->hi, nk, err));
  for (size_t j = 0; j < nk; ++j) { /* the _FillValue: no bound */
    if (fabs(p->lo[j]) >= 0.5 * XD_FILL_VALUE) p->lo[j] = -INFINITY;
    if (fabs(p->hi[j]) >= 0.5 * XD_FILL_VALUE) p->hi[j] = INFINITY;
  }
  for (size_t j = 0; j < nk; ++j)
    if (!isfinite(p->value[j]))
      return xd_error_set(err, XD_ERR_INPUT, "%s: dataset /fit/value, row "
                          "%zu (%s): not a finite number", file, j, p->keys[j]);
  if (H5LTget_attribute_double(f, "/fit", "axle_load", &p->axle_load) < 0 ||
      !(p->axle_load > 0.0))
    return fit_error(file, "attribute axle_load of /fit missing or not > 0", err);
  if (!(p->case_text = read_string(f, "/fit/case", 0, NULL)))
    return fit_error(file, "dataset /fit/case (the fitted case) missing", err);
  return read_campaigns(p, f, err);
}

static int load_fit(xd_prediction *p, xd_error *err) {
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  hid_t f = H5Fis_hdf5(p->o.fit_path) > 0
                ? H5Fopen(p->o.fit_path, H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
  xd_h5_quiet_end(&q);
  if (f < 0)
    return fit_error(p->o.fit_path, "cannot be opened as HDF5", err);
  int rc = read_fit(p, f, err);
  H5Fclose(f);
  return rc;
}

/* ---- the runs ---- */

static int add_fixed(xd_prediction *p, const char *s, xd_error *err) {
  return xd_calib_add_fixed(&p->fixed, &p->n_fixed, s, err);
}

/* The base case's parameters: longterm.cycles and the axle load. */
static int base(xd_prediction *p, xd_error *err) {
  const char *path = p->has_fit ? p->case_file : p->o.case_path;
  xd_case *cs = NULL;
  xd_params *par = calloc(1, sizeof *par);
  if (!par) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  int rc = path ? xd_case_load_file(path, &cs, err)
                : xd_case_load_default(&cs, err);
  for (size_t i = 0; rc == XD_OK && i < p->o.n_sets; ++i)
    rc = xd_case_set(cs, p->o.sets[i], err);
  if (rc == XD_OK) rc = xd_case_resolve(cs, par, NULL, err);
  if (rc == XD_OK) {
    if (!p->has_fit) p->axle_load = par->settlement.axle_load;
    p->max_cycles = p->o.max_cycles > 0.0
                        ? p->o.max_cycles
                        : fmax(1e6, 10.0 * par->longterm.cycles);
  }
  xd_case_destroy(&cs);
  free(par);
  return rc;
}

static int write_case_copy(xd_prediction *p, xd_error *err) {
  snprintf(p->case_file, sizeof p->case_file, "%s/fit.ini", p->o.work_dir);
  FILE *fp = fopen(p->case_file, "w");
  int bad = !fp || fputs(p->case_text, fp) < 0;
  int e = errno;
  if (fp && fclose(fp) != 0 && !bad) bad = 1, e = errno;
  if (bad)
    return xd_error_set(err, XD_ERR_IO, "%s: cannot write: %s", p->case_file,
                        strerror(e));
  return XD_OK;
}

/* Samples in u: u_s = u + L z; theta clamped to the fit's bounds. */
static int draw(xd_prediction *p, xd_error *err) {
  size_t n = p->n, S = p->samples;
  p->theta = calloc((1 + S) * (n ? n : 1), sizeof *p->theta);
  if (!p->theta) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  memcpy(p->theta, p->value, n * sizeof *p->value);
  if (!S) return XD_OK;
  xd_calib_map map[NMAX];
  double cov_u[NMAX * NMAX], L[NMAX * NMAX], u[NMAX];
  for (size_t j = 0; j < n; ++j) {
    xd_calib_map_init(&map[j], p->value[j], p->lo[j], p->hi[j]);
    u[j] = xd_calib_to_u(&map[j], p->value[j]);
  }
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      cov_u[i * n + j] = p->cov[i * n + j] /
                         (xd_calib_dtheta_du(&map[i], u[i]) *
                          xd_calib_dtheta_du(&map[j], u[j]));
  xd_error e2;
  xd_error_clear(&e2);
  int zero = 1; /* a fit with no residual: the band is the fit itself */
  for (size_t i = 0; i < n * n; ++i) zero &= cov_u[i] == 0.0;
  if (zero) memset(L, 0, sizeof L);
  else if (xd_calib_cholesky(cov_u, n, L, &e2) != XD_OK)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: dataset /fit/covariance is not positive definite "
                        "(the fit did not determine its parameters): no band; "
                        "give --set predict.samples=0 for the prediction "
                        "alone", p->o.fit_path);
  unsigned long long st = p->o.seed ? p->o.seed : 1;
  for (size_t s = 1; s <= S; ++s) {
    double z[NMAX];
    for (size_t j = 0; j < n; ++j) z[j] = xd_calib_normal(&st);
    for (size_t i = 0; i < n; ++i) {
      double us = u[i];
      for (size_t k = 0; k <= i; ++k) us += L[i * n + k] * z[k];
      p->theta[s * n + i] = xd_calib_to_theta(&map[i], us);
    }
  }
  return XD_OK;
}

static int create(xd_prediction *p, xd_error *err) {
  const xd_predict_options *o = &p->o;
  if (o->quantity != XD_PREDICT_NOSE_SETTLEMENT)
    return xd_error_set(err, XD_ERR_INPUT, "--limit: unknown quantity");
  if (!(o->limit > 0.0 && o->limit <= XD_PREDICT_LIMIT_MAX))
    return xd_error_set(err, XD_ERR_INPUT,
                        "--limit nose_settlement=%g m: expected a length > 0 "
                        "and at most %g m (deeper than any ballast layer)",
                        o->limit, XD_PREDICT_LIMIT_MAX);
  if (!(o->max_cycles >= 0.0 && o->max_cycles <= XD_MAX_CYCLES))
    return xd_error_set(err, XD_ERR_INPUT,
                        "--set predict.cycles=%g: expected cycles >= 1 and "
                        "at most %g",
                        o->max_cycles, XD_MAX_CYCLES);
  if (o->samples > SAMPLES_MAX || o->samples == 1)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--set predict.samples=%zu: expected 0 (no band) or "
                        "2 to %d", o->samples, SAMPLES_MAX);
  p->has_fit = o->fit_path != NULL;
  if (p->has_fit) XD_TRY(load_fit(p, err));
  p->samples = p->has_fit ? o->samples : 0;
  if (mkdir(o->work_dir, 0777) == 0) p->made_work = 1;
  else if (errno != EEXIST)
    return xd_error_set(err, XD_ERR_IO, "cannot create directory '%s': %s",
                        o->work_dir, strerror(errno));
  if (p->has_fit) XD_TRY(write_case_copy(p, err));
  XD_TRY(base(p, err));
  for (size_t i = 0; i < o->n_sets; ++i) XD_TRY(add_fixed(p, o->sets[i], err));
  char buf[128];
  snprintf(buf, sizeof buf, "longterm.cycles=%.15g", ceil(p->max_cycles));
  XD_TRY(add_fixed(p, buf, err));
  if (!xd_calib_has_set(o->sets, o->n_sets, "longterm.snapshots")) {
    snprintf(buf, sizeof buf, "longterm.snapshots=%d", SNAPSHOTS);
    XD_TRY(add_fixed(p, buf, err));
  }
  XD_TRY(draw(p, err));
  xd_sweep *sw = NULL; /* every run resolves: checked before anything runs */
  XD_TRY(xd_sweep_create(p->has_fit ? p->case_file : o->case_path,
                         (const char *const *)p->fixed, p->n_fixed, &sw, err));
  xd_sweep_destroy(&sw);
  return XD_OK;
}

int xd_prediction_create(const xd_predict_options *o, xd_prediction **out,
                         xd_error *err) {
  *out = NULL;
  xd_prediction *p = calloc(1, sizeof *p);
  if (!p) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  p->o = *o;
  p->band_lo = p->band_hi = NAN;
  int rc = create(p, err);
  if (rc != XD_OK && p->made_work) { /* bad input leaves nothing behind */
    if (p->case_file[0]) remove(p->case_file);
    rmdir(p->o.work_dir);
  }
  if (rc != XD_OK) xd_prediction_destroy(&p);
  *out = p;
  return rc;
}

void xd_prediction_destroy(xd_prediction **pp) {
  xd_prediction *p = *pp;
  if (!p) return;
  free(p->case_text);
  free(p->camp_tonnage);
  free(p->theta);
  xd_calib_free_paths(p->fixed, p->n_fixed);
  free(p->cycle), free(p->nose), free(p->at);
  free(p);
  *pp = NULL;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The band of v[0..S) (sorted in place): its order statistics of the
 * ranks of xd_calib_band_ranks at BAND_LEVEL, a prediction interval that
 * holds the truth with that probability when the fit's errors are those
 * of the covariance (docs/calibration.md, "The band"). */
static void order_band(double *v, size_t S, double *lo, double *hi) {
  size_t r_lo, r_hi;
  *lo = *hi = NAN;
  if (xd_calib_band_ranks(S, BAND_LEVEL, &r_lo, &r_hi) <= 0.0) return;
  qsort(v, S, sizeof *v, cmp_double);
  *lo = v[r_lo - 1], *hi = v[r_hi - 1];
}

static void band(xd_prediction *p) {
  size_t S = p->samples;
  if (!S) return;
  double *v = calloc(S, sizeof *v);
  if (!v) return;
  for (size_t s = 0; s < S; ++s) /* not reached: above every reached one */
    v[s] = isnan(p->at[1 + s]) ? INFINITY : p->at[1 + s];
  order_band(v, S, &p->band_lo, &p->band_hi);
  free(v);
}

static int collect(xd_prediction *p, const xd_sweep_result *res,
                   xd_error *err) {
  size_t N = 1 + p->samples, ns = res[0].n_snapshots;
  for (size_t i = 0; i < N; ++i)
    if (res[i].n_snapshots != ns || !ns)
      return xd_error_set(err, XD_ERR_SOLVER,
                          "%s/case-%04zu.h5: %zu snapshots, case 0 has %zu",
                          p->o.work_dir, i, res[i].n_snapshots, ns);
  p->n_snap = ns;
  p->cycle = malloc(ns * sizeof *p->cycle);
  p->nose = malloc(N * ns * sizeof *p->nose);
  p->at = malloc(N * sizeof *p->at);
  if (!p->cycle || !p->nose || !p->at)
    return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  memcpy(p->cycle, res[0].snapshot_cycle, ns * sizeof *p->cycle);
  p->n_reached = 0;
  for (size_t i = 0; i < N; ++i) {
    for (size_t s = 0; s < ns; ++s) {
      double v = res[i].snapshot_nose_settlement[s];
      if (!isfinite(v))
        return xd_error_set(err, XD_ERR_SOLVER, "%s/case-%04zu.h5: the nose "
                            "settlement at cycle %.0f is not finite",
                            p->o.work_dir, i, p->cycle[s]);
      p->nose[i * ns + s] = v;
    }
    double c = NAN;
    if (xd_calib_crossing(p->cycle, p->nose + i * ns, ns, p->o.limit, &c) != 0)
      c = NAN;
    p->at[i] = c;
    p->n_reached += i > 0 && !isnan(c);
  }
  band(p);
  return XD_OK;
}

static void override_text(const xd_prediction *p, size_t s, size_t j,
                          char *buf, size_t n) {
  snprintf(buf, n, "%s=%.17g%s%s", p->keys[j], p->theta[s * p->n + j],
           p->units[j][0] ? " " : "", p->units[j]);
}

int xd_prediction_run(xd_prediction *p, xd_error *err) {
  size_t N = 1 + p->samples;
  xd_sweep *sw = NULL;
  XD_TRY(xd_sweep_create(p->has_fit ? p->case_file : p->o.case_path,
                         (const char *const *)p->fixed, p->n_fixed, &sw, err));
  int rc = XD_OK;
  char ov[NMAX][256];
  const char *ovp[NMAX];
  for (size_t s = 0; rc == XD_OK && s < N; ++s) {
    for (size_t j = 0; j < p->n; ++j)
      override_text(p, s, j, ov[j], sizeof ov[j]), ovp[j] = ov[j];
    rc = xd_sweep_add_case(sw, ovp, p->n, NULL, err);
  }
  if (rc == XD_OK && p->o.progress) {
    fprintf(p->o.progress, "predict: %zu lifecycle runs to %.4g cycles "
            "(the fit%s) in %s\n", N, p->max_cycles,
            p->samples ? " and its parameter samples" : "", p->o.work_dir);
    fflush(p->o.progress);
  }
  xd_sweep_result *res = rc == XD_OK ? xd_sweep_results_create(N, err) : NULL;
  if (rc == XD_OK && !res) rc = XD_ERR_NOMEM;
  if (rc == XD_OK)
    rc = xd_calib_run_sweep(sw, p->o.work_dir, p->o.run, p->o.run_ctx,
                            p->o.sweep, p->o.barrier, p->o.stop, res, err);
  if (rc == XD_OK) rc = collect(p, res, err);
  p->ran = rc == XD_OK;
  xd_sweep_results_free(&res, N);
  xd_sweep_destroy(&sw);
  return rc;
}

double xd_prediction_cycles(const xd_prediction *p) {
  return p->ran ? p->at[0] : NAN;
}

void xd_prediction_band(const xd_prediction *p, double *lo, double *hi) {
  *lo = p->band_lo, *hi = p->band_hi;
}

/* ---- output ---- */

static double years(const xd_prediction *p, double cycles) {
  const double year = 365.25 * 86400.0;
  return p->o.daily_tonnage > 0.0
             ? cycles * p->axle_load / (p->o.daily_tonnage * year) : NAN;
}

static void print_at(const xd_prediction *p, FILE *f, const char *what,
                     double c) {
  if (isnan(c)) {
    fprintf(f, "  %s: not reached by %.4g cycles (%.4g Mt)\n", what,
            p->max_cycles, p->max_cycles * p->axle_load / 1e9);
    return;
  }
  if (isinf(c)) {
    fprintf(f, "  %s: beyond %.4g cycles (%.4g Mt)\n", what, p->max_cycles,
            p->max_cycles * p->axle_load / 1e9);
    return;
  }
  fprintf(f, "  %s: %.4g cycles, %.4g Mt", what, c, c * p->axle_load / 1e9);
  if (p->o.daily_tonnage > 0.0) fprintf(f, ", %.3g years", years(p, c));
  fprintf(f, "\n");
}

static const char *ordinal(size_t r) {
  if (r % 100 >= 11 && r % 100 <= 13) return "th";
  return r % 10 == 1 ? "st" : r % 10 == 2 ? "nd" : r % 10 == 3 ? "rd" : "th";
}

/* What the band is, in words ("the 1st and 20th smallest of the 20
 * samples, a prediction interval of probability 19/21"), for the summary
 * and band_definition; returns that probability. */
static double band_words(const xd_prediction *p, char *buf, size_t n) {
  size_t lo, hi;
  double cov = xd_calib_band_ranks(p->samples, BAND_LEVEL, &lo, &hi);
  snprintf(buf, n, "the %zu%s and %zu%s smallest of the %zu samples, a "
           "prediction interval of probability %zu/%zu", lo, ordinal(lo),
           hi, ordinal(hi), p->samples, hi - lo, p->samples + 1);
  return cov;
}

void xd_prediction_print(const xd_prediction *p, FILE *f) {
  fprintf(f, "predict: nose_settlement = %.6g mm, %zu lifecycle runs to %.4g "
          "cycles\n", 1e3 * p->o.limit, 1 + p->samples, p->max_cycles);
  print_at(p, f, p->has_fit ? "at the fit" : "the case", p->ran ? p->at[0] : NAN);
  if (p->samples) {
    char words[256];
    double cov = band_words(p, words, sizeof words);
    fprintf(f, "  band over %zu parameter samples (%zu reach the limit): "
            "%s (%.3f)%s:\n", p->samples, p->n_reached, words, cov,
            cov < BAND_LEVEL ? ", below 0.9: give predict.samples >= 19" : "");
    print_at(p, f, "  lower end", p->band_lo);
    print_at(p, f, "  upper end", p->band_hi);
  }
}

/* Non-finite values (a limit not reached, a band beyond the runs) as the
 * documented _FillValue (docs/output.md), never NaN or inf. */
static double filled(double v) { return isfinite(v) ? v : XD_FILL_VALUE; }

static int vec_fill(hid_t f, const char *path, const double *v, size_t n,
                    const char *units, const char *long_name) {
  double *w = malloc((n ? n : 1) * sizeof *w), fv = XD_FILL_VALUE;
  if (!w) return -1;
  for (size_t i = 0; i < n; ++i) w[i] = filled(v[i]);
  int bad = xd_calib_h5_vec(f, path, w, n, units, long_name) < 0;
  bad |= H5LTset_attribute_double(f, path, "_FillValue", &fv, 1) < 0;
  free(w);
  return bad ? -1 : 0;
}

static int attr_fill(hid_t f, const char *name, double v) {
  double w = filled(v);
  return H5LTset_attribute_double(f, "/predict", name, &w, 1) < 0 ? -1 : 0;
}

static int write_pred(const xd_prediction *p, hid_t f) {
  size_t N = 1 + p->samples, ns = p->n_snap, n = p->n;
  double *t = malloc((ns + N + 2 * ns) * sizeof *t);
  if (!t) return -1;
  double *tn = t + ns, *qlo = tn + N, *qhi = qlo + ns;
  for (size_t s = 0; s < ns; ++s) t[s] = p->cycle[s] * p->axle_load;
  for (size_t i = 0; i < N; ++i) tn[i] = p->at[i] * p->axle_load;
  double *col = malloc((p->samples ? p->samples : 1) * sizeof *col);
  for (size_t s = 0; col && s < ns; ++s) { /* the band of the curve */
    for (size_t i = 0; i < p->samples; ++i) col[i] = p->nose[(1 + i) * ns + s];
    order_band(col, p->samples, &qlo[s], &qhi[s]);
  }
  free(col);
  int bad = H5Gclose(H5Gcreate2(f, "/predict", H5P_DEFAULT, H5P_DEFAULT,
                                H5P_DEFAULT)) < 0;
  double lim = p->o.limit, mc = p->max_cycles, fv = XD_FILL_VALUE;
  int reached = !isnan(p->at[0]);
  bad |= H5LTset_attribute_string(f, "/predict", "quantity", "nose_settlement") < 0;
  bad |= H5LTset_attribute_double(f, "/predict", "limit", &lim, 1) < 0;
  bad |= H5LTset_attribute_string(f, "/predict", "limit_units", "m") < 0;
  bad |= H5LTset_attribute_double(f, "/predict", "max_cycles", &mc, 1) < 0;
  bad |= H5LTset_attribute_double(f, "/predict", "axle_load", &p->axle_load, 1) < 0;
  bad |= H5LTset_attribute_int(f, "/predict", "reached", &reached, 1) < 0;
  bad |= H5LTset_attribute_double(f, "/predict", "_FillValue", &fv, 1) < 0;
  bad |= attr_fill(f, "cycles_at_limit", p->at[0]);
  bad |= attr_fill(f, "band_cycles_5", p->band_lo);
  bad |= attr_fill(f, "band_cycles_95", p->band_hi);
  if (p->samples) {
    char def[256];
    double cov = band_words(p, def, sizeof def);
    bad |= H5LTset_attribute_double(f, "/predict", "band_coverage", &cov, 1) < 0;
    bad |= H5LTset_attribute_string(f, "/predict", "band_definition", def) < 0;
  }
  bad |= attr_fill(f, "daily_tonnage", p->o.daily_tonnage > 0 ? p->o.daily_tonnage : NAN);
  bad |= attr_fill(f, "years_at_limit", years(p, p->at[0]));
  bad |= attr_fill(f, "band_years_5", years(p, p->band_lo));
  bad |= attr_fill(f, "band_years_95", years(p, p->band_hi));
  bad |= xd_calib_h5_vec(f, "/predict/cycle", p->cycle, ns, "1", "snapshot load cycles");
  bad |= xd_calib_h5_vec(f, "/predict/tonnage", t, ns, "kg", "tonnage at the snapshots");
  bad |= xd_calib_h5_mat(f, "/predict/nose_settlement", p->nose, N, ns, "m",
                         "nose settlement; row 0 the fit, rows 1.. the samples");
  if (p->samples) {
    bad |= xd_calib_h5_vec(f, "/predict/nose_settlement_5", qlo, ns, "m", "the band's lower end over the samples (band_definition)");
    bad |= xd_calib_h5_vec(f, "/predict/nose_settlement_95", qhi, ns, "m", "the band's upper end over the samples (band_definition)");
  }
  bad |= vec_fill(f, "/predict/cycles_at_limit", p->at, N, "1",
                  "cycles at the limit (_FillValue: not reached); row 0 the fit");
  bad |= vec_fill(f, "/predict/tonnage_at_limit", tn, N, "kg",
                  "tonnage at the limit (_FillValue: not reached)");
  char keys[1024] = "", units[1024] = "";
  if (n) {
    for (size_t j = 0; j < n; ++j) {
      size_t a = strlen(keys), b = strlen(units);
      snprintf(keys + a, sizeof keys - a, "%s%s", j ? "," : "", p->keys[j]);
      snprintf(units + b, sizeof units - b, "%s%s", j ? "," : "", p->units[j]);
    }
    bad |= xd_calib_h5_mat(f, "/predict/value", p->theta, N, n, units,
                           "parameters of each run; row 0 the fit");
    bad |= H5LTset_attribute_string(f, "/predict/value", "keys", keys) < 0;
  }
  if (p->n_camp) {
    bad |= xd_calib_h5_vec(f, "/predict/campaign_tonnage", p->camp_tonnage, p->n_camp, "kg", "the fit's campaigns");
    bad |= xd_calib_h5_vec(f, "/predict/campaign_nose_depth_measured", p->camp_measured, p->n_camp, "m", "measured in-band nose depth growth D_k");
    bad |= xd_calib_h5_vec(f, "/predict/campaign_nose_depth_fitted", p->camp_fitted, p->n_camp, "m", "fitted D_k");
  }
  free(t);
  bad |= xd_calib_pred_scales(f, N, n, p->n_camp, p->samples > 0, keys) < 0;
  return bad ? -1 : 0;
}

int xd_prediction_write(const xd_prediction *p, const char *path,
                        const char *cmdline, xd_error *err) {
  if (!p->ran)
    return xd_error_set(err, XD_ERR_INPUT, "%s: the prediction has not run",
                        path);
  xd_partial w;
  XD_TRY(xd_partial_begin(&w, path, 0, err));
  xd_h5_quiet q; /* crossdyn's message, not HDF5's error stack */
  xd_h5_quiet_begin(&q);
  xd_h5_ctx hc = {w.path, err};
  hid_t f = xd_h5_create_partial(&hc, w.path, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) {
    xd_h5_quiet_end(&q);
    return xd_partial_end(&w, XD_ERR_IO, err);
  }
  int rc = xd_h5_attr_cf(&hc, f, "crossdyn prediction: cycles at a "
                         "maintenance limit", cmdline);
  H5LTset_attribute_string(f, "/", "command_line", cmdline ? cmdline : "");
  if (p->o.fit_path) H5LTset_attribute_string(f, "/", "fit_file", p->o.fit_path);
  if (rc == XD_OK && write_pred(p, f) < 0)
    rc = xd_error_set(err, XD_ERR_IO, "%s: write failed", w.path);
  H5Fclose(f);
  xd_h5_quiet_end(&q);
  return xd_partial_end(&w, rc, err);
}
