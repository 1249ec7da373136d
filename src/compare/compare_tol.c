/* crossdyn compare: the norms by name, tolerances (--tolerance
 * QUANTITY.NORM=VALUE) and the text table. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/compare_impl.h"
#include "io/units_impl.h"
#include "core/number_impl.h"

const char *const xd_cmp_norm_names[XD_CMP_N_NORMS] = {
    "l2", "l2_rel", "max", "max_rel", "peak", "peak_rel", "peak_pos", "lag"};

double xd_cmp_norm_value(const xd_compare_row *r, size_t k) {
  const xd_compare_norms *n = &r->norms;
  switch (k) {
  case 0: return n->l2;
  case 1: return n->l2_rel;
  case 2: return n->max;
  case 3: return n->max_rel;
  case 4: return fabs(n->peak_other - n->peak_ref);
  case 5: return n->peak_rel;
  case 6: return fabs(n->peak_pos);
  default: return fabs(n->lag);
  }
}

const char *xd_cmp_norm_unit(const xd_compare_row *r, size_t k) {
  if (k == 1 || k == 3 || k == 5) return "";
  return k >= 6 ? r->axis_units : r->units;
}

/* A probe row "z@15m" belongs to the base name "z". */
static int matches(const xd_compare_row *r, const char *q) {
  if (strcmp(r->quantity, q) == 0) return 1;
  size_t n = strlen(q);
  return strncmp(r->quantity, q, n) == 0 && r->quantity[n] == '@';
}

/* The tolerance's value: a number (SI) or a quantity in the norm's unit. */
static int tol_value(const xd_compare_row *r, size_t k, const char *text,
                     const char *key, double *v, xd_error *err) {
  char why[512];
  int rc = XD_OK;
  if (xd_number_parse(text, v) != 0) {
    xd_units *u = NULL;
    XD_TRY(xd_units_create(&u, err));
    if (xd_units_parse_quantity(u, text, xd_cmp_norm_unit(r, k), v, why,
                                sizeof why) != XD_OK)
      rc = xd_error_set(err, XD_ERR_INPUT, "--tolerance %s=%s: %s", key, text,
                        why);
    xd_units_destroy(&u);
  }
  if (rc == XD_OK && !(isfinite(*v) && *v >= 0.0))
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "--tolerance %s=%s: expected a finite value >= 0", key,
                      text);
  return rc;
}

static int add_one(xd_compare *c, size_t row, size_t k, double v,
                   xd_error *err) {
  xd_cmp_tolerance *t = realloc(c->tol, (c->n_tol + 1) * sizeof *t);
  if (!t) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  c->tol = t;
  t = &c->tol[c->n_tol++];
  snprintf(t->key, sizeof t->key, "%s.%s", c->rows[row].quantity,
           xd_cmp_norm_names[k]);
  t->row = row, t->norm = k, t->value = v;
  return XD_OK;
}

static int unknown_quantity(const xd_compare *c, const char *kv,
                            xd_error *err) {
  char list[512] = "";
  size_t len = 0;
  for (size_t i = 0; i < c->n_rows && len + 70 < sizeof list; ++i)
    len += (size_t)snprintf(list + len, sizeof list - len, "%s%s",
                            i ? ", " : "", c->rows[i].quantity);
  return xd_error_set(err, XD_ERR_INPUT,
                      "--tolerance %s: no such quantity compared; compared: "
                      "%s",
                      kv, list);
}

int xd_compare_add_tolerance(xd_compare *c, const char *key_value,
                             xd_error *err) {
  char key[128];
  const char *eq = strchr(key_value, '=');
  const char *dot = NULL;
  for (const char *s = key_value; eq && s < eq; ++s)
    if (*s == '.') dot = s;
  if (!eq || !dot || dot == key_value || (size_t)(eq - key_value) >= sizeof key)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--tolerance %s: expected QUANTITY.NORM=VALUE, e.g. "
                        "contact_force.l2_rel=1e-3",
                        key_value);
  snprintf(key, sizeof key, "%.*s", (int)(dot - key_value), key_value);
  const char *norm = dot + 1;
  size_t k = 0, nlen = (size_t)(eq - norm);
  while (k < XD_CMP_N_NORMS && (strlen(xd_cmp_norm_names[k]) != nlen ||
                                strncmp(norm, xd_cmp_norm_names[k], nlen)))
    ++k;
  if (k == XD_CMP_N_NORMS)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--tolerance %s: unknown norm '%.*s'; expected l2, "
                        "l2_rel, max, max_rel, peak, peak_rel, peak_pos or lag",
                        key_value, (int)nlen, norm);
  size_t found = 0;
  for (size_t i = 0; i < c->n_rows; ++i) {
    if (!matches(&c->rows[i], key)) continue;
    double v;
    char full[160]; /* QUANTITY.NORM, as given */
    snprintf(full, sizeof full, "%.*s", (int)(eq - key_value), key_value);
    XD_TRY(tol_value(&c->rows[i], k, eq + 1, full, &v, err));
    XD_TRY(add_one(c, i, k, v, err));
    found++;
  }
  return found ? XD_OK : unknown_quantity(c, key_value, err);
}

size_t xd_compare_check(const xd_compare *c, FILE *f) {
  size_t bad = 0;
  for (size_t i = 0; i < c->n_tol; ++i) {
    const xd_cmp_tolerance *t = &c->tol[i];
    const xd_compare_row *r = &c->rows[t->row];
    double v = xd_cmp_norm_value(r, t->norm);
    if (v <= t->value) continue;
    bad++;
    const char *u = xd_cmp_norm_unit(r, t->norm);
    if (f)
      fprintf(f, "crossdyn: tolerance exceeded: %s = %.6g%s%s > %.6g%s%s\n",
              t->key, v, u[0] ? " " : "", u, t->value, u[0] ? " " : "", u);
  }
  return bad;
}

void xd_compare_print(const xd_compare *c, FILE *f) {
  fprintf(f, "REF   %s\nOTHER %s\n", c->ref.path, c->oth.path);
  fprintf(f, "%-24s %-9s %7s %10s %10s %10s %10s %11s %11s\n", "quantity",
          "axis", "n", "l2_rel", "max_rel", "peak_rel", "peak REF",
          "peak_pos", "lag");
  for (size_t i = 0; i < c->n_rows; ++i) {
    const xd_compare_row *r = &c->rows[i];
    const xd_compare_norms *n = &r->norms;
    fprintf(f, "%-24s %-9s %7zu %10.3e %10.3e %10.3e %10.4g %+9.3e %-1s "
               "%+9.3e %s\n",
            r->quantity, r->axis, n->n, n->l2_rel, n->max_rel, n->peak_rel,
            n->peak_ref, n->peak_pos, r->axis_units, n->lag, r->axis_units);
  }
  if (c->win_hi > c->win_lo)
    fprintf(f, "envelopes over x in [%.6g, %.6g] m; peak REF in SI (N, N/m, "
               "m, m/s)\n",
            c->win_lo, c->win_hi);
  const char *notes = xd_compare_notes(c);
  if (notes[0]) fprintf(f, "%s", notes);
}
