/* crossdyn sweeps: the values of an axis (docs/sweeps.md, "The sweep
 * file"): a list as given, n values of a linear or logarithmic range
 * between two ends in one unit, or a Latin hypercube within bounds. Numbers
 * are written with 15 significant digits and the ends' unit. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep/sweep_axes_impl.h"
#include "core/number_impl.h"

char *xd_sweep_trim(char *s) {
  while (*s == ' ' || *s == '\t') ++s;
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r'))
    s[--n] = '\0';
  return s;
}

int xd_sweep_axis_is_lhs(const axis *a) {
  return a->kind == AX_LHS || a->kind == AX_LHSLOG;
}

/* ---- values: "80 km/h" -> 80, "km/h" ---- */

static int split_quantity(const char *s, double *v, char *unit, size_t n) {
  const char *end = NULL;
  s += strspn(s, " \t");
  if (xd_number_prefix(s, v, &end) != 0) return -1;
  while (*end == ' ' || *end == '\t') ++end;
  if (strlen(end) + 1 > n) return -1;
  snprintf(unit, n, "%s", end);
  return 0;
}

static int push_value(axis *a, const char *v, xd_error *err) {
  if (a->n >= XD_SWEEP_VALUES_MAX)
    return xd_error_set(err, XD_ERR_INPUT, "%s: more than %d values",
                        a->origin, XD_SWEEP_VALUES_MAX);
  char **p = realloc(a->values, (a->n + 1) * sizeof *p);
  if (!p) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  a->values = p;
  if (!(p[a->n] = xd_sweep_strdup(v, err))) return XD_ERR_NOMEM;
  a->n++;
  return XD_OK;
}

static int push_number(axis *a, double v, xd_error *err) {
  char buf[XD_NAME_MAX + 32];
  if (a->unit[0])
    snprintf(buf, sizeof buf, "%.15g %s", v, a->unit);
  else
    snprintf(buf, sizeof buf, "%.15g", v);
  return push_value(a, buf, err);
}

static int parse_list(axis *a, char *text, xd_error *err) {
  for (char *item = text;;) {
    char *comma = strchr(item, ',');
    if (comma) *comma = '\0';
    char *v = xd_sweep_trim(item);
    if (!v[0])
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: an empty item in the list; give values "
                          "separated by one comma",
                          a->origin);
    XD_TRY(push_value(a, v, err));
    if (!comma) return XD_OK;
    item = comma + 1;
  }
}

/* "(a, b, n)" or "(a, b)": the two ends in one unit, n >= 2. */
static int parse_range(axis *a, char *args, int want_n, xd_error *err) {
  const char *what = want_n ? "(first, last, count)" : "(low, high)";
  size_t len = strlen(args);
  if (len < 2 || args[0] != '(' || args[len - 1] != ')')
    return xd_error_set(err, XD_ERR_INPUT, "%s: expected %s", a->origin,
                        what);
  args[len - 1] = '\0';
  char *part[4] = {NULL, NULL, NULL, NULL};
  size_t np = 0;
  for (char *s = args + 1; s && np < 4; ++np) {
    part[np] = s;
    s = strchr(s, ',');
    if (s) *s++ = '\0';
  }
  if (np != (size_t)(want_n ? 3 : 2))
    return xd_error_set(err, XD_ERR_INPUT, "%s: expected %s", a->origin,
                        what);
  char ub[XD_NAME_MAX];
  if (split_quantity(xd_sweep_trim(part[0]), &a->a, a->unit, sizeof a->unit) != 0 ||
      split_quantity(xd_sweep_trim(part[1]), &a->b, ub, sizeof ub) != 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: the ends must be numbers with a unit, e.g. "
                        "'80 km/h'",
                        a->origin);
  if (strcmp(a->unit, ub) != 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: give both ends in one unit ('%s' and '%s')",
                        a->origin, a->unit, ub);
  if (!want_n) return XD_OK;
  char *end = NULL;
  long n = strtol(xd_sweep_trim(part[2]), &end, 10);
  if (!end || *end || n < 2 || n > XD_SWEEP_VALUES_MAX)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: the count '%s' must be a whole number in [2, %d]",
                        a->origin, part[2], XD_SWEEP_VALUES_MAX);
  a->n = (size_t)n; /* values made in make_range */
  return XD_OK;
}

static int check_log_ends(const axis *a, xd_error *err) {
  if (a->a > 0.0 && a->b > 0.0) return XD_OK;
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: a logarithmic range needs two ends > 0", a->origin);
}

static int make_range(axis *a, xd_error *err) {
  size_t n = a->n;
  a->n = 0;
  if (a->kind == AX_LOG) XD_TRY(check_log_ends(a, err));
  for (size_t i = 0; i < n; ++i) {
    double f = (double)i / (double)(n - 1), v;
    if (a->kind == AX_LOG)
      v = i + 1 == n ? a->b : exp(log(a->a) + f * (log(a->b) - log(a->a)));
    else
      v = i + 1 == n ? a->b : a->a + f * (a->b - a->a);
    XD_TRY(push_number(a, v, err));
  }
  return XD_OK;
}

int xd_sweep_axis_parse(axis *a, char *value, xd_error *err) {
  static const char *const fn[] = {"linear", "log", "lhs-log", "lhs"};
  static const axis_kind kind[] = {AX_LINEAR, AX_LOG, AX_LHSLOG, AX_LHS};
  for (size_t k = 0; k < 4; ++k) {
    size_t len = strlen(fn[k]);
    if (strncmp(value, fn[k], len) != 0) continue;
    char *rest = xd_sweep_trim(value + len);
    if (rest[0] != '(') continue;
    a->kind = kind[k];
    int is_lhs = a->kind == AX_LHS || a->kind == AX_LHSLOG;
    XD_TRY(parse_range(a, rest, !is_lhs, err));
    if (a->kind == AX_LHSLOG) XD_TRY(check_log_ends(a, err));
    if (is_lhs && !(a->b > a->a))
      return xd_error_set(err, XD_ERR_INPUT, "%s: expected low < high",
                          a->origin);
    return is_lhs ? XD_OK : make_range(a, err);
  }
  a->kind = AX_LIST;
  return parse_list(a, value, err);
}

/* ---- Latin hypercube ---- */

static uint64_t splitmix64(uint64_t *s) {
  uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

static double uniform01(uint64_t *s) {
  return (double)(splitmix64(s) >> 11) * 0x1.0p-53;
}

int xd_sweep_axis_lhs(axis *a, size_t n, uint64_t *state, xd_error *err) {
  size_t *perm = xd_calloc(n ? n : 1, sizeof *perm, err);
  if (!perm) return XD_ERR_NOMEM;
  for (size_t i = 0; i < n; ++i) perm[i] = i;
  for (size_t i = n; i > 1; --i) { /* Fisher-Yates */
    size_t k = (size_t)(splitmix64(state) % i), t = perm[i - 1];
    perm[i - 1] = perm[k], perm[k] = t;
  }
  int rc = XD_OK;
  for (size_t i = 0; rc == XD_OK && i < n; ++i) {
    double u = ((double)perm[i] + uniform01(state)) / (double)n;
    double v = a->kind == AX_LHSLOG
                   ? exp(log(a->a) + u * (log(a->b) - log(a->a)))
                   : a->a + u * (a->b - a->a);
    rc = push_number(a, v, err);
  }
  free(perm);
  return rc;
}
