/* crossdyn io: the files of a campaign (docs/campaign.md): trajectories
 * (TRAJ.h5 of `crossdyn trajectory`) and a lifecycle (LIFE.h5) in, the
 * campaign (CAMP.h5) out. A file that is not what it should be is
 * XD_ERR_INPUT naming the file and the attribute or dataset. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "crossdyn/campaign.h"
#include "crossdyn/trajectory.h"
#include "io/h5util_impl.h"
#include "measure/campaign_impl.h"

/* ---- reading -------------------------------------------------------------- */

/* A scalar numeric attribute: 1 read, 0 absent, -1 not a number. */
static int attr_num(hid_t obj, const char *name, double *v) {
  if (H5Aexists(obj, name) <= 0) return 0;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return -1;
  hid_t t = H5Aget_type(a), sp = H5Aget_space(a);
  H5T_class_t cl = t >= 0 ? H5Tget_class(t) : H5T_NO_CLASS;
  int rc = -1;
  if ((cl == H5T_FLOAT || cl == H5T_INTEGER) && sp >= 0 &&
      H5Sget_simple_extent_npoints(sp) == 1 &&
      H5Aread(a, H5T_NATIVE_DOUBLE, v) >= 0)
    rc = isfinite(*v) ? 1 : -1;
  if (t >= 0) H5Tclose(t);
  if (sp >= 0) H5Sclose(sp);
  H5Aclose(a);
  return rc;
}

/* A scalar string attribute: 1 read, 0 absent, -1 not one string. */
static int attr_str(hid_t obj, const char *name, char *buf, size_t n) {
  return xd_h5_read_attr_string(obj, name, buf, n);
}

/* A double dataset of rank 1 or 2 (dims[1] = 1 for rank 1), or a scalar
 * (rank 0, dims {1, 1}), read whole into *out (malloc'ed). */
static int read_array(hid_t f, const char *file, const char *path, int rank,
                      hsize_t dims[2], double **out, xd_error *err) {
  *out = NULL;
  if (H5Lexists(f, path, H5P_DEFAULT) <= 0 ||
      H5Oexists_by_name(f, path, H5P_DEFAULT) <= 0)
    return xd_error_set(err, XD_ERR_INPUT, "%s: no dataset %s", file, path);
  hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  if (d < 0)
    return xd_error_set(err, XD_ERR_INPUT, "%s: %s is not a dataset", file,
                        path);
  hid_t sp = H5Dget_space(d), t = H5Dget_type(d);
  int r = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
  H5T_class_t cl = t >= 0 ? H5Tget_class(t) : H5T_NO_CLASS;
  dims[0] = dims[1] = 1;
  int rc = XD_OK;
  if (r != rank || (cl != H5T_FLOAT && cl != H5T_INTEGER))
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: %s has rank %d (%s); expected rank %d numbers",
                      file, path, r, cl == H5T_FLOAT ? "floats" : "not floats",
                      rank);
  else if (rank > 0)
    H5Sget_simple_extent_dims(sp, dims, NULL);
  size_t n = (size_t)(dims[0] * dims[1]);
  double *v = rc == XD_OK ? xd_calloc(n ? n : 1, sizeof *v, err) : NULL;
  if (rc == XD_OK && !v) rc = XD_ERR_NOMEM;
  if (rc == XD_OK && n &&
      H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0)
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: cannot read %s", file, path);
  if (t >= 0) H5Tclose(t);
  if (sp >= 0) H5Sclose(sp);
  H5Dclose(d);
  if (rc != XD_OK) free(v);
  else *out = v;
  return rc;
}

static int need_num(hid_t obj, const char *file, const char *where,
                    const char *name, double *v, xd_error *err) {
  int k = attr_num(obj, name, v);
  if (k == 1) return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: %sattribute %s%s%s %s: not a wheel trajectory "
                      "(docs/campaign.md)",
                      file, strcmp(where, "/") ? "" : "root ",
                      strcmp(where, "/") ? where : "",
                      strcmp(where, "/") ? "/" : "", name,
                      k == 0 ? "is missing" : "is not a finite number");
}

