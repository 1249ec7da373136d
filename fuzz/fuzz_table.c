/* crossdyn fuzz target: the measured geometry table reader, G4
 * (xd_table_parse in src/geometry/table.c; docs/fuzzing.md).
 *
 * Input: the table file's bytes, passed with their length (not
 * NUL-terminated, so a read past the end is an ASan finding). The target
 * aborts when
 *   - a failure is not XD_ERR_INPUT or XD_ERR_NOMEM, err.code differs from
 *     the return code, or err.msg is empty or spans several lines;
 *   - a failure leaves a table, or a success none;
 *   - the spline of an accepted table is not finite (value, slope or
 *     curvature) at fixed points, at every number written in the input (the
 *     knots among them) and half-way between consecutive ones. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geometry/table_impl.h"
#include "xd_fuzz.h"

#define XD_FUZZ_MAX_POINTS 256

#define TARGET "fuzz_table"

static void fail(const char *tag, const char *what, const char *detail) {
  xd_fuzz_fail(TARGET, tag, what, detail);
}

static void eval_finite(const xd_table *t, double x) {
  double z = NAN, dz = NAN, d2z = NAN;
  xd_table_eval(t, x, &z, &dz, &d2z);
  if (!isfinite(z) || !isfinite(dz) || !isfinite(d2z)) {
    char what[160];
    snprintf(what, sizeof what, "at x = %.17g: z = %g, dz = %g, d2z = %g", x, z,
             dz, d2z);
    fail("nonfinite", "spline not finite", what);
  }
}

/* The numbers in the text, in every unit the header may give (x in m, cm,
 * mm, um), so the knots and the points between them are hit. */
static size_t numbers(const char *s, double *out, size_t max) {
  static const double scale[] = {1.0, 1e-2, 1e-3, 1e-6};
  size_t n = 0;
  while (*s && n + 4 <= max) {
    char *end = NULL;
    double v = strtod(s, &end);
    if (end == s) {
      ++s;
      continue;
    }
    if (isfinite(v))
      for (size_t k = 0; k < 4; ++k)
        out[n++] = v * scale[k];
    s = end;
  }
  return n;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  xd_error err;
  xd_error_clear(&err);
  xd_table *t = NULL;
  int rc = xd_table_parse((const char *)data, size, "fuzz.txt", "fuzz.ini", &t,
                          &err);
  xd_fuzz_trace("parse", rc, err.msg);
  if (rc != XD_OK) {
    if (t) fail(NULL, "failed parse left a table", NULL);
    xd_fuzz_check_failure(TARGET, "xd_table_parse", rc, &err, 1);
    return 0;
  }
  if (!t) fail(NULL, "parse returned XD_OK without a table", NULL);

  static const double fixed[] = {-INFINITY, -1e6, -1.0, 0.0,     0.5,
                                 1.0,       10.0, 1e6,  INFINITY};
  for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; ++i)
    eval_finite(t, fixed[i]);

  char *text = malloc(size + 1); /* a NUL-terminated copy for strtod */
  double *x = malloc(XD_FUZZ_MAX_POINTS * sizeof *x);
  if (text && x) {
    memcpy(text, data, size);
    text[size] = '\0';
    size_t n = numbers(text, x, XD_FUZZ_MAX_POINTS);
    qsort(x, n, sizeof *x, cmp_double);
    for (size_t i = 0; i < n; ++i) {
      eval_finite(t, x[i]);
      if (i + 1 < n) eval_finite(t, 0.5 * x[i] + 0.5 * x[i + 1]);
    }
  }
  free(text);
  free(x);
  xd_table_destroy(&t);
  if (t) fail(NULL, "xd_table_destroy did not clear the handle", NULL);
  return 0;
}
