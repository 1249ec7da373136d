/* crossdyn compare: the rows of a comparison (docs/compare.md). Each
 * quantity that REF and OTHER both hold is compared on REF's samples within
 * the overlap of the two axes (the envelopes also within the window),
 * OTHER interpolated linearly onto them; samples where either is missing
 * (an envelope's fill value) are left out. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/compare_impl.h"

/* Append one line to the notes. */
__attribute__((format(printf, 2, 3))) static void note(xd_compare *c,
                                                       const char *fmt, ...) {
  char line[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  size_t n = strlen(line);
  char *s = realloc(c->notes, c->notes_len + n + 2);
  if (!s) return; /* a lost note is no failure */
  memcpy(s + c->notes_len, line, n);
  s[c->notes_len + n] = '\n', s[c->notes_len + n + 1] = '\0';
  c->notes = s, c->notes_len += n + 1;
}

/* One quantity: its axis and values in REF and OTHER. */
typedef struct {
  const double *ar, *vr, *ao, *vo;
  size_t nr, no;
  double lo, hi; /* a window on the axis (or -inf, inf) */
  const char *name, *axis, *units, *axis_units, *interp;
} cmp_pair;

static int new_row(xd_compare *c, size_t n, xd_error *err) {
  if (c->n_rows == c->cap_rows) {
    size_t cap = c->cap_rows ? 2 * c->cap_rows : 16;
    xd_compare_row *r = realloc(c->rows, cap * sizeof *r);
    if (r) c->rows = r;
    double **b = r ? realloc(c->bufs, cap * sizeof *b) : NULL;
    if (b) c->bufs = b;
    if (!r || !b) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
    c->cap_rows = cap;
  }
  c->bufs[c->n_rows] = xd_calloc(3 * n, sizeof(double), err);
  return c->bufs[c->n_rows] ? XD_OK : XD_ERR_NOMEM;
}

/* REF's samples within the overlap and the window where both are known. */
static size_t common_samples(const cmp_pair *p, double *a, double *r,
                             double *o) {
  double lo = fmax(fmax(p->ar[0], p->ao[0]), p->lo);
  double hi = fmin(fmin(p->ar[p->nr - 1], p->ao[p->no - 1]), p->hi);
  size_t m = 0;
  for (size_t i = 0; i < p->nr; ++i)
    if (p->ar[i] >= lo && p->ar[i] <= hi) a[m] = p->ar[i], r[m++] = p->vr[i];
  xd_compare_interp(p->ao, p->vo, p->no, a, m, o);
  size_t k = 0;
  for (size_t i = 0; i < m; ++i)
    if (isfinite(r[i]) && isfinite(o[i])) a[k] = a[i], r[k] = r[i], o[k++] = o[i];
  return k;
}

static int add_row(xd_compare *c, const cmp_pair *p, xd_error *err) {
  XD_TRY(new_row(c, p->nr, err));
  double *a = c->bufs[c->n_rows], *r = a + p->nr, *o = a + 2 * p->nr;
  size_t m = common_samples(p, a, r, o);
  if (m < 2) {
    note(c, "%s: not compared: %zu common samples on %s", p->name, m, p->axis);
    free(a);
    return XD_OK;
  }
  xd_compare_row *row = &c->rows[c->n_rows];
  memset(row, 0, sizeof *row);
  snprintf(row->quantity, sizeof row->quantity, "%s", p->name);
  snprintf(row->axis, sizeof row->axis, "%s", p->axis);
  snprintf(row->units, sizeof row->units, "%s", p->units);
  snprintf(row->axis_units, sizeof row->axis_units, "%s", p->axis_units);
  snprintf(row->interp, sizeof row->interp, "%s", p->interp);
  row->a = a, row->ref = r, row->other = o;
  c->n_rows++;
  return xd_compare_norms_compute(a, r, o, m, p->ar, p->vr, p->nr, p->ao,
                                  p->vo, p->no, &row->norms, err);
}

static int increasing(const double *v, size_t n) {
  for (size_t i = 1; i < n; ++i)
    if (!(v[i] > v[i - 1])) return 0;
  return n >= 2;
}

/* The contact force over the contact position. */
static int force_over_x(xd_compare *c, xd_error *err) {
  size_t xq = XD_CMP_Q_X_CONTACT, fq = XD_CMP_Q_CONTACT_FORCE;
  const xd_cmp_series *xr = xd_cmp_file_find(&c->ref, xq, NAN),
                      *xo = xd_cmp_file_find(&c->oth, xq, NAN),
                      *fr = xd_cmp_file_find(&c->ref, fq, NAN),
                      *fo = xd_cmp_file_find(&c->oth, fq, NAN);
  if (!fr || !fo) return XD_OK;
  if (!xr || !xo) {
    note(c, "contact_force_vs_x: not compared: %s has no x_contact",
         xr ? "OTHER" : "REF");
    return XD_OK;
  }
  if (!increasing(xr->v, c->ref.n_t) || !increasing(xo->v, c->oth.n_t)) {
    note(c, "contact_force_vs_x: not compared: x_contact of %s does not "
            "increase strictly",
         increasing(xr->v, c->ref.n_t) ? "OTHER" : "REF");
    return XD_OK;
  }
  cmp_pair p = {xr->v, fr->v, xo->v, fo->v, c->ref.n_t, c->oth.n_t,
                -INFINITY, INFINITY, "contact_force_vs_x", "x_contact", "N",
                "m",
                "REF's samples over its x_contact within the overlap; "
                "OTHER's F_C linear in its own x_contact"};
  return add_row(c, &p, err);
}

/* Quantity q at pos (a series of REF) when OTHER has it too. */
static int compare_series(xd_compare *c, const xd_cmp_series *sr,
                          xd_error *err) {
  const xd_cmp_quantity *q = &xd_cmp_quantities[sr->q];
  char name[64];
  xd_cmp_series_name(sr->q, sr->pos, name, sizeof name);
  const xd_cmp_series *so = xd_cmp_file_find(&c->oth, sr->q, sr->pos);
  if (!so) {
    note(c, "%s: not compared: OTHER does not have it", name);
    return XD_OK;
  }
  int over_x = q->axis == XD_CMP_AXIS_X;
  cmp_pair p = {over_x ? c->ref.x : c->ref.t, sr->v,
                over_x ? c->oth.x : c->oth.t, so->v,
                over_x ? c->ref.n_x : c->ref.n_t,
                over_x ? c->oth.n_x : c->oth.n_t,
                over_x ? c->win_lo : -INFINITY, over_x ? c->win_hi : INFINITY,
                name, over_x ? "x" : "t", q->si, over_x ? "m" : "s",
                over_x ? "REF's nodes within the window and the overlap; "
                         "OTHER linear in x"
                       : "REF's samples within the overlap; OTHER linear in t"};
  return add_row(c, &p, err);
}

static int window(xd_compare *c, xd_error *err) {
  c->win_lo = c->opt.window_lo, c->win_hi = c->opt.window_hi;
  if (isnan(c->win_lo)) c->win_lo = c->ref.x_start;
  if (isnan(c->win_hi)) c->win_hi = c->ref.x_end;
  int needs = 0;
  for (size_t i = 0; i < c->ref.n_s; ++i)
    needs |= xd_cmp_quantities[c->ref.s[i].q].axis == XD_CMP_AXIS_X;
  if (needs && (isnan(c->win_lo) || isnan(c->win_hi)))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: no /input/parameters/vehicle/x_start and x_end "
                        "for the envelopes' window: give --window X0,X1",
                        c->ref.path);
  const int given = !isnan(c->opt.window_lo) || !isnan(c->opt.window_hi);
  if (needs && !(c->win_hi > c->win_lo))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%sthe window [%.9g m, %.9g m] is empty",
                        given ? "--window: " : "", c->win_lo, c->win_hi);
  size_t inside = 0; /* REF's nodes in a window given */
  for (size_t i = 0; given && needs && i < c->ref.n_x; ++i)
    inside += c->ref.x[i] >= c->win_lo && c->ref.x[i] <= c->win_hi;
  if (given && needs && inside < 2)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--window %.9g m,%.9g m: outside the data (%zu of "
                        "%s's nodes in it, x in [%.9g m, %.9g m]); expected "
                        "a window holding at least two",
                        c->win_lo, c->win_hi, inside, c->ref.path,
                        c->ref.n_x ? c->ref.x[0] : NAN,
                        c->ref.n_x ? c->ref.x[c->ref.n_x - 1] : NAN);
  return XD_OK;
}