/* The attributes of group /trajectory: the band and the valid part. */
static int read_band(hid_t g, const char *file, xd_campaign_input *in,
                     xd_error *err) {
  double order = 0.0;
  const char *w = "/trajectory";
  XD_TRY(need_num(g, file, w, "lambda_min", &in->band.lambda_min, err));
  XD_TRY(need_num(g, file, w, "lambda_max", &in->band.lambda_max, err));
  XD_TRY(need_num(g, file, w, "order", &order, err));
  XD_TRY(need_num(g, file, w, "taper", &in->band.taper, err));
  XD_TRY(need_num(g, file, w, "dx", &in->band.dx, err));
  XD_TRY(need_num(g, file, w, "v_mean", &in->v_mean, err));
  XD_TRY(need_num(g, file, w, "x_first_valid", &in->x_first_valid, err));
  XD_TRY(need_num(g, file, w, "x_last_valid", &in->x_last_valid, err));
  /* the order as the trajectory command allows it, checked before the cast
   * (a double beyond long's range does not convert: found by
   * fuzz_trajectory) */
  const int order_ok = order >= 1.0 && order <= 8.0 && order == floor(order);
  in->band.order = order_ok ? (long)order : 0;
  if (!(in->band.dx > 0.0) || !order_ok)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: attribute /trajectory/%s = %g is not valid", file,
                        in->band.dx > 0.0 ? "order" : "dx",
                        in->band.dx > 0.0 ? order : in->band.dx);
  if (attr_str(g, "filter", in->filter, sizeof in->filter) < 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: attribute /trajectory/filter is not a string",
                        file);
  return XD_OK;
}

static int read_root(hid_t f, const char *file, xd_campaign_input *in,
                     xd_error *err) {
  hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  if (root < 0)
    return xd_error_set(err, XD_ERR_INPUT, "%s: cannot open /", file);
  int rc = need_num(root, file, "/", "tonnage_kg", &in->tonnage, err);
  if (rc == XD_OK && attr_num(root, "nose_position", &in->nose_position) != 1)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: root attribute nose_position is missing or not a "
                      "number: a campaign needs the nose in the trajectory's "
                      "x (give it to the record, --set record.nose_position)",
                      file);
  const char *names[3] = {"crossing", "date", "record_sha256"};
  char *bufs[3] = {in->crossing, in->date, in->record_sha256};
  const size_t lens[3] = {sizeof in->crossing, sizeof in->date,
                          sizeof in->record_sha256};
  for (int i = 0; rc == XD_OK && i < 3; ++i)
    if (attr_str(root, names[i], bufs[i], lens[i]) < 0)
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: root attribute %s is not a string", file,
                        names[i]);
  if (rc == XD_OK && !(in->tonnage >= 0.0))
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: root attribute tonnage_kg = %g is negative", file,
                      in->tonnage);
  if (rc == XD_OK && !(in->tonnage <= XD_TRAJECTORY_MAX_TONNAGE))
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: root attribute tonnage_kg = %g is above the limit "
                      "of %g kg (docs/campaign.md)",
                      file, in->tonnage, XD_TRAJECTORY_MAX_TONNAGE);
  H5Gclose(root);
  return rc;
}

/* x uniform at dx, x and z finite and within their limits, the same
 * length. */
