/* crossdyn io/case: resolving a case, every key checked for unit dimension
 * and range, converted to SI, defaults filled in; then the checks that
 * involve several keys. */
#define _XOPEN_SOURCE 700 /* realpath */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crossdyn/beam.h"
#include "crossdyn/solver.h"
#include "io/case_impl.h"
#include "io/units_impl.h"
#include "core/sysmem_impl.h"

static const xd_case_entry *find_entry_c(const xd_case *c, const char *section,
                                         const char *key) {
  for (size_t i = 0; i < c->n_entries; ++i)
    if (strcmp(c->entries[i].section, section) == 0 &&
        strcmp(c->entries[i].key, key) == 0)
      return &c->entries[i];
  return NULL;
}

/* Where a value came from, for messages: "file:12: [track] dx = '7 mm'"
 * or "<file>: [track] dx (default '...')". */
typedef struct {
  char where[XD_PATH_MAX + 256];
} xd_where;

static void where_of(const xd_case *c, const xd_key *k, const xd_case_entry *e,
                     const char *value, xd_where *w) {
  char origin[XD_PATH_MAX + 32];
  if (e)
    xd_case_origin(c, e, origin, sizeof origin);
  else
    snprintf(origin, sizeof origin, "%s", c->source);
  snprintf(w->where, sizeof w->where, "%s: [%s] %s = '%s'%s", origin,
           k->section, k->key, value, e ? "" : " (default)");
}

static int check_range(const xd_key *k, double v, const xd_where *w,
                       xd_error *err) {
  const char *u = k->unit[0] ? k->unit : "";
  const char *sp = k->unit[0] ? " " : "";
  int ok = 1;
  char expect[128];
  switch (k->range) {
  case XD_RANGE_ANY: break;
  case XD_RANGE_POSITIVE:
    ok = v > 0.0;
    snprintf(expect, sizeof expect, "a value > 0");
    break;
  case XD_RANGE_NONNEG:
    ok = v >= 0.0;
    snprintf(expect, sizeof expect, "a value >= 0");
    break;
  case XD_RANGE_AT_LEAST:
    ok = v >= k->lo;
    snprintf(expect, sizeof expect, "a value >= %g", k->lo);
    break;
  case XD_RANGE_CLOSED:
    ok = v >= k->lo && v <= k->hi;
    snprintf(expect, sizeof expect, "a value in [%g, %g]", k->lo, k->hi);
    break;
  }
  if (ok) return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT, "%s: is %.6g%s%s; expected %s (%s)",
                      w->where, v, sp, u, expect, k->meaning);
}

/* Every number is finite and of a magnitude that the arithmetic of the
 * model can carry: 0 or within [XD_MIN_MAGNITUDE, XD_MAX_MAGNITUDE] in SI. */
static int check_magnitude(const xd_key *k, double v, const xd_where *w,
                           xd_error *err) {
  double a = fabs(v);
  if (isfinite(v) && (a == 0.0 || (a >= XD_MIN_MAGNITUDE &&
                                   a <= XD_MAX_MAGNITUDE)))
    return XD_OK;
  const char *u = k->unit[0] ? k->unit : "";
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: is %.6g%s%s in SI; expected 0 or a magnitude "
                      "within [%g, %g]%s%s (%s)",
                      w->where, v, u[0] ? " " : "", u, XD_MIN_MAGNITUDE,
                      XD_MAX_MAGNITUDE, u[0] ? " " : "", u, k->meaning);
}

static int enum_word(const xd_key *k, const char *value, const xd_where *w,
                     int *out, xd_error *err) {
  for (int i = 0; k->words[i]; ++i)
    if (strcmp(k->words[i], value) == 0) {
      *out = i;
      return XD_OK;
    }
  char allowed[256];
  size_t len = 0;
  allowed[0] = '\0';
  for (size_t i = 0; k->words[i] && len < sizeof allowed; ++i)
    len += (size_t)snprintf(allowed + len, sizeof allowed - len, "%s'%s'",
                            i ? ", " : "", k->words[i]);
  return xd_error_set(err, XD_ERR_INPUT, "%s: unknown word; expected one of %s",
                      w->where, allowed);
}

