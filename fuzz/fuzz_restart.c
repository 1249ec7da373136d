/* crossdyn fuzz target: the readers of an output file, the long-term
 * restart (xd_output_open_restart, src/io/longterm_io.c) and the run's
 * record (xd_input_read, src/io/input_io.c: what --restart checks the case
 * against and `crossdyn case`/`rerun` read); layout docs/output.md,
 * docs/fuzzing.md.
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
 * The target calls xd_input_read, then xd_output_open_restart, and aborts
 * when
 *   - a failure is not negative (xd_input_read: not XD_ERR_INPUT or
 *     XD_ERR_NOMEM), err.code differs, err.msg is empty or spans several
 *     lines, or a handle, string or state array is left;
 *   - xd_input_read accepts a record without case text, with a fixed-size
 *     string not terminated, a wrong table_len or a non-finite
 *     cycles_reached;
 *   - the restart accepts a non-finite state (history, q_last, q_prev,
 *     cycle, N_prev, dN), n_nodes differs from /mesh/x, or the file after
 *     xd_output_close does not hold exactly the restart's rows (the reader
 *     cuts what was written after the last complete snapshot);
 *   - any HDF5 object is still open after either reader.
 *
 * libhdf5 is not instrumented, so its writes into our buffers are invisible
 * to ASan. This file interposes the calls that write into the caller's
 * memory: H5Sget_simple_extent_dims stores the dimensions from instrumented
 * code (a caller's array too small for the rank is an ASan
 * stack-buffer-overflow); H5Dread and H5Aread check that the whole buffer
 * the selection needs is the caller's (ASan shadow memory) before reading.
 *
 * The restart reader is called in one place, open_restart(). */
#include <dlfcn.h>
#include <hdf5.h>
#include <math.h>
#include <sanitizer/asan_interface.h>
#include <sanitizer/common_interface_defs.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/hash_impl.h"
#include "crossdyn/output.h"
#include "xd_fuzz.h"

extern const char xd_default_case_text[]; /* cases/paper-consistent.ini */

/* ---- checked HDF5 calls that write into the caller's memory ------------ */

static void *real_fn(const char *name) {
  void *f = dlsym(RTLD_NEXT, name);
  if (!f) abort();
  return f;
}

int H5Sget_simple_extent_dims(hid_t space_id, hsize_t dims[],
                              hsize_t maxdims[]) {
  static int (*real)(hid_t, hsize_t *, hsize_t *);
  if (!real) *(void **)&real = real_fn("H5Sget_simple_extent_dims");
  hsize_t d[H5S_MAX_RANK], m[H5S_MAX_RANK];
  int rank = real(space_id, d, m);
  for (int i = 0; i < rank; ++i) {
    if (dims) dims[i] = d[i]; /* instrumented: ASan checks the caller's array */
    if (maxdims) maxdims[i] = m[i];
  }
  return rank;
}

/* A read of n elements of type into buf: the whole of it must be memory the
 * caller owns (ASan: not poisoned), else report where the call came from. */
static void check_buffer(const char *fn, hid_t type, hssize_t n, void *buf) {
  size_t size = H5Tget_size(type);
  if (n <= 0 || size == 0 || !buf) return;
  size_t bytes = (size_t)n * size;
  void *bad = __asan_region_is_poisoned(buf, bytes);
  if (!bad) return;
  fprintf(stderr,
          "fuzz_restart: %s writes %zu bytes (%lld elements of %zu) into a "
          "buffer that ends %td bytes in; the caller:\n",
          fn, bytes, (long long)n, size, (char *)bad - (char *)buf);
  __sanitizer_print_stack_trace();
  abort();
}

