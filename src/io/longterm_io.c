/* crossdyn: HDF5 output of the long-term loop, /longterm (docs/output.md),
 * and the restart from its last complete snapshot.
 *
 * Every snapshot appends one row to each dataset (the cycle is the
 * extendible first dimension, a dimension scale; /mesh/x the second) and
 * flushes, so an interrupted run leaves a readable file whose last row is
 * complete: the row count is written last (the `cycle` dataset grows after
 * all others). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/longterm.h"
#include "crossdyn/output.h"
#include "crossdyn/settlement.h"
#include <hdf5_hl.h>

#include "io/longterm_impl.h"
#include "io/output_impl.h"

#define LT "/longterm"
#define LTJ "/longterm/jumps"

typedef struct {
  const char *name, *units, *long_name;
  int fill; /* values outside the run are XD_FILL_VALUE; 2: a count,
             * stored as a 64-bit integer (written and read as double, which
             * HDF5 converts; a count is exact in a double below 2^53) */
} lt_var;

#define LT_COUNT 2

/* Per-node fields, (cycle, x). */
static const lt_var fields[] = {
    {"settlement", "m", "total settlement s = s_T1 + s_T2, eq. (47)", 0},
    {"plastic_settlement", "m", "plastic settlement s_T1 = c_P1 H, eq. (45)", 0},
    {"viscoplastic_settlement", "m",
     "viscoplastic settlement s_T2, eq. (46)", 0},
    {"curvature", "1/m",
     "curvature kappa = -s'' of the smoothed settlement line, K3, K7", 0},
    {"stiffness", "N/m^2", "bed stiffness k_T for the next pass, eq. (49)", 0},
    {"load_history_max", "N/m", "load history H = max over passes of q_0, "
                                "eq. (45)", 0},
    {"support_load_max", "N/m",
     "support-load envelope q_0 of the last pass, eq. (44)", 0},
    {"geometry_error", "m", "geometry error z_E along the track (G1-G4)", 0},
    {"wheel_trajectory", "m",
     "wheel displacement z_U at the contact over x (last pass; _FillValue "
     "outside the pass)", 1},
    {"support_load_prev", "N/m",
     "envelope of the accepted pass before the last (restart state)", 0},
};
enum { N_FIELDS = sizeof fields / sizeof fields[0] };

/* Per-snapshot scalars, (cycle,). "cycle" is last: it is the row count. */
static const lt_var scalars[] = {
    {"tonnage", "kg", "tonnage: cycles x axle load, L6", 0},
    {"passes", "1", "dynamic passes so far", LT_COUNT},
    {"rejected", "1", "rejected cycle jumps so far", LT_COUNT},
    {"jumps_logged", "1", "rows of /longterm/jumps so far", LT_COUNT},
    {"contact_force_max", "N", "peak contact force of the last pass", 0},
    {"cycle_prev", "1", "previous accepted cycle (restart state)", 0},
    {"next_jump", "1", "next cycle jump dN (restart state)", 0},
    {"cycle", "1", "load cycles (axle passages) N", 0},
};
enum { N_SCALARS = sizeof scalars / sizeof scalars[0] };

static const lt_var jumpvars[] = {
    {"jump_cycle", "1", "cycle N at the start of the jump", 0},
    {"dN", "1", "cycles jumped over", 0},
    {"accepted", "1", "1 accepted, 0 rejected", LT_COUNT},
    {"predicted_change", "1",
     "predicted change of the support-load envelope, relative", 0},
    {"actual_change", "1",
     "change of the envelope at the check pass, relative", 0},
    {"error", "1", "settlement error of the prediction at the check pass, relative to s_T0", 0},
    {"jump", "1", "jump index (dimension scale)", LT_COUNT},
};
enum { N_JUMPVARS = sizeof jumpvars / sizeof jumpvars[0] };

static int fail(xd_output *o, xd_error *err, const char *what,
                const char *obj) {
  xd_h5_ctx c = xd_output_ctx(o, err);
  return xd_h5_fail(&c, XD_ERR_IO, what, obj, NULL);
}

