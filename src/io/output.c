/* crossdyn: HDF5 output. The layout is described in docs/output.md.
 *
 * Every public function silences HDF5's automatic error printing for the
 * duration of the call (and restores it), turns failures into XD_ERR_IO /
 * XD_ERR_LIB with a message naming the file and the object, closes every
 * handle it opened and flushes the file before returning, so that an
 * interrupted run leaves a readable file. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/statvfs.h>
#include <time.h>

#include <hdf5.h>
#include <sundials/sundials_config.h>

#include "crossdyn/case.h"
#include "crossdyn/output.h"
#include "crossdyn/validity.h"
#include "crossdyn/version.h"
#include "io/h5util_impl.h"
#include "io/output_impl.h"
#include "io/xdmf_impl.h"

#define XD_MESH_X "/mesh/x"

xd_h5_ctx xd_output_ctx(const xd_output *o, xd_error *err) {
  xd_h5_ctx c = {o->path, err};
  return c;
}

static xd_h5_ctx ctx_of(const xd_output *o, xd_error *err) {
  return xd_output_ctx(o, err);
}

int xd_output_flush(xd_output *o, xd_error *err) {
  if (H5Fflush(o->file, H5F_SCOPE_LOCAL) < 0) {
    o->failed = 1;
    xd_h5_ctx c = ctx_of(o, err);
    return xd_h5_fail(&c, XD_ERR_IO, "flush", NULL, NULL);
  }
  return XD_OK;
}

static int flush(xd_output *o, xd_error *err) {
  return xd_output_flush(o, err);
}

static int code_or(const xd_h5_ctx *c, int fallback) {
  return c->err && c->err->code != XD_OK ? c->err->code : fallback;
}

/* The file system must have room for `bytes` more (twice over, and the
 * metadata): checked before a write, so that a full disk stops the run
 * with nothing half-written since the last flush, and the file closes
 * cleanly. */
int xd_output_reserve(xd_output *o, double bytes, xd_error *err) {
  struct statvfs fs;
  if (statvfs(o->path, &fs) != 0) return XD_OK; /* no figure: just try */
  double avail = (double)fs.f_bavail * (double)fs.f_frsize;
  double need = 1.25 * bytes + 98304.0;
  if (avail >= need) return XD_OK;
  return xd_error_set(err, XD_ERR_IO,
                      "HDF5 output '%s': %s (%.0f bytes free, the next "
                      "write needs about %.0f)",
                      o->path, strerror(ENOSPC), avail, need);
}

/* ---- provenance --------------------------------------------------------- */

static void utc_now(char *buf, size_t n) {
  time_t now = time(NULL);
  struct tm tm;
  if (now == (time_t)-1 || !gmtime_r(&now, &tm) ||
      strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0)
    snprintf(buf, n, "unknown");
}

static int write_root_attrs(const xd_h5_ctx *c, hid_t root,
                            const xd_params *params, const char *cmd) {
  unsigned maj = 0, min = 0, rel = 0;
  char h5v[64], utc[32];
  H5get_libversion(&maj, &min, &rel);
  snprintf(h5v, sizeof h5v, "%u.%u.%u", maj, min, rel);
  utc_now(utc, sizeof utc);
  XD_TRY(xd_h5_attr_string(c, root, "/", "crossdyn_version", xd_version()));
  XD_TRY(xd_h5_attr_string(c, root, "/", "git_commit", xd_git_commit()));
  XD_TRY(xd_h5_attr_string(c, root, "/", "sundials_version", SUNDIALS_VERSION));
  XD_TRY(xd_h5_attr_string(c, root, "/", "hdf5_version", h5v));
  XD_TRY(xd_h5_attr_string(c, root, "/", "command_line", cmd ? cmd : ""));
  XD_TRY(xd_h5_attr_string(c, root, "/", "created_utc", utc));
  {
    char line[XD_PATH_MAX + 64];
    snprintf(line, sizeof line, "%s: %s", utc, cmd ? cmd : "");
    XD_TRY(xd_h5_attr_string(c, root, "/", "history", line));
  }
  {
    char title[512];
    snprintf(title, sizeof title, "crossdyn run of case %s",
             params ? params->name : "");
    XD_TRY(xd_h5_attr_cf(c, root, title, cmd));
  }
  return xd_h5_attr_string(c, root, "/", "case_name",
                           params ? params->name : "");
}

