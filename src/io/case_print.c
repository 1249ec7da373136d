/* crossdyn io/case: visiting, printing and documenting the resolved
 * parameters; name suggestions for unknown keys. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case_impl.h"

double xd_critical_speed(const xd_track_params *t) {
  /* lowest phase speed of bending waves on the Winkler bed:
   * v_cr = (4 k EI / m^2)^(1/4) */
  if (!t || t->mass_per_length <= 0.0) return 0.0;
  double m = t->mass_per_length;
  return pow(4.0 * t->bed_stiffness * t->bending_stiffness / (m * m), 0.25);
}

void xd_case_key_value_text(const xd_key *k, const xd_params *p, char *buf,
                            size_t n, double *num, int *is_number) {
  const char *base = (const char *)p + k->offset;
  *num = 0.0;
  *is_number = 0;
  switch (k->kind) {
  case XD_KIND_QUANTITY:
  case XD_KIND_REAL:
  case XD_KIND_COUNT: {
    double v;
    memcpy(&v, base, sizeof v);
    *num = v;
    *is_number = 1;
    snprintf(buf, n, "%.10g", v);
    break;
  }
  case XD_KIND_INT: {
    long v;
    memcpy(&v, base, sizeof v);
    *num = (double)v;
    *is_number = 1;
    snprintf(buf, n, "%ld", v);
    break;
  }
  case XD_KIND_ENUM: {
    int v;
    memcpy(&v, base, sizeof v);
    size_t nw = 0;
    while (k->words[nw]) ++nw;
    snprintf(buf, n, "%s",
             (v >= 0 && (size_t)v < nw) ? k->words[v] : "(invalid)");
    break;
  }
  case XD_KIND_PATH:
  case XD_KIND_STRING:
    snprintf(buf, n, "%s", base);
    break;
  }
}

void xd_params_visit(const xd_params *p, xd_param_visitor fn, void *ctx) {
  if (!p || !fn) return;
  char text[XD_PATH_MAX];
  for (size_t i = 0; i < xd_case_num_keys; ++i) {
    const xd_key *k = &xd_case_keys[i];
    double num;
    int is_number;
    xd_case_key_value_text(k, p, text, sizeof text, &num, &is_number);
    fn(ctx, k->section, k->key, is_number, num, text, k->unit);
  }
}

static void print_visitor(void *ctx, const char *section, const char *key,
                          int is_number, double value, const char *text,
                          const char *units) {
  FILE *f = ctx;
  (void)value;
  (void)is_number;
  if (units && units[0])
    fprintf(f, "%s.%s = %s %s\n", section, key, text, units);
  else
    fprintf(f, "%s.%s = %s\n", section, key, text);
}

void xd_params_print(FILE *f, const xd_params *p) {
  if (!f || !p) return;
  fprintf(f, "# case %s (SI units)\n", p->name);
  xd_params_visit(p, print_visitor, f);
}

static const char *kind_text(const xd_key *k, char *buf, size_t n) {
  switch (k->kind) {
  case XD_KIND_QUANTITY:
    snprintf(buf, n, "quantity, %s", k->unit);
    break;
  case XD_KIND_REAL: snprintf(buf, n, "number"); break;
  case XD_KIND_COUNT: snprintf(buf, n, "count"); break;
  case XD_KIND_INT: snprintf(buf, n, "integer"); break;
  case XD_KIND_ENUM: {
    size_t len = 0;
    buf[0] = '\0';
    for (size_t w = 0; k->words[w] && len < n; ++w)
      len += (size_t)snprintf(buf + len, n - len, "%s`%s`", w ? " \\| " : "",
                              k->words[w]);
    break;
  }
  case XD_KIND_PATH: snprintf(buf, n, "file (relative to the case)"); break;
  case XD_KIND_STRING: snprintf(buf, n, "text"); break;
  }
  return buf;
}

static const char *range_text(const xd_key *k, char *buf, size_t n) {
  switch (k->range) {
  case XD_RANGE_ANY: snprintf(buf, n, "-"); break;
  case XD_RANGE_POSITIVE: snprintf(buf, n, "> 0"); break;
  case XD_RANGE_NONNEG: snprintf(buf, n, ">= 0"); break;
  case XD_RANGE_AT_LEAST: snprintf(buf, n, ">= %g", k->lo); break;
  case XD_RANGE_CLOSED: snprintf(buf, n, "[%g, %g]", k->lo, k->hi); break;
  }
  return buf;
}

