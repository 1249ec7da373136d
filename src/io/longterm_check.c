/* crossdyn: the check of a crossdyn output before its content is trusted
 * (xd_output_check_file, output.h): a --restart copies it, a sweep adopts
 * it, sensor reads a snapshot of it. Every dataset reads back and holds
 * finite numbers (io/h5check.c); /longterm is whole: each dataset of the
 * layout (io/longterm_impl.h) extendible, with the rows of /longterm/cycle
 * over the columns of /mesh/x, cycles within XD_MAX_CYCLES. */
#include <math.h>
#include <string.h>

#include "crossdyn/output.h"
#include "crossdyn/params.h"
#include "crossdyn/settlement.h"
#include "io/h5util_impl.h"
#include "io/longterm_impl.h"

#define LT "/longterm"
#define LTJ "/longterm/jumps"

/* A /longterm dataset that a restart appends to: extendible in its rows
 * (the layout create_ext makes), checked after xd_h5_check_numbers. */
static int check_extendible(const xd_h5_ctx *c, hid_t f, const char *p) {
  hid_t ds = H5Dopen2(f, p, H5P_DEFAULT);
  hid_t sp = ds >= 0 ? H5Dget_space(ds) : -1;
  hsize_t dims[2] = {0, 0}, maxd[2] = {0, 0};
  int ok = sp >= 0 && H5Sget_simple_extent_ndims(sp) >= 1 &&
           H5Sget_simple_extent_ndims(sp) <= 2 &&
           H5Sget_simple_extent_dims(sp, dims, maxd) >= 0 &&
           maxd[0] == H5S_UNLIMITED;
  if (sp >= 0) H5Sclose(sp);
  if (ds >= 0) H5Dclose(ds);
  if (ok) return XD_OK;
  return xd_error_set(c->err, XD_ERR_INPUT,
                      "%s: dataset %s is not extendible in its rows: the "
                      "file is damaged or not one this program wrote",
                      c->file, p);
}

/* Row n - 1 of a 1-D dataset (checked before: it exists, has n rows). */
static double last_value(hid_t f, const char *p, hsize_t n) {
  hid_t ds = H5Dopen2(f, p, H5P_DEFAULT);
  hid_t fs = ds >= 0 ? H5Dget_space(ds) : -1;
  hsize_t start = n - 1, count = 1;
  hid_t ms = H5Screate_simple(1, &count, NULL);
  double v = 0.0;
  if (fs < 0 ||
      H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, NULL, &count, NULL) <
          0 ||
      H5Dread(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, &v) < 0)
    v = 0.0;
  H5Sclose(ms);
  if (fs >= 0) H5Sclose(fs);
  if (ds >= 0) H5Dclose(ds);
  return v;
}

/* The /longterm datasets of the layout, rows [0, n) of each, and the jump
 * rows the last snapshot logged. */