static int write_input(xd_output *o, const xd_h5_ctx *c, const char *case_text,
                       const xd_params *params) {
  hid_t g = xd_h5_group(c, o->file, "/input");
  if (g < 0)
    return code_or(c, XD_ERR_IO);
  int rc = xd_h5_dataset_string(c, g, "/input", "case", case_text,
                                "the resolved case: every key with its value as "
                                "given or its default (INI)");
  H5Gclose(g);
  if (rc != XD_OK || !params)
    return rc;
  return xd_output_write_params(o, params, c->err);
}

static int write_mesh(const xd_h5_ctx *c, hid_t file, const xd_beam *beam,
                      size_t n) {
  double *x = xd_calloc(2 * n, sizeof *x, c->err);
  if (!x)
    return XD_ERR_NOMEM;
  double *ell = x + n; /* M3: the length each node stands for */
  for (size_t p = 0; p < n; ++p)
    x[p] = xd_beam_x(beam, p);
  for (size_t p = 0; p < n; ++p)
    ell[p] = 0.5 * ((p > 0 ? x[p] - x[p - 1] : 0.0) +
                    (p + 1 < n ? x[p + 1] - x[p] : 0.0));
  int rc = XD_OK;
  hid_t g = xd_h5_group(c, file, "/mesh");
  if (g < 0) {
    rc = code_or(c, XD_ERR_IO);
  } else {
    xd_h5_var v = {"x", x, "m",
                   xd_beam_is_uniform(beam)
                       ? "node position x_p = p dx along the beam"
                       : "node position x_p along the beam (graded mesh, "
                         "model-notes M1)",
                   0};
    hid_t d = xd_h5_dataset_1d(c, g, "/mesh", &v, n, 0);
    if (d < 0)
      rc = code_or(c, XD_ERR_IO);
    else
      rc = xd_h5_set_scale(c, d, XD_MESH_X, "x");
    xd_h5_var vd = {"dx", ell, "m",
                    "length node p stands for, (x_{p+1} - x_{p-1})/2 (half "
                    "a cell at the ends; M3)",
                    0};
    hid_t e = rc == XD_OK ? xd_h5_dataset_1d(c, g, "/mesh", &vd, n, 0) : -1;
    if (rc == XD_OK && e < 0)
      rc = code_or(c, XD_ERR_IO);
    else if (rc == XD_OK)
      rc = xd_h5_attach(c, e, "/mesh/dx", d);
    if (e >= 0) H5Dclose(e);
    if (d >= 0) H5Dclose(d);
    H5Gclose(g);
  }
  free(x);
  return rc;
}

/* File access: the metadata cache writes dirty entries only when the file
 * is flushed (no evictions in between), so that a run killed between two
 * snapshots leaves the file as it was at the last flush. */
hid_t xd_output_fapl(void) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) return fapl;
  H5AC_cache_config_t cfg;
  memset(&cfg, 0, sizeof cfg);
  cfg.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  if (H5Pget_mdc_config(fapl, &cfg) >= 0) {
    cfg.evictions_enabled = 0;
    cfg.incr_mode = H5C_incr__off;
    cfg.flash_incr_mode = H5C_flash_incr__off;
    cfg.decr_mode = H5C_decr__off;
    H5Pset_mdc_config(fapl, &cfg);
  }
  H5Pset_file_locking(fapl, 0, 1);
  return fapl;
}

