/* crossdyn: a measured table along the track: the geometry error, G4
 * (natural cubic spline), or the gap under the rail, B6 (piecewise linear). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geometry/table_impl.h"
#include "io/units_impl.h"

struct xd_table {
  size_t n;
  double *x, *z, *m; /* m: second derivatives at the knots */
};

/* The factor to metres of a column's length unit, by udunits2 (io/units.c:
 * any length unit it knows, "um", "in", "km" included); the unit system is
 * read once per table, on its units header. */
static int unit_scale(xd_units **u, const char *unit, double *s, char *why,
                      size_t n, xd_error *err) {
  if (!*u) XD_TRY(xd_units_create(u, err));
  return xd_units_convert(*u, 1.0, unit, "m", s, why, n);
}

/* The knots, with m = 0 (calloc): piecewise linear until a spline is
 * solved for m. */
static xd_table *table_alloc(size_t n, const double *x, const double *z,
                             xd_error *err) {
  xd_table *t = xd_calloc(1, sizeof *t, err);
  if (!t) return NULL;
  t->n = n;
  t->x = xd_calloc(4 * n, sizeof(double), err);
  if (!t->x) {
    free(t);
    return NULL;
  }
  t->z = t->x + n;
  t->m = t->z + n;
  memcpy(t->x, x, n * sizeof *x);
  memcpy(t->z, z, n * sizeof *z);
  return t;
}

int xd_table_create_linear(size_t n, const double *x, const double *z,
                           xd_table **out, xd_error *err) {
  *out = table_alloc(n, x, z, err);
  return *out ? XD_OK : XD_ERR_NOMEM;
}

int xd_table_create(size_t n, const double *x, const double *z,
                    xd_table **out, xd_error *err) {
  *out = NULL;
  xd_table *t = table_alloc(n, x, z, err);
  if (!t) return XD_ERR_NOMEM;
  double *c = t->m + n; /* scratch for the tridiagonal sweep */
  /* natural spline: m_0 = m_{n-1} = 0, tridiagonal system (Thomas) */
  t->m[0] = 0.0, c[0] = 0.0;
  for (size_t i = 1; i + 1 < n; ++i) {
    double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    double rhs = 6.0 * ((z[i + 1] - z[i]) / h1 - (z[i] - z[i - 1]) / h0);
    double diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
    c[i] = h1 / diag;
    t->m[i] = (rhs - h0 * t->m[i - 1]) / diag;
  }
  t->m[n - 1] = 0.0;
  for (size_t i = n - 1; i-- > 1;) t->m[i] -= c[i] * t->m[i + 1];
  *out = t;
  return XD_OK;
}

void xd_table_destroy(xd_table **t) {
  if (!t || !*t) return;
  free((*t)->x);
  free(*t);
  *t = NULL;
}

void xd_table_eval(const xd_table *t, double x, double *z, double *dz,
                   double *d2z) {
  const size_t n = t->n;
  if (x <= t->x[0] || x >= t->x[n - 1]) {
    *z = x <= t->x[0] ? t->z[0] : t->z[n - 1];
    *dz = *d2z = 0.0;
    return;
  }
  size_t lo = 0, hi = n - 1; /* bisection: x[lo] <= x < x[hi] */
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (t->x[mid] <= x) lo = mid;
    else hi = mid;
  }
  double h = t->x[hi] - t->x[lo], a = (t->x[hi] - x) / h, b = 1.0 - a;
  double m0 = t->m[lo], m1 = t->m[hi];
  *z = a * t->z[lo] + b * t->z[hi] +
       ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
  *dz = (t->z[hi] - t->z[lo]) / h +
        (-(3.0 * a * a - 1.0) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
  *d2z = a * m0 + b * m1;
}

/* Read a whole file into memory (NUL-terminated); refuses NUL bytes. */
static int slurp(const xd_table_kind *kind, const char *path,
                 const char *case_file, char **text, size_t *len,
                 xd_error *err) {
  *text = NULL, *len = 0;
  FILE *f = fopen(path, "rb");
  if (!f)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s = '%s': cannot read the file "
                        "(%s)",
                        case_file, kind->key, path, strerror(errno));
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  int rc = buf ? XD_OK : XD_ERR_NOMEM;
  while (rc == XD_OK) {
    n += fread(buf + n, 1, cap - 1 - n, f);
    if (n < cap - 1) break;
    if (cap > XD_TABLE_MAX_BYTES) {
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s = '%s': larger than %d MiB",
                        case_file, kind->key, path, XD_TABLE_MAX_BYTES >> 20);
      break;
    }
    char *nb = realloc(buf, 2 * cap);
    if (!nb) rc = XD_ERR_NOMEM;
    else buf = nb, cap *= 2;
  }
  if (rc == XD_OK && ferror(f))
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: %s = '%s': read error", case_file, kind->key,
                      path);
  fclose(f);
  if (rc == XD_ERR_NOMEM)
    xd_error_set(err, rc, "out of memory reading '%s'", path);
  if (rc == XD_OK) {
    buf[n] = '\0';
    if (strlen(buf) != n)
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s = '%s': contains a NUL byte, "
                        "not a text file",
                        case_file, kind->key, path);
  }
  if (rc != XD_OK) {
    free(buf);
    return rc;
  }
  *text = buf, *len = n;
  return XD_OK;
}

