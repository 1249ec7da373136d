/* crossdyn sweeps: the directory (restart check), the order of the work,
 * one case run through the caller's runner, and the serial sweep. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "crossdyn/output.h"
#include "sweep/sweep_impl.h"

static int file_exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* The file's case against case i: 0 the same, 1 different (first
 * difference in why), -1 unreadable (why). */
static int compare_case(const xd_sweep *sw, size_t i, const char *path,
                        char *why, size_t n, double *cycles) {
  xd_error e;
  xd_error_clear(&e);
  xd_input_record rec;
  if (xd_input_read(path, &rec, &e) != XD_OK) {
    snprintf(why, n, "%.400s", e.msg);
    return -1;
  }
  xd_case *fc = NULL, *c = NULL;
  xd_params *fp = calloc(2, sizeof *fp);
  int rc = fp ? XD_OK : XD_ERR_NOMEM;
  if (rc == XD_OK)
    rc = xd_case_load_string("file", rec.case_text, ".", &fc, &e);
  if (rc == XD_OK) rc = xd_case_resolve(fc, &fp[0], NULL, &e);
  if (rc == XD_OK) rc = xd_sweep_case(sw, i, &c, &fp[1], NULL, &e);
  if (rc == XD_OK) *cycles = fp[1].longterm.cycles;
  int out = -1;
  if (rc == XD_OK) {
    static const char *const skip[] = {"output.file", NULL};
    char diff[XD_ERROR_MSG_MAX];
    out = xd_params_diff(&fp[0], &fp[1], skip, diff, sizeof diff) ? 1 : 0;
    char *nl = strchr(diff, '\n');
    if (nl) *nl = '\0';
    if (out) snprintf(why, n, "%.400s (file vs sweep)", diff);
  } else {
    snprintf(why, n, "its /input/case does not resolve: %.400s", e.msg);
  }
  xd_case_destroy(&fc);
  xd_case_destroy(&c);
  free(fp);
  xd_input_free(&rec);
  return out;
}

/* A case file in dir beyond the sweep's cases: its index, or -1. */
static long beyond(const char *dir, size_t n_cases) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  long found = -1;
  for (struct dirent *e; (e = readdir(d)) != NULL;) {
    size_t idx = 0;
    char tail[8] = "";
    if (sscanf(e->d_name, "case-%zu.h%7s", &idx, tail) == 2 &&
        strcmp(tail, "5") == 0 && idx >= n_cases &&
        (found < 0 || (long)idx < found))
      found = (long)idx;
  }
  closedir(d);
  return found;
}

static void note_index(char *list, size_t n, size_t *count, size_t i) {
  size_t len = strlen(list);
  if (*count < 20 && len + 24 < n)
    snprintf(list + len, n - len, "%s%zu", *count ? ", " : "", i);
  else if (*count == 20 && len + 8 < n)
    snprintf(list + len, n - len, ", ...");
  (*count)++;
}

/* A record that cannot be trusted (a damaged case or status file): the
 * case is not run, the reason in its message, and runs again. */
static void rerun(xd_sweep_result *r, const char *why) {
  xd_sweep_result_reset(r);
  snprintf(r->message, sizeof r->message, "%.400s; the case runs again", why);
}

/* A complete case file of the sweep's case: its record. */
static void adopt(const xd_sweep *sw, const char *dir, size_t i,
                  const char *path, xd_sweep_result *r) {
  xd_error e;
  xd_error_clear(&e);
  if (xd_sweep_read_status(sw, dir, i, r, &e) != XD_OK) {
    rerun(r, e.msg);
    return;
  }
  if (r->status == XD_SWEEP_DONE) return;
  xd_sweep_result_reset(r);
  if (xd_sweep_read_metrics(path, r, &e) != XD_OK) {
    rerun(r, e.msg);
    return;
  }
  r->status = XD_SWEEP_DONE; /* made by a run that left no status */
}

/* Case i against its file in dir: 0 checked (res filled; a case whose file
 * or status is damaged is left to run again), 1 the file is another
 * case's (why). */
