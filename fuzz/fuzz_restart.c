/* crossdyn fuzz target: the readers of an output file, the long-term
 * restart (xd_output_open_restart, src/io/longterm_io.c), a snapshot
 * (xd_output_read_snapshot, same file) and the run's record (xd_input_read,
 * src/io/input_io.c: what --restart checks the case against and `crossdyn
 * case`/`rerun` read); layout docs/output.md, docs/fuzzing.md.
 *
 * Structure-aware: the fuzz bytes are never given to libhdf5 as a file
 * (libhdf5's own parser is not ours and does not survive garbage). They
 * decide the structure of a small, well-formed HDF5 file that this target
 * writes with the HDF5 API into a per-process temporary file: for /mesh/x,
 * every /longterm dataset and every /longterm/jumps dataset its presence,
 * type, rank (0-32), extents (mismatched row and column counts included),
 * chunking, and values (NaN, +-inf, +-1e300, 9.3e18, raw bytes); whether
 * /longterm, /longterm/jumps and /input are groups; /input/case, case_file,
 * geometry_table, its sha256 attribute and the root attributes case_name
 * and history as crossdyn writes them (a scalar variable-length string) or
 * absent, empty, long, fixed-length, an array, an integer, a group, or
 * text from the input. An input that runs out reads as zero bytes, which
 * pick the well-formed choice everywhere: the empty input is a complete
 * file with one snapshot (fuzz/make_restart_seeds.py writes the seeds).
 *
 * The target calls xd_input_read, xd_output_read_snapshot (for a cycle
 * the input picks), then xd_output_open_restart, and aborts when
 *   - a failure is not negative (xd_input_read: not XD_ERR_INPUT or
 *     XD_ERR_NOMEM), err.code differs, err.msg is empty or spans several
 *     lines, or a handle, string or state array is left;
 *   - xd_input_read accepts a record without case text, with a fixed-size
 *     string not terminated, a wrong table_len or a non-finite
 *     cycles_reached;
 *   - xd_output_read_snapshot gives a non-finite cycle, stiffness or
 *     settlement;
 *   - the restart accepts a non-finite state (history, q_last, q_prev,
 *     cycle, N_prev, dN), n_nodes differs from /mesh/x, or the file after
 *     xd_output_close does not hold exactly the restart's rows (the reader
 *     cuts what was written after the last complete snapshot);
 *   - any HDF5 object is still open after either reader.
 *
 * HDF5's writes into the readers' memory are checked (xd_fuzz_h5.c).
 *
 * The restart reader is called in one place, open_restart(). */
#include <hdf5.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/hash_impl.h"
#include "crossdyn/output.h"
#include "xd_fuzz.h"
#include "xd_fuzz_h5.h"

extern const char xd_default_case_text[]; /* cases/paper-consistent.ini */

#define TARGET "fuzz_restart"

static void fail(const char *tag, const char *what, const char *detail) {
  xd_fuzz_fail(TARGET, tag, what, detail);
}

/* ---- writing the file ---------------------------------------------------- */

typedef enum {
  SH_GOOD,   /* the layout of docs/output.md */
  SH_ABSENT, /* no such object */
  SH_RANK,   /* any rank 0..H5S_MAX_RANK, small extents */
  SH_ROWS,   /* the right rank, another row count */
  SH_COLS,   /* rank 2, another column count */
  SH_FIXED,  /* not chunked, not extendible */
  SH_INT,    /* 32-bit integers */
  SH_STRING, /* fixed-length strings: not convertible to double */
  SH_GROUP,  /* a group of that name */
  SH_N
} shape;

static shape take_shape(xd_fuzz_bytes *b) {
  unsigned v = xd_fuzz_take(b);
  return v < 128 ? SH_GOOD : (shape)(1 + (v - 128) % (SH_N - 1));
}

