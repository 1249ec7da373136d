/* crossdyn: what an output file records of its run, so that the run can be
 * checked (--restart), printed (`crossdyn case`) and rebuilt (`crossdyn
 * rerun`) from the file alone: /input/case (the resolved case as INI),
 * /input/case_file (the case file as given), /input/geometry_table and
 * /input/gap_table (the measured tables' bytes, with their SHA-256; the
 * latter B6) and the root attribute
 * `history`, one line per command that wrote or extended the file. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hdf5.h>

#include "core/hash_impl.h"
#include "crossdyn/case.h"
#include "crossdyn/output.h"
#include "io/output_impl.h"

static void utc_now(char *buf, size_t n) {
  time_t now = time(NULL);
  struct tm tm;
  if (now == (time_t)-1 || !gmtime_r(&now, &tm) ||
      strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0)
    snprintf(buf, n, "unknown");
}

/* A scalar variable-length string dataset (is_attr 0) or attribute (1):
 * 1 read, a negative value on failure. *out is malloc'ed. */
static int read_string_obj(hid_t id, int is_attr, char **out) {
  *out = NULL;
  hid_t sp = is_attr ? H5Aget_space(id) : H5Dget_space(id);
  int scalar = sp >= 0 && H5Sget_simple_extent_type(sp) == H5S_SCALAR;
  if (sp >= 0) H5Sclose(sp);
  if (!scalar) return -1; /* one string, not an array of them */
  hid_t ft = is_attr ? H5Aget_type(id) : H5Dget_type(id);
  if (ft < 0) return -1;
  int rc = -1;
  if (H5Tget_class(ft) == H5T_STRING && H5Tis_variable_str(ft) > 0) {
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5T_CSET_UTF8);
    char *v = NULL;
    herr_t r = is_attr ? H5Aread(id, mt, &v) : H5Dread(id, mt, H5S_ALL, H5S_ALL,
                                                       H5P_DEFAULT, &v);
    if (r >= 0 && v) {
      size_t n = strlen(v);
      *out = malloc(n + 1);
      if (*out) memcpy(*out, v, n + 1), rc = 1;
    }
    if (v) H5free_memory(v);
    H5Tclose(mt);
  }
  H5Tclose(ft);
  return rc;
}

static int read_dataset_string(hid_t file, const char *path, char **out) {
  *out = NULL;
  if (H5Lexists(file, "input", H5P_DEFAULT) <= 0) return 0;
  htri_t ex = H5Lexists(file, path, H5P_DEFAULT);
  if (ex <= 0) return 0;
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  if (d < 0) return -1;
  int rc = read_string_obj(d, 0, out);
  H5Dclose(d);
  return rc;
}

static int read_attr_string(hid_t obj, const char *name, char **out) {
  *out = NULL;
  if (H5Aexists(obj, name) <= 0) return 0;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return -1;
  int rc = read_string_obj(a, 1, out);
  H5Aclose(a);
  return rc;
}

/* The last value of /longterm/cycle, or -1 when there is no snapshot. */
static double last_cycle(hid_t file) {
  if (H5Lexists(file, "longterm", H5P_DEFAULT) <= 0 ||
      H5Lexists(file, "/longterm/cycle", H5P_DEFAULT) <= 0)
    return -1.0;
  hid_t d = H5Dopen2(file, "/longterm/cycle", H5P_DEFAULT);
  if (d < 0) return -1.0;
  double v = -1.0;
  hid_t fs = H5Dget_space(d);
  hsize_t n = 0;
  if (fs >= 0 && H5Sget_simple_extent_ndims(fs) == 1 &&
      H5Sget_simple_extent_dims(fs, &n, NULL) >= 0 && n > 0) {
    hsize_t start = n - 1, count = 1;
    hid_t ms = H5Screate_simple(1, &count, NULL);
    if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, NULL, &count, NULL) <
            0 ||
        H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, &v) < 0)
      v = -1.0;
    H5Sclose(ms);
  }
  if (fs >= 0) H5Sclose(fs);
  H5Dclose(d);
  return v;
}

void xd_input_free(xd_input_record *in) {
  if (!in) return;
  free(in->case_text);
  free(in->case_file);
  free(in->table_text);
  free(in->gap_text);
  free(in->history);
  memset(in, 0, sizeof *in);
}

/* /input/NAME, a table file's bytes embedded with their SHA-256 (64 hex
 * digits, checked): *text NULL when the file has none. */
