/* crossdyn: a measured geometry error table, G4 (natural cubic spline). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geometry/table_impl.h"

struct xd_table {
  size_t n;
  double *x, *z, *m; /* m: second derivatives at the knots */
};

static int unit_scale(const char *u, double *s) {
  static const struct {
    const char *name;
    double scale;
  } units[] = {{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}, {"um", 1e-6}};
  for (size_t i = 0; i < sizeof units / sizeof units[0]; ++i)
    if (strcmp(u, units[i].name) == 0) {
      *s = units[i].scale;
      return 1;
    }
  return 0;
}

int xd_table_create(size_t n, const double *x, const double *z,
                    xd_table **out, xd_error *err) {
  *out = NULL;
  xd_table *t = xd_calloc(1, sizeof *t, err);
  if (!t) return XD_ERR_NOMEM;
  t->n = n;
  t->x = xd_calloc(4 * n, sizeof(double), err);
  if (!t->x) {
    free(t);
    return XD_ERR_NOMEM;
  }
  t->z = t->x + n;
  t->m = t->z + n;
  double *c = t->m + n; /* scratch for the tridiagonal sweep */
  memcpy(t->x, x, n * sizeof *x);
  memcpy(t->z, z, n * sizeof *z);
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

int xd_table_read(const char *path, const char *case_file, xd_table **out,
                  xd_error *err) {
  *out = NULL;
  FILE *f = fopen(path, "r");
  if (!f)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [geometry] table = '%s': cannot read the file "
                        "(%s)",
                        case_file, path, strerror(errno));
  double sx = 1.0, sz = 1.0;
  size_t n = 0, cap = 0, line_no = 0;
  double *x = NULL, *z = NULL;
  char line[1024];
  int rc = XD_OK;
  while (rc == XD_OK && fgets(line, sizeof line, f)) {
    ++line_no;
    char *s = line + strspn(line, " \t");
    if (*s == '\0' || *s == '\n' || *s == '\r') continue;
    if (*s == '#') {
      char ux[16], uz[16];
      if (sscanf(s, "# units: %15s %15s", ux, uz) == 2 &&
          !(unit_scale(ux, &sx) && unit_scale(uz, &sz)))
        rc = xd_error_set(err, XD_ERR_INPUT,
                          "%s: [geometry] table = '%s', line %zu: units "
                          "'%s %s' not understood: expected two of m, cm, "
                          "mm, um",
                          case_file, path, line_no, ux, uz);
      continue;
    }
    double a, b;
    if (sscanf(s, "%lf%*[ \t,;]%lf", &a, &b) != 2) {
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: [geometry] table = '%s', line %zu: expected two "
                        "numbers 'x z', got '%.40s'",
                        case_file, path, line_no, s);
      break;
    }
    if (n == cap) {
      cap = cap ? 2 * cap : 256;
      double *nx = realloc(x, cap * sizeof *x), *nz = NULL;
      if (nx) x = nx;
      nz = nx ? realloc(z, cap * sizeof *z) : NULL;
      if (!nx || !nz) {
        rc = xd_error_set(err, XD_ERR_NOMEM, "out of memory reading '%s'",
                          path);
        break;
      }
      z = nz;
    }
    x[n] = a * sx, z[n] = b * sz;
    if (n > 0 && !(x[n] > x[n - 1]))
      rc = xd_error_set(err, XD_ERR_INPUT,
                        "%s: [geometry] table = '%s', line %zu: x = %g does "
                        "not increase (previous %g): the table must be "
                        "strictly monotonic in x",
                        case_file, path, line_no, a, x[n - 1] / sx);
    ++n;
  }
  fclose(f);
  if (rc == XD_OK && n < 4)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: [geometry] table = '%s': %zu points, expected at "
                      "least 4",
                      case_file, path, n);
  if (rc == XD_OK) rc = xd_table_create(n, x, z, out, err);
  free(x);
  free(z);
  return rc;
}
