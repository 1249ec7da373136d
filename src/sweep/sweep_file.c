/* crossdyn sweeps: the sweep file (docs/sweeps.md).
 *
 *   [sweep]  base = CASE.ini | default, combine = product | zip,
 *            samples = N, seed = S (Latin hypercube axes)
 *   [set]    section.key = value          (every case)
 *   [axes]   section.key = v1, v2, ...    a list, as given
 *            section.key = linear(a, b, n) | log(a, b, n)
 *            section.key = lhs(a, b) | lhs-log(a, b)
 *            section.key = with other.key: <a list or a range>
 *                          (varies together with an earlier axis)
 *
 * The Latin hypercube axes form one block of `samples` points (stratified
 * per axis, permutations drawn from `seed` with splitmix64, so the cases do
 * not depend on the platform); the blocks (each other axis is one) are
 * combined as a product (the first axis varies slowest) or a zip. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep/sweep_axes_impl.h"

#define XD_SWEEP_FILE_MAX (1 << 20)
#define XD_SWEEP_AXES_MAX 32

typedef struct {
  const char *path;
  char base[XD_PATH_MAX];
  int has_base, zip;
  unsigned given; /* the [sweep] keys seen, one bit each (given once) */
  long samples;
  uint64_t seed;
  char **fixed, **fixed_origin;
  size_t n_fixed;
  axis ax[XD_SWEEP_AXES_MAX];
  size_t n_ax;
} sweep_spec;


static int read_text(const char *path, char **out, xd_error *err) {
  FILE *f = fopen(path, "rb");
  if (!f)
    return xd_error_set(err, XD_ERR_INPUT, "cannot read sweep file '%s': %s",
                        path, strerror(errno));
  char *buf = xd_calloc(XD_SWEEP_FILE_MAX + 1, 1, err);
  size_t n = buf ? fread(buf, 1, XD_SWEEP_FILE_MAX + 1, f) : 0;
  int bad = ferror(f);
  fclose(f);
  if (!buf) return XD_ERR_NOMEM;
  if (bad || n > XD_SWEEP_FILE_MAX || memchr(buf, '\0', n)) {
    free(buf);
    return xd_error_set(err, XD_ERR_INPUT,
                        "sweep file '%s': %s", path,
                        bad ? "read error" : "not a text file of at most "
                                             "1 MiB");
  }
  *out = buf;
  return XD_OK;
}

static int make_lhs(sweep_spec *sp, xd_error *err) {
  uint64_t state = sp->seed;
  for (size_t j = 0; j < sp->n_ax; ++j)
    if (xd_sweep_axis_is_lhs(&sp->ax[j]))
      XD_TRY(xd_sweep_axis_lhs(&sp->ax[j], (size_t)sp->samples, &state, err));
  return XD_OK;
}

/* ---- the file's lines ---- */

static int sweep_key(sweep_spec *sp, const char *origin, const char *key,
                     char *value, xd_error *err) {
  static const char *const keys[] = {"base", "combine", "samples", "seed"};
  for (unsigned k = 0; k < sizeof keys / sizeof keys[0]; ++k)
    if (strcmp(key, keys[k]) == 0) {
      if (sp->given & (1u << k))
        return xd_error_set(err, XD_ERR_INPUT,
                            "%s = '%s': the key is given twice in [sweep]",
                            origin, value);
      sp->given |= 1u << k;
    }
  char *end = NULL;
  if (strcmp(key, "base") == 0) {
    sp->has_base = 1;
    snprintf(sp->base, sizeof sp->base, "%s", value);
  } else if (strcmp(key, "combine") == 0) {
    if (strcmp(value, "product") && strcmp(value, "zip"))
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s = '%s': expected 'product' or 'zip'", origin,
                          value);
    sp->zip = strcmp(value, "zip") == 0;
  } else if (strcmp(key, "samples") == 0) {
    sp->samples = strtol(value, &end, 10);
    if (!end || *end || sp->samples < 1 || sp->samples > XD_SWEEP_VALUES_MAX)
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s = '%s': expected a whole number in [1, %d]",
                          origin, value, XD_SWEEP_VALUES_MAX);
  } else if (strcmp(key, "seed") == 0) {
    errno = 0;
    unsigned long long s = strtoull(value, &end, 10);
    if (!end || *end || errno || value[0] == '-')
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s = '%s': expected a whole number >= 0", origin,
                          value);
    sp->seed = (uint64_t)s;
  } else {
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: unknown key; expected base, combine, samples "
                        "or seed",
                        origin);
  }
  return XD_OK;
}

