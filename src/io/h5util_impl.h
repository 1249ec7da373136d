/* crossdyn: small HDF5 helpers for io/output (private).
 *
 * Every helper takes an xd_h5_ctx (the file name for messages and the error
 * context), closes every handle it opens on every path, and on failure writes
 * a sentence naming the file, the object and HDF5's innermost reason. The
 * caller silences HDF5's automatic error printing with xd_h5_quiet_begin/end
 * around its calls. */
#ifndef CROSSDYN_IO_H5UTIL_IMPL_H
#define CROSSDYN_IO_H5UTIL_IMPL_H

#include <stddef.h>

#include <hdf5.h>

#include "crossdyn/error.h"

typedef struct {
  const char *file; /* file name, for messages */
  xd_error *err;
} xd_h5_ctx;

/* The automatic error handler saved by xd_h5_quiet_begin. */
typedef struct {
  H5E_auto2_t func;
  void *data;
  int saved;
} xd_h5_quiet;

/* Turn HDF5's automatic error printing off; xd_h5_quiet_end restores it. */
void xd_h5_quiet_begin(xd_h5_quiet *q);
void xd_h5_quiet_end(const xd_h5_quiet *q);

/* Record a failure "cannot <what> '<loc>/<name>' in <file>: <reason>";
 * call it right after the failing HDF5 call (it reads the error stack).
 * name may be NULL; loc and name both NULL: "cannot <what> '<file>'".
 * Returns code. */
int xd_h5_fail(const xd_h5_ctx *c, int code, const char *what, const char *loc,
               const char *name);

/* H5Fcreate of a claimed PATH.partial (core/partial_impl.h), truncated,
 * with HDF5's own file locking off on a copy of fapl (H5P_DEFAULT: the
 * default list): the claim's flock is the file's lock, and HDF5's on a
 * second descriptor would exclude it. Negative on failure ("cannot create
 * the file"). */
hid_t xd_h5_create_partial(const xd_h5_ctx *c, const char *partial,
                           hid_t fcpl, hid_t fapl);

/* "<loc>/<name>" into buf (loc "/" or "" gives "/<name>"). */
void xd_h5_join(char *buf, size_t n, const char *loc, const char *name);

/* Scalar attributes on obj (path obj_path, for messages); an existing
 * attribute of that name is replaced. Strings are variable-length UTF-8. */
int xd_h5_attr_string(const xd_h5_ctx *c, hid_t obj, const char *obj_path,
                      const char *name, const char *value);
/* The reader of one: a scalar (one-element) string attribute, fixed or
 * variable length, into buf (at most n - 1 bytes, terminated). 1 read, 0
 * absent, -1 not one string (another type, or an array of strings, which
 * would not fit one pointer or one string's size). */
int xd_h5_read_attr_string(hid_t obj, const char *name, char *buf, size_t n);
int xd_h5_attr_double(const xd_h5_ctx *c, hid_t obj, const char *obj_path,
                      const char *name, double value);
int xd_h5_attr_int64(const xd_h5_ctx *c, hid_t obj, const char *obj_path,
                     const char *name, long long value);
/* The two attributes every numeric dataset carries: units and long_name.
 * units NULL or "" is a dimensionless number, written as CF's "1";
 * XD_H5_TEXT (text, which has no unit) writes long_name only: CF gives a
 * string variable no units attribute. */
#define XD_H5_TEXT ((const char *)xd_h5_text_units)
extern const char xd_h5_text_units[];
int xd_h5_attr_units(const xd_h5_ctx *c, hid_t obj, const char *obj_path,
                     const char *units, const char *long_name);

/* CF cell_methods of the extrema over a pass's time: "t: maximum" for
 * support_load_max, deflection_max, support_load_prev, load_history_max,
 * contact_force_max, "t: minimum" for deflection_min (by the dataset's
 * name, in /pass and /longterm alike); NULL for any other name.
 * xd_h5_attr_cell_methods writes it on ds when there is one. */
const char *xd_h5_cell_methods_of(const char *name);
int xd_h5_attr_cell_methods(const xd_h5_ctx *c, hid_t ds, const char *path,
                            const char *name);

/* CF featureType as an attribute of obj (a group or the root):
 * "timeSeries" (probes: time histories at fixed x), "trajectory" (records
 * and wheel trajectories: one moving wheel's path). */
int xd_h5_attr_feature_type(const xd_h5_ctx *c, hid_t obj,
                            const char *obj_path, const char *type);

