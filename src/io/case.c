/* crossdyn io/case: reading case files (INI through libinih) and --set
 * overrides. Checking and conversion to SI: case_resolve.c. */
#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case_impl.h"

extern const char xd_default_case_text[];

#define XD_DEFAULT_SOURCE "<embedded default>"
/* libinih (Debian) reads at most INI_MAX_LINE - 1 characters a line and
 * treats the rest as a new line: refuse longer lines instead. */
#define XD_LINE_MAX XD_CASE_LINE_MAX
_Static_assert(XD_CASE_LINE_MAX == INI_MAX_LINE - 2, "libinih line length");

static char *dup_str(const char *s, xd_error *err) {
  size_t n = strlen(s) + 1;
  char *d = xd_calloc(n, 1, err);
  if (d) memcpy(d, s, n);
  return d;
}

void xd_case_origin(const xd_case *c, const xd_case_entry *e, char *buf,
                    size_t n) {
  if (e->line > 0)
    snprintf(buf, n, "%s:%d", c->source, e->line);
  else
    snprintf(buf, n, "--set");
}

/* ---- the line map: which text line each inih handler call comes from ---- */

/* One handler-producing line, classified the way libinih 55 reads it. */
typedef struct {
  int line;
  int continuation; /* an indented line read as a continuation value */
} xd_kv_line;

typedef struct {
  xd_kv_line *lines;
  size_t n, next;
} xd_line_map;

static int build_line_map(const char *text, xd_line_map *map, int *long_line,
                          xd_error *err) {
  size_t cap = 16;
  map->lines = xd_calloc(cap, sizeof *map->lines, err);
  map->n = map->next = 0;
  *long_line = 0;
  if (!map->lines) return XD_ERR_NOMEM;
  int lineno = 0, have_name = 0;
  const char *p = text;
  while (*p) {
    const char *eol = strchr(p, '\n');
    size_t len = eol ? (size_t)(eol - p) : strlen(p);
    ++lineno;
    if (len > XD_LINE_MAX && !*long_line) *long_line = lineno;
    const char *s = p;
    while (s < p + len && isspace((unsigned char)*s)) ++s;
    int blank = (s == p + len) || *s == '\r';
    int kv = 0, cont = 0;
    if (blank || *s == ';' || *s == '#') {
      /* comment or blank */
    } else if (have_name && s > p) {
      kv = cont = 1;
    } else if (*s == '[') {
      have_name = 0;
    } else {
      kv = 1; /* name = value (or a syntax error inih reports itself) */
      have_name = memchr(s, '=', (size_t)(p + len - s)) != NULL ||
                  memchr(s, ':', (size_t)(p + len - s)) != NULL;
      kv = have_name;
    }
    if (kv) {
      if (map->n == cap) {
        xd_kv_line *nl = realloc(map->lines, 2 * cap * sizeof *nl);
        if (!nl) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
        map->lines = nl;
        cap *= 2;
      }
      map->lines[map->n].line = lineno;
      map->lines[map->n].continuation = cont;
      map->n++;
    }
    p += len + (eol ? 1 : 0);
  }
  return XD_OK;
}

/* ---- entries ---- */

static xd_case_entry *find_entry(xd_case *c, const char *section,
                                 const char *key) {
  for (size_t i = 0; i < c->n_entries; ++i)
    if (strcmp(c->entries[i].section, section) == 0 &&
        strcmp(c->entries[i].key, key) == 0)
      return &c->entries[i];
  return NULL;
}

static int add_entry(xd_case *c, const char *section, const char *key,
                     const char *value, int line, xd_error *err) {
  if (c->n_entries == c->cap_entries) {
    size_t cap = c->cap_entries ? 2 * c->cap_entries : 32;
    xd_case_entry *ne = realloc(c->entries, cap * sizeof *ne);
    if (!ne) return xd_error_set(err, XD_ERR_NOMEM, "out of memory");
    c->entries = ne;
    c->cap_entries = cap;
  }
  xd_case_entry *e = &c->entries[c->n_entries];
  e->section = dup_str(section, err);
  e->key = dup_str(key, err);
  e->value = dup_str(value, err);
  e->line = line;
  if (!e->section || !e->key || !e->value) {
    free(e->section), free(e->key), free(e->value);
    return XD_ERR_NOMEM;
  }
  c->n_entries++;
  return XD_OK;
}