static int check_one(const xd_sweep *sw, const char *dir, size_t i,
                     xd_sweep_result *res, char *why, size_t n,
                     xd_error *err, int *rc) {
  (void)err;
  char path[XD_PATH_MAX + 32];
  xd_sweep_case_path(dir, i, ".h5", path, sizeof path);
  *rc = XD_OK;
  xd_error e;
  xd_error_clear(&e);
  if (!file_exists(path)) {
    if (xd_sweep_read_status(sw, dir, i, res, &e) != XD_OK) rerun(res, e.msg);
    if (res->status == XD_SWEEP_DONE) xd_sweep_result_reset(res);
    return 0;
  }
  double cycles = 0.0;
  int cmp = compare_case(sw, i, path, why, n, &cycles);
  if (cmp > 0) return 1;
  if (cmp < 0) {
    rerun(res, why);
    return 0;
  }
  if (xd_output_check_file(path, path, cycles > 0.0 ? "/longterm" : "/pass",
                           &e) != XD_OK) {
    rerun(res, e.msg);
    return 0;
  }
  adopt(sw, dir, i, path, res);
  return 0;
}

static int refuse(const xd_sweep *sw, const char *dir, size_t n_bad,
                  const char *list, const char *first, xd_error *err) {
  return xd_error_set(err, XD_ERR_INPUT,
                      "%s: the sweep differs from the one whose files are in "
                      "%s: %zu case%s (%s); first, %s; give another -o "
                      "DIR or remove those cases' files",
                      sw->source[0] ? sw->source : "sweep", dir, n_bad,
                      n_bad == 1 ? "" : "s", list, first);
}

int xd_sweep_check_case(const xd_sweep *sw, const char *dir, size_t i,
                        xd_sweep_result *res, xd_error *err) {
  char why[600], first[700], list[32];
  int rc = XD_OK;
  if (!check_one(sw, dir, i, res, why, sizeof why, err, &rc)) return rc;
  snprintf(first, sizeof first, "case %zu: %s", i, why);
  snprintf(list, sizeof list, "%zu", i);
  return refuse(sw, dir, 1, list, first, err);
}

int xd_sweep_check_dir(const xd_sweep *sw, const char *dir,
                       xd_sweep_result *res, xd_error *err) {
  struct stat st;
  if (stat(dir, &st) != 0) return XD_OK;
  if (!S_ISDIR(st.st_mode))
    return xd_error_set(err, XD_ERR_INPUT,
                        "-o %s: exists and is not a directory", dir);
  char list[512] = "", first[700] = "", why[600];
  size_t n_bad = 0;
  for (size_t i = 0; i < sw->n_cases; ++i) {
    int rc = XD_OK;
    if (check_one(sw, dir, i, &res[i], why, sizeof why, err, &rc)) {
      if (!first[0]) snprintf(first, sizeof first, "case %zu: %s", i, why);
      note_index(list, sizeof list, &n_bad, i);
    }
    XD_TRY(rc);
  }
  long extra = beyond(dir, sw->n_cases);
  if (extra >= 0) {
    if (!first[0])
      snprintf(first, sizeof first,
               "case-%04ld.h5 is beyond the sweep's %zu cases", extra,
               sw->n_cases);
    note_index(list, sizeof list, &n_bad, (size_t)extra);
  }
  return n_bad ? refuse(sw, dir, n_bad, list, first, err) : XD_OK;
}

/* ---- the order: largest expected cost first ---- */

typedef struct {
  double cost;
  size_t i;
} order_item;

static int by_cost(const void *a, const void *b) {
  const order_item *x = a, *y = b;
  if (x->cost != y->cost) return x->cost > y->cost ? -1 : 1;
  return x->i < y->i ? -1 : x->i > y->i;
}

int xd_sweep_order(const xd_sweep *sw, const xd_sweep_result *res,
                   size_t **order, size_t *n, xd_error *err) {
  *n = 0;
  order_item *it = xd_calloc(sw->n_cases + 1, sizeof *it, err);
  *order = xd_calloc(sw->n_cases + 1, sizeof **order, err);
  if (!it || !*order) {
    free(it);
    free(*order);
    *order = NULL;
    return XD_ERR_NOMEM;
  }
  for (size_t i = 0; i < sw->n_cases; ++i)
    if (res[i].status != XD_SWEEP_DONE)
      it[(*n)++] = (order_item){sw->cases[i].cost, i};
  qsort(it, *n, sizeof *it, by_cost);
  for (size_t k = 0; k < *n; ++k) (*order)[k] = it[k].i;
  free(it);
  return XD_OK;
}

