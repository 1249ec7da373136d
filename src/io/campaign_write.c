/* crossdyn io: the campaign file CAMP.h5 (docs/campaign.md), written as
 * PATH.partial and renamed on success; SI units, no NaN or inf (undefined
 * values are the _FillValue XD_CAMPAIGN_NONE). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hdf5.h>
#include <hdf5_hl.h>

#include "crossdyn/campaign.h"
#include "crossdyn/version.h"
#include "core/partial_impl.h"
#include "io/h5util_impl.h"
#include "io/xdmf_impl.h"

#define CG "/campaign"
#define XG "/compare"

typedef struct {
  xd_h5_ctx c;
  hid_t f, ton, x; /* the file and the two dimension scales */
} wr;

static int fail_rc(const wr *w) {
  return w->c.err && w->c.err->code ? w->c.err->code : XD_ERR_IO;
}

/* A 1-D double over tonnage (dim "tonnage") or x (dim "x"). */
static int put_1d(wr *w, hid_t g, const char *gp, const char *name,
                  const double *v, size_t n, const char *units,
                  const char *long_name, int fill, hid_t scale) {
  xd_h5_var var = {name, v, units, long_name, fill};
  hid_t d = xd_h5_dataset_1d(&w->c, g, gp, &var, n, 0);
  if (d < 0) return fail_rc(w);
  char p[256];
  xd_h5_join(p, sizeof p, gp, name);
  int rc = scale >= 0 ? xd_h5_attach(&w->c, d, p, scale) : XD_OK;
  H5Dclose(d);
  return rc;
}

/* An (n_camp, n_x) double over (tonnage, x). */
static int put_2d(wr *w, hid_t g, const char *gp, const char *name,
                  const double *v, size_t n0, size_t n1, const char *units,
                  const char *long_name) {
  const xd_h5_var var = {name, v, units, long_name, 0};
  return xd_h5_dataset_2d(&w->c, g, gp, &var, n0, n1, 0, w->ton, w->x);
}

/* A 1-D string dataset over tonnage. */
static int put_strings(wr *w, hid_t g, const char *name, const char **s,
                       size_t n, const char *long_name) {
  char p[256];
  xd_h5_join(p, sizeof p, CG, name);
  hsize_t dims = n;
  hid_t t = H5Tcopy(H5T_C_S1), sp = H5Screate_simple(1, &dims, NULL), d = -1;
  int rc = XD_OK;
  if (t < 0 || sp < 0 || H5Tset_size(t, H5T_VARIABLE) < 0 ||
      H5Tset_cset(t, H5T_CSET_UTF8) < 0 ||
      (d = H5Dcreate2(g, name, t, sp, H5P_DEFAULT, H5P_DEFAULT,
                      H5P_DEFAULT)) < 0 ||
      H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, s) < 0)
    rc = xd_h5_fail(&w->c, XD_ERR_IO, "write dataset", p, NULL);
  if (rc == XD_OK) rc = xd_h5_attr_units(&w->c, d, p, XD_H5_TEXT, long_name);
  if (rc == XD_OK) rc = xd_h5_attach(&w->c, d, p, w->ton);
  if (d >= 0) H5Dclose(d);
  if (sp >= 0) H5Sclose(sp);
  if (t >= 0) H5Tclose(t);
  return rc;
}

/* The two dimension scales, tonnage (kg) and x (m). */
static int scales(wr *w, hid_t g, const xd_campaign *c) {
  xd_h5_var vt = {"tonnage", c->tonnage, "kg",
                  "traffic carried by the crossing at each campaign "
                  "(1 Mt = 1e9 kg)", 0};
  xd_h5_var vx = {"x", c->x, "m",
                  "position along the crossing in the first trajectory's x "
                  "(the nose at the attribute nose_position)", 0};
  if ((w->ton = xd_h5_dataset_1d(&w->c, g, CG, &vt, c->n_camp, 0)) < 0 ||
      (w->x = xd_h5_dataset_1d(&w->c, g, CG, &vx, c->n_x, 0)) < 0)
    return fail_rc(w);
  XD_TRY(xd_h5_set_scale(&w->c, w->ton, CG "/tonnage", "tonnage"));
  return xd_h5_set_scale(&w->c, w->x, CG "/x", "x");
}