static hid_t create_file(const xd_h5_ctx *c, const char *path) {
  /* SEMI: closing fails while objects are open, so leaks show as errors */
  hid_t fapl = xd_output_fapl();
  if (fapl < 0 || H5Pset_fclose_degree(fapl, H5F_CLOSE_SEMI) < 0) {
    xd_h5_fail(c, XD_ERR_LIB, "make a file access property list for", NULL,
               NULL);
    if (fapl >= 0)
      H5Pclose(fapl);
    return -1;
  }
  /* No free-space reuse: space that a change frees (a replaced /input/case,
   * a truncated dataset) is never written again before the next flush, so
   * the metadata on disk from the last flush always points to intact data
   * and a run killed between two flushes leaves the file of the first. */
  hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  if (fcpl >= 0 &&
      H5Pset_file_space_strategy(fcpl, H5F_FSPACE_STRATEGY_NONE, 0, 1) < 0) {
    H5Pclose(fcpl);
    fcpl = -1;
  }
  if (fcpl < 0) {
    H5Pclose(fapl);
    xd_h5_fail(c, XD_ERR_LIB, "make a file creation property list for", NULL,
               NULL);
    return -1;
  }
  hid_t f = xd_h5_create_partial(c, path, fcpl, fapl);
  H5Pclose(fcpl);
  H5Pclose(fapl);
  return f;
}

int xd_output_create(const char *path, const char *case_text,
                     const xd_params *params, const xd_beam *beam,
                     const char *command_line, xd_output **out, xd_error *err) {
  if (!out)
    return xd_error_set(err, XD_ERR_INPUT, "xd_output_create: out is NULL");
  *out = NULL;
  if (!path || !path[0] || !beam)
    return xd_error_set(err, XD_ERR_INPUT, "xd_output_create: %s is missing",
                        !beam ? "the beam" : "the file name");
  if (strlen(path) >= XD_PATH_MAX)
    return xd_error_set(
        err, XD_ERR_INPUT,
        "HDF5 output: file name longer than %d bytes: '%.64s...'",
        XD_PATH_MAX - 1, path);
  xd_output *o = xd_calloc(1, sizeof *o, err);
  if (!o)
    return XD_ERR_NOMEM;
  o->n_nodes = xd_beam_num_nodes(beam);

  /* The file is made as PATH.partial and renamed to PATH by
   * xd_output_close once everything is written: a run that fails or is
   * killed leaves PATH (an older result) untouched. */
  int rc = xd_partial_begin(&o->part, path, 0, err);
  if (rc != XD_OK) {
    free(o);
    return rc;
  }
  snprintf(o->final, sizeof o->final, "%s", path);
  snprintf(o->path, sizeof o->path, "%s", o->part.path);
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = ctx_of(o, err);
  o->file = create_file(&c, o->path);
  if (o->file < 0) {
    rc = XD_ERR_IO;
    xd_partial_end(&o->part, rc, err);
  } else if ((rc = xd_output_reserve(
                  o, 16.0 * (double)o->n_nodes +
                         (double)strlen(case_text ? case_text : "") + 65536.0,
                  err)) != XD_OK) {
    xd_output_abort(&o, 0);
  } else {
    hid_t root = H5Gopen2(o->file, "/", H5P_DEFAULT);
    if (root < 0)
      rc = xd_h5_fail(&c, XD_ERR_IO, "open group", "/", NULL);
    else {
      rc = write_root_attrs(&c, root, params, command_line);
      H5Gclose(root);
    }
    if (rc == XD_OK)
      rc = write_mesh(&c, o->file, beam, o->n_nodes);
    if (rc == XD_OK)
      rc = write_input(o, &c, case_text, params);
    if (rc == XD_OK)
      rc = flush(o, err);
    if (rc != XD_OK) {
      o->failed = 1;
      xd_output_abort(&o, 0);
    }
  }
  xd_h5_quiet_end(&q);
  if (rc != XD_OK) {
    free(o);
    return rc;
  }
  *out = o;
  return XD_OK;
}

/* ---- results ------------------------------------------------------------ */

/* Make the mesh scale visible in group g as "x" (a hard link to /mesh/x), so
 * that netCDF-4 readers, which look dimensions up in the group and its
 * parents, find the dimension of the per-node datasets. */
static int link_mesh_x(const xd_h5_ctx *c, hid_t file, hid_t g,
                       const char *gpath) {
  htri_t ex = H5Lexists(g, "x", H5P_DEFAULT);
  if (ex < 0)
    return xd_h5_fail(c, XD_ERR_IO, "look up", gpath, "x");
  if (ex > 0)
    return XD_OK;
  if (H5Lcreate_hard(file, XD_MESH_X, g, "x", H5P_DEFAULT, H5P_DEFAULT) < 0)
    return xd_h5_fail(c, XD_ERR_IO, "link " XD_MESH_X " as", gpath, "x");
  return XD_OK;
}