/* ---- one case ---- */

static void finish_record(const char *path, int rc, const xd_error *e,
                          xd_sweep_result *r) {
  r->code = rc;
  if (rc == XD_OK) {
    xd_error me;
    xd_error_clear(&me);
    if (xd_sweep_read_metrics(path, r, &me) == XD_OK) {
      r->status = XD_SWEEP_DONE;
      return;
    }
    r->code = me.code;
    snprintf(r->message, sizeof r->message, "%s", me.msg);
    r->status = XD_SWEEP_FAILED;
    return;
  }
  r->status = rc == XD_ERR_INTERRUPTED ? XD_SWEEP_INTERRUPTED
                                       : XD_SWEEP_FAILED;
  snprintf(r->message, sizeof r->message, "%s",
           e->msg[0] ? e->msg : "unknown failure");
}

static void progress(const xd_sweep_options *o, size_t i,
                     const xd_sweep_result *r) {
  if (!o->progress) return;
  if (r->status == XD_SWEEP_DONE)
    fprintf(o->progress, "sweep: case %zu done in %.2f s (rank %d, %s)\n", i,
            r->wall_time, r->rank, r->host);
  else
    fprintf(o->progress, "sweep: case %zu %s after %.2f s (rank %d, %s): %s\n",
            i, xd_sweep_status_name(r->status), r->wall_time, r->rank,
            r->host, r->message);
  fflush(o->progress);
}

/* Claim case i for this process: its status file's partial, held for the
 * whole run, so that two sweeps on one DIR never run a case twice. 1: the
 * case is left alone (another process runs it, or ran it since the
 * directory was checked: res says which), 0: claimed, < 0: an error. */
static int claim_case(const xd_sweep *sw, size_t i, const char *dir,
                      const char *path, xd_partial *claim,
                      xd_sweep_result *res, xd_error *err) {
  char spath[XD_PATH_MAX + 32];
  xd_sweep_case_path(dir, i, ".status", spath, sizeof spath);
  xd_error e;
  xd_error_clear(&e);
  int rc = xd_partial_begin(claim, spath, 0, &e);
  if (rc != XD_OK && claim->busy) {
    char who[48] = "";
    if (claim->busy > 0) snprintf(who, sizeof who, " (pid %ld)", claim->busy);
    snprintf(res->message, sizeof res->message,
             "left to another process%s, which is running it", who);
    res->code = XD_ERR_IO; /* --case N: exit 4, as any writer's */
    return 1;
  }
  if (rc != XD_OK) {
    *err = e;
    return rc;
  }
  /* done meanwhile by another process (its file and status are there) */
  if (file_exists(path) &&
      xd_sweep_check_case(sw, dir, i, res, &e) == XD_OK &&
      res->status == XD_SWEEP_DONE) {
    xd_partial_end(claim, XD_ERR_IO, NULL); /* nothing to write: removed */
    return 1;
  }
  xd_sweep_result_reset(res);
  return 0;
}

