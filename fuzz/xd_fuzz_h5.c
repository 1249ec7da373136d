/* crossdyn fuzz targets: writing small HDF5 files whose structure the fuzz
 * bytes decide, and checked HDF5 calls (xd_fuzz_h5.h; docs/fuzzing.md).
 *
 * libhdf5 is not instrumented, so its writes into the caller's memory are
 * invisible to ASan. This file interposes the calls that write there:
 * H5Sget_simple_extent_dims stores the dimensions from instrumented code (a
 * caller's array too small for the rank is an ASan stack-buffer-overflow at
 * the caller's line); H5Dread and H5Aread check with ASan's shadow memory
 * that the whole buffer the selection needs is the caller's before reading,
 * and print the caller's stack if not. */
#include <dlfcn.h>
#include <sanitizer/asan_interface.h>
#include <sanitizer/common_interface_defs.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "xd_fuzz.h"
#include "xd_fuzz_h5.h"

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
          "fuzz: %s writes %zu bytes (%lld elements of %zu) into a "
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

unsigned xd_fuzz_take(xd_fuzz_bytes *b) {
  if (!b->n) return 0;
  b->n--;
  return *b->p++;
}

char *xd_fuzz_take_text(xd_fuzz_bytes *b) {
  size_t n = xd_fuzz_take(b);
  if (n > b->n) n = b->n;
  char *t = calloc(n + 1, 1);
  if (t) memcpy(t, b->p, n);
  b->p += n, b->n -= n;
  return t;
}

/* ---- strings ------------------------------------------------------------- */

xd_fuzz_str_kind xd_fuzz_take_str_kind(xd_fuzz_bytes *b) {
  unsigned v = xd_fuzz_take(b);
  return v < 128 ? XD_ST_GOOD
                 : (xd_fuzz_str_kind)(1 + (v - 128) % (XD_ST_N - 1));
}

void xd_fuzz_put(hid_t loc, const char *name, int attr, hid_t type, hid_t space,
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

void xd_fuzz_write_text(hid_t loc, const char *name, int attr,
                        xd_fuzz_str_kind k, const char *text, xd_fuzz_bytes *b,
                        char **written) {
  if (written) *written = NULL;
  if (k == XD_ST_ARRAY && xd_fuzz_known("strings")) k = XD_ST_GOOD;
  if (k == XD_ST_ABSENT) return;
  if (k == XD_ST_GROUP && !attr) {
    hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g >= 0) H5Gclose(g);
    return;
  }
  char *own = NULL;
  if (k == XD_ST_FUZZ) text = own = xd_fuzz_take_text(b);
  if (k == XD_ST_EMPTY) text = "";
  if (k == XD_ST_LONG && (own = malloc(5001)))
    memset(own, 'a', 5000), own[5000] = '\0', text = own;
  if (!text) return;
  hid_t sp = H5Screate(H5S_SCALAR);
  if (k == XD_ST_INT || k == XD_ST_GROUP) {
    int v = 7;
    xd_fuzz_put(loc, name, attr, H5T_NATIVE_INT, sp, &v);
  } else if (k == XD_ST_FIXED) {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(text) + 1);
    xd_fuzz_put(loc, name, attr, t, sp, text);
    H5Tclose(t);
  } else {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    if (k == XD_ST_ARRAY) {
      hsize_t n = 1 + xd_fuzz_take(b) % 4;
      const char *v[4] = {text, text, text, text};
      hid_t sa = H5Screate_simple(1, &n, NULL);
      xd_fuzz_put(loc, name, attr, t, sa, v);
      H5Sclose(sa);
    } else {
      xd_fuzz_put(loc, name, attr, t, sp, &text);
      if (written && (*written = malloc(strlen(text) + 1)))
        memcpy(*written, text, strlen(text) + 1);
    }
    H5Tclose(t);
  }
  H5Sclose(sp);
  free(own);
}

/* ---- the library's state ------------------------------------------------- */

void xd_fuzz_h5_init(void) {
  static int done;
  if (done) return;
  done = 1;
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* the target's writes fail quietly */
  /* keep HDF5's freed blocks for reuse (the metadata cache of every file
   * open is a 0.5 MiB calloc, fresh pages each time under ASan otherwise) */
  H5set_free_list_limits(-1, -1, -1, -1, -1, -1);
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

void xd_fuzz_h5_check_closed(const char *target, const char *when) {
  ssize_t n = H5Fget_obj_count((hid_t)H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (n != 0) {
    char d[96];
    snprintf(d, sizeof d, "%zd HDF5 objects open %s", n, when);
    xd_fuzz_fail(target, "handles", "HDF5 handle leak", d);
    close_all();
  }
}

/* ---- temporary files ----------------------------------------------------- */

static char tmp_names[8][64], tmp_paths[8][512];

static void remove_tmp(void) {
  for (size_t i = 0; i < 8; ++i)
    if (tmp_paths[i][0]) unlink(tmp_paths[i]);
}

const char *xd_fuzz_tmp(const char *name) {
  size_t i = 0;
  for (; i < 8 && tmp_names[i][0]; ++i)
    if (strcmp(tmp_names[i], name) == 0) return tmp_paths[i];
  if (i == 8 || strlen(name) >= sizeof tmp_names[i]) abort();
  const char *dir = getenv("XD_FUZZ_TMPDIR");
  if (!dir || !dir[0]) dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : NULL;
  if (!dir) dir = getenv("TMPDIR");
  if (!dir || !dir[0]) dir = "/tmp";
  snprintf(tmp_names[i], sizeof tmp_names[i], "%s", name);
  snprintf(tmp_paths[i], sizeof tmp_paths[i], "%s/xd_fuzz.%ld.%s", dir,
           (long)getpid(), name);
  if (i == 0) atexit(remove_tmp);
  return tmp_paths[i];
}
