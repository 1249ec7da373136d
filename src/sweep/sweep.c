/* crossdyn sweeps: the list of cases, each the base case plus the fixed
 * overrides plus its own, loaded, overridden and resolved like any case
 * (docs/sweeps.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep/sweep_impl.h"

char *xd_sweep_strdup(const char *s, xd_error *err) {
  size_t n = strlen(s) + 1;
  char *d = xd_calloc(n, 1, err);
  if (d) memcpy(d, s, n);
  return d;
}

static void free_strings(char **s, size_t n) {
  for (size_t i = 0; s && i < n; ++i) free(s[i]);
  free(s);
}

int xd_sweep_alloc(xd_sweep **out, xd_error *err) {
  *out = xd_calloc(1, sizeof **out, err);
  if (!*out) return XD_ERR_NOMEM;
  snprintf((*out)->name, sizeof (*out)->name, "sweep");
  (*out)->text = xd_sweep_strdup("", err);
  if (!(*out)->text) {
    free(*out);
    *out = NULL;
    return XD_ERR_NOMEM;
  }
  return XD_OK;
}

void xd_sweep_destroy(xd_sweep **sw) {
  if (!sw || !*sw) return;
  xd_sweep *s = *sw;
  for (size_t i = 0; i < s->n_cases; ++i) {
    free_strings(s->cases[i].ov, s->cases[i].n);
    free(s->cases[i].si);
  }
  free(s->cases);
  free_strings(s->fixed, s->n_fixed);
  free_strings(s->keys, s->n_keys);
  free_strings(s->warned, s->n_warned);
  free(s->units);
  free(s->text);
  free(s);
  *sw = NULL;
}

static int load_base(const xd_sweep *sw, xd_case **c, xd_error *err) {
  return sw->base[0] ? xd_case_load_file(sw->base, c, err)
                     : xd_case_load_default(c, err);
}

int xd_sweep_set_base(xd_sweep *sw, const char *base_path,
                      const char *const *fixed, size_t n_fixed,
                      const char *const *origin, xd_error *err) {
  snprintf(sw->base, sizeof sw->base, "%s", base_path ? base_path : "");
  xd_case *c = NULL;
  XD_TRY(load_base(sw, &c, err));
  int rc = XD_OK;
  sw->fixed = n_fixed ? xd_calloc(n_fixed, sizeof *sw->fixed, err) : NULL;
  if (n_fixed && !sw->fixed) rc = XD_ERR_NOMEM;
  for (size_t i = 0; rc == XD_OK && i < n_fixed; ++i) {
    rc = xd_case_set(c, fixed[i], err);
    if (rc != XD_OK && origin) xd_error_context(err, "%s", origin[i]);
    if (rc == XD_OK && !(sw->fixed[i] = xd_sweep_strdup(fixed[i], err)))
      rc = XD_ERR_NOMEM;
    if (rc == XD_OK) sw->n_fixed = i + 1;
  }
  xd_case_destroy(&c);
  return rc;
}

int xd_sweep_create(const char *base_path, const char *const *fixed,
                    size_t n_fixed, xd_sweep **out, xd_error *err) {
  XD_TRY(xd_sweep_alloc(out, err));
  int rc = xd_sweep_set_base(*out, base_path, fixed, n_fixed, NULL, err);
  if (rc != XD_OK) xd_sweep_destroy(out);
  return rc;
}

/* ---- keys that vary ---- */

static int key_of(const char *assignment, char *key, size_t n) {
  const char *eq = strchr(assignment, '=');
  size_t len = eq ? (size_t)(eq - assignment) : strlen(assignment);
  while (len && (assignment[len - 1] == ' ' || assignment[len - 1] == '\t'))
    --len;
  if (len + 1 > n) return -1;
  memcpy(key, assignment, len);
  key[len] = '\0';
  return 0;
}

static long find_key(const xd_sweep *sw, const char *key) {
  for (size_t k = 0; k < sw->n_keys; ++k)
    if (strcmp(sw->keys[k], key) == 0) return (long)k;
  return -1;
}

static int add_key(xd_sweep *sw, const char *key, xd_error *err) {
  if (find_key(sw, key) >= 0) return XD_OK;
  if (sw->n_keys == sw->cap_keys) {
    size_t cap = sw->cap_keys ? 2 * sw->cap_keys : 8;
    char **k = realloc(sw->keys, cap * sizeof *k);
    if (!k) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (keys)");
    sw->keys = k;
    char(*u)[XD_SWEEP_UNITS_MAX] = realloc(sw->units, cap * sizeof *u);
    if (!u) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (keys)");
    sw->units = u;
    sw->cap_keys = cap;
  }
  if (!(sw->keys[sw->n_keys] = xd_sweep_strdup(key, err))) return XD_ERR_NOMEM;
  sw->units[sw->n_keys][0] = '\0';
  sw->n_keys++;
  return XD_OK;
}

typedef struct {
  const xd_sweep *sw;
  double *si;
  char (*units)[XD_SWEEP_UNITS_MAX];
} si_ctx;

