/* crossdyn compare: the Markdown report and CMP.h5 (docs/compare.md),
 * each written as PATH.partial and renamed on success. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hdf5.h>

#include "compare/compare_impl.h"
#include "core/partial_impl.h"
#include "crossdyn/version.h"
#include "io/h5util_impl.h"

/* ---- Markdown ------------------------------------------------------------- */

static void md_rows(const xd_compare *c, FILE *f) {
  fprintf(f, "| quantity | axis | n | L2 | L2 rel | max | max rel | peak REF "
             "| peak OTHER | peak rel | peak pos err | lag | common axis, "
             "interpolation |\n|---|---|---|---|---|---|---|---|---|---|---|"
             "---|---|\n");
  for (size_t i = 0; i < c->n_rows; ++i) {
    const xd_compare_row *r = &c->rows[i];
    const xd_compare_norms *n = &r->norms;
    fprintf(f, "| %s | %s [%.6g, %.6g] %s | %zu | %.3e %s | %.3e | %.3e %s "
               "| %.3e | %.6g %s | %.6g %s | %.3e | %+.3e %s | %+.3e %s%s | "
               "%s |\n",
            r->quantity, r->axis, n->lo, n->hi, r->axis_units, n->n, n->l2,
            r->units, n->l2_rel, n->max, r->units, n->max_rel, n->peak_ref,
            r->units, n->peak_other, r->units, n->peak_rel, n->peak_pos,
            r->axis_units, n->lag, r->axis_units,
            n->resampled ? " (resampled)" : "", r->interp);
  }
}

int xd_compare_write_markdown(const xd_compare *c, const char *path,
                              const char *command_line, xd_error *err) {
  xd_partial w;
  XD_TRY(xd_partial_begin(&w, path, 0, err));
  FILE *f = fopen(w.path, "w");
  if (!f)
    return xd_partial_end(&w, xd_error_set(err, XD_ERR_IO,
                                           "cannot write '%s': %s", w.path,
                                           strerror(errno)), err);
  fprintf(f, "# crossdyn compare\n\n`%s`\n\n- REF: `%s`%s%s%s\n- OTHER: `%s`\n",
          command_line ? command_line : "", c->ref.path,
          c->ref.case_name[0] ? " (case " : "", c->ref.case_name,
          c->ref.case_name[0] ? ")" : "", c->oth.path);
  if (c->win_hi > c->win_lo)
    fprintf(f, "- envelope window: x in [%.9g, %.9g] m\n", c->win_lo,
            c->win_hi);
  fprintf(f, "- L2 = sqrt(mean of (OTHER - REF)^2) over the common samples; "
             "rel = divided by max |REF| there; peaks on each series' own "
             "samples; lag > 0: OTHER late (docs/compare.md)\n\n");
  md_rows(c, f);
  const char *notes = xd_compare_notes(c);
  if (notes[0]) fprintf(f, "\nNot compared:\n\n```\n%s```\n", notes);
  if (c->n_tol) {
    fprintf(f, "\nTolerances:\n\n");
    for (size_t i = 0; i < c->n_tol; ++i) {
      const xd_cmp_tolerance *t = &c->tol[i];
      double v = xd_cmp_norm_value(&c->rows[t->row], t->norm);
      fprintf(f, "- %s = %.6g <= %.6g: %s\n", t->key, v, t->value,
              v <= t->value ? "met" : "**exceeded**");
    }
  }
  int rc = ferror(f) ? XD_ERR_IO : XD_OK;
  if (fclose(f) != 0) rc = XD_ERR_IO;
  if (rc != XD_OK)
    xd_error_set(err, rc, "write error on '%s': %s", w.path, strerror(errno));
  return xd_partial_end(&w, rc, err);
}

/* ---- HDF5 ----------------------------------------------------------------- */

