/* crossdyn (private): PATH.partial, the file every writer makes and renames
 * to PATH on success (docs/output.md, "Partial files"), held exclusively by
 * one process for the whole write. */
#ifndef CROSSDYN_PARTIAL_IMPL_H
#define CROSSDYN_PARTIAL_IMPL_H

#include "crossdyn/error.h"
#include "crossdyn/params.h"

typedef struct {
  char path[XD_PATH_MAX + 16]; /* PATH.partial */
  char final[XD_PATH_MAX];     /* PATH */
  int fd;                      /* holds the lock; -1 when none */
  long busy;                   /* after a refused begin: the writer's pid, or
                                * -1 when it is not known; 0 otherwise */
} xd_partial;

enum { XD_PARTIAL_WAIT = 1 }; /* wait for another writer, not refuse */

/* Claim PATH.partial for this process: open it (made empty when missing)
 * and take an exclusive flock on it, held until xd_partial_end or
 * xd_partial_keep. Nothing in the file is changed: the caller truncates it
 * (fopen "w", xd_h5_create_partial) or continues it (--restart). A file
 * another process is writing (its lock held) is refused at once with
 * XD_ERR_IO, w->busy set and "PATH.partial is being written by another
 * process (pid N) ..."; with XD_PARTIAL_WAIT the claim waits for it
 * instead. A stale file, whose writer was killed, holds no lock and is
 * claimed as it is. A name too long is XD_ERR_INPUT. */
int xd_partial_begin(xd_partial *w, const char *path, int flags,
                     xd_error *err);

/* When rc == XD_OK rename PATH.partial to PATH (under the lock), else
 * remove it; release the lock. Returns rc, or XD_ERR_IO when the rename
 * failed (the partial is removed). */
int xd_partial_end(xd_partial *w, int rc, xd_error *err);

/* Release the lock and keep PATH.partial as it is (a lifecycle stopped by
 * a signal, to --restart from). */
void xd_partial_keep(xd_partial *w);

/* 1 when another process holds the lock of PATH.partial now (its pid in
 * *pid, -1 when not known), else 0. */
int xd_partial_busy(const char *path, long *pid);

/* XD_OK, or XD_ERR_IO and xd_partial_begin's message when another process
 * holds the lock of PATH.partial now (a check before work that precedes
 * the claim, such as --restart's copy into PATH.partial). */
int xd_partial_check(const char *path, xd_error *err);

#endif