static void unquote(const char *value, char *buf, size_t n) {
  size_t len = strlen(value);
  if (len >= 2 && value[0] == '"' && value[len - 1] == '"')
    snprintf(buf, n, "%.*s", (int)(len - 2), value + 1);
  else
    snprintf(buf, n, "%s", value);
}

static int store_text(const xd_case *c, const xd_key *k, const char *value,
                      const xd_where *w, char *dst, xd_error *err) {
  char v[XD_PATH_MAX];
  unquote(value, v, sizeof v);
  int n;
  if (k->kind == XD_KIND_PATH && v[0] && v[0] != '/')
    n = snprintf(dst, k->size, "%s/%s", c->base_dir, v);
  else
    n = snprintf(dst, k->size, "%s", v);
  if (n < 0 || (size_t)n >= k->size)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: file name too long (at most %zu characters)",
                        w->where, k->size - 1);
  /* a file that exists is named by its absolute path, so that the
   * resolved case means the same file from any directory */
  char abs[PATH_MAX];
  if (k->kind == XD_KIND_PATH && dst[0] && realpath(dst, abs) &&
      strlen(abs) < k->size)
    memcpy(dst, abs, strlen(abs) + 1);
  /* the resolved case holds it on one line: key = "path" */
  if (k->kind == XD_KIND_PATH && strlen(dst) + strlen(k->key) + 6 > XD_CASE_LINE_MAX)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: the file name resolves to '%.60s...' (%zu "
                        "characters); expected at most %zu: move the file "
                        "or the case nearer the root",
                        w->where, dst, strlen(dst),
                        XD_CASE_LINE_MAX - strlen(k->key) - 6);
  return XD_OK;
}

static int parse_number(xd_units *u, const xd_key *k, const char *value,
                        const xd_where *w, double *out, xd_error *err) {
  char why[512];
  int rc = xd_units_parse_quantity(u, value, k->unit, out, why, sizeof why);
  if (rc == XD_OK) return XD_OK;
  return xd_error_set(err, rc, "%s: %s", w->where, why);
}

static int resolve_key(const xd_case *c, xd_units *u, const xd_key *k,
                       xd_params *p, xd_error *err) {
  const xd_case_entry *e = find_entry_c(c, k->section, k->key);
  if (!e && !k->def) {
    char unit[160] = "";
    if (k->unit[0])
      snprintf(unit, sizeof unit, ", a %s such as '1 %s'",
               xd_units_describe(k->unit), k->unit);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [%s] missing required key '%s' (%s%s)", c->source,
                        k->section, k->key, k->meaning, unit);
  }
  const char *value = e ? e->value : k->def;
  xd_where w;
  where_of(c, k, e, value, &w);
  char *dst = (char *)p + k->offset;
  switch (k->kind) {
  case XD_KIND_QUANTITY:
  case XD_KIND_REAL:
  case XD_KIND_COUNT: {
    double v = NAN; /* "auto" resolves later (solver.dt) */
    if (!(k->allow_auto && strcmp(value, "auto") == 0)) {
      XD_TRY(parse_number(u, k, value, &w, &v, err));
      XD_TRY(check_magnitude(k, v, &w, err));
      XD_TRY(check_range(k, v, &w, err));
    }
    memcpy(dst, &v, sizeof v);
    return XD_OK;
  }
  case XD_KIND_INT: {
    char *end = NULL;
    errno = 0;
    long v = strtol(value, &end, 10);
    while (end && isspace((unsigned char)*end)) ++end;
    if (end == value || *end || errno)
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: not an integer; expected a whole number (%s)",
                          w.where, k->meaning);
    XD_TRY(check_range(k, (double)v, &w, err));
    memcpy(dst, &v, sizeof v);
    return XD_OK;
  }
  case XD_KIND_ENUM: {
    int v = 0;
    XD_TRY(enum_word(k, value, &w, &v, err));
    memcpy(dst, &v, sizeof v);
    return XD_OK;
  }
  case XD_KIND_PATH:
  case XD_KIND_STRING:
    return store_text(c, k, value, &w, dst, err);
  }
  return XD_OK;
}