/* The value at element i of a dataset: plausible, or a special one. */
typedef struct {
  int kind;  /* 0 plausible everywhere, 1 one special element, 2 all */
  int which; /* special value */
  size_t at; /* its element (kind 1) */
  double raw;
} values;

static values take_values(xd_fuzz_bytes *b) {
  values v = {0, 0, 0, 0.0};
  unsigned k = xd_fuzz_take(b);
  if (k < 160) return v;
  v.kind = k < 224 ? 1 : 2;
  v.which = (int)(xd_fuzz_take(b) % 8);
  v.at = xd_fuzz_take(b);
  if (v.which == 7) {
    uint64_t u = 0;
    for (int i = 0; i < 8; ++i)
      u = u << 8 | xd_fuzz_take(b);
    memcpy(&v.raw, &u, sizeof u);
  }
  return v;
}

static double special(const values *v) {
  switch (v->which) {
  case 0:
    return NAN;
  case 1:
    return INFINITY;
  case 2:
    return -INFINITY;
  case 3:
    return 1e300;
  case 4:
    return -1e300;
  case 5:
    return 9.3e18; /* beyond LONG_MAX */
  case 6:
    return -1.0;
  default:
    return v->raw;
  }
}

typedef double (*plausible_fn)(size_t row, size_t col);

static double v_mesh(size_t row, size_t col) {
  (void)col;
  return 0.01 * (double)row;
}
static double v_cycle(size_t row, size_t col) {
  (void)col;
  return pow(10.0, (double)row);
}
static double v_count(size_t row, size_t col) {
  (void)col;
  return (double)(row + 1);
}
static double v_zero(size_t row, size_t col) {
  (void)row, (void)col;
  return 0.0;
}
static double v_field(size_t row, size_t col) {
  return 1e-3 * (double)(row + 1) + 1e-4 * (double)col;
}

/* Limits that keep a long run away from findings already reported
 * (XD_FUZZ_KNOWN, xd_fuzz.h): LIM_RANK1 writes rank <= 1 for shapes SH_RANK
 * and SH_COLS (tag "rank"), LIM_PLAUSIBLE only plausible values (tag "cast").
 */
enum { LIM_RANK1 = 1, LIM_PLAUSIBLE = 2 };

static int limits(int rank_limited, int value_limited) {
  return (rank_limited && xd_fuzz_known("rank") ? LIM_RANK1 : 0) |
         (value_limited && xd_fuzz_known("cast") ? LIM_PLAUSIBLE : 0);
}

