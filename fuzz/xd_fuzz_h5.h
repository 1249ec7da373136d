/* crossdyn fuzz targets: writing small HDF5 files whose structure the fuzz
 * bytes decide, and checked HDF5 calls (xd_fuzz_h5.c; docs/fuzzing.md). */
#ifndef CROSSDYN_FUZZ_XD_FUZZ_H5_H
#define CROSSDYN_FUZZ_XD_FUZZ_H5_H

#include <hdf5.h>
#include <stddef.h>
#include <stdint.h>

/* The fuzz bytes, read front to back; 0 once they are used up. */
typedef struct {
  const uint8_t *p;
  size_t n;
} xd_fuzz_bytes;

unsigned xd_fuzz_take(xd_fuzz_bytes *b);
/* Up to 255 bytes (a length byte, then the bytes) as text (malloc'ed). */
char *xd_fuzz_take_text(xd_fuzz_bytes *b);

/* A string object's form. */
typedef enum {
  XD_ST_GOOD,   /* a scalar variable-length UTF-8 string, as crossdyn writes */
  XD_ST_ABSENT, /* none */
  XD_ST_FUZZ,   /* the same holding up to 255 bytes of the input */
  XD_ST_EMPTY,  /* the same holding "" */
  XD_ST_LONG,   /* the same holding 5000 characters */
  XD_ST_FIXED,  /* a fixed-length string */
  XD_ST_ARRAY,  /* 1-4 variable-length strings (rank 1); not with the known
                   tag "strings" */
  XD_ST_INT,    /* an integer */
  XD_ST_GROUP,  /* a group of that name (an attribute: an integer) */
  XD_ST_N
} xd_fuzz_str_kind;

/* One byte: < 128 XD_ST_GOOD, else one of the others. */
xd_fuzz_str_kind xd_fuzz_take_str_kind(xd_fuzz_bytes *b);

/* Write loc/name, a dataset or (attr) an attribute, of type over space. */
void xd_fuzz_put(hid_t loc, const char *name, int attr, hid_t type, hid_t space,
                 const void *buf);

/* loc/name holding text in form k. *written (if not NULL) receives a copy
 * of what a reader of a scalar string gets, or NULL (free it). */
void xd_fuzz_write_text(hid_t loc, const char *name, int attr,
                        xd_fuzz_str_kind k, const char *text, xd_fuzz_bytes *b,
                        char **written);

/* Once per process: HDF5 quiet, its free lists unlimited (docs/fuzzing.md). */
void xd_fuzz_h5_init(void);

/* No HDF5 object open (tag "handles"); else report and close them all. */
void xd_fuzz_h5_check_closed(const char *target, const char *when);

/* A per-process temporary file dir/xd_fuzz.<pid>.<name> (dir:
 * XD_FUZZ_TMPDIR, /dev/shm, TMPDIR, /tmp), removed at exit; up to 8 names,
 * each shorter than 64 bytes. */
const char *xd_fuzz_tmp(const char *name);

#endif