static int read_embedded(hid_t f, const char *path, const char *name,
                         char **text, size_t *len, char sha[65],
                         xd_error *err) {
  char ds[64];
  snprintf(ds, sizeof ds, "/input/%s", name);
  if (read_dataset_string(f, ds, text) < 0)
    return xd_error_set(err, XD_ERR_INPUT, "%s: unreadable %s", path, ds);
  if (!*text) return XD_OK;
  *len = strlen(*text);
  hid_t d = H5Dopen2(f, ds, H5P_DEFAULT);
  char *h = NULL;
  if (d >= 0 && read_attr_string(d, "sha256", &h) > 0)
    snprintf(sha, 65, "%s", h);
  free(h);
  if (d >= 0) H5Dclose(d);
  if (strlen(sha) != 64 || strspn(sha, "0123456789abcdef") != 64)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s has no sha256 attribute of 64 hex digits: "
                        "the file is damaged",
                        path, ds);
  char actual[XD_SHA256_HEX];
  xd_sha256_hex(*text, *len, actual);
  if (strcmp(actual, sha) != 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: %s does not match its sha256 attribute (%s, "
                        "content %s): the file is damaged",
                        path, ds, sha, actual);
  return XD_OK;
}

static int read_record(hid_t f, const char *path, xd_input_record *in,
                       xd_error *err) {
  int r = read_dataset_string(f, "/input/case", &in->case_text);
  if (r <= 0)
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: no /input/case: not a crossdyn output file", path);
  if (read_dataset_string(f, "/input/case_file", &in->case_file) < 0)
    return xd_error_set(err, XD_ERR_INPUT, "%s: unreadable /input", path);
  hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  char *s = NULL;
  if (root >= 0 && read_attr_string(root, "case_name", &s) > 0)
    snprintf(in->case_name, sizeof in->case_name, "%s", s);
  free(s);
  if (root >= 0) read_attr_string(root, "history", &in->history);
  if (root >= 0) H5Gclose(root);
  XD_TRY(read_embedded(f, path, "geometry_table", &in->table_text,
                       &in->table_len, in->table_sha256, err));
  XD_TRY(read_embedded(f, path, "gap_table", &in->gap_text, &in->gap_len,
                       in->gap_sha256, err));
  in->cycles_reached = last_cycle(f);
  if (!isfinite(in->cycles_reached))
    return xd_error_set(err, XD_ERR_INPUT,
                        "%s: the last /longterm/cycle is not finite: the file "
                        "is damaged",
                        path);
  return XD_OK;
}

int xd_input_read(const char *path, xd_input_record *in, xd_error *err) {
  memset(in, 0, sizeof *in);
  in->cycles_reached = -1.0;
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  int rc = XD_OK;
  htri_t is = H5Fis_hdf5(path);
  hid_t f = is > 0 ? H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
  if (f < 0)
    rc = xd_error_set(err, XD_ERR_INPUT,
                      "%s: cannot open as an HDF5 file%s", path,
                      is == 0 ? " (it is not one)" : "");
  else {
    rc = read_record(f, path, in, err);
    H5Fclose(f);
  }
  xd_h5_quiet_end(&q);
  if (rc != XD_OK) xd_input_free(in);
  return rc;
}

/* ---- writing ------------------------------------------------------------ */

static int replace_string(xd_output *o, hid_t g, const char *gpath,
                          const char *name, const char *text,
                          const char *long_name, xd_error *err) {
  xd_h5_ctx c = xd_output_ctx(o, err);
  if (H5Lexists(g, name, H5P_DEFAULT) > 0 && H5Ldelete(g, name, H5P_DEFAULT) < 0)
    return xd_h5_fail(&c, XD_ERR_IO, "replace", gpath, name);
  return xd_h5_dataset_string(&c, g, gpath, name, text, long_name);
}

/* /input/NAME: a table file's bytes, verbatim, with attribute sha256. */
static int write_embedded(xd_output *o, hid_t g, const char *name,
                          const char *text, size_t len, const char *long_name,
                          xd_error *err) {
  xd_h5_ctx c = xd_output_ctx(o, err);
  XD_TRY(replace_string(o, g, "/input", name, text, long_name, err));
  char h[XD_SHA256_HEX], ds[64];
  xd_sha256_hex(text, len, h);
  snprintf(ds, sizeof ds, "/input/%s", name);
  hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
  if (d < 0) return xd_h5_fail(&c, XD_ERR_IO, "open", "/input", name);
  int rc = xd_h5_attr_string(&c, d, ds, "sha256", h);
  H5Dclose(d);
  return rc;
}