/* Write loc/name: rank 1 (ncols 0) or 2, rows x ncols as shape sh says. */
static void write_dataset(hid_t loc, const char *name, shape sh, size_t rows,
                          size_t ncols, plausible_fn fn, xd_fuzz_bytes *b,
                          int lim) {
  if (sh == SH_ABSENT) return;
  if (sh == SH_GROUP) {
    hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g >= 0) H5Gclose(g);
    return;
  }
  int rank = ncols ? 2 : 1;
  hsize_t dims[H5S_MAX_RANK], maxd[H5S_MAX_RANK], chunk[H5S_MAX_RANK];
  dims[0] = rows, dims[1] = ncols;
  if (sh == SH_ROWS) dims[0] = xd_fuzz_take(b) % 6;
  if (sh == SH_COLS) dims[1] = xd_fuzz_take(b) % 10;
  if (sh == SH_COLS && !(lim & LIM_RANK1)) rank = 2;
  if (sh == SH_RANK) {
    rank = (int)(xd_fuzz_take(b) % (lim & LIM_RANK1 ? 2 : H5S_MAX_RANK + 1));
    for (int i = 0; i < rank; ++i)
      dims[i] = i < 2 ? xd_fuzz_take(b) % 4 : 1;
  }
  size_t count = 1;
  for (int i = 0; i < rank; ++i) {
    count *= (size_t)dims[i];
    maxd[i] = sh == SH_FIXED ? dims[i] : H5S_UNLIMITED;
    chunk[i] = dims[i] ? dims[i] : 1;
  }
  values v = take_values(b);
  if (lim & LIM_PLAUSIBLE) v.kind = 0;
  hid_t sp = rank ? H5Screate_simple(rank, dims, maxd) : H5Screate(H5S_SCALAR);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (rank && sh != SH_FIXED) H5Pset_chunk(dcpl, rank, chunk);
  hid_t type = H5T_NATIVE_DOUBLE;
  if (sh == SH_INT) type = H5Tcopy(H5T_NATIVE_INT);
  if (sh == SH_STRING) type = H5Tcopy(H5T_C_S1), H5Tset_size(type, 8);
  hid_t ds = H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  double *buf = calloc(count ? count : 1, 8);
  if (ds >= 0 && buf && count) {
    size_t cols = rank >= 2 ? (size_t)dims[1] : 1;
    for (size_t i = 0; i < count; ++i) {
      double x = fn(cols ? i / cols : i, cols ? i % cols : 0);
      if (v.kind == 2 || (v.kind == 1 && i == v.at % count)) x = special(&v);
      if (sh == SH_INT) {
        int k = isfinite(x) && fabs(x) < 2e9 ? (int)x : -1;
        memcpy((char *)buf + 4 * i, &k, 4);
      } else if (sh == SH_STRING) {
        memcpy((char *)buf + 8 * i, "1.5e3\0\0\0", 8);
      } else {
        buf[i] = x;
      }
    }
    H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  }
  free(buf);
  if (ds >= 0) H5Dclose(ds);
  if (type != H5T_NATIVE_DOUBLE) H5Tclose(type);
  H5Pclose(dcpl);
  H5Sclose(sp);
}

/* ---- /input and the root attributes (src/io/input_io.c) ----------------- */

static const char default_table[] = "# units: m mm\n0 0\n1 -0.5\n2 -1.5\n3 0\n";

/* /input/case, /input/case_file, /input/geometry_table with its sha256,
 * the root attributes case_name and history. */