/* Field 0 (path), 1 (record hash) or 2 (date) of run r of campaign k. */
static const char *run_field(const xd_campaign *c, size_t k, size_t r,
                             size_t field) {
  const xd_campaign_input *t = &c->in[c->first[k] + r];
  return field == 0 ? t->path : field == 1 ? t->record_sha256 : t->date;
}

/* "a; b; c": the field of each run of campaign k (malloc'ed). */
static char *joined(const xd_campaign *c, size_t k, size_t field,
                    xd_error *err) {
  size_t len = 1;
  for (size_t r = 0; r < c->runs[k]; ++r)
    len += strlen(run_field(c, k, r, field)) + 2;
  char *s = xd_calloc(len, 1, err);
  for (size_t r = 0; s && r < c->runs[k]; ++r) {
    if (r) strcat(s, "; ");
    strcat(s, run_field(c, k, r, field));
  }
  return s;
}

static int sources(wr *w, hid_t g, const xd_campaign *c, xd_error *err) {
  const size_t nc = c->n_camp;
  char **s = xd_calloc(3 * nc, sizeof *s, err);
  double *runs = xd_calloc(nc, sizeof *runs, err);
  int rc = s && runs ? XD_OK : XD_ERR_NOMEM;
  for (size_t i = 0; rc == XD_OK && i < 3 * nc; ++i)
    if (!(s[i] = joined(c, i % nc, i / nc, err))) rc = XD_ERR_NOMEM;
  for (size_t k = 0; rc == XD_OK && k < nc; ++k) runs[k] = (double)c->runs[k];
  if (rc == XD_OK)
    rc = put_strings(w, g, "source", (const char **)s, nc,
                     "the trajectory files of each campaign ('; ' between "
                     "runs)");
  if (rc == XD_OK)
    rc = put_strings(w, g, "record_sha256", (const char **)s + nc, nc,
                     "SHA-256 of each trajectory's record (its root "
                     "attribute record_sha256; '; ' between runs)");
  if (rc == XD_OK)
    rc = put_strings(w, g, "date", (const char **)s + 2 * nc, nc,
                     "date of each campaign's records ('; ' between runs)");
  if (rc == XD_OK)
    rc = put_1d(w, g, CG, "runs", runs, nc, "1",
                "runs (trajectories of one tonnage) averaged into each "
                "campaign",
                0, w->ton);
  for (size_t i = 0; s && i < 3 * nc; ++i) free(s[i]);
  free(s);
  free(runs);
  return rc;
}

/* One reading: value (m/kg or m) with its unit, its value in mm per
 * scale Mt, and its definition; a reading not computable has only the
 * definition, which says why. */
static int reading(wr *w, hid_t g, const char *name, int has, double v,
                   const char *units, double per_mt, const char *def) {
  char an[96];
  if (has) {
    XD_TRY(xd_h5_attr_double(&w->c, g, CG, name, v));
    snprintf(an, sizeof an, "%s_units", name);
    XD_TRY(xd_h5_attr_string(&w->c, g, CG, an, units));
    snprintf(an, sizeof an, "%s_mm%s", name,
             per_mt == 10.0 ? "_per_10Mt" : (per_mt == 1.0 ? "_per_Mt" : ""));
    XD_TRY(xd_h5_attr_double(&w->c, g, CG, an,
                             per_mt > 0.0 ? v * 1e3 * per_mt * 1e9 : v * 1e3));
  }
  snprintf(an, sizeof an, "%s_definition", name);
  return xd_h5_attr_string(&w->c, g, CG, an, def);
}

