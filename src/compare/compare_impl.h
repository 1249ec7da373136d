/* crossdyn compare (private): the files as read and the comparison. */
#ifndef CROSSDYN_COMPARE_IMPL_H
#define CROSSDYN_COMPARE_IMPL_H

#include <stddef.h>

#include "crossdyn/compare.h"
#include "crossdyn/params.h"

/* What a quantity is compared over. */
enum { XD_CMP_AXIS_T, XD_CMP_AXIS_X, XD_CMP_AXIS_PROBE };

/* A quantity a file can hold: its name (CSV column, /pass dataset or
 * /pass/probes dataset), SI unit, axis. */
typedef struct {
  const char *name, *si;
  int axis;
  const char *long_name;
} xd_cmp_quantity;

enum { XD_CMP_Q_X_CONTACT = 0, XD_CMP_Q_CONTACT_FORCE = 1 };
extern const xd_cmp_quantity xd_cmp_quantities[];
extern const size_t xd_cmp_n_quantities;

/* One series of a file: quantity q (at probe position pos, else NaN),
 * values over the file's t (axis T and probes) or x (axis X). */
typedef struct {
  size_t q;
  double pos;
  double *v;
} xd_cmp_series;

typedef struct {
  char path[XD_PATH_MAX];
  char case_name[XD_NAME_MAX];
  size_t n_t, n_x;
  double *t, *x;            /* NULL when absent */
  xd_cmp_series *s;
  size_t n_s, cap_s;
  double x_start, x_end;    /* [vehicle] of a crossdyn file, else NaN */
} xd_cmp_file;

/* Read a crossdyn HDF5 file or (need_h5 0) a CSV table (docs/compare.md)
 * in SI; what is labelled "REF" or "OTHER" in messages. */
int xd_cmp_file_read(const char *path, int need_h5, const char *what,
                     xd_cmp_file *f, xd_error *err);
void xd_cmp_file_free(xd_cmp_file *f);
/* Add a series (takes v); XD_ERR_INPUT when f has it already. */
int xd_cmp_file_add(xd_cmp_file *f, size_t q, double pos, double *v,
                    const char *where, xd_error *err);
/* The series of quantity q at pos (NaN: not a probe), or NULL. */
const xd_cmp_series *xd_cmp_file_find(const xd_cmp_file *f, size_t q,
                                      double pos);
/* "z@15m" for a probe, the quantity's name otherwise. */
void xd_cmp_series_name(size_t q, double pos, char *buf, size_t n);

typedef struct {
  char key[96];
  size_t row, norm;
  double value;
} xd_cmp_tolerance;

struct xd_compare {
  xd_cmp_file ref, oth;
  xd_compare_options opt;
  double win_lo, win_hi;   /* the envelope window used (m) */
  xd_compare_row *rows;
  double **bufs;           /* each row's a, ref, other (3 n) */
  size_t n_rows, cap_rows;
  char *notes;
  size_t notes_len;
  xd_cmp_tolerance *tol;
  size_t n_tol;
};

/* The norms by index, for tolerances, the table and the files. */
enum { XD_CMP_N_NORMS = 8 };
extern const char *const xd_cmp_norm_names[XD_CMP_N_NORMS];
/* The value of norm k of a row (|peak error|, |peak_pos|, |lag| for the
 * signed ones) and its unit ("" for relative ones). */
double xd_cmp_norm_value(const xd_compare_row *r, size_t k);
const char *xd_cmp_norm_unit(const xd_compare_row *r, size_t k);

#endif
