/* crossdyn: the one strict reading of a decimal number (number_impl.h). */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/number_impl.h"

static size_t digits(const char *s) {
  size_t n = 0;
  while (isdigit((unsigned char)s[n])) ++n;
  return n;
}

int xd_number_prefix(const char *s, double *v, const char **end) {
  const char *p = s;
  if (*p == '+' || *p == '-') ++p;
  size_t a = digits(p);
  p += a;
  size_t b = 0;
  if (*p == '.') b = digits(p + 1), p += 1 + b;
  if (a + b == 0) return -1; /* no digit: ".", "inf", "nan", "x" */
  if ((*p == 'e' || *p == 'E')) {
    const char *q = p + 1;
    if (*q == '+' || *q == '-') ++q;
    size_t e = digits(q);
    if (e) p = q + e; /* "5e" stops before the 'e' */
  }
  /* "0x10": the digits stop at the 'x'; a number glued to letters that
   * strtod would read on (hex, "1e5f" aside) is refused by the caller's
   * check of what follows */
  char buf[128];
  size_t len = (size_t)(p - s);
  if (len >= sizeof buf) return -1;
  memcpy(buf, s, len);
  buf[len] = '\0';
  double x = strtod(buf, NULL);
  if (!isfinite(x)) return -1;
  if (s[0] == '0' || ((s[0] == '+' || s[0] == '-') && s[1] == '0')) {
    const char *z = s + (s[0] == '0' ? 1 : 2);
    if (*z == 'x' || *z == 'X') return -1; /* hexadecimal */
  }
  *v = x;
  if (end) *end = p;
  return 0;
}

int xd_number_parse(const char *s, double *v) {
  while (isspace((unsigned char)*s)) ++s;
  const char *end = NULL;
  double x = 0.0;
  if (xd_number_prefix(s, &x, &end) != 0) return -1;
  while (isspace((unsigned char)*end)) ++end;
  if (*end) return -1;
  *v = x;
  return 0;
}