/* The origin of a key for cross-key messages. */
static void origin_of(const xd_case *c, const char *section, const char *key,
                      char *buf, size_t n) {
  const xd_case_entry *e = find_entry_c(c, section, key);
  if (e)
    xd_case_origin(c, e, buf, n);
  else
    snprintf(buf, n, "%s", c->source);
}

/* [track] fine_zone = "X0, X1": two lengths within the track. */
static int parse_fine_zone(const xd_case *c, xd_params *p, xd_error *err) {
  xd_track_params *t = &p->track;
  char o[XD_PATH_MAX + 32], why[256] = "";
  t->fine_start = 0.0, t->fine_end = t->length;
  const char *s = t->fine_zone + strspn(t->fine_zone, " \t");
  if (!*s) return XD_OK;
  char item[2][XD_NAME_MAX];
  const char *comma = strchr(s, ',');
  int ok = comma && !strchr(comma + 1, ',');
  if (ok) {
    snprintf(item[0], sizeof item[0], "%.*s", (int)(comma - s), s);
    snprintf(item[1], sizeof item[1], "%s", comma + 1);
  }
  double v[2] = {NAN, NAN};
  xd_units *u = NULL;
  XD_TRY(xd_units_create(&u, err));
  for (int k = 0; ok && k < 2; ++k) {
    char *b = item[k] + strspn(item[k], " \t"), *e = b + strlen(b);
    while (e > b && isspace((unsigned char)e[-1])) *--e = '\0';
    ok = xd_units_parse_quantity(u, b, "m", &v[k], why, sizeof why) == XD_OK &&
         !why[0];
  }
  xd_units_destroy(&u);
  const double nose = p->geometry.nose_position;
  if (ok && !(v[0] >= 0.0 && v[1] <= t->length && v[0] < v[1]))
    snprintf(why, sizeof why, "is not an interval within the track [0, %.6g] m",
             t->length);
  else if (ok && !(nose >= v[0] && nose <= v[1]))
    snprintf(why, sizeof why,
             "does not hold the crossing's nose ([geometry] nose_position = "
             "%.6g m)",
             nose);
  if (ok && !why[0]) {
    t->fine_start = v[0], t->fine_end = v[1];
    return XD_OK;
  }
  origin_of(c, "track", "fine_zone", o, sizeof o);
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: [track] fine_zone = '%s' %s; expected two lengths "
                      "X0, X1 such as '2 m, 32 m' with 0 <= X0 < X1 <= length "
                      "around the nose",
                      o, t->fine_zone, why[0] ? why : "is not two lengths");
}

/* [trajectory] band: a named band sets lambda_min and lambda_max, which
 * must then not be given as well. */
static int check_band(const xd_case *c, xd_params *p, xd_error *err) {
  static const struct {
    const char *name;
    double lo, hi;
  } bands[] = {{"short", 0.2, 3.0},
               {"D1", 3.0, 25.0},
               {"D2", 25.0, 70.0},
               {"settlement", 3.0, 40.0}};
  xd_trajectory_params *t = &p->trajectory;
  const char *b = t->band + strspn(t->band, " \t");
  if (!*b) return XD_OK;
  char o[XD_PATH_MAX + 32];
  origin_of(c, "trajectory", "band", o, sizeof o);
  for (size_t i = 0; i < sizeof bands / sizeof bands[0]; ++i) {
    if (strcmp(b, bands[i].name) != 0) continue;
    const char *both = find_entry_c(c, "trajectory", "lambda_min") ? "lambda_min"
                       : find_entry_c(c, "trajectory", "lambda_max") ? "lambda_max"
                                                                    : NULL;
    /* a --set of the wavelengths overrides the file's band */
    const xd_case_entry *eb = find_entry_c(c, "trajectory", "band");
    const xd_case_entry *el = both ? find_entry_c(c, "trajectory", both) : NULL;
    if (el && eb && eb->line > 0 && el->line == 0) return XD_OK;
    if (both)
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: [trajectory] band = '%s' and [trajectory] %s "
                          "are both given; expected one of them (the band "
                          "sets lambda_min = %g m and lambda_max = %g m)",
                          o, b, both, bands[i].lo, bands[i].hi);
    t->lambda_min = bands[i].lo, t->lambda_max = bands[i].hi;
    return XD_OK;
  }
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: [trajectory] band = '%s'; expected 'short', "
                      "'D1', 'D2' or 'settlement' (or no band and "
                      "lambda_min, lambda_max)",
                      o, b);
}