void xd_case_keys_markdown(FILE *f) {
  if (!f) return;
  char kind[256], range[64], def[128];
  for (size_t s = 0; xd_case_sections[s]; ++s) {
    fprintf(f, "### [%s]\n\n", xd_case_sections[s]);
    fprintf(f, "| key | kind, SI unit | default | range | meaning | "
               "paper / model-notes |\n");
    fprintf(f, "|---|---|---|---|---|---|\n");
    for (size_t i = 0; i < xd_case_num_keys; ++i) {
      const xd_key *k = &xd_case_keys[i];
      if (strcmp(k->section, xd_case_sections[s]) != 0) continue;
      if (!k->def)
        snprintf(def, sizeof def, "**required**");
      else if (!k->def[0])
        snprintf(def, sizeof def, "(empty)");
      else
        snprintf(def, sizeof def, "`%s`", k->def);
      fprintf(f, "| `%s.%s` | %s | %s | %s | %s | %s |\n", k->section, k->key,
              kind_text(k, kind, sizeof kind), def,
              range_text(k, range, sizeof range), k->meaning, k->ref);
    }
    fprintf(f, "\n");
  }
}

size_t xd_edit_distance(const char *a, const char *b) {
  /* two-row Levenshtein; names are short (clipped at 63 characters) */
  size_t na = strlen(a), nb = strlen(b);
  if (na > 63) na = 63;
  if (nb > 63) nb = 63;
  size_t prev[64], cur[64];
  for (size_t j = 0; j <= nb; ++j) prev[j] = j;
  for (size_t i = 1; i <= na; ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= nb; ++j) {
      size_t sub = prev[j - 1] + (a[i - 1] != b[j - 1]);
      size_t del = prev[j] + 1, ins = cur[j - 1] + 1;
      size_t m = sub < del ? sub : del;
      cur[j] = m < ins ? m : ins;
    }
    memcpy(prev, cur, (nb + 1) * sizeof prev[0]);
  }
  return prev[nb];
}

/* a suggestion is offered when it is within about a third of the name */
static int close_enough(const char *given, const char *cand, size_t d) {
  size_t len = strlen(given) > strlen(cand) ? strlen(given) : strlen(cand);
  return d <= 2 || d * 3 <= len;
}

void xd_case_suggest_key(const char *section, const char *key, char *buf,
                         size_t n) {
  const xd_key *best = NULL;
  size_t best_d = (size_t)-1;
  for (size_t i = 0; i < xd_case_num_keys; ++i) {
    const xd_key *k = &xd_case_keys[i];
    if (strcmp(k->section, section) != 0) continue;
    size_t d = xd_edit_distance(key, k->key);
    if (d < best_d) best_d = d, best = k;
  }
  if (best && close_enough(key, best->key, best_d)) {
    snprintf(buf, n, "did you mean '%s'?", best->key);
    return;
  }
  for (size_t i = 0; i < xd_case_num_keys; ++i) /* in another section? */
    if (strcmp(xd_case_keys[i].key, key) == 0) {
      snprintf(buf, n, "'%s' belongs in [%s]", key, xd_case_keys[i].section);
      return;
    }
  size_t len = (size_t)snprintf(buf, n, "valid keys in [%s]:", section);
  for (size_t i = 0; i < xd_case_num_keys && len < n; ++i)
    if (strcmp(xd_case_keys[i].section, section) == 0)
      len += (size_t)snprintf(buf + len, n - len, " %s", xd_case_keys[i].key);
}

void xd_case_suggest_section(const char *section, char *buf, size_t n) {
  const char *best = NULL;
  size_t best_d = (size_t)-1;
  for (size_t s = 0; xd_case_sections[s]; ++s) {
    size_t d = xd_edit_distance(section, xd_case_sections[s]);
    if (d < best_d) best_d = d, best = xd_case_sections[s];
  }
  if (best && close_enough(section, best, best_d)) {
    snprintf(buf, n, "did you mean '[%s]'?", best);
    return;
  }
  size_t len = (size_t)snprintf(buf, n, "valid sections:");
  for (size_t s = 0; xd_case_sections[s] && len < n; ++s)
    len += (size_t)snprintf(buf + len, n - len, " [%s]", xd_case_sections[s]);
}