int xd_sweep_run_case(const xd_sweep *sw, size_t i, const xd_sweep_options *o,
                      int rank, xd_sweep_result *res, xd_error *err) {
  XD_TRY(xd_sweep_make_dir(o->dir, err));
  if (o->progress && res->status == XD_SWEEP_NOT_RUN && res->message[0])
    fprintf(o->progress, "sweep: case %zu: %s\n", i, res->message);
  xd_sweep_result_reset(res);
  char path[XD_PATH_MAX + 32], cmd[XD_PATH_MAX + 64];
  xd_sweep_case_path(o->dir, i, ".h5", path, sizeof path);
  xd_partial claim;
  int held = claim_case(sw, i, o->dir, path, &claim, res, err);
  if (held < 0) return held;
  if (held > 0) {
    if (o->progress)
      fprintf(o->progress, "sweep: case %zu %s\n", i,
              res->status == XD_SWEEP_DONE ? "done by another process"
                                           : res->message);
    return XD_OK;
  }
  res->rank = rank;
  if (gethostname(res->host, sizeof res->host) != 0 || !res->host[0])
    snprintf(res->host, sizeof res->host, "unknown");
  res->host[sizeof res->host - 1] = '\0';
  for (char *h = res->host; *h; ++h)
    if (*h == ' ' || *h == '\t') *h = '_';
  snprintf(cmd, sizeof cmd, "%s --case %zu", o->command ? o->command : "sweep",
           i);
  xd_error e;
  xd_error_clear(&e);
  xd_case *c = NULL;
  xd_params *p = xd_calloc(1, sizeof *p, err);
  if (!p) return xd_partial_end(&claim, XD_ERR_NOMEM, NULL);
  double t0 = xd_sweep_now();
  int rc = xd_sweep_case(sw, i, &c, p, NULL, &e);
  if (rc == XD_OK && !o->run)
    rc = xd_error_set(&e, XD_ERR_INPUT, "sweep: no runner given");
  if (rc == XD_OK) rc = o->run(o->run_ctx, c, p, path, cmd, &e);
  res->wall_time = xd_sweep_now() - t0;
  xd_case_destroy(&c);
  free(p);
  finish_record(path, rc, &e, res);
  progress(o, i, res);
  return xd_sweep_write_status(&claim, res, err);
}

/* ---- the serial sweep ---- */

static int stopped(const xd_sweep_options *o) { return o->stop && *o->stop; }

/* A case left to another process: wait for it to finish (its claim on the
 * status file released), then take what its status file says when done. */
static void refresh_left(const xd_sweep *sw, const char *dir, size_t i,
                         xd_sweep_result *r) {
  char spath[XD_PATH_MAX + 32];
  xd_sweep_case_path(dir, i, ".status", spath, sizeof spath);
  xd_partial w;
  if (xd_partial_begin(&w, spath, XD_PARTIAL_WAIT, NULL) == XD_OK)
    xd_partial_end(&w, XD_ERR_IO, NULL); /* the empty claim removed */
  xd_sweep_result t;
  memset(&t, 0, sizeof t);
  xd_error e;
  xd_error_clear(&e);
  if (xd_sweep_read_status(sw, dir, i, &t, &e) == XD_OK &&
      t.status == XD_SWEEP_DONE) {
    xd_sweep_result_reset(r);
    *r = t;
  } else {
    xd_sweep_result_reset(&t);
  }
}

int xd_sweep_run(const xd_sweep *sw, const xd_sweep_options *o,
                 xd_sweep_result *res, xd_error *err) {
  XD_TRY(xd_sweep_check_dir(sw, o->dir, res, err));
  XD_TRY(xd_sweep_make_dir(o->dir, err));
  size_t *order = NULL, n = 0;
  XD_TRY(xd_sweep_order(sw, res, &order, &n, err));
  int rc = XD_OK, interrupted = 0;
  double last_index = xd_sweep_now();
  for (size_t k = 0; rc == XD_OK && k < n && !interrupted; ++k) {
    if (stopped(o)) {
      interrupted = 1;
      break;
    }
    size_t i = order[k];
    rc = xd_sweep_run_case(sw, i, o, 0, &res[i], err);
    interrupted = res[i].status == XD_SWEEP_INTERRUPTED;
    if (rc == XD_OK && (sw->n_cases <= 1000 ||
                        xd_sweep_now() - last_index > 10.0)) {
      rc = xd_sweep_write_index_csv(sw, o->dir, res, err);
      last_index = xd_sweep_now();
    }
  }
  free(order);
  for (size_t i = 0; !interrupted && !stopped(o) && i < sw->n_cases; ++i)
    if (res[i].status == XD_SWEEP_NOT_RUN && res[i].message[0])
      refresh_left(sw, o->dir, i, &res[i]);
  if (rc == XD_OK) rc = xd_sweep_write_index(sw, o->dir, res, err);
  if (rc == XD_OK && interrupted)
    rc = xd_error_set(err, XD_ERR_INTERRUPTED,
                      "sweep interrupted: %s/index.csv says what is done; "
                      "the same command runs the rest",
                      o->dir);
  return rc;
}