/* The graded mesh's keys (M1, M2): dx_max >= dx, a grading ratio in
 * (1, 1.5], a fine zone in the track around the nose; the mesh builds. */
static int check_mesh(const xd_case *c, xd_params *p, xd_error *err) {
  xd_track_params *t = &p->track;
  char o[XD_PATH_MAX + 32];
  if (isnan(t->dx_max)) t->dx_max = t->dx;
  if (!(t->dx_max >= t->dx) || t->dx_max > 0.25 * t->length) {
    origin_of(c, "track", "dx_max", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [track] dx_max = %.6g m; expected at least dx = "
                        "%.6g m and at most length/4 = %.6g m",
                        o, t->dx_max, t->dx, 0.25 * t->length);
  }
  if (!(t->grading > 1.0)) {
    origin_of(c, "track", "grading", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [track] grading = %.6g; expected a ratio of "
                        "neighbouring cells in (1, 1.5]",
                        o, t->grading);
  }
  XD_TRY(parse_fine_zone(c, p, err));
  if (xd_track_mesh_is_uniform(t)) return XD_OK;
  double *x = NULL;
  size_t n = 0;
  int rc = xd_track_mesh(t, &x, &n, err);
  free(x);
  if (rc == XD_OK) return XD_OK;
  origin_of(c, "track", "dx_max", o, sizeof o);
  return xd_error_context(err, "%s", o);
}

/* The tensionless bed's keys (B1-B5): hanging_mass auto = the track's mass;
 * a void within the track, needing the tensionless bed; the `gap` reading
 * of the settlement needs it too. */
static int check_bed(const xd_case *c, xd_params *p, xd_error *err) {
  xd_track_params *t = &p->track;
  char o[XD_PATH_MAX + 32];
  if (isnan(t->hanging_mass)) t->hanging_mass = t->mass_per_length;
  t->hanging_load = t->hanging_mass * p->vehicle.gravity;
  const int tensionless = t->bed == XD_BED_TENSIONLESS;
  /* each of these opens a gap under the rail, which a bilateral bed has
   * not: the key that asks for one is named */
  char val[64];
  const char *sec = NULL, *key = NULL, *shown = NULL;
  if (p->settlement.settlement_in_geometry == XD_SETTLEMENT_GEOMETRY_GAP)
    sec = "settlement", key = "settlement_in_geometry", shown = "gap";
  else if (t->gap_table[0])
    sec = "track", key = "gap_table", shown = t->gap_table;
  else if (t->void_depth > 0.0) {
    snprintf(val, sizeof val, "%.6g m", t->void_depth);
    sec = "track", key = "void_depth", shown = val;
  }
  if (key && !tensionless) {
    origin_of(c, sec, key, o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [%s] %s = '%s' opens a gap under the rail; "
                        "expected [track] bed = tensionless (the bed is "
                        "bilateral and carries tension)",
                        o, sec, key, shown);
  }
  if (!(t->void_depth > 0.0)) return XD_OK;
  if (!(t->void_start < t->void_end) || t->void_end > t->length) {
    origin_of(c, "track", "void_end", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [track] void_start = %.6g m, void_end = %.6g m; "
                        "expected 0 <= void_start < void_end <= length = "
                        "%.6g m",
                        o, t->void_start, t->void_end, t->length);
  }
  return XD_OK;
}