/* The line of a key given before in [set] or [axes], or 0. */
static int given_before(const sweep_spec *sp, const char *key) {
  char pat[XD_NAME_MAX + 8];
  snprintf(pat, sizeof pat, "] %s", key);
  for (size_t i = 0; i < sp->n_ax; ++i)
    if (strcmp(sp->ax[i].key, key) == 0) return 1;
  for (size_t i = 0; i < sp->n_fixed; ++i) {
    const char *o = strstr(sp->fixed_origin[i], pat);
    if (o && strcmp(o, pat) == 0) return 1;
  }
  return 0;
}

static int add_fixed(sweep_spec *sp, const char *origin, const char *key,
                     const char *value, xd_error *err) {
  char **f = realloc(sp->fixed, (sp->n_fixed + 1) * sizeof *f);
  if (f) sp->fixed = f;
  char **o = realloc(sp->fixed_origin, (sp->n_fixed + 1) * sizeof *o);
  if (o) sp->fixed_origin = o;
  if (!f || !o) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
  size_t n = strlen(key) + strlen(value) + 2;
  f[sp->n_fixed] = xd_calloc(n, 1, err);
  o[sp->n_fixed] = xd_sweep_strdup(origin, err);
  if (!f[sp->n_fixed] || !o[sp->n_fixed]) {
    free(f[sp->n_fixed]);
    free(o[sp->n_fixed]);
    return XD_ERR_NOMEM;
  }
  snprintf(f[sp->n_fixed], n, "%s=%s", key, value);
  sp->n_fixed++;
  return XD_OK;
}

static int add_axis(sweep_spec *sp, const char *origin, const char *key,
                    char *value, xd_error *err) {
  if (sp->n_ax == XD_SWEEP_AXES_MAX)
    return xd_error_set(err, XD_ERR_INPUT, "%s: more than %d axes", origin,
                        XD_SWEEP_AXES_MAX);
  axis *a = &sp->ax[sp->n_ax++];
  snprintf(a->key, sizeof a->key, "%s", key);
  snprintf(a->origin, sizeof a->origin, "%.3900s = '%.200s'", origin, value);
  a->link = -1;
  if (strncmp(value, "with ", 5) == 0) {
    char *colon = strchr(value, ':');
    if (colon) *colon = '\0';
    const char *other = xd_sweep_trim(value + 5);
    for (size_t j = 0; colon && j + 1 < sp->n_ax; ++j)
      if (strcmp(sp->ax[j].key, other) == 0 && sp->ax[j].link < 0) a->link = (long)j;
    if (a->link < 0)
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: 'with KEY:' must name an earlier axis of "
                          "[axes] (not itself linked), then a colon",
                          a->origin);
    value = xd_sweep_trim(colon + 1);
  }
  XD_TRY(xd_sweep_axis_parse(a, value, err));
  if (a->link >= 0 && (xd_sweep_axis_is_lhs(a) || xd_sweep_axis_is_lhs(&sp->ax[a->link])))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: lhs axes are one block already; 'with' links "
                        "lists and ranges",
                        a->origin);
  if (a->link >= 0 && a->n != sp->ax[a->link].n)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %zu values, but '%s' has %zu; an axis 'with' "
                        "another needs as many values",
                        a->origin, a->n, sp->ax[a->link].key,
                        sp->ax[a->link].n);
  return XD_OK;
}

