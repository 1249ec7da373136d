/* crossdyn io/units: quantities with units -> SI through udunits2. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <udunits2.h>

#include "io/units_impl.h"

struct xd_units {
  ut_system *sys;
};

/* SI units with words; the order also picks the name shown for a dimension
 * (first convertible entry wins, so N/m^2 comes before Pa). */
static const struct {
  const char *unit, *words;
} named[] = {
    {"1", "dimensionless"},
    {"m", "length"},
    {"s", "time"},
    {"kg", "mass"},
    {"N", "force"},
    {"Hz", "frequency"},
    {"m/s", "velocity"},
    {"m/s^2", "acceleration"},
    {"kg/m", "mass per length"},
    {"N/m", "force per length"},
    {"N/m^2", "force per length per length"},
    {"N*s/m", "force times time per length"},
    {"N*s/m^2", "force times time per length per length"},
    {"N*m^2", "force times length squared"},
    {"N*m", "force times length"},
    {"m^2", "area"},
    {"m^3", "volume"},
    {"1/m", "per length"},
    {"m^2/N", "length squared per force"},
    {"kg/m^3", "mass per volume"},
    {"N*s", "force times time"},
};
#define N_NAMED (sizeof named / sizeof named[0])

const char *xd_units_describe(const char *si_unit) {
  for (size_t i = 0; i < N_NAMED; ++i)
    if (strcmp(named[i].unit, si_unit) == 0) return named[i].words;
  return "";
}

int xd_units_create(xd_units **out, xd_error *err) {
  *out = NULL;
  xd_units *u = xd_calloc(1, sizeof *u, err);
  if (!u) return XD_ERR_NOMEM;
  ut_set_error_message_handler(ut_ignore);
  u->sys = ut_read_xml(NULL);
  if (!u->sys) {
    free(u);
    return xd_error_set(err, XD_ERR_LIB,
                        "udunits2 could not read its unit database "
                        "(ut_read_xml status %d; see UDUNITS2_XML_PATH)",
                        (int)ut_get_status());
  }
  *out = u;
  return XD_OK;
}

void xd_units_destroy(xd_units **u) {
  if (!u || !*u) return;
  ut_free_system((*u)->sys);
  free(*u);
  *u = NULL;
}

/* Angle-like words that udunits treats as dimensionless: "mm/cycle" would
 * silently divide by 2 pi. Refuse them. */
static int has_angle_word(const char *s) {
  static const char *const words[] = {
      "cycle", "cycles", "rad", "radian", "radians", "sr", "steradian",
      "turn", "turns", "rev", "revolution", "revolutions", "deg", "degree",
      "degrees", "arcdeg", NULL};
  char tok[64];
  while (*s) {
    size_t n = 0;
    while (*s && !isalpha((unsigned char)*s)) ++s;
    while (isalpha((unsigned char)*s) && n + 1 < sizeof tok) tok[n++] = *s++;
    while (isalpha((unsigned char)*s)) ++s;
    tok[n] = '\0';
    for (size_t i = 0; n && words[i]; ++i)
      if (strcmp(tok, words[i]) == 0) return 1;
  }
  return 0;
}

/* Only plain unit syntax: names, digits, * / ^ . - ( ) % and spaces; no
 * operator at the end; no decimal fraction: udunits has integer exponents
 * only and reads "m^1.5" as "m^1 * 5" without complaint. */
static int plain_syntax(const char *s) {
  size_t n = strlen(s);
  if (n == 0) return 0;
  for (size_t i = 0; i < n; ++i) {
    unsigned char ch = (unsigned char)s[i];
    if (!(isalnum(ch) || strchr("*/^.-() _%", ch))) return 0;
    if (ch == '.' && i > 0 && i + 1 < n && isdigit((unsigned char)s[i - 1]) &&
        isdigit((unsigned char)s[i + 1]))
      return 0;
  }
  return !strchr("*/^.-", s[n - 1]);
}

/* The dimension of a unit in the words of the table, else its SI
 * definition from udunits. */
/* udunits calls reciprocal units convertible (1/m and m): a quantity must
 * have the same dimension, so the ratio of the units must be dimensionless. */
static int same_dimension(const ut_unit *a, const ut_unit *b) {
  if (!ut_are_convertible(a, b)) return 0;
  ut_unit *r = ut_divide(a, b);
  int ok = r && ut_is_dimensionless(r);
  ut_free(r);
  return ok;
}