static int check_grid(const xd_case *c, const xd_params *p, xd_error *err) {
  char o[XD_PATH_MAX + 32];
  const xd_track_params *t = &p->track;
  double cells = t->length / t->dx, whole = round(cells);
  if (!(cells <= XD_MAX_CELLS)) {
    origin_of(c, "track", "dx", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [track] dx = %.6g m gives %.6g cells over "
                        "length = %.6g m; expected at most %.0f cells "
                        "(docs/cases.md, limits)",
                        o, t->dx, cells, t->length, XD_MAX_CELLS);
  }
  if (fabs(cells - whole) > 1e-9 * cells || whole < 4.0) {
    origin_of(c, "track", "dx", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [track] dx = %.10g m does not divide length = "
                        "%.10g m into whole cells (%.10g cells); expected "
                        "length/dx to be a whole number >= 4",
                        o, t->dx, t->length, cells);
  }
  return XD_OK;
}

/* Of two keys of a section that conflict, the one given later is to blame:
 * a --set (line 0) after the file, else the later line; 1 when key a is. */
static int given_later(const xd_case *c, const char *section, const char *a,
                       const char *b) {
  const xd_case_entry *ea = find_entry_c(c, section, a);
  const xd_case_entry *eb = find_entry_c(c, section, b);
  if (!ea) return 0;
  if (!eb) return 1;
  if ((ea->line == 0) != (eb->line == 0)) return ea->line == 0;
  return ea->line == 0 ? ea > eb : ea->line > eb->line;
}

static int check_path(const xd_case *c, const xd_params *p, xd_error *err) {
  char o[XD_PATH_MAX + 32];
  const xd_vehicle_params *v = &p->vehicle;
  double L = p->track.length;
  if (v->x_start < 0.0 || v->x_start > L) {
    origin_of(c, "vehicle", "x_start", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [vehicle] x_start = %.6g m lies outside the beam; "
                        "expected a value in [0, length = %.6g m]",
                        o, v->x_start, L);
  }
  if (v->x_end < 0.0 || v->x_end > L) {
    origin_of(c, "vehicle", "x_end", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [vehicle] x_end = %.6g m lies outside the beam; "
                        "expected a value in [0, length = %.6g m]",
                        o, v->x_end, L);
  }
  if (v->x_end <= v->x_start && given_later(c, "vehicle", "x_start", "x_end")) {
    origin_of(c, "vehicle", "x_start", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [vehicle] x_start = %.6g m is not before x_end = "
                        "%.6g m; expected x_start < x_end (the wheel runs in "
                        "+x)",
                        o, v->x_start, v->x_end);
  }
  if (v->x_end <= v->x_start) {
    origin_of(c, "vehicle", "x_end", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [vehicle] x_end = %.6g m is not beyond x_start = "
                        "%.6g m; expected x_end > x_start (the wheel runs in "
                        "+x)",
                        o, v->x_end, v->x_start);
  }
  return XD_OK;
}

/* The sensor's measuring run (docs/measurements.md): auto = the vehicle's;
 * on the beam, start before end. */
static int check_sensor_run(const xd_case *c, xd_params *p, xd_error *err) {
  char o[XD_PATH_MAX + 32];
  xd_sensor_params *s = &p->sensor;
  const double L = p->track.length;
  if (isnan(s->x_start)) s->x_start = p->vehicle.x_start;
  if (isnan(s->x_end)) s->x_end = p->vehicle.x_end;
  const char *bad = !(s->x_start >= 0.0 && s->x_start <= L)  ? "x_start"
                    : !(s->x_end >= 0.0 && s->x_end <= L)    ? "x_end"
                    : !(s->x_end > s->x_start)               ? "x_end"
                                                             : NULL;
  if (!bad) return XD_OK;
  origin_of(c, "sensor", bad, o, sizeof o);
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: [sensor] x_start = %.6g m, x_end = %.6g m: "
                      "expected 0 <= x_start < x_end <= the track's length "
                      "%.6g m (the measuring run)",
                      o, s->x_start, s->x_end, L);
}

static int check_vehicle(const xd_case *c, const xd_params *p, xd_error *err) {
  char o[XD_PATH_MAX + 32];
  const xd_vehicle_params *v = &p->vehicle;
  double m_S = v->wheel_load / v->gravity - v->unsprung_mass; /* S3 */
  if (v->suspension_frequency > 0.0 && m_S <= 0.0) {
    origin_of(c, "vehicle", "unsprung_mass", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [vehicle] unsprung_mass = %.6g kg leaves no "
                        "sprung mass: wheel_load/gravity - unsprung_mass = "
                        "%.6g kg; expected > 0 when suspension_frequency = "
                        "%.6g Hz > 0 (or set suspension_frequency = 0 Hz for "
                        "a constant load)",
                        o, v->unsprung_mass, m_S, v->suspension_frequency);
  }
  return XD_OK;
}