herr_t H5Dread(hid_t dset_id, hid_t mem_type_id, hid_t mem_space_id,
               hid_t file_space_id, hid_t plist_id, void *buf) {
  static herr_t (*real)(hid_t, hid_t, hid_t, hid_t, hid_t, void *);
  if (!real) *(void **)&real = real_fn("H5Dread");
  hssize_t n = -1;
  if (mem_space_id != H5S_ALL) {
    n = H5Sget_simple_extent_npoints(mem_space_id);
  } else if (file_space_id != H5S_ALL) {
    n = H5Sget_select_npoints(file_space_id);
  } else {
    hid_t sp = H5Dget_space(dset_id);
    if (sp >= 0) n = H5Sget_simple_extent_npoints(sp), H5Sclose(sp);
  }
  check_buffer("H5Dread", mem_type_id, n, buf);
  return real(dset_id, mem_type_id, mem_space_id, file_space_id, plist_id, buf);
}

herr_t H5Aread(hid_t attr_id, hid_t type_id, void *buf) {
  static herr_t (*real)(hid_t, hid_t, void *);
  if (!real) *(void **)&real = real_fn("H5Aread");
  hssize_t n = -1;
  hid_t sp = H5Aget_space(attr_id);
  if (sp >= 0) n = H5Sget_simple_extent_npoints(sp), H5Sclose(sp);
  check_buffer("H5Aread", type_id, n, buf);
  return real(attr_id, type_id, buf);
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
    for (int i = 0; i < 8; ++i)
      u = u << 8 | take(b);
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
  if (sh == SH_COLS) dims[1] = take(b) % 10;
  if (sh == SH_COLS && !(lim & LIM_RANK1)) rank = 2;
  if (sh == SH_RANK) {
    rank = (int)(take(b) % (lim & LIM_RANK1 ? 2 : H5S_MAX_RANK + 1));
    for (int i = 0; i < rank; ++i)
      dims[i] = i < 2 ? take(b) % 4 : 1;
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

typedef enum {
  ST_GOOD,   /* a scalar variable-length UTF-8 string, as crossdyn writes */
  ST_ABSENT, /* none */
  ST_FUZZ,   /* the same holding up to 255 bytes of the input */
  ST_EMPTY,  /* the same holding "" */
  ST_LONG,   /* the same holding 5000 characters */
  ST_FIXED,  /* a fixed-length string */
  ST_ARRAY,  /* 1-4 variable-length strings (rank 1) */
  ST_INT,    /* an integer */
  ST_GROUP,  /* a group of that name (an attribute: an integer) */
  ST_N
} str_kind;

static str_kind take_str_kind(bytes *b) {
  unsigned v = take(b);
  return v < 128 ? ST_GOOD : (str_kind)(1 + (v - 128) % (ST_N - 1));
}

/* Up to 255 bytes of the input (a length byte, then the bytes) as text. */
static char *take_text(bytes *b) {
  size_t n = take(b);
  if (n > b->n) n = b->n;
  char *t = calloc(n + 1, 1);
  if (t) memcpy(t, b->p, n);
  b->p += n, b->n -= n;
  return t;
}

/* Write loc/name, a dataset or (attr) an attribute, of type over space. */
static void put(hid_t loc, const char *name, int attr, hid_t type, hid_t space,
                const void *buf) {
  if (attr) {
    hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) H5Awrite(a, type, buf), H5Aclose(a);
    return;
  }
  hid_t ds =
      H5Dcreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  /* a small conversion buffer: the default (1 MiB, calloc'ed per write) is
   * most of an execution's time under ASan */
  hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_buffer(dxpl, 4096, NULL, NULL);
  if (ds >= 0) H5Dwrite(ds, type, H5S_ALL, H5S_ALL, dxpl, buf), H5Dclose(ds);
  H5Pclose(dxpl);
}

/* loc/name holding text as kind k says. *written (if not NULL) receives a
 * copy of what a reader of a scalar string gets, or NULL. */
static void write_text(hid_t loc, const char *name, int attr, str_kind k,
                       const char *text, bytes *b, char **written) {
  if (written) *written = NULL;
  if (k == ST_ARRAY && xd_fuzz_known("strings")) k = ST_GOOD; /* reported */
  if (k == ST_ABSENT) return;
  if (k == ST_GROUP && !attr) {
    hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g >= 0) H5Gclose(g);
    return;
  }
  char *own = NULL;
  if (k == ST_FUZZ) text = own = take_text(b);
  if (k == ST_EMPTY) text = "";
  if (k == ST_LONG && (own = malloc(5001)))
    memset(own, 'a', 5000), own[5000] = '\0', text = own;
  if (!text) return;
  hid_t sp = H5Screate(H5S_SCALAR);
  if (k == ST_INT || k == ST_GROUP) {
    int v = 7;
    put(loc, name, attr, H5T_NATIVE_INT, sp, &v);
  } else if (k == ST_FIXED) {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(text) + 1);
    put(loc, name, attr, t, sp, text);
    H5Tclose(t);
  } else {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    if (k == ST_ARRAY) {
      hsize_t n = 1 + take(b) % 4;
      const char *v[4] = {text, text, text, text};
      hid_t sa = H5Screate_simple(1, &n, NULL);
      put(loc, name, attr, t, sa, v);
      H5Sclose(sa);
    } else {
      put(loc, name, attr, t, sp, &text);
      if (written && (*written = malloc(strlen(text) + 1)))
        memcpy(*written, text, strlen(text) + 1);
    }
    H5Tclose(t);
  }
  H5Sclose(sp);
  free(own);
}

