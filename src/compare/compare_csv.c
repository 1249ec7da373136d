/* crossdyn compare: a CSV table from another program (docs/compare.md).
 *
 *   t [s], x_contact [m], contact_force [kN], z@15 m [mm]     (over time)
 *   x [m], support_load_max [kN/m], deflection_max [mm]       (over x)
 *
 * One header line of "name [unit]" cells, then rows of decimal numbers;
 * lines starting with '#' and blank lines are skipped. Units go through
 * udunits2 to SI; a bad cell is XD_ERR_INPUT naming the file, the line,
 * the data row and the column. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/compare_impl.h"
#include "io/units_impl.h"

enum { COL_T = -1, COL_X = -2 };

typedef struct {
  char label[128]; /* the header cell as given, for messages */
  int q;           /* quantity index, COL_T or COL_X */
  double pos, factor;
  double *v;
} csv_col;

typedef struct {
  const char *path;
  xd_units *u;
  xd_error *err;
  csv_col *col;
  size_t nc, n, cap;
  int axis; /* COL_T or COL_X */
} csv_in;

static char *trim(char *s) {
  while (isspace((unsigned char)*s)) ++s;
  size_t n = strlen(s);
  while (n && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
  return s;
}

/* The quantity of a column name: t, x, NAME or BASE@POSITION. */
static int column_quantity(csv_in *c, char *name, csv_col *col) {
  col->pos = NAN;
  if (strcmp(name, "t") == 0 || strcmp(name, "x") == 0) {
    col->q = name[0] == 't' ? COL_T : COL_X;
    return XD_OK;
  }
  char *at = strchr(name, '@');
  if (at) *at = '\0';
  for (size_t q = 0; q < xd_cmp_n_quantities; ++q) {
    if (strcmp(trim(name), xd_cmp_quantities[q].name) != 0) continue;
    int probe = xd_cmp_quantities[q].axis == XD_CMP_AXIS_PROBE;
    char why[512];
    if (probe != (at != NULL))
      return xd_error_set(c->err, XD_ERR_INPUT,
                          "%s: line 1: column '%s': %s", c->path, col->label,
                          probe ? "a probe column needs its position, e.g. "
                                  "'z@15 m [mm]'"
                                : "only the probe quantities z, z_t and "
                                  "support_load take '@position'");
    if (at && xd_units_parse_quantity(c->u, at + 1, "m", &col->pos, why,
                                      sizeof why) != XD_OK)
      return xd_error_set(c->err, XD_ERR_INPUT,
                          "%s: line 1: column '%s': position: %s", c->path,
                          col->label, why);
    col->q = (int)q;
    return XD_OK;
  }
  return xd_error_set(c->err, XD_ERR_INPUT,
                      "%s: line 1: unknown column '%s'; expected t or x, "
                      "x_contact, contact_force, wheel_displacement, "
                      "rail_displacement, support_load_max, deflection_max, "
                      "deflection_min, or a probe z@POS, z_t@POS, "
                      "support_load@POS (docs/compare.md)",
                      c->path, col->label);
}

/* One header cell "name [unit]" into col. */
static int header_cell(csv_in *c, char *cell, csv_col *col) {
  cell = trim(cell);
  snprintf(col->label, sizeof col->label, "%s", cell);
  char *lb = strrchr(cell, '['), *rb = lb ? strchr(lb, ']') : NULL;
  if (!lb || !rb || trim(rb + 1)[0] || lb == cell)
    return xd_error_set(c->err, XD_ERR_INPUT,
                        "%s: line 1: header cell '%.60s': expected 'name "
                        "[unit]', e.g. 't [s], contact_force [kN]'",
                        c->path, cell);
  *lb = '\0', *rb = '\0';
  XD_TRY(column_quantity(c, trim(cell), col));
  const char *si = col->q == COL_T   ? "s"
                   : col->q == COL_X ? "m"
                                     : xd_cmp_quantities[col->q].si;
  char why[512], *unit = trim(lb + 1);
  if (xd_units_convert(c->u, 1.0, unit[0] ? unit : "1", si, &col->factor, why,
                       sizeof why) != XD_OK)
    return xd_error_set(c->err, XD_ERR_INPUT, "%s: line 1: column '%s': %s",
                        c->path, col->label, why);
  return XD_OK;
}

/* Every column fits the table's axis (t or x, exactly one). */
static int check_columns(csv_in *c) {
  size_t n_axis = 0, i_axis = 0;
  for (size_t i = 0; i < c->nc; ++i)
    if (c->col[i].q < 0) n_axis++, i_axis = i;
  if (n_axis != 1 || c->nc < 2)
    return xd_error_set(c->err, XD_ERR_INPUT,
                        "%s: line 1: %s; expected one axis column, 't [s]' "
                        "(time series, probes) or 'x [m]' (envelopes), and "
                        "at least one quantity",
                        c->path, n_axis ? "more than one axis column t, x"
                                        : "neither a 't' nor an 'x' column");
  c->axis = c->col[i_axis].q;
  for (size_t i = 0; i < c->nc; ++i) {
    int q = c->col[i].q;
    if (q < 0) continue;
    int over_x = xd_cmp_quantities[q].axis == XD_CMP_AXIS_X;
    if (over_x != (c->axis == COL_X))
      return xd_error_set(c->err, XD_ERR_INPUT,
                          "%s: line 1: column '%s' is over %s, the table "
                          "over %s: put it in a table of its own",
                          c->path, c->col[i].label, over_x ? "x" : "t",
                          c->axis == COL_X ? "x" : "t");
  }
  return XD_OK;
}

static int read_header(csv_in *c, char *line) {
  size_t n = 1;
  for (const char *s = line; *s; ++s) n += *s == ',';
  c->col = xd_calloc(n, sizeof *c->col, c->err);
  if (!c->col) return XD_ERR_NOMEM;
  char *save = NULL;
  for (char *cell = strtok_r(line, ",", &save); cell;
       cell = strtok_r(NULL, ",", &save))
    XD_TRY(header_cell(c, cell, &c->col[c->nc++]));
  return check_columns(c);
}

static int grow(csv_in *c) {
  if (c->n < c->cap) return XD_OK;
  size_t cap = c->cap ? 2 * c->cap : 1024;
  for (size_t k = 0; k < c->nc; ++k) {
    double *v = realloc(c->col[k].v, cap * sizeof *v);
    if (!v) return xd_error_set(c->err, XD_ERR_NOMEM, "out of memory (CSV)");
    c->col[k].v = v;
  }
  c->cap = cap;
  return XD_OK;
}

/* A cell: a finite decimal number, nothing else. */
static int cell_value(const char *cell, double *v) {
  const char *dg = cell + strspn(cell, "+-");
  if (!*cell || (dg[0] == '0' && (dg[1] == 'x' || dg[1] == 'X'))) return 0;
  char *end = NULL;
  *v = strtod(cell, &end);
  return end != cell && *end == '\0' && isfinite(*v);
}

static int read_row(csv_in *c, char *line, size_t line_no) {
  XD_TRY(grow(c));
  size_t k = 0;
  char *s = line;
  for (; s && k < c->nc; ++k) {
    char *comma = strchr(s, ',');
    if (comma) *comma = '\0';
    char *cell = trim(s);
    double v;
    if (!cell_value(cell, &v))
      return xd_error_set(c->err, XD_ERR_INPUT,
                          "%s: line %zu (data row %zu), column '%s': '%.30s' "
                          "is not a finite decimal number",
                          c->path, line_no, c->n + 1, c->col[k].label, cell);
    c->col[k].v[c->n] = v * c->col[k].factor;
    s = comma ? comma + 1 : NULL;
  }
  if (k < c->nc || s)
    return xd_error_set(c->err, XD_ERR_INPUT,
                        "%s: line %zu (data row %zu): %s values; expected %zu "
                        "(the header's columns)",
                        c->path, line_no, c->n + 1, s ? "more" : "fewer",
                        c->nc);
  for (k = 0; k < c->nc; ++k)
    if (c->col[k].q < 0 && c->n && !(c->col[k].v[c->n] > c->col[k].v[c->n - 1]))
      return xd_error_set(c->err, XD_ERR_INPUT,
                          "%s: line %zu (data row %zu), column '%s': the axis "
                          "must increase strictly (%.17g after %.17g)",
                          c->path, line_no, c->n + 1, c->col[k].label,
                          c->col[k].v[c->n], c->col[k].v[c->n - 1]);
  c->n++;
  return XD_OK;
}

static int read_lines(csv_in *c, FILE *fp) {
  char *line = NULL;
  size_t cap = 0, line_no = 0;
  int rc = XD_OK, have_header = 0;
  while (rc == XD_OK && getline(&line, &cap, fp) >= 0) {
    ++line_no;
    line[strcspn(line, "\r\n")] = '\0';
    if (line[0] == '#' || trim(line)[0] == '\0') continue;
    rc = have_header ? read_row(c, line, line_no) : read_header(c, line);
    have_header = 1;
  }
  free(line);
  if (rc == XD_OK && !have_header)
    rc = xd_error_set(c->err, XD_ERR_INPUT, "%s: empty: no header line",
                      c->path);
  if (rc == XD_OK && c->n < 2)
    rc = xd_error_set(c->err, XD_ERR_INPUT,
                      "%s: %zu data rows; expected at least 2", c->path, c->n);
  return rc;
}

/* The columns into the file (their arrays change hands). */
static int to_file(csv_in *c, xd_cmp_file *f) {
  for (size_t k = 0; k < c->nc; ++k) {
    csv_col *col = &c->col[k];
    double *v = col->v;
    col->v = NULL;
    if (col->q == COL_T) f->t = v, f->n_t = c->n;
    else if (col->q == COL_X) f->x = v, f->n_x = c->n;
    else XD_TRY(xd_cmp_file_add(f, (size_t)col->q, col->pos, v, "column", c->err));
  }
  return XD_OK;
}

int xd_cmp_read_csv(const char *path, xd_cmp_file *f, xd_error *err) {
  FILE *fp = fopen(path, "r");
  if (!fp)
    return xd_error_set(err, XD_ERR_INPUT, "%s: cannot read (%s)", path,
                        strerror(errno));
  csv_in c = {path, NULL, err, NULL, 0, 0, 0, 0};
  int rc = xd_units_create(&c.u, err);
  if (rc == XD_OK) rc = read_lines(&c, fp);
  fclose(fp);
  if (rc == XD_OK) rc = to_file(&c, f);
  for (size_t k = 0; c.col && k < c.nc; ++k) free(c.col[k].v);
  free(c.col);
  xd_units_destroy(&c.u);
  return rc;
}