static int intensities(wr *w, hid_t g, const char *pre,
                       const xd_campaign_intensity *I) {
  char n[4][64];
  snprintf(n[0], sizeof n[0], "%soverall_intensity", pre);
  snprintf(n[1], sizeof n[1], "%sinitial_intensity", pre);
  snprintf(n[2], sizeof n[2], "%sO_b", pre);
  snprintf(n[3], sizeof n[3], "%sI_c1", pre);
  XD_TRY(reading(w, g, n[0], 1, I->overall, "m/kg", 10.0,
                 "(D_n - D_1) / (T_n - T_1): nose depth growth from the first "
                 "to the last campaign per tonnage (also in mm per 10 Mt)"));
  XD_TRY(reading(w, g, n[1], 1, I->initial, "m/kg", 1.0,
                 "(D_2 - D_1) / (T_2 - T_1): growth between the first two "
                 "campaigns per tonnage (also in mm per Mt)"));
  XD_TRY(reading(w, g, n[2], I->has_O_b, I->O_b, "m/kg", 10.0,
                 I->has_O_b ? "Table 5 reading O_b: (D_n - D(1 Mt)) / (T_n - "
                              "1 Mt), D(1 Mt) linear in tonnage"
                            : "Table 5 reading O_b needs T_1 <= 1 Mt < T_n: "
                              "not computable from these campaigns"));
  return reading(w, g, n[3], I->has_I_c1, I->I_c1, "m", 0.0,
                 I->has_I_c1 ? "D(T_1 + 1 Mt) - D_1: growth at the nose in the "
                               "first Mt after the first campaign (I_c from "
                               "the first campaign instead of the first pass)"
                             : "D(T_1 + 1 Mt) needs T_n >= T_1 + 1 Mt: not "
                               "computable from these campaigns");
}

static int group_attrs(wr *w, hid_t g, const xd_campaign *c) {
  const xd_trajectory_params *b = &c->in[0].band;
  const char *dn[] = {"nose_position", "dx", "reference_start",
                      "reference_end", "search_half_width", "lambda_min",
                      "lambda_max", "taper"};
  const double dv[] = {c->nose, c->dx, c->p.reference_start,
                       c->p.reference_end, c->p.search_half_width,
                       b->lambda_min, b->lambda_max, b->taper};
  char an[64];
  for (size_t i = 0; i < sizeof dv / sizeof dv[0]; ++i) {
    XD_TRY(xd_h5_attr_double(&w->c, g, CG, dn[i], dv[i]));
    snprintf(an, sizeof an, "%s_units", dn[i]);
    XD_TRY(xd_h5_attr_string(&w->c, g, CG, an, i == 7 ? "" : "m"));
  }
  XD_TRY(xd_h5_attr_double(&w->c, g, CG, "wave_fraction", c->p.wave_fraction));
  XD_TRY(xd_h5_attr_int64(&w->c, g, CG, "order", b->order));
  XD_TRY(xd_h5_attr_string(&w->c, g, CG, "crossing", c->in[0].crossing));
  XD_TRY(xd_h5_attr_string(&w->c, g, CG, "filter", c->in[0].filter));
  return intensities(w, g, "", &c->intensity);
}