/* An extendible dataset of rank 1 (ncols = 0) or 2 (ncols columns).
 * Rank 2: one snapshot row per chunk, compressed (a row written after the
 * last flush lands in a new chunk the flushed metadata never references).
 * Rank 1: many rows per chunk and NOT compressed: a chunk rewritten after
 * the last flush is rewritten in place, so a run killed meanwhile leaves old
 * and new doubles there, which a restart overwrites; a compressed chunk
 * would be left with a torn deflate stream (seen as "inflate() failed" on
 * the restart's first append). */
static hid_t create_ext(xd_output *o, hid_t g, const char *gpath,
                        const lt_var *v, size_t ncols, xd_error *err) {
  int rank = ncols ? 2 : 1;
  hsize_t dims[2] = {0, ncols}, maxd[2] = {H5S_UNLIMITED, ncols};
  hsize_t chunk[2] = {ncols ? 1 : 256, ncols};
  hid_t sp = H5Screate_simple(rank, dims, maxd);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  hid_t ds = -1;
  if (sp >= 0 && dcpl >= 0 && H5Pset_chunk(dcpl, rank, chunk) >= 0 &&
      (!ncols || (H5Pset_shuffle(dcpl) >= 0 && H5Pset_deflate(dcpl, 4) >= 0)))
    ds = H5Dcreate2(g, v->name,
                    v->fill == LT_COUNT ? H5T_STD_I64LE : H5T_IEEE_F64LE, sp,
                    H5P_DEFAULT, dcpl, H5P_DEFAULT);
  if (ds < 0) fail(o, err, "create dataset", v->name);
  if (sp >= 0) H5Sclose(sp);
  if (dcpl >= 0) H5Pclose(dcpl);
  if (ds >= 0) {
    xd_h5_ctx c = xd_output_ctx(o, err);
    if (xd_h5_attr_units(&c, ds, gpath, v->units, v->long_name) != XD_OK ||
        xd_h5_attr_cell_methods(&c, ds, gpath, v->name) != XD_OK ||
        (v->fill == 1 && xd_h5_attr_fill(&c, ds, v->name) != XD_OK)) {
      H5Dclose(ds);
      return -1;
    }
  }
  return ds;
}

/* Append one row (ncols values, or one value for rank 1) to g/name. */
static int append_row(xd_output *o, hid_t g, const char *name,
                      const double *row, size_t ncols, xd_error *err) {
  hid_t ds = H5Dopen2(g, name, H5P_DEFAULT);
  if (ds < 0) return fail(o, err, "open dataset", name);
  hsize_t dims[2] = {0, 0};
  if (xd_h5_dims(ds, ncols ? 2 : 1, dims) != 0 || (ncols && dims[1] != ncols)) {
    H5Dclose(ds);
    return xd_error_set(err, XD_ERR_INPUT, "%s: dataset %s has another shape "
                        "than this run's", o->path, name);
  }
  hid_t fs;
  hsize_t nd[2] = {dims[0] + 1, ncols};
  hsize_t start[2] = {dims[0], 0}, count[2] = {1, ncols};
  int rc = XD_OK;
  if (H5Dset_extent(ds, nd) < 0) {
    rc = fail(o, err, "extend dataset", name);
  } else {
    fs = H5Dget_space(ds);
    hsize_t mcount = ncols ? ncols : 1;
    hid_t ms = H5Screate_simple(1, &mcount, NULL);
    if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) <
            0 ||
        H5Dwrite(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, row) < 0)
      rc = fail(o, err, "append to dataset", name);
    H5Sclose(ms);
    H5Sclose(fs);
  }
  H5Dclose(ds);
  return rc;
}

/* The same after the finiteness check (non-finite: the fill value where
 * the variable has one, else an error naming the dataset). */
static int append(xd_output *o, hid_t g, const lt_var *v, const double *row,
                  size_t ncols, xd_error *err) {
  xd_h5_ctx c = xd_output_ctx(o, err);
  const double *vals = NULL;
  double *buf = NULL;
  int filled = 0;
  XD_TRY(xd_h5_finite(&c, v->name, row, ncols ? ncols : 1, v->fill == 1,
                      &vals, &buf, &filled));
  int rc = append_row(o, g, v->name, vals, ncols, err);
  free(buf);
  return rc;
}