/* The time steps of a fixed-step pass, or the output samples of an
 * adaptive one: at least 1, at most XD_MAX_STEPS. */
static int check_steps(const xd_case *c, const xd_params *p, xd_error *err) {
  char o[XD_PATH_MAX + 32];
  const double T = (p->vehicle.x_end - p->vehicle.x_start) / p->vehicle.speed;
  const xd_solver_type *type = xd_solver_of(p);
  const int fixed = type && (type->caps & XD_SOLVER_FIXED_STEP);
  const char *key = fixed ? "dt" : "output_interval";
  double h = fixed ? p->solver.dt
                   : (p->solver.output_interval > 0.0
                          ? p->solver.output_interval
                          : p->track.dx / p->vehicle.speed);
  double n = T / h;
  if (n >= 1.0 - 1e-9 && n <= XD_MAX_STEPS) return XD_OK;
  origin_of(c, "solver", key, o, sizeof o);
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: [solver] %s = %.6g s gives %.6g %s over the pass "
                      "of %.6g s (x_start to x_end at the speed); expected "
                      "between 1 and %.0f (docs/cases.md, limits)",
                      o, key, h, n, fixed ? "time steps" : "output samples",
                      T, XD_MAX_STEPS);
}

/* The solver's capability rules (solver.h, one place), with the origin
 * of the method key (or of the contact key when the method is a default). */
static int check_solver(const xd_case *c, xd_params *p, xd_error *err) {
  if (xd_solver_check(xd_solver_of(p), p, err) != XD_OK) {
    char o[XD_PATH_MAX + 32];
    const int given = find_entry_c(c, "solver", "method") != NULL;
    origin_of(c, "solver", given ? "method" : "contact", o, sizeof o);
    return xd_error_context(err, "%s", o);
  }
  if (isnan(p->solver.dt)) p->solver.dt = p->track.dx / p->vehicle.speed;
  if (isnan(p->solver.output_interval)) p->solver.output_interval = 0.0;
  return check_steps(c, p, err);
}

/* [longterm]: the cycle count and the snapshot list are representable. */
static int check_longterm(const xd_case *c, const xd_params *p,
                          xd_error *err) {
  char o[XD_PATH_MAX + 32];
  const xd_longterm_params *lt = &p->longterm;
  if (lt->cycles != floor(lt->cycles)) {
    origin_of(c, "longterm", "cycles", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [longterm] cycles = %.10g; expected a whole "
                        "number of load cycles",
                        o, lt->cycles);
  }
  if (lt->cycles > XD_MAX_CYCLES) {
    origin_of(c, "longterm", "cycles", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [longterm] cycles = %.6g; expected at most %.0f "
                        "load cycles (docs/cases.md, limits)",
                        o, lt->cycles, XD_MAX_CYCLES);
  }
  if (lt->snapshots > XD_MAX_SNAPSHOTS) {
    origin_of(c, "longterm", "snapshots", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [longterm] snapshots = %ld; expected at most %d",
                        o, lt->snapshots, XD_MAX_SNAPSHOTS);
  }
  size_t count = 0;
  const char *s = lt->snapshot_cycles + strspn(lt->snapshot_cycles, " ");
  while (*s) {
    char *end = NULL;
    const char *d = s + strspn(s, "+-");
    double v = strtod(s, &end);
    int ok = end != s && !(d[0] == '0' && (d[1] == 'x' || d[1] == 'X')) &&
             v >= 1.0 && v <= XD_MAX_CYCLES && v == floor(v) &&
             ++count <= XD_MAX_SNAPSHOTS;
    if (ok) { /* then the end, or one comma and the next number */
      s = end + strspn(end, " ");
      if (*s == ',') {
        ++s;
        s += strspn(s, " ");
        ok = *s && *s != ',';
      } else {
        ok = *s == '\0';
      }
    }
    if (!ok) {
      origin_of(c, "longterm", "snapshot_cycles", o, sizeof o);
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: [longterm] snapshot_cycles = '%s': expected "
                          "at most %d whole decimal cycle counts in [1, %.0f] "
                          "separated by commas",
                          o, lt->snapshot_cycles, XD_MAX_SNAPSHOTS,
                          XD_MAX_CYCLES);
    }
  }
  return XD_OK;
}