/* Unknown section or key: one message with a suggestion. origin is
 * "file:line" or "--set". */
static int check_name(const char *origin, const char *section,
                      const char *key, const char *value, xd_error *err) {
  char hint[512];
  if (!section[0])
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: key '%s' = '%s' is outside any section; put it "
                        "under its [section]",
                        origin, key, value);
  if (!xd_case_known_section(section)) {
    xd_case_suggest_section(section, hint, sizeof hint);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: unknown section [%s] (key '%s' = '%s'); %s",
                        origin, section, key, value, hint);
  }
  if (!xd_case_find_key(section, key)) {
    xd_case_suggest_key(section, key, hint, sizeof hint);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: [%s] unknown key '%s' = '%s'; %s", origin,
                        section, key, value, hint);
  }
  return XD_OK;
}

typedef struct {
  xd_case *c;
  xd_line_map map;
  xd_error *err;
  int failed;
} xd_parse_ctx;

static int on_key(void *user, const char *section, const char *name,
                       const char *value) {
  xd_parse_ctx *ctx = user;
  xd_case *c = ctx->c;
  int line = 0, cont = 0;
  if (ctx->map.next < ctx->map.n) {
    line = ctx->map.lines[ctx->map.next].line;
    cont = ctx->map.lines[ctx->map.next].continuation;
    ctx->map.next++;
  }
  if (ctx->failed) return 1;
  char origin[XD_PATH_MAX + 32];
  snprintf(origin, sizeof origin, "%s:%d", c->source, line);
  int rc;
  if (cont) {
    rc = xd_error_set(ctx->err, XD_ERR_INPUT,
                      "%s: [%s] indented line '%s' is read as a continuation "
                      "of key '%s'; multi-line values are not supported "
                      "(remove the indentation)",
                      origin, section, value, name);
  } else if ((rc = check_name(origin, section, name, value, ctx->err)) !=
             XD_OK) {
  } else if (find_entry(c, section, name)) {
    const xd_case_entry *first = find_entry(c, section, name);
    rc = xd_error_set(ctx->err, XD_ERR_INPUT,
                      "%s: [%s] duplicate key '%s' = '%s' (first given on "
                      "line %d as '%s'); give each key once",
                      origin, section, name, value, first->line,
                      first->value);
  } else {
    rc = add_entry(c, section, name, value, line, ctx->err);
  }
  if (rc != XD_OK) ctx->failed = line > 0 ? line : 1;
  return 1; /* keep going: syntax errors on earlier lines take precedence */
}

static int parse_text(xd_case *c, xd_error *err) {
  xd_parse_ctx ctx = {c, {NULL, 0, 0}, NULL, 0};
  xd_error own;
  xd_error_clear(&own);
  ctx.err = &own;
  int long_line = 0;
  int rc = build_line_map(c->text, &ctx.map, &long_line, err);
  if (rc != XD_OK) {
    free(ctx.map.lines);
    return rc;
  }
  if (long_line) {
    free(ctx.map.lines);
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s:%d: line longer than %d characters; split it or "
                        "shorten the comment",
                        c->source, long_line, XD_LINE_MAX);
  }
  int syntax = ini_parse_string(c->text, on_key, &ctx);
  free(ctx.map.lines);
  if (syntax > 0 && (!ctx.failed || syntax < ctx.failed))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s:%d: INI syntax error: expected '[section]', "
                        "'key = value' or a '; comment'",
                        c->source, syntax);
  if (syntax < 0)
    return xd_error_set(err, XD_ERR_NOMEM, "%s: out of memory parsing",
                        c->source);
  if (ctx.failed) return xd_error_set(err, own.code, "%s", own.msg);
  return XD_OK;
}