/* A scalar norm; a value not computable is the fill value. */
static int put_norm(const xd_h5_ctx *c, hid_t g, const char *gp,
                    const char *name, double v, const char *units,
                    const char *long_name) {
  int fill = !isfinite(v);
  XD_TRY(xd_h5_dataset_scalar(c, g, gp, name, fill ? XD_FILL_VALUE : v, units,
                              long_name));
  if (!fill) return XD_OK;
  char p[256];
  xd_h5_join(p, sizeof p, gp, name);
  hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
  if (d < 0) return xd_h5_fail(c, XD_ERR_IO, "open", p, NULL);
  int rc = xd_h5_attr_fill(c, d, p);
  H5Dclose(d);
  return rc;
}

static int put_norms(const xd_h5_ctx *c, hid_t g, const char *gp,
                     const xd_compare_row *r) {
  const xd_compare_norms *n = &r->norms;
  const char *u = r->units, *au = r->axis_units;
  const struct {
    const char *name;
    double v;
    const char *units, *ln;
  } v[] = {
      {"l2", n->l2, u, "sqrt(mean over the common samples of (OTHER - REF)^2)"},
      {"l2_rel", n->l2_rel, "", "l2 / max |REF| over the common samples"},
      {"max", n->max, u, "max over the common samples of |OTHER - REF|"},
      {"max_rel", n->max_rel, "", "max / max |REF| over the common samples"},
      {"ref_max", n->ref_max, u, "max |REF| over the common samples"},
      {"peak_ref", n->peak_ref, u, "REF's sample of largest |value|"},
      {"peak_other", n->peak_other, u, "OTHER's sample of largest |value|"},
      {"peak_rel", n->peak_rel, "", "|peak_other - peak_ref| / |peak_ref|"},
      {"peak_position_ref", n->peak_pos_ref, au, "where REF's peak is"},
      {"peak_position_other", n->peak_pos_other, au, "where OTHER's peak is"},
      {"peak_position_error", n->peak_pos, au,
       "peak_position_other - peak_position_ref"},
      {"lag", n->lag, au,
       "shift maximising the cross-correlation, OTHER(a) ~ REF(a - lag)"},
  };
  for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i)
    XD_TRY(put_norm(c, g, gp, v[i].name, v[i].v, v[i].units, v[i].ln));
  return XD_OK;
}

/* The common samples: the axis (a dimension scale) and both series,
 * chunked and compressed. */
static int put_curves(const xd_h5_ctx *c, hid_t g, const char *gp,
                      const xd_compare_row *r) {
  xd_h5_var va = {r->axis, r->a, r->axis_units, "the common axis: REF's "
                  "samples within the overlap", 0};
  xd_h5_var vr = {"reference", r->ref, r->units, "REF on the common axis", 0};
  xd_h5_var vo = {"other", r->other, r->units,
                  "OTHER interpolated linearly onto the common axis", 0};
  char p[256];
  hid_t a = xd_h5_dataset_1d(c, g, gp, &va, r->norms.n, 1);
  if (a < 0) return XD_ERR_IO;
  xd_h5_join(p, sizeof p, gp, r->axis);
  int rc = xd_h5_set_scale(c, a, p, r->axis);
  const xd_h5_var *vs[2] = {&vr, &vo};
  for (size_t k = 0; rc == XD_OK && k < 2; ++k) {
    hid_t d = xd_h5_dataset_1d(c, g, gp, vs[k], r->norms.n, 1);
    if (d < 0) {
      rc = XD_ERR_IO;
      break;
    }
    xd_h5_join(p, sizeof p, gp, vs[k]->name);
    rc = xd_h5_attach(c, d, p, a);
    H5Dclose(d);
  }
  H5Dclose(a);
  return rc;
}

