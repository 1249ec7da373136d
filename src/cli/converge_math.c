/* crossdyn converge: the pure arithmetic (list parsing, observed orders,
 * grid-difference norms). No I/O, no solver: tests/test_converge.c checks
 * it against closed forms. */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli/converge.h"
#include "core/number_impl.h"

static void trim_copy(char *dst, const char *b, const char *e) {
  while (b < e && isspace((unsigned char)*b)) ++b;
  while (e > b && isspace((unsigned char)e[-1])) --e;
  size_t n = (size_t)(e - b);
  memcpy(dst, b, n);
  dst[n] = '\0';
}

int xd_cv_split(const char *text, xd_cv_list *out, xd_error *err) {
  memset(out, 0, sizeof *out);
  if (!text)
    return xd_error_set(err, XD_ERR_INPUT, "the list of values is missing");
  const char *b = text;
  for (;;) {
    const char *e = strchr(b, ',');
    if (!e) e = b + strlen(b);
    if (out->n == XD_CV_MAX_ITEMS)
      return xd_error_set(err, XD_ERR_INPUT,
                          "list '%s': more than %d values", text,
                          XD_CV_MAX_ITEMS);
    if ((size_t)(e - b) >= XD_CV_ITEM_MAX)
      return xd_error_set(err, XD_ERR_INPUT,
                          "list '%s': a value longer than %d characters",
                          text, XD_CV_ITEM_MAX - 1);
    trim_copy(out->item[out->n], b, e);
    if (!out->item[out->n][0])
      return xd_error_set(err, XD_ERR_INPUT,
                          "list '%s': empty value (item %zu); give values "
                          "separated by commas, e.g. 0.04,0.02,0.01",
                          text, out->n + 1);
    out->value[out->n++] = NAN;
    if (!*e) break;
    b = e + 1;
  }
  return XD_OK;
}

int xd_cv_is_bare_number(const char *item, double *value) {
  double v = 0.0;
  if (xd_number_parse(item, &v) != 0) return 0;
  if (value) *value = v;
  return 1;
}

static void swap_items(xd_cv_list *l, size_t i, size_t j) {
  char tmp[XD_CV_ITEM_MAX];
  memcpy(tmp, l->item[i], sizeof tmp);
  memcpy(l->item[i], l->item[j], sizeof tmp);
  memcpy(l->item[j], tmp, sizeof tmp);
  double v = l->value[i];
  l->value[i] = l->value[j];
  l->value[j] = v;
}

int xd_cv_check(xd_cv_list *l, size_t min_n, const char *what,
                xd_error *err) {
  if (l->n < min_n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %zu value%s given, at least %zu needed (an "
                        "observed order needs three runs)",
                        what, l->n, l->n == 1 ? "" : "s", min_n);
  for (size_t i = 0; i < l->n; ++i)
    if (!isfinite(l->value[i]) || !(l->value[i] > 0.0))
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: value %zu ('%s') must be positive", what,
                          i + 1, l->item[i]);
  int sign = l->n > 1 && l->value[1] > l->value[0] ? +1 : -1;
  for (size_t i = 1; i < l->n; ++i) {
    double d = l->value[i] - l->value[i - 1];
    if (!(sign * d > 0.0))
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: the values must be sorted, strictly "
                          "decreasing (coarse to fine) or increasing: '%s' "
                          "after '%s'",
                          what, l->item[i], l->item[i - 1]);
  }
  if (sign > 0)
    for (size_t i = 0; i < l->n / 2; ++i) swap_items(l, i, l->n - 1 - i);
  return XD_OK;
}

double xd_cv_order2(double e_c, double e_f, double h_c, double h_f) {
  if (!(e_c > 0.0) || !(e_f > 0.0) || !(h_c > 0.0) || !(h_f > 0.0) ||
      h_c == h_f || !isfinite(e_c) || !isfinite(e_f))
    return NAN;
  return log(e_c / e_f) / log(h_c / h_f);
}

/* g(p) = log((h1^p - h2^p)/(h2^p - h3^p)) - log(d12/d23); at p = 0 the
 * ratio's limit is log(h1/h2)/log(h2/h3). */
static double order3_g(double p, double h1, double h2, double h3,
                       double target) {
  double l1 = log(h1), l2 = log(h2), l3 = log(h3);
  if (fabs(p) < 1e-12) return log((l1 - l2) / (l2 - l3)) - target;
  /* h1^p - h2^p = h2^p (exp(p (l1 - l2)) - 1): divide by h2^p */
  double num = expm1(p * (l1 - l2));
  double den = -expm1(p * (l3 - l2));
  return log(num / den) - target;
}

double xd_cv_order3(double q1, double q2, double q3, double h1, double h2,
                    double h3) {
  double d12 = fabs(q1 - q2), d23 = fabs(q2 - q3);
  if (!(d12 > 0.0) || !(d23 > 0.0) || !isfinite(d12) || !isfinite(d23) ||
      !(h1 > h2 && h2 > h3 && h3 > 0.0))
    return NAN;
  double target = log(d12 / d23);
  double r1 = h1 / h2, r2 = h2 / h3;
  if (fabs(r1 - r2) <= 1e-12 * r1) return target / log(r1);
  /* g is increasing in p: bisection on [-20, 20] */
  double a = -20.0, b = 20.0;
  double ga = order3_g(a, h1, h2, h3, target);
  double gb = order3_g(b, h1, h2, h3, target);
  if (!(ga < 0.0 && gb > 0.0)) return NAN;
  for (int it = 0; it < 200 && b - a > 1e-14; ++it) {
    double m = 0.5 * (a + b), gm = order3_g(m, h1, h2, h3, target);
    if (gm < 0.0) a = m;
    else b = m;
  }
  return 0.5 * (a + b);
}

int xd_cv_grid_diff(const double *a, size_t na, double dxa, const double *b,
                    size_t nb, double dxb, double x0, double x1,
                    xd_cv_norms *out, xd_error *err) {
  memset(out, 0, sizeof *out);
  if (!(dxa > 0.0) || !(dxb > 0.0) || dxb > dxa * (1.0 + 1e-9))
    return xd_error_set(err, XD_ERR_INPUT,
                        "grid difference: spacing %g m against %g m: the "
                        "second grid must be as fine or finer",
                        dxa, dxb);
  double sr = dxa / dxb;
  size_t s = (size_t)llround(sr);
  if (s < 1 || fabs(sr - (double)s) > 1e-6 * sr)
    return xd_error_set(err, XD_ERR_INPUT,
                        "grid difference: spacing %g m is not an integer "
                        "multiple of %g m, so the coarse nodes are not "
                        "nodes of the fine grid (halve dx)",
                        dxa, dxb);
  if (na < 1 || (na - 1) * s + 1 != nb)
    return xd_error_set(err, XD_ERR_INPUT,
                        "grid difference: %zu nodes at %g m and %zu at %g m "
                        "do not span the same beam",
                        na, dxa, nb, dxb);
  double sum = 0.0;
  for (size_t p = 0; p < na; ++p) {
    double x = (double)p * dxa;
    if (x < x0 - 1e-9 * dxa || x > x1 + 1e-9 * dxa) continue;
    double va = a[p], vb = b[p * s];
    if (!isfinite(va) || !isfinite(vb)) {
      out->skipped++;
      continue;
    }
    double d = va - vb;
    sum += d * d;
    out->linf = fmax(out->linf, fabs(d));
    out->ref = fmax(out->ref, fabs(vb));
    out->n_used++;
  }
  out->l2 = sqrt(dxa * sum);
  return XD_OK;
}
