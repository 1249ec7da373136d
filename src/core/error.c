/* crossdyn: the error context. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "crossdyn/error.h"

void xd_error_clear(xd_error *err) {
  if (!err) return;
  err->code = XD_OK;
  err->msg[0] = '\0';
}

int xd_error_set(xd_error *err, int code, const char *fmt, ...) {
  if (!err) return code;
  /* keep the first, innermost failure: it names the cause */
  if (err->code != XD_OK) return code;
  err->code = code;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->msg, sizeof err->msg, fmt, ap);
  va_end(ap);
  /* one message is one line: control characters from the input (a unit or
   * a value with a line break) become blanks */
  for (char *c = err->msg; *c; ++c)
    if ((unsigned char)*c < 0x20 || *c == 0x7f) *c = ' ';
  return code;
}

void *xd_calloc(size_t n, size_t sz, xd_error *err) {
  void *p = calloc(n ? n : 1, sz ? sz : 1);
  if (!p)
    xd_error_set(err, XD_ERR_NOMEM, "out of memory allocating %zu x %zu bytes",
                 n, sz);
  return p;
}
