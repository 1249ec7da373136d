/* crossdyn: the trajectory file (TRAJ.h5, docs/measurements.md):
 * /trajectory/x, /trajectory/z with the band as attributes, the record's
 * attributes and a hash of its data at the root. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hdf5.h>

#include "core/hash_impl.h"
#include "crossdyn/trajectory_io.h"
#include "crossdyn/version.h"
#include "core/partial_impl.h"
#include "io/h5util_impl.h"
#include "io/xdmf_impl.h"

void xd_record_hash(const xd_record *r, char out[65]) {
  /* t, a and the position or speed channel, as stored (SI doubles) */
  size_t n = 2 * r->n + (r->x ? r->n : 0) + r->n_v;
  xd_sha256_hex(r->t, n * sizeof(double), out);
}

static int group_attrs(const xd_h5_ctx *c, hid_t g, const xd_trajectory *t,
                       const xd_trajectory_meta *m) {
  const struct {
    const char *name;
    double v;
  } d[] = {{"lambda_min", t->lambda_min}, {"lambda_max", t->lambda_max},
           {"taper", t->taper},           {"dx", t->dx},
           {"f_lo", t->f_lo},             {"f_hi", t->f_hi},
           {"v_mean", t->v_mean},         {"fs_work", t->fs_work},
           {"x_first_valid", t->x_first_valid + m->shift},
           {"x_last_valid", t->x_last_valid + m->shift},
           {"alignment_shift", m->shift}};
  int rc = XD_OK;
  for (size_t i = 0; rc == XD_OK && i < sizeof d / sizeof d[0]; ++i)
    rc = xd_h5_attr_double(c, g, "/trajectory", d[i].name, d[i].v);
  if (rc == XD_OK)
    rc = xd_h5_attr_int64(c, g, "/trajectory", "order", (long long)t->order);
  char filter[1024];
  snprintf(filter, sizeof filter,
           "linear detrend, Tukey taper %.3g, decimation by %zu to %.6g Hz, "
           "zero-phase Butterworth band-pass of order %ld (%.6g - %.6g Hz = "
           "v_mean / lambda, forward and backward), integrate, band-pass, "
           "integrate, band-pass (liquid-dsp design, double-precision "
           "second-order sections); %s",
           t->taper, t->decimation, t->fs_work, t->order, t->f_lo, t->f_hi,
           t->kept);
  if (rc == XD_OK) rc = xd_h5_attr_string(c, g, "/trajectory", "filter", filter);
  if (rc == XD_OK)
    rc = xd_h5_attr_string(c, g, "/trajectory", "alignment", m->alignment);
  return rc;
}

static int root_attrs(const xd_h5_ctx *c, hid_t f, const xd_record *r,
                      const xd_trajectory_meta *m) {
  hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  if (root < 0) return xd_h5_fail(c, XD_ERR_IO, "open group", "/", NULL);
  char ton[64], hash[65];
  xd_record_hash(r, hash);
  int rc = xd_h5_attr_string(c, root, "/", "crossing", r->crossing);
  if (rc == XD_OK && isfinite(r->tonnage)) {
    snprintf(ton, sizeof ton, "%.10g Mt", r->tonnage / 1e9);
    rc = xd_h5_attr_string(c, root, "/", "tonnage", ton);
    if (rc == XD_OK)
      rc = xd_h5_attr_double(c, root, "/", "tonnage_kg", r->tonnage);
  }
  if (rc == XD_OK) rc = xd_h5_attr_string(c, root, "/", "date", r->date);
  if (rc == XD_OK && isfinite(m->nose_position))
    rc = xd_h5_attr_double(c, root, "/", "nose_position", m->nose_position);
  if (rc == XD_OK) rc = xd_h5_attr_string(c, root, "/", "record_sha256", hash);
  if (rc == XD_OK)
    rc = xd_h5_attr_string(c, root, "/", "record_file", r->source);
  if (rc == XD_OK)
    rc = xd_h5_attr_string(c, root, "/", "crossdyn_version", xd_version());
  if (rc == XD_OK)
    rc = xd_h5_attr_string(c, root, "/", "command_line",
                           m->command_line ? m->command_line : "");
  if (rc == XD_OK)
    rc = xd_h5_attr_cf(c, root, "crossdyn trajectory: wheel trajectory from an "
                       "axle-box record", m->command_line);
  if (rc == XD_OK) /* CF: one moving wheel's path */
    rc = xd_h5_attr_feature_type(c, root, "/", "trajectory");
  H5Gclose(root);
  return rc;
}

int xd_trajectory_write(const char *path, const xd_trajectory *t,
                        const xd_record *r, const xd_trajectory_meta *m,
                        xd_error *err) {
  double *x = xd_calloc(t->n, sizeof *x, err);
  if (!x) return XD_ERR_NOMEM;
  xd_partial w;
  int rc = xd_partial_begin(&w, path, 0, err);
  if (rc != XD_OK) {
    free(x);
    return rc;
  }
  for (size_t k = 0; k < t->n; ++k) x[k] = t->x[k] + m->shift;
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = {w.path, err};
  hid_t f = xd_h5_create_partial(&c, w.path, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) rc = XD_ERR_IO;
  hid_t g = rc == XD_OK ? xd_h5_group(&c, f, "/trajectory") : -1;
  if (rc == XD_OK && g < 0) rc = XD_ERR_IO;
  xd_h5_var vx = {"x", x, "m", "position along the crossing's x", 0};
  xd_h5_var vz = {"z", t->z, "m",
                  "wheel trajectory z_W, in band (positive downward)", 0};
  hid_t dx = rc == XD_OK ? xd_h5_dataset_1d(&c, g, "/trajectory", &vx, t->n, 0)
                         : -1;
  if (rc == XD_OK && dx < 0) rc = XD_ERR_IO;
  if (rc == XD_OK) rc = xd_h5_set_scale(&c, dx, "/trajectory/x", "x");
  hid_t dz = rc == XD_OK ? xd_h5_dataset_1d(&c, g, "/trajectory", &vz, t->n, 0)
                         : -1;
  if (rc == XD_OK && dz < 0) rc = XD_ERR_IO;
  if (rc == XD_OK) rc = xd_h5_attach(&c, dz, "/trajectory/z", dx);
  if (dz >= 0) H5Dclose(dz);
  if (dx >= 0) H5Dclose(dx);
  if (rc == XD_OK) rc = group_attrs(&c, g, t, m);
  if (g >= 0) H5Gclose(g);
  if (rc == XD_OK) rc = root_attrs(&c, f, r, m);
  if (f >= 0 && H5Fclose(f) < 0 && rc == XD_OK)
    rc = xd_h5_fail(&c, XD_ERR_IO, "close", NULL, NULL);
  xd_h5_quiet_end(&q);
  free(x);
  rc = xd_partial_end(&w, rc, err);
  if (rc == XD_OK) rc = xd_xdmf_sidecar(path, err); /* after the commit */
  return rc;
}
