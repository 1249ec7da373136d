/* crossdyn fuzz target: the case reader, its --set overrides and the
 * resolver (src/io/case.c, case_resolve.c, units.c; docs/fuzzing.md).
 *
 * Input: an INI case text, then optionally a line "--SET--" and one
 * override "section.key=value" per line (at most XD_FUZZ_MAX_SETS), as the
 * command line's --set gives them. The target loads the text with
 * xd_case_load_string, applies the overrides with xd_case_set (stopping at
 * the first refused one, as the program does) and resolves with
 * xd_case_resolve. It aborts when
 *   - a failure is not XD_ERR_INPUT or XD_ERR_NOMEM, or err.code differs
 *     from the return code, or err.msg is empty or spans several lines;
 *   - a loaded case's text with its override comments (xd_case_text) does
 *     not load again (case.h: "the text still parses"; tag "reparse");
 *   - a resolved case has a non-finite number (xd_params_visit; tag
 *     "nonfinite");
 *   - the resolved case as INI (xd_case_resolved_text: /input/case, which a
 *     --restart loads and compares) does not load and resolve to the same
 *     parameters (xd_params_diff; case.h: "It loads to the same
 *     parameters"; tag "roundtrip").
 * geometry.table is only stored as a path by the resolver; nothing here
 * opens it.
 *
 * The udunits2 database is read once per process (xd_fuzz_units.c). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/case.h"
#include "io/case_impl.h"
#include "xd_fuzz.h"

#define XD_FUZZ_SEPARATOR "--SET--"
#define XD_FUZZ_MAX_SETS 16

/* ---- invariants ---------------------------------------------------------- */

#define TARGET "fuzz_case"

static void fail(const char *tag, const char *what, const char *detail) {
  xd_fuzz_fail(TARGET, tag, what, detail);
}

static void check_failure(const char *step, int rc, const xd_error *err) {
  xd_fuzz_check_failure(TARGET, step, rc, err, 1);
}

static void finite_visitor(void *ctx, const char *section, const char *key,
                           int is_number, double value, const char *text,
                           const char *units) {
  (void)ctx, (void)text, (void)units;
  /* a key that accepts "auto" and was left to it (e.g. [record] tonnage)
   * is NAN, "not given": /input/parameters writes it as "auto" */
  const xd_key *k = xd_case_find_key(section, key);
  if (is_number && isnan(value) && k && k->allow_auto) return;
  if (is_number && !isfinite(value)) {
    char what[256];
    snprintf(what, sizeof what, "%s.%s = %g", section, key, value);
    fail("nonfinite", "resolved parameter is not finite", what);
  }
}

/* The resolved text loads and resolves to the same parameters. */
static void check_roundtrip(const xd_case *c, const xd_params *p) {
  char *text = NULL;
  xd_error err;
  xd_error_clear(&err);
  int rc = xd_case_resolved_text(c, p, &text, &err);
  xd_case *again = NULL;
  xd_params q;
  if (rc == XD_OK) {
    rc = xd_case_load_string("fuzz", text, ".", &again, &err);
    if (rc == XD_OK) rc = xd_case_resolve(again, &q, NULL, &err);
  }
  xd_fuzz_trace("roundtrip", rc, err.msg);
  if (rc == XD_ERR_NOMEM) {
  } else if (rc != XD_OK) {
    fail("roundtrip", "the resolved text does not load and resolve", err.msg);
  } else {
    char diff[2048];
    if (xd_params_diff(p, &q, NULL, diff, sizeof diff) != 0)
      fail("roundtrip", "the resolved text resolves to other parameters", diff);
  }
  xd_case_destroy(&again);
  free(text);
}

/* ---- the input ----------------------------------------------------------- */

/* The case text ends at a line "--SET--" (or at the end). */
static size_t case_part(const char *s, size_t n, size_t *rest) {
  const size_t k = sizeof XD_FUZZ_SEPARATOR - 1;
  for (size_t i = 0; i + k <= n; ++i) {
    if ((i == 0 || s[i - 1] == '\n') &&
        memcmp(s + i, XD_FUZZ_SEPARATOR, k) == 0 &&
        (i + k == n || s[i + k] == '\n')) {
      *rest = i + k < n ? i + k + 1 : n;
      return i;
    }
  }
  *rest = n;
  return n;
}

static void run(char *buf, size_t n) {
  size_t rest = 0;
  size_t ncase = case_part(buf, n, &rest);
  char *overrides = buf + rest;
  size_t nover = n - rest;
  buf[ncase] = '\0'; /* the text ends there (or at an earlier NUL byte) */
  overrides[nover] = '\0';

  xd_error err;
  xd_error_clear(&err);
  xd_case *c = NULL;
  int rc = xd_case_load_string("fuzz", buf, "/nonexistent/fuzz", &c, &err);
  xd_fuzz_trace("load", rc, err.msg);
  if (rc != XD_OK) {
    if (c) fail(NULL, "failed load left a case", NULL);
    check_failure("xd_case_load_string", rc, &err);
    return;
  }
  if (!c) fail(NULL, "load returned XD_OK without a case", NULL);

  char *line = overrides;
  for (int i = 0; rc == XD_OK && *line && i < XD_FUZZ_MAX_SETS; ++i) {
    char *eol = strchr(line, '\n');
    if (eol) *eol = '\0';
    xd_error_clear(&err);
    rc = xd_case_set(c, line, &err);
    xd_fuzz_trace("set", rc, err.msg);
    if (rc != XD_OK) check_failure("xd_case_set", rc, &err);
    line = eol ? eol + 1 : line + strlen(line);
  }

  /* the text with its override comments loads again (it is /input/case) */
  const char *text = xd_case_text(c);
  if (!text) fail(NULL, "xd_case_text is NULL", NULL);
  xd_case *again = NULL;
  xd_error err2;
  xd_error_clear(&err2);
  int rc2 =
      xd_case_load_string("fuzz", text, "/nonexistent/fuzz", &again, &err2);
  if (rc2 == XD_ERR_INPUT)
    fail("reparse", "xd_case_text does not load again", err2.msg);
  xd_case_destroy(&again);

  if (rc == XD_OK) {
    xd_params p;
    xd_error_clear(&err);
    rc = xd_case_resolve(c, &p, NULL, &err);
    xd_fuzz_trace("resolve", rc, err.msg);
    if (rc == XD_OK) {
      xd_params_visit(&p, finite_visitor, NULL);
      check_roundtrip(c, &p);
    } else {
      check_failure("xd_case_resolve", rc, &err);
    }
  }
  xd_case_destroy(&c);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *buf = malloc(size + 2); /* two NUL terminators: case and overrides */
  if (!buf) return 0;
  memcpy(buf, data, size);
  buf[size] = buf[size + 1] = '\0';
  run(buf, size);
  free(buf);
  return 0;
}