static int on_line(sweep_spec *sp, const char *section, int line, char *key,
                   char *value, xd_error *err) {
  char origin[XD_PATH_MAX + 64];
  snprintf(origin, sizeof origin, "%s:%d: [%s] %s", sp->path, line, section,
           key);
  if (!value[0])
    return xd_error_set(err, XD_ERR_INPUT, "%s: no value given", origin);
  if (strcmp(section, "sweep") == 0)
    return sweep_key(sp, origin, key, value, err);
  if (!strchr(key, '.'))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: expected a case key as section.key (e.g. "
                        "vehicle.speed)",
                        origin);
  if (given_before(sp, key))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: the key is given twice in [set] and [axes]; give "
                        "it once",
                        origin);
  if (strcmp(section, "set") == 0)
    return add_fixed(sp, origin, key, value, err);
  return add_axis(sp, origin, key, value, err);
}

/* Cut a " ;" or " #" comment; 1 for a blank or comment line. */
static int strip_comment(char *s) {
  for (char *p = s; *p; ++p)
    if ((*p == ';' || *p == '#') && (p == s || p[-1] == ' ' || p[-1] == '\t')) {
      *p = '\0';
      break;
    }
  return xd_sweep_trim(s)[0] == '\0';
}

static int parse_lines(sweep_spec *sp, char *text, xd_error *err) {
  char section[XD_NAME_MAX] = "";
  int line = 0;
  for (char *s = text; s; ++line) {
    char *nl = strchr(s, '\n');
    if (nl) *nl = '\0';
    char *l = s;
    s = nl ? nl + 1 : NULL;
    if (strip_comment(l)) continue;
    l = xd_sweep_trim(l);
    size_t n = strlen(l);
    if (l[0] == '[') {
      if (l[n - 1] != ']' || n < 3)
        return xd_error_set(err, XD_ERR_INPUT, "%s:%d: expected '[section]'",
                            sp->path, line + 1);
      l[n - 1] = '\0';
      snprintf(section, sizeof section, "%s", xd_sweep_trim(l + 1));
      if (strcmp(section, "sweep") && strcmp(section, "set") &&
          strcmp(section, "axes"))
        return xd_error_set(err, XD_ERR_INPUT,
                            "%s:%d: unknown section [%s]; expected [sweep], "
                            "[set] or [axes]",
                            sp->path, line + 1, section);
      continue;
    }
    char *eq = strchr(l, '=');
    if (!eq || !section[0])
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s:%d: expected 'key = value' in a [section]",
                          sp->path, line + 1);
    *eq = '\0';
    XD_TRY(on_line(sp, section, line + 1, xd_sweep_trim(l), xd_sweep_trim(eq + 1), err));
  }
  return XD_OK;
}

/* ---- blocks and cases ---- */

/* The blocks: each non-LHS axis, and all LHS axes as one (at the first). */
typedef struct {
  size_t n_blocks, len[XD_SWEEP_AXES_MAX], first_axis[XD_SWEEP_AXES_MAX];
  size_t block_of[XD_SWEEP_AXES_MAX];
} blocks;

static void make_blocks(const sweep_spec *sp, blocks *b) {
  b->n_blocks = 0;
  size_t lhs_block = 0;
  int lhs_seen = 0;
  for (size_t j = 0; j < sp->n_ax; ++j) {
    if (sp->ax[j].link >= 0) {
      b->block_of[j] = b->block_of[sp->ax[j].link];
      continue;
    }
    if (xd_sweep_axis_is_lhs(&sp->ax[j]) && lhs_seen) {
      b->block_of[j] = lhs_block;
      continue;
    }
    if (xd_sweep_axis_is_lhs(&sp->ax[j])) lhs_seen = 1, lhs_block = b->n_blocks;
    b->block_of[j] = b->n_blocks;
    b->first_axis[b->n_blocks] = j;
    b->len[b->n_blocks++] = sp->ax[j].n;
  }
}

