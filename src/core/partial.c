/* crossdyn: PATH.partial held by one writer (an flock for the whole
 * write; docs/output.md, "Partial files"). HDF5 writes the claimed file
 * with its own file locking off (xd_h5_create_partial), as the two locks
 * of one process would exclude each other. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <time.h>
#include <unistd.h>

#include "core/partial_impl.h"

/* The pid of the process holding an flock on the file of st, from
 * /proc/locks (Linux), or -1. */
static long holder_pid(const struct stat *st) {
  FILE *f = fopen("/proc/locks", "r");
  if (!f) return -1;
  char line[256];
  long pid = -1;
  while (pid < 0 && fgets(line, sizeof line, f)) {
    char kind[16], mode[16];
    long p;
    unsigned maj, min;
    unsigned long ino;
    if (sscanf(line, "%*s %15s %*s %15s %ld %x:%x:%lu", kind, mode, &p,
               &maj, &min, &ino) == 6 &&
        strcmp(kind, "FLOCK") == 0 && strcmp(mode, "WRITE") == 0 &&
        maj == major(st->st_dev) && min == minor(st->st_dev) &&
        ino == (unsigned long)st->st_ino)
      pid = p;
  }
  fclose(f);
  return pid;
}

static void nap(long ns) {
  struct timespec t = {0, ns};
  nanosleep(&t, NULL);
}

static int busy_error(const char *partial, long pid, xd_error *err) {
  char who[48] = "";
  if (pid > 0) snprintf(who, sizeof who, " (pid %ld)", pid);
  return xd_error_set(err, XD_ERR_IO,
                      "%s is being written by another process%s: not "
                      "touched; wait for it to finish or give another output "
                      "path",
                      partial, who);
}

static int refuse(xd_partial *w, const struct stat *st, xd_error *err) {
  w->busy = holder_pid(st);
  return busy_error(w->path, w->busy, err);
}

/* Lock fd; 0 locked, 1 held by another process (after ~0.1 s of tries: a
 * probe's brief shared lock is no writer), -1 an error (errno). */
static int lock_fd(int fd, int wait) {
  for (int k = 0;; ++k) {
    if (flock(fd, LOCK_EX | (wait ? 0 : LOCK_NB)) == 0) return 0;
    if (errno == EINTR && wait) return -1;
    if (errno != EWOULDBLOCK) return -1;
    if (k == 10) return 1;
    nap(10000000L);
  }
}

int xd_partial_begin(xd_partial *w, const char *path, int flags,
                     xd_error *err) {
  memset(w, 0, sizeof *w);
  w->fd = -1;
  if (strlen(path) >= sizeof w->final ||
      snprintf(w->path, sizeof w->path, "%s.partial", path) >=
          (int)sizeof w->path)
    return xd_error_set(err, XD_ERR_INPUT, "%.200s...: name too long", path);
  snprintf(w->final, sizeof w->final, "%s", path);
  for (int tries = 0; tries < 100; ++tries) {
    int fd = open(w->path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0)
      return xd_error_set(err, XD_ERR_IO, "cannot create '%s': %s", w->path,
                          strerror(errno));
    struct stat a, b;
    int l = lock_fd(fd, flags & XD_PARTIAL_WAIT);
    if (l != 0) {
      int e = errno;
      int rc = l > 0 && fstat(fd, &a) == 0
                   ? refuse(w, &a, err)
                   : xd_error_set(err, XD_ERR_IO, "cannot lock '%s': %s",
                                  w->path, strerror(e));
      close(fd);
      return rc;
    }
    /* the file its writer renamed or removed while this one waited is no
     * longer PATH.partial: try again */
    if (fstat(fd, &a) == 0 && stat(w->path, &b) == 0 && a.st_dev == b.st_dev &&
        a.st_ino == b.st_ino) {
      w->fd = fd;
      return XD_OK;
    }
    close(fd);
  }
  return xd_error_set(err, XD_ERR_IO, "cannot claim '%s': it keeps being "
                      "replaced by another process", w->path);
}

int xd_partial_end(xd_partial *w, int rc, xd_error *err) {
  if (w->fd < 0) return rc;
  if (rc == XD_OK && rename(w->path, w->final) != 0)
    rc = xd_error_set(err, XD_ERR_IO, "cannot rename '%s' to '%s': %s",
                      w->path, w->final, strerror(errno));
  if (rc != XD_OK) remove(w->path);
  close(w->fd);
  w->fd = -1;
  return rc;
}

void xd_partial_keep(xd_partial *w) {
  if (w->fd >= 0) close(w->fd);
  w->fd = -1;
}

int xd_partial_busy(const char *path, long *pid) {
  char p[XD_PATH_MAX + 16];
  *pid = 0;
  if (snprintf(p, sizeof p, "%s.partial", path) >= (int)sizeof p) return 0;
  int fd = open(p, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  int busy = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  struct stat st;
  if (busy) *pid = fstat(fd, &st) == 0 ? holder_pid(&st) : -1;
  close(fd); /* releases a shared lock it took */
  return busy;
}

int xd_partial_check(const char *path, xd_error *err) {
  long pid = 0;
  if (!xd_partial_busy(path, &pid)) return XD_OK;
  char p[XD_PATH_MAX + 16];
  snprintf(p, sizeof p, "%s.partial", path);
  return busy_error(p, pid, err);
}
