/* crossdyn compare: the quantities a file can hold and the file as read
 * (a crossdyn HDF5 file or a CSV table, docs/compare.md). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "compare/compare_impl.h"
#include "io/h5util_impl.h"

const xd_cmp_quantity xd_cmp_quantities[] = {
    {"x_contact", "m", XD_CMP_AXIS_T, "contact point x_c"},
    {"contact_force", "N", XD_CMP_AXIS_T, "contact force F_C"},
    {"wheel_displacement", "m", XD_CMP_AXIS_T, "wheel displacement z_U"},
    {"rail_displacement", "m", XD_CMP_AXIS_T,
     "rail displacement at the contact z_T(x_c)"},
    {"support_load_max", "N/m", XD_CMP_AXIS_X,
     "support-load envelope max_t (k z + eta z_t)"},
    {"deflection_max", "m", XD_CMP_AXIS_X, "deflection envelope max_t z"},
    {"deflection_min", "m", XD_CMP_AXIS_X, "deflection envelope min_t z"},
    {"z", "m", XD_CMP_AXIS_PROBE, "rail deflection at a probe"},
    {"z_t", "m/s", XD_CMP_AXIS_PROBE, "rail deflection rate at a probe"},
    {"support_load", "N/m", XD_CMP_AXIS_PROBE, "support load at a probe"},
};
const size_t xd_cmp_n_quantities =
    sizeof xd_cmp_quantities / sizeof xd_cmp_quantities[0];

/* Two probe positions are the same within 1 um. */
static int same_pos(double a, double b) {
  return (isnan(a) && isnan(b)) || fabs(a - b) <= 1e-6;
}

void xd_cmp_series_name(size_t q, double pos, char *buf, size_t n) {
  if (isnan(pos))
    snprintf(buf, n, "%s", xd_cmp_quantities[q].name);
  else
    snprintf(buf, n, "%s@%.9gm", xd_cmp_quantities[q].name, pos);
}

const xd_cmp_series *xd_cmp_file_find(const xd_cmp_file *f, size_t q,
                                      double pos) {
  for (size_t i = 0; i < f->n_s; ++i)
    if (f->s[i].q == q && same_pos(f->s[i].pos, pos)) return &f->s[i];
  return NULL;
}

int xd_cmp_file_add(xd_cmp_file *f, size_t q, double pos, double *v,
                    const char *where, xd_error *err) {
  if (xd_cmp_file_find(f, q, pos)) {
    char name[96];
    xd_cmp_series_name(q, pos, name, sizeof name);
    free(v);
    return xd_error_set(err, XD_ERR_INPUT, "%s: %s %s is given twice", f->path,
                        where, name);
  }
  if (f->n_s == f->cap_s) {
    size_t cap = f->cap_s ? 2 * f->cap_s : 16;
    xd_cmp_series *s = realloc(f->s, cap * sizeof *s);
    if (!s) {
      free(v);
      return xd_error_set(err, XD_ERR_NOMEM, "out of memory (compare)");
    }
    f->s = s, f->cap_s = cap;
  }
  f->s[f->n_s++] = (xd_cmp_series){q, pos, v};
  return XD_OK;
}

void xd_cmp_file_free(xd_cmp_file *f) {
  for (size_t i = 0; i < f->n_s; ++i) free(f->s[i].v);
  free(f->s);
  free(f->t);
  free(f->x);
  memset(f, 0, sizeof *f);
}

int xd_cmp_read_h5(const char *path, xd_cmp_file *f, xd_error *err);
int xd_cmp_read_csv(const char *path, xd_cmp_file *f, xd_error *err);

int xd_cmp_file_read(const char *path, int need_h5, const char *what,
                     xd_cmp_file *f, xd_error *err) {
  memset(f, 0, sizeof *f);
  f->x_start = f->x_end = NAN;
  snprintf(f->path, sizeof f->path, "%s", path);
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return xd_error_set(err, XD_ERR_INPUT, "%s: cannot read (%s)", path,
                        strerror(errno));
  fclose(fp);
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  int is_h5 = H5Fis_hdf5(path) > 0;
  xd_h5_quiet_end(&q);
  if (need_h5 && !is_h5)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: not an HDF5 file; %s must be a crossdyn output "
                        "(docs/output.md)",
                        path, what);
  int rc = is_h5 ? xd_cmp_read_h5(path, f, err) : xd_cmp_read_csv(path, f, err);
  if (rc != XD_OK) xd_cmp_file_free(f);
  return rc;
}