static int check_xz(const char *file, xd_campaign_input *in, size_t nz,
                    xd_error *err) {
  if (in->n < 3 || nz != in->n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /trajectory/x has %zu values, /trajectory/z %zu; "
                        "expected the same number, at least 3",
                        file, in->n, nz);
  const double h = in->band.dx;
  for (size_t i = 0; i < in->n; ++i) {
    if (!isfinite(in->x[i]) || !isfinite(in->z[i]))
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: /trajectory/%s[%zu] is not finite", file,
                          isfinite(in->x[i]) ? "z" : "x", i);
    const int bad_x = fabs(in->x[i]) > XD_TRAJECTORY_MAX_X;
    if (bad_x || fabs(in->z[i]) > XD_TRAJECTORY_MAX_Z)
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: /trajectory/%s, row %zu: |value| %g m above "
                          "the limit of %g m (docs/campaign.md)",
                          file, bad_x ? "x" : "z", i,
                          fabs(bad_x ? in->x[i] : in->z[i]),
                          bad_x ? XD_TRAJECTORY_MAX_X : XD_TRAJECTORY_MAX_Z);
    if (i && fabs(in->x[i] - in->x[i - 1] - h) > 1e-6 * h)
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: /trajectory/x is not uniform at dx = %g m "
                          "(attribute /trajectory/dx) at row %zu",
                          file, h, i);
  }
  return XD_OK;
}

/* x_first_valid and x_last_valid in the file's x: `crossdyn trajectory`
 * (0.1) writes them before its alignment_shift, which /trajectory/x has;
 * take them shifted when that is what matches the grid. */
static void valid_in_x(hid_t f, xd_campaign_input *in) {
  double s = 0.0, tol = 0.5 * in->band.dx;
  hid_t g = H5Gopen2(f, "/trajectory", H5P_DEFAULT);
  if (g < 0) return;
  if (attr_num(g, "alignment_shift", &s) == 1 && s != 0.0 &&
      fabs(in->x_first_valid - in->x[0]) > tol &&
      fabs(in->x_first_valid + s - in->x[0]) <= tol)
    in->x_first_valid += s, in->x_last_valid += s;
  H5Gclose(g);
}

static int read_trajectory(hid_t f, const char *path, xd_campaign_input *in,
                           xd_error *err) {
  if (H5Lexists(f, "trajectory", H5P_DEFAULT) <= 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: no group /trajectory: not a wheel trajectory "
                        "(crossdyn trajectory, docs/campaign.md)",
                        path);
  hid_t g = H5Gopen2(f, "/trajectory", H5P_DEFAULT);
  if (g < 0)
    return xd_error_set(err, XD_ERR_INPUT, "%s: /trajectory is not a group",
                        path);
  int rc = read_band(g, path, in, err);
  H5Gclose(g);
  XD_TRY(rc);
  XD_TRY(read_root(f, path, in, err));
  hsize_t dx[2], dz[2];
  XD_TRY(read_array(f, path, "/trajectory/x", 1, dx, &in->x, err));
  XD_TRY(read_array(f, path, "/trajectory/z", 1, dz, &in->z, err));
  in->n = (size_t)dx[0];
  XD_TRY(check_xz(path, in, (size_t)dz[0], err));
  valid_in_x(f, in);
  return XD_OK;
}

int xd_campaign_input_read(const char *path, xd_campaign_input *in,
                           xd_error *err) {
  memset(in, 0, sizeof *in);
  snprintf(in->path, sizeof in->path, "%s", path);
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  int rc = XD_OK;
  hid_t f = -1;
  if (H5Fis_hdf5(path) <= 0)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: not an HDF5 file (or cannot be read): expected a "
                      "wheel trajectory",
                      path);
  else if ((f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT)) < 0)
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: cannot open as HDF5", path);
  if (rc == XD_OK) rc = read_trajectory(f, path, in, err);
  if (f >= 0) H5Fclose(f);
  xd_h5_quiet_end(&q);
  if (rc != XD_OK) xd_campaign_input_free(in);
  return rc;
}

void xd_campaign_input_free(xd_campaign_input *in) {
  free(in->x);
  free(in->z);
  in->x = in->z = NULL;
  in->n = 0;
}

/* ---- the lifecycle ------------------------------------------------------- */

static int life_param(hid_t f, const char *file, const char *path, double *v,
                      xd_error *err) {
  double *b = NULL;
  hsize_t d[2];
  XD_TRY(read_array(f, file, path, 0, d, &b, err));
  *v = b[0];
  free(b);
  if (!isfinite(*v))
    return xd_error_set(err, XD_ERR_INPUT, "%s: %s is not finite", file, path);
  return XD_OK;
}

