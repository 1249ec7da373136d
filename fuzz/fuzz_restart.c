/* crossdyn fuzz target: the long-term restart reader, xd_output_open_restart
 * (src/io/longterm_io.c, output.c; layout docs/output.md; docs/fuzzing.md).
 *
 * Structure-aware: the fuzz bytes are never given to libhdf5 as a file
 * (libhdf5's own parser is not ours and does not survive garbage). They
 * decide the structure of a small, well-formed HDF5 file that this target
 * writes with the HDF5 API into a per-process temporary file: for /mesh/x,
 * every /longterm dataset and every /longterm/jumps dataset its presence,
 * type, rank, extents (mismatched row and column counts included),
 * chunking, and values (NaN, +-inf, +-1e300, 9.3e18, raw bytes); whether
 * /longterm and /longterm/jumps are groups; and /input/case (the embedded
 * default case or text from the input). An input that runs out reads as
 * zero bytes, which pick the well-formed choice everywhere: the empty input
 * is a complete file with one snapshot.
 *
 * The target then calls the reader and aborts when
 *   - a failure is not negative, err.code differs, err.msg is empty or
 *     spans several lines, or a handle or state array is left;
 *   - an accepted file gives a non-finite state (history, q_last, q_prev,
 *     cycle, N_prev, dN), n_nodes differs from /mesh/x, or the file after
 *     xd_output_close does not hold exactly the restart's rows (the reader
 *     cuts what was written after the last complete snapshot);
 *   - any HDF5 object is still open after xd_output_close.
 *
 * libhdf5 is not instrumented, so its writes into our buffers are invisible
 * to ASan. This file interposes H5Sget_simple_extent_dims (the call that
 * writes one hsize_t per dimension into the caller's array) with a wrapper
 * that stores the dimensions from instrumented code: a caller's array too
 * small for the dataset's rank is then an ASan stack-buffer-overflow.
 *
 * The reader's signature is called in one place, open_restart(). */
#include <dlfcn.h>
#include <hdf5.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crossdyn/output.h"
#include "xd_fuzz.h"

extern const char xd_default_case_text[]; /* cases/paper-consistent.ini */

/* ---- a checked H5Sget_simple_extent_dims --------------------------------- */

int H5Sget_simple_extent_dims(hid_t space_id, hsize_t dims[],
                              hsize_t maxdims[]) {
  static int (*real)(hid_t, hsize_t *, hsize_t *);
  if (!real) {
    *(void **)&real = dlsym(RTLD_NEXT, "H5Sget_simple_extent_dims");
    if (!real) abort();
  }
  hsize_t d[H5S_MAX_RANK], m[H5S_MAX_RANK];
  int rank = real(space_id, d, m);
  for (int i = 0; i < rank; ++i) {
    if (dims) dims[i] = d[i]; /* instrumented: ASan checks the caller's array */
    if (maxdims) maxdims[i] = m[i];
  }
  return rank;
}

/* ---- the fuzz bytes ------------------------------------------------------ */

typedef struct {
  const uint8_t *p;
  size_t n;
} bytes;

static unsigned take(bytes *b) { /* 0 once the input is used up */
  if (!b->n) return 0;
  b->n--;
  return *b->p++;
}

#define TARGET "fuzz_restart"

static void fail(const char *tag, const char *what, const char *detail) {
  xd_fuzz_fail(TARGET, tag, what, detail);
}

/* ---- writing the file ---------------------------------------------------- */

typedef enum {
  SH_GOOD,     /* the layout of docs/output.md */
  SH_ABSENT,   /* no such object */
  SH_RANK,     /* any rank 0..H5S_MAX_RANK, small extents */
  SH_ROWS,     /* the right rank, another row count */
  SH_COLS,     /* rank 2, another column count */
  SH_FIXED,    /* not chunked, not extendible */
  SH_INT,      /* 32-bit integers */
  SH_STRING,   /* fixed-length strings: not convertible to double */
  SH_GROUP,    /* a group of that name */
  SH_N
} shape;

static shape take_shape(bytes *b) {
  unsigned v = take(b);
  return v < 128 ? SH_GOOD : (shape)(1 + (v - 128) % (SH_N - 1));
}