static void write_input(hid_t f, xd_fuzz_bytes *b) {
  unsigned v = xd_fuzz_take(b);
  if (v >= 240) write_dataset(f, "input", SH_GOOD, 1, 0, v_zero, b, 0);
  if (v < 224) {
    hid_t in = H5Gcreate2(f, "input", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    xd_fuzz_write_text(in, "case", 0, xd_fuzz_take_str_kind(b),
                       xd_default_case_text, b, NULL);
    xd_fuzz_write_text(in, "case_file", 0, xd_fuzz_take_str_kind(b),
                       xd_default_case_text, b, NULL);
    char *table = NULL;
    xd_fuzz_write_text(in, "geometry_table", 0, xd_fuzz_take_str_kind(b),
                       default_table, b, &table);
    hid_t d = H5Dopen2(in, "geometry_table", H5P_DEFAULT);
    if (d >= 0) { /* its hash, or something else */
      char h[XD_SHA256_HEX];
      xd_sha256_hex(table ? table : "", table ? strlen(table) : 0, h);
      xd_fuzz_write_text(d, "sha256", 1, xd_fuzz_take_str_kind(b), h, b, NULL);
      H5Dclose(d);
    }
    free(table);
    H5Gclose(in);
  }
  xd_fuzz_write_text(f, "case_name", 1, xd_fuzz_take_str_kind(b),
                     "paper-consistent", b, NULL);
  xd_fuzz_write_text(f, "history", 1, xd_fuzz_take_str_kind(b),
                     "2026-01-01T00:00:00Z: crossdyn run", b, NULL);
}

/* /longterm datasets in the writer's order (src/io/longterm_io.c). */
static const char *const fields[] = {
    "settlement",       "plastic_settlement", "viscoplastic_settlement",
    "curvature",        "stiffness",          "load_history_max",
    "support_load_max", "geometry_error",     "wheel_trajectory",
    "support_load_prev"};
static const char *const scalars[] = {
    "tonnage",           "passes",     "rejected",  "jumps_logged",
    "contact_force_max", "cycle_prev", "next_jump", "cycle"};
static const char *const jumpvars[] = {
    "jump_cycle",    "dN",    "accepted", "predicted_change",
    "actual_change", "error", "jump"};
#define COUNT(a) (sizeof a / sizeof a[0])

/* A group (returned), or instead of it nothing or a dataset (-1). */
static hid_t make_group(hid_t loc, const char *name, xd_fuzz_bytes *b) {
  unsigned v = xd_fuzz_take(b);
  if (v < 224)
    return H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (v >= 240) write_dataset(loc, name, SH_GOOD, 1, 0, v_zero, b, 0);
  return -1;
}

/* What the file was made with, for the checks after the reader. */
typedef struct {
  size_t n_nodes; /* /mesh/x length when it is rank 1, else 0 */
  size_t nodes;   /* what the case would give (the fields' columns) */
  double wanted;  /* the cycle asked of xd_output_read_snapshot */
} made;

static int write_file(const char *path, const uint8_t *data, size_t size,
                      made *m) {
  xd_fuzz_bytes b = {data, size};
  size_t n_nodes = 1 + xd_fuzz_take(&b) % 8, n_rows = 1 + xd_fuzz_take(&b) % 4,
         n_jumps = xd_fuzz_take(&b) % 4;
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) return -1;
  hid_t mesh = H5Gcreate2(f, "mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  shape sh = take_shape(&b);
  /* /mesh/x is rank 1 and fixed in the writer */
  write_dataset(mesh, "x", sh == SH_GOOD ? SH_FIXED : sh, n_nodes, 0, v_mesh,
                &b, limits(1, 0));
  m->n_nodes = sh == SH_GOOD ? n_nodes : 0;
  m->nodes = n_nodes;
  H5Gclose(mesh);

  hid_t lt = make_group(f, "longterm", &b);
  if (lt >= 0) {
    for (size_t i = 0; i < COUNT(fields); ++i)
      write_dataset(lt, fields[i], take_shape(&b), n_rows, n_nodes, v_field, &b,
                    0);
    static const plausible_fn sfn[] = {v_field, v_count, v_zero,  v_zero,
                                       v_count, v_cycle, v_count, v_cycle};
    for (size_t i = 0; i < COUNT(scalars); ++i)
      write_dataset(lt, scalars[i], take_shape(&b), n_rows, 0, sfn[i], &b,
                    limits(i == COUNT(scalars) - 1, i >= 1 && i <= 3));
    hid_t j = make_group(lt, "jumps", &b);
    if (j >= 0) {
      for (size_t i = 0; i < COUNT(jumpvars); ++i)
        write_dataset(j, jumpvars[i], take_shape(&b), n_jumps, 0, v_count, &b,
                      0);
      H5Gclose(j);
    }
    H5Gclose(lt);
  }

  write_input(f, &b);
  static const double wanted[] = {INFINITY, 0.0, 1.0, 10.0, 1e3, -1.0, NAN};
  m->wanted = wanted[xd_fuzz_take(&b) % 7];
  return H5Fclose(f) < 0 ? -1 : 0;
}

/* ---- the checks ---------------------------------------------------------- */

static void check_finite(const char *what, const double *a, size_t n) {
  if (!a) fail(NULL, "state array missing", what);
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(a[i])) {
      char d[96];
      snprintf(d, sizeof d, "%s[%zu] = %g", what, i, a[i]);
      fail("nonfinite", "accepted a non-finite restart state", d);
    }
}