/* n_vars datasets of n values each, every one attached to scale. */
typedef struct {
  const xd_h5_var *vars;
  size_t n_vars;
  size_t n;
  int extendible;
  hid_t scale;
} xd_h5var_list;

static int write_vars(const xd_h5_ctx *c, hid_t g, const char *gpath,
                      const xd_h5var_list *l) {
  for (size_t i = 0; i < l->n_vars; ++i) {
    char dpath[1024];
    xd_h5_join(dpath, sizeof dpath, gpath, l->vars[i].name);
    hid_t d = xd_h5_dataset_1d(c, g, gpath, &l->vars[i], l->n, l->extendible);
    if (d < 0)
      return code_or(c, XD_ERR_IO);
    int rc = xd_h5_attach(c, d, dpath, l->scale);
    H5Dclose(d);
    XD_TRY(rc);
  }
  return XD_OK;
}

/* The time series over t: t is written first and made the scale. */
static int write_series(const xd_h5_ctx *c, hid_t g, const char *gpath,
                        const xd_pass *p) {
  char tpath[1024];
  xd_h5_join(tpath, sizeof tpath, gpath, "t");
  xd_h5_var tv = {"t", p->t, "s", "time", 0};
  hid_t t = xd_h5_dataset_1d(c, g, gpath, &tv, p->n_t, 1);
  if (t < 0)
    return code_or(c, XD_ERR_IO);
  int rc = xd_h5_set_scale(c, t, tpath, "t");
  const xd_h5_var vars[] = {
      {"x_contact", p->x_contact, "m", "contact point position x_c", 0},
      {"contact_force", p->contact_force, "N",
       "wheel-rail contact force F_C (positive in compression)", 0},
      {"wheel_displacement", p->wheel_displacement, "m",
       "wheel displacement z_U (positive downward)", 0},
      {"rail_displacement", p->rail_displacement, "m",
       "rail displacement at the contact point z_T(x_c) (positive downward)", 0},
      {"sprung_displacement", p->sprung_displacement, "m",
       "sprung mass displacement z_S (positive downward)", 0},
      {"wheel_acceleration", p->wheel_acceleration, "m/s^2",
       "wheel acceleration d2 z_U / dt2 (positive downward), from the "
       "solver's state: what an axle-box sensor measures",
       0},
  };
  xd_h5var_list l = {vars, sizeof vars / sizeof vars[0], p->n_t, 1, t};
  if (rc == XD_OK)
    rc = write_vars(c, g, gpath, &l);
  H5Dclose(t);
  return rc;
}

/* n values per node over /mesh/x (linked into g as x). */
static int write_nodal(const xd_h5_ctx *c, hid_t file, hid_t g,
                       const char *gpath, const xd_h5_var *vars, size_t n_vars,
                       size_t n) {
  XD_TRY(link_mesh_x(c, file, g, gpath));
  hid_t x = H5Dopen2(file, XD_MESH_X, H5P_DEFAULT);
  if (x < 0)
    return xd_h5_fail(c, XD_ERR_IO, "open", XD_MESH_X, NULL);
  xd_h5var_list l = {vars, n_vars, n, 0, x};
  int rc = write_vars(c, g, gpath, &l);
  H5Dclose(x);
  return rc;
}

static int write_envelopes(const xd_h5_ctx *c, hid_t file, hid_t g,
                           const char *gpath, const xd_pass *p) {
  const xd_h5_var vars[] = {
      {"support_load_max", p->support_load_max, "N/m",
       "maximum support load max_t (k z + eta z_t), eq. (44)", 1},
      {"deflection_max", p->deflection_max, "m",
       "maximum rail deflection max_t z (positive downward)", 1},
      {"deflection_min", p->deflection_min, "m",
       "minimum rail deflection min_t z (positive downward)", 1},
  };
  const size_t nv = sizeof vars / sizeof vars[0];
  XD_TRY(write_nodal(c, file, g, gpath, vars, nv, p->n_nodes));
  for (size_t i = 0; i < nv; ++i) { /* CF: extrema over the pass's t */
    hid_t ds = H5Dopen2(g, vars[i].name, H5P_DEFAULT);
    if (ds < 0) return xd_h5_fail(c, XD_ERR_IO, "open", gpath, vars[i].name);
    int rc = xd_h5_attr_cell_methods(c, ds, gpath, vars[i].name);
    H5Dclose(ds);
    XD_TRY(rc);
  }
  return XD_OK;
}