static int campaign_group(wr *w, const xd_campaign *c, xd_error *err) {
  hid_t g = xd_h5_group(&w->c, w->f, CG);
  if (g < 0) return XD_ERR_IO;
  const size_t nc = c->n_camp, nx = c->n_x;
  double *mt = xd_calloc(nc, sizeof *mt, err);
  int rc = mt ? scales(w, g, c) : XD_ERR_NOMEM;
  for (size_t k = 0; mt && k < nc; ++k) mt[k] = c->tonnage[k] / 1e9;
  if (rc == XD_OK)
    rc = put_1d(w, g, CG, "tonnage_mt", mt, nc, "Mt",
                "traffic carried at each campaign in megatonnes", 0, w->ton);
  if (rc == XD_OK)
    rc = put_1d(w, g, CG, "x_from_nose", c->x_rel, nx, "m",
                "x - nose_position: position from the crossing nose, "
                "positive in the direction of travel", 0, w->x);
  if (rc == XD_OK)
    rc = put_2d(w, g, CG, "z", c->z, nc, nx, "m",
                "levelled wheel trajectory z_k - (its mean over the "
                "reference zone), positive downward");
  if (rc == XD_OK)
    rc = put_2d(w, g, CG, "growth", c->growth, nc, nx, "m",
                "settlement growth d_k = z_k - z_1 since the first campaign");
  const struct {
    const char *name, *units, *ln;
    const double *v;
    int fill;
  } vars[] = {
      {"offset", "m", "mean of z_k over the reference zone (subtracted)",
       c->offset, 0},
      {"nose_depth", "m", "d_k at the node nearest the nose", c->nose_depth, 0},
      {"trough_position", "m",
       "x of the largest d_k within search_half_width of the nose, from the "
       "nose (parabola through 3 nodes)",
       c->trough_position, 1},
      {"trough_depth", "m", "d_k at the trough", c->trough_depth, 1},
      {"wave_length", "m",
       "extent of the connected region around the trough where d_k > "
       "wave_fraction x trough_depth",
       c->wave_length, 1},
      {"growth_rate", "m/kg",
       "growth of nose_depth per tonnage since the campaign before (1e-12 "
       "m/kg = 1 mm/Mt)",
       c->growth_rate, 1},
  };
  for (size_t i = 0; rc == XD_OK && i < sizeof vars / sizeof vars[0]; ++i)
    rc = put_1d(w, g, CG, vars[i].name, vars[i].v, nc, vars[i].units,
                vars[i].ln, vars[i].fill, w->ton);
  if (rc == XD_OK) rc = sources(w, g, c, err);
  if (rc == XD_OK) rc = group_attrs(w, g, c);
  free(mt);
  H5Gclose(g);
  return rc;
}

static int compare_group(wr *w, const xd_campaign *c) {
  const xd_campaign_sim *s = c->sim;
  hid_t g = xd_h5_group(&w->c, w->f, XG);
  if (g < 0) return XD_ERR_IO;
  const size_t nc = c->n_camp, nx = c->n_x;
  int rc = XD_OK;
  /* netCDF readers look dimensions up in the group and above: link them */
  if (H5Lcreate_hard(w->f, CG "/tonnage", g, "tonnage", H5P_DEFAULT,
                     H5P_DEFAULT) < 0 ||
      H5Lcreate_hard(w->f, CG "/x", g, "x", H5P_DEFAULT, H5P_DEFAULT) < 0)
    rc = xd_h5_fail(&w->c, XD_ERR_IO, "link the scales into", XG, NULL);
  if (rc == XD_OK)
    rc = put_2d(w, g, XG, "z_sim", s->z, nc, nx, "m",
                "simulated wheel trajectory z_U at each campaign's tonnage, "
                "band-passed as the measurements, levelled");
  if (rc == XD_OK)
    rc = put_2d(w, g, XG, "growth_sim", s->growth, nc, nx, "m",
                "simulated growth since the simulated first campaign");
  if (rc == XD_OK)
    rc = put_2d(w, g, XG, "wear_growth", s->wear_growth, nc, nx, "m",
                "growth of the case's wear bump alone (G2, G3), band-passed "
                "and levelled as the measurements");
  const struct {
    const char *name, *units, *ln;
    const double *v;
    int fill;
  } vars[] = {
      {"cycle", "1", "load cycles of the run at each campaign's tonnage",
       s->cycle, 0},
      {"rms", "m", "RMS over the common grid of growth - growth_sim", s->rms,
       0},
      {"nose_depth_diff", "m", "nose_depth measured minus simulated",
       s->nose_depth_diff, 0},
      {"trough_diff", "m", "trough_position measured minus simulated",
       s->trough_diff, 1},
      {"nose_depth_sim", "m", "simulated d_k at the nose", s->nose_depth, 0},
      {"trough_position_sim", "m", "simulated trough position from the nose",
       s->trough_position, 1},
      {"wave_length_sim", "m", "simulated settlement wave length",
       s->wave_length, 1},
      {"wear_nose_depth", "m",
       "growth of the case's wear bump alone (G2, G3) at the nose, "
       "band-passed as the measurements",
       s->wear_nose_depth, 0},
      {"settlement_nose_depth", "m",
       "measured nose_depth less wear_nose_depth: the settlement's part",
       s->settlement_nose_depth, 0},
      {"settlement_nose_depth_sim", "m",
       "nose_depth_sim less wear_nose_depth: the simulated settlement's part",
       s->settlement_nose_depth_sim, 0},
  };
  for (size_t i = 0; rc == XD_OK && i < sizeof vars / sizeof vars[0]; ++i)
    rc = put_1d(w, g, XG, vars[i].name, vars[i].v, nc, vars[i].units,
                vars[i].ln, vars[i].fill, w->ton);
  if (rc == XD_OK) rc = xd_h5_attr_string(&w->c, g, XG, "life_file", s->path);
  if (rc == XD_OK)
    rc = xd_h5_attr_string(&w->c, g, XG, "case_name", s->case_name);
  if (rc == XD_OK) rc = xd_h5_attr_double(&w->c, g, XG, "axle_load", s->axle_load);
  if (rc == XD_OK) rc = xd_h5_attr_double(&w->c, g, XG, "speed", s->speed);
  if (rc == XD_OK)
    rc = xd_h5_attr_double(&w->c, g, XG, "nose_position", s->nose_position);
  if (rc == XD_OK) rc = intensities(w, g, "sim_", &s->intensity);
  if (rc == XD_OK)
    rc = intensities(w, g, "settlement_", &s->settlement_intensity);
  if (rc == XD_OK)
    rc = intensities(w, g, "settlement_sim_", &s->settlement_intensity_sim);
  H5Gclose(g);
  return rc;
}

