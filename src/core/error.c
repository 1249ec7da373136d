/* crossdyn: the error context. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crossdyn/error.h"

/* Control characters (from the input) become blanks: one line. */
static void one_line(char *s) {
  for (; *s; ++s)
    if ((unsigned char)*s < 0x20 || *s == 0x7f) *s = ' ';
}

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
  one_line(err->msg);
  return code;
}

int xd_error_context(xd_error *err, const char *fmt, ...) {
  if (!err || err->code == XD_OK) return err ? err->code : XD_OK;
  char ctx[XD_ERROR_MSG_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(ctx, sizeof ctx, fmt, ap);
  va_end(ap);
  one_line(ctx);
  const size_t room = XD_ERROR_MSG_MAX - 1;
  size_t nc = strlen(ctx), nm = strlen(err->msg), skip = 0;
  const char *sep = ": ";
  if (nc + 2 + nm > room) { /* keep the context's start and the cause's end */
    if (nc > room / 2) nc = room / 2;
    sep = ": ...";
    skip = nm - (room - nc - 5);
  }
  char out[XD_ERROR_MSG_MAX];
  const size_t ns = strlen(sep), nr = nm - skip;
  memcpy(out, ctx, nc);
  memcpy(out + nc, sep, ns);
  memcpy(out + nc + ns, err->msg + skip, nr);
  out[nc + ns + nr] = '\0';
  memcpy(err->msg, out, sizeof out);
  return err->code;
}

void *xd_calloc(size_t n, size_t sz, xd_error *err) {
  void *p = calloc(n ? n : 1, sz ? sz : 1);
  if (!p)
    xd_error_set(err, XD_ERR_NOMEM, "out of memory allocating %zu x %zu bytes",
                 n, sz);
  return p;
}