/* group/solver_stats: integrator statistics as scalar datasets. */
static int write_solver_stats(const xd_h5_ctx *c, hid_t file,
                              const char *group, const xd_pass *p) {
  char path[512];
  xd_h5_join(path, sizeof path, group, "solver_stats");
  hid_t g = xd_h5_group(c, file, path);
  if (g < 0) return code_or(c, XD_ERR_IO);
  const xd_solver_stats *st = &p->stats;
  const struct {
    const char *name;
    double value;
    const char *units, *long_name;
  } rows[] = {
      {"steps", (double)st->steps, "1", "time steps taken"},
      {"res_evals", (double)st->res_evals, "1", "residual evaluations"},
      {"jac_evals", (double)st->jac_evals, "1", "Jacobian evaluations"},
      {"lin_setups", (double)st->lin_setups, "1",
       "linear solver set-ups (KLU factorisations)"},
      {"nonlin_iters", (double)st->nonlin_iters, "1",
       "nonlinear (Newton) iterations"},
      {"nonlin_fails", (double)st->nonlin_fails, "1",
       "nonlinear convergence failures"},
      {"err_test_fails", (double)st->err_test_fails, "1",
       "local error test failures"},
      {"restarts", (double)st->restarts, "1",
       "restarts at known events (the nose kink)"},
      {"last_step", st->last_step, "s", "last step size"},
      {"last_order", (double)st->last_order, "1", "last BDF order"},
      {"nose_impulse", p->nose_impulse, "N*s",
       "impulse of the rigid wheel at the nose kink (0 if none)"},
      {"nose_x", p->nose_x, "m", "where the nose impulse acted"},
  };
  int rc = XD_OK;
  /* the counts (unit "1") are 64-bit integers, the rest doubles */
  for (size_t i = 0; rc == XD_OK && i < sizeof rows / sizeof rows[0]; ++i)
    rc = strcmp(rows[i].units, "1") == 0
             ? xd_h5_dataset_int64(c, g, path, rows[i].name,
                                   (long long)rows[i].value, rows[i].long_name)
             : xd_h5_dataset_scalar(c, g, path, rows[i].name, rows[i].value,
                                    rows[i].units, rows[i].long_name);
  H5Gclose(g);
  return rc;
}

/* group/contact_loss_x, contact_regain_x: Hertz contact events. */
static int write_events(const xd_h5_ctx *c, hid_t g, const char *gpath,
                        const xd_pass *p) {
  double *buf = p->n_events ? malloc(2 * p->n_events * sizeof *buf) : NULL;
  if (p->n_events && !buf) return xd_error_set(c->err, XD_ERR_NOMEM, "events");
  size_t nl = 0, nr = 0;
  for (size_t i = 0; i < p->n_events; ++i) {
    if (p->event_kind[i] < 0) buf[nl++] = p->event_x[i];
    else buf[p->n_events + nr++] = p->event_x[i];
  }
  xd_h5_var v[2] = {
      {"contact_loss_x", buf, "m", "positions where the wheel lost contact", 0},
      {"contact_regain_x", buf ? buf + p->n_events : NULL, "m",
       "positions where the wheel regained contact", 0}};
  int rc = XD_OK;
  size_t n[2] = {nl, nr};
  for (int k = 0; rc == XD_OK && k < 2; ++k) {
    /* each list is its own dimension (a netCDF coordinate variable) */
    hid_t ds = xd_h5_dataset_1d(c, g, gpath, &v[k], n[k], 1);
    if (ds < 0) {
      rc = code_or(c, XD_ERR_IO);
      break;
    }
    char dpath[512];
    xd_h5_join(dpath, sizeof dpath, gpath, v[k].name);
    rc = xd_h5_set_scale(c, ds, dpath, v[k].name);
    H5Dclose(ds);
  }
  free(buf);
  return rc;
}

