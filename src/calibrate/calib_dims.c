/* crossdyn calibrate: the dimension scales of FIT.h5 and PRED.h5, so that
 * every dataset's dimensions are named (netCDF readers: xarray with the
 * netcdf4 and h5netcdf engines, ncdump). */
#include <hdf5.h>
#include <hdf5_hl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "calibrate/calib_impl.h"

/* netCDF-4's conventions: a dataset is the scale of
 * its dimension; a reader looks a dimension up in the dataset's group and
 * the groups above it, so a scale two groups share lives above both. */

int xd_calib_h5_set_scale(hid_t f, const char *path, const char *name) {
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  if (d < 0) return -1;
  int bad = H5DSset_scale(d, name) < 0;
  bad |= H5Dclose(d) < 0;
  return bad ? -1 : 0;
}

int xd_calib_h5_index_scale(hid_t f, const char *path, const char *name,
                            size_t n, const char *long_name) {
  long long *v = malloc((n ? n : 1) * sizeof *v);
  if (!v) return -1;
  for (size_t i = 0; i < n; ++i)
    v[i] = (long long)i;
  hsize_t d = n;
  int bad = H5LTmake_dataset(f, path, 1, &d, H5T_NATIVE_LLONG, v) < 0;
  free(v);
  bad = bad || xd_calib_h5_meta(f, path, "1", long_name) < 0;
  return bad || xd_calib_h5_set_scale(f, path, name) < 0 ? -1 : 0;
}

int xd_calib_h5_keys_scale(hid_t f, const char *path, const char *name,
                           const char *joined, size_t n,
                           const char *long_name) {
  char *copy = malloc(strlen(joined) + 1);
  const char **key = malloc((n ? n : 1) * sizeof *key);
  int bad = !copy || !key;
  if (!bad) { /* the keys joined by ",", as the attribute keys holds them */
    memcpy(copy, joined, strlen(joined) + 1);
    char *q = copy;
    for (size_t i = 0; i < n; ++i) {
      key[i] = q;
      q = strchr(q, ',');
      if (q)
        *q++ = '\0';
      else
        q = copy + strlen(joined); /* fewer keys than n: "" */
    }
  }
  hid_t t = H5Tcopy(H5T_C_S1);
  bad |= t < 0 || H5Tset_size(t, H5T_VARIABLE) < 0 ||
         H5Tset_cset(t, H5T_CSET_UTF8) < 0;
  hsize_t d = n;
  hid_t sp = H5Screate_simple(1, &d, NULL);
  hid_t ds = !bad && sp >= 0 ? H5Dcreate2(f, path, t, sp, H5P_DEFAULT,
                                          H5P_DEFAULT, H5P_DEFAULT)
                             : -1;
  bad |=
      ds < 0 || (n && H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, key) < 0);
  if (ds >= 0) H5Dclose(ds);
  if (sp >= 0) H5Sclose(sp);
  if (t >= 0) H5Tclose(t);
  free(copy);
  free(key);
  /* text: a long_name, no units (CF) */
  bad = bad || H5LTset_attribute_string(f, path, "long_name", long_name) < 0;
  return bad || xd_calib_h5_set_scale(f, path, name) < 0 ? -1 : 0;
}

int xd_calib_h5_attach(hid_t f, const char *path, unsigned dim,
                       const char *scale) {
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  hid_t s = H5Dopen2(f, scale, H5P_DEFAULT);
  int bad = d < 0 || s < 0 || H5DSattach_scale(d, s, dim) < 0;
  if (s >= 0) H5Dclose(s);
  if (d >= 0) H5Dclose(d);
  return bad ? -1 : 0;
}

/* The dimension scales (docs/calibration.md): the keys as /parameter and
 * /parameter2 (the covariance's and correlation's columns), at the root
 * because /fit and /history share them; /fit/tonnage the campaigns',
 * /fit/residual_index the residual vector's, /history/evaluation the
 * evaluations'. */