static int put_row(const xd_h5_ctx *c, hid_t f, const xd_compare_row *r) {
  char gp[128];
  snprintf(gp, sizeof gp, "/compare/%s", r->quantity);
  hid_t g = xd_h5_group(c, f, gp);
  if (g < 0) return XD_ERR_IO;
  int rc = put_norms(c, g, gp, r);
  if (rc == XD_OK) rc = put_curves(c, g, gp, r);
  if (rc == XD_OK) rc = xd_h5_attr_string(c, g, gp, "axis", r->axis);
  if (rc == XD_OK) rc = xd_h5_attr_string(c, g, gp, "units", r->units);
  if (rc == XD_OK)
    rc = xd_h5_attr_string(c, g, gp, "interpolation", r->interp);
  if (rc == XD_OK)
    rc = xd_h5_attr_int64(c, g, gp, "lag_resampled", r->norms.resampled);
  H5Gclose(g);
  return rc;
}

static void utc_now(char *buf, size_t n) {
  time_t now = time(NULL);
  struct tm tm;
  if (now == (time_t)-1 || !gmtime_r(&now, &tm) ||
      !strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm))
    snprintf(buf, n, "unknown");
}

static int put_attrs(const xd_h5_ctx *c, hid_t f, const xd_compare *cmp,
                     const char *cmdline, char *list, size_t n) {
  hid_t g = xd_h5_group(c, f, "/compare");
  if (g < 0) return XD_ERR_IO;
  size_t len = 0;
  list[0] = '\0';
  for (size_t i = 0; i < cmp->n_rows && len < n; ++i)
    len += (size_t)snprintf(list + len, n - len, "%s%s", i ? "," : "",
                            cmp->rows[i].quantity);
  char utc[32];
  utc_now(utc, sizeof utc);
  const char *names[] = {"reference", "other", "case_name", "quantities",
                         "crossdyn_version", "git_commit", "command_line",
                         "created_utc"};
  const char *vals[] = {cmp->ref.path, cmp->oth.path, cmp->ref.case_name,
                        list, xd_version(), xd_git_commit(),
                        cmdline ? cmdline : "", utc};
  int rc = XD_OK;
  for (size_t i = 0; rc == XD_OK && i < sizeof vals / sizeof vals[0]; ++i)
    rc = xd_h5_attr_string(c, g, "/compare", names[i], vals[i]);
  if (rc == XD_OK && cmp->win_hi > cmp->win_lo) {
    rc = xd_h5_attr_double(c, g, "/compare", "window_start", cmp->win_lo);
    if (rc == XD_OK)
      rc = xd_h5_attr_double(c, g, "/compare", "window_end", cmp->win_hi);
    if (rc == XD_OK)
      rc = xd_h5_attr_string(c, g, "/compare", "window_units", "m");
  }
  H5Gclose(g);
  return rc;
}

int xd_compare_write_h5(const xd_compare *cmp, const char *path,
                        const char *command_line, xd_error *err) {
  char *list = xd_calloc(64 * (cmp->n_rows + 1), 1, err);
  if (!list) return XD_ERR_NOMEM;
  xd_partial w;
  int rc = xd_partial_begin(&w, path, 0, err);
  if (rc != XD_OK) {
    free(list);
    return rc;
  }
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = {w.path, err};
  hid_t f = xd_h5_create_partial(&c, w.path, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) rc = XD_ERR_IO;
  if (rc == XD_OK)
    rc = put_attrs(&c, f, cmp, command_line, list, 64 * (cmp->n_rows + 1));
  for (size_t i = 0; rc == XD_OK && i < cmp->n_rows; ++i)
    rc = put_row(&c, f, &cmp->rows[i]);
  if (rc == XD_OK) {
    hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
    rc = root < 0 ? xd_h5_fail(&c, XD_ERR_IO, "open group", "/", NULL)
                  : xd_h5_attr_cf(&c, root, "crossdyn compare: two results "
                                  "side by side", command_line);
    if (root >= 0) H5Gclose(root);
  }
  if (f >= 0 && H5Fclose(f) < 0 && rc == XD_OK)
    rc = xd_h5_fail(&c, XD_ERR_IO, "close", NULL, NULL);
  xd_h5_quiet_end(&q);
  free(list);
  return xd_partial_end(&w, rc, err);
}