static void dimension_name(xd_units *u, const ut_unit *unit, char *buf,
                           size_t n) {
  for (size_t i = 0; i < N_NAMED; ++i) {
    ut_unit *cand = ut_parse(u->sys, named[i].unit, UT_ASCII);
    int same = cand && same_dimension(unit, cand);
    ut_free(cand);
    if (same) {
      snprintf(buf, n, "%s", named[i].unit);
      return;
    }
  }
  /* the definition carries the scale factor first ("1000 m.s-1"): drop it */
  char def[256];
  if (ut_format(unit, def, sizeof def, UT_ASCII | UT_DEFINITION) < 0) {
    snprintf(buf, n, "(unknown)");
    return;
  }
  const char *p = def;
  while (*p && (isdigit((unsigned char)*p) || *p == '.' || *p == 'e' ||
                *p == '-' || *p == '+'))
    ++p;
  while (*p == ' ') ++p;
  snprintf(buf, n, "%.120s", *p ? p : def);
}

int xd_units_convert(xd_units *u, double value, const char *from,
                     const char *to, double *out, char *why, size_t n) {
  if (has_angle_word(from)) {
    snprintf(why, n,
             "unit '%s' contains an angle or cycle, which udunits treats as "
             "dimensionless (2 pi per cycle); give %s without it",
             from, to[0] ? to : "a plain number");
    return XD_ERR_INPUT;
  }
  ut_unit *uf = plain_syntax(from) ? ut_parse(u->sys, from, UT_ASCII) : NULL;
  if (!uf && strpbrk(from, "^") && strchr(from, '.')) {
    snprintf(why, n,
             "cannot parse the unit '%s': udunits has integer exponents only "
             "(it would read m^1.5 as 5 m); expected %s or a convertible unit",
             from, to[0] ? to : "no unit");
    return XD_ERR_INPUT;
  }
  if (!uf) {
    const char *words = xd_units_describe(to[0] ? to : "1");
    snprintf(why, n, "cannot parse the unit '%s'; expected %s%s%s%s", from,
             to[0] ? to : "no unit", words[0] ? " (" : "", words,
             words[0] ? ") or a convertible unit" : "");
    return XD_ERR_INPUT;
  }
  ut_unit *ut = ut_parse(u->sys, to[0] ? to : "1", UT_ASCII);
  if (!ut) {
    ut_free(uf);
    snprintf(why, n, "internal: cannot parse the SI unit '%s'", to);
    return XD_ERR_LIB;
  }
  int rc = XD_OK;
  if (!same_dimension(uf, ut)) {
    char dim[128];
    dimension_name(u, uf, dim, sizeof dim);
    const char *words = to[0] ? xd_units_describe(to) : "";
    snprintf(why, n, "unit '%s' has dimension of %s, expected %s%s%s%s",
             from, dim, to[0] ? to : "a dimensionless number",
             words[0] ? " (" : "", words, words[0] ? ")" : "");
    rc = XD_ERR_INPUT;
  } else {
    cv_converter *cv = ut_get_converter(uf, ut);
    if (!cv) {
      snprintf(why, n, "udunits cannot convert '%s' to '%s'", from, to);
      rc = XD_ERR_LIB;
    } else {
      *out = cv_convert_double(cv, value);
      cv_free(cv);
    }
  }
  ut_free(ut);
  ut_free(uf);
  return rc;
}

int xd_units_parse_quantity(xd_units *u, const char *text,
                            const char *si_unit, double *out, char *why,
                            size_t n) {
  while (isspace((unsigned char)*text)) ++text;
  const char *digits = text + strspn(text, "+-");
  if (digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    snprintf(why, n,
             "'%s' is a hexadecimal number; expected a decimal number such "
             "as '1.5%s%s'",
             text, si_unit[0] ? " " : "", si_unit);
    return XD_ERR_INPUT;
  }
  char *end = NULL;
  double v = strtod(text, &end);
  if (end == text || !isfinite(v) ||
      (end > text && isalpha((unsigned char)end[-1]))) {
    /* nothing read, inf/nan, or a hexadecimal/word form strtod accepts */
    if (si_unit[0])
      snprintf(why, n,
               "'%s' is not a number followed by a unit; expected for "
               "example '1 %s'",
               text, si_unit);
    else
      snprintf(why, n, "'%s' is not a number; expected a plain number",
               text);
    return XD_ERR_INPUT;
  }
  char unit[256];
  while (isspace((unsigned char)*end)) ++end;
  size_t len = strlen(end);
  if (len >= sizeof unit) {
    snprintf(why, n, "the unit of '%s' is too long", text);
    return XD_ERR_INPUT;
  }
  memcpy(unit, end, len + 1);
  while (len && isspace((unsigned char)unit[len - 1])) unit[--len] = '\0';
  if (!unit[0]) {
    if (si_unit[0]) {
      const char *words = xd_units_describe(si_unit);
      snprintf(why, n, "'%s' has no unit; expected a %s such as '%s %s'",
               text, words[0] ? words : "quantity", text, si_unit);
      return XD_ERR_INPUT;
    }
    *out = v;
    return XD_OK;
  }
  return xd_units_convert(u, v, unit, si_unit, out, why, n);
}