static int count_cases(const sweep_spec *sp, const blocks *b, size_t *n,
                       xd_error *err) {
  double total = 1.0;
  *n = 1;
  for (size_t k = 0; k < b->n_blocks; ++k) {
    const axis *a = &sp->ax[b->first_axis[k]];
    if (sp->zip && b->len[k] != b->len[0])
      return xd_error_set(err, XD_ERR_INPUT,
                          "%s: [sweep] combine = zip needs axes of one length: "
                          "'%s' has %zu values, '%s' %zu",
                          sp->path, sp->ax[b->first_axis[0]].key, b->len[0],
                          a->key, b->len[k]);
    total *= (double)b->len[k];
  }
  if (sp->zip && b->n_blocks) total = (double)b->len[0];
  if (total > XD_SWEEP_MAX_CASES)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [axes] make %.0f cases, more than %d; split the "
                        "sweep",
                        sp->path, total, XD_SWEEP_MAX_CASES);
  *n = (size_t)total;
  return XD_OK;
}

/* The value index of every axis in case c (the first block slowest). */
static void case_values(const sweep_spec *sp, const blocks *b, size_t c,
                        size_t *idx) {
  size_t pos[XD_SWEEP_AXES_MAX];
  for (size_t k = b->n_blocks; k-- > 0;) {
    pos[k] = sp->zip ? c : c % b->len[k];
    if (!sp->zip) c /= b->len[k];
  }
  for (size_t j = 0; j < sp->n_ax; ++j) idx[j] = pos[b->block_of[j]];
}

static int add_cases(xd_sweep *sw, const sweep_spec *sp, FILE *warn,
                     xd_error *err) {
  blocks b;
  make_blocks(sp, &b);
  size_t n = 0;
  XD_TRY(count_cases(sp, &b, &n, err));
  char *ov[XD_SWEEP_AXES_MAX];
  size_t idx[XD_SWEEP_AXES_MAX];
  int rc = XD_OK;
  for (size_t c = 0; rc == XD_OK && c < n; ++c) {
    case_values(sp, &b, c, idx);
    size_t k = 0;
    for (; rc == XD_OK && k < sp->n_ax; ++k) {
      const axis *a = &sp->ax[k];
      size_t len = strlen(a->key) + strlen(a->values[idx[k]]) + 2;
      if (!(ov[k] = xd_calloc(len, 1, err))) rc = XD_ERR_NOMEM;
      else snprintf(ov[k], len, "%s=%s", a->key, a->values[idx[k]]);
    }
    if (rc == XD_OK)
      rc = xd_sweep_add_case(sw, (const char *const *)ov, sp->n_ax, warn, err);
    for (size_t j = 0; j < k; ++j) free(ov[j]);
  }
  return rc;
}

/* Each axis' first value against the base case: a key the case does not
 * know is named with its line. */
static int check_axis_keys(const xd_sweep *sw, const sweep_spec *sp,
                           xd_error *err) {
  for (size_t j = 0; j < sp->n_ax; ++j) {
    xd_case *c = NULL;
    XD_TRY(sw->base[0] ? xd_case_load_file(sw->base, &c, err)
                       : xd_case_load_default(&c, err));
    const axis *a = &sp->ax[j];
    char buf[2 * XD_NAME_MAX];
    snprintf(buf, sizeof buf, "%s=%s", a->key, a->n ? a->values[0] : "0");
    int rc = xd_case_set(c, buf, err);
    xd_case_destroy(&c);
    if (rc != XD_OK) return xd_error_context(err, "%s", a->origin);
  }
  return XD_OK;
}