/* ---- load / destroy ---- */

static void set_name_from_path(xd_case *c, const char *path) {
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  snprintf(c->name, sizeof c->name, "%s", base);
  char *dot = strrchr(c->name, '.');
  if (dot && dot != c->name) *dot = '\0';
  size_t dir_len = (size_t)(base - path);
  if (dir_len == 0)
    snprintf(c->base_dir, sizeof c->base_dir, ".");
  else if (dir_len == 1)
    snprintf(c->base_dir, sizeof c->base_dir, "/");
  else
    snprintf(c->base_dir, sizeof c->base_dir, "%.*s", (int)(dir_len - 1),
             path);
}

int xd_case_load_string(const char *name, const char *text,
                        const char *base_dir, xd_case **out, xd_error *err) {
  *out = NULL;
  if (!name || !text)
    return xd_error_set(err, XD_ERR_INPUT, "case: no name or text given");
  xd_case *c = xd_calloc(1, sizeof *c, err);
  if (!c) return XD_ERR_NOMEM;
  snprintf(c->name, sizeof c->name, "%s", name);
  snprintf(c->source, sizeof c->source, "%s", name);
  snprintf(c->base_dir, sizeof c->base_dir, "%s",
           base_dir && base_dir[0] ? base_dir : ".");
  c->text = dup_str(text, err);
  int rc = c->text ? parse_text(c, err) : XD_ERR_NOMEM;
  if (rc != XD_OK) {
    xd_case_destroy(&c);
    return rc;
  }
  *out = c;
  return XD_OK;
}

static int read_file(const char *path, char **text, xd_error *err) {
  *text = NULL;
  FILE *f = fopen(path, "rb");
  if (!f)
    return xd_error_set(err, XD_ERR_INPUT, "cannot read case file '%s': %s",
                        path, strerror(errno));
  size_t cap = 4096, n = 0;
  char *buf = xd_calloc(cap, 1, err);
  while (buf) {
    n += fread(buf + n, 1, cap - 1 - n, f);
    if (n < cap - 1) break;
    char *nb = realloc(buf, 2 * cap);
    if (!nb) {
      free(buf);
      buf = NULL;
      xd_error_set(err, XD_ERR_NOMEM, "out of memory reading '%s'", path);
      break;
    }
    buf = nb;
    cap *= 2;
  }
  int bad = ferror(f);
  fclose(f);
  if (!buf) return XD_ERR_NOMEM;
  if (bad) {
    free(buf);
    return xd_error_set(err, XD_ERR_INPUT, "cannot read case file '%s'",
                        path);
  }
  buf[n] = '\0';
  if (strlen(buf) != n) {
    free(buf);
    return xd_error_set(err, XD_ERR_INPUT,
                        "case file '%s' contains a NUL byte: not a text file",
                        path);
  }
  *text = buf;
  return XD_OK;
}

int xd_case_load_file(const char *path, xd_case **out, xd_error *err) {
  *out = NULL;
  if (!path || !path[0])
    return xd_error_set(err, XD_ERR_INPUT, "no case file name given");
  char *text = NULL;
  XD_TRY(read_file(path, &text, err));
  xd_case *c = xd_calloc(1, sizeof *c, err);
  if (!c) {
    free(text);
    return XD_ERR_NOMEM;
  }
  c->text = text;
  snprintf(c->source, sizeof c->source, "%s", path);
  set_name_from_path(c, path);
  int rc = parse_text(c, err);
  if (rc != XD_OK) {
    xd_case_destroy(&c);
    return rc;
  }
  *out = c;
  return XD_OK;
}

int xd_case_load_default(xd_case **out, xd_error *err) {
  XD_TRY(xd_case_load_string("reference", xd_default_case_text, ".",
                             out, err));
  snprintf((*out)->source, sizeof (*out)->source, "%s", XD_DEFAULT_SOURCE);
  return XD_OK;
}