/* Create /longterm and /longterm/jumps with their scales on first use. */
static int layout(xd_output *o, xd_error *err) {
  htri_t have = H5Lexists(o->file, "longterm", H5P_DEFAULT);
  if (have > 0) return XD_OK;
  xd_h5_ctx c = xd_output_ctx(o, err);
  hid_t g = xd_h5_group(&c, o->file, LT);
  hid_t gj = g >= 0 ? xd_h5_group(&c, o->file, LTJ) : -1;
  if (g < 0 || gj < 0) {
    if (g >= 0) H5Gclose(g);
    return XD_ERR_IO;
  }
  int rc = XD_OK;
  hid_t cyc = create_ext(o, g, LT, &scalars[N_SCALARS - 1], 0, err);
  hid_t mesh = H5Dopen2(o->file, "/mesh/x", H5P_DEFAULT);
  if (cyc < 0 || mesh < 0) rc = XD_ERR_IO;
  if (rc == XD_OK) rc = xd_h5_set_scale(&c, cyc, LT "/cycle", "cycle");
  /* netCDF readers look dimensions up in the group: link x here too */
  if (rc == XD_OK &&
      H5Lcreate_hard(o->file, "/mesh/x", g, "x", H5P_DEFAULT, H5P_DEFAULT) < 0)
    rc = fail(o, err, "link /mesh/x into", LT);
  for (size_t i = 0; rc == XD_OK && i + 1 < N_SCALARS; ++i) {
    hid_t ds = create_ext(o, g, LT, &scalars[i], 0, err);
    if (ds < 0) rc = XD_ERR_IO;
    else rc = xd_h5_attach(&c, ds, LT, cyc), H5Dclose(ds);
  }
  for (size_t i = 0; rc == XD_OK && i < N_FIELDS; ++i) {
    hid_t ds = create_ext(o, g, LT, &fields[i], o->n_nodes, err);
    if (ds < 0) rc = XD_ERR_IO;
    if (rc == XD_OK) rc = xd_h5_attach(&c, ds, LT, cyc);
    if (rc == XD_OK && H5DSattach_scale(ds, mesh, 1) < 0)
      rc = fail(o, err, "attach /mesh/x to", fields[i].name);
    if (ds >= 0) H5Dclose(ds);
  }
  hid_t jix = rc == XD_OK ? create_ext(o, gj, LTJ, &jumpvars[N_JUMPVARS - 1],
                                       0, err)
                          : -1;
  if (rc == XD_OK && jix < 0) rc = XD_ERR_IO;
  if (rc == XD_OK) rc = xd_h5_set_scale(&c, jix, LTJ "/jump", "jump");
  for (size_t i = 0; rc == XD_OK && i + 1 < N_JUMPVARS; ++i) {
    hid_t ds = create_ext(o, gj, LTJ, &jumpvars[i], 0, err);
    if (ds < 0) rc = XD_ERR_IO;
    else rc = xd_h5_attach(&c, ds, LTJ, jix), H5Dclose(ds);
  }
  if (jix >= 0) H5Dclose(jix);
  if (cyc >= 0) H5Dclose(cyc);
  if (mesh >= 0) H5Dclose(mesh);
  H5Gclose(gj);
  H5Gclose(g);
  return rc;
}

/* A snapshot is written only when the file system has room for it (its
 * rows uncompressed, the jumps and the metadata, twice over:
 * xd_output_reserve): a disk that fills up then stops the run before the
 * snapshot, with nothing written since the last flush, and the file closes
 * cleanly at its last complete snapshot. A disk filled by someone else
 * meanwhile can still fail a write; that is reported as well. */
static int check_space(xd_output *o, size_t n_jumps, xd_error *err) {
  return xd_output_reserve(o, (double)(N_FIELDS * o->n_nodes + N_SCALARS) * 8.0 +
                                  (double)(n_jumps * N_JUMPVARS) * 8.0 +
                                  65536.0,
                           err);
}

int xd_output_longterm_reserve(xd_output *o, size_t n_jumps, xd_error *err) {
  return check_space(o, n_jumps, err);
}

