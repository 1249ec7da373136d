/* crossdyn (private): a measured table along the track, (x, z_E) of G4
 * interpolated by a natural cubic spline (C2), or (x, g) of B6 piecewise
 * linear. Outside its x range the end values hold. */
#ifndef CROSSDYN_TABLE_IMPL_H
#define CROSSDYN_TABLE_IMPL_H

#include "crossdyn/error.h"

typedef struct xd_table xd_table;

/* Read a two-column text file "x z" (blank lines and lines starting with
 * '#' skipped). An optional header line "# units: XU ZU" gives the units of
 * both columns (length units udunits2 knows: m, cm, mm, um, in, ...);
 * default m m. x must increase strictly and
 * have at least 4 points. case_file names the origin in messages. */
int xd_table_read(const char *path, const char *case_file, xd_table **out,
                  char **text, xd_error *err);
/* The same from the file's text (len bytes; origin names it in messages,
 * e.g. the file name or "/input/geometry_table"). Every value must be a
 * finite decimal number within +-XD_TABLE_MAX_ABS m. *text of xd_table_read
 * (if not NULL) receives the file's bytes (malloc'ed, NUL-terminated). */
int xd_table_parse(const char *text, size_t len, const char *origin,
                   const char *case_file, xd_table **out, xd_error *err);

/* What a table holds: the key that names it in messages, the least value
 * its second column may take, and its interpolation (0 natural cubic
 * spline, 1 piecewise linear). */
typedef struct {
  const char *key;
  double z_min;
  int linear;
} xd_table_kind;
extern const xd_table_kind XD_TABLE_GEOMETRY; /* (x, z_E), G4: spline */
extern const xd_table_kind XD_TABLE_GAP;      /* (x, g >= 0), B6: linear */
int xd_table_read_kind(const xd_table_kind *kind, const char *path,
                       const char *case_file, xd_table **out, char **text,
                       xd_error *err);
int xd_table_parse_kind(const xd_table_kind *kind, const char *text,
                        size_t len, const char *origin, const char *case_file,
                        xd_table **out, xd_error *err);
/* The table a case names (path) from its bytes when given (text, len:
 * e.g. embedded in an output file; no file is read, messages name path or
 * "(embedded)"), else from the file. *bytes receives a copy of the bytes
 * (malloc'ed, NUL-terminated; to embed in outputs) and *nbytes their
 * number. */
int xd_table_load_kind(const xd_table_kind *kind, const char *path,
                       const char *case_file, const char *text, size_t len,
                       xd_table **out, char **bytes, size_t *nbytes,
                       xd_error *err);

#define XD_TABLE_MAX_ABS 1e6        /* m: beyond any track */
#define XD_TABLE_MIN_DX 1e-6        /* m: the closest two points may be */
#define XD_TABLE_MAX_BYTES (64 << 20) /* a table file's size */
/* Build from arrays in SI (copied). */
int xd_table_create(size_t n, const double *x, const double *z,
                    xd_table **out, xd_error *err);
/* The same, piecewise linear between the points (no overshoot). */
int xd_table_create_linear(size_t n, const double *x, const double *z,
                           xd_table **out, xd_error *err);
void xd_table_destroy(xd_table **t);
void xd_table_eval(const xd_table *t, double x, double *z, double *dz,
                   double *d2z);

#endif