void xd_case_destroy(xd_case **c) {
  if (!c || !*c) return;
  for (size_t i = 0; i < (*c)->n_entries; ++i) {
    free((*c)->entries[i].section);
    free((*c)->entries[i].key);
    free((*c)->entries[i].value);
  }
  free((*c)->entries);
  free((*c)->text);
  free((*c)->full);
  free(*c);
  *c = NULL;
}

const char *xd_case_text(const xd_case *c) {
  return c ? (c->full ? c->full : c->text) : NULL;
}

const char *xd_case_source(const xd_case *c) { return c ? c->source : NULL; }

void xd_case_set_source(xd_case *c, const char *source) {
  if (c && source) snprintf(c->source, sizeof c->source, "%s", source);
}

const char *xd_case_verbatim(const xd_case *c) { return c ? c->text : NULL; }

const char *xd_case_value(const xd_case *c, const char *section,
                          const char *key) {
  const xd_case_entry *e = c ? find_entry((xd_case *)c, section, key) : NULL;
  return e ? e->value : NULL;
}

/* ---- overrides ---- */

static void trim(char *s) {
  size_t n = strlen(s), i = 0;
  while (n && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
  while (isspace((unsigned char)s[i])) ++i;
  memmove(s, s + i, n - i + 1);
}

static int append_override(xd_case *c, const char *assignment,
                           xd_error *err) {
  const char *base = c->full ? c->full : c->text;
  size_t nb = strlen(base), na = strlen(assignment);
  int need_nl = nb > 0 && base[nb - 1] != '\n';
  const char *head = c->full ? "" : "; overrides\n";
  size_t n = nb + (size_t)need_nl + strlen(head) + na + 16;
  char *full = xd_calloc(n, 1, err);
  if (!full) return XD_ERR_NOMEM;
  snprintf(full, n, "%s%s%s; --set %s\n", base, need_nl ? "\n" : "", head,
           assignment);
  free(c->full);
  c->full = full;
  return XD_OK;
}

int xd_case_set(xd_case *c, const char *assignment, xd_error *err) {
  if (!c || !assignment)
    return xd_error_set(err, XD_ERR_INPUT, "--set: nothing given");
  char buf[1024];
  /* it must fit a case line, as itself ("; --set ..." in the case text)
   * and as "key = value" in the resolved case */
  if (strlen(assignment) + 8 > XD_LINE_MAX || strchr(assignment, '\n') ||
      strchr(assignment, '\r'))
    return xd_error_set(err, XD_ERR_INPUT,
                        "--set '%.64s...': too long (at most %d characters) "
                        "or multi-line",
                        assignment, XD_LINE_MAX - 8);
  snprintf(buf, sizeof buf, "%s", assignment);
  char *eq = strchr(buf, '=');
  char *dot = strchr(buf, '.');
  if (!eq || !dot || dot > eq)
    return xd_error_set(err, XD_ERR_INPUT,
                        "--set '%s': expected section.key=value, for example "
                        "vehicle.speed=120 km/h",
                        assignment);
  *eq = '\0';
  *dot = '\0';
  char *section = buf, *key = dot + 1, *value = eq + 1;
  trim(section), trim(key), trim(value);
  XD_TRY(check_name("--set", section, key, value, err));
  if (!value[0])
    return xd_error_set(err, XD_ERR_INPUT,
                        "--set: [%s] key '%s' has an empty value; expected "
                        "section.key=value",
                        section, key);
  if (strstr(value, " ;") || strstr(value, "\t;") || value[0] == ';')
    return xd_error_set(err, XD_ERR_INPUT,
                        "--set: [%s] key '%s' = '%s': a ';' after a blank "
                        "starts a comment in a case file; expected a value "
                        "without it",
                        section, key, value);
  xd_case_entry *e = find_entry(c, section, key);
  if (e) {
    char *v = dup_str(value, err);
    if (!v) return XD_ERR_NOMEM;
    free(e->value);
    e->value = v;
    e->line = 0;
  } else {
    XD_TRY(add_entry(c, section, key, value, 0, err));
  }
  return append_override(c, assignment, err);
}