/* The law's own fields (settlement.h): /longterm/<name>, (cycle, x),
 * created with the first snapshot, and the law's name as the attribute
 * /longterm settlement_law. */
static int law_layout(xd_output *o, hid_t g, const xd_settlement_law *law,
                      xd_error *err) {
  xd_h5_ctx c = xd_output_ctx(o, err);
  if (H5Aexists(g, "settlement_law") <= 0) {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(law->name) + 1);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(g, "settlement_law", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    int bad = a < 0 || H5Awrite(a, t, law->name) < 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    if (bad) return fail(o, err, "write attribute settlement_law of", LT);
  }
  int rc = XD_OK;
  for (size_t k = 0; rc == XD_OK && k < law->n_fields; ++k) {
    const xd_settlement_field *f = &law->fields[k];
    if (H5Lexists(g, f->name, H5P_DEFAULT) > 0) continue;
    lt_var v = {f->name, f->units, f->long_name, 0};
    hid_t ds = create_ext(o, g, LT, &v, o->n_nodes, err);
    hid_t cyc = ds >= 0 ? H5Dopen2(g, "cycle", H5P_DEFAULT) : -1;
    hid_t mesh = cyc >= 0 ? H5Dopen2(o->file, "/mesh/x", H5P_DEFAULT) : -1;
    if (mesh < 0) rc = XD_ERR_IO;
    if (rc == XD_OK) rc = xd_h5_attach(&c, ds, LT, cyc);
    if (rc == XD_OK && H5DSattach_scale(ds, mesh, 1) < 0)
      rc = fail(o, err, "attach /mesh/x to", f->name);
    if (mesh >= 0) H5Dclose(mesh);
    if (cyc >= 0) H5Dclose(cyc);
    if (ds >= 0) H5Dclose(ds);
  }
  return rc;
}

/* Append the law's fields of snapshot s. */
static int law_append(xd_output *o, hid_t g, const xd_longterm_snapshot *s,
                      xd_error *err) {
  if (!s->law) return XD_OK;
  int rc = law_layout(o, g, s->law, err);
  for (size_t k = 0; rc == XD_OK && k < s->law->n_fields; ++k) {
    const xd_settlement_field *f = &s->law->fields[k];
    lt_var v = {f->name, f->units, f->long_name, 0};
    rc = append(o, g, &v, s->law_values[k], o->n_nodes, err);
  }
  return rc;
}

int xd_output_longterm_snapshot(xd_output *o, const xd_longterm_snapshot *s,
                                xd_error *err) {
  if (s->n_nodes != o->n_nodes)
    return xd_error_set(err, XD_ERR_INPUT, "longterm snapshot: %zu nodes, "
                        "/mesh/x %zu", s->n_nodes, o->n_nodes);
  XD_TRY(check_space(o, 0, err));
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  int rc = layout(o, err);
  hid_t g = rc == XD_OK ? H5Gopen2(o->file, LT, H5P_DEFAULT) : -1;
  if (rc == XD_OK && g < 0) rc = fail(o, err, "open group", LT);
  const double *rows[N_FIELDS] = {
      s->settlement, s->plastic, s->viscoplastic, s->curvature, s->stiffness,
      s->history, s->support_load, s->geometry_error, s->wheel_trajectory,
      s->q_prev};
  for (size_t i = 0; rc == XD_OK && i < N_FIELDS; ++i)
    rc = append(o, g, &fields[i], rows[i], o->n_nodes, err);
  if (rc == XD_OK) rc = law_append(o, g, s, err);
  /* a --restart of a file written before the tonnage was in kg (units
   * "Mt") goes on in the file's own unit: one unit per dataset */
  char tu[16] = "";
  hid_t td = rc == XD_OK ? H5Dopen2(g, "tonnage", H5P_DEFAULT) : -1;
  if (td >= 0) {
    xd_h5_read_attr_string(td, "units", tu, sizeof tu);
    H5Dclose(td);
  }
  const double tonnage = strcmp(tu, "Mt") == 0 ? s->tonnage / 1e9 : s->tonnage;
  const double vals[N_SCALARS] = {
      tonnage, (double)s->passes, (double)s->rejected, (double)s->jumps,
      s->contact_force_max, s->N_prev, s->dN, s->cycle};
  for (size_t i = 0; rc == XD_OK && i < N_SCALARS; ++i)
    rc = append(o, g, &scalars[i], &vals[i], 0, err);
  if (g >= 0) H5Gclose(g);
  if (rc == XD_OK) rc = xd_output_flush(o, err);
  xd_h5_quiet_end(&q);
  return rc;
}