/* A new rank-1 dimension scale loc/name (caller closes). */
static hid_t new_scale(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                       const xd_h5_var *v, size_t n) {
  char path[1024];
  xd_h5_join(path, sizeof path, loc_path, v->name);
  hid_t d = xd_h5_dataset_1d(c, loc, loc_path, v, n, 0);
  if (d >= 0 && xd_h5_set_scale(c, d, path, v->name) != XD_OK) {
    H5Dclose(d);
    return -1;
  }
  return d;
}

/* Three quantities over (scale0, scale1), n0 x n1 each. */
static int write_grid3(const xd_h5_ctx *c, hid_t g, const char *gpath,
                       const xd_h5_var vars[3], size_t n0, size_t n1,
                       hid_t scale0, hid_t scale1) {
  int rc = XD_OK;
  for (int i = 0; rc == XD_OK && i < 3; ++i)
    rc = xd_h5_dataset_2d(c, g, gpath, &vars[i], n0, n1, 1, scale0, scale1);
  return rc;
}

/* group/probes: time histories at fixed x, over (/pass/t, x_probe). */
static int write_probes(const xd_h5_ctx *c, hid_t file, hid_t g,
                        const char *group, const xd_pass *p) {
  if (!p->n_probes) return XD_OK;
  char path[512];
  xd_h5_join(path, sizeof path, group, "probes");
  hid_t pg = xd_h5_group(c, file, path);
  if (pg < 0) return code_or(c, XD_ERR_IO);
  const xd_h5_var xv = {"x_probe", p->probe_x, "m",
                        "probe position x (cubic Lagrange interpolation "
                        "through the four nearest nodes)", 0};
  const xd_h5_var vars[3] = {
      {"z", p->probe_z, "m", "rail deflection z at the probe (positive "
       "downward)", 0},
      {"z_t", p->probe_zt, "m/s", "rail velocity z_t at the probe", 0},
      {"support_load", p->probe_q, "N/m",
       "support load k z + eta z_t at the probe, eq. (44)", 0}};
  hid_t xs = new_scale(c, pg, path, &xv, p->n_probes);
  hid_t ts = H5Dopen2(g, "t", H5P_DEFAULT);
  /* CF: time histories at fixed stations */
  int rc = xs < 0 ? code_or(c, XD_ERR_IO)
           : ts < 0 ? xd_h5_fail(c, XD_ERR_IO, "open", group, "t")
                    : xd_h5_attr_feature_type(c, pg, path, "timeSeries");
  if (rc == XD_OK)
    rc = write_grid3(c, pg, path, vars, p->n_t, p->n_probes, ts, xs);
  if (xs >= 0) H5Dclose(xs);
  if (ts >= 0) H5Dclose(ts);
  H5Gclose(pg);
  return rc;
}

/* group/fields: snapshots over (t_field, /mesh/x). */
static int write_fields(const xd_h5_ctx *c, hid_t file, const char *group,
                        const xd_pass *p) {
  if (!(p->field_interval > 0.0)) return XD_OK;
  char path[512];
  xd_h5_join(path, sizeof path, group, "fields");
  hid_t fg = xd_h5_group(c, file, path);
  if (fg < 0) return code_or(c, XD_ERR_IO);
  const xd_h5_var tv = {"t_field", p->field_t, "s",
                        "time of the field snapshots", 0};
  const xd_h5_var vars[2] = {
      {"z", p->field_z, "m", "rail deflection z over x (positive downward)",
       0},
      {"support_load", p->field_q, "N/m",
       "support load k z + eta z_t over x, eq. (44)", 0}};
  hid_t ts = new_scale(c, fg, path, &tv, p->n_fields);
  int rc = ts < 0 ? code_or(c, XD_ERR_IO) : link_mesh_x(c, file, fg, path);
  hid_t xs = rc == XD_OK ? H5Dopen2(file, XD_MESH_X, H5P_DEFAULT) : -1;
  if (rc == XD_OK && xs < 0)
    rc = xd_h5_fail(c, XD_ERR_IO, "open", XD_MESH_X, NULL);
  for (int i = 0; rc == XD_OK && i < 2; ++i)
    rc = xd_h5_dataset_2d(c, fg, path, &vars[i], p->n_fields, p->n_nodes, 1,
                          ts, xs);
  if (xs >= 0) H5Dclose(xs);
  if (ts >= 0) H5Dclose(ts);
  H5Gclose(fg);
  return rc;
}

