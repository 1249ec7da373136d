/* crossdyn fuzz targets: what the three targets share (docs/fuzzing.md).
 *
 * An invariant that does not hold aborts, which libFuzzer reports as a
 * finding with the input that caused it. A violation may carry a tag; the
 * environment variable XD_FUZZ_KNOWN (a comma-separated list of tags) turns
 * a tagged violation into one line on stderr, so that a long run can explore
 * past a finding already reported and not yet fixed. Without XD_FUZZ_KNOWN
 * (CI, scripts/fuzz.sh) every violation aborts. */
#ifndef CROSSDYN_FUZZ_XD_FUZZ_H
#define CROSSDYN_FUZZ_XD_FUZZ_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/error.h"

/* 1 when tag is in XD_FUZZ_KNOWN. */
static inline int xd_fuzz_known(const char *tag) {
  const char *list = getenv("XD_FUZZ_KNOWN");
  size_t n = strlen(tag);
  while (tag[0] && list && *list) {
    size_t k = strcspn(list, ",");
    if (k == n && strncmp(list, tag, n) == 0) return 1;
    list += k + (list[k] == ',');
  }
  return 0;
}

/* An invariant does not hold: abort, unless its tag is known. */
static inline void xd_fuzz_fail(const char *target, const char *tag,
                                const char *what, const char *detail) {
  int known = tag && xd_fuzz_known(tag);
  static const char *seen[16];
  for (size_t i = 0; known && i < 16; ++i) {
    if (seen[i] && strcmp(seen[i], tag) == 0) return; /* said before */
    if (!seen[i]) {
      seen[i] = tag;
      break;
    }
  }
  fprintf(stderr, "%s: invariant violated%s%s%s: %s%s%s\n", target,
          tag ? " [" : "", tag ? tag : "", tag ? "]" : "", what,
          detail ? ": " : "", detail ? detail : "");
  if (known) {
    fprintf(stderr,
            "%s: [%s] is in XD_FUZZ_KNOWN: going on (reported "
            "once)\n",
            target, tag);
    return;
  }
  abort();
}

/* XD_FUZZ_VERBOSE=1: print each step's outcome (for making seeds). */
static inline void xd_fuzz_trace(const char *step, int rc, const char *msg) {
  static int verbose = -1;
  if (verbose < 0) {
    const char *e = getenv("XD_FUZZ_VERBOSE");
    verbose = e && e[0] == '1';
  }
  if (verbose) fprintf(stderr, "%s: %d %s\n", step, rc, msg);
}

/* A failure as the conventions want it: a negative code (input_or_nomem:
 * XD_ERR_INPUT or XD_ERR_NOMEM), err.code the same, and one non-empty line
 * of text. */
static inline void xd_fuzz_check_failure(const char *target, const char *step,
                                         int rc, const xd_error *err,
                                         int input_or_nomem) {
  char why[XD_ERROR_MSG_MAX + 96];
  snprintf(why, sizeof why, "%s returned %d, err.code %d, msg '%s'", step, rc,
           err->code, err->msg);
  if (input_or_nomem && rc != XD_ERR_INPUT && rc != XD_ERR_NOMEM)
    xd_fuzz_fail(target, NULL, "failure is not XD_ERR_INPUT/XD_ERR_NOMEM", why);
  if (rc >= 0) xd_fuzz_fail(target, NULL, "failure code is not negative", why);
  if (err->code != rc)
    xd_fuzz_fail(target, NULL, "err.code differs from the return code", why);
  if (!err->msg[0]) xd_fuzz_fail(target, NULL, "empty error message", why);
  if (strchr(err->msg, '\n'))
    xd_fuzz_fail(target, "multiline", "error message spans several lines", why);
}

#endif