int xd_output_longterm_jump(xd_output *o, const xd_longterm_jump *j,
                            xd_error *err) {
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  int rc = layout(o, err);
  hid_t g = rc == XD_OK ? H5Gopen2(o->file, LTJ, H5P_DEFAULT) : -1;
  if (rc == XD_OK && g < 0) rc = fail(o, err, "open group", LTJ);
  double idx = 0.0;
  if (rc == XD_OK) {
    hid_t ds = H5Dopen2(g, "jump", H5P_DEFAULT);
    hsize_t n = 0;
    if (ds >= 0 && xd_h5_dims(ds, 1, &n) != 0) n = 0;
    if (ds >= 0) H5Dclose(ds);
    idx = (double)n;
  }
  const double vals[N_JUMPVARS] = {j->cycle, j->dN, (double)j->accepted,
                                   j->predicted, j->actual, j->error, idx};
  for (size_t i = 0; rc == XD_OK && i < N_JUMPVARS; ++i)
    rc = append(o, g, &jumpvars[i], &vals[i], 0, err);
  if (g >= 0) H5Gclose(g);
  xd_h5_quiet_end(&q);
  return rc;
}

/* Read row `row` of a dataset (rank 1: one value); a file that does not
 * give it is bad input naming the file and the dataset. */
static int read_row(xd_output *o, hid_t g, const char *name, hsize_t row,
                    double *buf, size_t ncols, xd_error *err) {
  hid_t ds = H5Dopen2(g, name, H5P_DEFAULT);
  if (ds < 0)
    return xd_error_set(err, XD_ERR_INPUT, "%s: dataset %s/%s cannot be "
                        "opened: the file is damaged", o->path, LT, name);
  hid_t fs = H5Dget_space(ds);
  hsize_t start[2] = {row, 0}, count[2] = {1, ncols};
  hsize_t mcount = ncols ? ncols : 1;
  hid_t ms = H5Screate_simple(1, &mcount, NULL);
  int rc = XD_OK;
  if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
      H5Dread(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, buf) < 0)
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: dataset %s/%s cannot be read "
                      "(row %llu of %zu values): the file is damaged",
                      o->path, LT, name, (unsigned long long)row,
                      ncols ? ncols : 1);
  H5Sclose(ms);
  H5Sclose(fs);
  H5Dclose(ds);
  return rc;
}

/* Cut g/name to n rows (a half-written snapshot or later jumps). */
static int truncate_to(xd_output *o, hid_t g, const char *name, hsize_t n,
                       size_t ncols, xd_error *err) {
  hid_t ds = H5Dopen2(g, name, H5P_DEFAULT);
  if (ds < 0) return fail(o, err, "open dataset", name);
  hsize_t nd[2] = {n, ncols};
  int rc = H5Dset_extent(ds, nd) < 0 ? fail(o, err, "truncate", name) : XD_OK;
  H5Dclose(ds);
  return rc;
}