static int write_pass_group(const xd_h5_ctx *c, hid_t file, const char *group,
                            const xd_pass *p) {
  hid_t g = xd_h5_group(c, file, group);
  if (g < 0)
    return code_or(c, XD_ERR_IO);
  int rc = write_series(c, g, group, p);
  if (rc == XD_OK)
    rc = write_envelopes(c, file, g, group, p);
  if (rc == XD_OK)
    rc = xd_h5_attr_int64(c, g, group, "n_steps", (long long)p->n_steps);
  if (rc == XD_OK)
    rc = xd_h5_attr_double(c, g, group, "wall_time", p->wall_time);
  if (rc == XD_OK)
    rc = xd_h5_attr_string(c, g, group, "wall_time_units", "s");
  if (rc == XD_OK) rc = write_solver_stats(c, file, group, p);
  if (rc == XD_OK) rc = write_events(c, g, group, p);
  if (rc == XD_OK) rc = write_probes(c, file, g, group, p);
  if (rc == XD_OK) rc = write_fields(c, file, group, p);
  H5Gclose(g);
  return rc;
}

static int check_handle(const xd_output *o, const char *group, const char *fn,
                        xd_error *err) {
  if (!o || o->file < 0 || !group || !group[0])
    return xd_error_set(err, XD_ERR_INPUT, "%s: %s is missing", fn,
                        (!o || o->file < 0) ? "the output handle"
                                            : "the group");
  return XD_OK;
}

int xd_output_write_pass(xd_output *o, const char *group, const xd_pass *p,
                         xd_error *err) {
  XD_TRY(check_handle(o, group, "xd_output_write_pass", err));
  if (!p)
    return xd_error_set(err, XD_ERR_INPUT,
                        "xd_output_write_pass: pass is NULL");
  if (p->n_nodes != o->n_nodes)
    return xd_error_set(err, XD_ERR_INPUT,
                        "HDF5 output: pass '%s' has %zu nodes but /mesh/x in "
                        "'%s' has %zu",
                        group, p->n_nodes, o->path, o->n_nodes);
  XD_TRY(xd_output_reserve(o, 8.0 * ((7.0 + 3.0 * (double)p->n_probes) *
                                         (double)p->n_t +
                                     3.0 * (double)p->n_nodes +
                                     2.0 * (double)p->n_events +
                                     (2.0 * (double)p->n_nodes + 1.0) *
                                         (double)p->n_fields) + 65536.0,
                           err));
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = ctx_of(o, err);
  int rc = write_pass_group(&c, o->file, group, p);
  if (rc == XD_OK)
    rc = flush(o, err);
  xd_h5_quiet_end(&q);
  return rc;
}

int xd_output_write_field(xd_output *o, const char *group, const char *name,
                          const double *values, const char *units,
                          const char *long_name, xd_error *err) {
  XD_TRY(check_handle(o, group, "xd_output_write_field", err));
  if (!name || !name[0] || !values)
    return xd_error_set(err, XD_ERR_INPUT,
                        "xd_output_write_field: %s is missing in group '%s'",
                        !values ? "values" : "the name", group);
  XD_TRY(xd_output_reserve(o, 8.0 * (double)o->n_nodes + 4096.0, err));
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = ctx_of(o, err);
  int rc = XD_OK;
  hid_t g = xd_h5_group(&c, o->file, group);
  if (g < 0) {
    rc = code_or(&c, XD_ERR_IO);
  } else {
    xd_h5_var v = {name, values, units ? units : "",
                   long_name ? long_name : name, 0};
    rc = write_nodal(&c, o->file, g, group, &v, 1, o->n_nodes);
    H5Gclose(g);
  }
  if (rc == XD_OK)
    rc = flush(o, err);
  xd_h5_quiet_end(&q);
  return rc;
}