/* Rows of loc/name (its first extent), or -1. */
static long rows_of(hid_t loc, const char *name) {
  hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
  if (ds < 0) return -1;
  hid_t sp = H5Dget_space(ds);
  hsize_t d[H5S_MAX_RANK];
  int rank = H5Sget_simple_extent_dims(sp, d, NULL);
  H5Sclose(sp);
  H5Dclose(ds);
  return rank >= 1 ? (long)d[0] : -1;
}

/* The file as the reader left it: every /longterm dataset holds the rows up
 * to the last complete snapshot, the jump log the restart's jumps. */
static void check_cut(const char *path, const xd_longterm_restart *r) {
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) fail(NULL, "the restarted file does not open", path);
  long n = rows_of(f, "/longterm/cycle");
  char d[160];
  for (size_t i = 0; i < COUNT(fields) + COUNT(scalars); ++i) {
    const char *name =
        i < COUNT(fields) ? fields[i] : scalars[i - COUNT(fields)];
    char p[96];
    snprintf(p, sizeof p, "/longterm/%s", name);
    long k = rows_of(f, p);
    if (k != n) {
      snprintf(d, sizeof d, "%s has %ld rows, /longterm/cycle %ld", p, k, n);
      fail("cut", "restart did not cut the file to the last snapshot", d);
    }
  }
  if (H5Lexists(f, "/longterm/jumps", H5P_DEFAULT) > 0)
    for (size_t i = 0; i < COUNT(jumpvars); ++i) {
      char p[96];
      snprintf(p, sizeof p, "/longterm/jumps/%s", jumpvars[i]);
      long k = rows_of(f, p);
      if (k >= 0 && k != r->jumps) {
        snprintf(d, sizeof d, "%s has %ld rows, the restart %ld jumps", p, k,
                 r->jumps);
        fail("cut", "restart did not cut the jump log", d);
      }
    }
  H5Fclose(f);
}

/* xd_input_read (the record a --restart checks its case against, and
 * `crossdyn case`/`rerun` print and rebuild from) on the same file. */
static void check_input_read(const char *path) {
  xd_input_record in;
  xd_error err;
  xd_error_clear(&err);
  memset(&in, 0xa5, sizeof in); /* the reader must set every member */
  int rc = xd_input_read(path, &in, &err);
  xd_fuzz_trace("input_read", rc, err.msg);
  if (rc != XD_OK) {
    xd_fuzz_check_failure(TARGET, "xd_input_read", rc, &err, 1);
    if (in.case_text || in.case_file || in.table_text || in.history)
      fail(NULL, "failed xd_input_read left strings", NULL);
  } else {
    if (!in.case_text)
      fail(NULL, "xd_input_read: XD_OK without case_text", NULL);
    if (!memchr(in.case_name, '\0', sizeof in.case_name) ||
        !memchr(in.table_sha256, '\0', sizeof in.table_sha256))
      fail(NULL, "xd_input_read: a fixed-size string is not terminated", NULL);
    if (in.table_text && in.table_len != strlen(in.table_text))
      fail(NULL, "xd_input_read: table_len is not the table's length", NULL);
    if (!isfinite(in.cycles_reached)) {
      char d[64];
      snprintf(d, sizeof d, "cycles_reached = %g", in.cycles_reached);
      fail("nonfinite", "xd_input_read accepted a non-finite cycle", d);
    }
  }
  xd_input_free(&in);
  if (in.case_text || in.case_file || in.table_text || in.history)
    fail(NULL, "xd_input_free left pointers", NULL);
  xd_fuzz_h5_check_closed(TARGET, "after xd_input_read");
}

/* xd_output_read_snapshot (`crossdyn sensor --cycle`: a lifecycle's bed
 * and settlement at the snapshot nearest a cycle) on the same file. */