/* The value at element i of a dataset: plausible, or a special one. */
typedef struct {
  int kind;  /* 0 plausible everywhere, 1 one special element, 2 all */
  int which; /* special value */
  size_t at; /* its element (kind 1) */
  double raw;
} values;

static values take_values(bytes *b) {
  values v = {0, 0, 0, 0.0};
  unsigned k = take(b);
  if (k < 160) return v;
  v.kind = k < 224 ? 1 : 2;
  v.which = (int)(take(b) % 8);
  v.at = take(b);
  if (v.which == 7) {
    uint64_t u = 0;
    for (int i = 0; i < 8; ++i) u = u << 8 | take(b);
    memcpy(&v.raw, &u, sizeof u);
  }
  return v;
}

static double special(const values *v) {
  switch (v->which) {
  case 0: return NAN;
  case 1: return INFINITY;
  case 2: return -INFINITY;
  case 3: return 1e300;
  case 4: return -1e300;
  case 5: return 9.3e18; /* beyond LONG_MAX */
  case 6: return -1.0;
  default: return v->raw;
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
 * (XD_FUZZ_KNOWN, xd_fuzz.h): LIM_RANK1 writes rank <= 1 for shape SH_RANK
 * (tag "rank"), LIM_PLAUSIBLE only plausible values (tag "cast"). */
enum { LIM_RANK1 = 1, LIM_PLAUSIBLE = 2 };

static int limits(int rank_limited, int value_limited) {
  return (rank_limited && xd_fuzz_known("rank") ? LIM_RANK1 : 0) |
         (value_limited && xd_fuzz_known("cast") ? LIM_PLAUSIBLE : 0);
}

/* Write loc/name: rank 1 (ncols 0) or 2, rows x ncols as shape sh says. */
static void write_dataset(hid_t loc, const char *name, shape sh, size_t rows,
                          size_t ncols, plausible_fn fn, bytes *b, int lim) {
  if (sh == SH_ABSENT) return;
  if (sh == SH_GROUP) {
    hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g >= 0) H5Gclose(g);
    return;
  }
  int rank = ncols ? 2 : 1;
  hsize_t dims[H5S_MAX_RANK], maxd[H5S_MAX_RANK], chunk[H5S_MAX_RANK];
  dims[0] = rows, dims[1] = ncols;
  if (sh == SH_ROWS) dims[0] = take(b) % 6;
  if (sh == SH_COLS) rank = 2, dims[1] = take(b) % 10;
  if (sh == SH_RANK) {
    rank = (int)(take(b) % (lim & LIM_RANK1 ? 2 : H5S_MAX_RANK + 1));
    for (int i = 0; i < rank; ++i) dims[i] = i < 2 ? take(b) % 4 : 1;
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

static void write_string(hid_t loc, const char *name, const char *text) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t ds = H5Dcreate2(loc, name, type, sp, H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT);
  if (ds >= 0) H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text);
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(sp);
  H5Tclose(type);
}

/* /longterm datasets in the writer's order (src/io/longterm_io.c). */
static const char *const fields[] = {
    "settlement",       "plastic_settlement", "viscoplastic_settlement",
    "curvature",        "stiffness",          "load_history_max",
    "support_load_max", "geometry_error",     "wheel_trajectory",
    "support_load_prev"};
static const char *const scalars[] = {
    "tonnage", "passes", "rejected", "jumps_logged", "contact_force_max",
    "cycle_prev", "next_jump", "cycle"};
static const char *const jumpvars[] = {"jump_cycle",       "dN",
                                       "accepted",         "predicted_change",
                                       "actual_change",    "error",
                                       "jump"};
#define COUNT(a) (sizeof a / sizeof a[0])

/* A group, or instead of it nothing or a dataset. 1: the group is there. */
static hid_t make_group(hid_t loc, const char *name, bytes *b) {
  unsigned v = take(b);
  if (v < 224)
    return H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (v >= 240) write_dataset(loc, name, SH_GOOD, 1, 0, v_zero, b, 0);
  return -1;
}

/* What the file was made with, for the checks after the reader. */
typedef struct {
  size_t n_nodes; /* /mesh/x length when it is rank 1, else 0 */
} made;

static int write_file(const char *path, const uint8_t *data, size_t size,
                      made *m) {
  bytes b = {data, size};
  size_t n_nodes = 1 + take(&b) % 8, n_rows = 1 + take(&b) % 4,
         n_jumps = take(&b) % 4;
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) return -1;
  hid_t mesh = H5Gcreate2(f, "mesh", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  shape sh = take_shape(&b);
  /* /mesh/x is rank 1 and fixed in the writer */
  write_dataset(mesh, "x", sh == SH_GOOD ? SH_FIXED : sh, n_nodes, 0, v_mesh,
                &b, limits(1, 0));
  m->n_nodes = sh == SH_GOOD ? n_nodes : 0;
  H5Gclose(mesh);

  hid_t lt = make_group(f, "longterm", &b);
  if (lt >= 0) {
    for (size_t i = 0; i < COUNT(fields); ++i)
      write_dataset(lt, fields[i], take_shape(&b), n_rows, n_nodes, v_field,
                    &b, 0);
    static const plausible_fn sfn[] = {v_field, v_count, v_zero, v_zero,
                                       v_count, v_cycle, v_count, v_cycle};
    for (size_t i = 0; i < COUNT(scalars); ++i)
      write_dataset(lt, scalars[i], take_shape(&b), n_rows, 0, sfn[i], &b,
                    limits(i == COUNT(scalars) - 1, i >= 1 && i <= 3));
    hid_t j = make_group(lt, "jumps", &b);
    if (j >= 0) {
      for (size_t i = 0; i < COUNT(jumpvars); ++i)
        write_dataset(j, jumpvars[i], take_shape(&b), n_jumps, 0, v_count,
                      &b, 0);
      H5Gclose(j);
    }
    H5Gclose(lt);
  }

  unsigned ic = take(&b);
  if (ic < 192) {
    hid_t in = H5Gcreate2(f, "input", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (ic < 128) {
      write_string(in, "case", xd_default_case_text);
    } else { /* the rest of the input as the case text */
      char *t = calloc(b.n + 1, 1);
      if (t) memcpy(t, b.p, b.n), write_string(in, "case", t);
      free(t);
    }
    H5Gclose(in);
  }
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
    const char *name = i < COUNT(fields) ? fields[i] : scalars[i - COUNT(fields)];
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

static void check_no_open_objects(const char *when) {
  ssize_t n = H5Fget_obj_count((hid_t)H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (n != 0) {
    char d[96];
    snprintf(d, sizeof d, "%zd HDF5 objects open %s", n, when);
    fail("handles", "HDF5 handle leak", d);
  }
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
static char tmp_path[512], tmp_partial[512 + 16];

static void remove_tmp(void) {
  if (tmp_path[0]) unlink(tmp_path), unlink(tmp_partial);
}

static const char *tmp_file(void) {
  if (tmp_path[0]) return tmp_path;
  const char *dir = getenv("XD_FUZZ_TMPDIR");
  if (!dir || !dir[0]) dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : NULL;
  if (!dir) dir = getenv("TMPDIR");
  if (!dir || !dir[0]) dir = "/tmp";
  snprintf(tmp_path, sizeof tmp_path, "%s/xd_fuzz_restart.%ld.h5", dir,
           (long)getpid());
  snprintf(tmp_partial, sizeof tmp_partial, "%s.partial", tmp_path);
  atexit(remove_tmp);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* our own writes fail quietly */
  return tmp_path;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = tmp_file();
  made m;
  remove_tmp();
  if (write_file(tmp_partial, data, size, &m) != 0 ||
      link(tmp_partial, path) != 0)
    fail(NULL, "cannot write", tmp_partial);
  check_no_open_objects("after writing the file");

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
    check_no_open_objects("after a failed restart");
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
  check_no_open_objects("after xd_output_close");
  if (rc == XD_OK) check_cut(path, &r);
  xd_longterm_restart_free(&r);
  if (r.history || r.q_last || r.q_prev)
    fail(NULL, "xd_longterm_restart_free left pointers", NULL);
  return 0;
}