/* One probe position "15 m" of the list: within the beam. */
static int probe_at(const xd_case *c, xd_units *u, const xd_params *p,
                    const char *text, double *x, xd_error *err) {
  char why[256] = "", o[XD_PATH_MAX + 32];
  double v = NAN;
  int rc = xd_units_parse_quantity(u, text, "m", &v, why, sizeof why);
  if (rc == XD_OK && !(v >= 0.0 && v <= p->track.length))
    snprintf(why, sizeof why, "outside the beam [0, %.6g] m", p->track.length);
  if (rc == XD_OK && !why[0]) {
    *x = v;
    return XD_OK;
  }
  origin_of(c, "output", "probes", o, sizeof o);
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: [output] probes: '%s' %s; expected at most %d "
                      "positions such as '15 m, 17.5 m' within the beam",
                      o, text, why[0] ? why : "is not a length", XD_MAX_PROBES);
}

/* [output] probes: comma-separated lengths into probe_x. */
static int resolve_probes(const xd_case *c, xd_params *p, xd_error *err) {
  xd_output_params *op = &p->output;
  op->n_probes = 0;
  const char *s = op->probes + strspn(op->probes, " \t");
  if (!*s) return XD_OK;
  xd_units *u = NULL;
  XD_TRY(xd_units_create(&u, err));
  int rc = XD_OK;
  while (rc == XD_OK) {
    size_t len = strcspn(s, ",");
    char item[XD_NAME_MAX];
    snprintf(item, sizeof item, "%.*s", (int)len, s);
    char *e = item + strlen(item);
    while (e > item && isspace((unsigned char)e[-1])) *--e = '\0';
    if (op->n_probes == XD_MAX_PROBES) {
      char o[XD_PATH_MAX + 32];
      origin_of(c, "output", "probes", o, sizeof o);
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: [output] probes: more than %d positions", o,
                        XD_MAX_PROBES);
      break;
    }
    rc = probe_at(c, u, p, item, &op->probe_x[op->n_probes], err);
    if (rc != XD_OK) break;
    op->n_probes++;
    if (!s[len]) break;
    s += len + 1;
    s += strspn(s, " \t");
  }
  xd_units_destroy(&u);
  return rc;
}

/* Probes and fields belong to a single pass: a lifecycle writes no /pass. */
static int check_pass_outputs(const xd_case *c, const xd_params *p,
                              xd_error *err) {
  if (!(p->longterm.cycles > 0.0)) return XD_OK;
  const char *key = p->output.n_probes ? "probes"
                    : p->output.field_interval > 0.0 ? "field_interval"
                                                     : NULL;
  if (!key) return XD_OK;
  char o[XD_PATH_MAX + 32];
  origin_of(c, "output", key, o, sizeof o);
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: [output] %s: probes and fields are written for a "
                      "single pass; [longterm] cycles = %.6g runs a "
                      "lifecycle, which writes no /pass (expected cycles = "
                      "0, or no %s)",
                      o, key, p->longterm.cycles, key);
}

/* The memory a run needs, estimated before anything is allocated: per
 * node (the beam, the solver's state, Jacobian and factors; the long-term
 * fields) and per retained time sample (six series). */