static void si_visitor(void *ctx, const char *section, const char *key,
                       int is_number, double value, const char *text,
                       const char *units) {
  si_ctx *s = ctx;
  (void)text;
  char name[XD_NAME_MAX];
  snprintf(name, sizeof name, "%s.%s", section, key);
  long k = find_key(s->sw, name);
  if (k < 0) return;
  s->si[k] = is_number ? value : NAN;
  snprintf(s->units[k], XD_SWEEP_UNITS_MAX, "%s", units ? units : "");
}

/* ---- cost ---- */

static double case_cost(const xd_params *p) {
  double nodes = p->track.length / p->track.dx + 1.0;
  double t = (p->vehicle.x_end - p->vehicle.x_start) / p->vehicle.speed;
  int adaptive = p->solver.method != XD_METHOD_NEWMARK_PAPER;
  double h = adaptive ? p->solver.output_interval : p->solver.dt;
  if (!(h > 0.0)) h = p->track.dx / p->vehicle.speed;
  double steps = t / h;
  double passes = 1.0;
  double N = p->longterm.cycles;
  if (N > 0.0)
    passes = p->longterm.cycle_jump == XD_CYCLE_JUMP_OFF
                 ? N
                 : fmin(N, 20.0 + 25.0 * log10(N + 1.0));
  double c = nodes * steps * passes * (adaptive ? 20.0 : 1.0);
  if (!(c > 0.0) || !isfinite(c)) return 0.0;
  double r = pow(10.0, floor(log10(c)) - 5.0); /* 6 digits: equal costs tie */
  return nearbyint(c / r) * r;
}

/* ---- cases ---- */

static int apply(const xd_sweep *sw, const xd_sweep_entry *e, xd_case **c,
                 xd_error *err) {
  XD_TRY(load_base(sw, c, err));
  for (size_t k = 0; k < sw->n_fixed; ++k)
    XD_TRY(xd_case_set(*c, sw->fixed[k], err));
  for (size_t k = 0; k < e->n; ++k) XD_TRY(xd_case_set(*c, e->ov[k], err));
  return XD_OK;
}

static void join_overrides(const xd_sweep_entry *e, char *buf, size_t n) {
  size_t len = 0;
  buf[0] = '\0';
  for (size_t k = 0; k < e->n && len < n; ++k)
    len += (size_t)snprintf(buf + len, n - len, "%s%s", k ? ", " : "",
                            e->ov[k]);
}

/* Warnings of one case, each distinct line once. */
static void pass_warnings(xd_sweep *sw, char *text, FILE *warn) {
  for (char *line = strtok(text, "\n"); line; line = strtok(NULL, "\n")) {
    int seen = 0;
    for (size_t i = 0; i < sw->n_warned && !seen; ++i)
      seen = strcmp(sw->warned[i], line) == 0;
    if (seen) continue;
    if (warn) fprintf(warn, "%s\n", line);
    char **w = realloc(sw->warned, (sw->n_warned + 1) * sizeof *w);
    if (!w) return;
    sw->warned = w;
    if ((w[sw->n_warned] = xd_sweep_strdup(line, NULL))) sw->n_warned++;
  }
}

static int resolve_entry(const xd_sweep *sw, const xd_sweep_entry *e,
                         xd_case **c, xd_params *p, FILE *warn,
                         xd_error *err) {
  int rc = apply(sw, e, c, err);
  if (rc == XD_OK) rc = xd_case_resolve(*c, p, warn, err);
  return rc;
}

/* Check the entry as case index i: resolve, cost, SI values of the keys. */
static int check_entry(xd_sweep *sw, xd_sweep_entry *e, size_t i, FILE *warn,
                       xd_error *err) {
  xd_case *c = NULL;
  xd_params *p = xd_calloc(1, sizeof *p, err);
  if (!p) return XD_ERR_NOMEM;
  char *wtext = NULL;
  size_t wlen = 0;
  FILE *w = warn ? open_memstream(&wtext, &wlen) : NULL;
  int rc = resolve_entry(sw, e, &c, p, w, err);
  if (w) fclose(w);
  if (rc == XD_OK && wtext) pass_warnings(sw, wtext, warn);
  free(wtext);
  if (rc != XD_OK) {
    char ov[768];
    join_overrides(e, ov, sizeof ov);
    xd_error_context(err, "%s: case %zu (%s)", sw->source[0] ? sw->source
                                                             : "sweep",
                     i, e->n ? ov : "no overrides");
  } else {
    e->cost = case_cost(p);
    si_ctx s = {sw, e->si, sw->units};
    xd_params_visit(p, si_visitor, &s);
  }
  xd_case_destroy(&c);
  free(p);
  return rc;
}

