/* crossdyn calibrate: the measured campaign of CAMP.h5 (rebuilt from its
 * trajectory files, as `campaign` built it) and small HDF5 helpers. */
#include <hdf5.h>
#include <hdf5_hl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "calibrate/calib_impl.h"

static int exists(const char *p) {
  struct stat st;
  return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* A source path as given, else relative to CAMP.h5's directory. */
static void resolve_source(const char *camp, const char *src, char *out,
                           size_t n) {
  snprintf(out, n, "%s", src);
  if (exists(out) || src[0] == '/') return;
  const char *slash = strrchr(camp, '/');
  const size_t dir = slash ? (size_t)(slash - camp) : 0;
  if (slash && dir + 1 + strlen(src) < n) { /* else as given: not found */
    memcpy(out, camp, dir);
    out[dir] = '/';
    memcpy(out + dir + 1, src, strlen(src) + 1);
  }
}

static int read_attr(hid_t f, const char *camp, const char *name, double *v,
                     xd_error *err) {
  if (H5Aexists_by_name(f, "/campaign", name, H5P_DEFAULT) <= 0 ||
      H5LTget_attribute_double(f, "/campaign", name, v) < 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /campaign: no attribute %s (a file of crossdyn "
                        "campaign is expected)", camp, name);
  return XD_OK;
}

static int read_params(hid_t f, const char *camp, xd_campaign_params *p,
                       xd_error *err) {
  XD_TRY(read_attr(f, camp, "reference_start", &p->reference_start, err));
  XD_TRY(read_attr(f, camp, "reference_end", &p->reference_end, err));
  XD_TRY(read_attr(f, camp, "search_half_width", &p->search_half_width, err));
  return read_attr(f, camp, "wave_fraction", &p->wave_fraction, err);
}

/* /campaign/source: variable-length strings, each the runs of a campaign
 * joined by "; ", resolved: *n paths in all. */
static int read_sources(hid_t f, const char *camp, char ***paths, size_t *n,
                        xd_error *err) {
  if (H5Lexists(f, "/campaign", H5P_DEFAULT) <= 0 ||
      H5Lexists(f, "/campaign/source", H5P_DEFAULT) <= 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: no dataset /campaign/source (a file of crossdyn "
                        "campaign is expected)", camp);
  hid_t d = H5Dopen2(f, "/campaign/source", H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  hssize_t np = H5Sget_simple_extent_npoints(sp);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  char **raw = np > 0 ? calloc((size_t)np, sizeof *raw) : NULL;
  int rc = XD_OK;
  if (np < 2 || !raw || H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw) < 0)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: /campaign/source: expected at least 2 file names",
                      camp);
  const size_t rows = rc == XD_OK && np >= 2 && np < 100000 ? (size_t)np : 0;
  /* a row holds the runs of one campaign, joined by "; " (campaign_write.c) */
  size_t total = 0;
  for (size_t k = 0; k < rows; ++k)
    for (const char *q = raw[k] ? raw[k] : ""; q; total++) {
      q = strstr(q, "; ");
      if (q) q += 2;
    }
  *n = total;
  *paths = total ? calloc(total, sizeof **paths) : NULL;
  if (rc == XD_OK && !*paths) rc = xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  size_t i = 0;
  for (size_t k = 0; rc == XD_OK && k < rows; ++k) {
    for (const char *q = raw[k] ? raw[k] : ""; rc == XD_OK && q && i < total;
         ++i) {
      const char *e = strstr(q, "; ");
      char one[XD_PATH_MAX];
      snprintf(one, sizeof one, "%.*s", e ? (int)(e - q) : (int)strlen(q), q);
      q = e ? e + 2 : NULL;
      (*paths)[i] = malloc(XD_PATH_MAX);
      if (!(*paths)[i]) {
        rc = xd_error_set(err, XD_ERR_NOMEM, "out of memory");
        break;
      }
      resolve_source(camp, one, (*paths)[i], XD_PATH_MAX);
      if (!exists((*paths)[i]))
        rc = xd_error_set(err, XD_ERR_INPUT,
                          "%s: /campaign/source row %zu: trajectory file "
                          "'%s' not found (as given, or beside %s)",
                          camp, k, one, camp);
    }
  }
  if (raw) H5Dvlen_reclaim(t, sp, H5P_DEFAULT, raw);
  free(raw);
  H5Tclose(t), H5Sclose(sp), H5Dclose(d);
  return rc;
}

void xd_calib_free_paths(char **paths, size_t n) {
  for (size_t k = 0; paths && k < n; ++k) free(paths[k]);
  free(paths);
}

int xd_calib_campaign_read(const char *camp, xd_campaign **out,
                           xd_error *err) {
  if (!exists(camp))
    return xd_error_set(err, XD_ERR_INPUT, "%s: no such file", camp);
  H5E_auto2_t fn;
  void *data;
  H5Eget_auto2(H5E_DEFAULT, &fn, &data);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  hid_t f = H5Fis_hdf5(camp) > 0
                ? H5Fopen(camp, H5F_ACC_RDONLY, H5P_DEFAULT)
                : -1;
  int rc = XD_OK;
  char **paths = NULL;
  size_t n = 0;
  xd_campaign_params p;
  if (f < 0)
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: not an HDF5 file", camp);
  if (rc == XD_OK) rc = read_sources(f, camp, &paths, &n, err);
  if (rc == XD_OK) rc = read_params(f, camp, &p, err);
  if (f >= 0) H5Fclose(f);
  H5Eset_auto2(H5E_DEFAULT, fn, data);
  if (rc == XD_OK)
    rc = xd_campaign_build((const char *const *)paths, n, &p, out, err);
  xd_calib_free_paths(paths, n);
  return rc;
}

/* ---- writing helpers ---- */

int xd_calib_h5_vec(hid_t f, const char *path, const double *v, size_t n,
                    const char *units, const char *long_name) {
  hsize_t d = n;
  if (H5LTmake_dataset_double(f, path, 1, &d, v) < 0) return -1;
  return xd_calib_h5_meta(f, path, units, long_name);
}

int xd_calib_h5_mat(hid_t f, const char *path, const double *v, size_t r,
                    size_t c, const char *units, const char *long_name) {
  hsize_t d[2] = {r, c};
  if (H5LTmake_dataset_double(f, path, 2, d, v) < 0) return -1;
  return xd_calib_h5_meta(f, path, units, long_name);
}

int xd_calib_h5_meta(hid_t f, const char *path, const char *units,
                     const char *long_name) {
  if (H5LTset_attribute_string(f, path, "units", units) < 0) return -1;
  return H5LTset_attribute_string(f, path, "long_name", long_name) < 0 ? -1
                                                                        : 0;
}

int xd_calib_h5_read_vec(hid_t f, const char *file, const char *path,
                         double *v, size_t n, xd_error *err) {
  int rank = 0;
  hsize_t d[2] = {0, 0};
  if (H5Lexists(f, path, H5P_DEFAULT) <= 0 ||
      H5LTget_dataset_ndims(f, path, &rank) < 0 || rank < 1 || rank > 2 ||
      H5LTget_dataset_info(f, path, d, NULL, NULL) < 0 ||
      (rank == 1 ? d[0] : d[0] * d[1]) != n ||
      H5LTread_dataset_double(f, path, v) < 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: dataset %s missing or not of %zu values", file,
                        path, n);
  return XD_OK;
}