double xd_params_memory_estimate(const xd_params *p) {
  const double nodes = (double)xd_track_mesh_cells(&p->track) + 1.0;
  const xd_solver_type *type = xd_solver_of(p);
  const int fixed = type && (type->caps & XD_SOLVER_FIXED_STEP);
  const double per_node = (fixed ? 256.0 : 2048.0) +
                          (p->longterm.cycles > 0.0 ? 512.0 : 0.0);
  const double T = (p->vehicle.x_end - p->vehicle.x_start) / p->vehicle.speed;
  double samples;
  if (fixed)
    samples = T / p->solver.dt / (double)(p->output.every > 0 ? p->output.every : 1);
  else
    samples = T / (p->solver.output_interval > 0.0 ? p->solver.output_interval
                                                   : p->track.dx / p->vehicle.speed);
  double fields = p->output.field_interval > 0.0
                      ? floor(T / p->output.field_interval) + 1.0
                      : 0.0;
  return nodes * per_node +
         (samples + 1.0) * (7.0 + 3.0 * (double)p->output.n_probes) *
             sizeof(double) +
         fields * (2.0 * nodes + 1.0) * sizeof(double);
}

static int check_memory(const xd_case *c, const xd_params *p, xd_error *err) {
  double avail = xd_memory_budget();
  double need = xd_params_memory_estimate(p);
  if (need <= avail) return XD_OK;
  char o[XD_PATH_MAX + 32];
  xd_params q = *p;
  q.output.field_interval = 0.0;
  if (xd_params_memory_estimate(&q) <= 0.5 * need) { /* the fields, mostly */
    origin_of(c, "output", "field_interval", o, sizeof o);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [output] field_interval = %.6g s: the snapshots "
                        "of the pass need about %.3g GiB, more than 3/4 of "
                        "this machine's %.3g GiB; expected a larger interval",
                        o, p->output.field_interval, need / 1073741824.0,
                        avail / 0.75 / 1073741824.0);
  }
  origin_of(c, "track", "dx", o, sizeof o);
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: [track] dx = %.6g m with [solver] dt/output_interval "
                      "and [output] every: the run needs about %.3g GiB, more "
                      "than 3/4 of this machine's %.3g GiB; expected a coarser "
                      "dx, a larger step or a larger output.every",
                      o, p->track.dx, need / 1073741824.0,
                      avail / 0.75 / 1073741824.0);
}

int xd_case_resolve(const xd_case *c, xd_params *out, FILE *warn,
                    xd_error *err) {
  if (!c || !out)
    return xd_error_set(err, XD_ERR_INPUT, "case: nothing to resolve");
  xd_params p;
  memset(&p, 0, sizeof p);
  snprintf(p.name, sizeof p.name, "%s", c->name);
  xd_units *u = NULL;
  XD_TRY(xd_units_create(&u, err));
  int rc = XD_OK;
  for (size_t i = 0; i < xd_case_num_keys && rc == XD_OK; ++i)
    rc = resolve_key(c, u, &xd_case_keys[i], &p, err);
  xd_units_destroy(&u);
  if (rc != XD_OK) return rc;
  XD_TRY(check_grid(c, &p, err));
  XD_TRY(check_mesh(c, &p, err));
  XD_TRY(check_bed(c, &p, err));
  XD_TRY(check_band(c, &p, err));
  XD_TRY(check_path(c, &p, err));
  XD_TRY(check_vehicle(c, &p, err));
  XD_TRY(check_sensor_run(c, &p, err));
  XD_TRY(check_solver(c, &p, err));
  XD_TRY(check_longterm(c, &p, err));
  XD_TRY(resolve_probes(c, &p, err));
  XD_TRY(check_pass_outputs(c, &p, err));
  XD_TRY(check_memory(c, &p, err));
  if (!p.output.file[0]) {
    int n = snprintf(p.output.file, sizeof p.output.file, "%s.h5", p.name);
    if (n < 0 || (size_t)n >= sizeof p.output.file)
      return xd_error_set(err, XD_ERR_INPUT, "%s: case name too long",
                          c->source);
  }
  double v_cr = xd_critical_speed(&p.track);
  if (warn && p.vehicle.speed >= v_cr) {
    char o[XD_PATH_MAX + 32];
    origin_of(c, "vehicle", "speed", o, sizeof o);
    fprintf(warn,
            "crossdyn: warning: %s: [vehicle] speed = %.6g m/s is at or above "
            "the critical speed (4 k EI / m^2)^(1/4) = %.6g m/s of the bed; "
            "the response is resonant\n",
            o, p.vehicle.speed, v_cr);
  }
  *out = p;
  return XD_OK;
}