static int restart_read(xd_output *o, xd_longterm_restart *r, xd_error *err) {
  hid_t g = H5Gopen2(o->file, LT, H5P_DEFAULT);
  if (g < 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--restart %s: no /longterm snapshot to continue from",
                        o->path);
  hid_t ds = H5Dopen2(g, "cycle", H5P_DEFAULT);
  hsize_t n = 0;
  if (ds >= 0) {
    if (xd_h5_dims(ds, 1, &n) != 0) n = 0;
    H5Dclose(ds);
  }
  int rc = XD_OK;
  if (n == 0)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "--restart %s: /longterm holds no complete snapshot",
                      o->path);
  const size_t nn = o->n_nodes;
  r->n_nodes = nn;
  if (rc == XD_OK) {
    r->history = xd_calloc(nn, sizeof(double), err);
    r->q_last = xd_calloc(nn, sizeof(double), err);
    r->q_prev = xd_calloc(nn, sizeof(double), err);
    r->settlement = xd_calloc(nn, sizeof(double), err);
    if (!r->history || !r->q_last || !r->q_prev || !r->settlement)
      rc = XD_ERR_NOMEM;
  }
  double v[N_SCALARS];
  for (size_t i = 0; rc == XD_OK && i < N_SCALARS; ++i)
    rc = read_row(o, g, scalars[i].name, n - 1, &v[i], 0, err);
  if (rc == XD_OK) rc = read_row(o, g, "load_history_max", n - 1, r->history, nn, err);
  if (rc == XD_OK) rc = read_row(o, g, "support_load_max", n - 1, r->q_last, nn, err);
  if (rc == XD_OK) rc = read_row(o, g, "support_load_prev", n - 1, r->q_prev, nn, err);
  if (rc == XD_OK) rc = read_row(o, g, "settlement", n - 1, r->settlement, nn, err);
  for (size_t i = 0; rc == XD_OK && i < N_SCALARS; ++i)
    if (!isfinite(v[i]) || v[i] < 0.0 ||
        (i != 0 && i != 4 && v[i] > XD_MAX_CYCLES * 16.0)) /* counts */
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "--restart %s: /longterm/%s of the last snapshot is "
                        "%g: not a state this program writes",
                        o->path, scalars[i].name, v[i]);
  for (size_t k = 0; rc == XD_OK && k < nn; ++k)
    if (!isfinite(r->history[k]) || !isfinite(r->q_last[k]) ||
        !isfinite(r->q_prev[k]) || !isfinite(r->settlement[k]))
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "--restart %s: the last snapshot's load history or "
                        "envelopes are not finite at node %zu",
                        o->path, k);
  if (rc == XD_OK) {
    r->passes = (long)v[1], r->rejected = (long)v[2], r->jumps = (long)v[3];
    r->N_prev = v[5], r->dN = v[6], r->cycle = v[7];
  }
  /* drop anything written after that snapshot */
  for (size_t i = 0; rc == XD_OK && i < N_FIELDS; ++i)
    rc = truncate_to(o, g, fields[i].name, n, nn, err);
  for (size_t i = 0; rc == XD_OK && i < N_SCALARS; ++i)
    rc = truncate_to(o, g, scalars[i].name, n, 0, err);
  for (size_t l = 0; rc == XD_OK && xd_settlement_laws[l]; ++l)
    for (size_t k = 0; rc == XD_OK && k < xd_settlement_laws[l]->n_fields; ++k)
      if (H5Lexists(g, xd_settlement_laws[l]->fields[k].name, H5P_DEFAULT) > 0)
        rc = truncate_to(o, g, xd_settlement_laws[l]->fields[k].name, n, nn,
                         err);
  hid_t gj = rc == XD_OK ? H5Gopen2(o->file, LTJ, H5P_DEFAULT) : -1;
  for (size_t i = 0; rc == XD_OK && gj >= 0 && i < N_JUMPVARS; ++i)
    rc = truncate_to(o, gj, jumpvars[i].name, (hsize_t)r->jumps, 0, err);
  if (gj >= 0) H5Gclose(gj);
  H5Gclose(g);
  return rc;
}