static const char default_table[] = "# units: m mm\n0 0\n1 -0.5\n2 -1.5\n3 0\n";

/* /input/case, /input/case_file, /input/geometry_table with its sha256,
 * the root attributes case_name and history. */
static void write_input(hid_t f, bytes *b) {
  unsigned v = take(b);
  if (v >= 240) write_dataset(f, "input", SH_GOOD, 1, 0, v_zero, b, 0);
  if (v < 224) {
    hid_t in = H5Gcreate2(f, "input", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    write_text(in, "case", 0, take_str_kind(b), xd_default_case_text, b, NULL);
    write_text(in, "case_file", 0, take_str_kind(b), xd_default_case_text, b,
               NULL);
    char *table = NULL;
    write_text(in, "geometry_table", 0, take_str_kind(b), default_table, b,
               &table);
    hid_t d = H5Dopen2(in, "geometry_table", H5P_DEFAULT);
    if (d >= 0) { /* its hash, or something else */
      char h[XD_SHA256_HEX];
      xd_sha256_hex(table ? table : "", table ? strlen(table) : 0, h);
      write_text(d, "sha256", 1, take_str_kind(b), h, b, NULL);
      H5Dclose(d);
    }
    free(table);
    H5Gclose(in);
  }
  write_text(f, "case_name", 1, take_str_kind(b), "paper-consistent", b, NULL);
  write_text(f, "history", 1, take_str_kind(b),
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

/* Close what a reader left open (after a known "handles" finding), so that
 * the next input can write the file again. */
static void close_all(void) {
  hid_t ids[256];
  ssize_t n = H5Fget_obj_ids((hid_t)H5F_OBJ_ALL, H5F_OBJ_ALL, 256, ids);
  for (ssize_t i = 0; i < n; ++i) {
    H5I_type_t t = H5Iget_type(ids[i]);
    if (t == H5I_ATTR)
      H5Aclose(ids[i]);
    else if (t == H5I_DATATYPE)
      H5Tclose(ids[i]);
    else if (t != H5I_FILE)
      H5Oclose(ids[i]);
  }
  n = H5Fget_obj_ids((hid_t)H5F_OBJ_ALL, H5F_OBJ_FILE, 256, ids);
  for (ssize_t i = 0; i < n; ++i)
    H5Fclose(ids[i]);
}

static void check_no_open_objects(const char *when) {
  ssize_t n = H5Fget_obj_count((hid_t)H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (n != 0) {
    char d[96];
    snprintf(d, sizeof d, "%zd HDF5 objects open %s", n, when);
    fail("handles", "HDF5 handle leak", d);
    close_all();
  }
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
  check_no_open_objects("after xd_input_read");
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
  /* keep HDF5's freed blocks for reuse (the metadata cache of every file
   * open is a 0.5 MiB calloc, fresh pages each time under ASan otherwise) */
  H5set_free_list_limits(-1, -1, -1, -1, -1, -1);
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
  check_input_read(path);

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