static int grow_cases(xd_sweep *sw, xd_error *err) {
  if (sw->n_cases < sw->cap_cases) return XD_OK;
  if (sw->n_cases >= XD_SWEEP_MAX_CASES)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: more than %d cases; split the sweep",
                        sw->source[0] ? sw->source : "sweep",
                        XD_SWEEP_MAX_CASES);
  size_t cap = sw->cap_cases ? 2 * sw->cap_cases : 16;
  xd_sweep_entry *c = realloc(sw->cases, cap * sizeof *c);
  if (!c) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (cases)");
  sw->cases = c;
  sw->cap_cases = cap;
  return XD_OK;
}

/* Re-size every case's SI values to the keys (a new key). */
static int widen_si(xd_sweep *sw, xd_error *err) {
  for (size_t i = 0; i < sw->n_cases; ++i) {
    double *si = realloc(sw->cases[i].si, sw->n_keys * sizeof *si);
    if (!si) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
    sw->cases[i].si = si;
  }
  return XD_OK;
}

static int fill_entry(xd_sweep *sw, xd_sweep_entry *e,
                      const char *const *ov, size_t n, xd_error *err) {
  e->ov = n ? xd_calloc(n, sizeof *e->ov, err) : NULL;
  if (n && !e->ov) return XD_ERR_NOMEM;
  for (size_t k = 0; k < n; ++k) {
    char key[XD_NAME_MAX];
    if (key_of(ov[k], key, sizeof key) != 0 || !strchr(ov[k], '='))
      return xd_error_set(err, XD_ERR_INPUT,
                          "sweep: case %zu: override '%.200s' is not "
                          "section.key=value",
                          sw->n_cases, ov[k]);
    XD_TRY(add_key(sw, key, err));
    if (!(e->ov[k] = xd_sweep_strdup(ov[k], err))) return XD_ERR_NOMEM;
    e->n = k + 1;
  }
  e->si = xd_calloc(sw->n_keys ? sw->n_keys : 1, sizeof *e->si, err);
  return e->si ? XD_OK : XD_ERR_NOMEM;
}

int xd_sweep_add_case(xd_sweep *sw, const char *const *overrides, size_t n,
                      FILE *warn, xd_error *err) {
  XD_TRY(grow_cases(sw, err));
  size_t keys_before = sw->n_keys;
  xd_sweep_entry e;
  memset(&e, 0, sizeof e);
  int rc = fill_entry(sw, &e, overrides, n, err);
  if (rc == XD_OK && sw->n_keys != keys_before) rc = widen_si(sw, err);
  if (rc == XD_OK) {
    for (size_t k = 0; k < sw->n_keys; ++k) e.si[k] = NAN;
    rc = check_entry(sw, &e, sw->n_cases, warn, err);
  }
  if (rc == XD_OK && sw->n_keys != keys_before) { /* earlier cases' values */
    for (size_t i = 0; rc == XD_OK && i < sw->n_cases; ++i)
      rc = check_entry(sw, &sw->cases[i], i, NULL, err);
  }
  if (rc != XD_OK) {
    free_strings(e.ov, e.n);
    free(e.si);
    return rc;
  }
  sw->cases[sw->n_cases++] = e;
  return XD_OK;
}

int xd_sweep_case(const xd_sweep *sw, size_t i, xd_case **c, xd_params *p,
                  FILE *warn, xd_error *err) {
  *c = NULL;
  if (i >= sw->n_cases)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: there is no case %zu (the sweep has %zu, 0 to "
                        "%zu)",
                        sw->source[0] ? sw->source : "sweep", i, sw->n_cases,
                        sw->n_cases ? sw->n_cases - 1 : 0);
  int rc = resolve_entry(sw, &sw->cases[i], c, p, warn, err);
  if (rc != XD_OK) xd_case_destroy(c);
  return rc;
}

/* ---- accessors ---- */

size_t xd_sweep_num_cases(const xd_sweep *sw) { return sw ? sw->n_cases : 0; }
const char *xd_sweep_name(const xd_sweep *sw) { return sw->name; }
const char *xd_sweep_text(const xd_sweep *sw) { return sw->text; }
size_t xd_sweep_num_overrides(const xd_sweep *sw, size_t i) {
  return i < sw->n_cases ? sw->cases[i].n : 0;
}
const char *xd_sweep_override(const xd_sweep *sw, size_t i, size_t k) {
  return i < sw->n_cases && k < sw->cases[i].n ? sw->cases[i].ov[k] : NULL;
}
size_t xd_sweep_num_keys(const xd_sweep *sw) { return sw->n_keys; }
const char *xd_sweep_key(const xd_sweep *sw, size_t k) {
  return k < sw->n_keys ? sw->keys[k] : NULL;
}
const char *xd_sweep_key_units(const xd_sweep *sw, size_t k) {
  return k < sw->n_keys ? sw->units[k] : NULL;
}
double xd_sweep_value(const xd_sweep *sw, size_t i, size_t k) {
  return i < sw->n_cases && k < sw->n_keys ? sw->cases[i].si[k] : NAN;
}
double xd_sweep_cost(const xd_sweep *sw, size_t i) {
  return i < sw->n_cases ? sw->cases[i].cost : 0.0;
}