static int life_fields(hid_t f, const char *file, xd_campaign_life *L,
                       xd_error *err) {
  hsize_t dc[2], dx[2], dw[2];
  XD_TRY(read_array(f, file, "/longterm/cycle", 1, dc, &L->cycle, err));
  XD_TRY(read_array(f, file, "/mesh/x", 1, dx, &L->x, err));
  XD_TRY(read_array(f, file, "/longterm/wheel_trajectory", 2, dw, &L->wheel,
                    err));
  L->n_snap = (size_t)dc[0], L->n_nodes = (size_t)dx[0];
  if (dw[0] != dc[0] || dw[1] != dx[0] || L->n_snap < 1 || L->n_nodes < 3)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: /longterm/wheel_trajectory is %llu x %llu; "
                        "expected /longterm/cycle's %llu rows x /mesh/x's "
                        "%llu nodes (a lifecycle file, crossdyn run --set "
                        "longterm.cycles=...)",
                        file, (unsigned long long)dw[0],
                        (unsigned long long)dw[1], (unsigned long long)dc[0],
                        (unsigned long long)dx[0]);
  for (size_t i = 0; i < L->n_snap; ++i)
    if (!(L->cycle[i] > 0.0) || (i && !(L->cycle[i] > L->cycle[i - 1])))
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: /longterm/cycle[%zu] = %g: expected positive, "
                          "increasing cycles",
                          file, i, L->cycle[i]);
  for (size_t i = 0; i < L->n_snap * L->n_nodes; ++i)
    if (!isfinite(L->wheel[i]) || L->wheel[i] >= 0.5 * XD_FILL_VALUE)
      L->wheel[i] = NAN;
  return XD_OK;
}

int xd_campaign_life_read(const char *path, xd_campaign_life *L,
                          xd_error *err) {
  memset(L, 0, sizeof *L);
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  int rc = XD_OK;
  hid_t f = -1;
  if (H5Fis_hdf5(path) <= 0 ||
      (f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT)) < 0)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: not an HDF5 file: expected a lifecycle (--compare)",
                      path);
  if (rc == XD_OK) rc = life_fields(f, path, L, err);
  if (rc == XD_OK)
    rc = life_param(f, path, "/input/parameters/settlement/axle_load",
                    &L->axle_load, err);
  if (rc == XD_OK)
    rc = life_param(f, path, "/input/parameters/vehicle/speed", &L->speed,
                    err);
  if (rc == XD_OK)
    rc = life_param(f, path, "/input/parameters/geometry/nose_position",
                    &L->nose_position, err);
  /* the wear bump's growth (G2, G3), which the campaign shows apart */
  L->wear.nose_position = L->nose_position;
  if (rc == XD_OK)
    rc = life_param(f, path, "/input/parameters/geometry/wear_rate",
                    &L->wear.wear_rate, err);
  if (rc == XD_OK)
    rc = life_param(f, path, "/input/parameters/geometry/wear_length",
                    &L->wear.wear_length, err);
  if (rc == XD_OK)
    rc = life_param(f, path, "/input/parameters/geometry/wear_offset",
                    &L->wear.wear_offset, err);
  if (rc == XD_OK && (!(L->axle_load > 0.0) || !(L->speed > 0.0)))
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: /input/parameters: axle_load = %g kg and speed = "
                      "%g m/s must be positive",
                      path, L->axle_load, L->speed);
  if (rc == XD_OK) {
    hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
    if (root >= 0) {
      attr_str(root, "case_name", L->case_name, sizeof L->case_name);
      H5Gclose(root);
    }
  }
  if (f >= 0) H5Fclose(f);
  xd_h5_quiet_end(&q);
  if (rc != XD_OK) xd_campaign_life_free(L);
  return rc;
}

void xd_campaign_life_free(xd_campaign_life *L) {
  free(L->cycle);
  free(L->x);
  free(L->wheel);
  memset(L, 0, sizeof *L);
}