static int check_longterm(const xd_h5_ctx *c, hid_t f, hsize_t nn,
                          xd_error *err) {
  hid_t ds = H5Dopen2(f, LT "/cycle", H5P_DEFAULT);
  hsize_t n = 0;
  int bad = ds < 0 || xd_h5_dims(ds, 1, &n) != 0;
  if (ds >= 0) H5Dclose(ds);
  if (bad || n == 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: dataset %s/cycle %s: the file is damaged or not "
                        "one this program wrote",
                        c->file, LT, bad ? "is missing or not 1-D"
                                         : "holds no complete snapshot");
  char p[256];
  const char *names[32];
  size_t ns = xd_lt_names(1, names, 32);
  for (size_t i = 0; i < ns; ++i) { /* counts and cycles, the tonnage, N */
    snprintf(p, sizeof p, "%s/%s", LT, names[i]);
    const int any = strcmp(names[i], "contact_force_max") == 0;
    double hi = any || strcmp(names[i], "tonnage") == 0 ? HUGE_VAL
                                                        : XD_MAX_CYCLES * 16.0;
    if (strcmp(names[i], "cycle") == 0) hi = XD_MAX_CYCLES;
    XD_TRY(xd_h5_check_numbers(c, f, p, 1, n, 0, any ? -HUGE_VAL : 0.0, hi));
    XD_TRY(check_extendible(c, f, p));
  }
  size_t nf = xd_lt_names(0, names, 32);
  for (size_t i = 0; i < nf; ++i) {
    snprintf(p, sizeof p, "%s/%s", LT, names[i]);
    XD_TRY(xd_h5_check_numbers(c, f, p, 2, n, nn, -HUGE_VAL, HUGE_VAL));
    XD_TRY(check_extendible(c, f, p));
  }
  for (size_t l = 0; xd_settlement_laws[l]; ++l)
    for (size_t k = 0; k < xd_settlement_laws[l]->n_fields; ++k) {
      snprintf(p, sizeof p, "%s/%s", LT, xd_settlement_laws[l]->fields[k].name);
      if (H5Lexists(f, p, H5P_DEFAULT) > 0) {
        XD_TRY(xd_h5_check_numbers(c, f, p, 2, n, nn, -HUGE_VAL, HUGE_VAL));
        XD_TRY(check_extendible(c, f, p));
      }
    }
  double jumps = last_value(f, LT "/jumps_logged", n);
  size_t nj = xd_lt_names(2, names, 32);
  for (size_t i = 0; i < nj; ++i) {
    snprintf(p, sizeof p, "%s/%s", LTJ, names[i]);
    if (jumps > 0.0) /* rows beyond the last snapshot's are not trusted */
      XD_TRY(xd_h5_check_numbers(c, f, p, 1, (hsize_t)jumps, 0, -HUGE_VAL,
                                 HUGE_VAL));
    XD_TRY(check_extendible(c, f, p));
  }
  return XD_OK;
}

static int check_open(hid_t f, const char *label, const char *need,
                      xd_error *err) {
  xd_h5_ctx c = {label, err};
  hid_t x = H5Lexists(f, "/mesh", H5P_DEFAULT) > 0 &&
                    H5Lexists(f, "/mesh/x", H5P_DEFAULT) > 0
                ? H5Dopen2(f, "/mesh/x", H5P_DEFAULT)
                : -1;
  hsize_t nn = 0;
  if (x >= 0 && xd_h5_dims(x, 1, &nn) != 0) nn = 0;
  if (x >= 0) H5Dclose(x);
  if (nn < 2)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: dataset /mesh/x is missing or not a 1-D grid: "
                        "the file is damaged or not one this program wrote",
                        label);
  XD_TRY(xd_h5_check_numbers(&c, f, "/mesh/x", 1, 0, 0, -HUGE_VAL, HUGE_VAL));
  XD_TRY(xd_h5_check_tree(&c, f, "longterm"));
  int lt = H5Lexists(f, "longterm", H5P_DEFAULT) > 0;
  if (need && strcmp(need, LT) == 0 && !lt)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: no /longterm: a single pass, not a lifecycle "
                        "file to continue",
                        label);
  if (need && strcmp(need, "/pass") == 0 &&
      H5Lexists(f, "pass", H5P_DEFAULT) <= 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: group /pass is missing: the file is damaged or "
                        "not one this program wrote",
                        label);
  return lt ? check_longterm(&c, f, nn, err) : XD_OK;
}

int xd_output_check_file(const char *path, const char *label,
                         const char *need, xd_error *err) {
  if (!label) label = path;
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  hid_t f = H5Fis_hdf5(path) > 0 ? H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT)
                                 : -1;
  int rc = f < 0 ? xd_error_set(err, XD_ERR_INPUT,
                                "%s: cannot open as an HDF5 file", label)
                 : check_open(f, label, need, err);
  if (f >= 0) H5Fclose(f);
  xd_h5_quiet_end(&q);
  return rc;
}