static int build(xd_compare *c, xd_error *err) {
  XD_TRY(window(c, err));
  const xd_cmp_series *f = xd_cmp_file_find(&c->ref, XD_CMP_Q_CONTACT_FORCE, NAN);
  if (f) XD_TRY(compare_series(c, f, err));
  XD_TRY(force_over_x(c, err));
  for (size_t i = 0; i < c->ref.n_s; ++i)
    if (c->ref.s[i].q != XD_CMP_Q_X_CONTACT &&
        c->ref.s[i].q != XD_CMP_Q_CONTACT_FORCE)
      XD_TRY(compare_series(c, &c->ref.s[i], err));
  if (c->n_rows == 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s holds none of the quantities of %s on a common "
                        "axis: nothing to compare (docs/compare.md)",
                        c->oth.path, c->ref.path);
  return XD_OK;
}

int xd_compare_create(const char *ref_path, const char *other_path,
                      const xd_compare_options *opt, xd_compare **out,
                      xd_error *err) {
  *out = NULL;
  xd_compare *c = xd_calloc(1, sizeof *c, err);
  if (!c) return XD_ERR_NOMEM;
  c->opt.window_lo = c->opt.window_hi = NAN;
  if (opt) c->opt = *opt;
  int rc = xd_cmp_file_read(ref_path, 1, "REF", &c->ref, err);
  if (rc == XD_OK) rc = xd_cmp_file_read(other_path, 0, "OTHER", &c->oth, err);
  if (rc == XD_OK) rc = build(c, err);
  if (rc != XD_OK) xd_compare_destroy(&c);
  *out = c;
  return rc;
}

void xd_compare_destroy(xd_compare **c) {
  if (!c || !*c) return;
  for (size_t i = 0; i < (*c)->n_rows; ++i) free((*c)->bufs[i]);
  free((*c)->bufs);
  free((*c)->rows);
  free((*c)->notes);
  free((*c)->tol);
  xd_cmp_file_free(&(*c)->ref);
  xd_cmp_file_free(&(*c)->oth);
  free(*c);
  *c = NULL;
}

size_t xd_compare_num_rows(const xd_compare *c) { return c ? c->n_rows : 0; }

const xd_compare_row *xd_compare_get_row(const xd_compare *c, size_t i) {
  return c && i < c->n_rows ? &c->rows[i] : NULL;
}

const char *xd_compare_notes(const xd_compare *c) {
  return c && c->notes ? c->notes : "";
}