int xd_output_open_restart(const char *path, xd_output **out,
                           xd_longterm_restart *r, xd_error *err) {
  *out = NULL;
  memset(r, 0, sizeof *r);
  xd_output *o = xd_calloc(1, sizeof *o, err);
  if (!o) return XD_ERR_NOMEM;
  int rc = xd_partial_begin(&o->part, path, 0, err);
  if (rc != XD_OK) {
    free(o);
    return rc;
  }
  snprintf(o->final, sizeof o->final, "%s", path);
  snprintf(o->path, sizeof o->path, "%s", o->part.path);
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  hid_t fapl = xd_output_fapl();
  o->file = H5Fopen(o->path, H5F_ACC_RDWR, fapl);
  if (fapl >= 0) H5Pclose(fapl);
  if (o->file < 0) {
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "--restart %s: cannot open the file as HDF5 for "
                      "writing", o->path);
  } else {
    hid_t x = H5Dopen2(o->file, "/mesh/x", H5P_DEFAULT);
    hsize_t n = 0;
    if (x >= 0) {
      if (xd_h5_dims(x, 1, &n) != 0) n = 0;
      H5Dclose(x);
    }
    o->n_nodes = (size_t)n;
    rc = n ? restart_read(o, r, err)
           : xd_error_set(err, XD_ERR_INPUT, "--restart %s: no /mesh/x", path);
    if (rc == XD_OK) rc = xd_output_flush(o, err);
  }
  xd_h5_quiet_end(&q);
  if (rc != XD_OK) {
    if (o->file >= 0) H5Fclose(o->file);
    xd_partial_keep(&o->part); /* the file it could not continue, as it was */
    free(o);
    xd_longterm_restart_free(r);
    return rc;
  }
  *out = o;
  return XD_OK;
}

/* ---- reading a snapshot back (crossdyn sensor) ---- */

int xd_output_read_snapshot(const char *path, double wanted, size_t n_nodes,
                            double *cycle, double *stiffness,
                            double *settlement, xd_error *err) {
  /* the whole file first: a damaged one is bad input naming the dataset */
  XD_TRY(xd_output_check_file(path, NULL, LT, err));
  xd_output o;
  memset(&o, 0, sizeof o);
  snprintf(o.path, sizeof o.path, "%s", path);
  o.n_nodes = n_nodes;
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  int rc = XD_OK;
  o.file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t g = o.file >= 0 ? H5Gopen2(o.file, LT, H5P_DEFAULT) : -1;
  if (g < 0)
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: no /longterm snapshot", path);
  hsize_t n = 0;
  double *cyc = NULL;
  if (rc == XD_OK) {
    hid_t ds = H5Dopen2(g, "cycle", H5P_DEFAULT);
    if (ds >= 0 && xd_h5_dims(ds, 1, &n) != 0) n = 0;
    cyc = n ? xd_calloc((size_t)n, sizeof *cyc, err) : NULL;
    if (!cyc || H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                        cyc) < 0)
      rc = xd_error_set(err, XD_ERR_INPUT, "%s: /longterm/cycle unreadable",
                        path);
    if (ds >= 0) H5Dclose(ds);
  }
  hsize_t best = 0;
  for (hsize_t k = 1; rc == XD_OK && k < n; ++k)
    if (fabs(cyc[k] - wanted) < fabs(cyc[best] - wanted)) best = k;
  if (rc == XD_OK) *cycle = cyc[best];
  if (rc == XD_OK)
    rc = read_row(&o, g, "stiffness", best, stiffness, n_nodes, err);
  if (rc == XD_OK)
    rc = read_row(&o, g, "settlement", best, settlement, n_nodes, err);
  for (size_t k = 0; rc == XD_OK && k < n_nodes; ++k)
    if (!isfinite(stiffness[k]) || stiffness[k] < 0.0 || !isfinite(settlement[k]))
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: the snapshot at cycle %g holds a non-finite or "
                        "negative stiffness or settlement at node %zu",
                        path, *cycle, k);
  if (rc == XD_OK && !(isfinite(*cycle) && *cycle >= 0.0))
    rc = xd_error_set(err, XD_ERR_INPUT, "%s: /longterm/cycle is %g", path,
                      *cycle);
  free(cyc);
  if (g >= 0) H5Gclose(g);
  if (o.file >= 0) H5Fclose(o.file);
  xd_h5_quiet_end(&q);
  return rc;
}

size_t xd_lt_names(int kind, const char **names, size_t max) {
  const lt_var *t = kind == 0 ? fields : kind == 1 ? scalars : jumpvars;
  size_t n = kind == 0 ? N_FIELDS : kind == 1 ? N_SCALARS : N_JUMPVARS;
  for (size_t i = 0; i < n && i < max; ++i) names[i] = t[i].name;
  return n;
}