static void spec_free(sweep_spec *sp) {
  for (size_t i = 0; i < sp->n_fixed; ++i) {
    free(sp->fixed[i]);
    free(sp->fixed_origin[i]);
  }
  free(sp->fixed);
  free(sp->fixed_origin);
  for (size_t j = 0; j < sp->n_ax; ++j) {
    for (size_t k = 0; k < sp->ax[j].n; ++k) free(sp->ax[j].values[k]);
    free(sp->ax[j].values);
  }
}

/* The base case's path: relative to the sweep file's directory. */
static int base_path(const sweep_spec *sp, char *buf, size_t n,
                     xd_error *err) {
  if (!sp->has_base)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [sweep] base: not given; expected a case file "
                        "(relative to the sweep file) or 'default'",
                        sp->path);
  if (strcmp(sp->base, "default") == 0) {
    buf[0] = '\0';
    return XD_OK;
  }
  const char *slash = strrchr(sp->path, '/');
  int len = sp->base[0] == '/' || !slash
                ? snprintf(buf, n, "%s", sp->base)
                : snprintf(buf, n, "%.*s/%s", (int)(slash - sp->path),
                           sp->path, sp->base);
  if (len < 0 || (size_t)len >= n)
    return xd_error_set(err, XD_ERR_INPUT, "%s: [sweep] base: path too long",
                        sp->path);
  return XD_OK;
}

static int build(xd_sweep *sw, sweep_spec *sp, FILE *warn, xd_error *err) {
  int has_lhs = 0;
  for (size_t j = 0; j < sp->n_ax; ++j) has_lhs |= xd_sweep_axis_is_lhs(&sp->ax[j]);
  if (has_lhs && sp->samples <= 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [sweep] samples: not given; the lhs axes need "
                        "the number of samples",
                        sp->path);
  if (has_lhs) XD_TRY(make_lhs(sp, err));
  char base[XD_PATH_MAX];
  XD_TRY(base_path(sp, base, sizeof base, err));
  int rc = xd_sweep_set_base(sw, base[0] ? base : NULL,
                             (const char *const *)sp->fixed, sp->n_fixed,
                             (const char *const *)sp->fixed_origin, err);
  if (rc != XD_OK && sp->n_fixed == 0)
    xd_error_context(err, "%s: [sweep] base", sp->path);
  else if (rc != XD_OK && !strstr(err->msg, sp->path))
    xd_error_context(err, "%s: [sweep] base", sp->path);
  if (rc == XD_OK) rc = check_axis_keys(sw, sp, err);
  if (rc == XD_OK) rc = add_cases(sw, sp, warn, err);
  return rc;
}

static void set_name(xd_sweep *sw, const char *path) {
  const char *base = strrchr(path, '/');
  snprintf(sw->name, sizeof sw->name, "%s", base ? base + 1 : path);
  char *dot = strrchr(sw->name, '.');
  if (dot && dot != sw->name) *dot = '\0';
}

int xd_sweep_load_file(const char *path, FILE *warn, xd_sweep **out,
                       xd_error *err) {
  *out = NULL;
  char *text = NULL;
  XD_TRY(read_text(path, &text, err));
  sweep_spec *sp = xd_calloc(1, sizeof *sp, err);
  char *work = sp ? xd_sweep_strdup(text, err) : NULL;
  int rc = work ? xd_sweep_alloc(out, err) : XD_ERR_NOMEM;
  if (rc == XD_OK) {
    sp->path = path;
    sp->seed = 0;
    snprintf((*out)->source, sizeof (*out)->source, "%s", path);
    set_name(*out, path);
    free((*out)->text);
    (*out)->text = text;
    text = NULL;
    rc = parse_lines(sp, work, err);
  }
  if (rc == XD_OK) rc = build(*out, sp, warn, err);
  if (rc != XD_OK) xd_sweep_destroy(out);
  if (sp) spec_free(sp);
  free(sp);
  free(work);
  free(text);
  return rc;
}