const xd_table_kind XD_TABLE_GEOMETRY = {"[geometry] table", -HUGE_VAL, 0};
const xd_table_kind XD_TABLE_GAP = {"[track] gap_table", 0.0, 1};

int xd_table_read(const char *path, const char *case_file, xd_table **out,
                  char **text, xd_error *err) {
  return xd_table_read_kind(&XD_TABLE_GEOMETRY, path, case_file, out, text,
                            err);
}

int xd_table_parse(const char *text, size_t len, const char *origin,
                   const char *case_file, xd_table **out, xd_error *err) {
  return xd_table_parse_kind(&XD_TABLE_GEOMETRY, text, len, origin, case_file,
                             out, err);
}

int xd_table_load_kind(const xd_table_kind *kind, const char *path,
                       const char *case_file, const char *text, size_t len,
                       xd_table **out, char **bytes, size_t *nbytes,
                       xd_error *err) {
  *out = NULL, *bytes = NULL, *nbytes = 0;
  if (!text) {
    XD_TRY(xd_table_read_kind(kind, path, case_file, out, bytes, err));
    *nbytes = strlen(*bytes);
    return XD_OK;
  }
  char *copy = xd_calloc(len + 1, 1, err);
  if (!copy) return XD_ERR_NOMEM;
  memcpy(copy, text, len);
  int rc = xd_table_parse_kind(kind, text, len, path[0] ? path : "(embedded)",
                               case_file, out, err);
  if (rc != XD_OK) {
    free(copy);
    return rc;
  }
  *bytes = copy, *nbytes = len;
  return XD_OK;
}

int xd_table_read_kind(const xd_table_kind *kind, const char *path,
                       const char *case_file, xd_table **out, char **text,
                       xd_error *err) {
  *out = NULL;
  if (text) *text = NULL;
  char *buf = NULL;
  size_t len = 0;
  XD_TRY(slurp(kind, path, case_file, &buf, &len, err));
  int rc = xd_table_parse_kind(kind, buf, len, path, case_file, out, err);
  if (rc == XD_OK && text) *text = buf;
  else free(buf);
  return rc;
}

/* One data line "x z" (separators: blanks, ',' or ';'); 1 when read. */
static int read_pair(const char *s, double *a, double *b) {
  char *end = NULL;
  *a = strtod(s, &end);
  if (end == s) return 0;
  s = end;
  size_t sep = strspn(s, " \t,;");
  if (sep == 0) return 0;
  s += sep;
  *b = strtod(s, &end);
  if (end == s) return 0;
  s = end + strspn(end, " \t\r,;");
  return *s == '\0' || *s == '\n' || *s == '#';
}

/* A number that strtod reads but a table must not hold: hexadecimal (in
 * either column). */
static int hex_number(const char *s) {
  for (int col = 0; col < 2; ++col) {
    s += strspn(s, " \t,;+-");
    if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) return 1;
    s += strcspn(s, " \t,;");
  }
  return 0;
}

typedef struct {
  size_t n, cap;
  double *x, *z;
} pts;

static int push(pts *p, double x, double z, xd_error *err) {
  if (p->n == p->cap) {
    size_t cap = p->cap ? 2 * p->cap : 256;
    double *nx = realloc(p->x, cap * sizeof *nx);
    if (!nx) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (table)");
    p->x = nx;
    double *nz = realloc(p->z, cap * sizeof *nz);
    if (!nz) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (table)");
    p->z = nz;
    p->cap = cap;
  }
  p->x[p->n] = x, p->z[p->n] = z;
  p->n++;
  return XD_OK;
}

/* One line of the table; blank and comment lines and the units header are
 * handled here. */