int xd_output_write_scalar(xd_output *o, const char *group, const char *name,
                           double value, const char *units, xd_error *err) {
  XD_TRY(check_handle(o, group, "xd_output_write_scalar", err));
  char uname[512];
  if (!name || !name[0] || strlen(name) + sizeof "_units" > sizeof uname)
    return xd_error_set(err, XD_ERR_INPUT,
                        "xd_output_write_scalar: bad attribute name in '%s'",
                        group);
  snprintf(uname, sizeof uname, "%s_units", name);
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = ctx_of(o, err);
  int rc = XD_OK;
  hid_t g = xd_h5_group(&c, o->file, group);
  if (g < 0) {
    rc = code_or(&c, XD_ERR_IO);
  } else {
    rc = xd_h5_attr_double(&c, g, group, name, value);
    if (rc == XD_OK)
      rc = xd_h5_attr_string(&c, g, group, uname, units ? units : "");
    H5Gclose(g);
  }
  if (rc == XD_OK)
    rc = flush(o, err);
  xd_h5_quiet_end(&q);
  return rc;
}

int xd_output_write_validity(xd_output *o, const xd_validity *v,
                             xd_error *err) {
  XD_TRY(check_handle(o, "/", "xd_output_write_validity", err));
  if (!v || xd_validity_count(v) == 0) return XD_OK;
  char text[4096];
  xd_validity_text(v, text, sizeof text);
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = ctx_of(o, err);
  int rc = xd_h5_attr_string(&c, o->file, "/", "model_range", text);
  if (rc == XD_OK) rc = flush(o, err);
  xd_h5_quiet_end(&q);
  return rc;
}

int xd_output_close_file(xd_output *o, xd_error *err) {
  if (o->file < 0) return XD_OK;
  int rc = XD_OK;
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = ctx_of(o, err);
  if (!o->failed && H5Fflush(o->file, H5F_SCOPE_LOCAL) < 0) {
    rc = xd_h5_fail(&c, XD_ERR_IO, "flush", NULL, NULL);
    o->failed = 1;
  }
  /* every object of the file is closed first, so that the close cannot
   * fail on open objects and leave the file to the library's shutdown */
  hid_t f = o->file;
  o->file = -1;
  ssize_t n = H5Fget_obj_count(f, H5F_OBJ_ALL & ~H5F_OBJ_FILE);
  if (n > 0) {
    hid_t *ids = calloc((size_t)n, sizeof *ids);
    if (ids) {
      n = H5Fget_obj_ids(f, H5F_OBJ_ALL & ~H5F_OBJ_FILE, (size_t)n, ids);
      for (ssize_t i = 0; i < n; ++i) H5Oclose(ids[i]);
      free(ids);
    }
  }
  if (H5Fclose(f) < 0 && rc == XD_OK) {
    rc = xd_h5_fail(&c, XD_ERR_IO, "close", NULL, NULL);
    o->failed = 1;
  }
  xd_h5_quiet_end(&q);
  return rc;
}

int xd_output_close(xd_output **o, xd_error *err) {
  if (!o || !*o)
    return XD_OK;
  xd_output *out = *o;
  *o = NULL;
  int rc = out->failed ? xd_error_set(err, XD_ERR_IO,
                                      "HDF5 output '%s': an earlier write "
                                      "failed; the file is not complete",
                                      out->path)
                       : XD_OK;
  int rc2 = xd_output_close_file(out, err);
  if (rc == XD_OK) rc = rc2;
  /* a failed close keeps PATH.partial as it was (its last flush), as
   * xd_output_abort(&o, 1) does */
  if (rc == XD_OK)
    rc = xd_partial_end(&out->part, rc, err);
  else
    xd_partial_keep(&out->part);
  /* the sidecar follows the commit; its failure leaves PATH as it is */
  if (rc == XD_OK && out->final[0]) rc = xd_xdmf_sidecar(out->final, err);
  free(out);
  return rc;
}

int xd_output_abort(xd_output **o, int keep_partial) {
  if (!o || !*o) return XD_OK;
  xd_output *out = *o;
  *o = NULL;
  xd_error ignore;
  xd_error_clear(&ignore);
  xd_output_close_file(out, &ignore);
  if (keep_partial)
    xd_partial_keep(&out->part);
  else
    xd_partial_end(&out->part, XD_ERR_IO, &ignore); /* removed */
  free(out);
  return XD_OK;
}

const char *xd_output_path(const xd_output *o) { return o ? o->path : NULL; }