static int root_attrs(wr *w, const xd_campaign *c, const char *cmdline) {
  hid_t root = H5Gopen2(w->f, "/", H5P_DEFAULT);
  if (root < 0) return xd_h5_fail(&w->c, XD_ERR_IO, "open group", "/", NULL);
  char utc[32];
  time_t now = time(NULL);
  struct tm tm;
  if (now == (time_t)-1 || !gmtime_r(&now, &tm) ||
      !strftime(utc, sizeof utc, "%Y-%m-%dT%H:%M:%SZ", &tm))
    snprintf(utc, sizeof utc, "unknown");
  int rc = xd_h5_attr_string(&w->c, root, "/", "crossing", c->in[0].crossing);
  if (rc == XD_OK)
    rc = xd_h5_attr_string(&w->c, root, "/", "crossdyn_version", xd_version());
  if (rc == XD_OK)
    rc = xd_h5_attr_string(&w->c, root, "/", "git_commit", xd_git_commit());
  if (rc == XD_OK)
    rc = xd_h5_attr_string(&w->c, root, "/", "command_line",
                           cmdline ? cmdline : "");
  if (rc == XD_OK) rc = xd_h5_attr_string(&w->c, root, "/", "created_utc", utc);
  if (rc == XD_OK)
    rc = xd_h5_attr_cf(&w->c, root, "crossdyn campaign: settlement growth over "
                       "tonnage", cmdline);
  H5Gclose(root);
  return rc;
}

int xd_campaign_write(const char *path, const xd_campaign *c,
                      const char *command_line, xd_error *err) {
  xd_partial part;
  XD_TRY(xd_partial_begin(&part, path, 0, err));
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  wr w = {{part.path, err}, -1, -1, -1};
  int rc = XD_OK;
  w.f = xd_h5_create_partial(&w.c, part.path, H5P_DEFAULT, H5P_DEFAULT);
  if (w.f < 0) rc = XD_ERR_IO;
  if (rc == XD_OK) rc = campaign_group(&w, c, err);
  if (rc == XD_OK && c->sim) rc = compare_group(&w, c);
  if (rc == XD_OK) rc = root_attrs(&w, c, command_line);
  if (w.ton >= 0) H5Dclose(w.ton);
  if (w.x >= 0) H5Dclose(w.x);
  if (w.f >= 0 && H5Fclose(w.f) < 0 && rc == XD_OK)
    rc = xd_h5_fail(&w.c, XD_ERR_IO, "close", NULL, NULL);
  xd_h5_quiet_end(&q);
  rc = xd_partial_end(&part, rc, err);
  if (rc == XD_OK) rc = xd_xdmf_sidecar(path, err); /* after the commit */
  return rc;
}