/* The CF root attributes: Conventions ("CF-1.8"), title, source (program,
 * version, commit) and, when the file has none yet, history ("UTC: command
 * line"; a command that extends a file appends its own line). */
int xd_h5_attr_cf(const xd_h5_ctx *c, hid_t root, const char *title,
                  const char *command_line);

/* Open the group at path, creating it (and missing parents) when absent.
 * Returns the group id (caller closes) or a negative value with err set. */
hid_t xd_h5_group(const xd_h5_ctx *c, hid_t file, const char *path);

/* Scalar datasets loc/name with units and long_name. */
int xd_h5_dataset_string(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                         const char *name, const char *text,
                         const char *long_name);
int xd_h5_dataset_scalar(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                         const char *name, double value, const char *units,
                         const char *long_name);
/* A count: a 64-bit integer with units "1". */
int xd_h5_dataset_int64(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                        const char *name, long long value,
                        const char *long_name);

/* One 1-D double variable with its attributes. */
typedef struct {
  const char *name;
  const double *values; /* n values (may be NULL when n == 0) */
  const char *units;
  const char *long_name;
  int fill; /* non-finite values are written as XD_FILL_VALUE (an envelope
             * of a node never reached); 0: a non-finite value is an error */
} xd_h5_var;

/* The fill value of datasets with missing values (netCDF's default for
 * doubles), also in their _FillValue attribute (docs/output.md). No other
 * value in an output is ever NaN or inf. */
#define XD_FILL_VALUE 9.9692099683868690e+36

/* n values to write: values itself, or a copy with the non-finite ones
 * replaced by XD_FILL_VALUE when fill is set (*filled = 1; free *buf).
 * XD_ERR_SOLVER naming path and the index when a value is not finite and
 * fill is not set. */
int xd_h5_finite(const xd_h5_ctx *c, const char *path, const double *values,
                 size_t n, int fill, const double **out, double **buf,
                 int *filled);
/* The _FillValue attribute (XD_FILL_VALUE) on ds. */
int xd_h5_attr_fill(const xd_h5_ctx *c, hid_t ds, const char *ds_path);

/* Create and write loc/name (n values). extendible != 0: maxdims unlimited,
 * chunked (chunk max(1, min(n, 4096))), shuffle + deflate; otherwise a
 * fixed-size contiguous dataset. Returns the open dataset (caller closes)
 * or a negative value with err set. */
hid_t xd_h5_dataset_1d(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                       const xd_h5_var *v, size_t n, int extendible);

/* Create and write loc/name, n0 x n1 values (row-major), over the dimension
 * scales scale0 and scale1; compress != 0: chunks of whole rows (about
 * 256 KiB), shuffle + deflate 4. XD_OK or an error set in c->err. */
int xd_h5_dataset_2d(const xd_h5_ctx *c, hid_t loc, const char *loc_path,
                     const xd_h5_var *v, size_t n0, size_t n1, int compress,
                     hid_t scale0, hid_t scale1);

/* The extents of dataset ds into dims[0..rank-1]: 0, or -1 when ds is not
 * of that rank (a file made elsewhere). */
int xd_h5_dims(hid_t ds, int rank, hsize_t *dims);

/* Make ds a dimension scale called name. */
int xd_h5_set_scale(const xd_h5_ctx *c, hid_t ds, const char *ds_path,
                    const char *name);
/* Attach scale to dimension 0 of ds. */
int xd_h5_attach(const xd_h5_ctx *c, hid_t ds, const char *ds_path,
                 hid_t scale);

/* Checks before a file is trusted (h5check.c); XD_ERR_INPUT naming c->file
 * and the dataset. xd_h5_check_numbers: loc/dpath exists, is numeric, of
 * rank `rank` (-1: any), with at least `rows` rows (0: any, and all are
 * checked; else the first `rows` are) and, for rank 2, ncols columns (0:
 * any); every value checked is finite (or XD_FILL_VALUE where the dataset's
 * _FillValue says so) and within [lo, hi]. xd_h5_check_tree: every dataset
 * of the file outside the group `skip` (a name without the leading '/', or
 * NULL) reads back, numbers finite as above, strings decodable. */
int xd_h5_check_numbers(const xd_h5_ctx *c, hid_t loc, const char *dpath,
                        int rank, hsize_t rows, hsize_t ncols, double lo,
                        double hi);
int xd_h5_check_tree(const xd_h5_ctx *c, hid_t file, const char *skip);

#endif