static int parse_line(const xd_table_kind *kind, const char *s,
                      size_t line_no, const char *origin,
                      const char *case_file, xd_units **u, double *sx,
                      double *sz, pts *p, xd_error *err) {
  s += strspn(s, " \t");
  if (*s == '\0' || *s == '\n' || *s == '\r') return XD_OK;
  if (*s == '#') {
    char ux[16], uz[16], why[256] = "";
    if (sscanf(s, "# units: %15s %15s", ux, uz) != 2) return XD_OK;
    int rc = unit_scale(u, ux, sx, why, sizeof why, err);
    const char *bad = ux;
    if (rc == XD_OK) {
      bad = uz;
      rc = unit_scale(u, uz, sz, why, sizeof why, err);
    }
    if (rc != XD_OK && !*u) return rc; /* udunits2 itself failed */
    if (rc != XD_OK)
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: %s = '%s', line %zu: units "
                          "'%s %s' not understood: %s column unit '%s': %s; "
                          "expected two length units such as m, cm, mm, um",
                          case_file, kind->key, origin, line_no, ux, uz,
                          bad == ux ? "the x" : "the z", bad, why);
    return XD_OK;
  }
  double a, b;
  if (!read_pair(s, &a, &b) || hex_number(s))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s = '%s', line %zu: expected two "
                        "decimal numbers 'x z', got '%.40s'",
                        case_file, kind->key, origin, line_no, s);
  double x = a * *sx, z = b * *sz;
  if (!isfinite(x) || !isfinite(z) || fabs(x) > XD_TABLE_MAX_ABS ||
      fabs(z) > XD_TABLE_MAX_ABS)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s = '%s', line %zu: x = %g, z = "
                        "%g: expected finite values within +-%g m",
                        case_file, kind->key, origin, line_no, a, b, XD_TABLE_MAX_ABS);
  if (z < kind->z_min)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s = '%s', line %zu: the value %g m is below "
                        "%g m, the least this table may hold",
                        case_file, kind->key, origin, line_no, z,
                        kind->z_min);
  if (p->n > 0 && x > p->x[p->n - 1] && x - p->x[p->n - 1] < XD_TABLE_MIN_DX)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s = '%s', line %zu: x = %g is "
                        "%.3g m after the previous point; expected points at "
                        "least %g m apart",
                        case_file, kind->key, origin, line_no, a, x - p->x[p->n - 1],
                        XD_TABLE_MIN_DX);
  if (p->n > 0 && !(x > p->x[p->n - 1]))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s = '%s', line %zu: x = %g does "
                        "not increase (previous %g): the table must be "
                        "strictly monotonic in x",
                        case_file, kind->key, origin, line_no, a, p->x[p->n - 1] / *sx);
  return push(p, x, z, err);
}

int xd_table_parse_kind(const xd_table_kind *kind, const char *text,
                        size_t len, const char *origin, const char *case_file,
                        xd_table **out, xd_error *err) {
  *out = NULL;
  double sx = 1.0, sz = 1.0;
  xd_units *u = NULL; /* read on a units header */
  pts p = {0, 0, NULL, NULL};
  char line[1024];
  size_t line_no = 0, pos = 0;
  int rc = XD_OK;
  while (rc == XD_OK && pos < len) {
    size_t n = 0;
    while (pos + n < len && text[pos + n] != '\n' && text[pos + n] != '\0') ++n;
    ++line_no;
    if (n >= sizeof line) {
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s = '%s', line %zu: longer than "
                        "%zu characters",
                        case_file, kind->key, origin, line_no, sizeof line - 1);
      break;
    }
    memcpy(line, text + pos, n);
    line[n] = '\0';
    if (n && line[n - 1] == '\r') line[n - 1] = '\0'; /* CRLF */
    pos += n + 1;
    rc = parse_line(kind, line, line_no, origin, case_file, &u, &sx, &sz, &p,
                    err);
  }
  if (rc == XD_OK && p.n < 4)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: %s = '%s': %zu points, expected at "
                      "least 4",
                      case_file, kind->key, origin, p.n);
  if (rc == XD_OK)
    rc = kind->linear ? xd_table_create_linear(p.n, p.x, p.z, out, err)
                      : xd_table_create(p.n, p.x, p.z, out, err);
  for (size_t i = 0; rc == XD_OK && i < p.n; ++i)
    if (!isfinite((*out)->m[i])) {
      xd_table_destroy(out);
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s = '%s': the spline through its "
                        "points is not finite near x = %g m",
                        case_file, kind->key, origin, p.x[i]);
    }
  xd_units_destroy(&u);
  free(p.x);
  free(p.z);
  return rc;
}