/* ---- the resolved case as INI ---- */

static int grow_text(char **buf, size_t *len, size_t *cap, const char *s,
                     xd_error *err) {
  size_t n = strlen(s);
  if (*len + n + 1 > *cap) {
    size_t nc = 2 * (*cap + n + 1);
    char *nb = realloc(*buf, nc);
    if (!nb) return xd_error_set(err, XD_ERR_NOMEM, "out of memory (case)");
    *buf = nb, *cap = nc;
  }
  memcpy(*buf + *len, s, n + 1);
  *len += n;
  return XD_OK;
}

int xd_case_resolved_text(const xd_case *c, const xd_params *p, char **out,
                          xd_error *err) {
  *out = NULL;
  char *buf = NULL;
  size_t len = 0, cap = 0;
  char line[XD_PATH_MAX + 256];
  int rc = grow_text(&buf, &len, &cap,
                     "; crossdyn: the resolved case, every key with its "
                     "value as given (case file or --set) or its default\n",
                     err);
  const char *section = "";
  for (size_t i = 0; rc == XD_OK && i < xd_case_num_keys; ++i) {
    const xd_key *k = &xd_case_keys[i];
    if (strcmp(section, k->section) != 0) {
      section = k->section;
      snprintf(line, sizeof line, "\n[%s]\n", section);
      rc = grow_text(&buf, &len, &cap, line, err);
    }
    const char *v = xd_case_value(c, k->section, k->key);
    if (!v) v = k->def;
    /* a named band stands for its wavelengths: not both (case_resolve.c) */
    if (p && p->trajectory.band[0] && strcmp(k->section, "trajectory") == 0 &&
        (strcmp(k->key, "lambda_min") == 0 || strcmp(k->key, "lambda_max") == 0))
      continue;
    /* a file name as resolved (absolute), so that the text loads to the
     * same parameters from any directory */
    if (p && k->kind == XD_KIND_PATH && v && v[0])
      v = (const char *)p + k->offset;
    if (rc == XD_OK && v) {
      /* a resolved file name is quoted: it keeps its blanks; so is a text
       * that would start a comment after the blank of "key = " */
      int quote = (p && k->kind == XD_KIND_PATH && v[0]) ||
                  ((k->kind == XD_KIND_STRING || k->kind == XD_KIND_PATH) &&
                   (v[0] == ';' || v[0] == '#'));
      snprintf(line, sizeof line, quote ? "%s = \"%s\"\n" : "%s = %s\n",
               k->key, v);
      rc = grow_text(&buf, &len, &cap, line, err);
    }
  }
  if (rc != XD_OK) {
    free(buf);
    return rc;
  }
  *out = buf;
  return XD_OK;
}

static int skipped(const xd_key *k, const char *const *skip) {
  char name[160];
  snprintf(name, sizeof name, "%s.%s", k->section, k->key);
  for (size_t i = 0; skip && skip[i]; ++i)
    if (strcmp(skip[i], name) == 0) return 1;
  return 0;
}

size_t xd_params_diff(const xd_params *a, const xd_params *b,
                      const char *const *skip, char *buf, size_t n) {
  size_t count = 0, len = 0;
  if (n) buf[0] = '\0';
  char ta[XD_PATH_MAX], tb[XD_PATH_MAX];
  for (size_t i = 0; i < xd_case_num_keys; ++i) {
    const xd_key *k = &xd_case_keys[i];
    if (skipped(k, skip)) continue;
    double va, vb;
    int na, nb;
    xd_case_key_value_text(k, a, ta, sizeof ta, &va, &na);
    xd_case_key_value_text(k, b, tb, sizeof tb, &vb, &nb);
    int same = na ? (va == vb || (isnan(va) && isnan(vb)) ||
                     fabs(va - vb) <= 1e-12 * fmax(fabs(va), fabs(vb)))
                  : strcmp(ta, tb) == 0;
    if (same) continue;
    ++count;
    if (len < n)
      len += (size_t)snprintf(buf + len, n - len, "%s[%s] %s: %s%s%s vs %s%s%s",
                              count > 1 ? "; " : "", k->section, k->key, ta,
                              k->unit[0] && na ? " " : "", na ? k->unit : "",
                              tb, k->unit[0] && nb ? " " : "", nb ? k->unit : "");
  }
  return count;
}