int xd_output_write_sources(xd_output *o, const char *case_file,
                            const char *table_text, size_t table_len,
                            const char *gap_text, size_t gap_len,
                            xd_error *err) {
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = xd_output_ctx(o, err);
  int rc = XD_OK;
  hid_t g = xd_h5_group(&c, o->file, "/input");
  if (g < 0) rc = XD_ERR_IO;
  if (rc == XD_OK && case_file)
    rc = replace_string(o, g, "/input", "case_file", case_file,
                        "the case file as given (verbatim)", err);
  if (rc == XD_OK && table_text)
    rc = write_embedded(o, g, "geometry_table", table_text, table_len,
                        "the measured geometry table's content ([geometry] "
                        "table), verbatim",
                        err);
  if (rc == XD_OK && gap_text)
    rc = write_embedded(o, g, "gap_table", gap_text, gap_len,
                        "the measured gap table's content ([track] "
                        "gap_table), verbatim",
                        err);
  if (g >= 0) H5Gclose(g);
  if (rc == XD_OK) rc = xd_output_flush(o, err);
  else o->failed = 1;
  xd_h5_quiet_end(&q);
  return rc;
}

int xd_output_history(xd_output *o, const char *command_line, xd_error *err) {
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = xd_output_ctx(o, err);
  int rc = XD_OK;
  hid_t root = H5Gopen2(o->file, "/", H5P_DEFAULT);
  char *old = NULL;
  if (root < 0) rc = xd_h5_fail(&c, XD_ERR_IO, "open group", "/", NULL);
  if (rc == XD_OK && read_attr_string(root, "history", &old) < 0)
    rc = xd_h5_fail(&c, XD_ERR_IO, "read attribute", "/", "history");
  char utc[32];
  utc_now(utc, sizeof utc);
  const char *cmd = command_line ? command_line : "";
  size_t n = (old ? strlen(old) + 1 : 0) + strlen(utc) + strlen(cmd) + 4;
  char *line = rc == XD_OK ? malloc(n) : NULL;
  if (rc == XD_OK && !line) rc = xd_error_set(err, XD_ERR_NOMEM, "history");
  if (rc == XD_OK) {
    snprintf(line, n, "%s%s%s: %s", old ? old : "", old ? "\n" : "", utc, cmd);
    rc = xd_h5_attr_string(&c, root, "/", "history", line);
  }
  free(line);
  free(old);
  if (root >= 0) H5Gclose(root);
  if (rc == XD_OK) rc = xd_output_flush(o, err);
  else o->failed = 1;
  xd_h5_quiet_end(&q);
  return rc;
}

/* xd_params_visit into /input/parameters (the same as xd_output_create). */
typedef struct {
  xd_output *o;
  xd_error *err;
  int rc;
} pv_ctx;

static void put_param(void *data, const char *section, const char *key,
                      int is_number, double value, const char *text,
                      const char *units) {
  pv_ctx *pv = data;
  if (pv->rc != XD_OK) return;
  xd_h5_ctx c = xd_output_ctx(pv->o, pv->err);
  char gpath[512], long_name[512];
  snprintf(gpath, sizeof gpath, "/input/parameters/%s", section);
  snprintf(long_name, sizeof long_name, "resolved parameter %s.%s (SI)",
           section, key);
  hid_t g = xd_h5_group(&c, pv->o->file, gpath);
  if (g < 0) {
    pv->rc = XD_ERR_IO;
    return;
  }
  if (H5Lexists(g, key, H5P_DEFAULT) > 0) H5Ldelete(g, key, H5P_DEFAULT);
  if (is_number && !isfinite(value)) /* a key left to "auto" */
    pv->rc = xd_h5_dataset_string(&c, g, gpath, key, "auto", long_name);
  else
    pv->rc = is_number ? xd_h5_dataset_scalar(&c, g, gpath, key, value,
                                              units ? units : "", long_name)
                       : xd_h5_dataset_string(&c, g, gpath, key, text,
                                              long_name);
  H5Gclose(g);
}

int xd_output_write_params(xd_output *o, const xd_params *params,
                           xd_error *err) {
  pv_ctx pv = {o, err, XD_OK};
  xd_params_visit(params, put_param, &pv);
  return pv.rc;
}

int xd_output_update_case(xd_output *o, const char *case_text,
                          const xd_params *params, xd_error *err) {
  xd_h5_quiet q;
  xd_h5_quiet_begin(&q);
  xd_h5_ctx c = xd_output_ctx(o, err);
  int rc = XD_OK;
  hid_t g = xd_h5_group(&c, o->file, "/input");
  if (g < 0) rc = XD_ERR_IO;
  if (rc == XD_OK)
    rc = replace_string(o, g, "/input", "case", case_text,
                        "the resolved case: every key with its value as "
                        "given or its default (INI)",
                        err);
  if (g >= 0) H5Gclose(g);
  if (rc == XD_OK) rc = xd_output_write_params(o, params, err);
  if (rc == XD_OK) rc = xd_output_flush(o, err);
  else o->failed = 1;
  xd_h5_quiet_end(&q);
  return rc;
}