int xd_calib_fit_scales(hid_t f, size_t n, size_t m, size_t n_hist,
                        const char *keys) {
  int bad = xd_calib_h5_keys_scale(f, "/parameter", "parameter", keys, n,
                                   "fitted case key") < 0;
  bad |= xd_calib_h5_keys_scale(f, "/parameter2", "parameter2", keys, n,
                                "fitted case key (the matrices' columns)") < 0;
  bad |= xd_calib_h5_set_scale(f, "/fit/tonnage", "tonnage") < 0;
  bad |= xd_calib_h5_index_scale(f, "/fit/residual_index", "residual_index", m,
                                 "index into the residual vector") < 0;
  static const char *const per_key[] = {
      "value", "initial", "standard_error", "log_scaled", "min", "max"};
  static const char *const per_camp[] = {"nose_depth_measured",
                                         "nose_depth_fitted", "rms"};
  char p[64];
  for (size_t i = 0; i < sizeof per_key / sizeof *per_key; ++i) {
    snprintf(p, sizeof p, "/fit/%s", per_key[i]);
    bad |= xd_calib_h5_attach(f, p, 0, "/parameter") < 0;
  }
  for (size_t i = 0; i < 2; ++i) {
    snprintf(p, sizeof p, "/fit/%s", i ? "correlation" : "covariance");
    bad |= xd_calib_h5_attach(f, p, 0, "/parameter") < 0;
    bad |= xd_calib_h5_attach(f, p, 1, "/parameter2") < 0;
  }
  for (size_t i = 0; i < sizeof per_camp / sizeof *per_camp; ++i) {
    snprintf(p, sizeof p, "/fit/%s", per_camp[i]);
    bad |= xd_calib_h5_attach(f, p, 0, "/fit/tonnage") < 0;
  }
  bad |= xd_calib_h5_attach(f, "/fit/residual", 0, "/fit/residual_index") < 0;
  if (n_hist) {
    bad |= xd_calib_h5_index_scale(f, "/history/evaluation", "evaluation",
                                   n_hist, "residual evaluation") < 0;
    bad |= xd_calib_h5_attach(f, "/history/iteration", 0,
                              "/history/evaluation") < 0;
    bad |= xd_calib_h5_attach(f, "/history/ssr", 0, "/history/evaluation") < 0;
    bad |=
        xd_calib_h5_attach(f, "/history/value", 0, "/history/evaluation") < 0;
    bad |= xd_calib_h5_attach(f, "/history/value", 1, "/parameter") < 0;
  }
  return bad ? -1 : 0;
}

/* PRED.h5's scales (docs/calibration.md): /predict/cycle the snapshots',
 * /predict/run the runs' (0 the fit, 1.. the samples), the keys as
 * /parameter (at the root, as in FIT.h5), /predict/campaign_tonnage the
 * fit's campaigns'. */
int xd_calib_pred_scales(hid_t f, size_t runs, size_t n, size_t n_camp,
                         int band, const char *keys) {
  int bad = xd_calib_h5_set_scale(f, "/predict/cycle", "cycle") < 0;
  bad |= xd_calib_h5_index_scale(f, "/predict/run", "run", runs,
                                 "run: 0 the fit, 1.. the samples") < 0;
  bad |= xd_calib_h5_attach(f, "/predict/tonnage", 0, "/predict/cycle") < 0;
  bad |=
      xd_calib_h5_attach(f, "/predict/nose_settlement", 0, "/predict/run") < 0;
  bad |= xd_calib_h5_attach(f, "/predict/nose_settlement", 1,
                            "/predict/cycle") < 0;
  for (int i = 0; band && i < 2; ++i)
    bad |= xd_calib_h5_attach(f,
                              i ? "/predict/nose_settlement_95"
                                : "/predict/nose_settlement_5",
                              0, "/predict/cycle") < 0;
  bad |=
      xd_calib_h5_attach(f, "/predict/cycles_at_limit", 0, "/predict/run") < 0;
  bad |=
      xd_calib_h5_attach(f, "/predict/tonnage_at_limit", 0, "/predict/run") < 0;
  if (n) {
    bad |= xd_calib_h5_keys_scale(f, "/parameter", "parameter", keys, n,
                                  "fitted case key") < 0;
    bad |= xd_calib_h5_attach(f, "/predict/value", 0, "/predict/run") < 0;
    bad |= xd_calib_h5_attach(f, "/predict/value", 1, "/parameter") < 0;
  }
  if (n_camp) {
    bad |= xd_calib_h5_set_scale(f, "/predict/campaign_tonnage",
                                 "campaign_tonnage") < 0;
    bad |= xd_calib_h5_attach(f, "/predict/campaign_nose_depth_measured", 0,
                              "/predict/campaign_tonnage") < 0;
    bad |= xd_calib_h5_attach(f, "/predict/campaign_nose_depth_fitted", 0,
                              "/predict/campaign_tonnage") < 0;
  }
  return bad ? -1 : 0;
}