static void check_read_snapshot(const char *path, const made *m) {
  double *k = calloc(m->nodes, sizeof *k), *s = calloc(m->nodes, sizeof *s);
  if (!k || !s) {
    free(k), free(s);
    return;
  }
  double cycle = NAN;
  xd_error err;
  xd_error_clear(&err);
  int rc =
      xd_output_read_snapshot(path, m->wanted, m->nodes, &cycle, k, s, &err);
  xd_fuzz_trace("read_snapshot", rc, err.msg);
  if (rc != XD_OK) {
    xd_fuzz_check_failure(TARGET, "xd_output_read_snapshot", rc, &err, 0);
  } else {
    const double c[1] = {cycle};
    check_finite("read_snapshot: cycle", c, 1);
    check_finite("read_snapshot: stiffness", k, m->nodes);
    check_finite("read_snapshot: settlement", s, m->nodes);
  }
  free(k);
  free(s);
  xd_fuzz_h5_check_closed(TARGET, "after xd_output_read_snapshot");
}

/* The one call of the reader (its signature may grow a case check). */
static int open_restart(const char *path, xd_output **out,
                        xd_longterm_restart *r, xd_error *err) {
  return xd_output_open_restart(path, out, r, err);
}

/* ---- the target ---------------------------------------------------------- */

/* The file the target writes is PATH.partial, hard-linked to PATH: the
 * reader opens one or the other (an interrupted run's file is PATH.partial
 * since the output is committed by a rename; before that it was PATH), and
 * after xd_output_close the file is at PATH either way. */
static void remove_files(const char *path, const char *partial) {
  unlink(path);
  unlink(partial);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  xd_fuzz_h5_init();
  const char *path = xd_fuzz_tmp("restart.h5");
  const char *partial = xd_fuzz_tmp("restart.h5.partial");
  made m;
  remove_files(path, partial);
  if (write_file(partial, data, size, &m) != 0 || link(partial, path) != 0)
    fail(NULL, "cannot write", partial);
  xd_fuzz_h5_check_closed(TARGET, "after writing the file");
  check_input_read(path);
  check_read_snapshot(path, &m);

  xd_error err;
  xd_error_clear(&err);
  xd_output *out = NULL;
  xd_longterm_restart r;
  memset(&r, 0xa5, sizeof r); /* the reader must set every member */
  int rc = open_restart(path, &out, &r, &err);
  xd_fuzz_trace("open_restart", rc, err.msg);
  if (rc != XD_OK) {
    xd_fuzz_check_failure(TARGET, "xd_output_open_restart", rc, &err, 0);
    if (out) fail(NULL, "failed restart left an output handle", NULL);
    if (r.history || r.q_last || r.q_prev)
      fail(NULL, "failed restart left state arrays", NULL);
    xd_fuzz_h5_check_closed(TARGET, "after a failed restart");
    return 0;
  }
  if (!out) fail(NULL, "restart returned XD_OK without a handle", NULL);
  if (m.n_nodes && r.n_nodes != m.n_nodes) {
    char d[96];
    snprintf(d, sizeof d, "n_nodes %zu, /mesh/x %zu", r.n_nodes, m.n_nodes);
    fail(NULL, "restart state has the wrong length", d);
  }
  check_finite("history", r.history, r.n_nodes);
  check_finite("q_last", r.q_last, r.n_nodes);
  check_finite("q_prev", r.q_prev, r.n_nodes);
  const double sc[3] = {r.cycle, r.N_prev, r.dN};
  check_finite("cycle, N_prev, dN", sc, 3);

  xd_error_clear(&err);
  rc = xd_output_close(&out, &err);
  if (rc != XD_OK)
    xd_fuzz_check_failure(TARGET, "xd_output_close", rc, &err, 0);
  if (out) fail(NULL, "xd_output_close did not clear the handle", NULL);
  xd_fuzz_h5_check_closed(TARGET, "after xd_output_close");
  if (rc == XD_OK) check_cut(path, &r);
  xd_longterm_restart_free(&r);
  if (r.history || r.q_last || r.q_prev)
    fail(NULL, "xd_longterm_restart_free left pointers", NULL);
  return 0;
}
