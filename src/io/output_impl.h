/* crossdyn (private): the output handle, shared by io/output.c and
 * io/longterm_io.c. */
#ifndef CROSSDYN_IO_OUTPUT_IMPL_H
#define CROSSDYN_IO_OUTPUT_IMPL_H

#include <hdf5.h>

#include "core/partial_impl.h"
#include "crossdyn/output.h"
#include "io/h5util_impl.h"

struct xd_output {
  hid_t file;
  size_t n_nodes; /* length of /mesh/x */
  char path[XD_PATH_MAX + 16]; /* the file written: FINAL.partial */
  char final[XD_PATH_MAX];     /* where it goes on success */
  xd_partial part;             /* the claim on path (core/partial_impl.h) */
  int failed;                  /* a write or flush failed: no commit */
};

/* Close the HDF5 file. After a failed write (o->failed) the library's
 * close would flush half-made metadata over the last good flush, so the
 * file's metadata cache is dropped instead (H5Fclose after evicting
 * nothing: see xd_output_drop). */
int xd_output_close_file(xd_output *o, xd_error *err);

xd_h5_ctx xd_output_ctx(const xd_output *o, xd_error *err);
int xd_output_flush(xd_output *o, xd_error *err);
/* /input/parameters/<section>/<key>: every resolved parameter (SI double
 * with units, a string for words and paths, "auto" for an unset auto key);
 * an existing dataset is replaced. */
int xd_output_write_params(xd_output *o, const xd_params *params,
                           xd_error *err);
/* XD_ERR_IO (ENOSPC) unless the file system has room for bytes more. */
int xd_output_reserve(xd_output *o, double bytes, xd_error *err);
/* The file access property list of every crossdyn output file (HDF5's
 * file locking off: the claim on the partial is the lock). */
hid_t xd_output_fapl(void);

#endif
